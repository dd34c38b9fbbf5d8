//! Pictures of the flow field (behind the `plot` feature): depth contours on the plane at several
//! times, along- and cross-slope profiles, raster maps (peak maps, differences) with a colour
//! bar, and an animated GIF of the depth over the run. Everything is drawn from the field of
//! [`crate::field`]; this module only draws.
//!
//! The depth of the similarity solution is an elliptic paraboloid, so its contours are exactly
//! the ellipses `ν² + μ² = 1 − h/H0` and are drawn as such. Every picture but the GIF is PNG or SVG
//! by its file's extension ([`crate::picture`]); the maps and the GIF are sized to their raster, so
//! that their axes span it and nothing else, and the contours, the maps and the GIF show the
//! scenario's probes and sections ([`Marks`]).

use crate::field::history::Timeline;
use crate::field::map::{self, Frame, Grid};
use crate::field::{Snapshot, Units};
pub use crate::picture::Marks;
use crate::picture::{Chart, Line, Pen, Picture, PixelMap, fitted, save, tick};
use crate::plot::{Area, PALETTE, e, init_fonts, legend, line, line_chart};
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
/// times are labelled, the title the pictures' titles begin with, and the probes and sections to
/// mark.
pub struct Pictures<'a> {
    pub tl: &'a Timeline,
    pub units: &'a Units,
    pub frame: &'a Frame,
    pub label: TimeLabel,
    pub title: String,
    pub marks: &'a Marks,
}

/// A profile's point `(coordinate, value)` of a snapshot at a position, if it is drawn there.
type Profile<'a> = dyn Fn(&Snapshot, f64) -> Option<(f64, f64)> + 'a;

/// One profile panel: `f(s, p)` against the coordinate `p` for each snapshot, inside the
/// footprint only.
#[allow(clippy::too_many_arguments)]
fn profile_panel<DB: DrawingBackend>(
    area: &Area<DB>,
    snaps: &[Snapshot],
    labels: &[String],
    title: &str,
    xlabel: &str,
    ylabel: &str,
    along: &dyn Fn(&Snapshot) -> (f64, f64),
    value: &Profile,
    pen: Pen,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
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
        line(&mut ch, i, l, Some(labels[i].clone()), pen)?;
    }
    legend(&mut ch, SeriesLabelPosition::UpperRight)
}

/// A raster map's picture: the chart's margins around the plotting area (the colour bar, the
/// axes' labels, the title), and the bounds of its height.
const MAP_MARGINS: (u32, u32) = (225, 110);

/// The height of a raster map `width` pixels wide whose plotting area shows `grid` at equal
/// scales, and the spans it shows (the grid's, unless the height bounds widened one).
fn map_size(grid: &Grid, width: u32) -> (u32, (f64, f64), (f64, f64)) {
    let x = (grid.xll, grid.xll + grid.ncols as f64 * grid.cell);
    let y = (grid.yll, grid.yll + grid.nrows as f64 * grid.cell);
    fitted(x, y, width, MAP_MARGINS, (240, 1600))
}

/// A raster map: `values` of `grid` (row by row from the top) as colours, axes in metres, a colour
/// bar, the marks.
struct RasterMap<'a> {
    grid: &'a Grid,
    frame: &'a Frame,
    values: &'a [f64],
    range: (f64, f64),
    colour: &'a dyn Fn(f64) -> RGBColor,
    title: &'a str,
    unit: &'a str,
    marks: &'a Marks,
    /// The spans the plotting area shows.
    span: ((f64, f64), (f64, f64)),
}

