//! The simulation: modes (rest, extend, contract, stick, deposited), the switches of docs/model.md §6
//! located as events on the integrator's dense output, `advance_to(t)`, and snapshots (the whole
//! simulation is plain `Copy` data, so a snapshot is a copy).
//!
//! The rooms: this file is the driver (the phases of a run, steps, switches, inputs changed
//! mid-run); [`settings`](Options) what a run is asked for; `modes` its modes, events and
//! validity; `budget` its bounds and errors; `piece` one smooth piece of it for a trajectory;
//! `checks` the consistency checks of a simulation restored from outside.

use crate::model::switching::{self, After, Switch};
use crate::model::{
    Axis, Coefficients, Deformation, F, FD, G, GD, POSITIVE, Parameters, Series, State, Tunables, UC, XC,
    centre_closed_form, centre_stop_time, jacobian, rhs, semi_axes_positive, stiffness,
};
use crate::solver::{Integrator, OdeSystem, SolverError, Stats, Tolerances, events, h_min};
use serde::{Deserialize, Serialize};

pub use crate::conditioning::{Cause, Conditioning, PROMISE};
pub use crate::model::switching::U_STOP;

mod budget;
mod checks;
pub mod clock;
mod modes;
mod piece;
mod settings;

use budget::explain;
pub use budget::{Budget, DEFAULT_MAX_STEPS, Limit, SimError};
pub(crate) use checks::{check_settings, series_of_start};
pub use modes::{Event, EventCounts, EventKind, Mode, Motion, Validity};
use piece::Eval;
pub use piece::Piece;
pub use settings::{Model, Options};

/// How the state is computed now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[expect(clippy::large_enum_variant, reason = "a simulation is plain Copy data: the series is held inline, not boxed")]
enum Phase {
    /// Nothing moves.
    Still,
    /// The early-time series from `t0` until `t0 + t_handover`, where the integrator takes over,
    /// or where a switch located on the series (`then`) is applied first.
    Series { series: Series, t0: f64, t_handover: f64, then: Option<Switch> },
    /// The integrator carries the state.
    Integrating,
    /// The rigid centre in closed form from the anchor (t0, x0, u0).
    ClosedForm { t0: f64, x0: f64, u0: f64 },
}

/// The right-hand side in one deformation mode, for the integrators.
struct System<'a> {
    c: &'a Coefficients,
    m: Deformation,
}

impl OdeSystem for System<'_> {
    #[inline]
    fn rhs(&self, y: &State) -> State {
        rhs(self.c, self.m, y)
    }
    fn jacobian(&self, y: &State) -> crate::model::Jacobian {
        jacobian(self.c, self.m, y)
    }
    fn stiffness(&self, y: &State) -> f64 {
        stiffness(self.c, self.m, y)
    }
    const POSITIVE: [bool; 6] = POSITIVE;
}

/// What `auto` chooses its explicit method by at speed `u` ([`crate::solver::auto::Problem`]).
fn auto_problem(c: &Coefficients, u: f64) -> crate::solver::auto::Problem {
    crate::solver::auto::Problem { drag_rate: c.drag_rate(u), stopping: c.u1() <= 0.0 }
}

/// Where the series ends: its hand-over time for the tolerances, or earlier, where a switching
/// function falls on it (the series continues the start's mode, which holds only until then).
pub fn series_end(c: &Coefficients, series: &Series, tol: Tolerances) -> (f64, Option<Switch>) {
    let th = series.handover_time(tol.rtol, tol.atol, 0.5);
    let mut end = (th, None);
    let m = series.mode;
    // Every switching function starts at 0 and grows (or is positive) from rest: from a
    // hair after the start to the hand-over, with the values and rates at both ends.
    let ta = th * 1e-6;
    let (ya, yb) = (series.eval(ta), series.eval(th));
    let (fa, fb) = (rhs(c, m, &ya), rhs(c, m, &yb));
    for sw in Switch::ALL.into_iter().filter(|&sw| switching::armed(c, sw)) {
        let s = |t: f64| switching::value(c, m, sw, &series.eval(t));
        let (sa, sb) = (switching::value(c, m, sw, &ya), switching::value(c, m, sw, &yb));
        if !(sa > 0.0) {
            continue;
        }
        let (ra, rb) = (switching::rate(c, m, sw, &ya, &fa), switching::rate(c, m, sw, &yb, &fb));
        let turns = events::may_turn(sa, ra, sb, rb, th - ta);
        let te = match (sb > 0.0, turns) {
            (true, false) => None,
            (_, true) => events::first_fall(s, ta, sa, th, sb),
            (false, false) => Some(events::locate(s, ta, sa, th, sb)),
        };
        if let Some(te) = te
            && te < end.0
        {
            end = (te, Some(sw));
        }
    }
    end
}

