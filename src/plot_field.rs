//! Pictures of the flow field (behind the `plot` feature): depth contours on the plane at several
//! times, along- and cross-slope profiles, raster maps (peak maps, differences) with a colour
//! bar, and an animated GIF of the depth over the run. Everything is drawn from the field of
//! [`crate::field`]; this module only draws.
//!
//! The depth of the similarity solution is an elliptic paraboloid, so its contours are exactly
//! the ellipses `ν² + μ² = 1 − h/H0` and are drawn as such.

use crate::field::history::Timeline;
use crate::field::map::{self, Frame, Grid};
use crate::field::{Snapshot, Units};
use crate::plot::{PALETTE, e, init_fonts, legend, line, line_chart};
use plotters::prelude::*;
use std::path::Path;

/// A time for a label: seconds, or dimensionless.
pub struct TimeLabel {
    pub seconds: bool,
    pub scale: f64,
}

impl TimeLabel {
    pub fn show(&self, t: f64) -> String {
        if self.seconds { format!("t = {:.1} s", t * self.scale) } else { format!("t = {t:.2}") }
    }
}

/// `lo..hi` widened so that `x` and `y` spans have the aspect of a `w × h` pixel area (equal
/// scales on both axes: the plane is not distorted).
fn equal_aspect(x: (f64, f64), y: (f64, f64), w: f64, h: f64) -> ((f64, f64), (f64, f64)) {
    let (dx, dy) = (x.1 - x.0, y.1 - y.0);
    if dx / dy > w / h {
        let want = dx * h / w;
        let m = 0.5 * (y.0 + y.1);
        (x, (m - want / 2.0, m + want / 2.0))
    } else {
        let want = dy * w / h;
        let m = 0.5 * (x.0 + x.1);
        ((m - want / 2.0, m + want / 2.0), y)
    }
}

/// Nice depth levels for contours: 1, 2 or 5 times a power of ten, about four below `top`.
fn levels(top: f64) -> Vec<f64> {
    let step = map::auto_cell(&map::Extent { xmin: 0.0, xmax: top, ymin: 0.0, ymax: 0.0 }, 4.0);
    (1..).map(|k| k as f64 * step).take_while(|l| *l < top).collect()
}

/// The ellipse `ν² + μ² = r²` of a snapshot in the raster frame [m].
fn ellipse(s: &Snapshot, r: f64, units: &Units, frame: &Frame) -> Vec<(f64, f64)> {
    (0..=180)
        .map(|k| {
            let a = k as f64 * std::f64::consts::TAU / 180.0;
            (frame.x_raster(units.x_m(s.xc() + s.g() * r * a.cos())), frame.y0 + units.y_m(s.f() * r * a.sin()))
        })
        .collect()
}

/// A run's field as its pictures show it: the run's trajectory, units and raster frame, how its
/// times are labelled, and the title the pictures' titles begin with.
pub struct Pictures<'a> {
    pub tl: &'a Timeline,
    pub units: &'a Units,
    pub frame: &'a Frame,
    pub label: TimeLabel,
    pub title: String,
}

/// A profile's point `(coordinate, value)` of a snapshot at a position, if it is drawn there.
type Profile<'a> = dyn Fn(&Snapshot, f64) -> Option<(f64, f64)> + 'a;

/// One profile panel: `f(s, p)` against the coordinate `p` for each snapshot, inside the
/// footprint only.
#[allow(clippy::too_many_arguments)]
fn profile_panel(
    area: &DrawingArea<BitMapBackend, plotters::coord::Shift>,
    snaps: &[Snapshot],
    labels: &[String],
    title: &str,
    xlabel: &str,
    ylabel: &str,
    along: &dyn Fn(&Snapshot) -> (f64, f64),
    value: &Profile,
) -> Result<(), String> {
    let lines: Vec<Vec<(f64, f64)>> = snaps
        .iter()
        .map(|s| {
            let (a, b) = along(s);
            (0..=400).filter_map(|k| value(s, a + (b - a) * k as f64 / 400.0)).collect()
        })
        .collect();
    let pts = lines.iter().flatten();
    let (x0, x1) = pts.clone().fold((f64::INFINITY, f64::NEG_INFINITY), |r, p| (r.0.min(p.0), r.1.max(p.0)));
    let (y0, y1) = pts.fold((0.0f64, 0.0f64), |r, p| (r.0.min(p.1), r.1.max(p.1)));
    // Headroom above the lines for the legend (upper right), so that it covers none of them.
    let span = (y1 - y0).max(1e-9);
    let mut ch = line_chart(area, title, (x0, x1), (y0 - 0.06 * span, y1 + 0.5 * span), xlabel, ylabel)?;
    for (i, l) in lines.into_iter().enumerate() {
        line(&mut ch, i, l, Some(labels[i].clone()))?;
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight)
}

