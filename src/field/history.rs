//! What happens at one point over a whole run: when the margin reaches it (arrival), when the
//! last material leaves (passage end), and the peaks of depth and speed with their times. One
//! rule for the probes of the CLI and the other faces, the sections and every cell of a peak map.
//!
//! The times come from the run's dense output ([`Timeline`]), not from its output grid:
//! - the run is sampled so finely that between two samples the pile moves by at most 10 % of its
//!   semi-axes ([`STEP`]; some 20 samples while the footprint passes a point); the samples include
//!   every piece boundary (steps, switches, hand-over);
//! - the coverage `1 − ν² − μ²` (positive inside the footprint) is a smooth function of time: its
//!   sign changes between samples bracket the arrival and exit times, which safeguarded Newton
//!   iterations (its rate comes from the state's own rates) locate to 1e-13 in time; a sample
//!   maximum below 0 but within what the coverage can rise between samples (its rate bound times
//!   the spacing) is maximised on the dense output, so that a brief touch between samples is
//!   found too;
//! - within each covered interval, every local maximum of the sampled depth and speed (the
//!   interval's ends included as neighbours) is refined by Brent's method on the dense output,
//!   starting from the parabola through the sample and its neighbours, to 1e-7 of the bracket in
//!   time, so the peak value is exact to far below 1e-6 relative; a peak of speed may lie at the
//!   interval's end (the fast front arriving).
//!
//! Points at a few down-slope positions (the stations of a run, [`Scan::around`]) are scanned
//! only in the pieces of the run in which the pile can reach them, by a bound from the model (the
//! centre never moves up-slope, the semi-axis is monotone within a piece: `piece_reach`); what
//! they are given is what the scan of the whole run gives them, bit for bit.
//!
//! Nothing assumes one passage: a point may be covered, left and covered again (a contracting
//! pile), or stay covered to the end (a deposit).

use super::{FieldError, Snapshot};
use crate::model::{F, G, State, XC};
use crate::simulation::{Budget, Event, Piece, SimError, Simulation};
use crate::trajectory::{Passed, Trajectory};

/// Largest movement of the pile between two samples, relative to its semi-axes.
pub const STEP: f64 = 0.1;
/// Most samples a run may need (the memory of about 100 MB).
pub const MAX_SAMPLES: usize = 2_000_000;
/// Relative width (of the refined bracket) to which peak times are located.
const PEAK_TOL: f64 = 1e-7;

/// A run from its start to its end: its smooth pieces (the dense output), or its initial state
/// alone when it has no duration.
#[derive(Debug, Clone)]
pub struct Timeline {
    traj: Trajectory,
    y0: State,
    t_end: f64,
    /// The steps passed without their dense output by a record around some positions
    /// ([`Timeline::record_around`]); none in the record of a whole run.
    passed: Vec<Passed>,
}

impl Timeline {
    /// Runs `sim` to `t_end` within `budget`, keeping every piece.
    pub fn record(sim: &mut Simulation, t_end: f64, budget: &Budget) -> Result<Self, SimError> {
        Self::record_with(sim, t_end, &mut |_| {}, budget)
    }

    /// As [`Timeline::record`], calling `on_event` with each event as it happens.
    pub fn record_with(
        sim: &mut Simulation,
        t_end: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
    ) -> Result<Self, SimError> {
        let y0 = *sim.state();
        let t_start = sim.t();
        let traj = Trajectory::record(sim, t_end, on_event, budget)?;
        Ok(Timeline { traj, y0, t_end: t_end.max(t_start), passed: Vec::new() })
    }

    /// Runs `sim` to `t_end` within `budget`, keeping only the pieces in which the pile may
    /// cover a point at one of the down-slope positions `xs` (by the bound of `piece_reach`) and
    /// those the simulation cannot pass (the run's first and last, the series, a switch inside a
    /// step): what [`Scan::around`] these positions samples, at the cost of stepping alone for
    /// the rest. Only a scan around `xs` may read it (the crate's stations, `runner::locate`).
    pub(crate) fn record_around(
        sim: &mut Simulation,
        t_end: f64,
        budget: &Budget,
        xs: &[f64],
    ) -> Result<Self, SimError> {
        let y0 = *sim.state();
        let t_start = sim.t();
        let far = |a: &State, b: &State| !reaches(a, b, xs);
        let (traj, passed) = Trajectory::record_passing(sim, t_end, &mut |_| {}, budget, far)?;
        Ok(Timeline { traj, y0, t_end: t_end.max(t_start), passed })
    }

