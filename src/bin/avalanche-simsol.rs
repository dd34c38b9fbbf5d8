//! The command-line program: scenario file in, CSV out, summary on stderr.

use avalanche_simsol::outputs::{self, DIMENSIONLESS_CSV, Group, OUTPUTS, Output, Record};
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::{Form, Scenario};
use avalanche_simsol::simulation::Event;
use avalanche_simsol::solver::Method;
use clap::{Parser, Subcommand};
use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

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
    #[cfg(feature = "plot")]
    Plot(PlotArgs),
    /// Regenerate the paper's Figs. 4–12 from the example scenarios (PNGs).
    #[cfg(feature = "plot")]
    Figures(FiguresArgs),
}

#[cfg(feature = "plot")]
#[derive(clap::Args)]
struct PlotArgs {
    /// Scenario file (TOML).
    scenario: PathBuf,
    /// The PNG to write.
    #[arg(short, long, default_value = "plot.png")]
    output: PathBuf,
    /// Title (default: the scenario's name).
    #[arg(long)]
    title: Option<String>,
}

#[cfg(feature = "plot")]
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
    /// No summary on stderr.
    #[arg(short, long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => run(&args),
        #[cfg(feature = "plot")]
        Command::Plot(args) => Scenario::from_file(&args.scenario).map_err(|e| e.to_string()).and_then(|s| {
            let title = args.title.clone().unwrap_or_else(|| s.description.clone().unwrap_or_else(|| s.name.clone()));
            avalanche_simsol::plot::plot_scenario(&s, &title, &args.output)?;
            eprintln!("wrote {}", args.output.display());
            Ok(())
        }),
        #[cfg(feature = "plot")]
        Command::Figures(args) => {
            avalanche_simsol::plot::figures(&args.examples, &args.out, |l| eprintln!("{l}")).map(|w| {
                eprintln!("wrote {} figures into {}", w.len(), args.out.display());
            })
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn scenario_with_overrides(args: &RunArgs) -> Result<Scenario, String> {
    let base = Scenario::from_file(&args.scenario).map_err(|e| e.to_string())?;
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
    for (flag, key, value) in numbers {
        if let Some(v) = value {
            s = s.with(&key, v).map_err(|e| format!("{flag}: {e}"))?;
        }
    }
    if let Some(m) = &args.method {
        s = s.with_text("method", m).map_err(|e| format!("--method: {e}"))?;
    }
    Ok(s)
}

fn run(args: &RunArgs) -> Result<(), String> {
    let s = scenario_with_overrides(args)?;
    let out: Box<dyn Write> = match &args.output {
        Some(p) => Box::new(std::fs::File::create(p).map_err(|e| format!("cannot create {}: {e}", p.display()))?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut w = BufWriter::new(out);
    let columns: Vec<(String, &Output)> = if args.dimensionless {
        DIMENSIONLESS_CSV
            .iter()
            .map(|(h, n)| (h.to_string(), outputs::output(n).expect("dimensionless column in the table")))
            .collect()
    } else {
        OUTPUTS.iter().filter(|o| o.group != Group::Dimensionless).map(|o| (outputs::csv_header(o), o)).collect()
    };
    let header: Vec<&str> = columns.iter().map(|(h, _)| h.as_str()).collect();
    writeln!(w, "{}", header.join(",")).map_err(|e| e.to_string())?;
    let mut line = String::new();
    let sink = |r: &Record| -> std::io::Result<()> {
        line.clear();
        for (i, (_, o)) in columns.iter().enumerate() {
            if i > 0 {
                line.push(',');
            }
            line.push_str(&outputs::csv_value(o, r));
        }
        writeln!(w, "{line}")
    };
    let quiet = args.quiet;
    let time_unit = |t: f64| match s.form {
        Form::Physical => format!("{:.6} s", t * s.params.scales.time()),
        Form::Dimensionless => format!("{t:.6}"),
    };
    let summary = runner::run(&s, sink, |e: &Event| {
        if !quiet {
            eprintln!("event: {e}  [{}]", time_unit(e.t));
        }
    })
    .map_err(|e| match e {
        RunError::Sim(e) => format!("{}: {e}", s.name),
        RunError::Sink(e) => format!("writing the CSV: {e}"),
    })?;
    w.flush().map_err(|e| format!("writing the CSV: {e}"))?;
    if !quiet {
        let sim = &summary.sim;
        let st = sim.stats();
        eprintln!(
            "scenario: {} ({} form, {} model)",
            s.name,
            if s.form == Form::Physical { "physical" } else { "dimensionless" },
            format!("{:?}", s.options.model).to_lowercase()
        );
        eprintln!(
            "method: {}  rtol {:e}  atol {:e}{}",
            s.options.method,
            s.options.tol.rtol,
            s.options.tol.atol,
            if s.options.method == Method::Rk4 { format!("  step {:e}", s.options.tol.h_fixed) } else { String::new() }
        );
        eprintln!(
            "final: t = {}, mode {}, x_c = {:.6}, u_c = {:.6}, g = {:.6}, f = {:.6} (dimensionless)",
            time_unit(sim.t()),
            sim.mode().name(),
            sim.state()[0],
            sim.state()[1],
            sim.state()[2],
            sim.state()[4]
        );
        eprintln!(
            "work: {} steps, {} rejected, {} rhs, {} jacobians, {} LU, {} events, {} rows",
            st.steps,
            st.rejected,
            st.rhs_evals,
            st.jac_evals,
            st.lu_decompositions,
            sim.event_counts().total(),
            summary.rows
        );
        for w in sim.validity().warnings() {
            eprintln!("warning: {w}");
        }
    }
    Ok(())
}
