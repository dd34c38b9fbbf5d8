//! The conditioning of a run: how much its switches amplify an error of the state, and so where
//! the accuracy promise holds (every output row within [`PROMISE`] × rtol of the exact solution,
//! in the rows' scale max(1, |y_i|)).
//!
//! An integrator bounds the error it makes in each step; what becomes of that error afterwards is
//! the problem's. Between switches the equations carry it on without much growth over the runs
//! the sweep covers (`tests/sweep.rs`); three things amplify it, and each is measured where it
//! happens, as a factor κ ≥ 1 on the error before it:
//!
//! 1. **A slow crossing with a jump.** A switch whose function crosses 0 slowly is moved far in
//!    time by a small error of the state, and the right-hand side jumps there: the error after
//!    it is the jump times that shift. κ is the norm of the switch's saltation matrix
//!    I + (f⁺ − f⁻) ∇sᵀ / ṡ (a stick ending while f grows slowly; a grazing return to g' = 0; a
//!    tangency is κ = ∞).
//! 2. **A bounce.** A semi-axis that contracts to a small size and turns (its 1/g² pressure
//!    stops it within a short time) turns at a time set by its earlier absolute error: that
//!    error over the contraction speed, times the acceleration at the turn, is what rows near the
//!    turn are off by. κ = |acceleration| · max(1, largest size) / fastest contraction speed.
//! 3. **A near miss.** A switching function that comes within the promise's error of 0 and turns
//!    back may cross in the exact solution (or the other way round), and so may one that stays
//!    within that error of 0 for many steps (a rate below atol): whether the switch fires depends
//!    on an error of the size of the tolerance. κ = 1 + (the jump of the right-hand side the
//!    switch would make) × (the time the function was within that error) / rtol.
//!
//! The run's amplification is A = 1 + Σ (κ − 1). Each κ takes the error before its amplifier to
//! be rtol in the error scale of each component (its largest magnitude, or atol/rtol); the error
//! there can be larger than that (a slow approach to a switch adds timing error of its own), by
//! up to about 3× on the sweep's runs. So the promise is taken to hold while A ≤ [`WARN_ABOVE`]
//! = [`PROMISE`]/3; above it the rows after the time it was passed may be off by more than the
//! promise (up to about 3A × rtol, more after a near miss), and [`Conditioning::warning`] says so,
//! with what and when. The rows converge to the exact ones as rtol is tightened all the same.

use crate::model::switching::{self, Switch};
use crate::model::{Axis, Coefficients, Deformation, F, FD, G, GD, POSITIVE, State, UC, rhs};
use crate::solver::Tolerances;
use crate::solver::events;
use serde::{Deserialize, Serialize};

/// The accuracy promise: every output row within this many times rtol of the exact solution.
pub const PROMISE: f64 = 10.0;

/// The promise covers runs integrated to this (dimensionless) time; past it the global error of
/// an integrator, which grows with the length of a run, may exceed it (the sweep finds dopri5
/// rows up to 40 × rtol off at t = 100…1000 where nothing else amplifies).
pub const LONG_RUN: f64 = 100.0;

/// The amplification above which a run warns that the promise may not hold (module docs).
pub const WARN_ABOVE: f64 = PROMISE / 3.0;

/// What amplified the error most.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Cause {
    /// A switch crossed slowly where the right-hand side jumps (mechanism 1).
    SlowCrossing(Switch),
    /// A contracting semi-axis turned at a small size (mechanism 2): the down-slope (X) or the
    /// cross-slope (Y) one.
    Bounce(Switch),
    /// A switching function came within the error of 0 and turned back (mechanism 3).
    NearMiss(Switch),
    /// A switching function stayed within the error of 0 for whole steps: the tolerances do not
    /// resolve whether, or when, it switches (mechanism 3).
    Unresolved(Switch),
}

impl Cause {
    fn describe(self) -> String {
        let axis = |sw: Switch| match sw {
            Switch::X => "the down-slope switch (g' = 0 or leaving stick)",
            Switch::Y => "the cross-slope switch (f' = 0 or leaving stick)",
            Switch::Stop => "the stop",
        };
        match self {
            Cause::SlowCrossing(sw) => format!("{} crossed slowly where the equations jump", axis(sw)),
            Cause::Bounce(Switch::Y) => "the cross-slope semi-axis f contracted and turned at a small size".into(),
            Cause::Bounce(_) => "the down-slope semi-axis g contracted and turned at a small size".into(),
            Cause::NearMiss(sw) => format!("{} came within the tolerance of happening and did not", axis(sw)),
            Cause::Unresolved(sw) => {
                format!("{} stayed within the tolerance of happening: rtol and atol do not resolve it", axis(sw))
            }
        }
    }
}