    /// The state at `t` (clamped to the run).
    #[inline]
    pub fn state(&self, t: f64) -> State {
        if self.traj.pieces().is_empty() { self.y0 } else { self.traj.state(t) }
    }

    /// The field at `t`.
    #[inline]
    pub fn snapshot(&self, t: f64) -> Snapshot {
        Snapshot::new(&self.state(t))
    }

    /// Start and end time.
    pub fn span(&self) -> (f64, f64) {
        if self.traj.pieces().is_empty() { (self.t_end, self.t_end) } else { self.traj.span() }
    }

    /// The run's events.
    pub fn events(&self) -> &[Event] {
        &self.traj.events
    }

    /// The trajectory's pieces.
    pub fn trajectory(&self) -> &Trajectory {
        &self.traj
    }
}

/// A peak: its value and the (dimensionless) time it is reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    pub t: f64,
    pub value: f64,
}

impl Peak {
    fn keep_larger(slot: &mut Option<Peak>, p: Peak) {
        if slot.is_none_or(|q| p.value > q.value) {
            *slot = Some(p);
        }
    }
}

/// What happens at one point (dimensionless times and values).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PointHistory {
    /// The first time the point is covered (the margin reaches it), if ever; the start time when
    /// it lies inside the released pile.
    pub arrival: Option<f64>,
    /// The time the last material leaves it, when it was covered and is bare at the end.
    pub passage_end: Option<f64>,
    /// Covered at the end of the run (e.g. the deposit lies on it).
    pub covered_at_end: bool,
    /// How many separate times it is covered.
    pub passages: u32,
    /// Peak depth (unit `H`).
    pub depth: Option<Peak>,
    /// Peak squared speed `u² + (ε_xy v)²` (unit `g L_x`); the pressure peaks with it.
    pub speed_sq: Option<Peak>,
}

/// One time interval during which a point is covered; an end that is a located root of the
/// coverage is `*_root` (the other kind is the start or end of the run).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub a: f64,
    pub b: f64,
    pub a_root: bool,
    pub b_root: bool,
    /// The samples inside `(a, b)`: `first..last` (empty for a touch between samples).
    pub first: usize,
    pub last: usize,
}

/// The run, sampled: the base of every point's history.
#[derive(Debug, Clone)]
pub struct Scan<'a> {
    timeline: &'a Timeline,
    t: Vec<f64>,
    snap: Vec<Snapshot>,
    /// How far the coverage can rise near the margin from each sample to its neighbours.
    slack: Vec<f64>,
    /// The depth below which a point counts as bare (unit `H`; 0: covered is `h > 0`), and
    /// `min_depth · g f` at each sample, what the coverage must exceed.
    min_depth: f64,
    floor: Vec<f64>,
    /// `x_c` and `1/g` of each sample, packed for the scan of a point's coverage.
    xc: Vec<f64>,
    inv_g: Vec<f64>,
    eps_xy: f64,
    /// The stretches of the run that are sampled, in time order (one, the whole run, unless the
    /// scan is [`Scan::around`] some positions).
    segments: Vec<Segment>,
    /// The run has more than one sample (it has a duration).
    has_duration: bool,
}

/// A stretch of consecutive samples of the run, `lo..hi` in the scan's arrays. Its first sample
/// is the run's first (`start`) or a sample only its neighbour's rates and values are taken from
/// (it lies in a piece the pile cannot cover any of the scan's positions in); its last likewise
/// with the run's end (`end`).
#[derive(Debug, Clone, Copy)]
struct Segment {
    lo: usize,
    hi: usize,
    start: bool,
    end: bool,
}

impl Segment {
    /// The samples the scan looks at: all but a first or last that is only a neighbour.
    fn looked_at(&self) -> std::ops::Range<usize> {
        (self.lo + usize::from(!self.start))..(self.hi - usize::from(!self.end))
    }
}

/// The margin, relative to the pile's down-slope semi-axis, by which a position must lie outside
/// the bound of a piece's footprint ([`piece_reach`]) for [`Scan::around`] to leave the piece
/// unsampled. The bound holds for the model's solution; the margin takes up the departure of the
/// dense output from it, the integration error, which the tolerances hold to a small fraction of
/// the state (`rtol` ≤ 0.1), far below a quarter of a semi-axis.
const BARE_MARGIN: f64 = 0.25;

