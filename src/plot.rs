//! Charts of a scenario (behind the `plot` feature): the time series of g, f, x_c, u_c and the
//! phase diagrams g–g', f–f' of the paper's Figs. 4–12, for every case of a `[sweep]`.
//!
//! Text is drawn with plotters' pure-Rust `ab_glyph` path from DejaVu Sans (the machine's
//! fonts-dejavu-core); nothing here is used by the physics.

use crate::model::{F, FD, G, GD, UC, XC};
use crate::outputs::Record;
use crate::picture::{Chart, Line, Pen, Picture, PixelMap, save, tick};
use crate::runner;
use crate::scenario::Scenario;
use crate::simulation::{Budget, Event, EventKind};
use plotters::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// Where the font is looked for (first found wins); `AVALANCHE_FONT` overrides.
pub const FONT_PATHS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
    "/usr/local/share/fonts/DejaVuSans.ttf",
];

static FONTS: OnceLock<Result<(), String>> = OnceLock::new();

/// Registers DejaVu Sans as plotters' "sans-serif" (once per process).
pub fn init_fonts() -> Result<(), String> {
    FONTS
        .get_or_init(|| {
            let env = std::env::var("AVALANCHE_FONT").ok();
            let candidates: Vec<String> = env.into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
            for p in &candidates {
                if let Ok(bytes) = std::fs::read(p) {
                    let bytes: &'static [u8] = Box::leak(bytes.into_boxed_slice());
                    for style in [FontStyle::Normal, FontStyle::Bold, FontStyle::Italic, FontStyle::Oblique] {
                        plotters::style::register_font("sans-serif", style, bytes)
                            .map_err(|_| format!("{p}: not a usable TrueType font"))?;
                    }
                    return Ok(());
                }
            }
            Err(format!(
                "no font for the chart text: install fonts-dejavu-core (looked in {}) or set AVALANCHE_FONT to a .ttf file",
                candidates.join(", ")
            ))
        })
        .clone()
}

/// A palette that stays readable on white (Tableau 10).
pub const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// One case of a scenario, run: its label (the swept value), records and events.
#[derive(Debug, Clone)]
pub struct Case {
    pub label: String,
    pub records: Vec<Record>,
    pub events: Vec<Event>,
}

/// Runs every case of `s` (its `[sweep]`, or the scenario itself), each within `budget`.
pub fn run_cases(s: &Scenario, budget: &Budget) -> Result<Vec<Case>, String> {
    let mut out = Vec::new();
    for k in 0..s.cases() {
        let c = s.case(k).map_err(|e| e.to_string())?;
        let label = match &s.sweep {
            Some(sw) => {
                let v = sw.values[k].0;
                format!(
                    "{} = {}",
                    pretty_param(&sw.parameter),
                    if v.is_infinite() { "inf".into() } else { format!("{v}") }
                )
            }
            None => c.name.clone(),
        };
        let mut records = Vec::new();
        let summary = runner::run_within(
            &c,
            runner::Follow::Pile,
            budget,
            |r: &Record| -> Result<(), String> {
                records.push(*r);
                Ok(())
            },
            |_| {},
        )
        .map_err(|e| format!("{}: {e}", c.name))?;
        out.push(Case { label, records, events: summary.events });
    }
    Ok(out)
}

/// A parameter's name as the paper writes it.
pub fn pretty_param(p: &str) -> String {
    let key = p.rsplit('.').next().unwrap_or(p);
    match key {
        "eps_x" => "ε_x".into(),
        "eps_xy" => "ε_xy".into(),
        "xi" => "Ξ".into(),
        "zeta_deg" => "ζ [°]".into(),
        "phi_deg" => "φ [°]".into(),
        "delta_front_deg" => "δ_front [°]".into(),
        "delta_rear_deg" => "δ_rear [°]".into(),
        "u0" => "u0".into(),
        other => other.to_string(),
    }
}

/// The parameters of a scenario in one line (the swept one says "varied").
pub fn parameter_line(s: &Scenario) -> String {
    let p = &s.params;
    let t = &p.tunables;
    let swept = s.sweep.as_ref().map(|w| w.parameter.rsplit('.').next().unwrap_or("").to_string()).unwrap_or_default();
    let v = |key: &str, text: String| {
        if swept == key { format!("{} varied", pretty_param(key).split(' ').next().unwrap_or(key)) } else { text }
    };
    let xi = if t.xi.is_infinite() { "∞".to_string() } else { format!("{}", t.xi) };
    [
        v("eps_x", format!("ε_x = {}", p.eps_x)),
        v("eps_xy", format!("ε_xy = {}", p.eps_xy)),
        v("xi", format!("Ξ = {xi}")),
        v("zeta_deg", format!("ζ = {:.0}°", t.zeta.to_degrees())),
        format!("φ = {:.0}°", p.phi.to_degrees()),
        v("delta_front_deg", format!("δ_front = {:.0}°", t.delta_front.to_degrees())),
        v("delta_rear_deg", format!("δ_rear = {:.0}°", t.delta_rear.to_degrees())),
    ]
    .join(", ")
}

