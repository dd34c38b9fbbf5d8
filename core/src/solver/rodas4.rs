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

use super::{
    Core, DenseStep, OdeSystem, PredictiveController, SolverError, Stepper, Tolerances, error_weights, h_min, sum_sq,
};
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
const A54: f64 = -0.687886036105895;
const C21: f64 = -5.6688;
const C31: f64 = -2.430093356833875;
const C32: f64 = -0.2063599157091915;
const C41: f64 = -0.1073529058151375;
const C42: f64 = -9.594562251023355;
const C43: f64 = -20.47028614809616;
const C51: f64 = 7.496443313967647;
const C52: f64 = -10.24680431464352;
const C53: f64 = -33.99990352819905;
const C54: f64 = 11.7089089320616;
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

/// rodas.f gives up after this many singular matrices (halving h each time).
const MAX_SINGULAR: u32 = 5;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rodas4 {
    core: Core,
    /// J(y) at the current point.
    jac: Jacobian,
    /// Dense output of the last accepted step: y0, y1, q2, q3 (rodas.f CONT).
    cont: [State; 4],
    /// rodas.f's step-size control with Gustafsson's predictive factor.
    ctrl: PredictiveController,
}

impl Rodas4 {
    /// A rejected attempt: retry with `h_new`, failing if that is below the time resolution.
    fn shrink(&mut self, h_new: f64, err: SolverError) -> Result<(), SolverError> {
        self.core.stats.rejected += 1;
        self.ctrl.last_rejected = true;
        self.core.h = h_new;
        if !(self.core.h >= h_min(self.core.at.t)) { Err(err) } else { Ok(()) }
    }
}

#[inline]
fn finite(v: &State) -> bool {
    v.as_slice().iter().all(|x| x.is_finite())
}

impl Stepper for Rodas4 {
    const ORDER: u32 = 4;

    fn new(tol: Tolerances) -> Self {
        let z = State::zeros();
        Rodas4 { core: Core::new(tol), jac: Jacobian::zeros(), cont: [z; 4], ctrl: PredictiveController::default() }
    }