/// The down-slope range `(rear, front)` the footprint can reach during a piece whose ends are the
/// states `y0` and `y1`: `[x_c(t0) − max g, x_c(t1) + max g]`, with `max g = max(g(t0), g(t1))`.
///
/// The bound is the model's (docs/model.md §4, §6): the centre never moves up-slope (`u_c ≥ 0`:
/// it starts at `u0 ≥ 0`, `u_c' = A − C − drag` pushes it down-slope while it moves, and when it
/// stops static friction holds it, the pile deposited), so `x_c` does not decrease; and the
/// down-slope semi-axis `g` is monotone within a piece, because a piece has one mode down-slope
/// (extend: `g' ≥ 0`; contract: `g' ≤ 0`; stick, rest, deposit: `g' = 0`), every change of the
/// sign of `g'` being a switch that ends a piece (docs/model.md §6). So at every time of the piece
/// `x_c − g ≥ x_c(t0) − max g` and `x_c + g ≤ x_c(t1) + max g`, and a point `(x, y)` is covered
/// only where `|x − x_c| < g`.
fn piece_reach(y0: &State, y1: &State) -> (f64, f64) {
    let g = y0[G].max(y1[G]);
    let margin = BARE_MARGIN * g;
    (y0[XC] - g - margin, y1[XC] + g + margin)
}

/// Whether the pile may cover a point at one of the down-slope positions `xs` during a piece
/// whose ends are the states `y0` and `y1` ([`piece_reach`]).
fn reaches(y0: &State, y1: &State, xs: &[f64]) -> bool {
    let (rear, front) = piece_reach(y0, y1);
    xs.iter().any(|&x| !(x <= rear || x >= front))
}
/// Buffers reused from point to point, and what is common to the points of one cross-slope
/// position `y` (a raster row).
#[derive(Debug, Clone, Default)]
pub struct Work {
    s: Vec<f64>,
    pub intervals: Vec<Interval>,
    /// The `y` that `mu2` and `reach` are for.
    row: Option<f64>,
    /// `μ²` at each sample.
    mu2: Vec<f64>,
    /// The down-slope range outside which the coverage stays below what the scan looks at, once
    /// a second point of the row is asked for (for a lone point it would cost what it saves).
    reach: Option<(f64, f64)>,
}

/// How far the pile moves from `a` to `b`, relative to its semi-axes.
fn movement(a: &State, b: &State) -> f64 {
    ((b[XC] - a[XC]).abs() + (b[G] - a[G]).abs()) / a[G].min(b[G]) + (b[F] - a[F]).abs() / a[F].min(b[F])
}

impl<'a> Scan<'a> {
    /// Samples `timeline` (see the module note); `eps_xy = L_y/L_x` weighs the cross-slope
    /// velocity in the speed.
    pub fn new(timeline: &'a Timeline, eps_xy: f64) -> Result<Self, FieldError> {
        Self::with_min_depth(timeline, eps_xy, 0.0)
    }

    /// As [`Scan::new`], a point counting as covered only where its depth exceeds `min_depth`
    /// (unit `H`): its arrival is when the depth first rises above it, its peaks are taken where
    /// the depth is above it (hazard practice takes peak speed and pressure only where the flow
    /// has some depth). The coverage `1 − ν² − μ²` is then compared with `min_depth · g f`.
    pub fn with_min_depth(timeline: &'a Timeline, eps_xy: f64, min_depth: f64) -> Result<Self, FieldError> {
        Self::sampled(timeline, eps_xy, min_depth, None)
    }

    /// As [`Scan::new`] for points at the down-slope positions `xs` (dimensionless) alone: the
    /// pieces of the run in which the pile cannot cover any point of these positions (by the
    /// model's bound of `piece_reach`) are not sampled, so a run that reaches its stations in a
    /// short part of it is scanned in that part. Every point at one of `xs` has the history it has
    /// in the scan of the whole run, bit for bit: the samples taken are the same (each piece is
    /// cut as in the whole run), a sample the scan looks at has its neighbours, and nothing is
    /// covered in the pieces left out.
    pub fn around(timeline: &'a Timeline, eps_xy: f64, xs: &[f64]) -> Result<Self, FieldError> {
        match Self::around_only(timeline, eps_xy, xs)? {
            Some(scan) => Ok(scan),
            None => Self::new(timeline, eps_xy),
        }
    }

