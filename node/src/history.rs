//! The run's states, kept for subscribers that missed some, and the queries that return them.
//!
//! `<prefix>/<id>/history/*?seq=A..B` asks for the states `A ≤ seq < B`, `seq=A..` for those
//! from `A` to the last one published, and `<prefix>/<id>/history/N` for state `N`. The reply
//! is one sample per state, sent in order of `seq`, on the key `<prefix>/<id>/history/<seq>`:
//! one key per state, so that Zenoh's default consolidation, which keeps one reply per key, keeps
//! them all (it hands them over at the end, in no particular order; consolidation `None` keeps
//! the order). The payload is byte for byte the state message published on the state key. States
//! of the range the history no longer holds make one error reply that names them; states not
//! published when the query arrives are absent (ask again later). A malformed request gets an
//! error reply that says how to ask.
//!
//! A state is kept as the few numbers that change from one state to the next ([`History`]); the
//! queries are answered in turn, [`CHUNK`] states of each at a time, by [`WORKERS`] threads
//! ([`Answerer`]), so that a long range neither holds up a short one nor Zenoh's own threads, and
//! a reply never holds more than a chunk of states in memory.

use crate::no_unwind;
use crate::payload::{Format, StateMessage};
use crate::say;
use avalanche_simsol::Mode;
use avalanche_simsol::field::stations::{PROBES, ProbeValues, SECTIONS, SectionValues, StationValues};
use avalanche_simsol::model::{Scales, State};
use avalanche_simsol::outputs::Record;
use std::collections::VecDeque;
use std::sync::{Arc, Condvar, Mutex, MutexGuard, PoisonError};
use zenoh::Wait;
use zenoh::key_expr::KeyExpr;
use zenoh::query::Query;

/// States kept by default: the whole of any run up to this length (about 7 MB without probes).
pub const DEFAULT_CAPACITY: u64 = 100_000;

/// Largest `--history`: 10⁸ states (a run has at most 10⁶, so the history holds at most that).
pub const MAX_CAPACITY: u64 = 100_000_000;

/// What every state of one run shares, and so is not kept per state: the scales and how many
/// probe and section slots are in use.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Layout {
    scales: Scales,
    used: (usize, usize),
}

/// Numbers per state of [`Layout`]: `t`, the six of the state, the event count, one word of
/// flags (modes, validity, arrivals), then per probe in use six numbers and per section two.
const CORE_WORDS: usize = 9;
const PROBE_WORDS: usize = 6;
const SECTION_WORDS: usize = 2;

fn mode_index(m: Mode) -> u64 {
    Mode::ALL.iter().position(|&x| x == m).unwrap_or(0) as u64
}

fn mode_at(i: u64) -> Mode {
    Mode::ALL[(i as usize).min(Mode::ALL.len() - 1)]
}

impl Layout {
    fn of(r: &Record) -> Layout {
        Layout { scales: r.scales, used: r.stations.used }
    }

    fn words(&self) -> usize {
        CORE_WORDS + PROBE_WORDS * self.used.0 + SECTION_WORDS * self.used.1
    }

    /// The numbers of `r` (of this layout) appended to `out`, every `f64` by its bits.
    fn pack(&self, r: &Record, out: &mut VecDeque<u64>) {
        let Record { t, y, mode, mode_y, valid, events, scales: _, stations } = *r;
        let StationValues { probes, sections, used: _ } = stations;
        let mut flags = mode_index(mode) | mode_index(mode_y) << 3 | u64::from(valid) << 6;
        for (k, p) in probes.iter().take(self.used.0).enumerate() {
            flags |= u64::from(p.arrived) << (7 + k);
        }
        out.push_back(t.to_bits());
        out.extend(y.iter().map(|v| v.to_bits()));
        out.push_back(events);
        out.push_back(flags);
        for p in probes.iter().take(self.used.0) {
            let ProbeValues { depth_m, u_m_per_s, v_m_per_s, speed_m_per_s, pressure_pa, arrived: _, arrival_s } = *p;
            out.extend([depth_m, u_m_per_s, v_m_per_s, speed_m_per_s, pressure_pa, arrival_s].map(f64::to_bits));
        }
        for c in sections.iter().take(self.used.1) {
            let SectionValues { flux_m3_per_s, volume_m3 } = *c;
            out.extend([flux_m3_per_s, volume_m3].map(f64::to_bits));
        }
    }

