//! Integrators: one method per file, all with the same interface ([`Stepper`]), plain `Copy`
//! state, no allocation. The error norm and step limits live here, the step-size controllers
//! in [`control`], event location in [`events`], all apart from the right-hand side.

/// The `core` and `core_mut` of a stepper that holds its [`Core`] in a field `core`.
macro_rules! core_access {
    () => {
        fn core(&self) -> &Core {
            &self.core
        }
        fn core_mut(&mut self) -> &mut Core {
            &mut self.core
        }
    };
}

pub mod auto;
pub mod control;
pub mod dop853;
pub mod dopri5;
pub mod events;
pub mod rk4;
pub mod rodas4;

use crate::model::{Jacobian, State};
pub use control::{PiController, PredictiveController};
use serde::{Deserialize, Serialize};
use std::fmt;

/// What an integrator integrates: an autonomous system with an analytic Jacobian.
pub trait OdeSystem {
    fn rhs(&self, y: &State) -> State;
    fn jacobian(&self, y: &State) -> Jacobian;
    /// An estimate of the largest |λ| of the Jacobian at `y`: the rate that bounds the stable
    /// step of an explicit method. By default ‖J‖∞, the largest absolute row sum (an upper bound
    /// of the spectral radius); a system that knows its structure gives a sharper one.
    fn stiffness(&self, y: &State) -> f64 {
        let j = self.jacobian(y);
        (0..6).map(|i| (0..6).map(|k| j[(i, k)].abs()).sum::<f64>()).fold(0.0, f64::max)
    }
    /// The components that are positive by definition (the model's semi-axes), and the invariant
    /// every method holds for them: a step that ends with one of them at or below 0 is never
    /// accepted; it is retried shorter, like a step with a non-finite value, and when that falls
    /// below the time resolution the method fails with [`SolverError::OutOfDomain`]. Their error
    /// is measured relative to their size alone, without the absolute floor `atol`: such a
    /// quantity acts through ratios (1/g² in the model), so a small one needs its relative
    /// accuracy kept. None by default.
    const POSITIVE: [bool; 6] = [false; 6];
    /// Whether `y` lies in the system's domain: every [`OdeSystem::POSITIVE`] component > 0.
    #[inline]
    fn admits(&self, y: &State) -> bool {
        (0..6).all(|i| !Self::POSITIVE[i] || y[i] > 0.0)
    }
}

/// The integration methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Classical Runge–Kutta 4 with a fixed step.
    Rk4,
    /// Dormand–Prince 5(4), PI step control, 4th-order dense output (the default).
    Dopri5,
    /// Dormand–Prince 8(5,3) with 7th-order dense output, for tight tolerances.
    Dop853,
    /// RODAS4, an L-stable Rosenbrock method of order 4 with analytic Jacobian.
    Rodas4,
    /// DOPRI5 or DOP853 by the tolerance, switching to RODAS4 where the problem is stiff.
    Auto,
}

impl Method {
    pub const ALL: [Method; 5] = [Method::Rk4, Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto];

    pub fn name(self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri5 => "dopri5",
            Method::Dop853 => "dop853",
            Method::Rodas4 => "rodas4",
            Method::Auto => "auto",
        }
    }

    pub fn from_name(s: &str) -> Option<Method> {
        Method::ALL.into_iter().find(|m| m.name() == s)
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Tolerances and step limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    /// Relative tolerance (adaptive methods).
    pub rtol: f64,
    /// Absolute tolerance (adaptive methods).
    pub atol: f64,
    /// The step of the fixed-step method (rk4), dimensionless time.
    pub h_fixed: f64,
    /// Largest step any method may take, dimensionless time.
    pub h_max: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances { rtol: 1e-8, atol: 1e-10, h_fixed: 1e-2, h_max: f64::INFINITY }
    }
}

/// Work counters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub struct Stats {
    pub steps: u64,
    pub rejected: u64,
    pub rhs_evals: u64,
    pub jac_evals: u64,
    pub lu_decompositions: u64,
    /// Switches between the explicit and the implicit method (auto only).
    pub method_switches: u64,
}