/// A running simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Simulation {
    params: Parameters,
    coef: Coefficients,
    opts: Options,
    t: f64,
    y: State,
    motion: Motion,
    deform: Deformation,
    phase: Phase,
    integ: Integrator,
    /// A switch located inside the integrator's last step, beyond the time reached so far: it is
    /// applied when the simulation reaches it (the integrator runs ahead of `t` and the state at
    /// `t` comes from its dense output).
    pending: Option<(f64, Switch)>,
    /// The time, inside the integrator's last step, at which the rear began to move up-slope,
    /// when that has not been reported yet (it is reported once the simulation reaches it).
    pending_rear: Option<f64>,
    /// No integrator step goes beyond this time (or the requested time, if later).
    horizon: f64,
    counts: EventCounts,
    validity: Validity,
}

impl Simulation {
    /// A simulation at t = 0 from validated parameters.
    pub fn new(params: Parameters, opts: Options) -> Result<Self, SimError> {
        Self::new_with(params, opts, &mut |_| {})
    }

    /// As [`Simulation::new`], reporting the start event (if the pile starts from rest).
    pub fn new_with(params: Parameters, opts: Options, on_event: &mut dyn FnMut(&Event)) -> Result<Self, SimError> {
        params.validate()?;
        opts.validate()?;
        let coef = Coefficients::new(&params);
        let eps_x_limit = Self::eps_x_limit(&params, &coef);
        let mut sim = Simulation {
            params,
            coef,
            opts,
            t: 0.0,
            y: State::new(0.0, params.u0, 1.0, 0.0, 1.0, 0.0),
            motion: Motion::Rest,
            deform: Deformation { x: Axis::Extend, y: Axis::Extend },
            phase: Phase::Still,
            integ: Integrator::new(opts.method, opts.tol, auto_problem(&coef, params.u0)),
            pending: None,
            pending_rear: None,
            horizon: f64::INFINITY,
            counts: EventCounts::default(),
            validity: Validity {
                initial_condition: params.eps_x <= eps_x_limit,
                eps_x_limit,
                aspect: params.eps_xy <= 1.0,
                rear_upslope_since: None,
                rear_upslope_now: false,
                conditioning: Conditioning::default(),
            },
        };
        sim.start(on_event);
        Ok(sim)
    }

    /// The right-hand side of condition (5.2): (tan ζ − tan δ̄) / (2 k_x,act).
    fn eps_x_limit(params: &Parameters, coef: &Coefficients) -> f64 {
        let t = &params.tunables;
        (t.zeta.tan() - t.delta_mean().tan()) / (2.0 * coef.earth.kx_act)
    }

