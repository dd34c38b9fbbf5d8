//! The command-line program: scenario file in, CSV out, summary on stderr; the flow field's
//! probes, rasters, peak maps and comparisons (`field.rs`).

mod field;
mod hazard;
mod progress;

use avalanche_simsol::clock::Clock;
use avalanche_simsol::files::Outputs;
use avalanche_simsol::model::table::{TIME_LIMIT_MAX_S, short};
use avalanche_simsol::outputs::{self, Record};
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::{Form, Scenario};
use avalanche_simsol::simulation::{Budget, Event, Limit, SimError};
use avalanche_simsol::solver::Method;
use clap::{Parser, Subcommand};
use std::cell::RefCell;
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use progress::Progress;

#[derive(Parser)]
#[command(
    name = "avalanche-simsol",
    version,
    about = "Similarity solution of a granular avalanche on an inclined plane (Coulomb + Voellmy friction)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario and write its CSV.
    Run(RunArgs),
    /// Chart a scenario: g, f, x_c, u_c against t and the phase diagrams g–g', f–f', every case
    /// of its [sweep] (PNG).
    Plot(PlotArgs),
    /// Regenerate the paper's Figs. 4–12 from the example scenarios (PNGs).
    Figures(FiguresArgs),
    /// Depth and velocity at points (probes) and flux through sections over time (CSV), with
    /// located arrival, passage end and peaks (stderr, --summary JSON).
    Probe(field::ProbeArgs),
    /// Rasters (ESRI ASCII grids) of depth, speed and pressure at given times, the peak maps,
    /// and pictures: contours, profiles, peak maps, an animated GIF.
    Field(field::FieldArgs),
    /// Compare a flow code's raster of depth or speed with the analytic field: L1, L2 and max
    /// errors and a difference picture.
    Compare(field::CompareArgs),
    /// Exceedance maps of an ensemble drawn from a scenario: per cell, the probability that the
    /// peak depth, speed or pressure exceeds each threshold (ESRI grids, PNGs, a JSON summary).
    Hazard(hazard::HazardArgs),
    /// What a flow code needs to run a scenario, on one grid in the horizontal frame: the
    /// inclined plane as an elevation raster (dem.asc) and the release thickness (release.asc).
    Dem(field::DemArgs),
}

#[derive(clap::Args)]
struct PlotArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// The picture to write: PNG or SVG by its extension.
    #[arg(short, long, default_value = "plot.png")]
    output: PathBuf,
    /// Title (default: the scenario's description, else its name).
    #[arg(long)]
    title: Option<String>,
    /// How each case is solved; --case K draws case K of the [sweep] alone.
    #[command(flatten)]
    solve: SolveArgs,
}

#[derive(clap::Args)]
struct FiguresArgs {
    /// Where the example scenarios are.
    #[arg(long, default_value = "examples")]
    examples: PathBuf,
    /// Where to write the PNGs.
    #[arg(long, default_value = "docs/figures")]
    out: PathBuf,
}

#[derive(clap::Args)]
struct RunArgs {
    /// Scenario file (TOML), physical or dimensionless form.
    scenario: PathBuf,
    /// Write the CSV here instead of stdout.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Write exactly the columns t,x_c,u_c,g,g_dot,f,f_dot,mode (dimensionless).
    #[arg(long)]
    dimensionless: bool,
    #[command(flatten)]
    solve: SolveArgs,
    /// No summary on stderr.
    #[arg(short, long)]
    quiet: bool,
}

/// How a scenario is solved: the overrides every command that runs one takes.
#[derive(clap::Args)]
struct SolveArgs {
    /// Integration method: rk4, dopri5, dop853, rodas4 or auto.
    #[arg(long)]
    method: Option<String>,
    /// Relative tolerance (adaptive methods).
    #[arg(long, allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// Absolute tolerance (adaptive methods).
    #[arg(long, allow_negative_numbers = true)]
    atol: Option<f64>,
    /// Output interval, in the scenario's time unit (s for the physical form).
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// End time, in the scenario's time unit.
    #[arg(long = "t-end", allow_negative_numbers = true)]
    t_end: Option<f64>,
    /// Fixed step of rk4, in the scenario's time unit.
    #[arg(long = "rk4-step", allow_negative_numbers = true)]
    rk4_step: Option<f64>,
    /// Most integrator steps the run may take (default: the scenario's max_steps, 1e6).
    #[arg(long = "max-steps", allow_negative_numbers = true)]
    max_steps: Option<f64>,
    /// Run case K (0-based) of the scenario's [sweep].
    #[arg(long)]
    case: Option<usize>,
    /// Stop with an error after this many seconds of wall-clock time.
    #[arg(
        long = "time-limit",
        default_value_t = 600.0,
        value_name = "SECONDS",
        value_parser = positive_seconds,
        allow_negative_numbers = true
    )]
    time_limit: f64,
}