impl Stats {
    pub fn add(&mut self, o: &Stats) {
        self.steps += o.steps;
        self.rejected += o.rejected;
        self.rhs_evals += o.rhs_evals;
        self.jac_evals += o.jac_evals;
        self.lu_decompositions += o.lu_decompositions;
        self.method_switches += o.method_switches;
    }
}

/// Why an integrator could not go on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SolverError {
    /// The step size fell below the resolution of the time axis.
    StepSizeTooSmall { t: f64, h: f64 },
    /// The right-hand side or the solution became NaN or infinite.
    NonFinite { t: f64 },
    /// Every step from `t`, down to `h`, ends outside the system's domain
    /// ([`OdeSystem::admits`]): the solution reaches the domain's edge there.
    OutOfDomain { t: f64, h: f64 },
    /// The Rosenbrock matrix I − γhJ was singular.
    SingularMatrix { t: f64 },
    /// A fixed-step explicit method left its stability region (h·|λ| above its limit).
    Unstable { t: f64, h: f64, h_lambda: f64, limit: f64 },
    /// A fixed step's local error estimate is `err` times the tolerance; `h_fit`, tried from the
    /// same point, meets it there (None: no smaller step does).
    Inaccurate { t: f64, h: f64, err: f64, h_fit: Option<f64> },
}

impl fmt::Display for SolverError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolverError::StepSizeTooSmall { t, h } => write!(f, "step size {h:e} too small at t = {t}"),
            SolverError::NonFinite { t } => write!(f, "the solution became NaN or infinite at t = {t}"),
            SolverError::OutOfDomain { t, h } => write!(
                f,
                "every step from t = {t}, down to {h:e}, ends with a semi-axis at or below 0, which no state of the \
                 model has"
            ),
            SolverError::SingularMatrix { t } => write!(f, "singular iteration matrix at t = {t}"),
            SolverError::Unstable { t, h, h_lambda, limit } => {
                let h_stable = h * limit / h_lambda;
                write!(
                    f,
                    "the fixed step h = {h:e} of rk4 is unstable at t = {t:.6}: h·|λ| ≈ {h_lambda:.3e} exceeds its \
                     stability limit {limit}: the problem is stiff here. "
                )?;
                if h_stable < 1e-6 {
                    write!(f, "No practical fixed step is stable (it would take h < {h_stable:.1e}; ")?;
                } else {
                    write!(f, "A step below {h_stable:.1e} would be stable here (")?;
                }
                write!(
                    f,
                    "the stiffness grows without bound as a pile comes to a stop, which no fixed step passes): use \
                     auto, dopri5, dop853 or rodas4, which hand stiff stretches to RODAS4"
                )
            }
            SolverError::Inaccurate { t, h, err, h_fit } => {
                write!(
                    f,
                    "the fixed step h = {h:e} of rk4 misses the tolerance at t = {t:.6}: its local error estimate is \
                     {err:.3} times rtol/atol; "
                )?;
                match h_fit {
                    Some(h_fit) => write!(
                        f,
                        "a step of {h_fit:.1e} meets it there (tried; later stretches may need smaller still): set \
                         rk4_step to it or less, loosen rtol, or use an adaptive method (auto, dopri5, dop853, rodas4)"
                    ),
                    None => write!(
                        f,
                        "no smaller step meets it there either (tried down to {:.1e}: the problem is stiff here, as \
                         where a pile comes to a stop): loosen rtol, or use an adaptive method (auto, dopri5, dop853, \
                         rodas4), which hand stiff stretches to RODAS4",
                        h * 1e-6
                    ),
                }
            }
        }
    }
}

impl std::error::Error for SolverError {}

