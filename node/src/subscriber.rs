//! The reader of a node's run: every state, in order of `seq`, exactly once, whatever the
//! network lost on the way (the same algorithm as the Python reader, `python/avalanche_simsol/stream.py`).
//!
//! A [`Reader`] subscribes to the node's state and status keys and to its liveliness tokens. A
//! thread of its own handles what arrives, at the pace of the network (not of the consumer), and
//! queries the node's history (`<prefix>/<id>/history/*?seq=A..B`, in chunks) as soon as it knows
//! or suspects that states went missing:
//!
//! - a state arrives with a `seq` beyond the first one not received yet (a gap: the start-up
//!   race, a dropped or disconnected link);
//! - a final status (`finished`, `stopped`, `failed`) says how many states the run published;
//! - a `reconnected` status says how many were published while a connection was down;
//! - the node's liveliness token comes back (the reader's own connection came back), or nothing
//!   arrived for [`ReaderOptions::idle`] while the node is reachable: the reader asks the status
//!   queryable how the run stands and the history for every state from the first one not received.
//!
//! States that arrive twice (live and by query) are delivered once. States are kept until the
//! consumer reads them: memory grows with what it has not read yet. A state the node no longer
//! has (beyond its `--history`, or the node gone: it holds `--hold` seconds after the run) is an
//! error naming it, delivered after every state before it; never a silent gap.

use crate::config::Keys;
use crate::no_unwind;
use serde_json::Value;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError};
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};
use zenoh::pubsub::Subscriber;
use zenoh::query::ConsolidationMode;
use zenoh::sample::{Sample, SampleKind};
use zenoh::{Session, Wait};

/// How a [`Reader`] asks and waits.
#[derive(Debug, Clone, Copy)]
pub struct ReaderOptions {
    /// States per history query.
    pub chunk: u64,
    /// Timeout of each query. A query sent while a connection is being re-established can go
    /// unanswered; the reader waits this long before it goes on (and asks again later).
    pub query_timeout: Duration,
    /// After this long with nothing received, ask the node how the run stands.
    pub idle: Duration,
    /// Give up when the node has been unreachable (no liveliness token) for this long.
    pub patience: Duration,
}

impl Default for ReaderOptions {
    fn default() -> Self {
        ReaderOptions {
            chunk: 1000,
            query_timeout: Duration::from_secs(2),
            idle: Duration::from_secs(1),
            patience: Duration::from_secs(60),
        }
    }
}

/// One state of the run.
#[derive(Debug, Clone, PartialEq)]
pub struct State {
    pub seq: u64,
    /// The state message, decoded (JSON or CBOR).
    pub message: Value,
}

enum Event {
    State(Vec<u8>, String),
    Status(Vec<u8>, String),
    /// A liveliness token of the node appeared (Put) or went (Delete).
    Alive(SampleKind, String),
}

/// What the worker has for the consumer.
#[derive(Default)]
struct Inbox {
    /// States received and not delivered yet, by `seq`.
    pending: BTreeMap<u64, Value>,
    /// Every state below this one was received (delivered or pending).
    received: u64,
    /// The final status message and the number of states of the run, once known.
    end: Option<(Value, u64)>,
    /// Why the state `received` cannot be had, once that is known.
    error: Option<String>,
    recovered: u64,
}

impl Inbox {
    fn insert(&mut self, seq: u64, message: Value) -> bool {
        if seq < self.received || self.pending.contains_key(&seq) {
            return false;
        }
        self.pending.insert(seq, message);
        while self.pending.contains_key(&self.received) {
            self.received += 1;
        }
        true
    }
}

struct Shared {
    inbox: Mutex<Inbox>,
    changed: Condvar,
    quit: AtomicBool,
}

