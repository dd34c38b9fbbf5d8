//! How every picture is drawn (behind the `plot` feature): as PNG or SVG by the file's extension,
//! with lines of even width that are anti-aliased on a bitmap (an SVG viewer smooths its own),
//! tick labels as short numbers ("200", not "200.0"), and the marks of a scenario's probes and
//! sections. [`crate::plot`] and [`crate::plot_field`] draw through it.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};
use std::collections::HashMap;
use std::path::Path;

/// A picture's file format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Png,
    Svg,
}

impl Format {
    /// The format `out` asks for by its extension; another extension is an error that names both.
    pub fn of(out: &Path) -> Result<Format, String> {
        match out.extension().map(|e| e.to_string_lossy().to_ascii_lowercase()).as_deref() {
            Some("png") => Ok(Format::Png),
            Some("svg") => Ok(Format::Svg),
            _ => Err(format!(
                "{}: a picture is a .png or an .svg file: give a name ending in one of them",
                out.display()
            )),
        }
    }
}

/// How lines are drawn on the backend at hand: anti-aliased by coverage on a bitmap, as vector
/// paths in an SVG.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pen {
    pub smooth: bool,
}

/// Something that draws itself on a drawing area of any backend.
pub trait Picture {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static;
}

/// Writes `picture`, `size` pixels, to `out`: PNG or SVG by its extension, on white.
pub fn save(picture: &impl Picture, size: (u32, u32), out: &Path) -> Result<(), String> {
    let written = |e: &dyn std::fmt::Display| format!("writing {}: {e}", out.display());
    match Format::of(out)? {
        Format::Png => {
            let root = BitMapBackend::new(out, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| written(&e))?;
            picture.draw(&root, Pen { smooth: true })?;
            root.present().map_err(|e| written(&e))
        }
        Format::Svg => {
            let root = SVGBackend::new(out, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| written(&e))?;
            picture.draw(&root, Pen { smooth: false })?;
            root.present().map_err(|e| written(&e))
        }
    }
}

/// A tick label: the number as a person writes it, to 10 significant digits ("200", "0.3",
/// "-1.5e-7" as "-0.00000015").
pub fn tick(v: &f64) -> String {
    let r: f64 = format!("{v:.9e}").parse().unwrap_or(*v);
    if r == 0.0 { "0".into() } else { format!("{r}") }
}

/// A polyline of `width` pixels. On a bitmap each pixel is drawn once with the share of it the
/// line covers (its distance to the nearest segment against half the width), so the line has the
/// same width in every direction and smooth edges; in an SVG it is a path.
pub struct Line<C> {
    points: Vec<C>,
    /// The points in backend pixels to a fraction of one, when the line was placed on a chart.
    exact: Option<Vec<(f64, f64)>>,
    colour: RGBColor,
    width: f64,
    smooth: bool,
}

impl<C> Line<C> {
    /// A line through `points` (in pixels, or in the coordinates of the chart it is drawn on,
    /// where plotters rounds them to whole pixels).
    pub fn new(points: impl IntoIterator<Item = C>, colour: RGBColor, width: f64, pen: Pen) -> Self {
        Line { points: points.into_iter().collect(), exact: None, colour, width, smooth: pen.smooth }
    }
}

impl Line<(f64, f64)> {
    /// A line through `points` of the chart whose pixels `map` gives, placed to a fraction of a
    /// pixel on a bitmap (a curve drawn through whole pixels wobbles by half a pixel).
    pub fn on(
        map: &PixelMap,
        points: impl IntoIterator<Item = (f64, f64)>,
        colour: RGBColor,
        width: f64,
        pen: Pen,
    ) -> Self {
        let points: Vec<(f64, f64)> = points.into_iter().collect();
        let exact = pen.smooth.then(|| points.iter().map(|p| map.at(*p)).collect());
        Line { points, exact, colour, width, smooth: pen.smooth }
    }
}

/// A chart's map from its coordinates to backend pixels, as plotters' `Cartesian2d` makes it but
/// without the rounding to whole pixels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelMap {
    x: (f64, f64),
    y: (f64, f64),
    px: (f64, f64),
    py: (f64, f64),
}

impl PixelMap {
    pub fn of<DB: DrawingBackend>(ch: &Chart<DB>) -> Self {
        let (px, py) = ch.plotting_area().get_pixel_range();
        let (xr, yr) = (ch.x_range(), ch.y_range());
        PixelMap {
            x: (xr.start, xr.end),
            y: (yr.start, yr.end),
            px: (px.start as f64, (px.end - 1) as f64),
            py: ((py.end - 1) as f64, py.start as f64),
        }
    }

    fn at(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let lin = |v: f64, (a, b): (f64, f64), (p, q): (f64, f64)| p + (q - p) * (v - a) / (b - a);
        (lin(x, self.x, self.px), lin(y, self.y, self.py))
    }
}