    /// The record whose numbers start at `at` in `words`: the inverse of [`Layout::pack`].
    fn unpack(&self, words: &VecDeque<u64>, at: usize) -> Record {
        let w = |i: usize| words[at + i];
        let f = |i: usize| f64::from_bits(w(i));
        let flags = w(8);
        let mut stations = StationValues { used: self.used, ..StationValues::default() };
        for (k, p) in stations.probes.iter_mut().take(self.used.0).enumerate() {
            let b = CORE_WORDS + PROBE_WORDS * k;
            *p = ProbeValues {
                depth_m: f(b),
                u_m_per_s: f(b + 1),
                v_m_per_s: f(b + 2),
                speed_m_per_s: f(b + 3),
                pressure_pa: f(b + 4),
                arrived: flags >> (7 + k) & 1 == 1,
                arrival_s: f(b + 5),
            };
        }
        for (k, c) in stations.sections.iter_mut().take(self.used.1).enumerate() {
            let b = CORE_WORDS + PROBE_WORDS * self.used.0 + SECTION_WORDS * k;
            *c = SectionValues { flux_m3_per_s: f(b), volume_m3: f(b + 1) };
        }
        Record {
            t: f(0),
            y: State::from_fn(|i, _| f(1 + i)),
            mode: mode_at(flags & 7),
            mode_y: mode_at(flags >> 3 & 7),
            valid: flags >> 6 & 1 == 1,
            events: w(7),
            scales: self.scales,
            stations,
        }
    }
}

// The flags word holds the arrivals of every probe slot after its seven bits of modes and validity.
const _: () = assert!(7 + PROBES <= 64 && Mode::ALL.len() <= 8 && SECTIONS <= 64);

/// The last `capacity` states of the run (a ring: beyond it the oldest go), each as the few
/// numbers that vary between the states of a run ([`Layout`]): about 70 bytes per state without
/// probes and sections, where a [`Record`] takes about 380.
#[derive(Debug)]
pub struct History {
    capacity: usize,
    /// `seq` of the oldest state held.
    first: u64,
    /// Set by the first state kept.
    layout: Option<Layout>,
    /// The held states' numbers, [`Layout::words`] per state, oldest first.
    words: VecDeque<u64>,
}

impl History {
    /// A history of `capacity` states (1 ≤ capacity ≤ [`MAX_CAPACITY`], checked by the caller).
    pub fn new(capacity: u64) -> History {
        History { capacity: capacity.max(1) as usize, first: 0, layout: None, words: VecDeque::new() }
    }

    pub fn capacity(&self) -> u64 {
        self.capacity as u64
    }

    fn held(&self) -> usize {
        self.layout.map_or(0, |l| self.words.len() / l.words())
    }

    /// Keeps the next state (its `seq` is the number of states kept before it). Every state of a
    /// history is of one run: the same scales and the same probe and section slots in use.
    pub fn push(&mut self, r: &Record) -> Result<(), String> {
        let layout = *self.layout.get_or_insert_with(|| Layout::of(r));
        if Layout::of(r) != layout {
            return Err(format!(
                "the history keeps the states of one run: state {} has other scales or stations than state 0",
                self.len()
            ));
        }
        if self.held() == self.capacity {
            self.words.drain(..layout.words());
            self.first += 1;
        }
        layout.pack(r, &mut self.words);
        debug_assert_eq!(self.last().map(|(_, last)| last), Some(*r), "the history must keep a state exactly");
        Ok(())
    }