impl Shared {
    fn inbox(&self) -> MutexGuard<'_, Inbox> {
        self.inbox.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

/// Reads one node's run; see the module documentation. Dropping it ends its subscriptions and
/// its thread.
pub struct Reader {
    shared: Arc<Shared>,
    next: u64,
    _subscribers: [Subscriber<()>; 3],
}

fn decode(bytes: &[u8], encoding: &str) -> Result<Value, String> {
    match encoding {
        "application/json" => serde_json::from_slice(bytes).map_err(|e| format!("a JSON payload: {e}")),
        "application/cbor" => ciborium::from_reader(bytes).map_err(|e| format!("a CBOR payload: {e}")),
        other => Err(format!("a payload of encoding `{other}` (the node writes application/json or application/cbor)")),
    }
}

fn seq_of(message: &Value) -> Result<u64, String> {
    message["seq"].as_u64().ok_or_else(|| format!("a state message without a seq: {message}"))
}

fn decode_sample(s: &Sample) -> Result<Value, String> {
    decode(&s.payload().to_bytes(), &s.encoding().to_string())
}

impl Reader {
    /// Starts reading the run of node `<prefix>/<id>` (before the node starts, or at any time
    /// during its run or its hold).
    pub fn new(session: &Session, prefix: &str, id: &str, options: ReaderOptions) -> Result<Reader, String> {
        let keys = Keys::new(prefix, id)?;
        let (tx, events) = mpsc::channel();
        let sample = |make: fn(Vec<u8>, String) -> Event| {
            let tx = tx.clone();
            move |s: Sample| {
                no_unwind("the reader's subscriber", || {
                    let _ = tx.send(make(s.payload().to_bytes().into_owned(), s.encoding().to_string()));
                })
            }
        };
        let zerr = |what: &str, e: zenoh::Error| format!("{what}: {}", crate::zenoh_text(&e));
        let state = session
            .declare_subscriber(keys.state.clone())
            .callback(sample(Event::State))
            .wait()
            .map_err(|e| zerr("subscribing to the states", e))?;
        let status = session
            .declare_subscriber(keys.status.clone())
            .callback(sample(Event::Status))
            .wait()
            .map_err(|e| zerr("subscribing to the status", e))?;
        let alive = session
            .liveliness()
            .declare_subscriber(keys.alive.clone())
            .history(true)
            .callback(move |s: Sample| {
                let _ = tx.send(Event::Alive(s.kind(), s.key_expr().to_string()));
            })
            .wait()
            .map_err(|e| zerr("watching the node's liveliness", e))?;
        let shared = Arc::new(Shared {
            inbox: Mutex::new(Inbox::default()),
            changed: Condvar::new(),
            quit: AtomicBool::new(false),
        });
        let mut worker = Worker {
            session: session.clone(),
            keys,
            options,
            events,
            shared: shared.clone(),
            alive: BTreeSet::new(),
            unreachable_since: Some(Instant::now()),
            refusals: Vec::new(),
            gap_fetched: None,
        };
        std::thread::Builder::new()
            .name("reader".into())
            .spawn(move || {
                let mut outcome = Err("the reader's thread ended".to_string());
                no_unwind("the reader", || outcome = worker.run());
                let mut inbox = worker.shared.inbox();
                if let Err(e) = outcome
                    && inbox.error.is_none()
                {
                    inbox.error = Some(e);
                }
                worker.shared.changed.notify_all();
            })
            .map_err(|e| format!("cannot start the reader's thread: {e}"))?;
        Ok(Reader { shared, next: 0, _subscribers: [state, status, alive] })
    }

    /// The next state in order of `seq`; `Ok(None)` once the run's final status is known and
    /// every state before it was delivered; an error when the next state cannot be had.
    pub fn recv(&mut self) -> Result<Option<State>, String> {
        let mut inbox = self.shared.inbox();
        loop {
            if let Some(message) = inbox.pending.remove(&self.next) {
                self.next += 1;
                return Ok(Some(State { seq: self.next - 1, message }));
            }
            if inbox.end.as_ref().is_some_and(|(_, steps)| self.next >= *steps) {
                return Ok(None);
            }
            if let Some(e) = &inbox.error {
                return Err(e.clone());
            }
            inbox = self.shared.changed.wait(inbox).unwrap_or_else(PoisonError::into_inner);
        }
    }

    /// The final status message (`finished`, `stopped` or `failed`), once received.
    pub fn final_status(&self) -> Option<Value> {
        self.shared.inbox().end.as_ref().map(|(m, _)| m.clone())
    }

    /// How many states came from the history rather than live.
    pub fn recovered(&self) -> u64 {
        self.shared.inbox().recovered
    }
}

impl Drop for Reader {
    fn drop(&mut self) {
        self.shared.quit.store(true, Ordering::Relaxed);
    }
}

/// The reader's thread: what arrives, and the queries.
struct Worker {
    session: Session,
    keys: Keys,
    options: ReaderOptions,
    events: Receiver<Event>,
    shared: Arc<Shared>,
    alive: BTreeSet<String>,
    /// Since when the node has been unreachable (no token), if it is.
    unreachable_since: Option<Instant>,
    /// Error replies of the history, kept for the message when a state cannot be had.
    refusals: Vec<String>,
    /// The first missing state a gap was last fetched for, and when: one query per gap and
    /// [`ReaderOptions::idle`], not one per state that arrives beyond it.
    gap_fetched: Option<(u64, Instant)>,
}

impl Worker {
    /// Until every state of the run is in, or one cannot be had (the error), or the reader is gone.
    fn run(&mut self) -> Result<(), String> {
        while !self.shared.quit.load(Ordering::Relaxed) {
            let end = self.shared.inbox().end.as_ref().map(|(_, steps)| *steps);
            if let Some(steps) = end {
                if self.received() < steps {
                    self.fetch(self.received(), Some(steps))?;
                }
                if self.received() < steps {
                    return Err(self.unavailable(&format!("the run published {steps} states")));
                }
                return Ok(());
            }
            match self.events.recv_timeout(self.options.idle) {
                Ok(e) => self.handle(e)?,
                Err(RecvTimeoutError::Timeout) => match self.unreachable_since {
                    Some(since) if since.elapsed() >= self.options.patience => {
                        return Err(self.unavailable(&format!(
                            "the node {} has been unreachable for {:.0} s (no liveliness token)",
                            self.keys.base,
                            since.elapsed().as_secs_f64()
                        )));
                    }
                    // Its token coming back brings a catch-up; until then a query would only wait.
                    Some(_) => {}
                    None => self.catch_up()?,
                },
                Err(RecvTimeoutError::Disconnected) => return Err("the reader's subscriptions ended".into()),
            }
        }
        Ok(())
    }