/// One amplification: when, by how much, why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Amplifier {
    pub t: f64,
    pub factor: f64,
    pub cause: Cause,
}

/// The conditioning of a run so far (plain data, part of the simulation's state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Conditioning {
    /// A = 1 + Σ (κ − 1) over the amplifiers so far.
    pub amplification: f64,
    /// When A first exceeded [`WARN_ABOVE`].
    pub amplified_since: Option<f64>,
    /// When the integration passed [`LONG_RUN`].
    pub long_since: Option<f64>,
    /// The first near miss or unresolved switch, whatever its effect: from then on the switches
    /// may differ from the exact solution's (by ones whose effect on the rows is within the
    /// promise, unless the warning says otherwise). See [`Conditioning::undecided_since`].
    undecided_since: Option<f64>,
    /// The largest single amplifier.
    pub worst: Option<Amplifier>,
    /// The largest magnitude of each component so far.
    size: State,
    /// The fastest contraction of g and of f since it began contracting (0 while it does not).
    contraction: [f64; 2],
    /// Per switch: whether its function has been farther from 0 than the near-miss band since the
    /// last switch (a near miss needs an approach from there), and for how many steps it has
    /// not.
    away: [bool; 3],
    /// Per switch, while its function has stayed within the band for whole steps: from when, and
    /// the κ it would count if it left the band without firing.
    inside: [Option<(f64, f64)>; 3],
    /// Per switch, when it last fired (the start of the run before it first does).
    segment: [f64; 3],
}

impl Default for Conditioning {
    fn default() -> Self {
        Conditioning {
            amplification: 1.0,
            amplified_since: None,
            long_since: None,
            undecided_since: None,
            worst: None,
            size: State::zeros(),
            contraction: [0.0; 2],
            away: [false; 3],
            inside: [None; 3],
            segment: [0.0; 3],
        }
    }
}

/// The error scale of each component, over rtol: the largest magnitude it has had, and the
/// absolute tolerance over rtol where the integrators use it.
fn error_scale(size: &State, tol: &Tolerances) -> State {
    State::from_fn(|i, _| size[i] + if POSITIVE[i] { 0.0 } else { tol.atol / tol.rtol })
}

/// How far the switching function `sw` at `y` moves with an error of the state of rtol times
/// `scale`, over rtol: Σ |∂s/∂y_i| scale_i.
fn spread(c: &Coefficients, m: Deformation, sw: Switch, y: &State, scale: &State) -> f64 {
    switching::gradient(c, m, sw, y).abs().dot(scale)
}

impl Conditioning {
    /// The near-miss band of switch `sw` in modes `m` at `y`: [`PROMISE`] × rtol × [`spread`] in
    /// the run's error scale, taken directly where the function is ± a rate (its gradient a unit
    /// vector).
    #[inline(always)]
    fn band(&self, c: &Coefficients, (m, sw, tol): (Deformation, Switch, &Tolerances), y: &State) -> f64 {
        let unit = |i: usize| PROMISE * (tol.rtol * self.size[i] + tol.atol);
        match (sw, m.x, m.y) {
            (Switch::Stop, _, _) => unit(UC),
            (Switch::X, Axis::Extend | Axis::Contract, _) => unit(GD),
            (Switch::Y, _, Axis::Extend | Axis::Contract) => unit(FD),
            // A stick's function is a pressure term, of g and f alone (positive: no atol).
            _ => {
                let d = switching::gradient(c, m, sw, y);
                PROMISE * tol.rtol * (d[G].abs() * self.size[G] + d[F].abs() * self.size[F])
            }
        }
    }
}

/// The rates switch `sw` sets to 0: they carry no error after it.
fn zeroed(sw: Switch) -> &'static [usize] {
    match sw {
        Switch::X => &[GD],
        Switch::Y => &[FD],
        Switch::Stop => &[UC, GD, FD],
    }
}

