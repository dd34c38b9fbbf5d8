//! The run's states, kept for subscribers that missed some, and the query that returns them.
//!
//! `<prefix>/<id>/history/*?seq=A..B` asks for the states `A ≤ seq < B`, `seq=A..` for those
//! from `A` to the last one published, and `<prefix>/<id>/history/N` for state `N`. The reply
//! is one sample per state, sent in order of `seq`, on the key `<prefix>/<id>/history/<seq>`:
//! one key per state, so that Zenoh's default consolidation, which keeps one reply per key, keeps
//! them all (it hands them over at the end, in no particular order; consolidation `None` keeps
//! the order). The payload is byte for byte the state message published on the state key. States
//! of the range the history no longer holds make one error reply that names them; states not
//! published yet are absent (ask again later). A malformed request gets an error reply that says
//! how to ask.

use crate::no_unwind;
use crate::payload::{Format, StateMessage};
use crate::say;
use avalanche_simsol::outputs::Record;
use std::collections::VecDeque;
use std::sync::mpsc::Receiver;
use std::sync::{Arc, Mutex, PoisonError};
use zenoh::Wait;
use zenoh::key_expr::KeyExpr;
use zenoh::query::Query;

/// States kept by default: the whole of any run up to this length (about 40 MB).
pub const DEFAULT_CAPACITY: u64 = 100_000;

/// Largest `--history`: 10⁸ states (a run has at most 10⁶, so the history holds at most that).
pub const MAX_CAPACITY: u64 = 100_000_000;

/// The last `capacity` states of the run (a ring: beyond it the oldest go).
#[derive(Debug)]
pub struct History {
    capacity: usize,
    /// `seq` of the oldest state held.
    first: u64,
    records: VecDeque<Record>,
}

impl History {
    /// A history of `capacity` states (1 ≤ capacity ≤ [`MAX_CAPACITY`], checked by the caller).
    pub fn new(capacity: u64) -> History {
        History { capacity: capacity.max(1) as usize, first: 0, records: VecDeque::new() }
    }

    pub fn capacity(&self) -> u64 {
        self.capacity as u64
    }

    /// Keeps the next state (its `seq` is the number of states kept before it).
    pub fn push(&mut self, r: Record) {
        if self.records.len() == self.capacity {
            self.records.pop_front();
            self.first += 1;
        }
        self.records.push_back(r);
    }

    /// Number of states kept so far, held or gone (the next state's `seq`).
    pub fn len(&self) -> u64 {
        self.first + self.records.len() as u64
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The last state kept, with its `seq`.
    pub fn last(&self) -> Option<(u64, Record)> {
        self.records.back().map(|r| (self.len() - 1, *r))
    }

    /// The states of `range` the history holds, and the part of the range it no longer holds.
    pub fn range(&self, range: SeqRange) -> Held {
        let end = range.to.map_or(self.len(), |to| to.min(self.len()));
        let evicted = (range.from < self.first && range.from < end).then(|| (range.from, self.first.min(end)));
        let start = range.from.max(self.first);
        let states = (start..end).map(|seq| (seq, self.records[(seq - self.first) as usize])).collect();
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

/// Answers the history queries that arrive on `queries`, one after the other, until the
/// queryable that sends them is gone. Runs on a thread of its own: a long range must not hold up
/// Zenoh's threads.
pub fn answer(queries: Receiver<Query>, history: Arc<Mutex<History>>, base: String, id: String, format: Format) {
    let mut buf = Vec::with_capacity(1024);
    for q in queries {
        no_unwind("the history queryable", || answer_one(&q, &history, &base, &id, format, &mut buf));
    }
}

fn answer_one(q: &Query, history: &Mutex<History>, base: &str, id: &str, format: Format, buf: &mut Vec<u8>) {
    let reply_err = |text: &str| {
        if let Err(e) = q.reply_err(text.to_string()).wait() {
            say!("replying to a history query: {}", crate::zenoh_text(&e));
        }
    };
    let range = match requested(q.key_expr().as_str(), q.parameters().get("seq"), base) {
        Ok(r) => r,
        Err(e) => return reply_err(&e),
    };
    let (held, capacity) = {
        let h = history.lock().unwrap_or_else(PoisonError::into_inner);
        (h.range(range), h.capacity())
    };
    if let Some((a, b)) = held.evicted {
        reply_err(&format!(
            "history: seq {a}..{b} are no longer held: the node keeps the last {capacity} states \
             (run it with a larger --history)"
        ));
    }
    for (seq, record) in held.states {
        let key = match KeyExpr::try_from(format!("{base}/history/{seq}")) {
            Ok(k) => k,
            Err(e) => return reply_err(&format!("history: key of state {seq}: {}", crate::zenoh_text(&e))),
        };
        if !q.key_expr().intersects(&key) {
            continue;
        }
        if let Err(e) = format.encode_into(&StateMessage { scenario: id, seq, record: &record }, buf) {
            return reply_err(&format!("history: encoding state {seq}: {e}"));
        }
        if let Err(e) = q.reply(key, buf.as_slice()).encoding(format.encoding()).wait() {
            say!("replying to a history query (state {seq}): {}", crate::zenoh_text(&e));
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
        for r in &rs {
            h.push(*r);
        }
        assert_eq!(h.len(), 10);
        assert_eq!(h.last(), Some((9, rs[9])));
        let all = h.range(SeqRange { from: 0, to: None });
        assert_eq!(all.evicted, Some((0, 6)));
        assert_eq!(seqs(&all), vec![6, 7, 8, 9]);
        assert!(all.states.iter().all(|(s, r)| *r == rs[*s as usize]));
        let some = h.range(SeqRange { from: 7, to: Some(9) });
        assert_eq!((some.evicted, seqs(&some)), (None, vec![7, 8]));
        // Beyond what was published: nothing, and no error.
        let later = h.range(SeqRange { from: 9, to: Some(100) });
        assert_eq!((later.evicted, seqs(&later)), (None, vec![9]));
        let none = h.range(SeqRange { from: 20, to: None });
        assert_eq!((none.evicted, seqs(&none)), (None, vec![]));
        let gone = h.range(SeqRange { from: 1, to: Some(3) });
        assert_eq!((gone.evicted, seqs(&gone)), (Some((1, 3)), vec![]));
    }
}