fn positive_seconds(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v <= TIME_LIMIT_MAX_S => Ok(v),
        _ => Err(format!("`{s}` is not a time limit: give seconds in (0, {}]", short(TIME_LIMIT_MAX_S))),
    }
}

fn main() -> ExitCode {
    // One exit status for every error, the command line's included (clap's own is 2): 1.
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { ExitCode::FAILURE } else { ExitCode::SUCCESS };
        }
    };
    let result = match cli.command {
        Command::Run(args) => run(&args),
        Command::Probe(args) => field::probe(&args),
        Command::Field(args) => field::field(&args),
        Command::Compare(args) => field::compare(&args),
        Command::Hazard(args) => hazard::hazard(&args),
        Command::Dem(args) => field::dem(&args),
        Command::Plot(args) => plot(&args),
        Command::Figures(args) => {
            avalanche_simsol::plot::figures(&args.examples, &args.out, |l| say(format_args!("{l}"))).map(|w| {
                say(format_args!("wrote {} figures into {}", w.len(), args.out.display()));
            })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            say(format_args!("error: {msg}"));
            ExitCode::FAILURE
        }
    }
}

/// The `plot` command: every case of the scenario's sweep, or the one `--case` names, solved with
/// the run flags.
fn plot(args: &PlotArgs) -> Result<(), String> {
    let mut s = scenario_with_overrides(&args.scenario, &args.solve)?;
    if args.solve.case.is_some() {
        s.sweep = None;
    }
    let title = args.title.clone().unwrap_or_else(|| s.description.clone().unwrap_or_else(|| s.name.clone()));
    avalanche_simsol::plot::check_picture_path(&args.output)?;
    let deadline = Instant::now() + Duration::from_secs_f64(args.solve.time_limit);
    let budget = Budget { max_steps: s.options.max_steps, deadline: Some(deadline), cancel: None };
    let mut files = Outputs::new();
    avalanche_simsol::plot::plot_scenario(&s, &title, &files.file(&args.output)?, &budget)?;
    files.commit()?;
    say(format_args!("wrote {}", args.output.display()));
    Ok(())
}

fn scenario_with_overrides(path: &std::path::Path, args: &SolveArgs) -> Result<Scenario, String> {
    let base = Scenario::from_file(path).map_err(|e| e.to_string())?;
    let mut s = match args.case {
        Some(k) => base.case(k).map_err(|e| e.to_string())?,
        None => base,
    };
    let seconds = s.form == Form::Physical;
    let time_key = |dimless: &'static str| if seconds { format!("{dimless}_s") } else { dimless.to_string() };
    let numbers = [
        ("--rtol", "rtol".to_string(), args.rtol),
        ("--atol", "atol".to_string(), args.atol),
        ("--dt", time_key("output_dt"), args.dt),
        ("--t-end", time_key("t_end"), args.t_end),
        ("--rk4-step", "rk4_step".to_string(), args.rk4_step),
        ("--max-steps", "max_steps".to_string(), args.max_steps),
    ];
    let given: Vec<(&str, String, f64)> = numbers.into_iter().filter_map(|(f, k, v)| v.map(|v| (f, k, v))).collect();
    let values: Vec<(&str, f64)> = given.iter().map(|(_, k, v)| (k.as_str(), *v)).collect();
    if !values.is_empty() {
        s = s.with_all(&values).map_err(|(i, e)| match i {
            Some(i) => format!("{}: {e}", given[i].0),
            None => format!("{}: {e}", given.iter().map(|g| g.0).collect::<Vec<_>>().join(", ")),
        })?;
    }
    if let Some(m) = &args.method {
        s = s.with_text("method", m).map_err(|e| format!("--method: {e}"))?;
    }
    Ok(s)
}

/// A line on stderr; a failed write (a full disk, a closed pipe) is not an error of the run.
fn say(msg: std::fmt::Arguments) {
    let _ = writeln!(std::io::stderr(), "{msg}");
}