/// The jump of the right-hand side at switch `sw`, from modes `from` at `before` to modes `to`
/// (None: deposited, nothing moves) at `after`, in the rows' scale: max_i |f⁺_i − f⁻_i| / max(1,
/// |y_i|) over the components the switch does not set to 0; and f⁻.
fn jump(
    c: &Coefficients,
    sw: Switch,
    (from, before): (Deformation, &State),
    (to, after): (Option<Deformation>, &State),
) -> (f64, State) {
    let f0 = rhs(c, from, before);
    let f1 = to.map_or(State::zeros(), |m| rhs(c, m, after));
    let zeroed = zeroed(sw);
    let j = (0..6)
        .filter(|i| !zeroed.contains(i))
        .map(|i| (f1[i] - f0[i]).abs() / after[i].abs().max(1.0))
        .fold(0.0, f64::max);
    (j, f0)
}

/// The jump of [`jump`] if switch `sw` fired at `y` in modes `m` now.
fn jump_if_fired(c: &Coefficients, m: Deformation, sw: Switch, y: &State) -> f64 {
    let mut after = *y;
    let to = match switching::apply(c, m, sw, &mut after) {
        switching::After::Moving(to) => Some(to),
        switching::After::Deposit => None,
    };
    jump(c, sw, (m, y), (to, &after)).0
}

fn index(sw: Switch) -> usize {
    match sw {
        Switch::X => 0,
        Switch::Y => 1,
        Switch::Stop => 2,
    }
}

impl Conditioning {
    /// Counts an amplifier.
    fn add(&mut self, t: f64, factor: f64, cause: Cause) {
        self.grow(t, factor - 1.0, factor, cause);
    }

    /// Adds `more` to the amplification, from an amplifier of `factor` in all.
    fn grow(&mut self, t: f64, more: f64, factor: f64, cause: Cause) {
        if !(more > 0.0) {
            return;
        }
        self.amplification += more;
        if self.amplified_since.is_none() && self.amplification > WARN_ABOVE {
            // The rows leading to the amplifier carry its effect too (the approach to a slow
            // crossing or a turn is off in time already): from the switch of its axis before it.
            let sw = match cause {
                Cause::SlowCrossing(sw) | Cause::Bounce(sw) | Cause::NearMiss(sw) | Cause::Unresolved(sw) => sw,
            };
            self.amplified_since = Some(self.segment[index(sw)].min(t));
        }
        if self.worst.is_none_or(|w| factor > w.factor) {
            self.worst = Some(Amplifier { t, factor, cause });
        }
    }

    /// Follows an accepted integrator step ending at `(t, y)` in modes `m`: the length of the
    /// run, the sizes of the components and the speed of a contraction.
    #[inline]
    pub fn observe(&mut self, m: Deformation, t: f64, y: &State) {
        if t > LONG_RUN && self.long_since.is_none() {
            self.long_since = Some(LONG_RUN);
        }
        for i in 0..6 {
            self.size[i] = self.size[i].max(y[i].abs());
        }
        for (k, (r, axis)) in [(GD, m.x), (FD, m.y)].into_iter().enumerate() {
            if axis == Axis::Contract {
                self.contraction[k] = self.contraction[k].max(-y[r]);
            }
        }
    }

    /// Switch `sw` located at `t`, from modes `from` at state `before` to modes `to` (None:
    /// deposited) at `after`: mechanisms 1 and 2.
    pub fn switch(
        &mut self,
        c: &Coefficients,
        tol: &Tolerances,
        t: f64,
        sw: Switch,
        (from, before): (Deformation, &State),
        (to, after): (Option<Deformation>, &State),
    ) {
        let (jump, f0) = jump(c, sw, (from, before), (to, after));
        if jump > 0.0 {
            let rate = switching::rate(c, from, sw, before, &f0).abs();
            let scale = error_scale(&self.size.zip_map(before, |a, b| a.max(b.abs())), tol);
            self.add(t, 1.0 + jump * spread(c, from, sw, before, &scale) / rate, Cause::SlowCrossing(sw));
        }
        self.away[index(sw)] = false;
        self.inside[index(sw)] = None;
        // A rate set to 0 starts afresh: its error from then on is what the run adds to it.
        for &i in zeroed(sw) {
            self.size[i] = 0.0;
        }
        let axis = match sw {
            Switch::X => Some((0, from.x, to.map(|m| m.x), GD)),
            Switch::Y => Some((1, from.y, to.map(|m| m.y), FD)),
            Switch::Stop => None,
        };
        if let Some((k, Axis::Contract, next, r)) = axis {
            if next != Some(Axis::Contract) && self.contraction[k] > 0.0 {
                // The semi-axis' absolute error over the contraction speed: the turn's timing.
                let size = self.size[r - 1].max(before[r - 1]);
                self.add(t, f0[r].abs() * size / self.contraction[k], Cause::Bounce(sw));
            }
            self.contraction[k] = 0.0;
        }
        self.segment[index(sw)] = t;
    }