impl Picture for RasterMap<'_> {
    /// The map into the chart area of `area`; cells at 0 (no material) stay white, the area
    /// outside the grid (a pixel at most, unless the height was bounded) light grey.
    fn draw<DB: DrawingBackend>(&self, area: &Area<DB>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (grid, (x, y)) = (self.grid, self.span);
        let (w, _) = area.dim_in_pixel();
        let (main, bar) = area.split_horizontally(w.saturating_sub(130));
        let mut ch = ChartBuilder::on(&main)
            .caption(self.title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(x.0..x.1, y.0..y.1)
            .map_err(e)?;
        let (px, py) = ch.plotting_area().get_pixel_range();
        let (pw, ph) = ((px.end - px.start).max(1) as usize, (py.end - py.start).max(1) as usize);
        let top = grid.yll + grid.nrows as f64 * grid.cell;
        let mut rgb = Vec::with_capacity(pw * ph * 3);
        for j in 0..ph {
            let yy = y.1 - (j as f64 + 0.5) / ph as f64 * (y.1 - y.0);
            let r = ((top - yy) / grid.cell).floor();
            for i in 0..pw {
                let xx = x.0 + (i as f64 + 0.5) / pw as f64 * (x.1 - x.0);
                let c = ((xx - grid.xll) / grid.cell).floor();
                let RGBColor(cr, cg, cb) =
                    if r >= 0.0 && c >= 0.0 && (r as usize) < grid.nrows && (c as usize) < grid.ncols {
                        let v = self.values[r as usize * grid.ncols + c as usize];
                        if v == 0.0 { WHITE } else { (self.colour)(v) }
                    } else {
                        RGBColor(245, 245, 245)
                    };
                rgb.extend_from_slice(&[cr, cg, cb]);
            }
        }
        let image = plotters::element::BitMapElement::with_owned_buffer((x.0, y.1), (pw as u32, ph as u32), rgb)
            .ok_or("the raster's picture has the wrong size")?;
        ch.plotting_area().draw(&image).map_err(e)?;
        mesh(&mut ch, self.frame, RGBColor(200, 200, 200).mix(0.5), TRANSPARENT)?;
        self.marks.draw(&mut ch, pen)?;
        let range = self.range;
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
            Rectangle::new([(0.0, a), (1.0, b)], (self.colour)(0.5 * (a + b)).filled())
        }))
        .map_err(e)?;
        cb.configure_mesh()
            .disable_x_mesh()
            .disable_x_axis()
            .y_desc(self.unit)
            .y_label_formatter(&tick)
            .label_style(("sans-serif", 14))
            .axis_desc_style(("sans-serif", 15))
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(e)?;
        Ok(())
    }
}

/// The axes of a chart of the plane in `frame`, in metres, with a mesh of `bold` and `light`
/// lines.
fn mesh<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    frame: &Frame,
    bold: impl Into<ShapeStyle>,
    light: impl Into<ShapeStyle>,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    ch.configure_mesh()
        .x_desc(x_description(frame))
        .y_desc("y  across  [m]")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 16))
        .light_line_style(light)
        .bold_line_style(bold)
        .draw()
        .map_err(e)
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

/// A raster map with a colour bar, 1400 pixels wide and as high as the raster's aspect asks:
/// `values` (row by row from the top) of `grid`, the scenario's probes and sections marked; PNG or
/// SVG by the extension of `out`.
#[allow(clippy::too_many_arguments)]
pub fn raster_png(
    grid: &Grid,
    frame: &Frame,
    values: &[f64],
    range: (f64, f64),
    colour: &dyn Fn(f64) -> RGBColor,
    title: &str,
    unit: &str,
    marks: &Marks,
    out: &Path,
) -> Result<(), String> {
    init_fonts()?;
    let (height, x, y) = map_size(grid, 1400);
    let map = RasterMap { grid, frame, values, range, colour, title, unit, marks, span: (x, y) };
    save(&map, (1400, height), out)
}

/// The depth contours of [`Pictures::contours`].
struct Contours<'a> {
    pictures: &'a Pictures<'a>,
    times: &'a [f64],
    snaps: Vec<Snapshot>,
    span: ((f64, f64), (f64, f64)),
    height: u32,
}

/// The contours' margins around the plotting area (the axes' labels, the title, the footnote).
const CONTOUR_MARGINS: (u32, u32) = (110, 130);