fn run(args: &RunArgs) -> Result<(), String> {
    let s = scenario_with_overrides(&args.scenario, &args.solve)?;
    let mut files = Outputs::new();
    let out: Box<dyn Write> = match &args.output {
        Some(p) => {
            let temp = files.file(p)?;
            Box::new(std::fs::File::create(&temp).map_err(|e| format!("cannot create {}: {e}", p.display()))?)
        }
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = BufWriter::new(out);
    let columns = outputs::csv_columns(args.dimensionless);
    let header: Vec<&str> = columns.iter().map(|(h, _)| h.as_str()).collect();
    writeln!(w, "{}", header.join(",")).map_err(|e| format!("writing the CSV: {e}"))?;
    let seconds = s.form == Form::Physical;
    let ts = s.params.scales.time();
    let clock = clock_of(&s);
    let time_unit = |t: f64| clock.show(t);
    let progress = RefCell::new(Progress::new(args.quiet));
    let mut line = String::new();
    let sink = |r: &Record| -> Result<(), String> {
        line.clear();
        for (i, (_, o)) in columns.iter().enumerate() {
            let v = o.value(r);
            if !v.is_finite() {
                return Err(format!(
                    "`{}` is not finite at t = {} ({v:?}): nothing after it is written",
                    o.name,
                    time_unit(r.t)
                ));
            }
            if i > 0 {
                line.push(',');
            }
            outputs::push_csv_value(&mut line, v);
        }
        writeln!(w, "{line}").map_err(|e| format!("writing the CSV: {e}"))?;
        progress.borrow_mut().tick(|| {
            let (t, t_end) = (r.t * if seconds { ts } else { 1.0 }, s.t_end * if seconds { ts } else { 1.0 });
            let unit = if seconds { " s" } else { "" };
            let share = if t_end > 0.0 { 100.0 * t / t_end } else { 100.0 };
            format!("  t = {t:.3}{unit} of {t_end:.3}{unit} ({share:.0} %)")
        });
        Ok(())
    };
    let quiet = args.quiet;
    let deadline = Instant::now() + Duration::from_secs_f64(args.solve.time_limit);
    let budget = Budget { max_steps: s.options.max_steps, deadline: Some(deadline), cancel: None };
    let result = runner::run_within(&s, runner::Follow::Pile, &budget, sink, |e: &Event| {
        if !quiet {
            if seconds {
                progress.borrow_mut().say(format_args!(
                    "event: {}  [dimensionless t = {:.12}]",
                    e.describe(&clock),
                    e.t
                ));
            } else {
                progress.borrow_mut().say(format_args!("event: {e}  [{}]", time_unit(e.t)));
            }
        }
    });
    drop(progress);
    let summary = result.map_err(|e| match e {
        RunError::Sim(SimError::WorkLimit { limit: Limit::Deadline, t }) => format!(
            "{}: stopped at t = {} after the time limit of {} s (--time-limit): the run needs more time than that \
             (raise --time-limit, or shorten t_end)",
            s.name,
            time_unit(t),
            args.solve.time_limit
        ),
        RunError::Sim(e) => format!("{}: {}", s.name, e.describe(&clock)),
        RunError::Sink(e) => e,
        RunError::Field(e) => unreachable!("`run` follows no stations: {e}"),
    })?;
    w.flush().map_err(|e| format!("writing the CSV: {e}"))?;
    drop(w);
    files.commit()?;
    if !quiet {
        summarize(&s, &summary, &clock);
    }
    Ok(())
}

/// How a scenario's times are shown: in seconds for the physical form.
fn clock_of(s: &Scenario) -> Clock {
    if s.form == Form::Physical { Clock::seconds(s.params.scales.time()) } else { Clock::DIMENSIONLESS }
}

/// The summary on stderr: scenario, method, final state, work, warnings.
fn summarize(s: &Scenario, summary: &runner::Summary, clock: &Clock) {
    let sim = &summary.sim;
    let st = sim.stats();
    let model = format!("{:?}", s.options.model).to_lowercase();
    say(format_args!("scenario: {} ({} form, {model} model)", s.name, s.form.name()));
    let step =
        if s.options.method == Method::Rk4 { format!("  step {:e}", s.options.tol.h_fixed) } else { String::new() };
    say(format_args!(
        "method: {}  rtol {:e}  atol {:e}{step}",
        s.options.method, s.options.tol.rtol, s.options.tol.atol
    ));
    let y = sim.state();
    let dimensionless = format!("x_c = {:.6}, u_c = {:.6}, g = {:.6}, f = {:.6}", y[0], y[1], y[2], y[4]);
    if clock.physical() {
        // The pile's physical outputs by their table names and units, the groups after them.
        let last = &summary.last;
        let shown: Vec<String> = ["x_c", "u_c", "semi_length", "semi_width"]
            .iter()
            .map(|name| {
                let o = outputs::output(name).expect("an output of the table");
                format!("{name} = {:.6} {}", o.value(last).number(), o.unit)
            })
            .collect();
        say(format_args!(
            "final: t = {}, mode {}, {} (dimensionless: {dimensionless})",
            clock.show(sim.t()),
            sim.mode().name(),
            shown.join(", ")
        ));
    } else {
        say(format_args!(
            "final: t = {}, mode {}, {dimensionless} (dimensionless)",
            clock.show(sim.t()),
            sim.mode().name()
        ));
    }
    say(format_args!(
        "work: {} steps, {} rejected, {} rhs, {} jacobians, {} LU, {} stiffness switches, {} events, {} rows",
        st.steps,
        st.rejected,
        st.rhs_evals,
        st.jac_evals,
        st.lu_decompositions,
        st.method_switches,
        sim.event_counts().total(),
        summary.rows
    ));
    for w in sim.validity().warnings_in(clock) {
        say(format_args!("warning: {w}"));
    }
}