    core_access!();

    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.core.start(sys, t, y);
        self.jac = sys.jacobian(&y);
        self.core.stats.jac_evals += 1;
        self.cont = [y, y, State::zeros(), State::zeros()];
        self.ctrl.reset();
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        if !finite(&self.core.f) || !self.jac.as_slice().iter().all(|x| x.is_finite()) {
            return Err(SolverError::NonFinite { t: self.core.at.t });
        }
        let mut n_singular = 0;
        loop {
            let (h, clipped) = self.core.attempt(t_limit)?;
            // W = I/(γh) − J, LU-decomposed (fixed size: no allocation).
            let mut w = -self.jac;
            let fac = 1.0 / (GAMMA * h);
            for i in 0..6 {
                w[(i, i)] += fac;
            }
            let lu = w.lu();
            self.core.stats.lu_decompositions += 1;
            if !lu.is_invertible() {
                // rodas.f: halve h, give up after 5 singular matrices.
                n_singular += 1;
                if n_singular >= MAX_SINGULAR {
                    return Err(SolverError::SingularMatrix { t: self.core.at.t });
                }
                self.shrink(h * 0.5, SolverError::SingularMatrix { t: self.core.at.t })?;
                continue;
            }
            let solve = |mut b: State| -> State {
                lu.solve_mut(&mut b);
                b
            };
            let y = self.core.at.y;
            let hi = 1.0 / h;
            let k1 = solve(self.core.f);
            let k2 = solve(sys.rhs(&(y + k1 * A21)) + k1 * (C21 * hi));
            let k3 = solve(sys.rhs(&(y + k1 * A31 + k2 * A32)) + (k1 * C31 + k2 * C32) * hi);
            let k4 = solve(sys.rhs(&(y + k1 * A41 + k2 * A42 + k3 * A43)) + (k1 * C41 + k2 * C42 + k3 * C43) * hi);
            let y5 = y + k1 * A51 + k2 * A52 + k3 * A53 + k4 * A54;
            let k5 = solve(sys.rhs(&y5) + (k1 * C51 + k2 * C52 + k3 * C53 + k4 * C54) * hi);
            let y_emb = y5 + k5;
            let k6 = solve(sys.rhs(&y_emb) + (k1 * C61 + k2 * C62 + k3 * C63 + k4 * C64 + k5 * C65) * hi);
            let y1 = y_emb + k6;
            self.core.stats.rhs_evals += 5;

            let err_sq = sum_sq(&k6.component_mul(&error_weights::<S>(&y, &y1, &self.core.tol))) * (1.0 / 6.0);
            if !err_sq.is_finite() || !finite(&y1) || !sys.admits(&y1) {
                // A value not finite, or the step's end outside the domain: shrink and retry.
                self.ctrl.last_rejected = true;
                self.core.retry_shorter(sys, h, &y1)?;
                continue;
            }
            if err_sq > 1.0 {
                let h_new = self.ctrl.rejected(err_sq, h);
                self.shrink(h_new, SolverError::StepSizeTooSmall { t: self.core.at.t, h: h_new })?;
                continue;
            }
            // f and J at the new point (the next step's first stage and matrix).
            let f1 = sys.rhs(&y1);
            self.core.stats.rhs_evals += 1;
            if !finite(&f1) {
                self.shrink(h * 0.25, SolverError::NonFinite { t: self.core.at.t })?;
                continue;
            }
            let j1 = sys.jacobian(&y1);
            self.core.stats.jac_evals += 1;
            if !j1.as_slice().iter().all(|x| x.is_finite()) {
                self.shrink(h * 0.25, SolverError::NonFinite { t: self.core.at.t })?;
                continue;
            }
            // Accepted.
            let h_new = self.ctrl.accepted(err_sq, h, self.core.tol.h_max);
            self.cont = [
                y,
                y1,
                k1 * D21 + k2 * D22 + k3 * D23 + k4 * D24 + k5 * D25,
                k1 * D31 + k2 * D32 + k3 * D33 + k4 * D34 + k5 * D35,
            ];
            self.jac = j1;
            self.core.accept(h, clipped, t_limit, y1, f1, h_new);
            return Ok(());
        }
    }

    fn dense(&self, t: f64) -> State {
        let Some(s) = self.core.at.fraction(t) else {
            return self.core.at.y;
        };
        cont(&self.cont, s)
    }

    fn dense_step(&self) -> DenseStep {
        DenseStep::Rodas4 { t_prev: self.core.at.t_prev, t: self.core.at.t, c: self.cont }
    }
}

