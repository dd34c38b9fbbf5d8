//! RODAS4 (Hairer & Wanner): a 6-stage Rosenbrock method of order 4 with an embedded order-3
//! solution, L-stable and stiffly accurate, with 3rd-order dense output.
//!
//! Coefficients: Hairer's `rodas.f` (E. Hairer, G. Wanner, *Solving Ordinary Differential
//! Equations II*, §IV.7; http://www.unige.ch/~hairer/prog/stiff/rodas.f), subroutine ROCOE,
//! METH = 1, transcribed digit for digit from an f2c translation of rodas.f (ROSCOR, CONTRO and
//! ROCOE). They agree digit for digit with the ROCOE of KPP's `atmrodas` transcription. The stage
//! structure, error estimate, dense output (CONTRO) and step-size control (FAC1 = 5, FAC2 = 1/6,
//! SAFE = 0.9, Gustafsson's predictive controller, which is rodas.f's default) follow ROSCOR for an
//! autonomous system with identity mass matrix:
//!
//! ```text
//! W = I/(γh) − J
//! W k1 = f(y)
//! W k2 = f(y + a21 k1)                         + (c21 k1)/h
//! W k3 = f(y + a31 k1 + a32 k2)                + (c31 k1 + c32 k2)/h
//! W k4 = f(y + a41 k1 + a42 k2 + a43 k3)       + (c41 k1 + c42 k2 + c43 k3)/h
//! y5   = y + a51 k1 + a52 k2 + a53 k3 + a54 k4
//! W k5 = f(y5)                                 + (c51 k1 + … + c54 k4)/h
//! ŷ    = y5 + k5                                (embedded, order 3)
//! W k6 = f(ŷ)                                  + (c61 k1 + … + c65 k5)/h
//! y1   = ŷ + k6                                 (order 4; error estimate k6)
//! ```
//!
//! Dense output (CONTRO): `y(t_prev + s h) = (1−s) y0 + s (y1 + (1−s)(q2 + s q3))` with
//! `q2 = Σ d2j kj`, `q3 = Σ d3j kj`.
//!
//! Unlike rodas.f, f and J at the new point are evaluated as part of an accepted step (they are
//! needed by the next step anyway), so that a step whose end point leaves the domain of the
//! right-hand side is rejected and retried with a smaller step.

use super::{OdeSystem, SolverError, Stats, Stepper, Tolerances, clip_step, error_norm, h_min, initial_step};
use crate::model::{Jacobian, State};

// ROCOE, METH = 1.
const GAMMA: f64 = 0.25;
const A21: f64 = 1.544;
const A31: f64 = 0.9466785280815826;
const A32: f64 = 0.2557011698983284;
const A41: f64 = 3.314825187068521;
const A42: f64 = 2.896124015972201;
const A43: f64 = 0.9986419139977817;
const A51: f64 = 1.221224509226641;
const A52: f64 = 6.019134481288629;
const A53: f64 = 12.53708332932087;
const A54: f64 = -0.6878860361058950;
const C21: f64 = -5.6688;
const C31: f64 = -2.430093356833875;
const C32: f64 = -0.2063599157091915;
const C41: f64 = -0.1073529058151375;
const C42: f64 = -9.594562251023355;
const C43: f64 = -20.47028614809616;
const C51: f64 = 7.496443313967647;
const C52: f64 = -10.24680431464352;
const C53: f64 = -33.99990352819905;
const C54: f64 = 11.70890893206160;
const C61: f64 = 8.083246795921522;
const C62: f64 = -7.981132988064893;
const C63: f64 = -31.52159432874371;
const C64: f64 = 16.31930543123136;
const C65: f64 = -6.058818238834054;
const D21: f64 = 10.12623508344586;
const D22: f64 = -7.487995877610167;
const D23: f64 = -34.80091861555747;
const D24: f64 = -7.992771707568823;
const D25: f64 = 1.025137723295662;
const D31: f64 = -0.6762803392801253;
const D32: f64 = 6.087714651680015;
const D33: f64 = 16.43084320892478;
const D34: f64 = 24.76722511418386;
const D35: f64 = -6.594389125716872;
// (C2, C3, C4 = 0.386, 0.21, 0.63 and D1..D4 only enter non-autonomous systems.)

