//! The simulation: modes (rest, extend, contract, stick, deposited), the switches of MODEL.md §6
//! located as events on the integrator's dense output, `advance_to(t)`, and snapshots (the whole
//! simulation is plain `Copy` data, so a snapshot is a copy).

use crate::model::{
    Axis, Coefficients, Deformation, F, FD, G, GD, ParamId, ParameterError, Parameters, Series, State, Tunables, UC,
    XC, centre_closed_form, centre_stop_time, decide, jacobian, rhs, x_switch, y_switch,
};
use crate::solver::{Integrator, Method, OdeSystem, SolverError, Stats, Tolerances, events, h_min};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Below this dimensionless speed a decelerating pile counts as stopped (MODEL.md §6.3).
pub const U_STOP: f64 = 1e-9;

/// Which model a scene asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The similarity solution: centre of mass and both spreads (six states).
    #[default]
    Spreading,
    /// The classical Voellmy point mass: the centre only, spreads frozen (closed form).
    Rigid,
}

/// Numerical options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Options {
    pub method: Method,
    pub tol: Tolerances,
    pub model: Model,
    /// Most integrator steps one call of [`Simulation::advance_to_with`] may take.
    pub max_steps: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dopri5,
            tol: Tolerances::default(),
            model: Model::Spreading,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl Options {
    /// Checks every option against the parameter table (atol > 0: a component can be exactly 0
    /// for good, g' while the pile sticks, and a pure relative scale would divide by zero there).
    pub fn validate(&self) -> Result<(), ParameterError> {
        let t = &self.tol;
        ParamId::Rtol.spec().check(t.rtol)?;
        ParamId::Atol.spec().check(t.atol)?;
        ParamId::Rk4Step.spec().check(t.h_fixed)?;
        ParamId::HMax.spec().check(t.h_max)?;
        ParamId::MaxSteps.spec().check(self.max_steps as f64)
    }
}

/// The mode a user sees.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Released but not moving: the slope is too gentle to start it (tan ζ ≤ tan δ̄).
    Rest,
    /// Moving and extending down-slope (active pressure).
    Extend,
    /// Moving and contracting down-slope (passive pressure).
    Contract,
    /// Moving, rigid down-slope (g' held at 0).
    Stick,
    /// Stopped after moving; static friction holds it.
    Deposited,
}

impl Mode {
    pub const ALL: [Mode; 5] = [Mode::Rest, Mode::Extend, Mode::Contract, Mode::Stick, Mode::Deposited];
    pub fn name(self) -> &'static str {
        match self {
            Mode::Rest => "rest",
            Mode::Extend => "extend",
            Mode::Contract => "contract",
            Mode::Stick => "stick",
            Mode::Deposited => "deposited",
        }
    }
    /// 1-based code (the FMU's Enumeration value).
    pub fn code(self) -> i32 {
        Mode::ALL.iter().position(|m| *m == self).unwrap_or(0) as i32 + 1
    }
    fn from_axis(a: Axis) -> Mode {
        match a {
            Axis::Extend => Mode::Extend,
            Axis::Contract => Mode::Contract,
            Axis::Stick => Mode::Stick,
        }
    }
}

/// Whether the pile moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Motion {
    Rest,
    Moving,
    Deposited,
}

/// What happened at an event.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    /// The pile started from rest (series start).
    Start,
    /// The early-time series handed over to the integrator.
    Handover,
    /// The down-slope deformation mode changed.
    XSwitch { from: Axis, to: Axis },
    /// The cross-slope deformation mode changed.
    YSwitch { from: Axis, to: Axis },
    /// The pile stopped and was deposited.
    Deposit,
    /// The rear of the pile began to move up-slope (validity lost, MODEL.md §7).
    RearUpslope,
}