impl Picture for Contours<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let Pictures { units, frame, label, .. } = self.pictures;
        let (snaps, times) = (&self.snaps, self.times);
        let title = format!("{}: depth contours on the plane", self.pictures.title);
        let top = snaps.iter().map(|s| units.depth_m(s.h0())).fold(0.0, f64::max);
        let lv = levels(top);
        let ((x0, x1), (y0, y1)) = self.span;
        let (main, foot) = root.split_vertically(self.height.saturating_sub(34));
        let mut ch = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 24))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(65)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(e)?;
        mesh(&mut ch, frame, RGBColor(200, 200, 200), RGBColor(235, 235, 235))?;
        self.pictures.marks.draw(&mut ch, pen)?;
        let map = PixelMap::of(&ch);
        for (i, s) in snaps.iter().enumerate() {
            let col = PALETTE[i % PALETTE.len()];
            let h0 = units.depth_m(s.h0());
            ch.draw_series(std::iter::once(Line::on(&map, ellipse(s, 1.0, units, frame), col, 3.0, pen)))
                .map_err(e)?
                .label(format!("{}: margin, peak {:.2} m", label.show(times[i]), h0))
                .legend(move |(a, b)| Line::new([(a, b), (a + 24, b)], col, 3.0, pen));
            for l in lv.iter().filter(|l| **l < h0) {
                let contour = ellipse(s, (1.0 - l / h0).sqrt(), units, frame);
                ch.draw_series(std::iter::once(Line::on(&map, contour, col, 1.2, pen))).map_err(e)?;
            }
            let centre = (frame.x_raster(units.x_m(s.xc())), frame.y0);
            for stroke in [[(-5, -5), (5, 5)], [(-5, 5), (5, -5)]] {
                ch.draw_series(std::iter::once(EmptyElement::at(centre) + Line::new(stroke, col, 2.0, pen)))
                    .map_err(e)?;
            }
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
        let level_text: Vec<String> = lv.iter().map(|l| format!("{} m", tick(l))).collect();
        let marks = if self.pictures.marks.probes.is_empty() && self.pictures.marks.sections.is_empty() {
            ""
        } else {
            "; ◇ a probe, dashed a section"
        };
        foot.draw(&Text::new(
            format!(
                "thin lines: depth {} (the contours are ellipses); × the centre of mass{marks}",
                level_text.join(", ")
            ),
            (90, 6),
            ("sans-serif", 15).into_font().color(&BLACK),
        ))
        .map_err(e)
    }
}

impl Pictures<'_> {
    /// The snapshots at `times`, with the fonts ready for a picture of them.
    fn snapshots(&self, times: &[f64]) -> Result<Vec<Snapshot>, String> {
        init_fonts()?;
        Ok(times.iter().map(|&t| self.tl.snapshot(t)).collect())
    }

    /// Depth contours on the plane at `times`: each time's margin (thick) and depth levels (thin)
    /// in its colour, the centre of mass marked ×, the release centre, the probes and the sections;
    /// 1400 pixels wide and as high as what it shows asks. PNG or SVG by the extension of `out`.
    pub fn contours(&self, times: &[f64], out: &Path) -> Result<(), String> {
        let Pictures { units, frame, marks, .. } = self;
        let snaps = self.snapshots(times)?;
        let (mut x, mut y) = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
        let ellipses = snaps.iter().flat_map(|s| ellipse(s, 1.0, units, frame));
        let probes = marks.probes.iter().map(|(_, px, py)| (*px, *py));
        for (px, py) in ellipses.chain(probes) {
            (x.0, x.1, y.0, y.1) = (x.0.min(px), x.1.max(px), y.0.min(py), y.1.max(py));
        }
        for (_, sx) in &marks.sections {
            (x.0, x.1) = (x.0.min(*sx), x.1.max(*sx));
        }
        let pad = 0.05 * (x.1 - x.0).max(y.1 - y.0);
        let (height, x, y) = fitted((x.0 - pad, x.1 + pad), (y.0 - pad, y.1 + pad), 1400, CONTOUR_MARGINS, (500, 1400));
        save(&Contours { pictures: self, times, snaps, span: (x, y), height }, (1400, height), out)
    }

    /// Along-slope (`y = 0`) profiles of depth and down-slope velocity, and cross-slope profiles
    /// (through the centre of mass) of depth and cross-slope velocity, at `times`. PNG or SVG by the
    /// extension of `out`.
    pub fn profiles(&self, times: &[f64], out: &Path) -> Result<(), String> {
        let snaps = self.snapshots(times)?;
        save(&Profiles { pictures: self, times, snaps }, (1500, 1000), out)
    }

    /// An animated GIF of the depth over the run: `frames` equally spaced times, on `grid`, one
    /// colour scale (0 to the release height) for all frames, the probes and sections marked, 960
    /// pixels wide and as high as the raster's aspect asks; `progress(k, n)` before frame `k` of
    /// `n`.
    pub fn depth_gif(
        &self,
        grid: &Grid,
        frames: usize,
        out: &Path,
        progress: &mut dyn FnMut(usize, usize),
    ) -> Result<(), String> {
        let Pictures { tl, units, frame, label, title, marks } = self;
        init_fonts()?;
        let (t0, t1) = tl.span();
        let top = frame.depth(units.depth_m(1.0));
        let colour = viridis(0.0, top);
        let (height, x, y) = map_size(grid, 960);
        let root = BitMapBackend::gif(out, (960, height), 100).map_err(e)?.into_drawing_area();
        for k in 0..frames.max(1) {
            progress(k, frames.max(1));
            let t = if frames > 1 { t0 + (t1 - t0) * k as f64 / (frames - 1) as f64 } else { t1 };
            let maps = map::snapshot_maps(&tl.snapshot(t), grid, frame, units);
            root.fill(&WHITE).map_err(e)?;
            let title = format!("{title}   {}", label.show(t));
            let map = RasterMap {
                grid,
                frame,
                values: &maps.depth,
                range: (0.0, top),
                colour: &colour,
                title: &title,
                unit: "depth  [m]",
                marks,
                span: (x, y),
            };
            map.draw(&root, Pen { smooth: true })?;
            root.present().map_err(|er| format!("writing {}: {er}", out.display()))?;
        }
        Ok(())
    }
}

