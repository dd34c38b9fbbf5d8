//! Automatic stiffness switching: DOPRI5 while the problem is non-stiff, RODAS4 while it is stiff.
//!
//! Starts with DOPRI5. When Hairer's stiffness test of DOPRI5 ([`Dopri5::is_stiff`]) fires, the
//! integration continues with RODAS4 from the current point, with DOPRI5's step size as the first
//! step. RODAS4 hands back to DOPRI5 once, for [`NONSTIFF_STEPS`] consecutive accepted steps,
//! h·‖J‖∞ (an upper bound of h times the spectral radius of J) stayed below [`NONSTIFF_HJ`], i.e.
//! the step RODAS4 takes would be inside DOPRI5's stability region (which reaches to about
//! |hλ| ≈ 3.3). The switch happens at the start of a step, so `t`, `t_prev`, `y` and `dense`
//! always describe the last accepted step of the active method.

use super::dopri5::Dopri5;
use super::rodas4::Rodas4;
use super::{Ends, Method, OdeSystem, SolverError, Stats, Stepper, Tolerances};
use crate::model::State;

/// RODAS4 → DOPRI5 when h·‖J‖∞ stays below this …
pub const NONSTIFF_HJ: f64 = 3.0;
/// … for this many consecutive accepted RODAS4 steps.
pub const NONSTIFF_STEPS: u32 = 10;

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Auto {
    dopri: Dopri5,
    rodas: Rodas4,
    /// `Method::Dopri5` or `Method::Rodas4`.
    active: Method,
    /// Consecutive accepted RODAS4 steps with h·‖J‖∞ < NONSTIFF_HJ.
    nonstiff_count: u32,
    switches: u64,
    /// Sum of both inner steppers' work, plus the switches.
    stats: Stats,
}

impl Auto {
    /// The method that took the last step (and takes the next, unless it switches first).
    pub fn active(&self) -> Method {
        self.active
    }

    fn update_stats(&mut self) {
        let mut s = *self.dopri.stats();
        s.add(self.rodas.stats());
        s.method_switches += self.switches;
        self.stats = s;
    }

    fn switch_to_rodas<S: OdeSystem>(&mut self, sys: &S) {
        let (t, y, h) = (self.dopri.t(), *self.dopri.y(), self.dopri.h_next());
        self.rodas.restart(sys, t, y, h);
        self.active = Method::Rodas4;
        self.nonstiff_count = 0;
        self.switches += 1;
    }

    fn switch_to_dopri<S: OdeSystem>(&mut self, sys: &S) {
        let (t, y, h) = (self.rodas.t(), *self.rodas.y(), self.rodas.h_next());
        self.dopri.restart(sys, t, y, h);
        self.active = Method::Dopri5;
        self.nonstiff_count = 0;
        self.switches += 1;
    }
}

impl Stepper for Auto {
    fn new(tol: Tolerances) -> Self {
        Auto {
            dopri: {
                let mut d = Dopri5::new(tol);
                d.test_stiffness_every_step();
                d
            },
            rodas: Rodas4::new(tol),
            active: Method::Dopri5,
            nonstiff_count: 0,
            switches: 0,
            stats: Stats::default(),
        }
    }

    fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.dopri.reset(sys, t, y);
        self.active = Method::Dopri5;
        self.nonstiff_count = 0;
        self.update_stats();
    }

    /// Continues with the method that was active: a switch does not make a stiff problem
    /// non-stiff, and DOPRI5 at RODAS4's step would be unstable.
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, h: f64) {
        if self.active == Method::Rodas4 {
            self.rodas.restart(sys, t, y, h);
        } else {
            self.dopri.restart(sys, t, y, h);
        }
        self.nonstiff_count = 0;
        self.update_stats();
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        match self.active {
            Method::Rodas4 if self.nonstiff_count >= NONSTIFF_STEPS => self.switch_to_dopri(sys),
            Method::Rodas4 => {}
            _ if self.dopri.is_stiff() => self.switch_to_rodas(sys),
            _ => {}
        }
        let r = if self.active == Method::Rodas4 {
            let r = self.rodas.step(sys, t_limit);
            if r.is_ok() {
                if self.rodas.stiffness_ratio() < NONSTIFF_HJ {
                    self.nonstiff_count += 1;
                } else {
                    self.nonstiff_count = 0;
                }
            }
            r
        } else {
            match self.dopri.step(sys, t_limit) {
                // DOPRI5 could not go on (stability-limited before the stiffness test fired):
                // let the implicit method try from the same point.
                Err(SolverError::StepSizeTooSmall { .. }) => {
                    self.switch_to_rodas(sys);
                    self.rodas.step(sys, t_limit)
                }
                r => r,
            }
        };
        self.update_stats();
        r
    }

    fn ends(&self) -> &Ends {
        if self.active == Method::Rodas4 { self.rodas.ends() } else { self.dopri.ends() }
    }
    fn prepare_dense<S: OdeSystem>(&mut self, sys: &S) {
        if self.active == Method::Rodas4 { self.rodas.prepare_dense(sys) } else { self.dopri.prepare_dense(sys) }
    }
    fn dense(&self, t: f64) -> State {
        if self.active == Method::Rodas4 { self.rodas.dense(t) } else { self.dopri.dense(t) }
    }
    fn stats(&self) -> &Stats {
        &self.stats
    }
    fn h_next(&self) -> f64 {
        if self.active == Method::Rodas4 { self.rodas.h_next() } else { self.dopri.h_next() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Jacobian;
    use crate::solver::rodas4::tests::{L, Linear, Stiff, Y0_LIN, Y0_STIFF, run};

    /// Stiffness that fades: y2 relaxes onto y0 = cos t with rate λ = 1 + 1e5 s², s = y5 = e^{−2t},
    /// so λ ≈ 1e5 at first and ≈ 1 after t ≈ 3.
    struct Fading;
    const LF: f64 = 1e5;

    impl OdeSystem for Fading {
        fn rhs(&self, y: &State) -> State {
            let lam = 1.0 + LF * y[5] * y[5];
            State::new(-y[1], y[0], -lam * (y[2] - y[0]), -0.5 * lam * (y[3] - y[1]), -0.3 * y[4] + y[1], -2.0 * y[5])
        }
        fn jacobian(&self, y: &State) -> Jacobian {
            let lam = 1.0 + LF * y[5] * y[5];
            let dlam = 2.0 * LF * y[5];
            let mut j = Jacobian::zeros();
            j[(0, 1)] = -1.0;
            j[(1, 0)] = 1.0;
            j[(2, 2)] = -lam;
            j[(2, 0)] = lam;
            j[(2, 5)] = -dlam * (y[2] - y[0]);
            j[(3, 3)] = -0.5 * lam;
            j[(3, 1)] = 0.5 * lam;
            j[(3, 5)] = -0.5 * dlam * (y[3] - y[1]);
            j[(4, 4)] = -0.3;
            j[(4, 1)] = 1.0;
            j[(5, 5)] = -2.0;
            j
        }
    }

    const Y0_FADING: [f64; 6] = [1.0, 0.0, 0.0, 1.0, 0.0, 1.0];

    fn tol() -> Tolerances {
        Tolerances { rtol: 1e-7, atol: 1e-9, ..Tolerances::default() }
    }

    #[test]
    fn nonstiff_problem_stays_with_dopri5() {
        let y0 = State::from_row_slice(&Y0_LIN);
        let mut a = Auto::new(tol());
        a.reset(&Linear, 0.0, y0);
        let err = run(&mut a, &Linear, 5.0, 0.5, |t| Linear::exact(&y0, t));
        eprintln!("auto on linear: {:?}, err {err:e}", a.stats());
        assert_eq!(a.active(), Method::Dopri5);
        assert_eq!(a.stats().method_switches, 0);
        assert_eq!(a.stats().jac_evals, 0);
        assert!(err < 1e-5);
    }

    #[test]
    fn switches_to_rodas4_on_stiff_problem() {
        let y0 = State::from_row_slice(&Y0_STIFF);
        let mut a = Auto::new(tol());
        a.reset(&Stiff, 0.0, y0);
        let (t_end, dt) = (1.0, 0.1);
        let mut k = 1;
        let mut calls = 0u64;
        let mut worst = 0.0f64;
        while a.t() < t_end {
            let tl = (k as f64 * dt).min(t_end);
            a.step(&Stiff, tl).unwrap();
            calls += 1;
            if a.t() > 0.01 {
                assert_eq!(a.active(), Method::Rodas4, "at t = {}", a.t());
            }
            let tm = 0.5 * (a.t_prev() + a.t());
            worst = worst.max((a.dense(tm) - Stiff::exact(tm)).amax()).max((a.y() - Stiff::exact(a.t())).amax());
            if a.t() == tl {
                k += 1;
            }
        }
        assert_eq!(a.t(), t_end);
        let s = *a.stats();
        eprintln!("auto on stiff: {s:?}, err {worst:e}");
        assert_eq!(s.method_switches, 1);
        assert_eq!(s.steps, calls);
        assert!(s.jac_evals > 0 && s.lu_decompositions > 0);
        assert!(s.steps < 500, "steps {}", s.steps);
        assert!(worst < 1e-5, "error {worst}");
        // The sum of both inner steppers' work.
        assert_eq!(s.steps, a.dopri.stats().steps + a.rodas.stats().steps);
        assert_eq!(s.rhs_evals, a.dopri.stats().rhs_evals + a.rodas.stats().rhs_evals);
        // Far fewer steps than DOPRI5 alone.
        let mut d = Dopri5::new(tol());
        d.reset(&Stiff, 0.0, y0);
        run(&mut d, &Stiff, t_end, dt, Stiff::exact);
        eprintln!("dopri5 alone: {:?}", d.stats());
        assert!(s.steps * 10 <= d.stats().steps);
    }

    #[test]
    fn switches_back_when_stiffness_fades() {
        let y0 = State::from_row_slice(&Y0_FADING);
        let t_end = 8.0;
        // Reference: RODAS4 at a tight tolerance, sampled on a fine grid.
        let mut grid = vec![];
        let mut r = Rodas4::new(Tolerances { rtol: 1e-12, atol: 1e-14, ..Tolerances::default() });
        r.reset(&Fading, 0.0, y0);
        for k in 1..=80 {
            r.step(&Fading, k as f64 * 0.1).unwrap();
            while r.t() < k as f64 * 0.1 {
                r.step(&Fading, k as f64 * 0.1).unwrap();
            }
            grid.push(*r.y());
        }
        assert_eq!(r.t(), t_end);

        let mut a = Auto::new(tol());
        a.reset(&Fading, 0.0, y0);
        let mut seen = vec![];
        let mut worst = 0.0f64;
        for k in 1..=80 {
            let tl = if k == 80 { t_end } else { k as f64 * 0.1 };
            while a.t() < tl {
                a.step(&Fading, tl).unwrap();
                if seen.last() != Some(&a.active()) {
                    seen.push(a.active());
                    eprintln!("t = {:.4}: {:?}", a.t(), a.active());
                }
            }
            assert_eq!(a.t(), tl);
            worst = worst.max((a.y() - grid[k - 1]).amax());
        }
        let s = *a.stats();
        eprintln!("auto on fading: {s:?}, err {worst:e}, rodas4 {:?}", a.rodas.stats());
        assert!(seen.len() >= 3 && seen[0] == Method::Dopri5 && seen[1] == Method::Rodas4, "{seen:?}");
        assert_eq!(a.active(), Method::Dopri5);
        assert!(s.method_switches >= 2);
        assert_eq!(s.method_switches as usize, seen.len() - 1);
        assert_eq!(a.t(), t_end);
        assert!(worst < 1e-5, "error {worst}");
        // Far cheaper than DOPRI5 through the stiff phase.
        let mut d = Dopri5::new(tol());
        d.reset(&Fading, 0.0, y0);
        while d.t() < t_end {
            d.step(&Fading, t_end).unwrap();
        }
        eprintln!("dopri5 alone: {:?}", d.stats());
        assert!(s.steps * 5 <= d.stats().steps);
    }

    #[test]
    fn restart_takes_the_given_step_without_an_initial_guess_in_every_method() {
        let y0 = State::from_row_slice(&Y0_LIN);
        for method in Method::ALL {
            let mut st = crate::solver::Integrator::new(method, tol());
            st.restart(&Linear, 1.0, y0, 0.01);
            // f (and J for rodas4) at the start, no evaluation for a step-size guess.
            assert_eq!(st.stats().rhs_evals, 1, "{method}");
            st.step(&Linear, f64::INFINITY).unwrap();
            let h = if method == Method::Rk4 { tol().h_fixed } else { 0.01 };
            assert_eq!((st.t_prev(), st.t()), (1.0, 1.0 + h), "{method}");
            assert!((st.y() - Linear::exact(&y0, h)).amax() < 1e-9, "{method}");
        }
    }

    /// Auto on the stiff problem up to t = 0.2, where it has switched to RODAS4.
    fn stiff_in_rodas4() -> Auto {
        let mut a = Auto::new(tol());
        a.reset(&Stiff, 0.0, State::from_row_slice(&Y0_STIFF));
        while a.t() < 0.2 {
            a.step(&Stiff, 0.2).unwrap();
        }
        assert_eq!(a.active(), Method::Rodas4);
        a
    }

    #[test]
    fn restart_keeps_the_implicit_method_on_a_stiff_problem() {
        let mut a = stiff_in_rodas4();
        let (y, h) = (*a.y(), a.h_next());
        // DOPRI5 at RODAS4's step would be far outside its stability region (h·1e6 ≫ 3.3).
        assert!(h * L[0] > 100.0, "h {h}");
        a.restart(&Stiff, 0.2, y, h);
        assert_eq!(a.active(), Method::Rodas4);
        let steps = a.stats().steps;
        while a.t() < 1.0 {
            a.step(&Stiff, 1.0).unwrap();
        }
        assert!(a.stats().steps - steps < 50, "{:?}", a.stats());
        assert!((a.y() - Stiff::exact(1.0)).amax() < 1e-5);
    }

    #[test]
    fn reset_starts_with_dopri5_again() {
        let mut a = stiff_in_rodas4();
        let before = *a.stats();
        let y = *a.y();
        a.reset(&Stiff, 0.2, y);
        assert_eq!(a.active(), Method::Dopri5);
        assert_eq!((a.t(), a.t_prev(), *a.y()), (0.2, 0.2, y));
        assert_eq!(a.stats().steps, before.steps);
        assert_eq!(a.stats().method_switches, before.method_switches);
    }
}
