//! Dormand–Prince 5(4) (Hairer's DOPRI5): FSAL, PI step-size control, 4th-order dense output.

use super::{Core, DenseStep, OdeSystem, PiController, SolverError, Stepper, Tolerances, error_weights, sum_sq};
use crate::model::State;

const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dopri5 {
    core: Core,
    ctrl: PiController,
    /// The last accepted step's start value and stages k1, k3, k4, k5, k6, k7, from which the
    /// dense output is formed when asked for (event location and output between steps).
    y_prev: State,
    k: [State; 6],
    /// Hairer's CONTD5 coefficients of the last step, valid when `dense_ready`.
    rcont: [State; 5],
    dense_ready: bool,
}

impl Dopri5 {
    /// Hairer's CONTD5 coefficients of the last step.
    fn contd5(&self) -> [State; 5] {
        let h = self.core.at.t - self.core.at.t_prev;
        let [k1, k3, k4, k5, k6, k7] = &self.k;
        let ydiff = self.core.at.y - self.y_prev;
        let bspl = k1 * h - ydiff;
        [
            self.y_prev,
            ydiff,
            bspl,
            ydiff - k7 * h - bspl,
            (k1 * D1 + k3 * D3 + k4 * D4 + k5 * D5 + k6 * D6 + k7 * D7) * h,
        ]
    }
}

impl Stepper for Dopri5 {
    const ORDER: u32 = 5;

    fn new(tol: Tolerances) -> Self {
        let z = State::zeros();
        Dopri5 {
            core: Core::new(tol),
            ctrl: PiController::new(4),
            y_prev: z,
            k: [z; 6],
            rcont: [z; 5],
            dense_ready: false,
        }
    }

    core_access!();

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.core.start(sys, t, y);
        self.ctrl.reset();
        self.y_prev = y;
        self.k = [State::zeros(); 6];
        self.dense_ready = false;
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        loop {
            let (h, clipped) = self.core.attempt(t_limit)?;
            // Each stage's argument is a sum of the known stages, formed while the previous
            // right-hand side is evaluated, plus the newest stage last: one multiply and one add
            // on the chain from one evaluation to the next.
            let y = &self.core.at.y;
            let k1 = self.core.f;
            let k2 = sys.rhs(&(y + k1 * (h * A21)));
            let b3 = y + k1 * (h * A31);
            let k3 = sys.rhs(&(b3 + k2 * (h * A32)));
            let b4 = y + k1 * (h * A41) + k2 * (h * A42);
            let k4 = sys.rhs(&(b4 + k3 * (h * A43)));
            let b5 = y + k1 * (h * A51) + k2 * (h * A52) + k3 * (h * A53);
            let k5 = sys.rhs(&(b5 + k4 * (h * A54)));
            let b6 = y + k1 * (h * A61) + k2 * (h * A62) + k3 * (h * A63) + k4 * (h * A64);
            let y6 = b6 + k5 * (h * A65);
            let k6 = sys.rhs(&y6);
            let b7 = y + k1 * (h * A71) + k3 * (h * A73) + k4 * (h * A74) + k5 * (h * A75);
            let y1 = b7 + k6 * (h * A76);
            let k7 = sys.rhs(&y1);
            self.core.stats.rhs_evals += 6;
            // The weighted error (e6 + k7 hE7)·w with everything but k7 formed first.
            let w = error_weights::<S>(y, &y1, &self.core.tol);
            let e6w = (k1 * (h * E1) + k3 * (h * E3) + k4 * (h * E4) + k5 * (h * E5) + k6 * (h * E6)).component_mul(&w);
            let err_sq = sum_sq(&(e6w + k7.component_mul(&(w * (h * E7))))) * (1.0 / 6.0);
            if !err_sq.is_finite() || !sys.admits(&y1) {
                // A value not finite, or the step's end outside the domain: shrink and retry.
                self.ctrl.last_rejected = true;
                self.core.retry_shorter(sys, h, &y1)?;
                continue;
            }
            let (accept, hnew) = self.ctrl.control_sq(err_sq, h, self.core.tol.h_max);
            if !accept {
                self.core.stats.rejected += 1;
                self.core.h = hnew;
                continue;
            }
            self.y_prev = *y;
            self.k = [k1, k3, k4, k5, k6, k7];
            self.dense_ready = false;
            self.core.accept(h, clipped, t_limit, y1, k7, hnew);
            return Ok(());
        }
    }

    fn prepare_dense<S: OdeSystem>(&mut self, _sys: &S) {
        if !self.dense_ready {
            self.rcont = self.contd5();
            self.dense_ready = true;
        }
    }

    fn dense(&self, t: f64) -> State {
        let Some(s) = self.core.at.fraction(t) else {
            return self.core.at.y;
        };
        let fresh;
        let r = if self.dense_ready {
            &self.rcont
        } else {
            fresh = self.contd5();
            &fresh
        };
        contd5(r, s)
    }

    fn dense_step(&self) -> DenseStep {
        let at = &self.core.at;
        let r = if self.dense_ready { self.rcont } else { self.contd5() };
        DenseStep::Contd5 { t_prev: at.t_prev, t: at.t, y1: at.y, r }
    }
}

/// contd5 of dopri5.f: the dense output at the fraction s of the step from its coefficients.
#[inline]
pub(super) fn contd5(r: &[State; 5], s: f64) -> State {
    let s1 = 1.0 - s;
    r[0] + (r[1] + (r[2] + (r[3] + r[4] * s1) * s) * s1) * s
}