/// The common interface of every integrator.
///
/// A stepper holds its own time, state, step-size history and the dense output of its last
/// accepted step `[t_prev, t]`. `reset` starts it afresh (after a discontinuity of the
/// right-hand side); `step` takes exactly one accepted step that ends at or before `t_limit`,
/// landing exactly on `t_limit` when it reaches it.
pub trait Stepper: Copy {
    /// The order Hairer's initial step guess assumes.
    const ORDER: u32;
    fn new(tol: Tolerances) -> Self;
    /// What the stepper keeps in common with every other.
    fn core(&self) -> &Core;
    fn core_mut(&mut self) -> &mut Core;
    /// At `(t, y)` with no step taken: the common part started, then the method's own (its
    /// stages, its controller's memory).
    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State);
    /// Starts afresh at `(t, y)` with Hairer's initial step guess.
    fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.start(sys, t, y);
        let c = self.core_mut();
        let (f, tol) = (c.f, c.tol);
        c.h = initial_step(sys, &y, &f, Self::ORDER, &tol, &mut c.stats);
    }
    /// Continues from `(t, y)` after a discontinuity of the right-hand side (a located switch, a
    /// changed input) with `h` as the first step: the step size the run had before it, instead
    /// of a fresh guess. The solution is as smooth after the switch as before, so its step size
    /// carries over (as in OrdinaryDiffEq.jl after a callback); a guess too large costs one
    /// rejected step.
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, h: f64) {
        self.start(sys, t, y);
        let c = self.core_mut();
        c.h = h.min(c.tol.h_max);
    }
    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError>;
    /// The ends of the last accepted step.
    fn ends(&self) -> &Ends {
        &self.core().at
    }
    fn t(&self) -> f64 {
        self.ends().t
    }
    fn t_prev(&self) -> f64 {
        self.ends().t_prev
    }
    fn y(&self) -> &State {
        &self.ends().y
    }
    /// Makes the full-order dense output of the last step available (a method may compute extra
    /// stages for it only when asked; event location calls this before [`Stepper::dense`]).
    fn prepare_dense<S: OdeSystem>(&mut self, _sys: &S) {}
    /// The dense output at `t` in `[t_prev, t]`.
    fn dense(&self, t: f64) -> State;
    /// The dense output of the last accepted step as a value of its own (after
    /// [`Stepper::prepare_dense`]): what [`Stepper::dense`] gives, without the integrator.
    fn dense_step(&self) -> DenseStep;
    fn stats(&self) -> Stats {
        self.core().stats
    }
    /// The step size the stepper would try next.
    fn h_next(&self) -> f64 {
        self.core().h
    }
    /// The right-hand side at the end of the last accepted step (every method keeps it for its
    /// next step).
    fn f(&self) -> &State {
        &self.core().f
    }
    /// Whether the stepper integrates with exactly these tolerances (a check of restored state).
    fn uses(&self, tol: &Tolerances) -> bool {
        self.core().tol == *tol
    }
}

/// What every stepper keeps: its tolerances, the ends of its last accepted step, the right-hand
/// side at the end (the first stage of the next step), the step it would try next, its work.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Core {
    pub tol: Tolerances,
    pub at: Ends,
    pub f: State,
    pub h: f64,
    pub stats: Stats,
}

impl Core {
    pub fn new(tol: Tolerances) -> Self {
        Core { tol, at: Ends::at(0.0, State::zeros()), f: State::zeros(), h: 0.0, stats: Stats::default() }
    }