    /// Number of states kept so far, held or gone (the next state's `seq`).
    pub fn len(&self) -> u64 {
        self.first + self.held() as u64
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn record(&self, layout: &Layout, seq: u64) -> Record {
        layout.unpack(&self.words, (seq - self.first) as usize * layout.words())
    }

    /// The last state kept, with its `seq`.
    pub fn last(&self) -> Option<(u64, Record)> {
        let layout = self.layout?;
        (!self.is_empty()).then(|| (self.len() - 1, self.record(&layout, self.len() - 1)))
    }

    /// At most `max` states of `range` that the history holds, from its start, and the part of
    /// the range before them that it no longer holds.
    pub fn range(&self, range: SeqRange, max: usize) -> Held {
        let end = range.to.map_or(self.len(), |to| to.min(self.len()));
        let evicted = (range.from < self.first && range.from < end).then(|| (range.from, self.first.min(end)));
        let start = range.from.max(self.first);
        let end = end.min(start.saturating_add(max as u64));
        let states = match self.layout {
            Some(layout) => (start..end).map(|seq| (seq, self.record(&layout, seq))).collect(),
            None => Vec::new(),
        };
        Held { evicted, states }
    }
}

/// What [`History::range`] found.
#[derive(Debug, PartialEq)]
pub struct Held {
    /// `(a, b)`: the states `a ≤ seq < b` were asked for and are no longer held.
    pub evicted: Option<(u64, u64)>,
    pub states: Vec<(u64, Record)>,
}

/// States `from ≤ seq < to`; `to = None` is up to the last one published.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SeqRange {
    pub from: u64,
    pub to: Option<u64>,
}

const HOW_TO_ASK: &str = "ask with seq=A..B (the states A <= seq < B) or seq=A.. (from A on) as the \
     selector's parameter, or for one state with the key <prefix>/<id>/history/<seq>";

/// The range of `seq=…`: `A..B` or `A..`, whole numbers, `A ≤ B`.
pub fn parse_range(text: &str) -> Result<SeqRange, String> {
    let bad = || format!("history: seq={text} is not a range of whole numbers; {HOW_TO_ASK}");
    let (a, b) = text.split_once("..").ok_or_else(bad)?;
    let from = a.trim().parse::<u64>().map_err(|_| bad())?;
    let to = match b.trim() {
        "" => None,
        b => Some(b.parse::<u64>().map_err(|_| bad())?),
    };
    if to.is_some_and(|to| to < from) {
        return Err(format!("history: seq={text} ends before it begins; {HOW_TO_ASK}"));
    }
    Ok(SeqRange { from, to })
}

/// The range a query asks for: its `seq` parameter, or the state its key names
/// (`<base>/history/N`); `base` is `<prefix>/<id>`.
pub fn requested(key: &str, seq: Option<&str>, base: &str) -> Result<SeqRange, String> {
    if let Some(text) = seq {
        return parse_range(text);
    }
    key.strip_prefix(base)
        .and_then(|k| k.strip_prefix("/history/"))
        .and_then(|n| n.parse::<u64>().ok())
        .map(|n| SeqRange { from: n, to: n.checked_add(1) })
        .ok_or_else(|| format!("history: the query `{key}` names no state; {HOW_TO_ASK}"))
}

/// States of one query sent before the next query's turn.
pub const CHUNK: usize = 256;

/// Threads answering the history queries: more than one, so that a querier whose connection
/// blocks (its queue full) holds up one thread, not every query.
pub const WORKERS: usize = 4;

/// Most queries being answered at once; a query beyond gets an error reply (ask again).
pub const MAX_OPEN: usize = 4096;

/// A query being answered: the states `next ≤ seq < end` are still to be sent.
struct Open {
    query: Query,
    next: u64,
    end: u64,
}

struct Turns {
    /// The open queries not being served right now, in turn order.
    waiting: VecDeque<Open>,
    /// Open queries, waiting or being served.
    open: usize,
    quit: bool,
}

struct Shared {
    turns: Mutex<Turns>,
    ready: Condvar,
    history: Arc<Mutex<History>>,
    base: String,
    id: String,
    format: Format,
}