    /// Chooses how to go on from the current state with all rates as they are.
    fn start(&mut self, on_event: &mut dyn FnMut(&Event)) {
        let y = self.y;
        let u = y[UC];
        if self.opts.model == Model::Rigid {
            if u > 0.0 || switching::starts(&self.coef) {
                if u == 0.0 {
                    self.counts.report(Event { t: self.t, kind: EventKind::Start }, on_event);
                }
                self.motion = Motion::Moving;
                self.phase = Phase::ClosedForm { t0: self.t, x0: y[XC], u0: u };
            } else {
                self.phase = Phase::Still;
            }
            return;
        }
        let can_start = switching::starts(&self.coef);
        let barely = (u > 0.0 && y[GD] == 0.0 && y[FD] == 0.0)
            .then(|| Series::new(&self.coef, y[XC], y[G], y[F], self.opts.series_order()))
            .flatten()
            .and_then(|s| s.at_speed(u, self.opts.tol.rtol, self.opts.tol.atol, slowest(&s, self.t)).map(|ts| (s, ts)));
        if let Some((series, ts)) = barely {
            // Barely moving, with both rates 0: a pile at rest a hair after its start (the series
            // from rest at the time it moves at u), to within the tolerances or the integrators'
            // resolution. No start event: it was moving.
            self.start_series(series, self.t - ts, on_event);
            self.y = series.eval(ts);
        } else if u > U_STOP || (u > 0.0 && can_start) {
            // Moving: integrate directly; choose modes for any axis whose rate is 0.
            self.motion = Motion::Moving;
            self.deform = switching::modes(&self.coef, &y);
            self.start_integrator();
        } else if u > 0.0 {
            // Slower than a stopped pile, and static friction holds it: deposited at once.
            let mut ye = y;
            switching::apply(&self.coef, self.deform, Switch::Stop, &mut ye);
            self.y = ye;
            self.motion = Motion::Deposited;
            self.phase = Phase::Still;
            self.counts.report(Event { t: self.t, kind: EventKind::Deposit }, on_event);
        } else if let Some(series) = Series::new(&self.coef, y[XC], y[G], y[F], self.opts.series_order()) {
            self.counts.report(Event { t: self.t, kind: EventKind::Start }, on_event);
            self.start_series(series, self.t, on_event);
        } else {
            // u = 0 and A ≤ C: static friction holds the pile.
            self.phase = Phase::Still;
            self.y[GD] = 0.0;
            self.y[FD] = 0.0;
        }
    }

    /// Goes on along `series`, a start from rest at `t0` (at or before now).
    fn start_series(&mut self, series: Series, t0: f64, on_event: &mut dyn FnMut(&Event)) {
        let (th, then) = series_end(&self.coef, &series, self.opts.tol);
        self.motion = Motion::Moving;
        self.deform = series.mode;
        self.phase = Phase::Series { series, t0, t_handover: th, then };
        // From rest, u_c − g' = (u1 − g2) t + O(t³): the rear moves up-slope from the start when
        // g2 > u1 (condition (5.2) broken).
        if series.g2 > series.u1 {
            self.validity.report_rear(self.t, on_event);
        }
    }

    /// Starts the integrator at the current state: afresh, or, when it was already integrating
    /// (a switch, a changed input), with the step size it had.
    fn start_integrator(&mut self) {
        let sys = System { c: &self.coef, m: self.deform };
        let h = self.integ.h_next();
        self.integ.suit(self.opts.method, auto_problem(&self.coef, self.y[UC]));
        if self.phase == Phase::Integrating {
            self.integ.restart(&sys, self.t, self.y, h);
        } else {
            self.integ.reset(&sys, self.t, self.y);
        }
        self.pending = None;
        self.pending_rear = None;
        self.phase = Phase::Integrating;
    }

    /// Integrator steps never go beyond `t` (or beyond a later requested time): set it to the end
    /// of the run (the CLI) or the experiment's stop time (the FMU) so that no work is done past it.
    pub fn set_horizon(&mut self, t: f64) {
        self.horizon = t;
    }

    /// Advances to `t_target` (dimensionless), landing exactly on it: the integrator keeps its
    /// history and may run ahead; the state at `t_target` comes from its dense output, and
    /// switches are applied in time order as they are reached.
    pub fn advance_to(&mut self, t_target: f64) -> Result<(), SimError> {
        self.advance_to_with(t_target, &mut |_| {})
    }

    /// Advances to `t_target`, calling `on_event` for every event on the way.
    pub fn advance_to_with(&mut self, t_target: f64, on_event: &mut dyn FnMut(&Event)) -> Result<(), SimError> {
        self.advance_to_within(t_target, on_event, &Budget { max_steps: self.opts.max_steps, ..Budget::default() })
    }

