//! The session and what the node declares on it, and the run that publishes every step.

use crate::config::Keys;
use crate::history::{self, History};
use crate::links::{self, Links};
use crate::payload::{Format, LinkLoss, ScenarioMessage, StateMessage, Status, StatusMessage, event_status};
use crate::{no_unwind, say, zenoh_text};
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, DEFAULT_MAX_STEPS, Event, SimError};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::mpsc::{self, RecvTimeoutError};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};
use zenoh::bytes::ZBytes;
use zenoh::liveliness::LivelinessToken;
use zenoh::matching::MatchingListener;
use zenoh::pubsub::{Publisher, Subscriber};
use zenoh::qos::CongestionControl;
use zenoh::query::{Query, Queryable};
use zenoh::sample::{Sample, SampleKind};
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

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

fn zerr(what: &str, e: zenoh::Error) -> String {
    format!("{what}: {}", zenoh_text(&e))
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

/// How long to wait for a liveliness query (the check that an id is free).
const ID_CHECK_TIMEOUT: Duration = Duration::from_secs(5);

/// Fails if another node already has the liveliness token of `keys` (the same prefix and id).
pub fn check_id_free(session: &Session, keys: &Keys) -> Result<(), String> {
    let replies = session
        .liveliness()
        .get(keys.alive.clone())
        .timeout(ID_CHECK_TIMEOUT)
        .wait()
        .map_err(|e| zerr("asking whether the id is taken", e))?;
    while let Ok(reply) = replies.recv() {
        if let Ok(sample) = reply.result() {
            return Err(taken(keys, sample.key_expr().as_str()));
        }
    }
    Ok(())
}

fn taken(keys: &Keys, token: &str) -> String {
    format!(
        "another node publishes under {} (its liveliness token {token} is alive): two nodes with one id \
         would interleave their states; give this one another --id (or --prefix)",
        keys.base
    )
}

/// The status publisher, shared by the run and the connection watch, with the last lifecycle
/// message (`started` or the final one) for the status queryable and for repeating on reconnect.
pub struct StatusOut {
    id: String,
    format: Format,
    publisher: Publisher<'static>,
    /// The last `started` or final status, and whether it is final.
    lifecycle: Mutex<Option<(ZBytes, bool)>>,
}

impl StatusOut {
    /// Publishes a status message.
    pub fn publish(&self, s: Status) -> Result<(), String> {
        let lifecycle = matches!(s, Status::Started { .. }) || s.is_final();
        let is_final = s.is_final();
        let bytes = ZBytes::from(self.format.encode(&StatusMessage::new(&self.id, s))?);
        if lifecycle {
            *lock(&self.lifecycle) = Some((bytes.clone(), is_final));
        }
        self.publisher.put(bytes).wait().map_err(|e| zerr("publishing a status", e))
    }

    /// Publishes the final status again, once the run is over (a subscriber that reconnects
    /// learns how the run ended); does nothing before.
    pub fn republish_final(&self) -> Result<(), String> {
        match lock(&self.lifecycle).clone() {
            Some((bytes, true)) => self.publisher.put(bytes).wait().map_err(|e| zerr("publishing a status", e)),
            _ => Ok(()),
        }
    }

    /// Whether a subscriber of the status key is known now.
    pub fn has_subscriber(&self) -> bool {
        self.publisher.matching_status().wait().is_ok_and(|m| m.matching())
    }

    fn lifecycle(&self) -> Option<ZBytes> {
        lock(&self.lifecycle).as_ref().map(|(b, _)| b.clone())
    }
}

/// How the node publishes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub format: Format,
    pub congestion: Congestion,
    /// States the history keeps.
    pub history: u64,
}

/// How the wait for a settled network ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Settled {
    /// Nothing changed for the quiet period.
    Quiet,
    /// Still changing at the bound; the run starts anyway.
    StillChanging,
    /// A signal or a conflict stopped the wait.
    Halted,
}

/// What a node declares on its session: the state and status publishers; the state, status,
/// scenario and history queryables; its liveliness token and the watch for another node's token
/// under the same id; the connection watch. Dropping it undeclares them all.
pub struct Streams {
    // Fields drop in this order: the matching listener before the publisher it listens to.
    _matching: MatchingListener<()>,
    id: String,
    format: Format,
    state: Publisher<'static>,
    status: Arc<StatusOut>,
    history: Arc<Mutex<History>>,
    published: Arc<AtomicU64>,
    conflict: Arc<Mutex<Option<String>>>,
    links: Arc<Links>,
    buf: Vec<u8>,
    seq: u64,
    _state_query: Queryable<()>,
    _status_query: Queryable<()>,
    _scenario_query: Queryable<()>,
    _history_query: Queryable<()>,
    /// After the queryable that admits to it.
    _answerer: Arc<history::Answerer>,
    _others: Subscriber<()>,
    _alive: LivelinessToken,
}