    /// Switch `sw`, armed in modes `m`, did not fire in the step of length `h` that ends at
    /// `(t1, y1)`, its function going from `s0` at rate `r0` to `s1` at rate `r1`: mechanism 3.
    /// Where the function's cubic Hermite interpolant comes within the near-miss band of 0
    /// (after being farther) and turns back, or stays within it (a switch the tolerances do not
    /// resolve), the switch may have fired in the exact solution: κ = 1 + (the jump it would
    /// make) × (the time the function was within the band) / rtol.
    #[inline]
    pub fn no_switch(
        &mut self,
        c: &Coefficients,
        (m, sw, tol): (Deformation, Switch, &Tolerances),
        (s0, r0, s1, r1, h, turns): (f64, f64, f64, f64, f64, bool),
        (t1, y1): (f64, &State),
    ) {
        let i = index(sw);
        let band = self.band(c, (m, sw, tol), y1);
        if s0 > band && s1 > band && !turns && self.inside[i].is_none() {
            // Away from 0 all through the step (the usual case).
            self.away[i] = true;
        } else {
            self.near(c, (m, sw, tol, band), (s0, r0, s1, r1, h, turns), (t1, y1));
        }
    }

    /// [`Conditioning::no_switch`] where the function comes near 0 (within `band`) or may turn.
    #[inline(never)]
    fn near(
        &mut self,
        c: &Coefficients,
        (m, sw, tol, band): (Deformation, Switch, &Tolerances, f64),
        (s0, r0, s1, r1, h, turns): (f64, f64, f64, f64, f64, bool),
        (t1, y1): (f64, &State),
    ) {
        let i = index(sw);
        if s0 > band || s1 > band {
            // Out of the band again without firing: whether it would have is what counts.
            if let Some((since, kappa)) = self.inside[i].take() {
                self.undecided_since.get_or_insert(since);
                self.add(t1, kappa, Cause::Unresolved(sw));
            }
        } else {
            // Within the band for the whole step: the tolerances do not resolve whether it fires
            // while it stays there (a crossing that follows settles it).
            let since = self.inside[i].map_or(t1 - h, |(since, _)| since);
            let kappa = 1.0 + jump_if_fired(c, m, sw, y1) * (t1 - since) / tol.rtol;
            self.inside[i] = Some((since, kappa));
            return;
        }
        if s0 > band && s1 > band && !turns {
            self.away[i] = true;
            return;
        }
        if !self.away[i] {
            self.away[i] = s0 > band || s1 > band;
            return;
        }
        // The interpolant's samples after the start (a minimum at the start was the previous
        // step's end, judged there); one at the end only counts when the function rises there.
        let samples: [f64; 8] = std::array::from_fn(|k| events::hermite(s0, r0, s1, r1, h, (k + 1) as f64 / 8.0));
        let (lowest, at) =
            samples.iter().enumerate().fold((f64::INFINITY, 0), |a, (k, &v)| if v < a.0 { (v, k) } else { a });
        if lowest > 0.0 && lowest <= band && (at < 7 || r1 > 0.0) {
            let within = samples.iter().filter(|&&v| v <= band).count() as f64 * h / 8.0;
            let kappa = 1.0 + jump_if_fired(c, m, sw, y1) * within / tol.rtol;
            let t = t1 - h * (7 - at) as f64 / 8.0;
            self.undecided_since.get_or_insert(t);
            self.add(t, kappa, Cause::NearMiss(sw));
            self.away[i] = false;
        }
    }

    /// The amplification with the switches whose functions are within the band now counted as
    /// if they left it, and from when the first of those has been there.
    fn now(&self) -> (f64, Option<f64>) {
        let pending = self.inside.iter().flatten();
        let more: f64 = pending.clone().map(|(_, k)| k - 1.0).sum();
        (self.amplification + more, pending.map(|(t, _)| *t).reduce(f64::min))
    }