    /// Advances to `t_target` within `budget`: when it is used up (or its cancel flag is set),
    /// the simulation stays at the last state it reached, consistent, and the error says why.
    pub fn advance_to_within(
        &mut self,
        t_target: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
    ) -> Result<(), SimError> {
        if !(t_target.is_finite() && t_target >= self.t) {
            return Err(SimError::BadTime { now: self.t, requested: t_target });
        }
        let mut steps = 0u64;
        while self.t < t_target {
            match self.phase {
                Phase::Still => {
                    self.t = t_target;
                }
                Phase::Series { series, t0, t_handover, then } => {
                    let t_end = t0 + t_handover;
                    let t_new = t_target.min(t_end);
                    let y_new = series.eval(t_new - t0);
                    if self.validity.rear_upslope_since.is_none() && switching::rear_speed(&y_new) <= 0.0 {
                        let (ta, ra) = (self.t, switching::rear_speed(&self.y));
                        let tr = if ra > 0.0 {
                            events::locate(
                                |t| switching::rear_speed(&series.eval(t - t0)),
                                ta,
                                ra,
                                t_new,
                                switching::rear_speed(&y_new),
                            )
                        } else {
                            ta
                        };
                        self.validity.report_rear(tr, on_event);
                    }
                    self.t = t_new;
                    self.y = y_new;
                    if t_new == t_end {
                        self.counts.report(Event { t: t_end, kind: EventKind::Handover }, on_event);
                        match then {
                            Some(sw) => self.switch_at(t_end, y_new, sw, on_event)?,
                            None => self.start_integrator(),
                        }
                    }
                }
                Phase::ClosedForm { t0, x0, u0 } => {
                    let a = self.coef.u1();
                    let k = self.coef.drag;
                    let t_stop = t0 + centre_stop_time(a, k, u0);
                    if t_stop <= t_target {
                        let (x, _) = centre_closed_form(a, k, x0, u0, t_stop - t0);
                        self.pending_rear = None;
                        self.t = t_stop;
                        self.y[XC] = x;
                        self.y[UC] = 0.0;
                        self.motion = Motion::Deposited;
                        self.phase = Phase::Still;
                        self.counts.report(Event { t: t_stop, kind: EventKind::Deposit }, on_event);
                    } else {
                        let (x, u) = centre_closed_form(a, k, x0, u0, t_target - t0);
                        self.t = t_target;
                        self.y[XC] = x;
                        self.y[UC] = u;
                    }
                }
                Phase::Integrating => {
                    if let Some((te, sw)) = self.pending {
                        if te <= t_target {
                            self.reach(te, on_event);
                            self.apply_switch(te, sw, on_event)?;
                        } else {
                            self.reach(t_target, on_event);
                            self.report(t_target)?;
                        }
                    } else if self.integ.t() >= t_target {
                        self.reach(t_target, on_event);
                        self.report(t_target)?;
                    } else if t_target - self.integ.t() <= h_min(t_target) {
                        // Within the time axis' resolution of the integrator (e.g. a target a
                        // rounding error past the horizon): no step can be that short.
                        let t = self.integ.t();
                        self.reach(t, on_event);
                        self.report(t)?;
                        self.t = t_target;
                    } else {
                        if let Some(e) = budget.exceeded(steps, self.t) {
                            return Err(e);
                        }
                        // The run passes the rest of the last step before the next one.
                        let t_step = self.integ.t();
                        self.reach(t_step, on_event);
                        self.take_step(self.horizon.max(t_target))?;
                        steps += 1;
                    }
                }
            }
        }
        self.settle_rear();
        Ok(())
    }

    /// Whether the rear moves up-slope in the state the simulation stops at.
    fn settle_rear(&mut self) {
        self.validity.rear_upslope_now = self.motion == Motion::Moving && switching::rear_speed(&self.y) < 0.0;
    }

    /// Reports the rear moving up-slope once the simulation reaches the time it began.
    fn reach(&mut self, t: f64, on_event: &mut dyn FnMut(&Event)) {
        if let Some(tr) = self.pending_rear
            && tr <= t
        {
            self.pending_rear = None;
            self.validity.report_rear(tr, on_event);
        }
    }

