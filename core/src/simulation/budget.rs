//! The bounds of a run (integrator steps, wall-clock time, a cancel flag) and its errors: what
//! failed, what the state says about it, and what to try instead.

use crate::model::{F, G, ParameterError, State, UC};
use crate::solver::{Method, SolverError};
use std::fmt;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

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
    pub(super) fn exceeded(&self, steps: u64, t: f64) -> Option<SimError> {
        self.exceeded_in_run(steps, steps, t)
    }

    /// The same for a call that is one of many of a run (a piece of a recorded run): the deadline
    /// and the cancel flag are looked at every [`BUDGET_CHECK_EVERY`] integrator steps of the
    /// simulation (`run_steps`, its count so far), not at the start of every call.
    pub(super) fn exceeded_in_run(&self, steps: u64, run_steps: u64, t: f64) -> Option<SimError> {
        if steps >= self.max_steps {
            return Some(SimError::WorkLimit { limit: Limit::Steps(self.max_steps), t });
        }
        if run_steps.is_multiple_of(BUDGET_CHECK_EVERY) {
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
    /// The integrator could not go on, and the state says why in the model's terms.
    Stalled {
        error: SolverError,
        why: String,
    },
}

impl SimError {
    /// The error of a call that had what was left of `budget` as its own: a step limit reached
    /// is the whole run's.
    pub fn of_whole_run(self, budget: &Budget) -> SimError {
        match self {
            SimError::WorkLimit { limit: Limit::Steps(_), t } => {
                SimError::WorkLimit { limit: Limit::Steps(budget.max_steps), t }
            }
            e => e,
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.describe(&super::clock::Clock::DIMENSIONLESS))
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

/// A solver failure with what the state says about it, when it says something (a semi-axis
/// that has collapsed, a pile that has spread beyond measure, a pile that is stopping), and what
/// to do that differs from what failed: `method`, with RODAS4 taking its steps at the failure
/// when `implicit`.
pub(super) fn explain(e: SolverError, y: &State, method: Method, implicit: bool) -> SimError {
    let (u, g, f) = (y[UC], y[G], y[F]);
    let others = || {
        let names: Vec<&str> =
            Method::ALL.iter().filter(|&&m| m != method && m != Method::Rk4).map(|m| m.name()).collect();
        names.join(", ")
    };
    let why = if matches!(e, SolverError::Unstable { .. } | SolverError::Inaccurate { .. }) {
        return SimError::Solver(e);
    } else if let (SolverError::OutOfDomain { t, h }, Method::Rk4) = (e, method) {
        format!(
            "the fixed step h = {h:e} of rk4 takes a semi-axis to 0 or below from t = {t:.6}: take a smaller step \
             (rk4_step), or an adaptive method ({}), which shortens its steps there",
            others()
        )
    } else if g < 1e-6 {
        format!(
            "the down-slope semi-axis g has fallen to {g:.1e}: the pile has contracted to a line across the slope \
             (the friction differs too much from front to rear for its earth pressure to hold it); the similarity \
             solution has no meaning beyond this point: shorten t_end"
        )
    } else if f < 1e-6 {
        format!(
            "the cross-slope semi-axis f has fallen to {f:.1e}: the pile has contracted to a line down the slope; \
             the similarity solution has no meaning beyond this point: shorten t_end"
        )
    } else if g * f > 1e12 {
        format!("the pile has spread to {:.1e} times its area at release: shorten t_end", g * f)
    } else if u > 0.0 && u < 1e-6 {
        format!(
            "the pile is almost at rest (u_c = {u:.1e}), where the friction term C f'/u_c is singular: {}",
            if implicit { "loosen rtol, or raise atol".to_string() } else { "try rodas4".to_string() }
        )
    } else {
        format!("loosen rtol, or try another method ({})", others())
    };
    SimError::Stalled { error: e, why }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_solver_failure_says_what_the_state_shows_and_what_else_to_try() {
        let e = SolverError::StepSizeTooSmall { t: 8.42, h: 1e-17 };
        let at = |g: f64, f: f64, u: f64, m: Method, implicit: bool| {
            explain(e, &State::new(1.0, u, g, -0.1, f, 0.0), m, implicit).to_string()
        };
        let dopri5 = |g, f, u| at(g, f, u, Method::Dopri5, false);
        assert!(dopri5(3e-9, 1.0, 0.5).contains("g has fallen to 3.0e-9: the pile has contracted to a line"));
        assert!(dopri5(1.0, 2e-7, 0.5).contains("f has fallen to 2.0e-7"));
        assert!(dopri5(1e7, 1e6, 0.5).contains("spread to 1.0e13 times its area"));
        assert!(
            dopri5(1.0, 1.0, 1e-8).contains("almost at rest (u_c = 1.0e-8)")
                && dopri5(1.0, 1.0, 1e-8).contains("try rodas4")
        );
        assert!(dopri5(1.0, 1.0, 0.5).starts_with("step size 1e-17 too small at t = 8.42"));
        // What else to try is never what failed.
        assert!(
            dopri5(1.0, 1.0, 0.5).ends_with("try another method (dop853, rodas4, auto)"),
            "{}",
            dopri5(1.0, 1.0, 0.5)
        );
        let rodas4 = at(1.0, 1.0, 0.5, Method::Rodas4, true);
        assert!(rodas4.ends_with("try another method (dopri5, dop853, auto)"), "{rodas4}");
        for (m, implicit) in [(Method::Rodas4, true), (Method::Auto, true), (Method::Dopri5, true)] {
            let near_rest = at(1.0, 1.0, 1e-8, m, implicit);
            assert!(near_rest.contains("almost at rest") && !near_rest.contains("rodas4"), "{m}: {near_rest}");
        }
        // rk4's own refusals already say what to do; its step out of the domain says it too.
        let r = SolverError::Inaccurate { t: 1.0, h: 0.1, err: 3.0, h_fit: Some(0.05) };
        assert_eq!(explain(r, &State::new(0.0, 0.5, 1e-9, 0.0, 1.0, 0.0), Method::Rk4, false), SimError::Solver(r));
        let d = SolverError::OutOfDomain { t: 0.0, h: 0.01 };
        let out = explain(d, &State::new(0.0, 0.5, -0.01, -1.0, 1.0, 0.0), Method::Rk4, false).to_string();
        assert!(
            out.contains("fixed step h = 1e-2 of rk4 takes a semi-axis to 0 or below") && out.contains("smaller step"),
            "{out}"
        );
    }
}
