//! The bare steppers against ode_solvers' on identical work: the Fig. 4 case from t = 0.1 (the
//! early-time series' state there, in its mode) to t = 6 in that one mode (no events, no output
//! grid, no simulation around the stepper), the same right-hand side, the same tolerances. Ours
//! keeps its dense output and the check that it holds the tolerance between the step's ends
//! (DOP853); ode_solvers' Dop853 has no dense output. Timed in turns, ours and theirs.

use crate::measure::Timing;
use crate::ours;
use crate::scenario::StudyScenario;
use avalanche_simsol::model::{self, Coefficients, Deformation, Jacobian, SERIES_ORDER, Series, State};
use avalanche_simsol::solver::dop853::Dop853;
use avalanche_simsol::solver::dopri5::Dopri5;
use avalanche_simsol::solver::{OdeSystem, Stepper};
use std::cell::Cell;
use std::hint::black_box;
use std::time::Instant;

/// The span of the bare solve.
pub const T0: f64 = 0.1;
pub const T1: f64 = 6.0;

struct Sys<'a> {
    c: &'a Coefficients,
    m: Deformation,
}

impl OdeSystem for Sys<'_> {
    #[inline]
    fn rhs(&self, y: &State) -> State {
        model::rhs(self.c, self.m, y)
    }
    fn jacobian(&self, y: &State) -> Jacobian {
        model::jacobian(self.c, self.m, y)
    }
    fn stiffness(&self, y: &State) -> f64 {
        model::stiffness(self.c, self.m, y)
    }
    const POSITIVE: [bool; 6] = model::POSITIVE;
}

type OVec = ode_solvers::SVector<f64, 6>;

struct Theirs<'a> {
    sys: Sys<'a>,
    evals: &'a Cell<u64>,
}

impl ode_solvers::System<f64, OVec> for Theirs<'_> {
    fn system(&self, _t: f64, y: &OVec, dy: &mut OVec) {
        self.evals.set(self.evals.get() + 1);
        let r = self.sys.rhs(&State::from_column_slice(y.as_slice()));
        dy.copy_from_slice(r.as_slice());
    }
}

/// The work of one solve: RHS evaluations, accepted steps, the end state's first component.
type Work = (u64, u64, f64);

fn ours_solve<M: Stepper>(c: &Coefficients, m: Deformation, y0: State, rtol: f64) -> Result<Work, String> {
    let sys = Sys { c, m };
    let mut s = M::new(ours::tolerances(rtol));
    s.reset(&sys, T0, y0);
    while s.t() < T1 {
        s.step(&sys, T1).map_err(|e| e.to_string())?;
    }
    let st = s.stats();
    Ok((st.rhs_evals, st.steps, s.y()[0]))
}

fn theirs_solve(c: &Coefficients, m: Deformation, y0: State, rtol: f64, dop853: bool) -> Result<Work, String> {
    let evals = Cell::new(0);
    let sys = Theirs { sys: Sys { c, m }, evals: &evals };
    let y = OVec::from_column_slice(y0.as_slice());
    let atol = ours::ATOL_FACTOR * rtol;
    let (steps, last) = if dop853 {
        let mut s = ode_solvers::Dop853::new(sys, T0, T1, T1 - T0, y, rtol, atol);
        let st = s.integrate().map_err(|e| e.to_string())?;
        (st.accepted_steps as u64, s.y_out().last().map_or(f64::NAN, |v| v[0]))
    } else {
        let mut s = ode_solvers::Dopri5::new(sys, T0, T1, T1 - T0, y, rtol, atol);
        let st = s.integrate().map_err(|e| e.to_string())?;
        (st.accepted_steps as u64, s.y_out().last().map_or(f64::NAN, |v| v[0]))
    };
    Ok((evals.get(), steps, last))
}