    /// Advances to the end of the current smooth piece of the run (the end of an integrator step,
    /// a switch, the series' hand-over, a stop), but not beyond `t_limit`, and appends that piece
    /// to `pieces`: the state at any time in it, from the integrator's dense output, the series
    /// or the closed form. The pieces of a run, one after another, give its state at every time
    /// (the field, probes and peak maps are computed from them).
    pub fn push_piece(
        &mut self,
        t_limit: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
        pieces: &mut Vec<Piece>,
    ) -> Result<(), SimError> {
        if !(t_limit.is_finite() && t_limit > self.t) {
            return Err(SimError::BadTime { now: self.t, requested: t_limit });
        }
        let t0 = self.t;
        let (end, eval) = match self.phase {
            Phase::Still => (t_limit, Eval::Constant(self.y)),
            Phase::Series { series, t0: ts, t_handover, .. } => {
                ((ts + t_handover).min(t_limit), Eval::Series { series: Box::new(series), t0: ts })
            }
            Phase::ClosedForm { t0: tc, x0, u0 } => {
                let t_stop = tc + centre_stop_time(self.coef.u1(), self.coef.drag, u0);
                let eval = Eval::Closed { a: self.coef.u1(), k: self.coef.drag, t0: tc, x0, u0, y: self.y };
                (t_stop.min(t_limit), eval)
            }
            Phase::Integrating => {
                if self.pending.is_none() && self.integ.t() <= self.t && t_limit - self.t > h_min(t_limit) {
                    if let Some(e) = budget.exceeded_in_run(0, self.integ.stats().steps, self.t) {
                        return Err(e);
                    }
                    self.take_step(self.horizon.max(t_limit))?;
                }
                let end = self.pending.map_or(self.integ.t(), |(te, _)| te).min(t_limit).max(self.t);
                (if end > self.t { end } else { t_limit }, self.dense_eval())
            }
        };
        pieces.push(Piece { t0, t1: end, eval, mode: self.mode(), mode_y: self.mode_y() });
        self.advance_to_within(end, on_event, budget)
    }

    /// The integrator's last step as a piece's evaluation: its dense output.
    fn dense_eval(&mut self) -> Eval {
        let sys = System { c: &self.coef, m: self.deform };
        self.integ.prepare_dense(&sys);
        Eval::Dense(self.integ.dense_step())
    }

    /// Advances over whole integrator steps, one after another, while each ends before `t_limit`
    /// with no switch inside it: a step for which `far(y0, y1)` holds for the states at its ends
    /// is passed without its dense output, any other appended to `pieces` as
    /// [`Simulation::push_piece`] would append it. Each stretch of steps passed is reported once
    /// it ends, to `passed(n, t1, y1)`: the number of pieces before it, its end time and the
    /// state there (as [`Piece::state`] gives it at the end of the step). The first step taken
    /// that does not qualify is left for `push_piece`, the simulation at its start. Outside the
    /// integrator's phase, or inside a step, it does nothing. A run made of these and `push_piece`
    /// is, step for step, the run of `push_piece` alone, without the dense output of the steps
    /// passed.
    pub fn advance_while(
        &mut self,
        t_limit: f64,
        on_event: &mut dyn FnMut(&Event),
        budget: &Budget,
        far: impl Fn(&State, &State) -> bool,
        pieces: &mut Vec<Piece>,
        mut passed: impl FnMut(usize, f64, State),
    ) -> Result<(), SimError> {
        if !(matches!(self.phase, Phase::Integrating) && self.pending.is_none() && self.integ.t() == self.t) {
            return Ok(());
        }
        // The state at the start of each step is the integrator's; the simulation's is set once,
        // where it stops. No switch happens on the way, so the modes stay.
        let (mut t0, mut y0) = (self.t, self.y);
        let (mode, mode_y) = (self.mode(), self.mode_y());
        let (mut steps, run_steps) = (0u64, self.integ.stats().steps);
        let mut gap = None;
        while t_limit - t0 > h_min(t_limit) {
            if let Some(e) = budget.exceeded_in_run(steps, run_steps + steps, t0) {
                return Err(e);
            }
            self.take_step(self.horizon.max(t_limit))?;
            steps += 1;
            let (t1, y1) = (self.integ.t(), *self.integ.y());
            if self.pending.is_some() || t1 >= t_limit {
                break;
            }
            if far(&y0, &y1) {
                gap = Some((t1, y1));
            } else {
                if let Some((tg, yg)) = gap.take() {
                    passed(pieces.len(), tg, yg);
                }
                pieces.push(Piece { t0, t1, eval: self.dense_eval(), mode, mode_y });
            }
            self.reach(t1, on_event);
            (t0, y0) = (t1, y1);
        }
        if let Some((tg, yg)) = gap {
            passed(pieces.len(), tg, yg);
        }
        if t0 != self.t {
            self.accept(t0, y0)?;
            self.settle_rear();
        }
        Ok(())
    }

    /// The state at `t` inside the integrator's last step, from its dense output.
    fn report(&mut self, t: f64) -> Result<(), SimError> {
        let y = if t == self.integ.t() {
            *self.integ.y()
        } else {
            let sys = System { c: &self.coef, m: self.deform };
            self.integ.prepare_dense(&sys);
            self.integ.dense(t)
        };
        self.accept(t, y)
    }

