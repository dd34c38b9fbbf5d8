//! The command line of `avalanche-node`.

use crate::config::{self, Keys, SessionFlags, SessionMode};
use crate::node::{self, Congestion, Outcome, Pace, Streams};
use crate::payload::Format;
use avalanche_simsol::scenario::Scenario;
use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use zenoh::Wait;

/// Exit status after a signal stopped the run (as a shell reports SIGINT).
pub const EXIT_STOPPED: u8 = 130;

#[derive(Parser, Debug)]
#[command(
    name = "avalanche-node",
    allow_negative_numbers = true,
    version,
    about = "Runs an avalanche scenario and publishes every output step over Zenoh",
    after_help = "Keys: <prefix>/<id>/state (samples; queryable: latest), <prefix>/<id>/status (lifecycle),\n<prefix>/<id>/scenario (queryable), liveliness token <prefix>/<id>/alive.\nExit status: 0 finished, 1 error, 130 stopped by SIGINT/SIGTERM."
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
    /// After the run, keep serving the queryables and the liveliness token until SIGINT/SIGTERM.
    #[arg(long)]
    pub hold: bool,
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
    connect_timeout: Duration,
}

fn prepare(a: &Args) -> Result<Prepared, String> {
    let scenario = Scenario::from_file(&a.scenario).map_err(|e| e.to_string())?;
    let id = a.id.clone().unwrap_or_else(|| config::sanitize_id(&scenario.name));
    let keys = Keys::new(&a.prefix, &id)?;
    let pace = Pace::from_factor(a.pace)?;
    if !(a.connect_timeout.is_finite() && a.connect_timeout >= 0.0) {
        return Err(format!("--connect-timeout {}: give a finite number of seconds ≥ 0", a.connect_timeout));
    }
    let config = config::build(&SessionFlags {
        config_file: a.config.clone(),
        mode: a.mode,
        connect: a.connect.clone(),
        listen: a.listen.clone(),
        no_multicast: a.no_multicast,
    })?;
    Ok(Prepared { scenario, id, keys, config, pace, connect_timeout: Duration::from_secs_f64(a.connect_timeout) })
}

/// The whole program: checks, session, run, final status, close. Never panics into Zenoh.
pub fn main_with(a: Args) -> ExitCode {
    zenoh::try_init_log_from_env();
    let p = match prepare(&a) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("avalanche-node: error: {e}");
            return ExitCode::FAILURE;
        }
    };
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        if let Err(e) = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed)) {
            eprintln!("avalanche-node: error: cannot install the SIGINT/SIGTERM handler: {e}");
            return ExitCode::FAILURE;
        }
    }
    let session = match node::open_with_retry(&p.config, p.connect_timeout, &stop) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("avalanche-node: error: {e}");
            return if stop.load(Ordering::Relaxed) { ExitCode::from(EXIT_STOPPED) } else { ExitCode::FAILURE };
        }
    };
    let code = serve(&session, &p, &a, &stop);
    if let Err(e) = session.close().wait() {
        eprintln!("avalanche-node: closing the Zenoh session: {e}");
    }
    code
}

fn serve(session: &zenoh::Session, p: &Prepared, a: &Args, stop: &AtomicBool) -> ExitCode {
    let steps = node::steps_of(&p.scenario);
    let mut streams = match Streams::declare(session, &p.keys, &p.id, &p.scenario, steps, a.encoding, a.congestion) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("avalanche-node: error: {e}");
            return ExitCode::FAILURE;
        }
    };
    eprintln!("avalanche-node: {} ({steps} states) on {} (zenoh id {})", p.scenario.name, p.keys.state, session.zid());
    if a.wait_subscriber {
        eprintln!("avalanche-node: waiting for a subscriber of {}", p.keys.state);
        match streams.wait_for_subscriber(stop) {
            Ok(true) => {}
            Ok(false) => {
                let _ = streams.publish_status(crate::payload::Status::Stopped { reason: "signal".into(), steps: 0 });
                return ExitCode::from(EXIT_STOPPED);
            }
            Err(e) => {
                eprintln!("avalanche-node: error: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let outcome = node::run(&mut streams, &p.scenario, p.pace, stop);
    match outcome {
        Outcome::Finished { steps } => {
            eprintln!("avalanche-node: finished, {steps} states published");
            if a.hold {
                eprintln!("avalanche-node: holding (queryables and liveliness) until SIGINT/SIGTERM");
                while !node::sleep_unless_stopped(Duration::from_secs(3600), stop) {}
            }
            ExitCode::SUCCESS
        }
        Outcome::Stopped { steps } => {
            eprintln!("avalanche-node: stopped by a signal after {steps} states");
            ExitCode::from(EXIT_STOPPED)
        }
        Outcome::Failed { reason, steps } => {
            eprintln!("avalanche-node: error: {reason} (after {steps} states)");
            ExitCode::FAILURE
        }
    }
}
