//! The command line of `avalanche-node`.

use crate::config::{self, Keys, SessionFlags, SessionMode};
use crate::history;
use crate::node::{self, Congestion, Outcome, Pace, Settings, Settled, Streams};
use crate::payload::{Format, LinkLoss, Status};
use crate::say;
use avalanche_simsol::runner;
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::Simulation;
use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use zenoh::Wait;

/// Exit status of a run that finished while a connection of the session closed during it.
pub const EXIT_LINK_LOST: u8 = 3;

/// Exit status after a signal stopped the run (as a shell reports SIGINT).
pub const EXIT_STOPPED: u8 = 130;

/// Largest `--connect-timeout`: one day.
const MAX_CONNECT_TIMEOUT_S: f64 = 86_400.0;
/// Largest finite `--hold`: about 31 years.
const MAX_HOLD_S: f64 = 1e9;
/// Largest `--settle`.
const MAX_SETTLE_S: f64 = 60.0;

#[derive(Parser, Debug)]
#[command(
    name = "avalanche-node",
    allow_negative_numbers = true,
    version,
    about = "Runs an avalanche scenario and publishes every output step over Zenoh",
    after_help = "Keys: <prefix>/<id>/state (samples; queryable: latest), <prefix>/<id>/status (lifecycle; queryable: \
latest lifecycle status),\n<prefix>/<id>/scenario (queryable), <prefix>/<id>/history/* (queryable: states by seq=A..B),\n\
liveliness token <prefix>/<id>/alive/<zenoh id>.\nExit status: 0 finished, 1 error, 2 usage, 3 finished but a connection \
closed during the run,\n130 stopped by SIGINT/SIGTERM."
)]
pub struct Args {
    /// Scenario file (TOML), physical or dimensionless form.
    pub scenario: PathBuf,
    /// Zenoh session mode (default: peer, or what --config says).
    #[arg(long, value_enum)]
    pub mode: Option<SessionMode>,
    /// Endpoint to connect to, e.g. tcp/127.0.0.1:7447 (repeatable).
    #[arg(long, value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// Endpoint to listen on, e.g. tcp/127.0.0.1:7448 (repeatable).
    #[arg(long, value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// Turn multicast scouting off (peers and routers are then found only through --connect).
    #[arg(long)]
    pub no_multicast: bool,
    /// Zenoh configuration file (JSON5); the flags above override it.
    #[arg(long, value_name = "FILE.json5")]
    pub config: Option<PathBuf>,
    /// First chunk(s) of every key expression.
    #[arg(long, default_value = "avalanche")]
    pub prefix: String,
    /// Scenario id in the key expressions (default: the scenario's name made a valid chunk).
    #[arg(long)]
    pub id: Option<String>,
    /// Payload serialization.
    #[arg(long, value_enum, default_value = "json")]
    pub encoding: Format,
    /// When the network cannot keep up: block (lose nothing) or drop states.
    #[arg(long, value_enum, default_value = "block")]
    pub congestion: Congestion,
    /// 0 = as fast as possible; otherwise real time × FACTOR (1 = real time).
    #[arg(long, default_value_t = 0.0, value_name = "FACTOR")]
    pub pace: f64,
    /// Wait until a subscriber matches the state key before starting the run.
    #[arg(long)]
    pub wait_subscriber: bool,
    /// Before step 0, wait until the connections and the subscribers seen have not changed for
    /// SECS (at most 10 × SECS), so that subscribers that exist already see step 0.
    #[arg(long, default_value_t = 0.3, value_name = "SECS")]
    pub settle: f64,
    /// States the history keeps for queries (the last N; about 400 bytes each).
    #[arg(long, default_value_t = history::DEFAULT_CAPACITY, value_name = "N")]
    pub history: u64,
    /// After the run, keep serving the history, the queryables and the liveliness token for SECS
    /// seconds; `--hold` alone: until SIGINT/SIGTERM.
    #[arg(long, value_name = "SECS", num_args = 0..=1, default_value = "10", default_missing_value = "inf")]
    pub hold: f64,
    /// Give up opening the session (e.g. an unreachable router) after this many seconds.
    #[arg(long, default_value_t = 30.0, value_name = "SECS")]
    pub connect_timeout: f64,
}