    /// Takes `y` as the state at `t`, unless it is not finite or has a semi-axis at or below 0:
    /// the last line of defence, so that no such state ever leaves the simulation with success.
    fn accept(&mut self, t: f64, y: State) -> Result<(), SimError> {
        if !y.iter().all(|v| v.is_finite()) {
            return Err(SimError::Solver(SolverError::NonFinite { t }));
        }
        if !semi_axes_positive(&y) {
            let h = self.integ.t() - self.integ.t_prev();
            return Err(explain(SolverError::OutOfDomain { t, h }, &y, self.opts.method, self.integ.implicit()));
        }
        self.y = y;
        self.t = t;
        Ok(())
    }

    /// One accepted integrator step (not beyond `t_limit`). The earliest switch inside it becomes
    /// `pending`, and the rear's first move up-slope `pending_rear`: each switching function is
    /// located on the dense output where it falls between the step's ends, and also where its
    /// ends (values and rates) leave room for a fall and rise inside the step that the ends hide
    /// (a switch pair inside one step), which sampling the dense output then finds.
    fn take_step(&mut self, t_limit: f64) -> Result<(), SimError> {
        let (t0, y0, f0) = self.integ.end();
        let (c, m) = (&self.coef, self.deform);
        let sys = System { c, m };
        // The switches that can fire with these coefficients.
        let armed = Switch::ALL.map(|sw| (sw, switching::armed(c, sw)));
        // While the Coulomb term C f'/u_c acts faster than a step (a start from a tiny speed,
        // near the friction threshold or a stop), its rate C/u_c must not change by more than
        // half within a step: no error estimate of a fixed-stage method sees a stiffness that
        // changes by orders of magnitude inside the step it judges.
        let (u, du) = (y0[UC], f0[UC]);
        let t_limit = if m.y != Axis::Stick && du != 0.0 && self.integ.h_next() * c.c > u {
            t_limit.min(t0 + 0.5 * u / du.abs())
        } else {
            t_limit
        };
        loop {
            if let Err(e) = self.integ.step(&sys, t_limit) {
                return Err(explain(e, self.integ.y(), self.opts.method, self.integ.implicit()));
            }
            // A mode that begins and ends inside the step, too short for its samples to show:
            // the step again, a sixteenth as long, while that is above the time resolution.
            let h = (self.integ.t() - t0) / 16.0;
            let y1 = *self.integ.y();
            let unresolved = h >= h_min(t0)
                && armed.into_iter().any(|(sw, armed)| {
                    armed
                        && just_switched_and_fell(c, m, sw, &y0, &y1)
                        && rise_and_fall(&mut self.integ, &sys, sw, (t0, &y0, &f0)) == RiseAndFall::Unresolved
                });
            if !unresolved {
                break;
            }
            self.integ.restart(&sys, t0, y0, h);
        }
        let (t1, y1, f1) = self.integ.end();
        self.validity.conditioning.observe(m, t1, &y1);
        let mut first: Option<(f64, Switch)> = None;
        for (sw, armed) in armed {
            if !armed {
                continue;
            }
            let value = |y: &State| switching::value(c, m, sw, y);
            let (s0, s1) = (value(&y0), value(&y1));
            let te = if s1 < 0.0 && s0 == 0.0 {
                match rise_and_fall(&mut self.integ, &sys, sw, (t0, &y0, &f0)) {
                    RiseAndFall::Resolved(te) => Some(te),
                    // Just switched, and it fell below 0 at once (by rounding, or faster than the
                    // shortest step shows): decide again at the end of this step (always progress).
                    RiseAndFall::Unresolved => Some(t1),
                }
            } else {
                let (r0, r1) = (switching::rate(c, m, sw, &y0, &f0), switching::rate(c, m, sw, &y1, &f1));
                let turns = events::may_turn(s0, r0, s1, r1, t1 - t0);
                let te = fall_inside(&mut self.integ, &sys, value, (t0, s0, r0), (t1, s1, r1), turns);
                if te.is_none() {
                    let ends = (s0, r0, s1, r1, t1 - t0, turns);
                    self.validity.conditioning.no_switch(c, (m, sw, &self.opts.tol), ends, (t1, &y1));
                }
                te
            };
            if let Some(te) = te
                && first.is_none_or(|(tf, _)| te < tf)
            {
                first = Some((te, sw));
            }
        }
        self.pending = first;
        if self.validity.rear_upslope_since.is_none() && self.opts.model == Model::Spreading {
            let (r0, r1) = (switching::rear_speed(&y0), switching::rear_speed(&y1));
            self.pending_rear = if r0 <= 0.0 {
                (r1 <= 0.0).then_some(t0)
            } else {
                let (d0, d1) = (f0[UC] - f0[GD], f1[UC] - f1[GD]);
                let turns = events::may_turn(r0, d0, r1, d1, t1 - t0);
                fall_inside(&mut self.integ, &sys, switching::rear_speed, (t0, r0, d0), (t1, r1, d1), turns)
            };
        }
        Ok(())
    }

