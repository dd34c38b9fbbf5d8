//! Classical Runge–Kutta 4 with a fixed step: the baseline everyone knows. Dense output by cubic
//! Hermite interpolation between the step's ends (the right-hand side at the new point is
//! reused as the first stage of the next step).
//!
//! A fixed step either meets the tolerances or the method refuses: every step's local error is
//! checked against rtol/atol with the embedded third-order solution of the same stages and the
//! right-hand side at the new point, y3 = y + h (k1/6 + k2/3 + k3/3 + f1/6), whose difference
//! from RK4's, h (k4 − f1)/6, bounds RK4's own local error (one order lower, so from above); and
//! a step outside the stability region (h·ρ above 2.785, ρ the system's largest rate) is refused
//! as unstable. Neither costs a right-hand side evaluation.

use super::{Core, OdeSystem, SolverError, Stepper, Tolerances, error_weights, sum_sq};
use crate::model::State;

/// RK4's stability interval on the negative real axis is h·|λ| < 2.785.
pub const STABILITY_LIMIT: f64 = 2.785;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rk4 {
    /// Its step `h` is the fixed one.
    core: Core,
    y_prev: State,
    f_prev: State,
}

impl Stepper for Rk4 {
    const ORDER: u32 = 4;

    fn new(tol: Tolerances) -> Self {
        let z = State::zeros();
        let mut core = Core::new(tol);
        core.h = tol.h_fixed.min(tol.h_max);
        Rk4 { core, y_prev: z, f_prev: z }
    }

    core_access!();

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.core.start(sys, t, y);
        self.y_prev = y;
        self.f_prev = self.core.f;
    }

    /// The step is fixed: no guess.
    fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.start(sys, t, y);
    }

    /// The step is fixed: a restart is a reset.
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, _h: f64) {
        self.start(sys, t, y);
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        let (h, clipped) = self.core.attempt(t_limit)?;
        let y = &self.core.at.y;
        let k1 = self.core.f;
        let k2 = sys.rhs(&(y + k1 * (0.5 * h)));
        let k3 = sys.rhs(&(y + k2 * (0.5 * h)));
        let k4 = sys.rhs(&(y + k3 * h));
        let y1 = y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let f1 = sys.rhs(&y1);
        self.core.stats.rhs_evals += 4;
        if !(y1.iter().all(|v| v.is_finite()) && f1.iter().all(|v| v.is_finite())) {
            return Err(SolverError::NonFinite { t: self.core.at.t });
        }
        if !sys.admits(&y1) {
            // The fixed step cannot be shortened: it refuses.
            return Err(SolverError::OutOfDomain { t: self.core.at.t, h });
        }
        let h_lambda = h * sys.stiffness(y).max(sys.stiffness(&y1));
        if h_lambda > STABILITY_LIMIT {
            return Err(SolverError::Unstable { t: self.core.at.t, h, h_lambda, limit: STABILITY_LIMIT });
        }
        let w = error_weights::<S>(y, &y1, &self.core.tol);
        let err_sq = sum_sq(&((k4 - f1) * (h / 6.0)).component_mul(&w)) * (1.0 / 6.0);
        if err_sq > 1.0 {
            let err = err_sq.sqrt();
            return Err(SolverError::Inaccurate { t: self.core.at.t, h, err, h_fit: 0.9 * h * err.powf(-0.25) });
        }
        self.y_prev = self.core.at.y;
        self.f_prev = self.core.f;
        self.core.accept(h, clipped, t_limit, y1, f1, self.core.h);
        Ok(())
    }

    fn dense(&self, t: f64) -> State {
        hermite(self.core.at.t_prev, &self.y_prev, &self.f_prev, self.core.at.t, &self.core.at.y, &self.core.f, t)
    }
}

/// Cubic Hermite interpolation on [t0, t1] from values and derivatives at both ends.
pub fn hermite(t0: f64, y0: &State, f0: &State, t1: f64, y1: &State, f1: &State, t: f64) -> State {
    let h = t1 - t0;
    if h == 0.0 {
        return *y1;
    }
    let s = (t - t0) / h;
    let s2 = s * s;
    let s3 = s2 * s;
    let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
    let h10 = s3 - 2.0 * s2 + s;
    let h01 = -2.0 * s3 + 3.0 * s2;
    let h11 = s3 - s2;
    y0 * h00 + f0 * (h10 * h) + y1 * h01 + f1 * (h11 * h)
}