/// Draws `values` of `grid` (row by row from the top) as colours into the chart area of `area`
/// with axes in metres and a colour bar; cells at 0 (no material) stay white.
#[allow(clippy::too_many_arguments)]
fn raster_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    grid: &Grid,
    frame: &Frame,
    values: &[f64],
    range: (f64, f64),
    colour: &dyn Fn(f64) -> RGBColor,
    title: &str,
    unit: &str,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    // A colour bar over a span that is not a number would never finish its ticks.
    if !(range.1 - range.0).is_finite() {
        return Err(format!("{title}: cannot draw a colour scale from {} to {}", range.0, range.1));
    }
    let (w, h) = area.dim_in_pixel();
    let (main, bar) = area.split_horizontally(w.saturating_sub(130));
    let x = (grid.xll, grid.xll + grid.ncols as f64 * grid.cell);
    let y = (grid.yll, grid.yll + grid.nrows as f64 * grid.cell);
    let (x, y) = equal_aspect(x, y, w as f64 - 130.0 - 95.0, h as f64 - 110.0);
    let ch = ChartBuilder::on(&main)
        .caption(title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(e)?;
    let (px, py) = ch.plotting_area().get_pixel_range();
    let pa = ch.plotting_area();
    for j in py.clone() {
        let yy = y.1 - (j - py.start) as f64 / (py.end - py.start) as f64 * (y.1 - y.0);
        let r = ((grid.yll + grid.nrows as f64 * grid.cell - yy) / grid.cell).floor();
        for i in px.clone() {
            let xx = x.0 + (i - px.start) as f64 / (px.end - px.start) as f64 * (x.1 - x.0);
            let c = ((xx - grid.xll) / grid.cell).floor();
            let col = if r >= 0.0 && c >= 0.0 && (r as usize) < grid.nrows && (c as usize) < grid.ncols {
                let v = values[r as usize * grid.ncols + c as usize];
                if v == 0.0 { WHITE } else { colour(v) }
            } else {
                RGBColor(245, 245, 245)
            };
            pa.draw(&Pixel::new((xx, yy), col)).map_err(e)?;
        }
    }
    let mut ch = ch;
    ch.configure_mesh()
        .x_desc(x_description(frame))
        .y_desc("y  across  [m]")
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(200, 200, 200).mix(0.5))
        .draw()
        .map_err(e)?;
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(60)
        .margin_right(55)
        .y_label_area_size(0)
        .right_y_label_area_size(55)
        .build_cartesian_2d(0.0..1.0, range.0..range.1)
        .map_err(e)?;
    let steps = 200;
    cb.draw_series((0..steps).map(|k| {
        let a = range.0 + (range.1 - range.0) * k as f64 / steps as f64;
        let b = range.0 + (range.1 - range.0) * (k + 1) as f64 / steps as f64;
        Rectangle::new([(0.0, a), (1.0, b)], colour(0.5 * (a + b)).filled())
    }))
    .map_err(e)?;
    cb.configure_mesh()
        .disable_x_mesh()
        .disable_x_axis()
        .y_desc(unit)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(TRANSPARENT)
        .draw()
        .map_err(e)?;
    Ok(())
}

/// Viridis (matplotlib's perceptually uniform map) at 9 equally spaced anchors.
const VIRIDIS: [(f64, f64, f64); 9] = [
    (68.0, 1.0, 84.0),
    (71.0, 44.0, 122.0),
    (59.0, 81.0, 139.0),
    (44.0, 113.0, 142.0),
    (33.0, 144.0, 141.0),
    (39.0, 173.0, 129.0),
    (92.0, 200.0, 99.0),
    (170.0, 220.0, 50.0),
    (253.0, 231.0, 37.0),
];

