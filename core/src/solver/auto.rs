//! Stiffness switching: an explicit method (DOPRI5 or DOP853) while the problem is non-stiff,
//! RODAS4 while it is stiff. Every adaptive explicit method of the crate runs inside it, so that
//! a stiff stretch of a run (the singular Coulomb term C f'/u_c while u_c is tiny near the
//! friction threshold or a stop, strong Voellmy drag) is never left to the explicit method to
//! crawl through; `auto` chooses the explicit method by the tolerance, the drag and whether the
//! pile is on its way to a stop ([`takes_dop853`]), afresh wherever the integration restarts.
//!
//! The measure is h·ρ, with ρ = [`OdeSystem::stiffness`] the system's largest rate at the step's
//! end: an explicit step is stable only while h·ρ stays below the method's stability limit on
//! the negative real axis ([`Explicit::STABILITY`]), so steps that keep coming out near that
//! limit are limited by stability, not accuracy. After [`STIFF_STEPS`] such steps in a row the
//! integration continues with RODAS4 from the current point, with the explicit method's step as
//! its first step; it hands back once, for [`NONSTIFF_STEPS`] accepted steps in a row, the step
//! RODAS4 proposes is well inside the explicit method's stability region. The switch happens at
//! the start of a step, so `t`, `t_prev`, `y` and `dense` always describe the last accepted step
//! of the active method.

use super::dop853::Dop853;
use super::dopri5::Dopri5;
use super::rodas4::Rodas4;
use super::{Core, DenseStep, OdeSystem, SolverError, Stats, Stepper, Tolerances};
use crate::model::State;

/// An explicit method the switch can drive.
pub trait Explicit: Stepper {
    /// The stability limit of the method on the negative real axis, |hλ| (Hairer's stiffness
    /// test thresholds: 3.25 for DOPRI5, 6.1 for DOP853).
    const STABILITY: f64;
}

impl Explicit for Dopri5 {
    const STABILITY: f64 = 3.25;
}

impl Explicit for Dop853 {
    const STABILITY: f64 = 6.1;
}

/// An explicit step with h·ρ above this fraction of the stability limit is stability-limited …
pub const STIFF_FRACTION: f64 = 0.6;
/// … and this many of them in a row switch to RODAS4.
pub const STIFF_STEPS: u32 = 15;
/// RODAS4 hands back when its proposed step has h·ρ below this fraction of the limit …
pub const NONSTIFF_FRACTION: f64 = 0.3;
/// … for this many accepted steps in a row.
pub const NONSTIFF_STEPS: u32 = 10;

/// What `auto` chooses its explicit method by besides the tolerance, taken where the
/// integration (re)starts: how fast the drag relaxes the speed
/// ([`crate::model::Coefficients::drag_rate`], per unit of dimensionless time) and whether the
/// pile is on its way to a stop (A ≤ C: the slope does not hold it even without drag).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Problem {
    pub drag_rate: f64,
    pub stopping: bool,
}

/// `auto` uses DOP853 below this relative tolerance and DOPRI5 from it up (Hairer's practice:
/// the higher order pays at tight tolerances). Measured in the study (docs/study.md): DOP853's
/// time over DOPRI5's on fig4_stick and steep 1.07× and 1.03× at rtol 1e-7, 0.91× and 0.94× at
/// 1e-8; and the instructions of full runs over Ξ = 1 … ∞, ζ = 35° … 50° at 1e-8: 0.69–0.99× …
pub const DOP853_BELOW: f64 = 2e-8;
/// … and below this one on the way to a stop, where each step's error grows with the step over
/// the time left and the steps of both methods shrink alike: there DOP853's dearer steps pay only
/// at tighter tolerances (the study's stop_drag and slope_flattens at rtol 1e-8: DOP853 1.05×
/// and 1.10× DOPRI5's time, at 1e-9 0.94× and 0.94×) …
pub const DOP853_BELOW_STOPPING: f64 = 2e-9;
/// … and not at all where the drag relaxes the speed faster than this rate: DOP853's long steps
/// buy nothing where the drag's rate bounds them, and its dense output misses the fast
/// relaxation (measured over Ξ = 1e-5 … ∞ at rtol 1e-8 … 1e-12: at rates from 12 up DOP853 took
/// 1.1–1.4× DOPRI5's right-hand sides at rtol 1e-9 and 1e-10, at rates up to 4.5 at most 1.04×
/// from 1e-9 down).
pub const FAST_DRAG: f64 = 10.0;

/// Whether `auto` takes DOP853 (else DOPRI5) for the relative tolerance `rtol` on `problem`.
pub fn takes_dop853(rtol: f64, problem: Problem) -> bool {
    let below = if problem.stopping { DOP853_BELOW_STOPPING } else { DOP853_BELOW };
    rtol < below && !(problem.drag_rate >= FAST_DRAG)
}

/// Which method takes the steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Active {
    Explicit,
    Implicit,
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Switching<E> {
    explicit: E,
    rodas: Rodas4,
    active: Active,
    /// Consecutive accepted steps that speak for the other method.
    count: u32,
    switches: u64,
}