impl Shared {
    fn turns(&self) -> MutexGuard<'_, Turns> {
        self.turns.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

fn reply_err(q: &Query, text: &str) {
    if let Err(e) = q.reply_err(text.to_string()).wait() {
        say!("replying to a history query: {}", crate::zenoh_text(&e));
    }
}

/// Answers the history queries of one node: [`Answerer::admit`] each query as it arrives (from
/// Zenoh's callback: it only parses the request); [`WORKERS`] threads send [`CHUNK`] states of
/// the open queries in turn. Dropping it ends the threads; the queries still open are then
/// dropped unanswered past what was sent (their querier sees the end of the replies).
pub struct Answerer {
    shared: Arc<Shared>,
}

impl Answerer {
    pub fn start(history: Arc<Mutex<History>>, base: String, id: String, format: Format) -> Result<Answerer, String> {
        let shared = Arc::new(Shared {
            turns: Mutex::new(Turns { waiting: VecDeque::new(), open: 0, quit: false }),
            ready: Condvar::new(),
            history,
            base,
            id,
            format,
        });
        for k in 0..WORKERS {
            let s = shared.clone();
            std::thread::Builder::new()
                .name(format!("history-{k}"))
                .spawn(move || work(&s))
                .map_err(|e| format!("cannot start a history thread: {e}"))?;
        }
        Ok(Answerer { shared })
    }

    /// Takes a query on: a malformed one gets its error reply at once, a well-formed one waits
    /// for its turn. The range is fixed now: states published later are not part of it.
    pub fn admit(&self, q: Query) {
        let s = &self.shared;
        let range = match requested(q.key_expr().as_str(), q.parameters().get("seq"), &s.base) {
            Ok(r) => r,
            Err(e) => return reply_err(&q, &e),
        };
        let published = s.history.lock().unwrap_or_else(PoisonError::into_inner).len();
        let end = range.to.map_or(published, |to| to.min(published));
        let mut turns = s.turns();
        if turns.open >= MAX_OPEN {
            drop(turns);
            return reply_err(&q, &format!("history: {MAX_OPEN} queries are being answered; ask again in a moment"));
        }
        turns.open += 1;
        turns.waiting.push_back(Open { query: q, next: range.from, end: end.max(range.from) });
        drop(turns);
        s.ready.notify_one();
    }
}

impl Drop for Answerer {
    fn drop(&mut self) {
        self.shared.turns().quit = true;
        self.shared.ready.notify_all();
    }
}

/// One worker: takes the query whose turn it is, sends its next chunk, puts it back at the end of
/// the line unless it is done, and takes the next (the same one when it is alone).
fn work(s: &Shared) {
    let mut buf = Vec::with_capacity(1024);
    let mut turns = s.turns();
    loop {
        let mut open = loop {
            if turns.quit {
                return;
            }
            if let Some(o) = turns.waiting.pop_front() {
                break o;
            }
            turns = s.ready.wait(turns).unwrap_or_else(PoisonError::into_inner);
        };
        drop(turns);
        let mut more = false;
        no_unwind("the history queryable", || more = serve_chunk(s, &mut open, &mut buf));
        if more {
            turns = s.turns();
            turns.waiting.push_back(open);
        } else {
            // Dropping the query (outside the lock) sends its final reply.
            drop(open);
            turns = s.turns();
            turns.open -= 1;
        }
    }
}

/// Sends the next [`CHUNK`] states of `o` (and an error reply for states no longer held);
/// whether any are left.
fn serve_chunk(s: &Shared, o: &mut Open, buf: &mut Vec<u8>) -> bool {
    if o.next >= o.end {
        return false;
    }
    let (held, capacity) = {
        let h = s.history.lock().unwrap_or_else(PoisonError::into_inner);
        (h.range(SeqRange { from: o.next, to: Some(o.end) }, CHUNK), h.capacity())
    };
    if let Some((a, b)) = held.evicted {
        reply_err(
            &o.query,
            &format!(
                "history: seq {a}..{b} are no longer held: the node keeps the last {capacity} states \
                 (run it with a larger --history)"
            ),
        );
        o.next = b;
    }
    let Some(&(last, _)) = held.states.last() else { return held.evicted.is_some() && o.next < o.end };
    for (seq, record) in held.states {
        let key = match KeyExpr::try_from(format!("{}/history/{seq}", s.base)) {
            Ok(k) => k,
            Err(e) => {
                reply_err(&o.query, &format!("history: key of state {seq}: {}", crate::zenoh_text(&e)));
                return false;
            }
        };
        if !o.query.key_expr().intersects(&key) {
            continue;
        }
        if let Err(e) = s.format.encode_into(&StateMessage { scenario: &s.id, seq, record: &record }, buf) {
            reply_err(&o.query, &format!("history: encoding state {seq}: {e}"));
            return false;
        }
        if let Err(e) = o.query.reply(key, buf.as_slice()).encoding(s.format.encoding()).wait() {
            say!("replying to a history query (state {seq}): {}", crate::zenoh_text(&e));
            return false;
        }
    }
    o.next = last + 1;
    o.next < o.end
}

#[cfg(test)]
mod tests {
    use super::*;
    use avalanche_simsol::runner;
    use avalanche_simsol::scenario::Scenario;
    use avalanche_simsol::simulation::Simulation;