    /// As [`Scan::around`], for a timeline of the whole run or one recorded around `xs`
    /// ([`Timeline::record_around`]); `None` where the bound is found not to hold (the whole run
    /// is to be scanned).
    pub(crate) fn around_only(timeline: &'a Timeline, eps_xy: f64, xs: &[f64]) -> Result<Option<Self>, FieldError> {
        let scan = Self::sampled(timeline, eps_xy, 0.0, Some(xs))?;
        // The first and last sample of a stretch (other than the run's) are taken as neighbours
        // only: each must be bare at every point of `xs` (`|ν| ≥ 1`), as the bound says.
        let bare = |i: usize| {
            xs.iter().all(|&x| {
                let nu = (x - scan.xc[i]) * scan.inv_g[i];
                nu * nu >= 1.0
            })
        };
        let edges_bare = scan.segments.iter().all(|seg| (seg.start || bare(seg.lo)) && (seg.end || bare(seg.hi - 1)));
        Ok(edges_bare.then_some(scan))
    }

    fn sampled(timeline: &'a Timeline, eps_xy: f64, min_depth: f64, xs: Option<&[f64]>) -> Result<Self, FieldError> {
        if !(min_depth.is_finite() && min_depth >= 0.0) {
            return Err(FieldError::Bad(format!("the minimum depth {min_depth} is not a depth >= 0")));
        }
        let pieces = timeline.traj.pieces();
        let passed = &timeline.passed;
        debug_assert!(xs.is_some() || passed.is_empty(), "a record around some positions is scanned around them only");
        let lasting = |p: &Piece| p.t1 > p.t0;
        // Which pieces are sampled: all of them, or those the pile can cover a point of `xs` in.
        // A stretch of them starts with the sample the whole run's scan has before them and ends
        // with their last: both lie where nothing at `xs` is covered (the pieces on either side
        // do not reach `xs`), so that each sample looked at has the neighbours it has in the
        // scan of the whole run. With it, how many sample intervals each sampled piece needs
        // (none for a piece of no duration), so that the samples are stored without growing; a
        // piece's end states are evaluated here, where they are used, and not kept.
        let (mut keep, mut per_piece) = (Vec::with_capacity(pieces.len()), Vec::with_capacity(pieces.len()));
        let mut k = 1;
        for p in pieces {
            let (y0, y1) = (p.state(p.t0), p.state(p.t1));
            let kept = xs.is_none_or(|xs| reaches(&y0, &y1, xs));
            let n = if kept && lasting(p) {
                let ym = p.state(p.t0 + 0.5 * (p.t1 - p.t0));
                let moved = movement(&y0, &ym) + movement(&ym, &y1);
                (moved / STEP).ceil().max(1.0)
            } else {
                0.0
            };
            if k as f64 + n > MAX_SAMPLES as f64 {
                return Err(FieldError::TooLong { samples: k as f64 + n });
            }
            k += n as usize;
            keep.push(kept);
            per_piece.push(n as usize);
        }
        // Each sample's state comes from the piece it is taken in, the piece that holds its time;
        // a stretch starts with the sample before its first piece (the run's first, or the end
        // of the last piece of some duration before, kept or passed).
        let (mut t, mut snap) = (Vec::with_capacity(k), Vec::with_capacity(k));
        let mut segments = Vec::new();
        let first = pieces.first().map_or((timeline.t_end, timeline.y0), |p| (p.t0, p.state(p.t0)));
        // The end of the last piece of some duration, or of the last steps passed, so far: its
        // state is taken only where a stretch starts after it.
        enum Before<'p> {
            Piece(&'p Piece),
            Passed(&'p Passed),
        }
        let (mut before, mut open) = (None::<Before>, None);
        let last_lasting = pieces.iter().rposition(lasting);
        // Whether the run has a sample after piece `i` begins: a piece of some duration from
        // `i` on, or steps passed after it.
        let later = |i: usize| last_lasting.is_some_and(|l| l >= i) || passed.last().is_some_and(|g| g.next > i);
        let mut gaps = passed.iter().peekable();
        for (i, p) in pieces.iter().enumerate() {
            if let Some(g) = gaps.next_if(|g| g.next == i) {
                if let Some((lo, start)) = open.take() {
                    segments.push(Segment { lo, hi: t.len(), start, end: false });
                }
                before = Some(Before::Passed(g));
            }
            if keep[i] {
                if open.is_none() {
                    open = Some((t.len(), before.is_none()));
                    let (tb, yb) = match before {
                        None => first,
                        Some(Before::Piece(q)) => (q.t1, q.state(q.t1)),
                        Some(Before::Passed(g)) => (g.t1, g.y1),
                    };
                    t.push(tb);
                    snap.push(Snapshot::new(&yb));
                }
                let n = per_piece[i];
                for j in 1..=n {
                    let tj = if j < n { p.t0 + (p.t1 - p.t0) * j as f64 / n as f64 } else { p.t1 };
                    t.push(tj);
                    snap.push(Snapshot::new(&p.state(tj)));
                }
            } else if let Some((lo, start)) = open.take() {
                segments.push(Segment { lo, hi: t.len(), start, end: !later(i) });
            }
            if lasting(p) {
                before = Some(Before::Piece(p));
            }
        }
        if let Some((lo, start)) = open {
            segments.push(Segment { lo, hi: t.len(), start, end: true });
        }
        if pieces.is_empty() {
            t.push(first.0);
            snap.push(Snapshot::new(&first.1));
            segments.push(Segment { lo: 0, hi: 1, start: true, end: true });
        }
        // Without a minimum depth the terms it weighs are 0 (the semi-axes and rates are finite),
        // and their divisions are not made.
        let deep = min_depth > 0.0;
        let rate: Vec<f64> = snap
            .iter()
            .map(|s| s.margin_rate_bound() + if deep { min_depth * s.area_rate().abs() } else { 0.0 })
            .collect();
        let mut slack = vec![0.0; t.len()];
        for seg in &segments {
            for (i, sl) in slack.iter_mut().enumerate().take(seg.hi).skip(seg.lo) {
                let lo = if i > seg.lo { i - 1 } else { i };
                let hi = if i + 1 < seg.hi { i + 1 } else { i };
                let r = rate[lo].max(rate[i]).max(rate[hi]);
                *sl = 2.0 * r * (t[i] - t[lo]).max(t[hi] - t[i]);
            }
        }
        let xc = snap.iter().map(|s| s.xc).collect();
        let inv_g = snap.iter().map(|s| s.inv_g).collect();
        let floor = if deep { snap.iter().map(|s| min_depth * s.g() * s.f()).collect() } else { vec![0.0; snap.len()] };
        let has_duration = last_lasting.is_some() || !passed.is_empty();
        Ok(Scan { timeline, t, snap, slack, min_depth, floor, xc, inv_g, eps_xy, segments, has_duration })
    }

    /// The sample times.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// The field at each sample time.
    pub fn snapshots(&self) -> &[Snapshot] {
        &self.snap
    }

    /// The run.
    pub fn timeline(&self) -> &Timeline {
        self.timeline
    }

    /// `ε_xy`.
    pub fn eps_xy(&self) -> f64 {
        self.eps_xy
    }

    /// The depth a point must exceed to count as covered (unit `H`).
    pub fn min_depth(&self) -> f64 {
        self.min_depth
    }

    /// How far the coverage can rise near the margin from each sample to its neighbours.
    pub fn slack(&self) -> &[f64] {
        &self.slack
    }

    /// When point `(x, y)` (dimensionless) is covered: its arrival, passage end and passages,
    /// without its peaks; its covered intervals are left in `work.intervals`.
    pub fn crossings(&self, x: f64, y: f64, work: &mut Work) -> PointHistory {
        self.intervals(x, y, work);
        let mut out = PointHistory {
            arrival: work.intervals.first().map(|iv| iv.a),
            passages: work.intervals.len() as u32,
            ..PointHistory::default()
        };
        if let Some(last) = work.intervals.last() {
            out.covered_at_end = !last.b_root;
            out.passage_end = last.b_root.then_some(last.b);
        }
        out
    }

    /// The history of point `(x, y)` (dimensionless); its covered intervals are left in
    /// `work.intervals`.
    pub fn analyse(&self, x: f64, y: f64, work: &mut Work) -> PointHistory {
        let mut out = self.crossings(x, y, work);
        let tl = self.timeline;
        let eps_xy = self.eps_xy;
        let depth = |t: f64| tl.snapshot(t).depth_extended(x, y);
        let speed = |t: f64| tl.snapshot(t).speed_sq_extended(x, y, eps_xy);
        for iv in &work.intervals {
            let d = self.peak_in(iv, depth, |k| self.snap[k].depth_extended(x, y));
            Peak::keep_larger(&mut out.depth, d);
            let s = self.peak_in(iv, speed, |k| self.snap[k].speed_sq_extended(x, y, eps_xy));
            Peak::keep_larger(&mut out.speed_sq, s);
        }
        // The extended depth is the minimum depth (0 by default) where a covered interval
        // begins or ends: a covered point has a peak at least that.
        if let Some(d) = &mut out.depth {
            d.value = d.value.max(self.min_depth);
        }
        out
    }

    /// The largest value of `f` over the covered interval `iv`: its ends, and every local
    /// maximum of the samples (`at(k)` is `f` at sample `k`) refined on the dense output. Of equal
    /// values the earliest is the peak (a deposit's depth peaks when its plateau is reached).
    fn peak_in(&self, iv: &Interval, f: impl Fn(f64) -> f64, at: impl Fn(usize) -> f64) -> Peak {
        let (fa, fb) = (f(iv.a), f(iv.b));
        let mut best = if fb > fa { Peak { t: iv.b, value: fb } } else { Peak { t: iv.a, value: fa } };
        let mut keep = |p: Peak| {
            if p.value > best.value || (p.value == best.value && p.t < best.t) {
                best = p;
            }
        };
        if iv.first == iv.last {
            // A touch between samples: one smooth hump.
            let (t, value) = maximize(&f, iv.a, iv.b);
            keep(Peak { t, value });
            return best;
        }
        // The nodes in time order: j = 0 is the interval's start, j in 1..=n the samples, j = n + 1
        // its end (the run's start or end is a node and a sample at once).
        let n = iv.last - iv.first;
        let node = |j: usize| -> (f64, f64) {
            if j == 0 {
                (iv.a, fa)
            } else if j == n + 1 {
                (iv.b, fb)
            } else {
                let k = iv.first + j - 1;
                (self.t[k], at(k))
            }
        };
        let mut prev = node(0);
        let mut cur = node(1);
        for j in 1..=n {
            let next = node(j + 1);
            // A local maximum (the first sample of a plateau, so a deposit's constant depth is
            // refined once).
            if cur.1 > prev.1 && cur.1 >= next.1 {
                // The parabola through the three nodes starts the search, unless the sample is the
                // run's end (a maximum may lie just before it).
                let (t, v) =
                    if cur.0 < next.0 { maximize_bracketed(&f, prev, cur, next) } else { maximize(&f, prev.0, next.0) };
                keep(if v > cur.1 { Peak { t, value: v } } else { Peak { t: cur.0, value: cur.1 } });
            }
            prev = cur;
            cur = next;
        }
        // An end of the interval no lower than the nearest node of another time is the maximum of
        // the gap between them unless `f` rises into the gap from it. At an arrival or an exit
        // one look just inside tells (the hump between an arrival and the first covered sample);
        // the run's start is searched whenever it is no lower: a start from rest has every rate 0
        // there, so `f` is flat to first order and its hump just after the start (the pile
        // thickening over a point before it thins) shows in no look.
        let other = |end: f64, mut j: usize, step: isize| {
            while node(j).0 == end && (1..=n).contains(&j) {
                j = j.wrapping_add_signed(step);
            }
            node(j)
        };
        // (The run's end is a sample, treated as one by the loop above.)
        for (end, fe, (side, fs), root) in
            [(iv.a, fa, other(iv.a, 1, 1), iv.a_root), (iv.b, fb, other(iv.b, n, -1), iv.b_root)]
        {
            let search = if root { f(end + 1e-6 * (side - end)) > fe } else { end == iv.a };
            if side == end || fe < fs || !search {
                continue;
            }
            let (t, value) = maximize(&f, end.min(side), end.max(side));
            keep(Peak { t, value });
        }
        best
    }

    /// The intervals during which `(x, y)` is covered, in time order, into `work.intervals`.
    pub fn intervals(&self, x: f64, y: f64, work: &mut Work) {
        work.intervals.clear();
        if work.row != Some(y) {
            self.set_row(y, work);
        } else if work.reach.is_none() {
            work.reach = Some(self.reach(work));
        }
        if let Some((lo, hi)) = work.reach
            && !(x > lo && x < hi)
        {
            return;
        }
        work.s.clear();
        // The coverage as [`Snapshot::coverage`] computes it, to the last bit: one rule decides
        // whether a point is covered, here, in the field's values and at the stations.
        work.s.extend(self.xc.iter().zip(&self.inv_g).zip(&work.mu2).zip(&self.floor).map(
            |(((&xc, &inv_g), &mu2), &floor)| {
                let nu = (x - xc) * inv_g;
                1.0 - nu * nu - mu2 - floor
            },
        ));
        let s = &work.s;
        let tl = self.timeline;
        let d = self.min_depth;
        let cov = |t: f64| {
            let sn = tl.snapshot(t);
            if d > 0.0 {
                (sn.coverage(x, y) - d * sn.g() * sn.f(), sn.coverage_rate(x, y) - d * sn.area_rate())
            } else {
                (sn.coverage(x, y), sn.coverage_rate(x, y))
            }
        };
        for seg in &self.segments {
            let (lo, hi) = (seg.lo, seg.hi);
            // The run's first and last sample are their own neighbours.
            let before = |i: usize| if seg.start && i == lo { i } else { i - 1 };
            let after = |i: usize| if seg.end && i + 1 == hi { i } else { i + 1 };
            let looked = seg.looked_at();
            let mut i = looked.start;
            while i < looked.end {
                if s[i] > 0.0 {
                    let start = i;
                    while i + 1 < hi && s[i + 1] > 0.0 {
                        i += 1;
                    }
                    let (a, a_root) = if before(start) == start {
                        (self.t[start], false)
                    } else {
                        (root(cov, self.t[start - 1], self.t[start]), true)
                    };
                    let (b, b_root) =
                        if i + 1 == hi { (self.t[i], false) } else { (root(cov, self.t[i + 1], self.t[i]), true) };
                    work.intervals.push(Interval { a, b, a_root, b_root, first: start, last: i + 1 });
                } else if s[i] > -self.slack[i] && s[i] >= s[before(i)] && s[i] >= s[after(i)] && self.has_duration {
                    // A sample maximum just below 0: the point may be touched between samples.
                    let (lo, hi) = (self.t[before(i)], self.t[after(i)]);
                    let (tm, sm) = maximize(|t| cov(t).0, lo, hi);
                    if sm > 0.0 {
                        // Both neighbours are bare samples (they are no higher than this one).
                        let (a, b) = (root(cov, lo, tm), root(cov, hi, tm));
                        work.intervals.push(Interval { a, b, a_root: true, b_root: true, first: 0, last: 0 });
                    }
                }
                i += 1;
            }
        }
    }
}

impl Scan<'_> {
    /// Prepares `work` for points at `y`: `μ²` at each sample.
    fn set_row(&self, y: f64, work: &mut Work) {
        work.row = Some(y);
        work.reach = None;
        work.mu2.clear();
        work.mu2.extend(self.snap.iter().map(|sn| {
            let mu = y * sn.inv_f;
            mu * mu
        }));
    }