/// One event with its (dimensionless) time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Event {
    pub t: f64,
    pub kind: EventKind,
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            EventKind::Start => write!(f, "t = {:.12}: start from rest", self.t),
            EventKind::Handover => write!(f, "t = {:.12}: early-time series handed over to the integrator", self.t),
            EventKind::XSwitch { from, to } => {
                write!(f, "t = {:.12}: down-slope {} -> {}", self.t, from.name(), to.name())
            }
            EventKind::YSwitch { from, to } => {
                write!(f, "t = {:.12}: cross-slope {} -> {}", self.t, from.name(), to.name())
            }
            EventKind::Deposit => write!(f, "t = {:.12}: stopped, deposited", self.t),
            EventKind::RearUpslope => {
                write!(f, "t = {:.12}: rear moves up-slope (similarity assumption u >= 0 broken)", self.t)
            }
        }
    }
}

/// Event counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct EventCounts {
    pub x_switches: u64,
    pub y_switches: u64,
    pub deposits: u64,
    pub starts: u64,
}

impl EventCounts {
    pub fn total(&self) -> u64 {
        self.x_switches + self.y_switches + self.deposits + self.starts
    }
}

/// Validity diagnostics (MODEL.md §7): reported, never refused.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Validity {
    /// Condition (5.1)/(5.2) at the start: ε_x ≤ (tan ζ − tan δ̄)/(2 k_x,act).
    pub initial_condition: bool,
    /// The right-hand side of (5.2), for reference.
    pub eps_x_limit: f64,
    /// ε_xy ≤ 1.
    pub aspect: bool,
    /// First time the rear moved up-slope (u_c − g' < 0), if ever.
    pub rear_upslope_since: Option<f64>,
    /// Whether the rear moves up-slope now.
    pub rear_upslope_now: bool,
}

impl Validity {
    /// Everything holds now.
    pub fn valid(&self) -> bool {
        self.aspect && !self.rear_upslope_now
    }

    /// Human-readable warnings.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if !self.initial_condition {
            w.push(format!(
                "condition (5.2) fails: eps_x exceeds (tan zeta - tan delta)/(2 k_x,act) = {:.4}; the rear may move up-slope at the start",
                self.eps_x_limit
            ));
        }
        if !self.aspect {
            w.push("eps_xy > 1: the model assumes L_y <= L_x".into());
        }
        if let Some(t) = self.rear_upslope_since {
            w.push(format!(
                "the rear moved up-slope (u_c - g' < 0) from t = {t:.6}: the similarity solution assumes u >= 0"
            ));
        }
        w
    }
}

/// The integrator steps one call of [`Simulation::advance_to_within`] may take by default.
/// Every valid scenario needs far fewer (the sweep in `tests/sweep.rs` measures it); the bound
/// turns a run that would not finish into an error that says so.
pub const DEFAULT_MAX_STEPS: u64 = 1_000_000;

/// How often (in integrator steps) the deadline and the cancel flag are looked at.
const BUDGET_CHECK_EVERY: u64 = 64;

/// The work one call may do: a number of integrator steps, a wall-clock deadline, and a flag
/// another thread sets to stop it (a signal handler, an FMU's terminate).
#[derive(Debug, Clone, Copy)]
pub struct Budget<'a> {
    pub max_steps: u64,
    pub deadline: Option<Instant>,
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for Budget<'_> {
    fn default() -> Self {
        Budget { max_steps: DEFAULT_MAX_STEPS, deadline: None, cancel: None }
    }
}

impl Budget<'_> {
    /// Why the call must stop now, after `steps` steps of it, if it must.
    fn exceeded(&self, steps: u64, t: f64) -> Option<SimError> {
        if steps >= self.max_steps {
            return Some(SimError::WorkLimit { limit: Limit::Steps(self.max_steps), t });
        }
        if steps.is_multiple_of(BUDGET_CHECK_EVERY) {
            if self.cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                return Some(SimError::Cancelled { t });
            }
            if let Some(d) = self.deadline
                && Instant::now() >= d
            {
                return Some(SimError::WorkLimit { limit: Limit::Deadline, t });
            }
        }
        None
    }
}

/// Which bound of a [`Budget`] was reached.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    Steps(u64),
    Deadline,
}