    /// At `(t, y)` with no step taken: the right-hand side there evaluated.
    pub fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.at = Ends::at(t, y);
        self.f = sys.rhs(&y);
        self.stats.rhs_evals += 1;
    }

    /// The next attempt from the end of the last step towards `t_limit`: the step and whether it
    /// was clipped to land there, or the error that it has fallen below the time resolution.
    pub fn attempt(&self, t_limit: f64) -> Result<(f64, bool), SolverError> {
        let (h, clipped) = clip_step(self.at.t, self.h, t_limit);
        if h >= h_min(self.at.t) { Ok((h, clipped)) } else { Err(SolverError::StepSizeTooSmall { t: self.at.t, h }) }
    }

    /// After an attempt of size `h` to `y1` that cannot be accepted whatever its error (a value
    /// not finite, or `y1` outside the domain): the next attempt a quarter as long, or the error
    /// once that falls below the time resolution.
    pub fn retry_shorter<S: OdeSystem>(&mut self, sys: &S, h: f64, y1: &State) -> Result<(), SolverError> {
        self.stats.rejected += 1;
        self.h = h * 0.25;
        if self.h >= h_min(self.at.t) {
            Ok(())
        } else if y1.iter().all(|v| v.is_finite()) && !sys.admits(y1) {
            Err(SolverError::OutOfDomain { t: self.at.t, h: self.h })
        } else {
            Err(SolverError::NonFinite { t: self.at.t })
        }
    }

    /// Records an accepted step of size `h` (clipped to land on `t_limit` or not) to `y1`, with
    /// `f1` the right-hand side there; the next attempt is `h_new`, within `h_max`, and after a
    /// clipped step no shorter than the step proposed before it.
    pub fn accept(&mut self, h: f64, clipped: bool, t_limit: f64, y1: State, f1: State, h_new: f64) {
        self.at.advance(h, clipped, t_limit, y1);
        self.f = f1;
        self.h = next_step(h_new, self.h.min(self.tol.h_max), clipped);
        self.stats.steps += 1;
    }
}

/// The last accepted step `[t_prev, t]` of a stepper and the state at its end.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ends {
    pub t_prev: f64,
    pub t: f64,
    pub y: State,
}

impl Ends {
    /// At `(t, y)` with no step taken.
    pub fn at(t: f64, y: State) -> Self {
        Ends { t_prev: t, t, y }
    }

    /// Records an accepted step of size `h` to `y1`, ending exactly on `t_limit` when the step
    /// was clipped to it.
    pub fn advance(&mut self, h: f64, clipped: bool, t_limit: f64, y1: State) {
        self.t_prev = self.t;
        self.t = if clipped { t_limit } else { self.t + h };
        self.y = y1;
    }

    /// Where `t` lies in the last step, as a fraction of it (0 at its start, 1 at its end); None
    /// when no step has been taken (the state is `y` at every time then).
    pub fn fraction(&self, t: f64) -> Option<f64> {
        fraction(self.t_prev, self.t, t)
    }
}

/// Where `t` lies in the step `[t_prev, t1]`, as a fraction of it; None for a step of no length.
#[inline]
fn fraction(t_prev: f64, t1: f64, t: f64) -> Option<f64> {
    let h = t1 - t_prev;
    (h != 0.0).then(|| (t - t_prev) / h)
}

/// The dense output of one accepted step `[t_prev, t]`, alone: the coefficients of its
/// interpolant and its end value, without the rest of the integrator (stages, step-size control,
/// Jacobian). A trajectory keeps one per step. Each variant is evaluated by the same function of
/// the same coefficients as its stepper's [`Stepper::dense`], so the two agree bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DenseStep {
    /// DOPRI5's CONTD5 coefficients `r` and the end value.
    Contd5 { t_prev: f64, t: f64, y1: State, r: [State; 5] },
    /// DOP853's CONTD8 coefficients with the end value `y1` in place of `r[1] = y1 − r[0]`
    /// (recomputed from them, to the same bits, when evaluated).
    Contd8 { t_prev: f64, t: f64, r: [State; 8] },
    /// RODAS4's third-order interpolant `c` (`c[1]` is the end value).
    Rodas4 { t_prev: f64, t: f64, c: [State; 4] },
    /// The cubic Hermite interpolant of RK4 from both ends' values and rates.
    Hermite { t_prev: f64, t: f64, y0: State, f0: State, y1: State, f1: State },
}

impl DenseStep {
    /// The step's end time.
    pub fn t(&self) -> f64 {
        match *self {
            DenseStep::Contd5 { t, .. }
            | DenseStep::Contd8 { t, .. }
            | DenseStep::Rodas4 { t, .. }
            | DenseStep::Hermite { t, .. } => t,
        }
    }