// Step-size control of rodas.f (defaults WORK(3) = 0.2, WORK(4) = 6).
/// h may shrink at most by this factor (FAC1 = 1/WORK(3)).
const FAC1: f64 = 5.0;
/// h may grow at most by 1/FAC2 (FAC2 = 1/WORK(4)).
const FAC2: f64 = 1.0 / 6.0;
const SAFE: f64 = 0.9;
/// Gustafsson's predictive controller (rodas.f's default, IWORK(3) = 0).
const PRED: bool = true;
/// rodas.f gives up after this many singular matrices (halving h each time).
const MAX_SINGULAR: u32 = 5;

#[derive(Debug, Clone, Copy)]
pub struct Rodas4 {
    tol: Tolerances,
    t_prev: f64,
    t: f64,
    y: State,
    /// f(y) and J(y) at the current point.
    f: State,
    jac: Jacobian,
    h: f64,
    /// Dense output of the last accepted step: y0, y1, q2, q3 (rodas.f CONT).
    cont: [State; 4],
    stats: Stats,
    last_rejected: bool,
    /// Gustafsson controller memory: accepted steps since reset, last accepted h and error.
    n_accepted: u64,
    h_acc: f64,
    err_acc: f64,
}

impl Rodas4 {
    /// Continues from a state with a known step size (used by `auto` when it hands over).
    pub fn set_h(&mut self, h: f64) {
        self.h = h;
    }

    /// Like [`Stepper::reset`], but with a given first step instead of Hairer's initial guess
    /// (saves the right-hand side evaluation of the guess).
    pub fn reset_with_h<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, h: f64) {
        self.start(sys, t, y);
        self.h = h.min(self.tol.h_max);
    }

    /// ‖J‖∞ (largest absolute row sum) of the Jacobian at the current point, an upper bound of
    /// its spectral radius.
    pub fn jac_norm_inf(&self) -> f64 {
        let mut m = 0.0f64;
        for i in 0..6 {
            let mut s = 0.0;
            for j in 0..6 {
                s += self.jac[(i, j)].abs();
            }
            m = m.max(s);
        }
        m
    }

    /// h_next · ‖J‖∞: a bound of h|λ| for the step that would come next. Below ~3 the step is
    /// inside the stability region of an explicit method such as DOPRI5.
    pub fn stiffness_ratio(&self) -> f64 {
        self.h * self.jac_norm_inf()
    }

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.t_prev = t;
        self.t = t;
        self.y = y;
        self.f = sys.rhs(&y);
        self.jac = sys.jacobian(&y);
        self.stats.rhs_evals += 1;
        self.stats.jac_evals += 1;
        self.cont = [y, y, State::zeros(), State::zeros()];
        self.last_rejected = false;
        self.n_accepted = 0;
        self.h_acc = 0.0;
        self.err_acc = 1.0;
    }

    /// A rejected attempt: retry with `h_new`, failing if that is below the time resolution.
    fn shrink(&mut self, h_new: f64, err: SolverError) -> Result<(), SolverError> {
        self.stats.rejected += 1;
        self.last_rejected = true;
        self.h = h_new;
        if !(self.h >= h_min(self.t)) { Err(err) } else { Ok(()) }
    }
}

#[inline]
fn finite(v: &State) -> bool {
    v.iter().all(|x| x.is_finite())
}

impl Stepper for Rodas4 {
    fn new(tol: Tolerances) -> Self {
        let z = State::zeros();
        Rodas4 {
            tol,
            t_prev: 0.0,
            t: 0.0,
            y: z,
            f: z,
            jac: Jacobian::zeros(),
            h: 0.0,
            cont: [z; 4],
            stats: Stats::default(),
            last_rejected: false,
            n_accepted: 0,
            h_acc: 0.0,
            err_acc: 1.0,
        }
    }

    fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.start(sys, t, y);
        let f = self.f;
        self.h = initial_step(sys, &y, &f, 4, &self.tol, &mut self.stats);
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        if !finite(&self.f) || !self.jac.iter().all(|x| x.is_finite()) {
            return Err(SolverError::NonFinite { t: self.t });
        }
        let mut n_singular = 0;
        loop {
            let (h, clipped) = clip_step(self.t, self.h, t_limit);
            if !(h >= h_min(self.t)) {
                return Err(SolverError::StepSizeTooSmall { t: self.t, h });
            }
            // W = I/(γh) − J, LU-decomposed (fixed size: no allocation).
            let mut w = -self.jac;
            let fac = 1.0 / (GAMMA * h);
            for i in 0..6 {
                w[(i, i)] += fac;
            }
            let lu = w.lu();
            self.stats.lu_decompositions += 1;
            if !lu.is_invertible() {
                // rodas.f: halve h, give up after 5 singular matrices.
                n_singular += 1;
                if n_singular >= MAX_SINGULAR {
                    return Err(SolverError::SingularMatrix { t: self.t });
                }
                self.shrink(h * 0.5, SolverError::SingularMatrix { t: self.t })?;
                continue;
            }
            let solve = |mut b: State| -> State {
                lu.solve_mut(&mut b);
                b
            };
            let y = self.y;
            let hi = 1.0 / h;
            let k1 = solve(self.f);
            let k2 = solve(sys.rhs(&(y + k1 * A21)) + k1 * (C21 * hi));
            let k3 = solve(sys.rhs(&(y + k1 * A31 + k2 * A32)) + (k1 * C31 + k2 * C32) * hi);
            let k4 = solve(sys.rhs(&(y + k1 * A41 + k2 * A42 + k3 * A43)) + (k1 * C41 + k2 * C42 + k3 * C43) * hi);
            let y5 = y + k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54;
            let k5 = solve(sys.rhs(&y5) + (k1 * C51 + k2 * C52 + k3 * C53 + k4 * C54) * hi);
            let y_emb = y5 + k5;
            let k6 = solve(sys.rhs(&y_emb) + (k1 * C61 + k2 * C62 + k3 * C63 + k4 * C64 + k5 * C65) * hi);
            let y1 = y_emb + k6;
            self.stats.rhs_evals += 5;

            let err = error_norm(&k6, &y, &y1, &self.tol);
            if !err.is_finite() || !finite(&y1) {
                // A stage left the domain of the right-hand side: shrink and retry.
                self.shrink(h * 0.25, SolverError::NonFinite { t: self.t })?;
                continue;
            }
            // rodas.f: fac = max(fac2, min(fac1, err^(1/4)/safe)), h_new = h/fac.
            let mut fac = (err.powf(0.25) / SAFE).clamp(FAC2, FAC1);
            let mut h_new = h / fac;
            if err > 1.0 {
                self.shrink(h_new, SolverError::StepSizeTooSmall { t: self.t, h: h_new })?;
                continue;
            }
            // f and J at the new point (the next step's first stage and matrix).
            let f1 = sys.rhs(&y1);
            self.stats.rhs_evals += 1;
            if !finite(&f1) {
                self.shrink(h * 0.25, SolverError::NonFinite { t: self.t })?;
                continue;
            }
            let j1 = sys.jacobian(&y1);
            self.stats.jac_evals += 1;
            if !j1.iter().all(|x| x.is_finite()) {
                self.shrink(h * 0.25, SolverError::NonFinite { t: self.t })?;
                continue;
            }
            // Accepted.
            self.n_accepted += 1;
            if PRED {
                // Predictive controller of Gustafsson.
                if self.n_accepted > 1 {
                    let facgus = ((self.h_acc / h) * (err * err / self.err_acc).powf(0.25) / SAFE).clamp(FAC2, FAC1);
                    fac = fac.max(facgus);
                    h_new = h / fac;
                }
                self.h_acc = h;
                self.err_acc = err.max(1e-2);
            }
            h_new = h_new.min(self.tol.h_max);
            if self.last_rejected {
                h_new = h_new.min(h);
            }
            self.last_rejected = false;
            self.cont = [
                y,
                y1,
                k1 * D21 + k2 * D22 + k3 * D23 + k4 * D24 + k5 * D25,
                k1 * D31 + k2 * D32 + k3 * D33 + k4 * D34 + k5 * D35,
            ];
            self.t_prev = self.t;
            self.t = if clipped { t_limit } else { self.t + h };
            self.y = y1;
            self.f = f1;
            self.jac = j1;
            // A step shortened to land on t_limit says nothing against the step proposed before.
            self.h = if clipped { h_new.max(self.h.min(self.tol.h_max)) } else { h_new };
            self.stats.steps += 1;
            return Ok(());
        }
    }

    fn t(&self) -> f64 {
        self.t
    }
    fn t_prev(&self) -> f64 {
        self.t_prev
    }
    fn y(&self) -> &State {
        &self.y
    }
    fn dense(&self, t: f64) -> State {
        let h = self.t - self.t_prev;
        if h == 0.0 {
            return self.y;
        }
        let s = (t - self.t_prev) / h;
        let s1 = 1.0 - s;
        let c = &self.cont;
        c[0] * s1 + (c[1] + (c[2] + c[3] * s) * s1) * s
    }
    fn stats(&self) -> &Stats {
        &self.stats
    }
    fn h_next(&self) -> f64 {
        self.h
    }
}