impl<E: Explicit> Switching<E> {
    /// The method that took the last step (and takes the next, unless it switches first).
    pub fn active(&self) -> Active {
        self.active
    }

    fn switch_to_rodas<S: OdeSystem>(&mut self, sys: &S) {
        let (t, y, h) = (self.explicit.t(), *self.explicit.y(), self.explicit.h_next());
        self.rodas.restart(sys, t, y, h);
        self.active = Active::Implicit;
        self.count = 0;
        self.switches += 1;
    }

    fn switch_to_explicit<S: OdeSystem>(&mut self, sys: &S) {
        let (t, y, h) = (self.rodas.t(), *self.rodas.y(), self.rodas.h_next());
        self.explicit.restart(sys, t, y, h);
        self.active = Active::Explicit;
        self.count = 0;
        self.switches += 1;
    }

    /// Counts a step that speaks for the other method.
    fn tally(&mut self, speaks: bool) {
        self.count = if speaks { self.count + 1 } else { 0 };
    }
}

impl<E: Explicit> Stepper for Switching<E> {
    const ORDER: u32 = E::ORDER;

    fn new(tol: Tolerances) -> Self {
        Switching { explicit: E::new(tol), rodas: Rodas4::new(tol), active: Active::Explicit, count: 0, switches: 0 }
    }

    /// The active method's.
    fn core(&self) -> &Core {
        match self.active {
            Active::Implicit => self.rodas.core(),
            Active::Explicit => self.explicit.core(),
        }
    }
    fn core_mut(&mut self) -> &mut Core {
        match self.active {
            Active::Implicit => self.rodas.core_mut(),
            Active::Explicit => self.explicit.core_mut(),
        }
    }