    /// The down-slope reach of the row in `work`: outside it every sample's coverage is below
    /// minus its slack, so that the scan of [`Scan::intervals`] finds nothing there.
    fn reach(&self, work: &Work) -> (f64, f64) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..self.t.len() {
            let c = 1.0 - work.mu2[i] - self.floor[i] + self.slack[i];
            if c > 0.0 {
                let half = c.sqrt() / self.inv_g[i];
                lo = lo.min(self.xc[i] - half);
                hi = hi.max(self.xc[i] + half);
            }
        }
        (lo, hi)
    }
}

/// The time in `[min(bare, covered), max(..)]` where the coverage `f` (value and rate) crosses
/// 0, given that it is `≤ 0` at `bare` and `> 0` at `covered`: safeguarded Newton iterations,
/// bisecting when a step leaves the bracket, to 1e-13 in time.
pub fn root(f: impl Fn(f64) -> (f64, f64), bare: f64, covered: f64) -> f64 {
    let (mut lo, mut hi) = (bare, covered); // lo: bare side, hi: covered side (in either order)
    let tol = 1e-13 * (1.0 + bare.abs().max(covered.abs()));
    let mut t = 0.5 * (lo + hi);
    for _ in 0..100 {
        let (v, r) = f(t);
        if v > 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        let (a, b) = if lo < hi { (lo, hi) } else { (hi, lo) };
        let step = v / r;
        if step.abs() <= tol || b - a <= tol {
            return (t - step).clamp(a, b);
        }
        t = if t - step > a && t - step < b { t - step } else { 0.5 * (a + b) };
    }
    t
}