/// A drawing area of any backend.
pub(crate) type Area<DB> = DrawingArea<DB, plotters::coord::Shift>;

pub(crate) fn e<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// A line chart on `area` in the house style: the title, the axes over `x` and `y` with their
/// labels (numbers as [`tick`] writes them), a light mesh.
pub(crate) fn line_chart<'a, DB: DrawingBackend>(
    area: &'a Area<DB>,
    title: &str,
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    xlabel: &str,
    ylabel: &str,
) -> Result<Chart<'a, DB>, String>
where
    DB::ErrorType: 'static,
{
    let mut ch = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(42)
        .y_label_area_size(65)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(e)?;
    ch.configure_mesh()
        .x_desc(xlabel)
        .y_desc(ylabel)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    Ok(ch)
}

/// Draws `points` as the `i`-th line of a chart (its palette colour), under `label` in the legend
/// when one is given; the colour.
pub(crate) fn line<DB: DrawingBackend>(
    ch: &mut Chart<DB>,
    i: usize,
    points: impl IntoIterator<Item = (f64, f64)>,
    label: Option<String>,
    pen: Pen,
) -> Result<RGBColor, String>
where
    DB::ErrorType: 'static,
{
    let col = PALETTE[i % PALETTE.len()];
    let map = PixelMap::of(ch);
    let s = ch.draw_series(std::iter::once(Line::on(&map, points, col, 2.0, pen))).map_err(e)?;
    if let Some(label) = label {
        s.label(label).legend(move |(x, y)| Line::new([(x, y), (x + 20, y)], col, 3.0, pen));
    }
    Ok(col)
}

/// The legend of a chart's labelled lines at `position`.
pub(crate) fn legend<'a, DB: DrawingBackend + 'a>(
    ch: &mut Chart<'a, DB>,
    position: SeriesLabelPosition,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(position)
        .draw()
        .map_err(e)
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// One panel: y(x) for every case.
#[allow(clippy::too_many_arguments)]
fn panel<DB: DrawingBackend>(
    area: &Area<DB>,
    cases: &[Case],
    title: &str,
    xlabel: &str,
    ylabel: &str,
    fx: &dyn Fn(&Record) -> f64,
    fy: &dyn Fn(&Record) -> f64,
    legend: bool,
    pen: Pen,
) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(cases.iter().flat_map(|c| c.records.iter().map(fx)));
    let (y0, y1) = range(cases.iter().flat_map(|c| c.records.iter().map(fy)));
    let mut ch = line_chart(area, title, (x0, x1), (y0, y1), xlabel, ylabel)?;
    for (i, c) in cases.iter().enumerate() {
        let col = line(&mut ch, i, c.records.iter().map(|r| (fx(r), fy(r))), legend.then(|| c.label.clone()), pen)?;
        // Mark the down-slope switches (into stick, contract, ...) on the curve.
        for ev in &c.events {
            if let EventKind::XSwitch { .. } = ev.kind
                && let Some(r) = c.records.iter().min_by(|a, b| (a.t - ev.t).abs().total_cmp(&(b.t - ev.t).abs()))
            {
                ch.draw_series(std::iter::once(Circle::new((fx(r), fy(r)), 4, col.filled()))).map_err(e)?;
            }
        }
    }
    if legend {
        self::legend(&mut ch, SeriesLabelPosition::UpperLeft)?;
    }
    Ok(())
}

/// The chart of a scenario: time series of g, f, x_c, u_c and the phase diagrams g–g', f–f',
/// every case of its sweep, parameters in the title; each case run within `budget`. PNG or SVG by
/// the extension of `out`.
pub fn plot_scenario(s: &Scenario, title: &str, out: &Path, budget: &Budget) -> Result<(), String> {
    check_picture_path(out)?;
    init_fonts()?;
    let cases = run_cases(s, budget)?;
    plot_cases(&cases, &format!("{title}\n{}", parameter_line(s)), out)
}

/// Checks that `out` names a picture file that can be written: not a directory, ending in `.png`
/// or `.svg`, in a directory that exists.
pub fn check_picture_path(out: &Path) -> Result<(), String> {
    if out.is_dir() {
        return Err(format!(
            "{} is a directory: give the picture file to write, e.g. {}",
            out.display(),
            out.join("plot.png").display()
        ));
    }
    crate::picture::Format::of(out)?;
    match out.parent() {
        Some(d) if !d.as_os_str().is_empty() && !d.is_dir() => {
            Err(format!("{}: the directory {} does not exist", out.display(), d.display()))
        }
        _ => Ok(()),
    }
}

/// The six panels of [`plot_cases`].
struct CasesChart<'a> {
    cases: &'a [Case],
    title: &'a str,
}