/// Everything checked before the network is touched.
struct Prepared {
    scenario: Scenario,
    id: String,
    keys: Keys,
    config: zenoh::Config,
    pace: Pace,
    settle: Duration,
    /// `Duration::MAX`: until a signal.
    hold: Duration,
    connect_timeout: Duration,
}

/// `v` seconds as a duration, if `0 ≤ v ≤ max`.
fn seconds(flag: &str, v: f64, max: f64) -> Result<Duration, String> {
    if !(v >= 0.0 && v <= max) {
        return Err(format!("{flag} {}: give a number of seconds in [0, {}]", crate::number(v), crate::number(max)));
    }
    Duration::try_from_secs_f64(v).map_err(|e| format!("{flag} {}: {e}", crate::number(v)))
}

fn prepare(a: &Args) -> Result<Prepared, String> {
    let scenario = Scenario::from_file(&a.scenario).map_err(|e| e.to_string())?;
    // The probes and sections the states carry, refused here if there are more than their slots.
    let sim = Simulation::new(scenario.params, scenario.options).map_err(|e| e.to_string())?;
    runner::stations_of(&scenario, &sim).map_err(|e| format!("{}: {e}", a.scenario.display()))?;
    let id = a.id.clone().unwrap_or_else(|| config::sanitize_id(&scenario.name));
    let keys = Keys::new(&a.prefix, &id)?;
    let pace = Pace::from_factor(a.pace)?;
    let connect_timeout = seconds("--connect-timeout", a.connect_timeout, MAX_CONNECT_TIMEOUT_S)?;
    let settle = seconds("--settle", a.settle, MAX_SETTLE_S)?;
    let hold = if a.hold == f64::INFINITY {
        Duration::MAX
    } else {
        seconds("--hold", a.hold, MAX_HOLD_S).map_err(|e| format!("{e}, or inf (until SIGINT/SIGTERM)"))?
    };
    if !(1..=history::MAX_CAPACITY).contains(&a.history) {
        return Err(format!("--history {}: give a number of states in [1, {}]", a.history, history::MAX_CAPACITY));
    }
    let config = config::build(&SessionFlags {
        config_file: a.config.clone(),
        mode: a.mode,
        connect: a.connect.clone(),
        listen: a.listen.clone(),
        no_multicast: a.no_multicast,
    })?;
    Ok(Prepared { scenario, id, keys, config, pace, settle, hold, connect_timeout })
}

/// Zenoh's log (`tracing`) to stderr when `RUST_LOG` is set (e.g. `RUST_LOG=zenoh=info`). A
/// failed write is dropped silently, like every other message of the node.
fn init_log() {
    let Ok(filter) = tracing_subscriber::EnvFilter::try_from_default_env() else { return };
    let _ = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .with_ansi(false)
        .log_internal_errors(false)
        .try_init();
}

/// Parses the command line; a usage error or `--help` is printed by clap, and a failure to print
/// it (stdout or stderr full or closed) is an error, not a success.
pub fn parse() -> Result<Args, ExitCode> {
    Args::try_parse().map_err(|e| {
        let code = e.exit_code();
        let printed = e.print();
        match (printed, code) {
            (Err(_), 0) => ExitCode::FAILURE,
            _ => ExitCode::from(u8::try_from(code).unwrap_or(1)),
        }
    })
}