    /// From when the promise may not hold (None: it holds for the whole run so far).
    pub fn since(&self) -> Option<f64> {
        let (a, pending) = self.now();
        let amplified = self.amplified_since.or(if a > WARN_ABOVE { pending } else { None });
        match (amplified, self.long_since) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// From when the switches may differ from the exact solution's: a near miss, or a function
    /// that stayed within the tolerance of firing (None: none so far).
    pub fn undecided_since(&self) -> Option<f64> {
        match (self.undecided_since, self.now().1) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }
    }

    /// Checks a conditioning that came from outside (a deserialized FMU state): every number finite
    /// and in its range (an amplification and its factors ≥ 1, or infinite; times ≥ 0; sizes and
    /// speeds ≥ 0).
    pub fn check(&self) -> Result<(), &'static str> {
        let time = |t: &Option<f64>| t.is_none_or(|t| t.is_finite() && t >= 0.0);
        let factor = |k: f64| k >= 1.0;
        let ok = factor(self.amplification)
            && [self.amplified_since, self.long_since, self.undecided_since].iter().all(time)
            && self.worst.is_none_or(|w| w.t.is_finite() && w.t >= 0.0 && factor(w.factor))
            && self.size.iter().chain(&self.contraction).all(|v| v.is_finite() && *v >= 0.0)
            && self.inside.iter().flatten().all(|(t, k)| t.is_finite() && *t >= 0.0 && factor(*k))
            && self.segment.iter().all(|t| t.is_finite() && *t >= 0.0);
        if ok { Ok(()) } else { Err("its conditioning is not a set of finite amplifications >= 1 at times >= 0") }
    }

    /// Whether the promise holds for the whole run so far.
    pub fn holds(&self) -> bool {
        self.since().is_none()
    }

    /// What a user is told when the promise does not hold: from when, and why, with its times
    /// written by `show` (seconds or dimensionless, as the run is shown).
    pub fn warning(&self, show: &dyn Fn(f64) -> String) -> Option<String> {
        let since = self.since()?;
        let mut why = Vec::new();
        let (a, _) = self.now();
        if a > WARN_ABOVE {
            let size = if a.is_finite() { format!("by about {a:.0}x") } else { "without bound".to_string() };
            // The largest amplifier, counted or pending.
            let waiting = self.inside.iter().zip(Switch::ALL).filter_map(|(p, sw)| p.map(|(_, k)| (k, sw)));
            let waiting = waiting
                .fold(None, |w: Option<(f64, Switch)>, x| if w.is_some_and(|w| w.0 >= x.0) { w } else { Some(x) });
            let most = match (self.worst, waiting) {
                (Some(w), Some((k, _))) if w.factor >= k => {
                    format!("most at t = {}: {}", show(w.t), w.cause.describe())
                }
                (_, Some((_, sw))) => format!("most now: {}", Cause::Unresolved(sw).describe()),
                (Some(w), None) => format!("most at t = {}: {}", show(w.t), w.cause.describe()),
                (None, None) => "with no single cause".to_string(),
            };
            why.push(format!("the run's switches amplify errors of the state {size} ({most})"));
        }
        if self.long_since.is_some() {
            why.push(format!(
                "the integration ran past t = {}, and integrators' errors grow with the length of a run",
                show(LONG_RUN)
            ));
        }
        Some(format!(
            "accuracy: rows after t = {} may be off by more than {PROMISE} x rtol: {}; to see how much they \
             move, run again with rtol 100 times smaller",
            show(since),
            why.join("; and ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::{DimensionlessInputs, Parameters};

    fn fig4() -> Coefficients {
        let d = DimensionlessInputs::FIG4;
        Coefficients::new(&Parameters::from_dimensionless(&d.with_degrees(40.0, 35.0, 35.0, 25.0)).unwrap())
    }

    const EXTEND: Deformation = Deformation { x: Axis::Extend, y: Axis::Extend };
    const TOL: Tolerances = Tolerances { rtol: 1e-6, atol: 1e-8, h_fixed: 1e-2, h_max: f64::INFINITY };

    /// κ of the stick exit (p falling through 0 as f grows) at f = 1.5 with rate f' = `fd`.
    fn kappa_of_stick_exit(c: &Coefficients, fd: f64) -> f64 {
        let stick = Deformation { x: Axis::Stick, y: Axis::Extend };
        let f = 1.5;
        // p = P_pass/(g² f) − ΔC/2 = 0 at this g.
        let g2 = (c.gdd_at_rest(Axis::Contract, 1.0, 1.0) + 0.5 * c.dc) / (f * 0.5 * c.dc);
        let before = State::new(1.0, 0.5, g2.sqrt(), 0.0, f, fd);
        assert!(switching::value(c, stick, Switch::X, &before).abs() < 1e-12);
        let mut after = before;
        let to = match switching::apply(c, stick, Switch::X, &mut after) {
            switching::After::Moving(to) => Some(to),
            switching::After::Deposit => None,
        };
        assert_eq!(to.map(|m| m.x), Some(Axis::Contract));
        let mut k = Conditioning::default();
        k.switch(c, &TOL, 1.0, Switch::X, (stick, &before), (to, &after));
        k.amplification
    }

    #[test]
    fn a_switch_amplifies_by_its_jump_over_the_rate_of_its_crossing() {
        let c = fig4();
        // Leaving stick, f'' jumps (k_y follows k_x from active to passive) where p crosses 0 at
        // the rate −(p + ΔC/2) f'/f: twice as slow a crossing, twice the amplification above 1.
        let (slow, fast) = (kappa_of_stick_exit(&c, 0.05), kappa_of_stick_exit(&c, 0.1));
        assert!(slow > fast && fast > 1.0, "{slow} {fast}");
        assert!(((slow - 1.0) / (fast - 1.0) - 2.0).abs() < 1e-9, "{slow} {fast}");
        // Entering stick pins g' at 0 and leaves f'' as it is (active k_y): no jump, κ = 1.
        let mut k = Conditioning::default();
        let before = State::new(1.0, 0.5, 2.4, 0.0, 1.6, 0.1);
        assert!(switching::x_accel(&c, 2.4, 1.6).0 < 0.0, "a stick");
        let stick = Deformation { x: Axis::Stick, y: Axis::Extend };
        k.switch(&c, &TOL, 1.0, Switch::X, (EXTEND, &before), (Some(stick), &before));
        assert_eq!(k.amplification, 1.0);
    }

    /// Follows `n` steps of length `h` of the X switch's function g' in extend, its values and
    /// rates at the step ends given by `s(t)` and `r(t)`, from t = `t0`.
    fn follow(k: &mut Conditioning, s: impl Fn(f64) -> f64, r: impl Fn(f64) -> f64, t0: f64, h: f64, n: usize) {
        let c = fig4();
        for i in 0..n {
            let (a, b) = (t0 + i as f64 * h, t0 + (i + 1) as f64 * h);
            let y = State::new(1.0, 0.5, 2.0, s(b), 1.5, 0.1);
            k.observe(EXTEND, b, &y);
            let turns = events::may_turn(s(a), r(a), s(b), r(b), h);
            k.no_switch(&c, (EXTEND, Switch::X, &TOL), (s(a), r(a), s(b), r(b), h, turns), (b, &y));
        }
    }

    #[test]
    fn a_near_miss_counts_where_the_function_dips_within_the_promise_of_zero_and_turns() {
        // The band of g' is 10 rtol (max |g'| + atol/rtol) ≈ 10 · 1e-6 (0.044 + 0.01) = 5.4e-7.
        for (depth, counted) in [(1e-7, true), (1e-5, false)] {
            let mut k = Conditioning::default();
            let s = |t: f64| (t - 1.05).powi(2) * 0.04 + depth;
            let r = |t: f64| 0.08 * (t - 1.05);
            follow(&mut k, s, r, 0.0, 0.1, 20);
            assert_eq!(k.undecided_since().is_some(), counted, "depth {depth}: {k:?}");
            assert_eq!(k.worst.is_some_and(|w| w.cause == Cause::NearMiss(Switch::X)), counted, "{k:?}");
        }
    }

    #[test]
    fn a_function_within_the_band_is_pending_until_it_crosses_or_leaves() {
        let c = fig4();
        let tiny = |_: f64| 1e-8;
        let flat = |_: f64| 0.0;
        let mut k = Conditioning::default();
        follow(&mut k, |t| 1.0 - t, |_| -1.0, 0.0, 0.1, 5);
        follow(&mut k, tiny, flat, 0.5, 0.1, 10);
        let pending = k.now();
        assert!(pending.0 > 1.0 && pending.1 == Some(0.5), "{pending:?}");
        assert_eq!(k.undecided_since(), Some(0.5));
        // A crossing settles it: nothing is counted for the time within the band.
        let mut crossed = k;
        let y = State::new(1.0, 0.5, 2.0, 0.0, 1.5, 0.1);
        crossed.switch(&c, &TOL, 1.5, Switch::X, (EXTEND, &y), (Some(EXTEND), &y));
        assert_eq!(crossed.now().1, None);
        assert!(crossed.undecided_since().is_none());
        // Leaving the band without a crossing counts it.
        let mut left = k;
        follow(&mut left, |t| t - 1.4, |_| 1.0, 1.5, 0.1, 2);
        assert_eq!(left.now().1, None);
        assert_eq!(left.undecided_since(), Some(0.5));
        assert!((left.amplification - pending.0).abs() <= 1e-9 * pending.0, "{} vs {}", left.amplification, pending.0);
    }

    #[test]
    fn a_bounce_amplifies_the_more_the_smaller_the_semi_axis_it_turns_at() {
        let c = fig4();
        let turn = |g: f64| {
            let mut k = Conditioning::default();
            let contract = Deformation { x: Axis::Contract, y: Axis::Extend };
            // Contracting at speed 0.5 from g = 1 to the turn at g.
            k.observe(contract, 0.5, &State::new(1.0, 0.5, 1.0, -0.5, 1.5, 0.1));
            let at = State::new(1.0, 0.5, g, 0.0, 1.5, 0.1);
            let mut after = at;
            let to = match switching::apply(&c, contract, Switch::X, &mut after) {
                switching::After::Moving(to) => Some(to),
                switching::After::Deposit => None,
            };
            k.switch(&c, &TOL, 1.0, Switch::X, (contract, &at), (to, &after));
            assert_eq!(k.worst.map(|w| w.cause), Some(Cause::Bounce(Switch::X)), "g {g}");
            k.worst.unwrap().factor
        };
        // κ = |g''| · max size of g / contraction speed, with g'' = P/(g² f) − ΔC/2 at the turn.
        let (k1, k2) = (turn(0.1), turn(0.01));
        let accel = |g: f64| c.gdd_at_rest(Axis::Contract, g, 1.5).abs();
        assert!((k2 / k1 - accel(0.01) / accel(0.1)).abs() < 1e-9 * (k2 / k1), "{k1} {k2}");
        assert!((k1 - accel(0.1) / 0.5).abs() < 1e-9 * k1, "{k1}");
    }

    #[test]
    fn the_warning_says_from_when_and_why_and_is_there_exactly_when_the_promise_may_not_hold() {
        let mut k = Conditioning::default();
        assert!(k.holds() && k.warning(&|t| format!("{t:.6}")).is_none());
        k.add(2.0, 2.0, Cause::SlowCrossing(Switch::Y));
        assert!(k.holds(), "A = 2 is within the promise");
        k.add(3.0, 5.0, Cause::Bounce(Switch::X));
        assert_eq!(k.since(), Some(0.0), "from the switch before the amplifier (the start here)");
        let w = k.warning(&|t| format!("{t:.6}")).unwrap();
        assert!(
            w.contains("rows after t = 0.000000") && w.contains("by about 6x") && w.contains("at t = 3.000000"),
            "{w}"
        );
        assert!(w.contains("g contracted and turned"), "{w}");
        let mut long = Conditioning::default();
        long.observe(EXTEND, 99.0, &State::zeros());
        assert!(long.holds());
        long.observe(EXTEND, 101.0, &State::zeros());
        assert_eq!(long.since(), Some(LONG_RUN));
        assert!(long.warning(&|t| format!("{t:.6}")).unwrap().contains("past t = 100"));
    }

    #[test]
    fn a_restored_conditioning_is_checked() {
        let mut k = Conditioning::default();
        assert_eq!(k.check(), Ok(()));
        k.add(1.0, f64::INFINITY, Cause::NearMiss(Switch::Y));
        assert_eq!(k.check(), Ok(()), "an unbounded amplification is one");
        for bad in [f64::NAN, 0.5] {
            let k = Conditioning { amplification: bad, ..Conditioning::default() };
            assert!(k.check().is_err(), "{bad}");
        }
        let k = Conditioning { long_since: Some(-1.0), ..Conditioning::default() };
        assert!(k.check().is_err());
    }
}