impl Picture for CasesChart<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &Area<DB>, pen: Pen) -> Result<(), String>
    where
        DB::ErrorType: 'static,
    {
        let cases = self.cases;
        let mut lines = self.title.lines();
        let head = lines.next().unwrap_or("");
        let sub: Vec<&str> = lines.collect();
        let (top, rest) = root.split_vertically(if sub.is_empty() { 50 } else { 80 });
        top.draw(&Text::new(head.to_string(), (20, 10), ("sans-serif", 28).into_font().color(&BLACK))).map_err(e)?;
        for (i, l) in sub.iter().enumerate() {
            top.draw(&Text::new(l.to_string(), (20, 44 + 22 * i as i32), ("sans-serif", 18).into_font().color(&BLACK)))
                .map_err(e)?;
        }
        let areas = rest.split_evenly((3, 2));
        let t = |r: &Record| r.t;
        let tl = "t  [dimensionless, unit √(L_x/g)]";
        panel(
            &areas[0],
            cases,
            "phase diagram g – g'",
            "g'  [dimensionless, unit √(g L_x)]",
            "g  [dimensionless, unit L_x]",
            &|r| r.y[GD],
            &|r| r.y[G],
            true,
            pen,
        )?;
        panel(
            &areas[1],
            cases,
            "phase diagram f – f'",
            "f'  [dimensionless, unit L_y/√(L_x/g)]",
            "f  [dimensionless, unit L_y]",
            &|r| r.y[FD],
            &|r| r.y[F],
            false,
            pen,
        )?;
        let g = |r: &Record| r.y[G];
        let f = |r: &Record| r.y[F];
        let xc = |r: &Record| r.y[XC];
        let uc = |r: &Record| r.y[UC];
        panel(&areas[2], cases, "down-slope semi-axis g(t)", tl, "g  [dimensionless, unit L_x]", &t, &g, false, pen)?;
        panel(&areas[3], cases, "cross-slope semi-axis f(t)", tl, "f  [dimensionless, unit L_y]", &t, &f, false, pen)?;
        panel(&areas[4], cases, "centre position x_c(t)", tl, "x_c  [dimensionless, unit L_x]", &t, &xc, false, pen)?;
        panel(&areas[5], cases, "centre speed u_c(t)", tl, "u_c  [dimensionless, unit √(g L_x)]", &t, &uc, false, pen)
    }
}

/// Draws already-run cases (see [`plot_scenario`]).
pub fn plot_cases(cases: &[Case], title: &str, out: &Path) -> Result<(), String> {
    check_picture_path(out)?;
    init_fonts()?;
    save(&CasesChart { cases, title }, (1500, 1500), out)
}

/// The paper's figures: which example files make which figure.
pub const FIGURES: &[(&str, &str, &[&str])] = &[
    ("fig04", "Fig. 4: ζ = 40°, ε_x varied", &["fig04_eps_xy_1", "fig04_eps_xy_0.5"]),
    ("fig05", "Fig. 5: ζ = 60°, ε_x varied", &["fig05_eps_xy_1", "fig05_eps_xy_0.5"]),
    (
        "fig06",
        "Fig. 6: time histories, ε_x varied",
        &["fig06_zeta_60_eps_xy_1", "fig06_zeta_60_eps_xy_0.5", "fig06_zeta_40_eps_xy_1", "fig06_zeta_40_eps_xy_0.5"],
    ),
    ("fig07", "Fig. 7: ε_x = 0.2, ζ varied", &["fig07_eps_xy_1", "fig07_eps_xy_0.5"]),
    ("fig08", "Fig. 8: ε_x = 0.5, ζ varied", &["fig08_eps_xy_1", "fig08_eps_xy_0.5"]),
    (
        "fig09",
        "Fig. 9: time histories, ζ varied",
        &[
            "fig09_eps_x_0.2_eps_xy_1",
            "fig09_eps_x_0.2_eps_xy_0.5",
            "fig09_eps_x_0.5_eps_xy_1",
            "fig09_eps_x_0.5_eps_xy_0.5",
        ],
    ),
    ("fig10", "Fig. 10: Δδ and Ξ varied", &["fig10_delta_delta", "fig10_xi"]),
    (
        "fig11",
        "Fig. 11: time histories, Δδ and Ξ varied",
        &["fig11_delta_delta_eps_xy_1", "fig11_delta_delta_eps_xy_0.5", "fig11_xi_eps_xy_1", "fig11_xi_eps_xy_0.5"],
    ),
    ("fig12", "Fig. 12: Ξ varied", &["fig12_xi_eps_xy_0.5", "fig12_xi_eps_xy_1"]),
];

/// Regenerates every figure from `examples` into `out` (one PNG per example file); returns the
/// files written.
pub fn figures(examples: &Path, out: &Path, mut progress: impl FnMut(&str)) -> Result<Vec<std::path::PathBuf>, String> {
    init_fonts()?;
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let mut outputs = crate::files::Outputs::new();
    for (_, title, files) in FIGURES {
        for f in *files {
            let src = examples.join(format!("{f}.toml"));
            let s = Scenario::from_file(&src).map_err(|e| e.to_string())?;
            let png = out.join(format!("{f}.png"));
            plot_scenario(&s, title, &outputs.file(&png)?, &Budget::default())?;
            progress(&format!("{} -> {}", src.display(), png.display()));
        }
    }
    outputs.commit()
}
