//! A whole run kept as its smooth pieces (the integrator's steps with their dense output, the
//! early-time series, the closed form, rest): the state at any time of the run, not only at the
//! output times. The field, the probes and the peak maps are computed from it.

use crate::model::State;
use crate::simulation::{Budget, Event, Piece, SimError, Simulation};

/// Integrator steps a run recorded with [`Trajectory::record_passing`] passed without keeping
/// them: those just before kept piece `next`, the last ending at `t1` in state `y1` (as
/// [`Piece::state`] gives it at the end of the step).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Passed {
    pub next: usize,
    pub t1: f64,
    pub y1: State,
}

/// The pieces of a run from its start to its end, in time order, and its events.
#[derive(Debug, Clone)]
pub struct Trajectory {
    pieces: Vec<Piece>,
    /// Each piece's end time, packed.
    ends: Vec<f64>,
    /// The index that finds a time's piece in a step or two: the span cut into `first.len() - 1`
    /// buckets of equal length, and `first[b]` the first piece that ends in bucket `b` or later.
    first: Vec<usize>,
    /// The start time, and buckets per unit of time.
    start: f64,
    per_time: f64,
    pub events: Vec<Event>,
}

impl Trajectory {
    /// Runs `sim` to `t_end`, keeping every piece, within `budget` for the whole run, calling
    /// `on_event` with each event as it happens.
    pub fn record(
        sim: &mut Simulation,
        t_end: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
    ) -> Result<Self, SimError> {
        Self::record_passing(sim, t_end, on_event, budget, |_, _| false).map(|(tr, _)| tr)
    }

    /// As [`Trajectory::record`], passing without keeping the integrator steps that
    /// [`Simulation::advance_while`] passes with `far` (never the run's first piece): the
    /// trajectory of the pieces kept, and what was passed, in time order.
    pub fn record_passing(
        sim: &mut Simulation,
        t_end: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
        far: impl Fn(&State, &State) -> bool,
    ) -> Result<(Self, Vec<Passed>), SimError> {
        // Room for the pieces of a short run (a record around stations keeps a few dozen), so
        // that its pieces (432 bytes each) are not moved as the vector grows.
        let (mut pieces, mut events, mut passed) = (Vec::with_capacity(32), Vec::new(), Vec::<Passed>::new());
        let steps0 = sim.stats().steps;
        while sim.t() < t_end {
            let left = Budget { max_steps: budget.max_steps.saturating_sub(sim.stats().steps - steps0), ..*budget };
            let mut keep = |e: &Event| {
                events.push(*e);
                on_event(e);
            };
            if !pieces.is_empty() {
                // Each stretch passed ends before a piece kept (the one push_piece appends next).
                let pass = |next: usize, t1: f64, y1: State| passed.push(Passed { next, t1, y1 });
                sim.advance_while(t_end, &mut keep, &left, &far, &mut pieces, pass)
                    .map_err(|e| e.of_whole_run(budget))?;
            }
            sim.push_piece(t_end, &mut keep, &left, &mut pieces).map_err(|e| e.of_whole_run(budget))?;
        }
        Ok((Self::of_pieces(pieces, events), passed))
    }

    /// The pieces `pieces` (in time order, each starting where one before ends or later) with
    /// the run's `events`: the state at every time the pieces cover. A time between two pieces
    /// that do not meet belongs to none: [`Trajectory::state`] there is not the run's state.
    pub fn of_pieces(pieces: Vec<Piece>, events: Vec<Event>) -> Self {
        let ends: Vec<f64> = pieces.iter().map(|p| p.t1).collect();
        let start = pieces.first().map_or(0.0, |p| p.t0);
        let buckets = pieces.len().max(1);
        let len = ends.last().map_or(0.0, |&t1| t1 - start);
        let per_time = if len > 0.0 { buckets as f64 / len } else { 0.0 };
        let mut tr = Trajectory { pieces, ends, first: Vec::with_capacity(buckets + 1), start, per_time, events };
        for (i, &t1) in tr.ends.iter().enumerate() {
            let b = tr.bucket(t1, buckets);
            while tr.first.len() <= b {
                tr.first.push(i);
            }
        }
        tr.first.resize(buckets + 1, tr.ends.len());
        tr
    }

    /// The bucket of time `t` among `buckets`. It does not decrease with `t` (a time before the
    /// start or NaN is in the first, one past the end in the last), so a piece that ends in an
    /// earlier bucket than `t` ends before `t`, and one that ends in a later bucket ends after it.
    #[inline]
    fn bucket(&self, t: f64, buckets: usize) -> usize {
        (((t - self.start) * self.per_time) as usize).min(buckets - 1)
    }