    /// Applies the located switch `sw` at `te` (inside the integrator's last step).
    fn apply_switch(&mut self, te: f64, sw: Switch, on_event: &mut dyn FnMut(&Event)) -> Result<(), SimError> {
        let ye = if te == self.integ.t() { *self.integ.y() } else { self.integ.dense(te) };
        self.switch_at(te, ye, sw, on_event)
    }

    /// Applies switch `sw` at `te`, where the state is `ye`, and goes on in the new mode.
    fn switch_at(
        &mut self,
        te: f64,
        mut ye: State,
        sw: Switch,
        on_event: &mut dyn FnMut(&Event),
    ) -> Result<(), SimError> {
        self.pending = None;
        let from = self.deform;
        let before = ye;
        let after = switching::apply(&self.coef, from, sw, &mut ye);
        let to = match after {
            After::Moving(to) => Some(to),
            After::Deposit => None,
        };
        self.validity.conditioning.switch(&self.coef, &self.opts.tol, te, sw, (from, &before), (to, &ye));
        self.accept(te, ye)?;
        match after {
            After::Deposit => {
                self.motion = Motion::Deposited;
                self.phase = Phase::Still;
                self.pending_rear = None;
                self.counts.report(Event { t: te, kind: EventKind::Deposit }, on_event);
            }
            After::Moving(to) => {
                self.deform = to;
                // The same mode again (a rate touching 0 and turning back) is no switch to report.
                self.counts.report_switches(te, from, to, on_event);
                self.start_integrator();
            }
        }
        Ok(())
    }

    /// Changes the slope, bed friction or drag from now on (a co-simulation input). A pile at
    /// rest or deposited whose slope steepens until A > C starts again (docs/model.md §6.4).
    pub fn set_tunables(&mut self, tunables: Tunables) -> Result<(), SimError> {
        self.set_tunables_with(tunables, &mut |_| {})
    }

    /// As [`Simulation::set_tunables`], reporting events.
    pub fn set_tunables_with(&mut self, tunables: Tunables, on_event: &mut dyn FnMut(&Event)) -> Result<(), SimError> {
        tunables.validate(self.params.phi)?;
        if tunables == self.params.tunables {
            return Ok(());
        }
        self.params.tunables = tunables;
        self.coef = Coefficients::new(&self.params);
        match self.phase {
            Phase::Still => {
                if switching::starts(&self.coef) {
                    self.start(on_event);
                }
            }
            Phase::ClosedForm { .. } | Phase::Series { .. } | Phase::Integrating => {
                // Re-anchor at the current state; modes of axes at rate 0 are decided afresh.
                if self.y[UC] > 0.0 {
                    let old = self.deform;
                    self.start(on_event);
                    if self.opts.model == Model::Spreading {
                        self.counts.report_switches(self.t, old, self.deform, on_event);
                    }
                } else {
                    // Still at the very start of a series (u = 0): restart it with the new slope.
                    self.motion = Motion::Rest;
                    self.phase = Phase::Still;
                    self.start(on_event);
                }
            }
        }
        Ok(())
    }

