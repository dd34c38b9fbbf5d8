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

use super::{Core, DenseStep, OdeSystem, SolverError, Stepper, Tolerances, error_weights, sum_sq};
use crate::model::State;

/// RK4's stability interval on the negative real axis is h·|λ| < 2.785.
pub const STABILITY_LIMIT: f64 = 2.785;

/// One RK4 step of some size from the current point, judged.
enum Trial {
    /// Stable and in the domain; `err_sq` the square of its local error estimate over the tolerance.
    Fits {
        y1: State,
        f1: State,
        err_sq: f64,
    },
    NonFinite,
    OutOfDomain,
    Unstable {
        h_lambda: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rk4 {
    /// Its step `h` is the fixed one.
    core: Core,
    y_prev: State,
    f_prev: State,
}

impl Rk4 {
    /// The step of size `h` from the current point: its end, the right-hand side there and its
    /// error estimate, or why it cannot be taken.
    fn trial<S: OdeSystem>(&mut self, sys: &S, h: f64) -> Trial {
        let y = &self.core.at.y;
        let k1 = self.core.f;
        let k2 = sys.rhs(&(y + k1 * (0.5 * h)));
        let k3 = sys.rhs(&(y + k2 * (0.5 * h)));
        let k4 = sys.rhs(&(y + k3 * h));
        let y1 = y + (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
        let f1 = sys.rhs(&y1);
        self.core.stats.rhs_evals += 4;
        if !(y1.iter().all(|v| v.is_finite()) && f1.iter().all(|v| v.is_finite())) {
            return Trial::NonFinite;
        }
        if !sys.admits(&y1) {
            return Trial::OutOfDomain;
        }
        let h_lambda = h * sys.stiffness(y).max(sys.stiffness(&y1));
        if h_lambda > STABILITY_LIMIT {
            return Trial::Unstable { h_lambda };
        }
        let w = error_weights::<S>(y, &y1, &self.core.tol);
        Trial::Fits { y1, f1, err_sq: sum_sq(&((k4 - f1) * (h / 6.0)).component_mul(&w)) * (1.0 / 6.0) }
    }

    /// After the step `h` missed the tolerance by `err_sq`: the largest step that meets it from
    /// here, tried (the fourth-order guess first, then halving, down to h/1e6), or None when none
    /// does — a stiff stretch, where a smaller fixed step is no remedy.
    fn step_that_fits<S: OdeSystem>(&mut self, sys: &S, h: f64, err_sq: f64) -> Option<f64> {
        let mut h_try = 0.9 * h * err_sq.powf(-0.125);
        while h_try >= h * 1e-6 {
            if let Trial::Fits { err_sq, .. } = self.trial(sys, h_try)
                && err_sq <= 1.0
            {
                return Some(h_try);
            }
            h_try *= 0.5;
        }
        None
    }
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
        let t = self.core.at.t;
        let (y1, f1, err_sq) = match self.trial(sys, h) {
            Trial::Fits { y1, f1, err_sq } => (y1, f1, err_sq),
            Trial::NonFinite => return Err(SolverError::NonFinite { t }),
            // The fixed step cannot be shortened: it refuses.
            Trial::OutOfDomain => return Err(SolverError::OutOfDomain { t, h }),
            Trial::Unstable { h_lambda } => {
                return Err(SolverError::Unstable { t, h, h_lambda, limit: STABILITY_LIMIT });
            }
        };
        if err_sq > 1.0 {
            return Err(SolverError::Inaccurate {
                t,
                h,
                err: err_sq.sqrt(),
                h_fit: self.step_that_fits(sys, h, err_sq),
            });
        }
        self.y_prev = self.core.at.y;
        self.f_prev = self.core.f;
        self.core.accept(h, clipped, t_limit, y1, f1, self.core.h);
        Ok(())
    }

    fn dense(&self, t: f64) -> State {
        hermite(self.core.at.t_prev, &self.y_prev, &self.f_prev, self.core.at.t, &self.core.at.y, &self.core.f, t)
    }

    fn dense_step(&self) -> DenseStep {
        let at = &self.core.at;
        DenseStep::Hermite { t_prev: at.t_prev, t: at.t, y0: self.y_prev, f0: self.f_prev, y1: at.y, f1: self.core.f }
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Jacobian;
    use crate::solver::Tolerances;

    /// y' = −λ y in every component, its stiffness hidden from the stability check (so that the
    /// error estimate alone judges the step).
    struct Decay(f64);

    impl OdeSystem for Decay {
        fn rhs(&self, y: &State) -> State {
            y * -self.0
        }
        fn jacobian(&self, _y: &State) -> Jacobian {
            Jacobian::identity() * -self.0
        }
        fn stiffness(&self, _y: &State) -> f64 {
            0.0
        }
    }

    fn refusal(lambda: f64, h: f64) -> (SolverError, Rk4) {
        let tol = Tolerances { rtol: 1e-6, atol: 1e-8, h_fixed: h, ..Tolerances::default() };
        let mut s = Rk4::new(tol);
        s.reset(&Decay(lambda), 0.0, State::repeat(1.0));
        (s.step(&Decay(lambda), 10.0).unwrap_err(), s)
    }

    #[test]
    fn the_step_rk4_advises_meets_the_tolerance_where_it_refused() {
        let (e, _) = refusal(10.0, 0.1);
        let Some(h_fit) = (match e {
            SolverError::Inaccurate { h_fit, .. } => h_fit,
            e => panic!("{e}"),
        }) else {
            panic!("no step advised")
        };
        assert!(h_fit < 0.1);
        let tol = Tolerances { rtol: 1e-6, atol: 1e-8, h_fixed: h_fit, ..Tolerances::default() };
        let mut s = Rk4::new(tol);
        s.reset(&Decay(10.0), 0.0, State::repeat(1.0));
        s.step(&Decay(10.0), 10.0).unwrap();
        assert!(e.to_string().contains("meets it there (tried"), "{e}");
    }

    #[test]
    fn where_no_smaller_step_meets_the_tolerance_rk4_says_so_instead_of_advising_one() {
        // λ h = 1 even at a millionth of the step: every step down to it misses.
        let (e, s) = refusal(1e8, 0.01);
        assert!(matches!(e, SolverError::Inaccurate { h_fit: None, .. }), "{e:?}");
        assert!(e.to_string().contains("no smaller step meets it there either"), "{e}");
        assert_eq!(s.t(), 0.0, "no step was taken");
    }
}
