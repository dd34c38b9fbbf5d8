//! The field's commands: `probe` (points and sections over time, located arrival, passage and
//! peaks), `field` (rasters at given times, peak maps, pictures) and `compare` (a flow code's
//! raster against the analytic field).

use super::progress::Progress;
use super::{SolveArgs, say, scenario_with_overrides};
use avalanche_simsol::field::Units;
use avalanche_simsol::field::compare::{self, CompareError};
use avalanche_simsol::field::history::{Peak, PointHistory, Scan, Timeline, Work};
use avalanche_simsol::field::map::{self, Extent, Frame, Grid};
use avalanche_simsol::field::section::SectionHistory;
use avalanche_simsol::files::Outputs;
use avalanche_simsol::model::table::short;
use avalanche_simsol::outputs::{Value, csv_value};
use avalanche_simsol::plot_field::{self, Marks, Pictures, TimeLabel};
use avalanche_simsol::raster::Raster;
use avalanche_simsol::runner::output_times;
use avalanche_simsol::scenario::{FieldKey, Form, Length, Scenario};
use avalanche_simsol::simulation::{Budget, Limit, SimError, Simulation};
use serde_json::json;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The raster frame of the flow codes: `--frame`, `--thickness`.
#[derive(clap::Args, Clone, Copy)]
pub struct FrameArgs {
    /// Down-slope coordinate of rasters and points: on the plane (as the model measures it), or
    /// its horizontal projection X = x cos(slope) (the flow codes' and GIS map frame).
    #[arg(long, value_enum, default_value = "plane")]
    pub frame: FrameKind,
    /// Depth measured normal to the bed (the model's h), or vertically (h / cos(slope)).
    #[arg(long, value_enum, default_value = "normal")]
    pub thickness: ThicknessKind,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FrameKind {
    Plane,
    Horizontal,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ThicknessKind {
    Normal,
    Vertical,
}

impl FrameArgs {
    pub fn projection(&self) -> map::Projection {
        match self.frame {
            FrameKind::Plane => map::Projection::Plane,
            FrameKind::Horizontal => map::Projection::Horizontal,
        }
    }

    pub fn thickness(&self) -> map::Thickness {
        match self.thickness {
            ThicknessKind::Normal => map::Thickness::Normal,
            ThicknessKind::Vertical => map::Thickness::Vertical,
        }
    }

    /// The frame of scenario `s`: its [grid] origin, these options, its slope.
    pub fn of(&self, s: &Scenario) -> Frame {
        Frame::new(s.field.x0_m, s.field.y0_m, self.projection(), self.thickness(), s.params.tunables.zeta)
    }
}

/// `--min-depth`: checked as a depth in metres.
pub fn min_depth(d: f64) -> Result<f64, String> {
    if d.is_finite() && d >= 0.0 {
        Ok(d)
    } else {
        Err(format!("--min-depth {d}: give a depth in metres >= 0 (0: every covered point counts)"))
    }
}

#[derive(clap::Args)]
pub struct ProbeArgs {
    /// Scenario file (TOML); its [[probe]] and [[section]] tables are used.
    scenario: PathBuf,
    /// Another probe at X,Y: metres from the release centre (down-slope, across) for a physical
    /// scenario, units of L_x and L_y for a dimensionless one. Repeat for more.
    #[arg(long = "at", value_name = "X,Y", allow_hyphen_values = true)]
    at: Vec<String>,
    /// Another section x = X (the same unit). Repeat for more.
    #[arg(long = "section", value_name = "X", allow_hyphen_values = true)]
    section: Vec<String>,
    /// Dimensionless CSV columns t,probe,x,y,h,u,v (and t,section,x,q,volume).
    #[arg(long)]
    dimensionless: bool,
    #[command(flatten)]
    solve: SolveArgs,
    /// Write the probes' CSV here instead of stdout.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Write the sections' CSV here (default: beside --output, as NAME_sections.csv).
    #[arg(long = "sections-out")]
    sections_out: Option<PathBuf>,
    /// Write the located summary (arrival, passage, peaks; section crossings) as JSON.
    #[arg(long)]
    summary: Option<PathBuf>,
    #[command(flatten)]
    frame: FrameArgs,
    /// Peaks and arrivals only where the depth exceeds this [m] (default 0: every covered point).
    #[arg(long = "min-depth", default_value_t = 0.0, allow_negative_numbers = true)]
    min_depth: f64,
    /// No summary on stderr.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(clap::Args)]
pub struct FieldArgs {
    /// Scenario file (TOML); its [flow] density and [grid] frame are used.
    scenario: PathBuf,
    /// Times of the depth, speed and pressure rasters, in the scenario's time unit (default:
    /// 0, t_end/4, t_end/2, 3 t_end/4, t_end).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    times: Option<Vec<f64>>,
    /// Cell size [m] (default: 1, 2 or 5 times a power of ten, at most 400 cells along the
    /// longer side of the extent).
    #[arg(long, allow_negative_numbers = true)]
    cell: Option<f64>,
    /// `auto` (the area the pile covers over the run) or XMIN,XMAX,YMIN,YMAX in metres of the
    /// raster frame.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    extent: String,
    /// Frames of the animated GIF of the depth.
    #[arg(long, default_value_t = 60, value_parser = clap::value_parser!(u32).range(1..=1000))]
    frames: u32,
    /// Rasters only, no pictures or GIF.
    #[arg(long = "no-plots")]
    no_plots: bool,
    /// The pictures as SVG instead of PNG (the animation stays a GIF).
    #[arg(long)]
    svg: bool,
    /// The rasters' format: `asc` (ESRI ASCII grid) or `tif` (GeoTIFF: 64-bit floats, deflate,
    /// georeferenced in the raster frame, metres).
    #[arg(long, value_enum, default_value = "asc")]
    format: RasterFormat,
    /// The directory to write into (made if missing).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    #[command(flatten)]
    frame: FrameArgs,
    /// Peaks and arrivals only where the depth exceeds this [m] (default 0: every covered point).
    #[arg(long = "min-depth", default_value_t = 0.0, allow_negative_numbers = true)]
    min_depth: f64,
    /// File names and units: `plain` (depth_t*, peak_depth, ..., pressure in Pa) or `avaframe`
    /// (the flow codes' NAME_pft, NAME_pfv, NAME_ppr peak files and NAME_FT_t*, NAME_FV_t*,
    /// NAME_P_t* rasters, pressure in kPa).
    #[arg(long, value_enum, default_value = "plain")]
    names: Names,
    /// No summary on stderr.
    #[arg(short, long)]
    quiet: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Names {
    Plain,
    Avaframe,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum RasterFormat {
    Asc,
    Tif,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Quantity {
    Depth,
    Speed,
    Pressure,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum PressureUnit {
    Pa,
    Kpa,
}

#[derive(clap::Args)]
pub struct CompareArgs {
    /// Scenario file (TOML); its [grid] x0_m, y0_m place the release centre in the raster.
    scenario: PathBuf,
    /// A flow code's raster (ESRI ASCII grid, metres of the raster frame: x down-slope, y
    /// across). Repeat for more, each with its --time (or all peak maps, --peak).
    #[arg(long, required = true)]
    raster: Vec<PathBuf>,
    /// The time of each raster, in the scenario's time unit, in the order of --raster.
    #[arg(long, allow_negative_numbers = true)]
    time: Vec<f64>,
    /// The rasters are peak maps over the whole run (the flow codes' pft, pfv, ppr), not the
    /// field at a time.
    #[arg(long)]
    peak: bool,
    /// What the rasters hold: depth [m, in --thickness], speed [m/s] or pressure [--pressure-unit];
    /// once for all, or once per raster.
    #[arg(long, value_enum, required = true)]
    quantity: Vec<Quantity>,
    /// The unit of a pressure raster: Pa, or kPa (the flow codes' ppr).
    #[arg(long = "pressure-unit", value_enum, default_value = "pa")]
    pressure_unit: PressureUnit,
    #[command(flatten)]
    frame: FrameArgs,
    /// Peaks only where the depth exceeds this [m] (default 0), as the flow code took them.
    #[arg(long = "min-depth", default_value_t = 0.0, allow_negative_numbers = true)]
    min_depth: f64,
    /// The difference picture, PNG or SVG by its extension (one raster only; default: beside each
    /// raster, as
    /// NAME_vs_analytic.png).
    #[arg(long)]
    png: Option<PathBuf>,
    /// Write the errors as JSON (every comparison under "comparisons"; one comparison's also at the top).
    #[arg(long)]
    json: Option<PathBuf>,
    #[command(flatten)]
    solve: SolveArgs,
    /// No summary on stderr (errors still go there).
    #[arg(short, long)]
    quiet: bool,
}

/// A solved scenario with everything the field needs.
struct Solved {
    s: Scenario,
    sim: Simulation,
    tl: Timeline,
    units: Units,
    frame: Frame,
    /// The depth a point must exceed to count as covered, normal to the bed (unit `H`).
    min_depth: f64,
}

impl Solved {
    fn new(path: &Path, args: &SolveArgs, frame: &FrameArgs, min_depth_m: f64) -> Result<Solved, String> {
        Solved::solve(scenario_with_overrides(path, args)?, args, frame, min_depth_m)
    }

    /// The run of `s`, its rasters and points in `frame`, covered where the depth (in the
    /// frame's thickness) exceeds `min_depth_m`.
    fn solve(s: Scenario, args: &SolveArgs, frame: &FrameArgs, min_depth_m: f64) -> Result<Solved, String> {
        let mut sim = Simulation::new(s.params, s.options).map_err(|e| format!("{}: {e}", s.name))?;
        sim.set_horizon(s.t_end);
        let deadline = Instant::now() + Duration::from_secs_f64(args.time_limit);
        let budget = Budget { max_steps: s.options.max_steps, deadline: Some(deadline), cancel: None };
        let tl = Timeline::record(&mut sim, s.t_end, &budget).map_err(|e| match e {
            SimError::WorkLimit { limit: Limit::Deadline, t } => format!(
                "{}: stopped at t = {t:.6} after the time limit of {} s (--time-limit): raise --time-limit, or shorten t_end",
                s.name, args.time_limit
            ),
            e => format!("{}: {e}", s.name),
        })?;
        let units = Units::new(s.params.scales, s.density);
        let frame = frame.of(&s);
        let min_depth = frame.normal_depth(min_depth_m) / units.depth_m(1.0);
        Ok(Solved { s, sim, tl, units, frame, min_depth })
    }

    fn seconds(&self) -> bool {
        self.s.form == Form::Physical
    }

    /// A time for a message, in the scenario's unit.
    fn time(&self, t: f64) -> String {
        if self.seconds() { format!("{} s", short(self.units.time_s(t))) } else { short(t) }
    }

    /// A time in the scenario's unit, for the output.
    fn time_out(&self, t: f64, dimensionless: bool) -> f64 {
        if dimensionless { t } else { self.units.time_s(t) }
    }

    /// A down-slope length of the scenario's form, dimensionless.
    fn x_of(&self, l: Length) -> f64 {
        l.x(&self.units)
    }

    fn y_of(&self, l: Length) -> f64 {
        l.y(&self.units)
    }

    /// A length given on the command line, in the scenario's length unit.
    fn length(&self, v: f64) -> Length {
        if self.seconds() { Length::Metres(v) } else { Length::Scaled(v) }
    }

    /// The scenario time `t` (its unit) as dimensionless, inside the run.
    fn run_time(&self, t: f64, flag: &str) -> Result<f64, String> {
        let d = self.s.to_dimensionless_time(t);
        if !(d >= 0.0 && d <= self.s.t_end * (1.0 + 1e-12)) {
            // Enough digits to tell the time from the end when six do not.
            let end = self.time_out(self.s.t_end, !self.seconds());
            let (given, last) = if short(t) == short(end) { (exact(t), exact(end)) } else { (short(t), short(end)) };
            let unit = if self.seconds() { " s" } else { "" };
            return Err(format!("{flag} {given}: not a time of the run, which goes from 0 to {last}{unit}"));
        }
        Ok(d.min(self.s.t_end))
    }

    fn warnings(&self) -> Vec<String> {
        self.sim.validity().warnings()
    }

    fn scan(&self) -> Result<Scan<'_>, String> {
        Scan::with_min_depth(&self.tl, self.units.eps_xy(), self.min_depth).map_err(|e| format!("{}: {e}", self.s.name))
    }
}

/// A number with every digit it needs to be read back the same, in the shorter of the plain and
/// the exponent notation.
fn exact(v: f64) -> String {
    let (plain, exp) = (format!("{v}"), format!("{v:e}"));
    if exp.len() < plain.len() { exp } else { plain }
}

/// Numbers `A,B,...` of a flag, each finite.
fn numbers(text: &str, n: usize, flag: &str, what: &str) -> Result<Vec<f64>, String> {
    let v: Vec<f64> = text.split(',').filter_map(|w| w.trim().parse::<f64>().ok()).collect();
    if v.len() != n || text.split(',').count() != n || !v.iter().all(|x| x.is_finite()) {
        return Err(format!("{flag} `{text}`: give {what} as {n} finite numbers separated by commas"));
    }
    Ok(v)
}

/// The output `path` of a command, opened under its temporary name in `files`.
fn create(path: &Path, files: &mut Outputs) -> Result<BufWriter<std::fs::File>, String> {
    std::fs::File::create(files.file(path)?)
        .map(BufWriter::new)
        .map_err(|e| format!("cannot create {}: {e}", path.display()))
}

fn real(v: f64) -> String {
    csv_value(Value::Real(v))
}

/// A peak as JSON, or null.
fn peak_json(p: Option<Peak>, value: &dyn Fn(f64) -> f64, time: &dyn Fn(f64) -> f64) -> serde_json::Value {
    p.map_or(serde_json::Value::Null, |p| json!({ "value": value(p.value), "time": time(p.t) }))
}

pub fn probe(args: &ProbeArgs) -> Result<(), String> {
    let run = Solved::new(&args.scenario, &args.solve, &args.frame, min_depth(args.min_depth)?)?;
    let s = &run.s;
    let dimless = args.dimensionless;
    let key_x = if run.seconds() { "x_m" } else { "x" };
    let key_y = if run.seconds() { "y_m" } else { "y" };
    let mut probes: Vec<(String, f64, f64)> =
        s.field.probes.iter().map(|p| (p.name.clone(), run.x_of(p.x), run.y_of(p.y))).collect();
    for (k, at) in args.at.iter().enumerate() {
        let v = numbers(at, 2, "--at", "a probe's X,Y")?;
        for (key, val) in [(key_x, v[0]), (key_y, v[1])] {
            FieldKey::of("probe", key).expect("a probe key").check(val).map_err(|e| format!("--at {at}: {e}"))?;
        }
        // In the frame: a horizontal distance with --frame horizontal.
        let x = run.frame.plane_of(v[0]);
        probes.push((format!("at{k}"), run.x_of(run.length(x)), run.y_of(run.length(v[1]))));
    }
    let mut sections: Vec<(String, f64)> = s.field.sections.iter().map(|c| (c.name.clone(), run.x_of(c.x))).collect();
    for (k, at) in args.section.iter().enumerate() {
        let v = numbers(at, 1, "--section", "a section's X")?;
        FieldKey::of("section", key_x)
            .expect("a section key")
            .check(v[0])
            .map_err(|e| format!("--section {at}: {e}"))?;
        sections.push((format!("section{k}"), run.x_of(run.length(run.frame.plane_of(v[0])))));
    }
    let sections_out = match (&args.sections_out, &args.output) {
        (Some(p), _) => Some(p.clone()),
        (None, Some(o)) => {
            let stem = o.file_stem().map_or("probes".into(), |s| s.to_string_lossy().into_owned());
            Some(o.with_file_name(format!("{stem}_sections.csv")))
        }
        (None, None) => None,
    };
    let scan = run.scan()?;
    let mut work = Work::default();
    let histories: Vec<PointHistory> = probes.iter().map(|(_, x, y)| scan.analyse(*x, *y, &mut work)).collect();
    let passes: Vec<SectionHistory> = sections.iter().map(|(_, x)| SectionHistory::new(&scan, *x, &mut work)).collect();
    let u = &run.units;
    let times: Vec<f64> = output_times(s.t_end, s.output_dt).collect();

    let mut files = Outputs::new();
    let out: Box<dyn Write> = match &args.output {
        Some(p) => Box::new(create(p, &mut files)?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = BufWriter::new(out);
    let io = |e: std::io::Error| format!("writing the probes' CSV: {e}");
    if dimless {
        writeln!(w, "t,probe,x,y,h,u,v").map_err(io)?;
    } else {
        writeln!(w, "time_s,probe,name,x_m,y_m,depth_m,u_m_per_s,v_m_per_s,speed_m_per_s,pressure_pa").map_err(io)?;
    }
    for &t in &times {
        let snap = run.tl.snapshot(t);
        for (k, (name, x, y)) in probes.iter().enumerate() {
            let f = snap.at(*x, *y);
            let line = if dimless {
                format!("{},{k},{},{},{},{},{}", real(t), real(*x), real(*y), real(f.h), real(f.u), real(f.v))
            } else {
                let sq = f.u * f.u + (u.eps_xy() * f.v).powi(2);
                format!(
                    "{},{k},{name},{},{},{},{},{},{},{}",
                    real(u.time_s(t)),
                    real(run.frame.along(u.x_m(*x))),
                    real(u.y_m(*y)),
                    real(run.frame.depth(u.depth_m(f.h))),
                    real(u.u_m_per_s(f.u)),
                    real(u.v_m_per_s(f.v)),
                    real(u.speed_m_per_s(sq)),
                    real(u.pressure_pa(sq))
                )
            };
            writeln!(w, "{line}").map_err(io)?;
        }
    }
    // The sections' CSV: to its file, or on stdout after the probes' and an empty line. The
    // probes' go out first, also when the sections' file is the same stream (/dev/stdout).
    w.flush().map_err(io)?;
    if !sections.is_empty() {
        let mut file;
        let (w, place): (&mut dyn Write, String) = match &sections_out {
            Some(path) => {
                file = create(path, &mut files)?;
                (&mut file, path.display().to_string())
            }
            None => {
                writeln!(w).map_err(io)?;
                (&mut w, "stdout".into())
            }
        };
        let io = |e: std::io::Error| format!("writing the sections' CSV to {place}: {e}");
        if dimless {
            writeln!(w, "t,section,x,q,volume").map_err(io)?;
        } else {
            writeln!(w, "time_s,section,name,x_m,flux_m3_per_s,volume_m3").map_err(io)?;
        }
        for &t in &times {
            for (k, ((name, x), h)) in sections.iter().zip(&passes).enumerate() {
                let (q, v) = (h.flux(&run.tl, t), h.volume(&run.tl, t));
                let line = if dimless {
                    format!("{},{k},{},{},{}", real(t), real(*x), real(q), real(v))
                } else {
                    format!(
                        "{},{k},{name},{},{},{}",
                        real(u.time_s(t)),
                        real(run.frame.along(u.x_m(*x))),
                        real(u.flux_m3_per_s(q)),
                        real(u.volume_m3(v))
                    )
                };
                writeln!(w, "{line}").map_err(io)?;
            }
        }
        w.flush().map_err(io)?;
    }
    w.flush().map_err(io)?;

    // The located summary, in the output's units.
    let time = |t: f64| run.time_out(t, dimless);
    let depth = |h: f64| if dimless { h } else { run.frame.depth(u.depth_m(h)) };
    let speed = |sq: f64| if dimless { sq.sqrt() } else { u.speed_m_per_s(sq) };
    let pressure = |sq: f64| if dimless { sq } else { u.pressure_pa(sq) };
    let volume = |v: f64| if dimless { v } else { u.volume_m3(v) };
    let (tu, lu) = if dimless { ("", "") } else { (" s", " m") };
    let total = volume(std::f64::consts::FRAC_PI_2);
    if !args.quiet {
        say(format_args!("scenario: {} ({} form), density {} kg/m3", s.name, s.form.name(), short(u.density)));
        for (k, ((name, x, y), h)) in probes.iter().zip(&histories).enumerate() {
            let (px, py) = if dimless { (*x, *y) } else { (run.frame.along(u.x_m(*x)), u.y_m(*y)) };
            let at = format!("probe {k} `{name}` at x = {}{lu}, y = {}{lu}", short(px), short(py));
            let Some(a) = h.arrival else {
                say(format_args!("{at}: never reached"));
                continue;
            };
            let end = match h.passage_end {
                Some(e) => format!("passage end {}{tu}", short(time(e))),
                None => format!("still covered at the end ({}{tu})", short(time(s.t_end))),
            };
            let pk = |p: Option<Peak>, f: &dyn Fn(f64) -> f64, unit: &str| {
                p.map_or("-".into(), |p| format!("{}{unit} at {}{tu}", short(f(p.value)), short(time(p.t))))
            };
            let (du, su, pu) = if dimless { ("", "", "") } else { (" m", " m/s", " Pa") };
            say(format_args!(
                "{at}: arrival {}{tu}, {end}, {} passage(s); peak depth {}, peak speed {}, peak pressure {}",
                short(time(a)),
                h.passages,
                pk(h.depth, &depth, du),
                pk(h.speed_sq, &speed, su),
                pk(h.speed_sq, &pressure, pu)
            ));
        }
        for (k, ((name, x), h)) in sections.iter().zip(&passes).enumerate() {
            let px = if dimless { *x } else { run.frame.along(u.x_m(*x)) };
            let at = format!("section {k} `{name}` at x = {}{lu}", short(px));
            let Some(first) = h.first else {
                say(format_args!("{at}: no material crosses it"));
                continue;
            };
            let last = match h.last {
                Some(l) => format!("last material crosses at {}{tu}", short(time(l))),
                None => format!("material still on it at the end ({}{tu})", short(time(s.t_end))),
            };
            let vu = if dimless { "" } else { " m3" };
            say(format_args!(
                "{at}: first material at {}{tu}, {last}; volume passed {}{vu} of {}{vu}",
                short(time(first)),
                short(volume(h.total)),
                short(total)
            ));
        }
        for wn in run.warnings() {
            say(format_args!("warning: {wn}"));
        }
    }
    if let Some(path) = &args.summary {
        let probes_json: Vec<serde_json::Value> = probes
            .iter()
            .zip(&histories)
            .enumerate()
            .map(|(k, ((name, x, y), h))| {
                json!({
                    "probe": k,
                    "name": name,
                    "x": if dimless { *x } else { run.frame.along(u.x_m(*x)) },
                    "y": if dimless { *y } else { u.y_m(*y) },
                    "arrival": h.arrival.map(time),
                    "passage_end": h.passage_end.map(time),
                    "covered_at_end": h.covered_at_end,
                    "passages": h.passages,
                    "peak_depth": peak_json(h.depth, &depth, &time),
                    "peak_speed": peak_json(h.speed_sq, &speed, &time),
                    "peak_pressure": peak_json(h.speed_sq, &pressure, &time),
                })
            })
            .collect();
        let sections_json: Vec<serde_json::Value> = sections
            .iter()
            .zip(&passes)
            .enumerate()
            .map(|(k, ((name, x), h))| {
                json!({
                    "section": k,
                    "name": name,
                    "x": if dimless { *x } else { run.frame.along(u.x_m(*x)) },
                    "first": h.first.map(time),
                    "last": h.last.map(time),
                    "covered_at_end": h.covered_at_end,
                    "volume_passed": volume(h.total),
                    "volume_total": total,
                })
            })
            .collect();
        let units = if dimless {
            json!({ "time": "sqrt(L_x/g)", "length": "L_x (x), L_y (y)", "depth": "H", "speed": "sqrt(g L_x)",
                    "pressure": "rho g L_x", "volume": "H L_x L_y" })
        } else {
            json!({ "time": "s", "length": "m", "depth": "m", "speed": "m/s", "pressure": "Pa", "volume": "m3" })
        };
        let doc = json!({
            "scenario": s.name,
            "form": if dimless { "dimensionless" } else { "physical" },
            "units": units,
            "density_kg_per_m3": u.density,
            "t_end": time(s.t_end),
            "valid": run.warnings().is_empty(),
            "warnings": run.warnings(),
            "probes": probes_json,
            "sections": sections_json,
        });
        let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
        std::fs::write(files.file(path)?, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    files.commit()?;
    Ok(())
}

/// The extent of `--extent`: `None` for auto.
pub fn explicit_extent(extent: &str) -> Result<Option<Extent>, String> {
    if extent == "auto" {
        return Ok(None);
    }
    let v = numbers(extent, 4, "--extent", "auto or XMIN,XMAX,YMIN,YMAX")?;
    Ok(Some(Extent { xmin: v[0], xmax: v[1], ymin: v[2], ymax: v[3] }))
}

/// The raster grid of the field command: the extent (auto: the area the pile covers) covered by
/// cells; an error names the flags given.
pub fn field_grid(ext: &Extent, cell: Option<f64>, frame: &Frame, extent: &str) -> Result<Grid, String> {
    let flags = match cell {
        Some(c) => format!("--cell {} --extent {extent}", exact(c)),
        None => format!("--extent {extent}"),
    };
    let cell = cell.unwrap_or_else(|| map::auto_cell(ext, 400.0));
    Grid::covering(ext, cell, frame).map_err(|e| format!("{flags}: {e}"))
}

/// Refuses, before any work, an output file that cannot be written as asked: a directory, a
/// directory that does not exist, or a name without the extension of its format.
pub fn output_file(flag: &str, path: &Path, ext: Option<&str>) -> Result<(), String> {
    let shown = path.display();
    let name = ext.map_or("a file name".into(), |e| format!("a file name ending in .{e}"));
    if path.is_dir() {
        return Err(format!("{flag} {shown}: it is a directory: give {name}"));
    }
    if let Some(ext) = ext
        && !path.extension().is_some_and(|e| e.eq_ignore_ascii_case(ext))
    {
        return Err(format!("{flag} {shown}: give {name}"));
    }
    match path.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => {
            Err(format!("{flag} {shown}: the directory {} does not exist: create it first", dir.display()))
        }
        _ => Ok(()),
    }
}

/// The probes and sections of `s` as its pictures mark them, in the raster frame `frame` [m].
pub(super) fn marks_of(s: &Scenario, frame: &Frame) -> Marks {
    let u = Units::new(s.params.scales, s.density);
    Marks {
        probes: s
            .field
            .probes
            .iter()
            .map(|p| (p.name.clone(), frame.x_raster(u.x_m(p.x.x(&u))), frame.y0 + u.y_m(p.y.y(&u))))
            .collect(),
        sections: s.field.sections.iter().map(|c| (c.name.clone(), frame.x_raster(u.x_m(c.x.x(&u))))).collect(),
    }
}

/// `what` in `dir`, for a time label of a file name.
fn time_tag(run: &Solved, t: f64) -> String {
    if run.seconds() { format!("t{}s", short(run.units.time_s(t))) } else { format!("t{}", short(t)) }
}

pub fn field(args: &FieldArgs) -> Result<(), String> {
    if let Some(c) = args.cell
        && !(c.is_finite() && c > 0.0)
    {
        return Err(format!("--cell {c}: give the cell size as a positive length in metres"));
    }
    let min_depth_m = min_depth(args.min_depth)?;
    let mut progress = Progress::new(args.quiet);
    let scenario = scenario_with_overrides(&args.scenario, &args.solve)?;
    let frame = args.frame.of(&scenario);
    // A given extent is checked before any work; the automatic one needs the run.
    let given = explicit_extent(&args.extent)?;
    let early = given.map(|ext| field_grid(&ext, args.cell, &frame, &args.extent)).transpose()?;
    let run = Solved::solve(scenario, &args.solve, &args.frame, min_depth_m)?;
    let s = &run.s;
    let times: Vec<f64> = match &args.times {
        Some(ts) => ts.iter().map(|&t| run.run_time(t, "--times")).collect::<Result<_, _>>()?,
        None => (0..=4).map(|k| s.t_end * k as f64 / 4.0).collect(),
    };
    let scan = run.scan()?;
    let grid = match early {
        Some(g) => g,
        None => field_grid(&map::footprint_extent(&scan, &run.units, &frame), args.cell, &frame, &args.extent)?,
    };
    // The flow codes' names (NAME_FT_t*, NAME_pft, ...) with the pressure in kPa, or the plain ones.
    let avaframe = args.names == Names::Avaframe;
    let pressure_unit = if avaframe { 1e-3 } else { 1.0 };
    let named = |plain: &str, code: &str| if avaframe { format!("{}_{code}", s.name) } else { plain.to_string() };
    std::fs::create_dir_all(&args.output).map_err(|e| format!("cannot create {}: {e}", args.output.display()))?;
    let dir = &args.output;
    let mut files = Outputs::new();
    let ext = match args.format {
        RasterFormat::Asc => "asc",
        RasterFormat::Tif => "tif",
    };
    let mut write = |name: String, values: Vec<f64>| -> Result<(), String> {
        Raster { grid, nodata: None, values }.write(&files.file(&dir.join(format!("{name}.{ext}")))?)
    };
    for &t in &times {
        let m = map::snapshot_maps(&run.tl.snapshot(t), &grid, &run.frame, &run.units);
        let tag = time_tag(&run, t);
        write(format!("{}_{tag}", named("depth", "FT")), m.depth)?;
        write(format!("{}_{tag}", named("speed", "FV")), m.speed)?;
        write(format!("{}_{tag}", named("pressure", "P")), m.pressure.iter().map(|p| p * pressure_unit).collect())?;
    }
    progress.tick(|| format!("  peak maps of {} cells", grid.len()));
    let started = Instant::now();
    let peaks = map::peak_maps(&scan, &grid, &run.frame, &run.units);
    let peak_time = started.elapsed().as_secs_f64();
    let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
    let (pd, ps, pp) = (max(&peaks.depth), max(&peaks.speed), max(&peaks.pressure));
    write(named("peak_depth", "pft"), peaks.depth.clone())?;
    write(named("peak_speed", "pfv"), peaks.speed.clone())?;
    write(named("peak_pressure", "ppr"), peaks.pressure.iter().map(|p| p * pressure_unit).collect())?;
    if !args.no_plots {
        let title = s.description.clone().map_or(s.name.clone(), |d| d.lines().next().unwrap_or("").to_string());
        let title = if title.len() > 70 { s.name.clone() } else { title };
        let label = TimeLabel { seconds: run.seconds(), scale: s.params.scales.time() };
        let marks = marks_of(s, &run.frame);
        let pictures = Pictures { tl: &run.tl, units: &run.units, frame: &run.frame, label, title, marks: &marks };
        let title = &pictures.title;
        progress.tick(|| "  pictures: contours, profiles, peak maps".into());
        let ext = if args.svg { "svg" } else { "png" };
        let mut png = |n: &str| files.file(&dir.join(n));
        pictures.contours(&times, &png(&format!("depth_contours.{ext}"))?)?;
        pictures.profiles(&times, &png(&format!("profiles.{ext}"))?)?;
        let maps = [
            ("peak_depth", &peaks.depth, 1.0, pd, "peak depth over the run", "depth  [m]"),
            ("peak_speed", &peaks.speed, 1.0, ps, "peak speed over the run", "speed  [m/s]"),
            ("peak_pressure", &peaks.pressure, 1e-3, pp * 1e-3, "peak pressure over the run", "pressure  [kPa]"),
        ];
        for (name, values, scale, top, what, unit) in maps {
            let v: Vec<f64> = values.iter().map(|x| x * scale).collect();
            let t = format!("{title}: {what}");
            let out = png(&format!("{name}.{ext}"))?;
            let colour = plot_field::viridis(0.0, top);
            plot_field::raster_png(&grid, &run.frame, &v, (0.0, top), &colour, &t, unit, &marks, &out)?;
        }
        // The GIF on a coarser grid of the same extent, at most 320 cells wide.
        let coarse = (grid.ncols.max(grid.nrows) as f64 * grid.cell / 320.0).max(grid.cell);
        let ext = Extent {
            xmin: grid.xll,
            xmax: grid.xll + grid.ncols as f64 * grid.cell,
            ymin: grid.yll,
            ymax: grid.yll + grid.nrows as f64 * grid.cell,
        };
        let gif_grid = Grid::covering(&ext, coarse, &run.frame).map_err(|e| e.to_string())?;
        let gif = png("depth.gif")?;
        pictures.depth_gif(&gif_grid, args.frames as usize, &gif, &mut |k, n| {
            progress.tick(|| format!("  depth.gif: frame {} of {n}", k + 1))
        })?;
    }
    let written = files.commit()?;
    progress.clear();
    if !args.quiet {
        say(format_args!(
            "raster: {} x {} cells of {} m, lower-left corner ({}, {}) m; the release centre at ({}, {}) m is a cell centre",
            grid.ncols,
            grid.nrows,
            short(grid.cell),
            short(grid.xll),
            short(grid.yll),
            short(run.frame.x0),
            short(run.frame.y0)
        ));
        say(format_args!(
            "peak maps located on the dense output ({} samples of the run) in {:.2} s: peak depth {} m, speed {} m/s, pressure {} Pa (density {} kg/m3)",
            scan.times().len(),
            peak_time,
            short(pd),
            short(ps),
            short(pp),
            short(run.units.density)
        ));
        for wn in run.warnings() {
            say(format_args!("warning: {wn}"));
        }
        say(format_args!("wrote {} files into {}", written.len(), dir.display()));
    }
    Ok(())
}

pub fn compare(args: &CompareArgs) -> Result<(), String> {
    let n = args.raster.len();
    // Every flag checked, and every raster read, before the run.
    if args.peak && !args.time.is_empty() {
        return Err("--peak compares peak maps over the whole run: give no --time".into());
    }
    if !args.peak && args.time.len() != n {
        return Err(format!(
            "{n} --raster but {} --time: give each raster its time, in order (or --peak for peak maps)",
            args.time.len()
        ));
    }
    if args.quantity.len() != 1 && args.quantity.len() != n {
        return Err(format!(
            "{n} --raster but {} --quantity: give one quantity for all, or one per raster",
            args.quantity.len()
        ));
    }
    if args.png.is_some() && n > 1 {
        return Err("--png names the picture of one raster: with several, each picture goes beside its raster".into());
    }
    let min_depth_m = min_depth(args.min_depth)?;
    let pngs: Vec<PathBuf> = args
        .raster
        .iter()
        .map(|r| {
            args.png.clone().unwrap_or_else(|| {
                let stem = r.file_stem().map_or("raster".into(), |s| s.to_string_lossy().into_owned());
                r.with_file_name(format!("{stem}_vs_analytic.png"))
            })
        })
        .collect();
    for png in &pngs {
        output_file("--png", png, Some("png"))?;
    }
    if let Some(path) = &args.json {
        output_file("--json", path, None)?;
    }
    let rasters: Vec<Raster> = args.raster.iter().map(|p| Raster::read(p)).collect::<Result<_, _>>()?;
    let run = Solved::new(&args.scenario, &args.solve, &args.frame, min_depth_m)?;
    let times: Vec<Option<f64>> = if args.peak {
        vec![None; n]
    } else {
        args.time.iter().map(|&t| run.run_time(t, "--time").map(Some)).collect::<Result<_, _>>()?
    };
    let scan = if args.peak { Some(run.scan()?) } else { None };
    let mut files = Outputs::new();
    let mut docs = Vec::new();
    for (k, raster) in rasters.iter().enumerate() {
        let path = &args.raster[k];
        let q = args.quantity[if args.quantity.len() == 1 { 0 } else { k }];
        let grid = raster.grid;
        let maps = match (times[k], &scan) {
            (Some(t), _) => map::snapshot_maps(&run.tl.snapshot(t), &grid, &run.frame, &run.units),
            (None, Some(scan)) => map::peak_maps(scan, &grid, &run.frame, &run.units),
            (None, None) => unreachable!("a scan for peak maps"),
        };
        let kpa = args.pressure_unit == PressureUnit::Kpa;
        let (analytic, what, unit): (Vec<f64>, &str, &str) = match q {
            Quantity::Depth => (maps.depth, "depth", "m"),
            Quantity::Speed => (maps.speed, "speed", "m/s"),
            Quantity::Pressure if kpa => (maps.pressure.iter().map(|p| p * 1e-3).collect(), "pressure", "kPa"),
            Quantity::Pressure => (maps.pressure, "pressure", "Pa"),
        };
        let when = match times[k] {
            Some(t) => format!("at {}", run.time(t)),
            None => "peak over the run".to_string(),
        };
        let values: Vec<Option<f64>> = (0..grid.len()).map(|i| raster.get(i)).collect();
        let (e, diff) = compare::errors(&values, &analytic).map_err(|e| match e {
            CompareError::NoOverlap => format!(
                "{}: the analytic {what} ({when}) is 0 on every cell with data: the raster does not overlap the pile \
                 (check the time, --frame and [grid] x0_m, y0_m = {}, {} m)",
                path.display(),
                short(run.frame.x0),
                short(run.frame.y0)
            ),
            CompareError::OutOfScale { .. } => format!("{}: {e} (is the raster's {what} in {unit}?)", path.display()),
            CompareError::NoData => format!("{}: {e}", path.display()),
        })?;
        if !args.quiet {
            say(format_args!(
                "{what} {when} on {} ({} x {} cells of {} m): {} cells where either is non-zero",
                path.display(),
                grid.ncols,
                grid.nrows,
                short(grid.cell),
                e.cells
            ));
            say(format_args!(
                "  errors relative to the analytic field's norms: L1 {}, L2 {}, max {} (max |difference| {} {unit})",
                short(e.l1),
                short(e.l2),
                short(e.max),
                short(e.max_abs_difference)
            ));
        }
        let title = format!(
            "{what}: raster minus analytic, {when}  (L1 {}, L2 {}, max {})",
            short(e.l1),
            short(e.l2),
            short(e.max)
        );
        // The colour scale spans ±max |difference|, within what a double's span holds.
        let m = e.max_abs_difference.clamp(f64::MIN_POSITIVE, f64::MAX / 2.0);
        plot_field::raster_png(
            &grid,
            &run.frame,
            &diff,
            (-m, m),
            &plot_field::diverging(m),
            &title,
            &format!("difference  [{unit}]"),
            &Marks::default(),
            &files.file(&pngs[k])?,
        )?;
        docs.push(json!({
            "raster": path.display().to_string(), "quantity": what, "unit": unit,
            "time": times[k].map(|t| run.time_out(t, !run.seconds())), "peak": times[k].is_none(),
            "cells": e.cells, "l1": e.l1, "l2": e.l2, "max": e.max, "max_abs_difference": e.max_abs_difference,
        }));
    }
    if !args.quiet {
        for wn in run.warnings() {
            say(format_args!("warning: {wn}"));
        }
    }
    if let Some(path) = &args.json {
        let mut doc = if docs.len() == 1 { docs[0].clone() } else { json!({}) };
        doc["comparisons"] = serde_json::Value::Array(docs);
        doc["frame"] = json!(format!("{:?}", run.frame.projection).to_lowercase());
        doc["thickness"] = json!(format!("{:?}", run.frame.thickness).to_lowercase());
        let text = serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?;
        std::fs::write(files.file(path)?, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    let written = files.commit()?;
    if !args.quiet {
        say(format_args!("wrote {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")));
    }
    Ok(())
}

#[derive(clap::Args)]
pub struct DemArgs {
    /// Scenario file (TOML); its [grid] x0_m, y0_m place the release centre in the raster.
    scenario: PathBuf,
    /// Cell size [m] (default: 1, 2 or 5 times a power of ten, at most 400 cells along the
    /// longer side of the extent).
    #[arg(long, allow_negative_numbers = true)]
    cell: Option<f64>,
    /// `auto` (the area the pile covers over the run) or XMIN,XMAX,YMIN,YMAX in metres of the
    /// horizontal raster frame.
    #[arg(long, default_value = "auto", allow_hyphen_values = true)]
    extent: String,
    /// The release thickness normal to the bed, or vertical (h / cos(slope)).
    #[arg(long, value_enum, default_value = "normal")]
    thickness: ThicknessKind,
    /// The directory to write into (made if missing).
    #[arg(short, long)]
    output: PathBuf,
    #[command(flatten)]
    solve: SolveArgs,
    /// No summary on stderr.
    #[arg(short, long)]
    quiet: bool,
}

/// `dem`: what a flow code needs to run the scenario, in the horizontal frame on one grid: the
/// inclined plane as an elevation raster and the release thickness.
pub fn dem(args: &DemArgs) -> Result<(), String> {
    if let Some(c) = args.cell
        && !(c.is_finite() && c > 0.0)
    {
        return Err(format!("--cell {c}: give the cell size as a positive length in metres"));
    }
    let frame_args = FrameArgs { frame: FrameKind::Horizontal, thickness: args.thickness };
    let scenario = scenario_with_overrides(&args.scenario, &args.solve)?;
    let frame = frame_args.of(&scenario);
    let given = explicit_extent(&args.extent)?;
    let early = given.map(|ext| field_grid(&ext, args.cell, &frame, &args.extent)).transpose()?;
    let grid = match early {
        Some(g) => g,
        None => {
            let run = Solved::solve(scenario.clone(), &args.solve, &frame_args, 0.0)?;
            let scan = run.scan()?;
            field_grid(&map::footprint_extent(&scan, &run.units, &frame), args.cell, &frame, &args.extent)?
        }
    };
    let s = &scenario;
    let units = Units::new(s.params.scales, s.density);
    let tan = s.params.tunables.zeta.tan();
    let right = grid.xll + grid.ncols as f64 * grid.cell;
    let (mut z, mut release) = (Vec::with_capacity(grid.len()), Vec::with_capacity(grid.len()));
    for r in 0..grid.nrows {
        let y = units.y_of_m(grid.y_centre(r) - frame.y0);
        for i in 0..grid.ncols {
            let xr = grid.x_centre(i);
            // The plane falls by tan ζ per horizontal metre down-slope; 0 at the raster's edge.
            z.push((right - xr) * tan);
            let x = units.x_of_m(frame.x_on_plane(xr));
            let h = (1.0 - x * x - y * y).max(0.0);
            release.push(frame.depth(units.depth_m(h)));
        }
    }
    std::fs::create_dir_all(&args.output).map_err(|e| format!("cannot create {}: {e}", args.output.display()))?;
    let mut files = Outputs::new();
    for (name, values) in [("dem.asc", z), ("release.asc", release)] {
        Raster { grid, nodata: None, values }.write(&files.file(&args.output.join(name))?)?;
    }
    let written = files.commit()?;
    if !args.quiet {
        say(format_args!(
            "dem: {} x {} cells of {} m in the horizontal frame, lower-left corner ({}, {}) m, the release centre at \
             ({}, {}) m; the plane falls {} m per metre down-slope (slope {} deg), 0 m at the raster's down-slope edge; \
             release thickness {} ({} m at the centre)",
            grid.ncols,
            grid.nrows,
            short(grid.cell),
            short(grid.xll),
            short(grid.yll),
            short(frame.x0),
            short(frame.y0),
            short(tan),
            short(s.params.tunables.zeta.to_degrees()),
            if args.thickness == ThicknessKind::Vertical { "vertical" } else { "normal to the bed" },
            short(frame.depth(units.depth_m(1.0)))
        ));
        say(format_args!("wrote {} files into {}", written.len(), args.output.display()));
    }
    Ok(())
}