/// `(3 − √5)/2`, the golden section of an interval.
const GOLDEN: f64 = 0.381_966_011_250_105_1;

/// The maximum of `f` on `[a, b]` by Brent's method (golden sections and parabolic steps,
/// Brent 1973, `fmin`), to [`PEAK_TOL`] of the bracket: `(t, f(t))`.
pub fn maximize(f: impl Fn(f64) -> f64, a: f64, b: f64) -> (f64, f64) {
    let (a, b) = if a <= b { (a, b) } else { (b, a) };
    let x = a + GOLDEN * (b - a);
    let fx = f(x);
    brent(f, (a, b), [(x, fx); 3], 0.0)
}

/// The same from three points of `f` known already, `a < x < b` with `f(x)` at least `f(a)` and
/// `f(b)` (`(t, f(t))` each): Brent's method starts from `x`, its first step the vertex of the
/// parabola through the three, without the golden sections a start from nothing takes.
pub fn maximize_bracketed(f: impl Fn(f64) -> f64, a: (f64, f64), x: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    let (w, v) = if a.1 >= b.1 { (a, b) } else { (b, a) };
    brent(f, (a.0, b.0), [x, w, v], b.0 - a.0)
}

/// Brent's `fmin` for the maximum of `f` on `[a, b]`: `x` the best point so far, `w` the second
/// best, `v` the one before (`(t, f(t))` each), `step` the length of the steps before.
fn brent(f: impl Fn(f64) -> f64, (mut a, mut b): (f64, f64), [x, w, v]: [(f64, f64); 3], step: f64) -> (f64, f64) {
    let tol_abs = PEAK_TOL * (b - a) + 4.0 * f64::EPSILON * a.abs().max(b.abs());
    let ((mut x, mut fx), (mut w, mut fw), (mut v, mut fv)) = ((x.0, -x.1), (w.0, -w.1), (v.0, -v.1));
    let (mut d, mut e) = (step, step);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol1 = tol_abs;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let r = e;
            e = d;
            if p.abs() < (0.5 * q * r).abs() && p > q * (a - x) && p < q * (b - x) {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x >= m { a - x } else { b - x };
            d = GOLDEN * e;
        }
        let u = if d.abs() >= tol1 { x + d } else { x + tol1.copysign(d) };
        let fu = -f(u);
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    (x, -fx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_an_interior_maximum_and_a_maximum_at_an_end() {
        let (t, v) = maximize(|t| -(t - 0.3f64).powi(2) + 2.0, 0.0, 1.0);
        assert!((t - 0.3).abs() < 1e-6 && (v - 2.0).abs() < 1e-12, "{t} {v}");
        let (t, v) = maximize(|t| t, 0.0, 1.0);
        assert!((t - 1.0).abs() < 1e-6 && (v - 1.0).abs() < 1e-6, "{t} {v}");
    }

    #[test]
    fn brent_from_a_bracketing_triple_finds_the_maximum_in_fewer_steps() {
        let calls = std::cell::Cell::new(0);
        let f = |t: f64| {
            calls.set(calls.get() + 1);
            (3.0 * t).sin() + 0.1 * t
        };
        let (a, b) = (0.3, 0.7);
        let (t0, v0) = maximize(f, a, b);
        let cold = calls.replace(0);
        let (t1, v1) = maximize_bracketed(f, (a, f(a)), (0.5, f(0.5)), (b, f(b)));
        let warm = calls.get() - 3;
        // The maximum of sin 3t + t/10: cos 3t = -1/30.
        let t = (-1.0f64 / 30.0).acos() / 3.0;
        for (tt, v) in [(t0, v0), (t1, v1)] {
            assert!((tt - t).abs() < 1e-7 && (v - f(t)).abs() < 1e-14, "{tt} {v}");
        }
        assert!(warm < cold, "{warm} evaluations from the triple, {cold} from the golden section");
    }

    #[test]
    fn newton_root_finds_the_crossing_from_either_side() {
        let f = |t: f64| (t * t - 2.0, 2.0 * t);
        assert!((root(f, 0.0, 2.0) - 2f64.sqrt()).abs() < 1e-12);
        let g = |t: f64| (2.0 - t * t, -2.0 * t);
        assert!((root(g, 2.0, 0.0) - 2f64.sqrt()).abs() < 1e-12);
    }
}