/// The profiles of [`Pictures::profiles`].
struct Profiles<'a> {
    pictures: &'a Pictures<'a>,
    times: &'a [f64],
    snaps: Vec<Snapshot>,
}

impl Picture for Profiles<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let Pictures { units, frame, label, .. } = self.pictures;
        let snaps = &self.snaps;
        let title = format!("{}: profiles", self.pictures.title);
        let labels: Vec<String> = self.times.iter().map(|&t| label.show(t)).collect();
        let (top, rest) = root.split_vertically(45);
        top.draw(&Text::new(title, (20, 10), ("sans-serif", 24).into_font().color(&BLACK))).map_err(e)?;
        let p = rest.split_evenly((2, 2));
        let along = |s: &Snapshot| (s.xc() - s.g(), s.xc() + s.g());
        let across = |s: &Snapshot| (-s.f(), s.f());
        let inside_x = |s: &Snapshot, x: f64, f: &dyn Fn(f64) -> f64| {
            let fl = s.at(x, 0.0);
            (fl.h > 0.0 || s.coverage(x, 0.0) >= 0.0).then(|| (frame.x_raster(units.x_m(x)), f(x)))
        };
        profile_panel(
            &p[0],
            snaps,
            &labels,
            "depth along the slope (y = 0)",
            "x  [m]",
            "depth  [m]",
            &along,
            &|s, x| inside_x(s, x, &|x| frame.depth(units.depth_m(s.at(x, 0.0).h))),
            pen,
        )?;
        profile_panel(
            &p[1],
            snaps,
            &labels,
            "down-slope velocity along the slope (y = 0)",
            "x  [m]",
            "u  [m/s]",
            &along,
            &|s, x| inside_x(s, x, &|x| units.u_m_per_s(s.velocity_extended(x, 0.0).0)),
            pen,
        )?;
        profile_panel(
            &p[2],
            snaps,
            &labels,
            "depth across the slope (through the centre of mass)",
            "y  [m]",
            "depth  [m]",
            &across,
            &|s, y| Some((frame.y0 + units.y_m(y), frame.depth(units.depth_m(s.at(s.xc(), y).h)))),
            pen,
        )?;
        profile_panel(
            &p[3],
            snaps,
            &labels,
            "cross-slope velocity across the slope (through the centre of mass)",
            "y  [m]",
            "v  [m/s]",
            &across,
            &|s, y| Some((frame.y0 + units.y_m(y), units.v_m_per_s(s.velocity_extended(s.xc(), y).1))),
            pen,
        )
    }
}