impl Streams {
    /// Declares everything for `scenario` under `keys` (`steps` = number of states of the run).
    /// Another node's liveliness token under the same id, seen at any time, records a conflict
    /// and sets `halt`.
    pub fn declare(
        session: &Session,
        keys: &Keys,
        id: &str,
        scenario: &Scenario,
        steps: u64,
        settings: Settings,
        halt: Arc<AtomicBool>,
    ) -> Result<Streams, String> {
        let format = settings.format;
        let state = session
            .declare_publisher(keys.state.clone())
            .encoding(format.encoding())
            .congestion_control(settings.congestion.zenoh())
            .wait()
            .map_err(|e| zerr("declaring the state publisher", e))?;
        // Lifecycle messages are rare and must all arrive: always blocking.
        let status = Arc::new(StatusOut {
            id: id.to_string(),
            format,
            publisher: session
                .declare_publisher(keys.status.clone())
                .encoding(format.encoding())
                .congestion_control(CongestionControl::Block)
                .wait()
                .map_err(|e| zerr("declaring the status publisher", e))?,
            lifecycle: Mutex::new(None),
        });
        let history = Arc::new(Mutex::new(History::new(settings.history)));
        let published = Arc::new(AtomicU64::new(0));
        let links = Arc::new(Links::start(session.clone(), published.clone(), status.clone())?);
        let l = links.clone();
        let matching = state
            .matching_listener()
            .callback(move |_| l.touch())
            .wait()
            .map_err(|e| zerr("declaring a matching listener", e))?;

        let (h, enc, key, sid) = (history.clone(), format.encoding(), keys.state.clone(), id.to_string());
        let state_query = session
            .declare_queryable(keys.state.clone())
            .callback(move |q: Query| {
                no_unwind("the state queryable", || {
                    let last = lock(&h).last();
                    let r = match last
                        .map(|(seq, record)| format.encode(&StateMessage { scenario: &sid, seq, record: &record }))
                    {
                        Some(Ok(bytes)) => q.reply(key.clone(), bytes).encoding(enc.clone()).wait(),
                        Some(Err(e)) => q.reply_err(format!("encoding the state: {e}")).wait(),
                        None => q.reply_err("no state published yet").wait(),
                    };
                    if let Err(e) = r {
                        say!("replying to a state query: {}", zenoh_text(&e));
                    }
                })
            })
            .wait()
            .map_err(|e| zerr("declaring the state queryable", e))?;

        let (s, enc, key) = (status.clone(), format.encoding(), keys.status.clone());
        let status_query = session
            .declare_queryable(keys.status.clone())
            .callback(move |q: Query| {
                no_unwind("the status queryable", || {
                    let r = match s.lifecycle() {
                        Some(bytes) => q.reply(key.clone(), bytes).encoding(enc.clone()).wait(),
                        None => q.reply_err("the run has not started yet").wait(),
                    };
                    if let Err(e) = r {
                        say!("replying to a status query: {}", zenoh_text(&e));
                    }
                })
            })
            .wait()
            .map_err(|e| zerr("declaring the status queryable", e))?;

        let scenario_bytes =
            ZBytes::from(format.encode(&ScenarioMessage::new(id, scenario, steps, settings.history))?);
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

        let answerer = Arc::new(history::Answerer::start(history.clone(), keys.base.clone(), id.to_string(), format)?);
        let a = answerer.clone();
        let history_query = session
            .declare_queryable(keys.history.clone())
            .callback(move |q: Query| no_unwind("the history queryable", || a.admit(q)))
            .wait()
            .map_err(|e| zerr("declaring the history queryable", e))?;

        let own = session.zid().to_string();
        let conflict: Arc<Mutex<Option<String>>> = Arc::new(Mutex::new(None));
        let (c, k) = (conflict.clone(), keys.clone());
        let others = session
            .liveliness()
            .declare_subscriber(keys.alive.clone())
            .callback(move |s: Sample| {
                no_unwind("the liveliness watch", || {
                    let token = s.key_expr().as_str();
                    if s.kind() == SampleKind::Put && token.rsplit('/').next() != Some(own.as_str()) {
                        let mut c = lock(&c);
                        if c.is_none() {
                            *c = Some(taken(&k, token));
                        }
                        halt.store(true, Ordering::Relaxed);
                    }
                })
            })
            .wait()
            .map_err(|e| zerr("declaring the liveliness watch", e))?;
        let alive = session
            .liveliness()
            .declare_token(keys.alive_of(&session.zid().to_string())?)
            .wait()
            .map_err(|e| zerr("declaring the liveliness token", e))?;

        Ok(Streams {
            _matching: matching,
            id: id.to_string(),
            format,
            state,
            status,
            history,
            published,
            conflict,
            links,
            buf: Vec::with_capacity(1024),
            seq: 0,
            _state_query: state_query,
            _status_query: status_query,
            _scenario_query: scenario_query,
            _history_query: history_query,
            _answerer: answerer,
            _others: others,
            _alive: alive,
        })
    }