    /// Current dimensionless time.
    pub fn t(&self) -> f64 {
        self.t
    }
    /// Current state `[x_c, u_c, g, g', f, f']`.
    pub fn state(&self) -> &State {
        &self.y
    }
    pub fn params(&self) -> &Parameters {
        &self.params
    }
    pub fn coefficients(&self) -> &Coefficients {
        &self.coef
    }
    pub fn options(&self) -> &Options {
        &self.opts
    }
    pub fn deformation(&self) -> Deformation {
        self.deform
    }
    /// The mode a user sees (the down-slope one while moving).
    pub fn mode(&self) -> Mode {
        Mode::of(self.motion, self.deform, self.opts.model).0
    }
    /// The cross-slope deformation mode while moving.
    pub fn mode_y(&self) -> Mode {
        Mode::of(self.motion, self.deform, self.opts.model).1
    }
    pub fn validity(&self) -> &Validity {
        &self.validity
    }
    pub fn event_counts(&self) -> &EventCounts {
        &self.counts
    }
    /// Integrator work so far.
    pub fn stats(&self) -> Stats {
        self.integ.stats()
    }
    /// The early-time series the state follows now, if it does: the series, when it started (at
    /// or before the simulation's start for a pile that was barely moving), how long after that
    /// it hands over to the integrator, and whether a switch located on it ends it there.
    pub fn series(&self) -> Option<(Series, f64, f64, bool)> {
        match self.phase {
            Phase::Series { series, t0, t_handover, then } => Some((series, t0, t_handover, then.is_some())),
            _ => None,
        }
    }
}

/// Whether switch `sw`'s function was exactly 0 at the start `y0` of a step (it was just switched
/// there) and is below 0 at its end `y1`.
#[inline]
fn just_switched_and_fell(c: &Coefficients, m: Deformation, sw: Switch, y0: &State, y1: &State) -> bool {
    switching::value(c, m, sw, y1) < 0.0 && switching::value(c, m, sw, y0) == 0.0
}

/// Where switch `sw`'s function, just switched to 0 at the start `(t0, y0)` of the integrator's
/// last step (with right-hand side `f0` there) and below 0 at its end
/// ([`just_switched_and_fell`]), fell: resolved when it rose first and the dense output's samples
/// show where it fell (a whole mode inside one step); unresolved when it is below 0 from the
/// first sample on (or did not rise at all).
fn rise_and_fall(integ: &mut Integrator, sys: &System, sw: Switch, (t0, y0, f0): (f64, &State, &State)) -> RiseAndFall {
    let (c, m) = (sys.c, sys.m);
    let value = |y: &State| switching::value(c, m, sw, y);
    let (t1, s1) = (integ.t(), value(integ.y()));
    if !(switching::rate(c, m, sw, y0, f0) > 0.0) {
        return RiseAndFall::Unresolved;
    }
    integ.prepare_dense(sys);
    let integ = &*integ;
    let first_sample = t0 + (t1 - t0) / (events::SAMPLES + 1) as f64;
    match events::first_fall(|t| value(&integ.dense(t)), t0, f64::MIN_POSITIVE, t1, s1) {
        Some(te) if te > first_sample => RiseAndFall::Resolved(te),
        _ => RiseAndFall::Unresolved,
    }
}

/// The slowest start at time `t` an integrator resolves: the shortest admissible step ([`h_min`])
/// has to let the speed double over a few steps (the Coulomb term's rate C/u_c may not change by
/// more than half in one), u ≥ 8 h_min u1.
fn slowest(series: &Series, t: f64) -> f64 {
    8.0 * h_min(t) * series.u1
}

/// What [`rise_and_fall`] finds.
#[derive(Debug, Clone, Copy, PartialEq)]
enum RiseAndFall {
    Resolved(f64),
    Unresolved,
}

/// The first time inside the integrator's last step at which `value` falls to ≤ 0, given its
/// value and rate at both ends and whether they leave room for it to turn inside the step
/// ([`events::may_turn`]); `None` when it does not.
fn fall_inside(
    integ: &mut Integrator,
    sys: &System,
    value: impl Fn(&State) -> f64,
    (t0, s0, _): (f64, f64, f64),
    (t1, s1, _): (f64, f64, f64),
    turns: bool,
) -> Option<f64> {
    if !(s0 > 0.0) {
        return None;
    }
    if s1 > 0.0 && !turns {
        return None;
    }
    integ.prepare_dense(sys);
    let integ = &*integ;
    let s = |t: f64| value(&integ.dense(t));
    if turns { events::first_fall(s, t0, s0, t1, s1) } else { Some(events::locate(s, t0, s0, t1, s1)) }
}
