//! The session and what the node declares on it, and the run that publishes every step.

use crate::config::Keys;
use crate::payload::{Format, ScenarioMessage, StateMessage, Status, StatusMessage, event_status};
use crate::{no_unwind, say, zenoh_text};
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, DEFAULT_MAX_STEPS, Event, SimError};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};
use zenoh::bytes::ZBytes;
use zenoh::liveliness::LivelinessToken;
use zenoh::pubsub::Publisher;
use zenoh::qos::CongestionControl;
use zenoh::query::{Query, Queryable};
use zenoh::{Config, Session, Wait};

/// Whether the state publisher blocks or drops when the network cannot keep up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Congestion {
    /// Never lose a state: a put waits for room (a logger sees every step).
    Block,
    /// Drop states that do not fit (a live dashboard stays current).
    Drop,
}

impl Congestion {
    fn zenoh(self) -> CongestionControl {
        match self {
            Congestion::Block => CongestionControl::Block,
            Congestion::Drop => CongestionControl::Drop,
        }
    }
}

/// One attempt at opening the session.
enum Attempt {
    Opened(Session),
    Failed(String),
    /// `give_up_after` passed while the attempt was still under way.
    TimedOut,
    Stopped,
}

/// Opens the session on a thread of its own, so that neither a Zenoh configuration that makes
/// the open wait (`connect/timeout_ms: -1`) nor a slow network can keep the node from giving up
/// at `deadline` or from stopping on `stop`.
fn open_once(config: Config, deadline: Instant, stop: &AtomicBool) -> Attempt {
    let (tx, rx) = mpsc::channel();
    let spawned = std::thread::Builder::new().name("zenoh-open".into()).spawn(move || {
        let _ = tx.send(zenoh::open(config).wait());
    });
    if let Err(e) = spawned {
        return Attempt::Failed(format!("cannot start a thread: {e}"));
    }
    loop {
        match rx.recv_timeout(Duration::from_millis(20)) {
            Ok(Ok(s)) => return Attempt::Opened(s),
            Ok(Err(e)) => return Attempt::Failed(zenoh_text(&e)),
            Err(RecvTimeoutError::Disconnected) => return Attempt::Failed("the open ended without a result".into()),
            Err(RecvTimeoutError::Timeout) if stop.load(Ordering::Relaxed) => return Attempt::Stopped,
            Err(RecvTimeoutError::Timeout) if Instant::now() >= deadline => return Attempt::TimedOut,
            Err(RecvTimeoutError::Timeout) => {}
        }
    }
}

/// Opens the session, retrying with exponential back-off (0.25 s doubling to 4 s) until it
/// opens, `give_up_after` has passed, or `stop` is set. Each failure is reported on stderr.
pub fn open_with_retry(config: &Config, give_up_after: Duration, stop: &AtomicBool) -> Result<Session, String> {
    let start = Instant::now();
    let deadline = start.checked_add(give_up_after).unwrap_or(start);
    let mut delay = Duration::from_millis(250);
    let mut attempt = 1u32;
    let gave_up = |attempt: u32, why: &str| {
        format!(
            "cannot open the Zenoh session: gave up after {attempt} attempts in {:.1} s (--connect-timeout {} s): {why}",
            start.elapsed().as_secs_f64(),
            give_up_after.as_secs_f64()
        )
    };
    loop {
        let e = match open_once(config.clone(), deadline, stop) {
            Attempt::Opened(s) => return Ok(s),
            Attempt::Stopped => return Err("stopped by a signal while connecting".into()),
            Attempt::TimedOut => {
                return Err(gave_up(
                    attempt,
                    "the last attempt was still under way (Zenoh retries on its own when the config's \
                     connect/timeout_ms is not 0)",
                ));
            }
            Attempt::Failed(e) => e,
        };
        let elapsed = start.elapsed();
        if elapsed >= give_up_after {
            return Err(gave_up(attempt, &e));
        }
        let wait = delay.min(give_up_after - elapsed);
        say!("cannot open the Zenoh session (attempt {attempt}): {e}; retrying in {:.2} s", wait.as_secs_f64());
        if sleep_unless_stopped(wait, stop) {
            return Err("stopped by a signal while connecting".into());
        }
        delay = (delay * 2).min(Duration::from_secs(4));
        attempt += 1;
    }
}

/// Sleeps `d` in short slices; returns true as soon as `stop` is set.
pub fn sleep_unless_stopped(d: Duration, stop: &AtomicBool) -> bool {
    let end = Instant::now().checked_add(d);
    loop {
        if stop.load(Ordering::Relaxed) {
            return true;
        }
        let now = Instant::now();
        let left = end.map_or(Duration::from_millis(20), |end| end.saturating_duration_since(now));
        if left.is_zero() {
            return false;
        }
        std::thread::sleep(left.min(Duration::from_millis(20)));
    }
}

type Latest = Arc<Mutex<Option<ZBytes>>>;

/// What a node declares on its session: the state and status publishers, the state and scenario
/// queryables and the liveliness token. Dropping it undeclares them all.
pub struct Streams {
    id: String,
    format: Format,
    state: Publisher<'static>,
    status: Publisher<'static>,
    latest: Latest,
    buf: Vec<u8>,
    seq: u64,
    _state_query: Queryable<()>,
    _scenario_query: Queryable<()>,
    _alive: LivelinessToken,
}