    /// Number of states published so far (the next state's `seq`).
    pub fn published(&self) -> u64 {
        self.seq
    }

    /// Another node's token under the same id, if one was seen.
    pub fn conflict(&self) -> Option<String> {
        lock(&self.conflict).clone()
    }

    /// Publishes one state with the next sequence number and keeps it in the history.
    pub fn publish_state(&mut self, r: &Record) -> Result<(), String> {
        self.format.encode_into(&StateMessage { scenario: &self.id, seq: self.seq, record: r }, &mut self.buf)?;
        // Kept before it goes out, so that whoever has received state n can query it and any before.
        lock(&self.history).push(r)?;
        self.state.put(ZBytes::from(self.buf.as_slice())).wait().map_err(|e| zerr("publishing a state", e))?;
        self.seq += 1;
        self.published.store(self.seq, Ordering::Relaxed);
        Ok(())
    }

    /// Publishes a lifecycle message.
    pub fn publish_status(&self, s: Status) -> Result<(), String> {
        self.status.publish(s)
    }

    /// Waits until a subscriber matches the state key; false if `stop` was set first.
    pub fn wait_for_subscriber(&self, stop: &AtomicBool) -> Result<bool, String> {
        loop {
            if self.state.matching_status().wait().map_err(|e| zerr("matching status", e))?.matching() {
                return Ok(true);
            }
            if sleep_unless_stopped(links::POLL, stop) {
                return Ok(false);
            }
        }
    }