/// A sequential colour map (viridis, linear between its anchors) on `[lo, hi]`.
pub fn viridis(lo: f64, hi: f64) -> impl Fn(f64) -> RGBColor {
    move |v| {
        let s = if hi > lo { ((v - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 1.0 };
        let p = s * (VIRIDIS.len() - 1) as f64;
        let i = (p.floor() as usize).min(VIRIDIS.len() - 2);
        let w = p - i as f64;
        let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
        let m = |x: f64, y: f64| (x + (y - x) * w).round() as u8;
        RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
    }
}

/// A diverging colour map (blue–white–red) symmetric about 0 on `[-m, m]`.
pub fn diverging(m: f64) -> impl Fn(f64) -> RGBColor {
    move |v| {
        let s = if m > 0.0 { (v / m).clamp(-1.0, 1.0) } else { 0.0 };
        let k = |a: f64, b: f64| (a + (b - a) * s.abs()) as u8;
        if s >= 0.0 {
            RGBColor(255, k(255.0, 40.0), k(255.0, 40.0))
        } else {
            RGBColor(k(255.0, 30.0), k(255.0, 90.0), 255)
        }
    }
}

/// The down-slope axis of a raster in `frame`.
fn x_description(frame: &Frame) -> &'static str {
    match frame.projection {
        map::Projection::Plane => "x  down-slope on the plane  [m]",
        map::Projection::Horizontal => "x  down-slope, horizontal projection  [m]",
    }
}

/// Probability zones on `[0, 1]`: white below 1 %, then a band each to 10 %, 33 %, 67 % and 90 %
/// and above (a colour scale with steps, so that the zones' boundaries show as contours).
pub fn zones() -> impl Fn(f64) -> RGBColor {
    const BANDS: [(f64, RGBColor); 6] = [
        (0.9, RGBColor(165, 0, 38)),
        (0.67, RGBColor(236, 92, 59)),
        (0.33, RGBColor(253, 174, 97)),
        (0.1, RGBColor(254, 224, 144)),
        (0.01, RGBColor(224, 243, 248)),
        (0.0, RGBColor(255, 255, 255)),
    ];
    |v| BANDS.iter().find(|(lo, _)| v >= *lo).map_or(WHITE, |b| b.1)
}

/// A raster map with a colour bar: `values` (row by row from the top) of `grid` in `frame`.
#[allow(clippy::too_many_arguments)]
pub fn raster_png(
    grid: &Grid,
    frame: &Frame,
    values: &[f64],
    range: (f64, f64),
    colour: &dyn Fn(f64) -> RGBColor,
    title: &str,
    unit: &str,
    out: &Path,
) -> Result<(), String> {
    init_fonts()?;
    let root = BitMapBackend::new(out, (1400, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    raster_panel(&root, grid, frame, values, range, colour, title, unit)?;
    root.present().map_err(|er| format!("writing {}: {er}", out.display()))
}

impl Pictures<'_> {
    /// The snapshots at `times`, with the fonts ready for a picture of them.
    fn snapshots(&self, times: &[f64]) -> Result<Vec<Snapshot>, String> {
        init_fonts()?;
        Ok(times.iter().map(|&t| self.tl.snapshot(t)).collect())
    }

    /// Depth contours on the plane at `times`: each time's margin (thick) and depth levels (thin)
    /// in its colour, with the release centre marked.
    pub fn contours(&self, times: &[f64], out: &Path) -> Result<(), String> {
        let Pictures { units, frame, label, .. } = self;
        let title = format!("{}: depth contours on the plane", self.title);
        let snaps = self.snapshots(times)?;
        let top = snaps.iter().map(|s| units.depth_m(s.h0())).fold(0.0, f64::max);
        let lv = levels(top);
        let (mut x, mut y) = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
        for s in &snaps {
            for (px, py) in ellipse(s, 1.0, units, frame) {
                (x.0, x.1, y.0, y.1) = (x.0.min(px), x.1.max(px), y.0.min(py), y.1.max(py));
            }
        }
        let pad = 0.05 * (x.1 - x.0).max(y.1 - y.0);
        let (w, h) = (1400u32, 800u32);
        let (x, y) = equal_aspect((x.0 - pad, x.1 + pad), (y.0 - pad, y.1 + pad), w as f64 - 110.0, h as f64 - 130.0);
        let root = BitMapBackend::new(out, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let level_text: Vec<String> = lv.iter().map(|l| format!("{l} m")).collect();
        let mut ch = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(e)?;
        ch.configure_mesh()
            .x_desc(x_description(frame))
            .y_desc("y  across  [m]")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(e)?;
        for (i, s) in snaps.iter().enumerate() {
            let col = PALETTE[i % PALETTE.len()];
            let h0 = units.depth_m(s.h0());
            ch.draw_series(LineSeries::new(ellipse(s, 1.0, units, frame), col.stroke_width(3)))
                .map_err(e)?
                .label(format!("{}: margin, peak {:.2} m", label.show(times[i]), h0))
                .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 24, b)], col.stroke_width(3)));
            for l in lv.iter().filter(|l| **l < h0) {
                ch.draw_series(LineSeries::new(ellipse(s, (1.0 - l / h0).sqrt(), units, frame), col.stroke_width(1)))
                    .map_err(e)?;
            }
            let c = (frame.x_raster(units.x_m(s.xc())), frame.y0);
            ch.draw_series(std::iter::once(Cross::new(c, 5, col.stroke_width(2)))).map_err(e)?;
        }
        ch.draw_series(std::iter::once(Circle::new((frame.x0, frame.y0), 6, BLACK.filled())))
            .map_err(e)?
            .label("release centre")
            .legend(|(a, b)| Circle::new((a + 12, b), 5, BLACK.filled()));
        ch.configure_series_labels()
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(e)?;
        root.draw(&Text::new(
            format!("thin lines: depth {} (the contours are ellipses); + the centre of mass", level_text.join(", ")),
            (90, h as i32 - 22),
            ("sans-serif", 15).into_font().color(&BLACK),
        ))
        .map_err(e)?;
        root.present().map_err(|er| format!("writing {}: {er}", out.display()))
    }

    /// Along-slope (`y = 0`) profiles of depth and down-slope velocity, and cross-slope profiles
    /// (through the centre of mass) of depth and cross-slope velocity, at `times`.
    pub fn profiles(&self, times: &[f64], out: &Path) -> Result<(), String> {
        let Pictures { units, frame, label, .. } = self;
        let title = format!("{}: profiles", self.title);
        let snaps = self.snapshots(times)?;
        let labels: Vec<String> = times.iter().map(|&t| label.show(t)).collect();
        let root = BitMapBackend::new(out, (1500, 1000)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let (top, rest) = root.split_vertically(45);
        top.draw(&Text::new(title.to_string(), (20, 10), ("sans-serif", 24).into_font().color(&BLACK))).map_err(e)?;
        let p = rest.split_evenly((2, 2));
        let along = |s: &Snapshot| (s.xc() - s.g(), s.xc() + s.g());
        let across = |s: &Snapshot| (-s.f(), s.f());
        let inside_x = |s: &Snapshot, x: f64, f: &dyn Fn(f64) -> f64| {
            let fl = s.at(x, 0.0);
            (fl.h > 0.0 || s.coverage(x, 0.0) >= 0.0).then(|| (frame.x_raster(units.x_m(x)), f(x)))
        };
        profile_panel(
            &p[0],
            &snaps,
            &labels,
            "depth along the slope (y = 0)",
            "x  [m]",
            "depth  [m]",
            &along,
            &|s, x| inside_x(s, x, &|x| frame.depth(units.depth_m(s.at(x, 0.0).h))),
        )?;
        profile_panel(
            &p[1],
            &snaps,
            &labels,
            "down-slope velocity along the slope (y = 0)",
            "x  [m]",
            "u  [m/s]",
            &along,
            &|s, x| inside_x(s, x, &|x| units.u_m_per_s(s.velocity_extended(x, 0.0).0)),
        )?;
        profile_panel(
            &p[2],
            &snaps,
            &labels,
            "depth across the slope (through the centre of mass)",
            "y  [m]",
            "depth  [m]",
            &across,
            &|s, y| Some((frame.y0 + units.y_m(y), frame.depth(units.depth_m(s.at(s.xc(), y).h)))),
        )?;
        profile_panel(
            &p[3],
            &snaps,
            &labels,
            "cross-slope velocity across the slope (through the centre of mass)",
            "y  [m]",
            "v  [m/s]",
            &across,
            &|s, y| Some((frame.y0 + units.y_m(y), units.v_m_per_s(s.velocity_extended(s.xc(), y).1))),
        )?;
        root.present().map_err(|er| format!("writing {}: {er}", out.display()))
    }

    /// An animated GIF of the depth over the run: `frames` equally spaced times, on `grid`, one
    /// colour scale (0 to the release height) for all frames; `progress(k, n)` before frame `k`
    /// of `n`.
    pub fn depth_gif(
        &self,
        grid: &Grid,
        frames: usize,
        out: &Path,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(), String> {
        let Pictures { tl, units, frame, label, title } = self;
        init_fonts()?;
        let (t0, t1) = tl.span();
        let top = frame.depth(units.depth_m(1.0));
        let colour = viridis(0.0, top);
        let root = BitMapBackend::gif(out, (960, 540), 100).map_err(e)?.into_drawing_area();
        for k in 0..frames.max(1) {
            progress(k, frames.max(1));
            let t = if frames > 1 { t0 + (t1 - t0) * k as f64 / (frames - 1) as f64 } else { t1 };
            let maps = map::snapshot_maps(&tl.snapshot(t), grid, frame, units);
            root.fill(&WHITE).map_err(e)?;
            raster_panel(
                &root,
                grid,
                frame,
                &maps.depth,
                (0.0, top),
                &colour,
                &format!("{title}   {}", label.show(t)),
                "depth  [m]",
            )?;
            root.present().map_err(|er| format!("writing {}: {er}", out.display()))?;
        }
        Ok(())
    }
}