/// Why a simulation could not go on.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    Parameter(ParameterError),
    Solver(SolverError),
    /// `advance_to` asked for a time before the current one, or not a finite time.
    BadTime {
        now: f64,
        requested: f64,
    },
    /// The call used up its [`Budget`] at (dimensionless) time `t`.
    WorkLimit {
        limit: Limit,
        t: f64,
    },
    /// The budget's cancel flag was set; the simulation stopped at `t`.
    Cancelled {
        t: f64,
    },
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Parameter(e) => e.fmt(f),
            SimError::Solver(e) => e.fmt(f),
            SimError::WorkLimit { limit: Limit::Steps(n), t } => write!(
                f,
                "stopped after {n} integrator steps at t = {t:.6} without reaching the requested time: \
                 the run needs more work than its step limit allows (raise max_steps, or shorten t_end)"
            ),
            SimError::WorkLimit { limit: Limit::Deadline, t } => write!(
                f,
                "stopped at t = {t:.6}: the wall-clock time limit was reached before the requested time \
                 (raise the time limit, or shorten t_end)"
            ),
            SimError::Cancelled { t } => write!(f, "cancelled at t = {t:.6}"),
            SimError::BadTime { now, requested } => {
                write!(
                    f,
                    "cannot advance to t = {requested}: the simulation is at t = {now} and only moves forward to finite times"
                )
            }
        }
    }
}

impl std::error::Error for SimError {}

impl From<ParameterError> for SimError {
    fn from(e: ParameterError) -> Self {
        SimError::Parameter(e)
    }
}
impl From<SolverError> for SimError {
    fn from(e: SolverError) -> Self {
        SimError::Solver(e)
    }
}

/// How the state is computed now.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[expect(clippy::large_enum_variant, reason = "a simulation is plain Copy data: the series is held inline, not boxed")]
enum Phase {
    /// Nothing moves.
    Still,
    /// The early-time series from `t0` until `t0 + t_handover`.
    Series { series: Series, t0: f64, t_handover: f64 },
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
}

/// Which switch fired.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
enum Switch {
    X,
    Y,
    Stop,
}