/// The whole program: checks, session, run, final status, close. Never panics into Zenoh.
pub fn main_with(a: Args) -> ExitCode {
    init_log();
    let p = match prepare(&a) {
        Ok(p) => p,
        Err(e) => {
            say!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let halt = Arc::new(AtomicBool::new(false));
    {
        let halt = halt.clone();
        if let Err(e) = ctrlc::set_handler(move || halt.store(true, Ordering::Relaxed)) {
            say!("error: cannot install the SIGINT/SIGTERM handler: {e}");
            return ExitCode::FAILURE;
        }
    }
    say!("opening the Zenoh session");
    let session = match node::open_with_retry(&p.config, p.connect_timeout, &halt) {
        Ok(s) => s,
        Err(e) => {
            say!("error: {e}");
            return if halt.load(Ordering::Relaxed) { ExitCode::from(EXIT_STOPPED) } else { ExitCode::FAILURE };
        }
    };
    let code = serve(&session, &p, &a, halt);
    if let Err(e) = session.close().wait() {
        say!("closing the Zenoh session: {}", crate::zenoh_text(&e));
    }
    code
}

fn describe(losses: &[LinkLoss]) -> String {
    let each: Vec<String> =
        losses.iter().map(|l| format!("{} {} at {} states", l.whatami, l.zid, l.published)).collect();
    each.join(", ")
}

fn serve(session: &zenoh::Session, p: &Prepared, a: &Args, halt: Arc<AtomicBool>) -> ExitCode {
    if let Err(e) = node::check_id_free(session, &p.keys) {
        say!("error: {e}");
        return ExitCode::FAILURE;
    }
    let steps = node::steps_of(&p.scenario);
    let settings = Settings { format: a.encoding, congestion: a.congestion, history: a.history };
    let mut streams = match Streams::declare(session, &p.keys, &p.id, &p.scenario, steps, settings, halt.clone()) {
        Ok(s) => s,
        Err(e) => {
            say!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    say!("{} ({steps} states) on {} (zenoh id {})", p.scenario.name, p.keys.state, session.zid());
    if steps > a.history {
        say!("the history keeps the last {} of the {steps} states (--history)", a.history);
    }
    let halted_before_run = |streams: &Streams| {
        if let Some(c) = streams.conflict() {
            say!("error: {c}");
            return ExitCode::FAILURE;
        }
        let stopped = Status::Stopped { reason: "signal".into(), steps: 0, link_losses: Vec::new() };
        if let Err(e) = streams.publish_status(stopped) {
            say!("{e}");
        }
        ExitCode::from(EXIT_STOPPED)
    };
    if a.wait_subscriber {
        say!("waiting for a subscriber of {}", p.keys.state);
        match streams.wait_for_subscriber(&halt) {
            Ok(true) => {}
            Ok(false) => return halted_before_run(&streams),
            Err(e) => {
                say!("error: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    match streams.settle(p.settle, &halt) {
        Settled::Quiet => {}
        Settled::StillChanging => say!(
            "connections still changing after {:.1} s (10 × --settle); starting anyway: a subscriber declared now \
             may miss the first states (they are in the history)",
            (p.settle * 10).as_secs_f64()
        ),
        Settled::Halted => return halted_before_run(&streams),
    }
    let outcome = node::run(&mut streams, &p.scenario, p.pace, &halt);
    let (code, hold) = match &outcome {
        Outcome::Finished { steps, link_losses } if link_losses.is_empty() => {
            say!("finished, {steps} states published");
            (ExitCode::SUCCESS, true)
        }
        Outcome::Finished { steps, link_losses } => {
            say!(
                "finished, {steps} states published, but {} connection(s) closed during the run ({}): subscribers \
                 behind them may have missed states, which they can query from the history while the node holds; \
                 exit status {EXIT_LINK_LOST}",
                link_losses.len(),
                describe(link_losses)
            );
            (ExitCode::from(EXIT_LINK_LOST), true)
        }
        Outcome::Stopped { steps } => {
            say!("stopped by a signal after {steps} states");
            (ExitCode::from(EXIT_STOPPED), false)
        }
        Outcome::Failed { reason, steps } => {
            say!("error: {reason} (after {steps} states)");
            (ExitCode::FAILURE, true)
        }
        Outcome::Conflict { reason, steps } => {
            say!("error: {reason} (stopped after {steps} states)");
            (ExitCode::FAILURE, false)
        }
    };
    if hold && !p.hold.is_zero() {
        if p.hold == Duration::MAX {
            say!("holding (history, queryables, liveliness) until SIGINT/SIGTERM");
        } else {
            say!("holding (history, queryables, liveliness) for {} s (--hold)", p.hold.as_secs_f64());
        }
        node::sleep_unless_stopped(p.hold, &halt);
    }
    code
}