    fn records(n: u64) -> Vec<Record> {
        let s = Scenario::from_toml(
            "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\ndelta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 1.0\noutput_dt = 0.1\n",
            "unit",
        )
        .unwrap();
        let mut sim = Simulation::new(s.params, s.options).unwrap();
        (0..n)
            .map(|k| {
                sim.advance_to(k as f64 * 0.01).unwrap();
                Record::of(&sim)
            })
            .collect()
    }

    /// Every state of a run of `toml`, with its probes and sections, as the node publishes them.
    fn run_records(toml: &str) -> Vec<Record> {
        let s = Scenario::from_toml(toml, "unit").unwrap();
        let mut out = Vec::new();
        runner::run_within(
            &s,
            runner::Follow::Stations,
            &avalanche_simsol::simulation::Budget::default(),
            |r: &Record| -> Result<(), ()> {
                out.push(*r);
                Ok(())
            },
            |_| {},
        )
        .unwrap();
        out
    }

    fn seqs(h: &Held) -> Vec<u64> {
        h.states.iter().map(|(s, _)| *s).collect()
    }

    #[test]
    fn ranges_parse_as_documented_and_bad_ones_say_how_to_ask() {
        assert_eq!(parse_range("3..7"), Ok(SeqRange { from: 3, to: Some(7) }));
        assert_eq!(parse_range("3.."), Ok(SeqRange { from: 3, to: None }));
        assert_eq!(parse_range("5..5"), Ok(SeqRange { from: 5, to: Some(5) }));
        for bad in ["", "3", "..7", "a..b", "-1..3", "3..x", "1.5..2"] {
            let e = parse_range(bad).unwrap_err();
            assert!(e.contains("seq=A..B"), "{bad}: {e}");
        }
        assert!(parse_range("7..3").unwrap_err().contains("ends before it begins"));
    }

    #[test]
    fn a_query_names_its_range_by_parameter_or_one_state_by_key() {
        let base = "avalanche/fig04";
        assert_eq!(requested("avalanche/fig04/history/*", Some("0..10"), base), Ok(SeqRange { from: 0, to: Some(10) }));
        assert_eq!(requested("avalanche/fig04/history/17", None, base), Ok(SeqRange { from: 17, to: Some(18) }));
        assert!(requested("avalanche/fig04/history/*", None, base).unwrap_err().contains("names no state"));
        assert!(requested("avalanche/**", None, base).unwrap_err().contains("seq=A..B"));
    }