/// The mode after a located switch of an axis in mode `from`. Leaving stick, the crossing says
/// which way (a rose through 0: extend; else p fell through 0: contract), so a tie at the root
/// cannot keep the pile stuck; a rate reaching 0 is decided by the rule of MODEL.md §6.
fn leave(from: Axis, a: f64, p: f64) -> Axis {
    match from {
        Axis::Stick => {
            if a >= 0.0 {
                Axis::Extend
            } else {
                Axis::Contract
            }
        }
        _ => decide(a, p),
    }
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
        let t = &params.tunables;
        let eps_x_limit = (t.zeta.tan() - t.delta_mean().tan()) / (2.0 * coef.earth.kx_act);
        let mut sim = Simulation {
            params,
            coef,
            opts,
            t: 0.0,
            y: State::new(0.0, params.u0, 1.0, 0.0, 1.0, 0.0),
            motion: Motion::Rest,
            deform: Deformation { x: Axis::Extend, y: Axis::Extend },
            phase: Phase::Still,
            integ: Integrator::new(opts.method, opts.tol),
            pending: None,
            horizon: f64::INFINITY,
            counts: EventCounts::default(),
            validity: Validity {
                initial_condition: params.eps_x <= eps_x_limit,
                eps_x_limit,
                aspect: params.eps_xy <= 1.0,
                rear_upslope_since: None,
                rear_upslope_now: false,
            },
        };
        sim.start(on_event);
        Ok(sim)
    }

    /// Chooses how to go on from the current state with all rates as they are.
    fn start(&mut self, on_event: &mut dyn FnMut(&Event)) {
        let y = self.y;
        let u = y[UC];
        if self.opts.model == Model::Rigid {
            if u > 0.0 || self.coef.u1() > 0.0 {
                if u == 0.0 {
                    self.emit(Event { t: self.t, kind: EventKind::Start }, on_event);
                }
                self.motion = Motion::Moving;
                self.phase = Phase::ClosedForm { t0: self.t, x0: y[XC], u0: u };
            } else {
                self.phase = Phase::Still;
            }
            return;
        }
        if u > 0.0 {
            // Moving: integrate directly; choose modes for any axis whose rate is 0.
            self.motion = Motion::Moving;
            if y[GD] == 0.0 {
                let (a, p) = x_switch(&self.coef, y[G], y[F]);
                self.deform.x = decide(a, p);
            } else {
                self.deform.x = if y[GD] > 0.0 { Axis::Extend } else { Axis::Contract };
            }
            if y[FD] == 0.0 {
                let (a, p) = y_switch(&self.coef, self.deform.x, y[G], y[F]);
                self.deform.y = decide(a, p);
            } else {
                self.deform.y = if y[FD] > 0.0 { Axis::Extend } else { Axis::Contract };
            }
            self.start_integrator();
        } else if let Some(series) = Series::new(&self.coef, y[XC], y[G], y[F]) {
            self.emit(Event { t: self.t, kind: EventKind::Start }, on_event);
            let th = series.handover_time(self.opts.tol.rtol, self.opts.tol.atol, 0.5);
            self.motion = Motion::Moving;
            self.deform = series.mode;
            self.phase = Phase::Series { series, t0: self.t, t_handover: th };
        } else {
            // u = 0 and A ≤ C: static friction holds the pile.
            self.phase = Phase::Still;
            self.y[GD] = 0.0;
            self.y[FD] = 0.0;
        }
    }

    /// Starts the integrator at the current state: afresh, or, when it was already integrating
    /// (a switch, a changed input), with the step size it had.
    fn start_integrator(&mut self) {
        let sys = System { c: &self.coef, m: self.deform };
        if self.phase == Phase::Integrating {
            let h = self.integ.h_next();
            self.integ.restart(&sys, self.t, self.y, h);
        } else {
            self.integ.reset(&sys, self.t, self.y);
        }
        self.pending = None;
        self.phase = Phase::Integrating;
    }

    /// Integrator steps never go beyond `t` (or beyond a later requested time): set it to the end
    /// of the run (the CLI) or the experiment's stop time (the FMU) so that no work is done past it.
    pub fn set_horizon(&mut self, t: f64) {
        self.horizon = t;
    }

    fn emit(&mut self, e: Event, on_event: &mut dyn FnMut(&Event)) {
        match e.kind {
            EventKind::XSwitch { .. } => self.counts.x_switches += 1,
            EventKind::YSwitch { .. } => self.counts.y_switches += 1,
            EventKind::Deposit => self.counts.deposits += 1,
            EventKind::Start => self.counts.starts += 1,
            EventKind::Handover | EventKind::RearUpslope => {}
        }
        on_event(&e);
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
                Phase::Series { series, t0, t_handover } => {
                    let t_end = t0 + t_handover;
                    if t_target < t_end {
                        self.t = t_target;
                        self.y = series.eval(t_target - t0);
                    } else {
                        self.t = t_end;
                        self.y = series.eval(t_handover);
                        self.emit(Event { t: t_end, kind: EventKind::Handover }, on_event);
                        self.start_integrator();
                    }
                }
                Phase::ClosedForm { t0, x0, u0 } => {
                    let a = self.coef.u1();
                    let k = self.coef.drag;
                    let t_stop = t0 + centre_stop_time(a, k, u0);
                    if t_stop <= t_target {
                        let (x, _) = centre_closed_form(a, k, x0, u0, t_stop - t0);
                        self.t = t_stop;
                        self.y[XC] = x;
                        self.y[UC] = 0.0;
                        self.motion = Motion::Deposited;
                        self.phase = Phase::Still;
                        self.emit(Event { t: t_stop, kind: EventKind::Deposit }, on_event);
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
                            self.apply_switch(te, sw, on_event);
                        } else {
                            self.report(t_target);
                        }
                    } else if self.integ.t() >= t_target {
                        self.report(t_target);
                    } else if t_target - self.integ.t() <= h_min(t_target) {
                        // Within the time axis' resolution of the integrator (e.g. a target a
                        // rounding error past the horizon): no step can be that short.
                        let t = self.integ.t();
                        self.report(t);
                        self.t = t_target;
                    } else {
                        if let Some(e) = budget.exceeded(steps, self.t) {
                            return Err(e);
                        }
                        self.take_step(self.horizon.max(t_target))?;
                        steps += 1;
                    }
                }
            }
            self.check_rear(on_event);
        }
        Ok(())
    }

    /// The state at `t` inside the integrator's last step, from its dense output.
    fn report(&mut self, t: f64) {
        self.y = if t == self.integ.t() {
            *self.integ.y()
        } else {
            let sys = System { c: &self.coef, m: self.deform };
            self.integ.prepare_dense(&sys);
            self.integ.dense(t)
        };
        self.t = t;
    }

    /// One accepted integrator step (not beyond `t_limit`); the earliest switch inside it becomes
    /// `pending`.
    fn take_step(&mut self, t_limit: f64) -> Result<(), SimError> {
        let y0 = *self.integ.y();
        let t0 = self.integ.t();
        {
            let sys = System { c: &self.coef, m: self.deform };
            self.integ.step(&sys, t_limit)?;
        }
        let t1 = self.integ.t();
        let y1 = *self.integ.y();
        let mut first: Option<(f64, Switch)> = None;
        let mut dense_ready = false;
        for sw in [Switch::X, Switch::Y, Switch::Stop] {
            let Some((g0, g1)) = self.crossing(sw, &y0, &y1) else { continue };
            if !dense_ready {
                let sys = System { c: &self.coef, m: self.deform };
                self.integ.prepare_dense(&sys);
                dense_ready = true;
            }
            let te = if g0 == 0.0 {
                // Just switched with the rate at exactly 0, and rounding put it on the wrong side
                // at once: decide again at the end of this step (always progress).
                t1
            } else {
                let integ = self.integ;
                let this = *self;
                events::locate(|t| this.switch_value(sw, &integ.dense(t)), t0, g0, t1, g1)
            };
            if first.is_none_or(|(tf, _)| te < tf) {
                first = Some((te, sw));
            }
        }
        self.pending = first;
        Ok(())
    }

    /// Applies the located switch `sw` at `te` (inside the integrator's last step).
    fn apply_switch(&mut self, te: f64, sw: Switch, on_event: &mut dyn FnMut(&Event)) {
        let mut ye = if te == self.integ.t() { *self.integ.y() } else { self.integ.dense(te) };
        self.t = te;
        self.pending = None;
        match sw {
            Switch::Stop => {
                ye[UC] = 0.0;
                ye[GD] = 0.0;
                ye[FD] = 0.0;
                self.y = ye;
                self.motion = Motion::Deposited;
                self.phase = Phase::Still;
                self.emit(Event { t: te, kind: EventKind::Deposit }, on_event);
                return;
            }
            Switch::X => {
                ye[GD] = 0.0;
                let (a, p) = x_switch(&self.coef, ye[G], ye[F]);
                let from = self.deform.x;
                let to = leave(from, a, p);
                self.deform.x = to;
                // The same mode again (a rate touching 0 and turning back) is no switch to report.
                if to != from {
                    self.emit(Event { t: te, kind: EventKind::XSwitch { from, to } }, on_event);
                }
            }
            Switch::Y => {
                ye[FD] = 0.0;
                let (a, p) = y_switch(&self.coef, self.deform.x, ye[G], ye[F]);
                let from = self.deform.y;
                let to = leave(from, a, p);
                self.deform.y = to;
                if to != from {
                    self.emit(Event { t: te, kind: EventKind::YSwitch { from, to } }, on_event);
                }
            }
        }
        self.y = ye;
        self.start_integrator();
    }

    /// The switching function of `sw` in the current mode at state `y`.
    fn switch_value(&self, sw: Switch, y: &State) -> f64 {
        match sw {
            Switch::Stop => y[UC] - U_STOP,
            Switch::X => match self.deform.x {
                Axis::Extend => y[GD],
                Axis::Contract => -y[GD],
                // Leaves stick when a rises through 0 or p falls through 0: min(-a, p) falls.
                Axis::Stick => {
                    let (a, p) = x_switch(&self.coef, y[G], y[F]);
                    (-a).min(p)
                }
            },
            Switch::Y => match self.deform.y {
                Axis::Extend => y[FD],
                Axis::Contract => -y[FD],
                Axis::Stick => {
                    let (a, p) = y_switch(&self.coef, self.deform.x, y[G], y[F]);
                    (-a).min(p)
                }
            },
        }
    }

    /// Whether switch `sw` fires over a step from y0 to y1: its values if so. Every switching
    /// function is defined to fall from > 0 to ≤ 0; a value of exactly 0 at the start (just
    /// switched) fires only when the end is strictly negative.
    fn crossing(&self, sw: Switch, y0: &State, y1: &State) -> Option<(f64, f64)> {
        if sw == Switch::Stop && self.coef.u1() > 0.0 {
            return None;
        }
        let g0 = self.switch_value(sw, y0);
        let g1 = self.switch_value(sw, y1);
        if events::falls(g0, g1) || (g0 == 0.0 && g1 < 0.0) { Some((g0, g1)) } else { None }
    }

    fn check_rear(&mut self, on_event: &mut dyn FnMut(&Event)) {
        let up = self.motion == Motion::Moving && self.y[UC] - self.y[GD] < 0.0;
        if up && self.validity.rear_upslope_since.is_none() {
            self.validity.rear_upslope_since = Some(self.t);
            on_event(&Event { t: self.t, kind: EventKind::RearUpslope });
        }
        self.validity.rear_upslope_now = up;
    }

    /// Changes the slope, bed friction or drag from now on (a co-simulation input). A pile at
    /// rest or deposited whose slope steepens until A > C starts again (MODEL.md §6.4).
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
                if self.coef.u1() > 0.0 {
                    self.start(on_event);
                }
            }
            Phase::ClosedForm { .. } | Phase::Series { .. } | Phase::Integrating => {
                // Re-anchor at the current state; modes of axes at rate 0 are decided afresh.
                if self.y[UC] > 0.0 {
                    let old = self.deform;
                    self.start(on_event);
                    if self.opts.model == Model::Spreading {
                        if old.x != self.deform.x {
                            self.emit(
                                Event { t: self.t, kind: EventKind::XSwitch { from: old.x, to: self.deform.x } },
                                on_event,
                            );
                        }
                        if old.y != self.deform.y {
                            self.emit(
                                Event { t: self.t, kind: EventKind::YSwitch { from: old.y, to: self.deform.y } },
                                on_event,
                            );
                        }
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
        match self.motion {
            Motion::Rest => Mode::Rest,
            Motion::Deposited => Mode::Deposited,
            Motion::Moving if self.opts.model == Model::Rigid => Mode::Stick,
            Motion::Moving => Mode::from_axis(self.deform.x),
        }
    }
    /// The cross-slope deformation mode while moving.
    pub fn mode_y(&self) -> Mode {
        match self.motion {
            Motion::Moving if self.opts.model == Model::Spreading => Mode::from_axis(self.deform.y),
            _ => self.mode(),
        }
    }
    pub fn validity(&self) -> &Validity {
        &self.validity
    }
    pub fn event_counts(&self) -> &EventCounts {
        &self.counts
    }
    /// Integrator work so far.
    pub fn stats(&self) -> &Stats {
        self.integ.stats()
    }
    /// The early-time hand-over time in use (if the run started from rest).
    pub fn handover_time(&self) -> Option<f64> {
        match self.phase {
            Phase::Series { t_handover, .. } => Some(t_handover),
            _ => None,
        }
    }
}