    /// Waits until the session's connections and the state key's matching status have not
    /// changed for `quiet` (at most `10 × quiet`), so that the declarations of subscribers that
    /// exist already have reached the node before it publishes step 0.
    pub fn settle(&self, quiet: Duration, halt: &AtomicBool) -> Settled {
        let start = Instant::now();
        loop {
            if halt.load(Ordering::Relaxed) {
                return Settled::Halted;
            }
            if self.links.quiet_for() >= quiet {
                return Settled::Quiet;
            }
            if start.elapsed() >= quiet * 10 {
                return Settled::StillChanging;
            }
            std::thread::sleep(links::POLL.min(quiet));
        }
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

/// Slowest `--pace` (a thousand times slower than real time) and fastest (a million times faster;
/// beyond it the run is as fast as possible anyway).
pub const PACE_RANGE: (f64, f64) = (1e-3, 1e6);

impl Pace {
    /// From the `--pace` value: 0 = as fast as possible, otherwise real time × factor, the factor
    /// in [`PACE_RANGE`].
    pub fn from_factor(f: f64) -> Result<Pace, String> {
        let (lo, hi) = PACE_RANGE;
        if !(f == 0.0 || (f >= lo && f <= hi)) {
            return Err(format!(
                "--pace {}: give 0 (as fast as possible) or a factor in [{}, {}] (1 = real time, 10 = ten times \
                 faster, 0.1 = ten times slower)",
                crate::number(f),
                crate::number(lo),
                crate::number(hi)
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
    /// Every state was published; `link_losses` are the connections that closed meanwhile.
    Finished { steps: u64, link_losses: Vec<LinkLoss> },
    /// A signal stopped it.
    Stopped { steps: u64 },
    /// The simulation or a publication failed.
    Failed { reason: String, steps: u64 },
    /// Another node appeared under the same id.
    Conflict { reason: String, steps: u64 },
}

enum SinkError {
    Halted,
    Publish(String),
}

/// The number of states a run of `s` publishes.
pub fn steps_of(s: &Scenario) -> u64 {
    runner::output_times(s.t_end, s.output_dt).count() as u64
}

/// Runs `scenario`, publishing a `started` status, every state (with events as status messages
/// before the state that follows them), and a final `finished`, `stopped` or `failed` status.
/// `halt` (a signal, or another node under the same id) stops the run, also within a solver step.
pub fn run(streams: &mut Streams, scenario: &Scenario, pace: Pace, halt: &AtomicBool) -> Outcome {
    let ts = scenario.params.scales.time();
    let steps = steps_of(scenario);
    let history = lock(&streams.history).capacity();
    let started = Status::Started {
        version: crate::VERSION,
        steps,
        t_end_s: scenario.t_end * ts,
        output_dt_s: scenario.output_dt * ts,
        pace: pace.factor(),
        history,
    };
    if let Err(reason) = streams.publish_status(started) {
        return Outcome::Failed { reason, steps: 0 };
    }
    streams.links.begin_run();
    let t0 = Instant::now();
    let streams = RefCell::new(streams);
    let event_error: RefCell<Option<String>> = RefCell::new(None);
    let budget = Budget { max_steps: DEFAULT_MAX_STEPS, deadline: None, cancel: Some(halt) };
    let result = runner::run_within(
        scenario,
        runner::Follow::Stations,
        &budget,
        |r: &Record| -> Result<(), SinkError> {
            if let Some(e) = event_error.borrow_mut().take() {
                return Err(SinkError::Publish(e));
            }
            if let Pace::RealTime { factor } = pace {
                let due = Duration::try_from_secs_f64(r.t * ts / factor).unwrap_or(Duration::MAX);
                if sleep_unless_stopped(due.saturating_sub(t0.elapsed()), halt) {
                    return Err(SinkError::Halted);
                }
            }
            if halt.load(Ordering::Relaxed) {
                return Err(SinkError::Halted);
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
    let done = streams.published();
    let link_losses = streams.links.end_run();
    // An event after the last state whose status could not be published.
    let result = match (result, event_error.into_inner()) {
        (Ok(_), Some(e)) => Err(RunError::Sink(SinkError::Publish(e))),
        (r, _) => r,
    };
    let halted = |l: Vec<LinkLoss>| match streams.conflict() {
        Some(reason) => (
            Outcome::Conflict { reason: reason.clone(), steps: done },
            Status::Failed { reason, steps: done, link_losses: l },
        ),
        None => {
            (Outcome::Stopped { steps: done }, Status::Stopped { reason: "signal".into(), steps: done, link_losses: l })
        }
    };
    let failed = |reason: String, l| {
        (
            Outcome::Failed { reason: reason.clone(), steps: done },
            Status::Failed { reason, steps: done, link_losses: l },
        )
    };
    let (outcome, status) = match result {
        Ok(summary) => (
            Outcome::Finished { steps: done, link_losses: link_losses.clone() },
            Status::Finished { steps: done, mode: summary.last.mode.name(), time: summary.last.t * ts, link_losses },
        ),
        Err(RunError::Sink(SinkError::Halted) | RunError::Sim(SimError::Cancelled { .. })) => halted(link_losses),
        Err(RunError::Sink(SinkError::Publish(reason))) => failed(reason, link_losses),
        Err(RunError::Sim(e)) => failed(format!("simulation failed: {e}"), link_losses),
        Err(RunError::Field(e)) => failed(format!("following the probes and sections failed: {e}"), link_losses),
    };
    match streams.publish_status(status) {
        Ok(()) => outcome,
        Err(e) => match outcome {
            Outcome::Failed { reason, steps } => Outcome::Failed { reason: format!("{reason}; then {e}"), steps },
            Outcome::Conflict { reason, steps } => Outcome::Conflict { reason: format!("{reason}; then {e}"), steps },
            _ => Outcome::Failed { reason: e, steps: done },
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
        assert_eq!(Pace::from_factor(1e-3).unwrap(), Pace::RealTime { factor: 1e-3 });
        assert_eq!(Pace::from_factor(1e6).unwrap(), Pace::RealTime { factor: 1e6 });
        for (bad, shown) in [
            (-1.0, "-1"),
            (f64::NAN, "NaN"),
            (f64::INFINITY, "inf"),
            (1e-300, "1e-300"),
            (9.9e-4, "9.9e-4"),
            (1.01e6, "1010000"),
            (5e-324, "5e-324"),
        ] {
            let e = Pace::from_factor(bad).unwrap_err();
            assert!(e.starts_with(&format!("--pace {shown}: ")) && e.contains("[0.001, 1000000]"), "{bad}: {e}");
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