    /// The state at the step's end.
    pub fn y(&self) -> &State {
        match self {
            DenseStep::Contd5 { y1, .. } | DenseStep::Hermite { y1, .. } => y1,
            DenseStep::Contd8 { r, .. } => &r[1],
            DenseStep::Rodas4 { c, .. } => &c[1],
        }
    }

    /// The dense output at `t` in the step, as the stepper's [`Stepper::dense`] gives it.
    pub fn dense(&self, t: f64) -> State {
        match self {
            DenseStep::Contd5 { t_prev, t: t1, y1, r } => {
                fraction(*t_prev, *t1, t).map_or(*y1, |s| dopri5::contd5(r, s))
            }
            DenseStep::Contd8 { t_prev, t: t1, r } => {
                fraction(*t_prev, *t1, t).map_or(r[1], |s| dop853::contd8_split(&(r[1] - r[0]), r, s))
            }
            DenseStep::Rodas4 { t_prev, t: t1, c } => fraction(*t_prev, *t1, t).map_or(c[1], |s| rodas4::cont(c, s)),
            DenseStep::Hermite { t_prev, t: t1, y0, f0, y1, f1 } => rk4::hermite(*t_prev, y0, f0, *t1, y1, f1, t),
        }
    }
}

/// The step to propose after an accepted one: a step shortened to land on `t_limit` says
/// nothing against the step `h_before` proposed before it.
#[inline]
fn next_step(h_new: f64, h_before: f64, clipped: bool) -> f64 {
    if clipped { h_new.max(h_before) } else { h_new }
}

/// The error scale of component `i` of size `v`: atol + rtol |v|, without atol for a component
/// that is positive by definition ([`OdeSystem::POSITIVE`]).
#[inline]
fn scale<S: OdeSystem>(i: usize, v: f64, tol: &Tolerances) -> f64 {
    if S::POSITIVE[i] { tol.rtol * v.abs() } else { tol.atol + tol.rtol * v.abs() }
}

/// The weights w_i = 1/(atol + rtol max(|y0_i|, |y1_i|)) of Hairer's RMS error norm
/// err = sqrt(Σ (e_i w_i)² / 6) (the methods take err² = [`sum_sq`](e·w)/6 and no root), with no
/// atol for the positive components. They need only the ends of a step, which are known before
/// its error estimate, so a method can form them (and their divisions) off the path from its
/// last stage to the next step size.
#[inline]
pub fn error_weights<S: OdeSystem>(y0: &State, y1: &State, tol: &Tolerances) -> State {
    State::from_fn(|i, _| 1.0 / scale::<S>(i, y0[i].abs().max(y1[i].abs()), tol))
}

/// Σ v_i², summed in pairs (a shorter chain of dependent additions than one running sum).
#[inline]
pub fn sum_sq(v: &State) -> f64 {
    let r = |i: usize| v[i] * v[i];
    (r(0) + r(1)) + (r(2) + r(3)) + (r(4) + r(5))
}

/// Hairer's initial step-size guess (HINIT) for a method of order `order`.
pub fn initial_step<S: OdeSystem>(
    sys: &S,
    y: &State,
    f0: &State,
    order: u32,
    tol: &Tolerances,
    stats: &mut Stats,
) -> f64 {
    let sk = State::from_fn(|i, _| scale::<S>(i, y[i], tol));
    let dnf = (f0.component_div(&sk)).norm_squared() / 6.0;
    let dny = (y.component_div(&sk)).norm_squared() / 6.0;
    let mut h = if dnf <= 1e-10 || dny <= 1e-10 { 1e-6 } else { (dny / dnf).sqrt() * 0.01 };
    h = h.min(tol.h_max);
    let y1 = y + f0 * h;
    let f1 = sys.rhs(&y1);
    stats.rhs_evals += 1;
    let der2 = ((f1 - f0).component_div(&sk)).norm() / 6f64.sqrt() / h;
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 { (h * 1e-3).max(1e-6) } else { (0.01 / der12).powf(1.0 / (order as f64 + 1.0)) };
    let h = (100.0 * h).min(h1).min(tol.h_max);
    if h.is_finite() && h > 0.0 { h } else { 1e-6 }
}