    fn received(&self) -> u64 {
        self.shared.inbox().received
    }

    fn unavailable(&self, why: &str) -> String {
        let said = if self.refusals.is_empty() {
            String::new()
        } else {
            format!("; the node said: {}", self.refusals.join("; "))
        };
        format!("state {} of {} cannot be had: {why}{said}", self.received(), self.keys.base)
    }

    /// Keeps a state for the consumer; true if it was new.
    fn keep(&self, seq: u64, message: Value) -> bool {
        let new = self.shared.inbox().insert(seq, message);
        if new {
            self.shared.changed.notify_all();
        }
        new
    }

    fn handle(&mut self, e: Event) -> Result<(), String> {
        match e {
            Event::State(bytes, enc) => {
                let message = decode(&bytes, &enc)?;
                let seq = seq_of(&message)?;
                let first_missing = self.received();
                let again =
                    self.gap_fetched.is_none_or(|(f, at)| f != first_missing || at.elapsed() >= self.options.idle);
                if self.keep(seq, message) && seq > first_missing && again {
                    self.gap_fetched = Some((first_missing, Instant::now()));
                    self.fetch(first_missing, Some(seq))?;
                }
            }
            Event::Status(bytes, enc) => self.status(decode(&bytes, &enc)?)?,
            Event::Alive(SampleKind::Put, token) => {
                self.alive.insert(token);
                self.unreachable_since = None;
                self.catch_up()?;
            }
            Event::Alive(SampleKind::Delete, token) => {
                self.alive.remove(&token);
                if self.alive.is_empty() {
                    self.unreachable_since.get_or_insert_with(Instant::now);
                }
            }
        }
        Ok(())
    }

    fn status(&mut self, m: Value) -> Result<(), String> {
        match m["status"].as_str() {
            Some("finished" | "stopped" | "failed") => {
                let steps = m["steps"].as_u64().ok_or_else(|| format!("a final status without steps: {m}"))?;
                self.shared.inbox().end = Some((m, steps));
                self.shared.changed.notify_all();
            }
            Some("reconnected") => {
                if let Some(published) = m["published"].as_u64() {
                    self.fetch(self.received(), Some(published))?;
                }
            }
            _ => {}
        }
        Ok(())
    }

    /// Asks how the run stands (the status queryable) and for every state not received yet.
    fn catch_up(&mut self) -> Result<(), String> {
        let replies = self
            .session
            .get(self.keys.status.clone())
            .timeout(self.options.query_timeout)
            .wait()
            .map_err(|e| format!("asking the node's status: {}", crate::zenoh_text(&e)))?;
        while let Ok(reply) = replies.recv() {
            if let Ok(sample) = reply.result() {
                self.status(decode_sample(sample)?)?;
            }
        }
        let end = self.shared.inbox().end.as_ref().map(|(_, steps)| *steps);
        self.fetch(self.received(), end)
    }

    /// Queries the history for the states `from ≤ seq < to` (`to = None`: up to the last one
    /// published), in chunks, keeping those not had yet.
    fn fetch(&mut self, from: u64, to: Option<u64>) -> Result<(), String> {
        let mut a = from;
        while to.is_none_or(|to| a < to) {
            let b = to.map_or(a + self.options.chunk, |to| to.min(a + self.options.chunk));
            let got = self.query(a, b)?;
            if to.is_none() && got < b - a {
                break;
            }
            a = b;
        }
        Ok(())
    }

    /// One history query; returns the number of states it brought (new or not).
    fn query(&mut self, a: u64, b: u64) -> Result<u64, String> {
        let selector = format!("{}/history/*?seq={a}..{b}", self.keys.base);
        let replies = self
            .session
            .get(selector.as_str())
            .consolidation(ConsolidationMode::None)
            .timeout(self.options.query_timeout)
            .wait()
            .map_err(|e| format!("querying {selector}: {}", crate::zenoh_text(&e)))?;
        let mut got = 0;
        while let Ok(reply) = replies.recv() {
            match reply.result() {
                Ok(sample) => {
                    let message = decode_sample(sample)?;
                    got += 1;
                    if self.keep(seq_of(&message)?, message) {
                        self.shared.inbox().recovered += 1;
                    }
                }
                Err(e) => {
                    let text = e.payload().try_to_string().map_or_else(|_| "(not text)".into(), |t| t.into_owned());
                    if !self.refusals.contains(&text) {
                        self.refusals.push(text);
                    }
                }
            }
        }
        Ok(got)
    }
}