fn zerr(what: &str, e: zenoh::Error) -> String {
    format!("{what}: {}", zenoh_text(&e))
}

impl Streams {
    /// Declares everything for `scenario` under `keys` (`steps` = number of states of the run).
    pub fn declare(
        session: &Session,
        keys: &Keys,
        id: &str,
        scenario: &Scenario,
        steps: u64,
        format: Format,
        congestion: Congestion,
    ) -> Result<Streams, String> {
        let state = session
            .declare_publisher(keys.state.clone())
            .encoding(format.encoding())
            .congestion_control(congestion.zenoh())
            .wait()
            .map_err(|e| zerr("declaring the state publisher", e))?;
        // Lifecycle messages are rare and must all arrive: always blocking.
        let status = session
            .declare_publisher(keys.status.clone())
            .encoding(format.encoding())
            .congestion_control(CongestionControl::Block)
            .wait()
            .map_err(|e| zerr("declaring the status publisher", e))?;

        let latest: Latest = Arc::new(Mutex::new(None));
        let (l, enc, key) = (latest.clone(), format.encoding(), keys.state.clone());
        let state_query = session
            .declare_queryable(keys.state.clone())
            .callback(move |q: Query| {
                no_unwind("the state queryable", || {
                    let last = l.lock().unwrap_or_else(PoisonError::into_inner).clone();
                    let r = match last {
                        Some(z) => q.reply(key.clone(), z).encoding(enc.clone()).wait(),
                        None => q.reply_err("no state published yet").wait(),
                    };
                    if let Err(e) = r {
                        say!("replying to a state query: {}", zenoh_text(&e));
                    }
                })
            })
            .wait()
            .map_err(|e| zerr("declaring the state queryable", e))?;

        let scenario_bytes = ZBytes::from(format.encode(&ScenarioMessage::new(id, scenario, steps))?);
        let (enc, key) = (format.encoding(), keys.scenario.clone());
        let scenario_query = session
            .declare_queryable(keys.scenario.clone())
            .callback(move |q: Query| {
                no_unwind("the scenario queryable", || {
                    if let Err(e) = q.reply(key.clone(), scenario_bytes.clone()).encoding(enc.clone()).wait() {
                        say!("replying to a scenario query: {}", zenoh_text(&e));
                    }
                })
            })
            .wait()
            .map_err(|e| zerr("declaring the scenario queryable", e))?;

        let alive = session
            .liveliness()
            .declare_token(keys.alive.clone())
            .wait()
            .map_err(|e| zerr("declaring the liveliness token", e))?;

        Ok(Streams {
            id: id.to_string(),
            format,
            state,
            status,
            latest,
            buf: Vec::with_capacity(1024),
            seq: 0,
            _state_query: state_query,
            _scenario_query: scenario_query,
            _alive: alive,
        })
    }

    /// Number of states published so far (the next state's `seq`).
    pub fn published(&self) -> u64 {
        self.seq
    }

    /// Publishes one state with the next sequence number and keeps it for the state queryable.
    pub fn publish_state(&mut self, r: &Record) -> Result<(), String> {
        self.format.encode_into(&StateMessage { scenario: &self.id, seq: self.seq, record: r }, &mut self.buf)?;
        let z = ZBytes::from(self.buf.as_slice());
        // Kept before it goes out, so that whoever has received state n gets n or later by query.
        *self.latest.lock().unwrap_or_else(PoisonError::into_inner) = Some(z.clone());
        self.state.put(z).wait().map_err(|e| zerr("publishing a state", e))?;
        self.seq += 1;
        Ok(())
    }

    /// Publishes a lifecycle message.
    pub fn publish_status(&self, s: Status) -> Result<(), String> {
        let bytes = self.format.encode(&StatusMessage::new(&self.id, s))?;
        self.status.put(bytes).wait().map_err(|e| zerr("publishing a status", e))
    }

    /// Waits until a subscriber matches the state key; false if `stop` was set first.
    pub fn wait_for_subscriber(&self, stop: &AtomicBool) -> Result<bool, String> {
        let listener = self.state.matching_listener().wait().map_err(|e| zerr("declaring a matching listener", e))?;
        if self.state.matching_status().wait().map_err(|e| zerr("matching status", e))?.matching() {
            return Ok(true);
        }
        while !stop.load(Ordering::Relaxed) {
            match listener.recv_timeout(Duration::from_millis(50)) {
                Ok(Some(m)) if m.matching() => return Ok(true),
                Ok(_) => {}
                Err(e) => return Err(zerr("waiting for a subscriber", e)),
            }
        }
        Ok(false)
    }
}

/// How the run is paced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Pace {
    /// As fast as the solver and the network allow.
    Fast,
    /// Each state is published when `t_phys / factor` of wall time has passed since the start.
    RealTime { factor: f64 },
}