/// The proposed step from `t` towards `t_limit`: `h` clipped to land on `t_limit` (and stretched
/// to land on it when it is within 1 % beyond). Returns (step, whether it was clipped).
#[inline]
pub fn clip_step(t: f64, h: f64, t_limit: f64) -> (f64, bool) {
    let rest = t_limit - t;
    if h >= rest * 0.99 { (rest, true) } else { (h, false) }
}

/// Smallest admissible step at time `t`.
#[inline]
pub fn h_min(t: f64) -> f64 {
    16.0 * f64::EPSILON * t.abs().max(1.0)
}

/// Any of the integrators, dispatched by match (all plain `Copy` data).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Integrator {
    Rk4(rk4::Rk4),
    Dopri5(auto::Switching<dopri5::Dopri5>),
    Dop853(auto::Switching<dop853::Dop853>),
    Rodas4(rodas4::Rodas4),
}

macro_rules! dispatch {
    ($self:expr, $s:ident => $e:expr) => {
        match $self {
            Integrator::Rk4($s) => $e,
            Integrator::Dopri5($s) => $e,
            Integrator::Dop853($s) => $e,
            Integrator::Rodas4($s) => $e,
        }
    };
}

impl Integrator {
    /// The stepper of `method`: the explicit methods inside the stiffness switch, `auto` as the
    /// explicit method its tolerance and `problem` call for ([`auto::takes_dop853`]; the other
    /// methods do not look at it).
    pub fn new(method: Method, tol: Tolerances, problem: auto::Problem) -> Self {
        let dop853 = || Integrator::Dop853(auto::Switching::new(tol));
        let dopri5 = || Integrator::Dopri5(auto::Switching::new(tol));
        match method {
            Method::Rk4 => Integrator::Rk4(rk4::Rk4::new(tol)),
            Method::Dopri5 => dopri5(),
            Method::Dop853 => dop853(),
            Method::Rodas4 => Integrator::Rodas4(rodas4::Rodas4::new(tol)),
            Method::Auto if auto::takes_dop853(tol.rtol, problem) => dop853(),
            Method::Auto => dopri5(),
        }
    }
    /// For `auto` (`method`), the explicit method `problem` calls for now: a different one
    /// replaces the stepper, with its work so far (the caller restarts it).
    pub fn suit(&mut self, method: Method, problem: auto::Problem) {
        let tol = self.core().tol;
        if method != Method::Auto || auto::takes_dop853(tol.rtol, problem) == matches!(self, Integrator::Dop853(_)) {
            return;
        }
        let stats = self.stats();
        *self = Integrator::new(method, tol, problem);
        self.core_mut().stats = stats;
    }
    fn core(&self) -> &Core {
        dispatch!(self, s => s.core())
    }
    fn core_mut(&mut self) -> &mut Core {
        dispatch!(self, s => s.core_mut())
    }
    pub fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        dispatch!(self, s => s.reset(sys, t, y))
    }
    pub fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, h: f64) {
        dispatch!(self, s => s.restart(sys, t, y, h))
    }
    pub fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        dispatch!(self, s => s.step(sys, t_limit))
    }
    pub fn t(&self) -> f64 {
        dispatch!(self, s => s.t())
    }
    pub fn t_prev(&self) -> f64 {
        dispatch!(self, s => s.t_prev())
    }
    pub fn y(&self) -> &State {
        dispatch!(self, s => s.y())
    }
    pub fn prepare_dense<S: OdeSystem>(&mut self, sys: &S) {
        dispatch!(self, s => s.prepare_dense(sys))
    }
    pub fn dense(&self, t: f64) -> State {
        dispatch!(self, s => s.dense(t))
    }
    pub fn dense_step(&self) -> DenseStep {
        dispatch!(self, s => s.dense_step())
    }
    pub fn stats(&self) -> Stats {
        dispatch!(self, s => s.stats())
    }
    pub fn h_next(&self) -> f64 {
        dispatch!(self, s => s.h_next())
    }
    pub fn f(&self) -> &State {
        dispatch!(self, s => s.f())
    }
    /// The time, state and right-hand side at the end of the last step, found once.
    pub fn end(&self) -> (f64, State, State) {
        let core = self.core();
        (core.at.t, core.at.y, core.f)
    }
    pub fn uses(&self, tol: &Tolerances) -> bool {
        dispatch!(self, s => s.uses(tol))
    }
    /// Whether RODAS4 takes the steps now (rodas4, or an explicit method in a stiff stretch).
    pub fn implicit(&self) -> bool {
        match self {
            Integrator::Rk4(_) => false,
            Integrator::Dopri5(s) => s.active() == auto::Active::Implicit,
            Integrator::Dop853(s) => s.active() == auto::Active::Implicit,
            Integrator::Rodas4(_) => true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Jacobian;

    /// y2' = −1 with y2 positive by definition: it reaches its domain's edge at t = 1 and would
    /// go on below 0; the other components move freely (y0 = cos t, y1 = sin t).
    struct Edge;

    impl OdeSystem for Edge {
        const POSITIVE: [bool; 6] = [false, false, true, false, false, false];
        fn rhs(&self, y: &State) -> State {
            State::new(-y[1], y[0], -1.0, 0.0, 0.0, 0.0)
        }
        fn jacobian(&self, _y: &State) -> Jacobian {
            let mut j = Jacobian::zeros();
            j[(0, 1)] = -1.0;
            j[(1, 0)] = 1.0;
            j
        }
    }

    #[test]
    fn no_method_accepts_a_step_out_of_the_domain_and_each_says_where_its_edge_is() {
        for method in Method::ALL {
            // (rk4's fixed step of 0.3 holds a loose tolerance only.)
            let rtol = if method == Method::Rk4 { 1e-1 } else { 1e-6 };
            let tol = Tolerances { rtol, atol: rtol * 1e-2, h_fixed: 0.3, ..Tolerances::default() };
            let mut s = Integrator::new(method, tol, auto::Problem::default());
            s.reset(&Edge, 0.0, State::new(1.0, 0.0, 1.0, 0.0, 0.0, 0.0));
            let err = loop {
                match s.step(&Edge, 10.0) {
                    Ok(()) => assert!(s.y()[2] > 0.0, "{method}: accepted y2 = {} at t = {}", s.y()[2], s.t()),
                    Err(e) => break e,
                }
            };
            // Adaptive methods shorten their steps up to the edge (t = 1, to the time
            // resolution); the fixed step stops at the first that would leave the domain.
            match (method, err) {
                (Method::Rk4, SolverError::OutOfDomain { t, h }) => {
                    assert!((t - 0.9).abs() < 1e-12 && h == 0.3, "{t} {h}")
                }
                (_, SolverError::OutOfDomain { t, .. }) => assert!((t - 1.0).abs() < 1e-9, "{method}: {t}"),
                (_, e) => panic!("{method}: {e}"),
            }
        }
    }

    #[test]
    fn a_positive_component_is_measured_relative_to_its_size_alone() {
        let tol = Tolerances { rtol: 1e-6, atol: 1e-3, ..Tolerances::default() };
        let (y0, y1) = (State::new(1e-4, 0.0, 1e-4, 0.0, 0.0, 0.0), State::new(1e-4, 0.0, 2e-4, 0.0, 0.0, 0.0));
        let w = error_weights::<Edge>(&y0, &y1, &tol);
        assert_eq!(w[0], 1.0 / (1e-3 + 1e-6 * 1e-4), "atol and rtol for a free component");
        assert_eq!(w[2], 1.0 / (1e-6 * 2e-4), "rtol alone for a positive one");
    }
}