/// One method at one tolerance: theirs / ours per round (> 1: ours is faster).
#[derive(Debug, Clone)]
pub struct Row {
    pub method: &'static str,
    pub rtol: f64,
    pub ratio: Timing,
    /// Seconds per solve: the minimum over the rounds of each side.
    pub ours_s: f64,
    pub theirs_s: f64,
    pub ours: Work,
    pub theirs: Work,
}

const ROUNDS: usize = 7;

/// Seconds per solve of `f`, over a batch of about 10 ms.
fn per_solve(mut f: impl FnMut() -> Result<Work, String>) -> f64 {
    let start = Instant::now();
    let mut n = 0u32;
    while n == 0 || start.elapsed().as_secs_f64() < 0.01 {
        black_box(f().ok());
        n += 1;
    }
    start.elapsed().as_secs_f64() / n as f64
}

/// Both methods at every tolerance on `sc`'s start (the Fig. 4 case).
pub fn compare(sc: &StudyScenario, rtols: &[f64]) -> Result<Vec<Row>, String> {
    let p = sc.parameters();
    let c = Coefficients::new(&p);
    let series = Series::new(&c, 0.0, 1.0, 1.0, SERIES_ORDER).ok_or("the pile does not start from rest")?;
    let (y0, m) = (series.eval(T0), series.mode);
    let mut rows = Vec::new();
    for (name, dop853) in [("dopri5", false), ("dop853", true)] {
        for &rtol in rtols {
            let ours =
                || if dop853 { ours_solve::<Dop853>(&c, m, y0, rtol) } else { ours_solve::<Dopri5>(&c, m, y0, rtol) };
            let theirs = || theirs_solve(&c, m, y0, rtol, dop853);
            let (wo, wt) = (ours()?, theirs()?);
            let (mut ratios, mut to, mut tt) = (Vec::new(), Vec::new(), Vec::new());
            for round in 0..ROUNDS {
                let (a, b) = if round % 2 == 0 {
                    let a = per_solve(ours);
                    (a, per_solve(theirs))
                } else {
                    let b = per_solve(theirs);
                    (per_solve(ours), b)
                };
                ratios.push(b / a);
                to.push(a);
                tt.push(b);
            }
            rows.push(Row {
                method: name,
                rtol,
                ratio: Timing::of(ratios),
                ours_s: Timing::of(to).min,
                theirs_s: Timing::of(tt).min,
                ours: wo,
                theirs: wt,
            });
        }
    }
    Ok(rows)
}

/// The markdown section.
pub fn section(rows: &[Row]) -> String {
    use std::fmt::Write as _;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "The Fig. 4 case from t = {T0} (the early-time series' state, in its mode) to t = {T1} in that one mode: the bare stepper (`step` until t = {T1}; no events, no output grid), the same right-hand side and tolerances (atol = 1e-3 · rtol) for both. Both form the dense output on every step (ode_solvers' `Dop853::new` has `OutputType::Dense`: its 12 stages and 3 more a step); ours also checks, with one evaluation more, that it holds the tolerance inside the step. {ROUNDS} rounds in turns, each a batch of about 10 ms per side; **ratio = ode_solvers / ours** (> 1: ours is faster): of the two sides' fastest rounds (the least each costs, which other work on the machine can only raise), and the median and minimum of the rounds' ratios.\n"
    );
    let _ = writeln!(
        md,
        "| method | rtol | ours (fastest round) | ode_solvers (fastest round) | ratio of the fastest | ratio per round: median | min | RHS ours / theirs | steps ours / theirs |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        let _ = writeln!(
            md,
            "| {} | {:.0e} | {} | {} | **{:.2}** | {:.2} | {:.2} | {} / {} | {} / {} |",
            r.method,
            r.rtol,
            crate::report::fmt_time(r.ours_s),
            crate::report::fmt_time(r.theirs_s),
            r.theirs_s / r.ours_s,
            r.ratio.median,
            r.ratio.min,
            r.ours.0,
            r.theirs.0,
            r.ours.1,
            r.theirs.1
        );
    }
    md
}