impl Pace {
    /// From the `--pace` value: 0 = as fast as possible, otherwise real time × factor.
    pub fn from_factor(f: f64) -> Result<Pace, String> {
        if !(f.is_finite() && f >= 0.0) {
            return Err(format!(
                "--pace {f}: give a finite factor ≥ 0 (0 = as fast as possible, 1 = real time, 10 = ten times faster)"
            ));
        }
        Ok(if f == 0.0 { Pace::Fast } else { Pace::RealTime { factor: f } })
    }
    pub fn factor(self) -> f64 {
        match self {
            Pace::Fast => 0.0,
            Pace::RealTime { factor } => factor,
        }
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Every state was published.
    Finished { steps: u64 },
    /// A signal stopped it.
    Stopped { steps: u64 },
    /// The simulation or a publication failed.
    Failed { reason: String, steps: u64 },
}

enum SinkError {
    Stopped,
    Publish(String),
}

/// The number of states a run of `s` publishes.
pub fn steps_of(s: &Scenario) -> u64 {
    runner::output_times(s.t_end, s.output_dt).count() as u64
}

/// Runs `scenario`, publishing a `started` status, every state (with events as status messages
/// before the state that follows them), and a final `finished`, `stopped` or `failed` status.
/// `stop` stops the run, also within a solver step.
pub fn run(streams: &mut Streams, scenario: &Scenario, pace: Pace, stop: &AtomicBool) -> Outcome {
    let ts = scenario.params.scales.time();
    let steps = steps_of(scenario);
    let started = Status::Started {
        steps,
        t_end_s: scenario.t_end * ts,
        output_dt_s: scenario.output_dt * ts,
        pace: pace.factor(),
    };
    if let Err(reason) = streams.publish_status(started) {
        return Outcome::Failed { reason, steps: 0 };
    }
    let t0 = Instant::now();
    let streams = RefCell::new(streams);
    let event_error: RefCell<Option<String>> = RefCell::new(None);
    let budget = Budget { max_steps: DEFAULT_MAX_STEPS, deadline: None, cancel: Some(stop) };
    let result = runner::run_within(
        scenario,
        &budget,
        |r: &Record| -> Result<(), SinkError> {
            if let Some(e) = event_error.borrow_mut().take() {
                return Err(SinkError::Publish(e));
            }
            if let Pace::RealTime { factor } = pace {
                let due = Duration::try_from_secs_f64(r.t * ts / factor).unwrap_or(Duration::MAX);
                if sleep_unless_stopped(due.saturating_sub(t0.elapsed()), stop) {
                    return Err(SinkError::Stopped);
                }
            }
            if stop.load(Ordering::Relaxed) {
                return Err(SinkError::Stopped);
            }
            streams.borrow_mut().publish_state(r).map_err(SinkError::Publish)
        },
        |e: &Event| {
            if let Err(err) = streams.borrow().publish_status(event_status(e, ts)) {
                event_error.borrow_mut().get_or_insert(err);
            }
        },
    );
    let streams = streams.into_inner();
    let steps_done = streams.published();
    // An event after the last state whose status could not be published.
    let result = match (result, event_error.into_inner()) {
        (Ok(_), Some(e)) => Err(RunError::Sink(SinkError::Publish(e))),
        (r, _) => r,
    };
    let (outcome, status) = match result {
        Ok(summary) => (
            Outcome::Finished { steps: steps_done },
            Status::Finished {
                steps: steps_done,
                mode: crate::payload::mode_name(summary.last.mode),
                time: summary.last.t * ts,
            },
        ),
        Err(RunError::Sink(SinkError::Stopped) | RunError::Sim(SimError::Cancelled { .. })) => {
            (Outcome::Stopped { steps: steps_done }, Status::Stopped { reason: "signal".into(), steps: steps_done })
        }
        Err(RunError::Sink(SinkError::Publish(reason))) => (
            Outcome::Failed { reason: reason.clone(), steps: steps_done },
            Status::Failed { reason, steps: steps_done },
        ),
        Err(RunError::Sim(e)) => {
            let reason = format!("simulation failed: {e}");
            (
                Outcome::Failed { reason: reason.clone(), steps: steps_done },
                Status::Failed { reason, steps: steps_done },
            )
        }
    };
    match streams.publish_status(status) {
        Ok(()) => outcome,
        Err(e) => match outcome {
            Outcome::Failed { reason, steps } => Outcome::Failed { reason: format!("{reason}; then {e}"), steps },
            _ => Outcome::Failed { reason: e, steps: steps_done },
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pace_factor_is_checked() {
        assert_eq!(Pace::from_factor(0.0).unwrap(), Pace::Fast);
        assert_eq!(Pace::from_factor(2.5).unwrap(), Pace::RealTime { factor: 2.5 });
        for bad in [-1.0, f64::NAN, f64::INFINITY] {
            assert!(Pace::from_factor(bad).unwrap_err().starts_with("--pace"));
        }
    }

    #[test]
    fn sleep_returns_early_when_stopped() {
        let stop = AtomicBool::new(true);
        assert!(sleep_unless_stopped(Duration::from_secs(3600), &stop));
        let stop = AtomicBool::new(false);
        assert!(!sleep_unless_stopped(Duration::from_millis(1), &stop));
    }
}