/// The third-order dense output at the fraction s of the step from its coefficients.
#[inline]
pub(super) fn cont(c: &[State; 4], s: f64) -> State {
    let s1 = 1.0 - s;
    c[0] * s1 + (c[1] + (c[2] + c[3] * s) * s1) * s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::solver::dopri5::Dopri5;

    /// y' = A y with A block-diagonal, blocks [[-a, w], [-w, -a]]: damped rotations.
    pub(crate) struct Linear;
    pub(crate) const BLOCKS: [(f64, f64); 3] = [(0.5, 2.0), (1.0, 0.5), (0.2, 3.0)];

    impl Linear {
        pub(crate) fn exact(y0: &State, t: f64) -> State {
            let mut y = State::zeros();
            for (b, &(a, w)) in BLOCKS.iter().enumerate() {
                let (p, q) = (y0[2 * b], y0[2 * b + 1]);
                let (s, c) = (w * t).sin_cos();
                let d = (-a * t).exp();
                y[2 * b] = d * (p * c + q * s);
                y[2 * b + 1] = d * (q * c - p * s);
            }
            y
        }
    }

    impl OdeSystem for Linear {
        fn rhs(&self, y: &State) -> State {
            self.jacobian(y) * y
        }
        fn jacobian(&self, _y: &State) -> Jacobian {
            let mut j = Jacobian::zeros();
            for (b, &(a, w)) in BLOCKS.iter().enumerate() {
                let i = 2 * b;
                j[(i, i)] = -a;
                j[(i, i + 1)] = w;
                j[(i + 1, i)] = -w;
                j[(i + 1, i + 1)] = -a;
            }
            j
        }
    }

    pub(crate) const Y0_LIN: [f64; 6] = [1.0, 0.0, 0.5, -1.0, -0.3, 0.8];

    /// A slow oscillator (y0, y1) = (cos t, sin t) followed by components relaxing onto it
    /// with rates 1e6, 1e4, 1e2, and a slow decay.
    pub(crate) struct Stiff;
    pub(crate) const L: [f64; 3] = [1e6, 1e4, 1e2];
    pub(crate) const Y0_STIFF: [f64; 6] = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0];

    impl Stiff {
        /// Exact solution from Y0_STIFF.
        pub(crate) fn exact(t: f64) -> State {
            let (s, c) = t.sin_cos();
            // y' = −λ(y − cos t): y = (λ² cos t + λ sin t)/(λ²+1) + C e^{−λt}.
            let to_cos = |l: f64, y0: f64| {
                let d = l * l + 1.0;
                (l * l * c + l * s) / d + (y0 - l * l / d) * (-l * t).exp()
            };
            // y' = −λ(y − sin t): y = (λ² sin t − λ cos t)/(λ²+1) + C e^{−λt}.
            let to_sin = |l: f64, y0: f64| {
                let d = l * l + 1.0;
                (l * l * s - l * c) / d + (y0 + l / d) * (-l * t).exp()
            };
            State::new(c, s, to_cos(L[0], 0.0), to_sin(L[1], 0.0), to_cos(L[2], 0.0), (-0.5 * t).exp())
        }
    }

    impl OdeSystem for Stiff {
        fn rhs(&self, y: &State) -> State {
            State::new(-y[1], y[0], -L[0] * (y[2] - y[0]), -L[1] * (y[3] - y[1]), -L[2] * (y[4] - y[0]), -0.5 * y[5])
        }
        fn jacobian(&self, _y: &State) -> Jacobian {
            let mut j = Jacobian::zeros();
            j[(0, 1)] = -1.0;
            j[(1, 0)] = 1.0;
            j[(2, 2)] = -L[0];
            j[(2, 0)] = L[0];
            j[(3, 3)] = -L[1];
            j[(3, 1)] = L[1];
            j[(4, 4)] = -L[2];
            j[(4, 0)] = L[2];
            j[(5, 5)] = -0.5;
            j
        }
    }

    /// Integrates to `t_end` through an output grid of spacing `dt`; returns the max error of
    /// the dense output at grid midpoints against `exact` and checks every landing.
    pub(crate) fn run<St: Stepper, S: OdeSystem>(
        st: &mut St,
        sys: &S,
        t_end: f64,
        dt: f64,
        exact: impl Fn(f64) -> State,
    ) -> f64 {
        let mut worst = 0.0f64;
        let mut k = 1;
        while st.t() < t_end {
            let tl = (k as f64 * dt).min(t_end);
            st.step(sys, tl).unwrap();
            assert!(st.t() <= tl);
            let tm = 0.5 * (st.t_prev() + st.t());
            worst = worst.max((st.dense(tm) - exact(tm)).amax());
            worst = worst.max((st.y() - exact(st.t())).amax());
            if st.t() == tl {
                k += 1;
            }
        }
        assert_eq!(st.t(), t_end);
        worst
    }

    fn tight() -> Tolerances {
        Tolerances { rtol: 1e-10, atol: 1e-12, ..Tolerances::default() }
    }

    /// Tolerances so loose that every step is accepted, and h_max = h: fixed steps.
    fn fixed(h: f64) -> Tolerances {
        Tolerances { rtol: 1e10, atol: 1e10, h_fixed: h, h_max: h }
    }

    #[test]
    fn local_error_is_fifth_order() {
        // One step from the exact value, h and 2h: the local error of an order-4 method is O(h^5).
        let mut st = Rodas4::new(fixed(1e-2));
        let sys = Linear;
        let y0 = State::from_row_slice(&Y0_LIN);
        st.restart(&sys, 0.0, y0, 1e-2);
        st.step(&sys, 1.0).unwrap();
        let e1 = (st.y() - Linear::exact(&y0, 1e-2)).amax();
        let mut st = Rodas4::new(fixed(2e-2));
        st.restart(&sys, 0.0, y0, 2e-2);
        st.step(&sys, 1.0).unwrap();
        let e2 = (st.y() - Linear::exact(&y0, 2e-2)).amax();
        let slope = (e2 / e1).log2();
        eprintln!("rodas4 local error {e1:e} {e2:e}, slope {slope:.2}");
        assert!(slope > 4.5, "local slope {slope}");
    }

    #[test]
    fn linear_matches_exact_solution() {
        let sys = Linear;
        let y0 = State::from_row_slice(&Y0_LIN);
        let mut st = Rodas4::new(tight());
        st.reset(&sys, 0.0, y0);
        let worst = run(&mut st, &sys, 5.0, 0.25, |t| Linear::exact(&y0, t));
        let s = st.stats();
        eprintln!("rodas4 rtol 1e-10: max err {worst:e}, {s:?}");
        assert!(worst < 1e-8, "error {worst}");
        assert_eq!(s.jac_evals, s.steps + 1);
        assert!(s.lu_decompositions >= s.steps);
        assert_eq!(s.lu_decompositions, s.steps + s.rejected);
    }

    #[test]
    fn measured_order_is_four() {
        let sys = Linear;
        let y0 = State::from_row_slice(&Y0_LIN);
        let t_end = 2.0;
        let mut errs = vec![];
        for n in [10u32, 20, 40, 80] {
            let h = t_end / n as f64;
            let mut st = Rodas4::new(fixed(h));
            st.restart(&sys, 0.0, y0, h);
            while st.t() < t_end {
                st.step(&sys, t_end).unwrap();
            }
            assert_eq!(st.stats().steps, n as u64);
            assert_eq!(st.t(), t_end);
            errs.push((st.y() - Linear::exact(&y0, t_end)).amax());
        }
        let slopes: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        eprintln!("rodas4 fixed-step errors {errs:?}, slopes {slopes:.3?}");
        for s in slopes {
            assert!(s > 3.6, "order {s}");
        }
    }

    #[test]
    fn dense_output_is_third_order() {
        // One step from the exact initial value; the dense output at s = 0.3, 0.5 and 0.8 has a
        // local error O(h^4) (3rd-order interpolant).
        let sys = Linear;
        let y0 = State::from_row_slice(&Y0_LIN);
        for s in [0.3, 0.5, 0.8] {
            let mut errs = vec![];
            for h in [0.2, 0.1, 0.05, 0.025] {
                let mut st = Rodas4::new(fixed(h));
                st.restart(&sys, 0.0, y0, h);
                st.step(&sys, 10.0).unwrap();
                assert_eq!(st.dense(0.0), y0);
                assert_eq!(st.dense(h), *st.y());
                errs.push((st.dense(s * h) - Linear::exact(&y0, s * h)).amax());
            }
            let slopes: Vec<f64> = errs.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
            eprintln!("rodas4 dense s={s}: errors {errs:?}, slopes {slopes:.3?}");
            for sl in slopes {
                assert!(sl > 3.5, "dense local order {sl}");
            }
        }
    }

    #[test]
    fn stiff_problem_far_fewer_steps_than_dopri5() {
        let sys = Stiff;
        let y0 = State::from_row_slice(&Y0_STIFF);
        let tol = Tolerances { rtol: 1e-6, atol: 1e-8, ..Tolerances::default() };
        let t_end = 1.0;
        let mut r = Rodas4::new(tol);
        r.reset(&sys, 0.0, y0);
        let err_r = run(&mut r, &sys, t_end, 0.1, Stiff::exact);
        let mut d = Dopri5::new(tol);
        d.reset(&sys, 0.0, y0);
        let err_d = run(&mut d, &sys, t_end, 0.1, Stiff::exact);
        eprintln!("stiff: rodas4 {:?} err {err_r:e}; dopri5 {:?} err {err_d:e}", r.stats(), d.stats());
        assert!(err_r < 1e-5, "rodas4 error {err_r}");
        assert!(r.stats().steps * 10 <= d.stats().steps, "{} vs {}", r.stats().steps, d.stats().steps);
        assert!(r.stats().steps < 300);
    }

    #[test]
    fn singular_matrix_is_handled_by_shrinking() {
        // y' = diag(4, 8, 16, 32, 64, 128) y: with γ = 1/4, W = I/(γh) − J is singular at h = 1,
        // 1/2, 1/4, 1/8, 1/16 (an eigenvalue hits 4/h each time).
        struct Growth(usize);
        impl OdeSystem for Growth {
            fn rhs(&self, y: &State) -> State {
                self.jacobian(y) * y
            }
            fn jacobian(&self, _y: &State) -> Jacobian {
                let mut j = Jacobian::zeros();
                for i in 0..self.0 {
                    j[(i, i)] = 4.0 * 2f64.powi(i as i32);
                }
                j
            }
        }
        let tol = Tolerances { rtol: 1e-6, atol: 1e-6, ..Tolerances::default() };
        let y0 = State::repeat(1e-3);
        // Only the first eigenvalue: singular at h = 1 only, recovers with h = 1/2.
        let mut st = Rodas4::new(tol);
        st.restart(&Growth(1), 0.0, y0, 1.0);
        st.step(&Growth(1), 10.0).unwrap();
        assert!(st.t() > 0.0 && st.t() <= 0.5);
        assert!(st.stats().rejected >= 1);
        // All six: singular five times in a row.
        let mut st = Rodas4::new(tol);
        st.restart(&Growth(6), 0.0, y0, 1.0);
        assert_eq!(st.step(&Growth(6), 10.0), Err(SolverError::SingularMatrix { t: 0.0 }));
    }

    #[test]
    fn non_finite_stage_is_retried_with_smaller_step() {
        // y' = −y, undefined for y < 0. A first step of 10 puts the second stage below zero.
        struct Decay;
        impl OdeSystem for Decay {
            fn rhs(&self, y: &State) -> State {
                y.map(|v| if v < 0.0 { f64::NAN } else { -v })
            }
            fn jacobian(&self, _y: &State) -> Jacobian {
                -Jacobian::identity()
            }
        }
        let tol = Tolerances { rtol: 1e-6, atol: 1e-12, ..Tolerances::default() };
        let mut st = Rodas4::new(tol);
        st.restart(&Decay, 0.0, State::repeat(1.0), 10.0);
        while st.t() < 5.0 {
            st.step(&Decay, 5.0).unwrap();
        }
        assert!(st.stats().rejected >= 1);
        assert_eq!(st.t(), 5.0);
        let e = (st.y()[0] - (-5f64).exp()).abs() / (-5f64).exp();
        assert!(e < 1e-4, "relative error {e}");
    }

    #[test]
    fn step_size_too_small_is_reported() {
        let tol = Tolerances { rtol: 1e-6, atol: 1e-12, ..Tolerances::default() };
        let mut st = Rodas4::new(tol);
        st.restart(&Stiff, 0.0, State::from_row_slice(&Y0_STIFF), 1e-300);
        let t = st.t();
        assert!(matches!(st.step(&Stiff, 1.0), Err(SolverError::StepSizeTooSmall { .. })));
        assert_eq!(st.t(), t);
    }
}