    #[test]
    fn the_history_returns_what_it_holds_and_names_what_it_no_longer_holds() {
        let rs = records(10);
        let mut h = History::new(4);
        assert!(h.is_empty() && h.last().is_none());
        assert_eq!(h.range(SeqRange { from: 0, to: None }, 10), Held { evicted: None, states: vec![] });
        for r in &rs {
            h.push(r).unwrap();
        }
        assert_eq!(h.len(), 10);
        assert_eq!(h.last(), Some((9, rs[9])));
        let all = h.range(SeqRange { from: 0, to: None }, usize::MAX);
        assert_eq!(all.evicted, Some((0, 6)));
        assert_eq!(seqs(&all), vec![6, 7, 8, 9]);
        assert!(all.states.iter().all(|(s, r)| *r == rs[*s as usize]));
        let some = h.range(SeqRange { from: 7, to: Some(9) }, usize::MAX);
        assert_eq!((some.evicted, seqs(&some)), (None, vec![7, 8]));
        // At most `max` states, from the start of what is held.
        let chunk = h.range(SeqRange { from: 2, to: None }, 3);
        assert_eq!((chunk.evicted, seqs(&chunk)), (Some((2, 6)), vec![6, 7, 8]));
        // Beyond what was published: nothing, and no error.
        let later = h.range(SeqRange { from: 9, to: Some(100) }, usize::MAX);
        assert_eq!((later.evicted, seqs(&later)), (None, vec![9]));
        let none = h.range(SeqRange { from: 20, to: None }, usize::MAX);
        assert_eq!((none.evicted, seqs(&none)), (None, vec![]));
        let gone = h.range(SeqRange { from: 1, to: Some(3) }, usize::MAX);
        assert_eq!((gone.evicted, seqs(&gone)), (Some((1, 3)), vec![]));
    }

    /// The compact form gives back every state exactly, bit for bit, with no, some and every probe
    /// and section slot in use (arrived probes and not yet arrived ones, modes, events).
    #[test]
    fn every_state_comes_back_exactly_from_its_compact_form() {
        let base = "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n\
                    delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 30.0\noutput_dt = 0.05\n";
        let probe = |k: usize, x: f64, y: f64| format!("[[probe]]\nname = \"p{k}\"\nx = {x}\ny = {y}\n");
        let section = |k: usize, x: f64| format!("[[section]]\nname = \"s{k}\"\nx = {x}\n");
        let all_probes: String = [(0.0, 0.0), (3.0, 0.5), (9.0, 0.0), (60.0, 2.0)]
            .iter()
            .enumerate()
            .map(|(k, &(x, y))| probe(k, x, y))
            .collect();
        let all_sections: String = [0.5, 8.0].iter().enumerate().map(|(k, &x)| section(k, x)).collect();
        for extra in [String::new(), probe(0, 2.0, 0.0) + &section(0, 1.0), all_probes.clone() + &all_sections] {
            let rs = run_records(&(base.to_string() + &extra));
            let used = rs[0].stations.used;
            assert!(rs.iter().any(|r| r.mode != rs[0].mode) && rs.last().unwrap().events > 0);
            if used.0 > 0 {
                assert!(rs.last().unwrap().stations.probes[0].arrived && !rs[0].stations.probes[used.0 - 1].arrived);
            }
            let mut h = History::new(rs.len() as u64);
            for r in &rs {
                h.push(r).unwrap();
            }
            let back = h.range(SeqRange { from: 0, to: None }, usize::MAX);
            assert_eq!(back.states.len(), rs.len());
            for ((seq, got), want) in back.states.iter().zip(&rs) {
                // Bit for bit: the payload of a state from the history is the payload published.
                assert_eq!(format!("{got:?}"), format!("{want:?}"), "state {seq} with {used:?} slots in use");
                assert_eq!(got, want);
            }
        }
    }

    #[test]
    fn a_state_of_another_layout_is_refused() {
        let mut h = History::new(10);
        let r = records(1)[0];
        h.push(&r).unwrap();
        let mut other = r;
        other.stations.used = (1, 0);
        assert!(h.push(&other).unwrap_err().contains("states of one run"));
        assert_eq!(h.len(), 1);
    }
}