    /// Starts with the explicit method.
    fn start<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.explicit.start(sys, t, y);
        self.active = Active::Explicit;
        self.count = 0;
    }

    fn reset<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State) {
        self.explicit.reset(sys, t, y);
        self.active = Active::Explicit;
        self.count = 0;
    }

    /// Continues with the method that was active, and keeps the count of steps that speak for
    /// the other one: a switch of the right-hand side does not change how stiff the problem is
    /// (and an explicit method at its stability limit may make a rate flip sign every step).
    fn restart<S: OdeSystem>(&mut self, sys: &S, t: f64, y: State, h: f64) {
        match self.active {
            Active::Implicit => self.rodas.restart(sys, t, y, h),
            Active::Explicit => self.explicit.restart(sys, t, y, h),
        }
    }

    fn step<S: OdeSystem>(&mut self, sys: &S, t_limit: f64) -> Result<(), SolverError> {
        match self.active {
            Active::Explicit if self.count >= STIFF_STEPS => self.switch_to_rodas(sys),
            Active::Implicit if self.count >= NONSTIFF_STEPS => self.switch_to_explicit(sys),
            _ => {}
        }
        match self.active {
            Active::Implicit => {
                let r = self.rodas.step(sys, t_limit);
                if r.is_ok() {
                    let hr = self.rodas.h_next() * sys.stiffness(self.rodas.y());
                    self.tally(hr < NONSTIFF_FRACTION * E::STABILITY);
                }
                r
            }
            Active::Explicit => match self.explicit.step(sys, t_limit) {
                // The explicit method could not go on (stability-limited before the count
                // switched): the implicit method goes on from the same point, with its own
                // initial guess (the collapsed step is no guide).
                Err(SolverError::StepSizeTooSmall { .. }) => {
                    self.switch_to_rodas(sys);
                    let (t, y) = (self.rodas.t(), *self.rodas.y());
                    self.rodas.reset(sys, t, y);
                    self.rodas.step(sys, t_limit)
                }
                Ok(()) => {
                    let h = self.explicit.t() - self.explicit.t_prev();
                    let hr = h * sys.stiffness(self.explicit.y());
                    self.tally(hr > STIFF_FRACTION * E::STABILITY);
                    Ok(())
                }
                r => r,
            },
        }
    }

    fn prepare_dense<S: OdeSystem>(&mut self, sys: &S) {
        match self.active {
            Active::Implicit => self.rodas.prepare_dense(sys),
            Active::Explicit => self.explicit.prepare_dense(sys),
        }
    }
    fn dense(&self, t: f64) -> State {
        match self.active {
            Active::Implicit => self.rodas.dense(t),
            Active::Explicit => self.explicit.dense(t),
        }
    }
    fn dense_step(&self) -> DenseStep {
        match self.active {
            Active::Implicit => self.rodas.dense_step(),
            Active::Explicit => self.explicit.dense_step(),
        }
    }
    /// Both methods' work, and the switches between them.
    fn stats(&self) -> Stats {
        let mut s = self.explicit.stats();
        s.add(&self.rodas.stats());
        s.method_switches += self.switches;
        s
    }
    fn uses(&self, tol: &Tolerances) -> bool {
        self.explicit.uses(tol) && self.rodas.uses(tol)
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
        let mut a = Switching::<Dopri5>::new(tol());
        a.reset(&Linear, 0.0, y0);
        let err = run(&mut a, &Linear, 5.0, 0.5, |t| Linear::exact(&y0, t));
        eprintln!("auto on linear: {:?}, err {err:e}", a.stats());
        assert_eq!(a.active(), Active::Explicit);
        assert_eq!(a.stats().method_switches, 0);
        assert_eq!(a.stats().jac_evals, 0);
        assert!(err < 1e-5);
    }

    #[test]
    fn switches_to_rodas4_on_stiff_problem() {
        let y0 = State::from_row_slice(&Y0_STIFF);
        let mut a = Switching::<Dopri5>::new(tol());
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
                assert_eq!(a.active(), Active::Implicit, "at t = {}", a.t());
            }
            let tm = 0.5 * (a.t_prev() + a.t());
            worst = worst.max((a.dense(tm) - Stiff::exact(tm)).amax()).max((a.y() - Stiff::exact(a.t())).amax());
            if a.t() == tl {
                k += 1;
            }
        }
        assert_eq!(a.t(), t_end);
        let s = a.stats();
        eprintln!("auto on stiff: {s:?}, err {worst:e}");
        assert_eq!(s.method_switches, 1);
        assert_eq!(s.steps, calls);
        assert!(s.jac_evals > 0 && s.lu_decompositions > 0);
        assert!(s.steps < 500, "steps {}", s.steps);
        assert!(worst < 1e-5, "error {worst}");
        // The sum of both inner steppers' work.
        assert_eq!(s.steps, a.explicit.stats().steps + a.rodas.stats().steps);
        assert_eq!(s.rhs_evals, a.explicit.stats().rhs_evals + a.rodas.stats().rhs_evals);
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

        let mut a = Switching::<Dopri5>::new(tol());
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
        let s = a.stats();
        eprintln!("auto on fading: {s:?}, err {worst:e}, rodas4 {:?}", a.rodas.stats());
        assert!(seen.len() >= 3 && seen[0] == Active::Explicit && seen[1] == Active::Implicit, "{seen:?}");
        assert_eq!(a.active(), Active::Explicit);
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
    fn auto_takes_dop853_below_its_tolerance_unless_the_drag_is_fast() {
        for (rtol, drag_rate, stopping, dop853) in [
            (1e-7, 0.0, false, false),
            (2e-8, 0.0, false, false),
            (1e-8, 0.0, false, true),
            (1e-12, 0.0, false, true),
            (1e-8, 9.9, false, true),
            (1e-8, 10.0, false, false),
            (1e-12, 400.0, false, false),
            (1e-8, 0.0, true, false),
            (2e-9, 0.0, true, false),
            (1e-9, 0.0, true, true),
            (1e-12, 400.0, true, false),
        ] {
            let problem = Problem { drag_rate, stopping };
            assert_eq!(takes_dop853(rtol, problem), dop853, "rtol {rtol:e}, {problem:?}");
            let tol = Tolerances { rtol, atol: 1e-3 * rtol, ..Tolerances::default() };
            let integ = crate::solver::Integrator::new(crate::solver::Method::Auto, tol, problem);
            assert_eq!(matches!(integ, crate::solver::Integrator::Dop853(_)), dop853, "rtol {rtol:e}, {problem:?}");
        }
    }

    #[test]
    fn restart_takes_the_given_step_without_an_initial_guess_in_every_method() {
        use crate::solver::Method;
        let y0 = State::from_row_slice(&Y0_LIN);
        for method in Method::ALL {
            let mut st = crate::solver::Integrator::new(method, tol(), Problem::default());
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
    fn stiff_in_rodas4() -> Switching<Dopri5> {
        let mut a = Switching::<Dopri5>::new(tol());
        a.reset(&Stiff, 0.0, State::from_row_slice(&Y0_STIFF));
        while a.t() < 0.2 {
            a.step(&Stiff, 0.2).unwrap();
        }
        assert_eq!(a.active(), Active::Implicit);
        a
    }

    #[test]
    fn restart_keeps_the_implicit_method_on_a_stiff_problem() {
        let mut a = stiff_in_rodas4();
        let (y, h) = (*a.y(), a.h_next());
        // DOPRI5 at RODAS4's step would be far outside its stability region (h·1e6 ≫ 3.25).
        assert!(h * L[0] > 100.0, "h {h}");
        a.restart(&Stiff, 0.2, y, h);
        assert_eq!(a.active(), Active::Implicit);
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
        let before = a.stats();
        let y = *a.y();
        a.reset(&Stiff, 0.2, y);
        assert_eq!(a.active(), Active::Explicit);
        assert_eq!((a.t(), a.t_prev(), *a.y()), (0.2, 0.2, y));
        assert_eq!(a.stats().steps, before.steps);
        assert_eq!(a.stats().method_switches, before.method_switches);
    }
}