impl<'a, C> PointCollection<'a, C> for &'a Line<C> {
    type Point = &'a C;
    type IntoIter = &'a [C];
    fn point_iter(self) -> &'a [C] {
        &self.points
    }
}

impl<C, DB: DrawingBackend> Drawable<DB> for Line<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        pos: I,
        backend: &mut DB,
        _: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let pts: Vec<BackendCoord> = pos.collect();
        if !self.smooth {
            return backend.draw_path(pts, &self.colour.stroke_width(self.width.round().max(1.0) as u32));
        }
        let exact = match &self.exact {
            Some(p) => p.clone(),
            None => pts.iter().map(|&(x, y)| (x as f64, y as f64)).collect(),
        };
        for (pixel, share) in coverage(&exact, self.width) {
            let BackendColor { rgb, alpha } = self.colour.to_backend_color();
            backend.draw_pixel(pixel, BackendColor { rgb, alpha: alpha * share })?;
        }
        Ok(())
    }
}

/// The pixels a polyline of `width` covers and how much of each (0..1]: for each pixel centre the
/// distance `d` to the nearest segment gives `clamp(width/2 + 1/2 − d, 0, 1)`, the share of a unit
/// pixel on the line's side of an edge at that distance.
fn coverage(pts: &[(f64, f64)], width: f64) -> HashMap<BackendCoord, f64> {
    let half = 0.5 * width;
    let reach = half + 1.0;
    let mut out: HashMap<BackendCoord, f64> = HashMap::new();
    let segments: Vec<((f64, f64), (f64, f64))> = match pts {
        [p] => vec![(*p, *p)],
        _ => pts.windows(2).map(|w| (w[0], w[1])).collect(),
    };
    for ((ax, ay), (bx, by)) in segments {
        let (dx, dy) = (bx - ax, by - ay);
        let len2 = dx * dx + dy * dy;
        let (lo_x, hi_x) = ((ax.min(bx) - reach).floor() as i32, (ax.max(bx) + reach).ceil() as i32);
        let (lo_y, hi_y) = ((ay.min(by) - reach).floor() as i32, (ay.max(by) + reach).ceil() as i32);
        for py in lo_y..=hi_y {
            for px in lo_x..=hi_x {
                let (qx, qy) = (px as f64, py as f64);
                let s = if len2 > 0.0 { (((qx - ax) * dx + (qy - ay) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
                let d = (qx - ax - s * dx).hypot(qy - ay - s * dy);
                let share = (half + 0.5 - d).clamp(0.0, 1.0);
                if share > 0.0 {
                    let e = out.entry((px, py)).or_insert(0.0);
                    *e = e.max(share);
                }
            }
        }
    }
    out
}

/// A chart with real axes, as every picture here has.
pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// The probes and sections of a scenario in the raster frame [m]: each probe `(name, x, y)`, each
/// section `(name, x)`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Marks {
    pub probes: Vec<(String, f64, f64)>,
    pub sections: Vec<(String, f64)>,
}

impl Marks {
    /// Draws the marks on a chart of the plane: a section as a dashed line across the chart with
    /// its name at the top, a probe as a black-rimmed white diamond with its name beside it. Marks
    /// outside the chart's ranges are left out.
    pub fn draw<DB: DrawingBackend>(&self, ch: &mut Chart<DB>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let (xr, yr) = (ch.x_range(), ch.y_range());
        let map = PixelMap::of(ch);
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let ink = RGBColor(40, 40, 40);
        let font = ("sans-serif", 14).into_font().color(&ink);
        for (name, x) in self.sections.iter().filter(|(_, x)| xr.contains(x)) {
            let (lo, hi) = (yr.start, yr.end);
            let dash = (hi - lo) / 60.0;
            let dashes = (0..30).map(|k| {
                let a = lo + 2.0 * k as f64 * dash;
                Line::on(&map, [(*x, a), (*x, (a + dash).min(hi))], ink, 1.5, pen)
            });
            ch.draw_series(dashes).map_err(e)?;
            let label = EmptyElement::at((*x, hi)) + Text::new(name.clone(), (5, 3), font.clone());
            ch.draw_series(std::iter::once(label)).map_err(e)?;
        }
        for (name, x, y) in self.probes.iter().filter(|(_, x, y)| xr.contains(x) && yr.contains(y)) {
            let diamond = |size: i32, style: ShapeStyle| {
                EmptyElement::at((*x, *y)) + Polygon::new(vec![(0, -size), (size, 0), (0, size), (-size, 0)], style)
            };
            ch.draw_series([diamond(7, ink.filled()), diamond(5, WHITE.filled())]).map_err(e)?;
            ch.draw_series(std::iter::once(
                EmptyElement::at((*x, *y)) + Text::new(name.clone(), (10, -16), font.clone()),
            ))
            .map_err(e)?;
        }
        Ok(())
    }
}

/// The picture height, for a `width` wide picture whose plotting area is `width − margin_w`
/// wide and `height − margin_h` high, that shows `x` and `y` at equal scales, kept within
/// `bounds`; and the spans to show, widened about their centres where the bounds did not allow it
/// (so the plane is never distorted and a raster fills its picture).
pub fn fitted(
    x: (f64, f64),
    y: (f64, f64),
    width: u32,
    (margin_w, margin_h): (u32, u32),
    bounds: (u32, u32),
) -> (u32, (f64, f64), (f64, f64)) {
    let (dx, dy) = (x.1 - x.0, y.1 - y.0);
    let plot_w = width.saturating_sub(margin_w).max(1) as f64;
    let want = (plot_w * dy / dx).round() as u32 + margin_h;
    let height = want.clamp(bounds.0, bounds.1);
    let plot_h = height.saturating_sub(margin_h).max(1) as f64;
    let (x, y) = if dx / dy > plot_w / plot_h {
        let m = 0.5 * (y.0 + y.1);
        let half = 0.5 * dx * plot_h / plot_w;
        (x, (m - half, m + half))
    } else {
        let m = 0.5 * (x.0 + x.1);
        let half = 0.5 * dy * plot_w / plot_h;
        ((m - half, m + half), y)
    };
    (height, x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::of(Path::new("a/b.PNG")), Ok(Format::Png));
        assert_eq!(Format::of(Path::new("b.svg")), Ok(Format::Svg));
        let e = Format::of(Path::new("b.jpg")).unwrap_err();
        assert!(e.contains("b.jpg") && e.contains(".png or an .svg"), "{e}");
    }

    #[test]
    fn tick_labels_are_short_numbers() {
        let cases = [
            (200.0, "200"),
            (-150.0, "-150"),
            (0.1 + 0.2, "0.3"),
            (-0.0, "0"),
            (2.5e-7, "0.00000025"),
            (1e6, "1000000"),
        ];
        for (v, want) in cases {
            assert_eq!(tick(&v), want);
        }
    }

    /// A line's width is the same in every direction: the covered area per unit length of a long
    /// straight line is its width (to a few per cent), horizontal, vertical or diagonal, and its
    /// edge pixels are partly covered (anti-aliased).
    #[test]
    fn lines_have_even_width_in_every_direction_and_soft_edges() {
        for width in [1.0, 2.0, 3.0] {
            for angle in [0.0f64, 15.0, 30.0, 45.0, 60.0, 90.0, 123.0] {
                let (c, s) = (angle.to_radians().cos(), angle.to_radians().sin());
                let len = 400.0;
                let a = (500.0, 500.0);
                let b = ((500.0 + len * c).round(), (500.0 + len * s).round());
                let cover = coverage(&[a, b], width);
                let area: f64 = cover.values().sum();
                let true_len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
                let per_length = (area - width * width) / true_len;
                // Sampled on the pixel lattice, the share per length varies with the line's phase
                // against it: by up to 12 % for a 1 px line, a few per cent from 2 px on.
                let tolerance = if width < 2.0 { 0.13 } else { 0.05 };
                assert!((per_length / width - 1.0).abs() < tolerance, "width {width}, angle {angle}: {per_length}");
                if angle % 90.0 != 0.0 {
                    assert!(cover.values().any(|&v| v > 0.05 && v < 0.95), "no partial pixels at {angle}°");
                }
            }
        }
    }

    #[test]
    fn a_fitted_picture_shows_the_raster_and_nothing_else_when_the_bounds_allow() {
        // The dam raster: 1875 m x 355 m; a 1400 px picture with 225 + 110 px of margins.
        let (h, x, y) = fitted((-107.5, 1767.5), (-177.5, 177.5), 1400, (225, 110), (300, 1400));
        assert_eq!(h, 110 + (1175.0f64 * 355.0 / 1875.0).round() as u32);
        // The height is whole pixels: one span is widened by at most a pixel at each side.
        let px = 1875.0 / 1175.0;
        assert!((x.0 + 107.5).abs() < 1.5 * px && (x.1 - 1767.5).abs() < 1.5 * px, "{x:?}");
        assert!((y.0 + 177.5).abs() < 1.5 * px && (y.1 - 177.5).abs() < 1.5 * px, "{y:?}");
        // A very long raster hits the lower bound: y is widened, x kept.
        let (h, x, y) = fitted((0.0, 10_000.0), (-10.0, 10.0), 1400, (225, 110), (300, 1400));
        assert_eq!((h, x), (300, (0.0, 10_000.0)));
        assert!(((y.1 - y.0) / 10_000.0 - 190.0 / 1175.0).abs() < 1e-12);
    }
}