    /// The pieces, in time order.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The start and end time.
    #[inline]
    pub fn span(&self) -> (f64, f64) {
        (self.start, self.ends.last().copied().unwrap_or(0.0))
    }

    /// The piece that holds time `t`: the first that ends at or after `t` (the first or last
    /// piece outside the span).
    #[inline]
    pub fn piece_at(&self, t: f64) -> &Piece {
        let b = self.bucket(t, self.first.len() - 1);
        let (lo, hi) = (self.first[b], self.first[b + 1]);
        let i = lo + self.ends[lo..hi].partition_point(|&t1| t1 < t);
        &self.pieces[i.min(self.pieces.len().saturating_sub(1))]
    }

    /// The state at time `t` (clamped to the span).
    #[inline]
    pub fn state(&self, t: f64) -> State {
        let (a, b) = self.span();
        self.piece_at(t).state(t.clamp(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DimensionlessInputs, Parameters};
    use crate::simulation::Options;
    use crate::solver::Method;

    /// The paper's Fig. 4 pile on a slope of `zeta` degrees, run to t = 10 with `method`.
    fn sim(method: &str, zeta: f64) -> (Simulation, f64) {
        let p =
            Parameters::from_dimensionless(&DimensionlessInputs::FIG4.with_degrees(zeta, 35.0, 35.0, 25.0)).unwrap();
        let method = Method::ALL.into_iter().find(|m| m.name() == method).unwrap();
        (Simulation::new(p, Options { method, ..Options::default() }).unwrap(), 10.0)
    }

    #[test]
    fn the_state_between_output_times_is_what_advance_to_gives_and_pieces_tile_the_run() {
        for method in ["dopri5", "dop853", "rodas4", "rk4", "auto"] {
            let (mut a, t_end) = sim(method, 40.0);
            let mut b = a;
            let tr = Trajectory::record(&mut a, t_end, &mut |_| {}, &Budget::default()).unwrap();
            assert_eq!(tr.span(), (0.0, t_end));
            for w in tr.pieces().windows(2) {
                assert_eq!(w[0].t1, w[1].t0, "{method}: pieces tile the run");
            }
            assert!(tr.events.iter().any(|e| matches!(e.kind, crate::simulation::EventKind::XSwitch { .. })));
            for k in 0..=1000 {
                let t = k as f64 * 0.01;
                b.advance_to(t).unwrap();
                assert_eq!(tr.state(t), *b.state(), "{method} at t = {t}");
            }
        }
    }

    #[test]
    fn the_index_finds_the_first_piece_that_ends_at_or_after_a_time() {
        for (method, zeta) in [("dopri5", 40.0), ("rodas4", 40.0), ("rk4", 40.0), ("dopri5", 20.0)] {
            let (mut s, t_end) = sim(method, zeta);
            let tr = Trajectory::record(&mut s, t_end, &mut |_| {}, &Budget::default()).unwrap();
            let last = tr.pieces().len() - 1;
            let by_search = |t: f64| tr.pieces().partition_point(|p| p.t1 < t).min(last);
            let mut times = vec![f64::NAN, f64::NEG_INFINITY, f64::INFINITY, -1.0, 0.0, t_end, 2.0 * t_end];
            for p in tr.pieces() {
                times.extend([p.t0, p.t1, p.t1.next_down(), p.t1.next_up(), 0.5 * (p.t0 + p.t1)]);
            }
            times.extend((0..=1000).map(|k| t_end * k as f64 / 1000.0));
            for t in times {
                assert!(std::ptr::eq(tr.piece_at(t), &tr.pieces()[by_search(t)]), "{method}, zeta {zeta}: t = {t}");
            }
        }
    }

    /// A step of a trajectory holds its dense output's coefficients, not the integrator: at most a
    /// fifth of the 2,168 bytes a piece took when it held one (2,144 for the integrator then, 24 for
    /// the piece's times and modes), and under a third of an integrator now.
    #[test]
    fn a_piece_holds_a_fifth_of_what_a_piece_holding_an_integrator_held() {
        use std::mem::size_of;
        let (piece, integrator) = (size_of::<Piece>(), size_of::<crate::solver::Integrator>());
        eprintln!("piece {piece} B, integrator {integrator} B");
        assert!(piece * 5 <= 2168, "a piece takes {piece} bytes");
        assert!(piece * 3 <= integrator, "a piece takes {piece} bytes, an integrator {integrator}");
    }

    /// A record that passes steps (`record_passing`) is the whole record's run: the same steps,
    /// events and end, each piece it keeps one of the whole record's, bit for bit, and each
    /// stretch it passes whole steps of the whole record's, ending in the state those end in. The
    /// first piece is never passed, nor a step with a switch inside it or one ending the run.
    #[test]
    fn a_record_passing_steps_is_the_whole_record_without_them() {
        use crate::model::XC;
        for (method, zeta) in [("dopri5", 40.0), ("dop853", 40.0), ("rodas4", 40.0), ("rk4", 40.0), ("auto", 40.0)] {
            let (mut a, t_end) = sim(method, zeta);
            let mut b = a;
            // The run of push_piece alone.
            let (mut pieces, mut events) = (Vec::new(), Vec::new());
            while a.t() < t_end {
                a.push_piece(t_end, &mut |e| events.push(*e), &Budget::default(), &mut pieces).unwrap();
            }
            let whole = Trajectory::of_pieces(pieces, events);
            // Pass the steps while the centre is between 0.5 and 2, and after 4.
            let far = |y0: &State, y1: &State| (y0[XC] > 0.5 && y1[XC] < 2.0) || y0[XC] > 4.0;
            let (part, passed) =
                Trajectory::record_passing(&mut b, t_end, &mut |_| {}, &Budget::default(), far).unwrap();
            assert!(!passed.is_empty() && part.pieces().len() < whole.pieces().len(), "{method}: something passed");
            assert_eq!(
                (b.t(), b.state(), b.stats().steps),
                (a.t(), a.state(), a.stats().steps),
                "{method}: the same run"
            );
            assert_eq!(part.events, whole.events, "{method}");
            assert_eq!(part.pieces()[0], whole.pieces()[0], "{method}: the first piece is kept");
            assert_eq!(part.pieces().last(), whole.pieces().last(), "{method}: the last piece is kept");
            let mut gaps = passed.iter().peekable();
            let mut w = whole.pieces().iter();
            for (i, p) in part.pieces().iter().enumerate() {
                if let Some(g) = gaps.next_if(|g| g.next == i) {
                    // The whole record's pieces up to the gap's end are passed, whole steps far
                    // from the centre's window, none with a switch inside.
                    let mut last = None;
                    for q in w.by_ref() {
                        assert!(far(&q.state(q.t0), &q.state(q.t1)), "{method}: a passed piece at {}", q.t0);
                        if q.t1 == g.t1 {
                            last = Some(q);
                            break;
                        }
                    }
                    let q = last.unwrap_or_else(|| panic!("{method}: no piece ends at the gap's end {}", g.t1));
                    assert_eq!(q.state(q.t1), g.y1, "{method}: the state at the gap's end");
                    assert!(whole.events.iter().all(|e| e.t <= q.t0 || e.t >= g.t1), "{method}: an event in a gap");
                }
                assert_eq!(Some(p), w.next(), "{method}: kept piece {i}");
            }
            assert!(gaps.next().is_none() && w.next().is_none(), "{method}: every piece accounted for");
        }
    }

    /// A record, kept whole or passing steps, stops at a deadline that has passed and at a cancel
    /// flag that is set, with the error that says which (the clock is read every 64 steps of the
    /// run, not at every piece), and not when neither is reached.
    #[test]
    fn a_record_stops_at_its_deadline_and_its_cancel_flag() {
        use crate::simulation::Limit;
        use std::sync::atomic::AtomicBool;
        use std::time::{Duration, Instant};
        let set = AtomicBool::new(true);
        let past = Instant::now();
        std::thread::sleep(Duration::from_millis(2));
        for passing in [false, true] {
            let record = |budget: &Budget| {
                let (mut s, t_end) = sim("dopri5", 40.0);
                let far = move |_: &State, _: &State| passing;
                Trajectory::record_passing(&mut s, t_end, &mut |_| {}, budget, far).map(|(tr, _)| tr.span())
            };
            let late = Budget { deadline: Some(past), ..Budget::default() };
            assert!(
                matches!(record(&late), Err(SimError::WorkLimit { limit: Limit::Deadline, .. })),
                "passing {passing}: {:?}",
                record(&late)
            );
            let cancelled = Budget { cancel: Some(&set), ..Budget::default() };
            assert!(matches!(record(&cancelled), Err(SimError::Cancelled { .. })), "passing {passing}");
            let ahead = Budget { deadline: Some(Instant::now() + Duration::from_secs(600)), ..Budget::default() };
            assert_eq!(record(&ahead).unwrap(), (0.0, 10.0), "passing {passing}");
        }
    }

    #[test]
    fn a_pile_at_rest_is_one_constant_piece() {
        let (mut s, t_end) = sim("dopri5", 20.0);
        let tr = Trajectory::record(&mut s, t_end, &mut |_| {}, &Budget::default()).unwrap();
        assert_eq!(tr.pieces().len(), 1);
        assert_eq!(tr.state(3.0), State::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0));
    }
}
