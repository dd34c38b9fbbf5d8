//! The floor of a full solve: its right-hand-side evaluations times the cost of one, the cost
//! measured here on the scenario's own coefficients and a state of its run, both chained (each
//! evaluation waits for the one before, as the stages of an explicit step do) and independent
//! (the processor overlaps them: the least an evaluation can cost).

use crate::measure::Timing;
use crate::scenario::StudyScenario;
use avalanche_simsol::Simulation;
use avalanche_simsol::model::{Axis, Coefficients, Deformation, State, rhs};
use avalanche_simsol::solver::Tolerances;
use std::hint::black_box;
use std::time::Instant;

/// Nanoseconds per evaluation (statistics over repeats).
#[derive(Debug, Clone, Copy)]
pub struct RhsCost {
    pub chained_ns: Timing,
    pub independent_ns: Timing,
}

/// Evaluations per timed repeat, and repeats.
const EVALS: usize = 200_000;
const REPEATS: usize = 9;

/// The cost of one evaluation of the right-hand side of `sc` at its state at `t` (both rates
/// extending, the mode of a sliding pile's first phase).
pub fn rhs_cost(sc: &StudyScenario, t: f64) -> Result<RhsCost, String> {
    let opts = avalanche_simsol::Options {
        tol: Tolerances { rtol: 1e-8, atol: 1e-11, ..Tolerances::default() },
        ..Default::default()
    };
    let mut sim = Simulation::new(sc.parameters(), opts).map_err(|e| e.to_string())?;
    sim.advance_to(t).map_err(|e| e.to_string())?;
    let y0 = *sim.state();
    let c = Coefficients::new(&sc.parameters());
    let m = Deformation { x: Axis::Extend, y: Axis::Extend };
    // Chained: the next argument depends on this result (a tiny step keeps it at y0).
    let chained = || {
        let mut y = y0;
        let start = Instant::now();
        for _ in 0..EVALS {
            let f = rhs(black_box(&c), m, &y);
            y = y0 + f * 1e-300;
        }
        black_box(y);
        start.elapsed().as_secs_f64() * 1e9 / EVALS as f64
    };
    // Independent: a batch of arguments known in advance, their results summed.
    let ys: Vec<State> = (0..64).map(|k| y0 * (1.0 + 1e-9 * k as f64)).collect();
    let independent = || {
        let mut acc = State::zeros();
        let start = Instant::now();
        for _ in 0..EVALS / ys.len() {
            for y in &ys {
                acc += rhs(black_box(&c), m, y);
            }
        }
        black_box(acc);
        start.elapsed().as_secs_f64() * 1e9 / (EVALS / ys.len() * ys.len()) as f64
    };
    chained();
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for _ in 0..REPEATS {
        a.push(chained());
        b.push(independent());
    }
    Ok(RhsCost { chained_ns: Timing::of(a), independent_ns: Timing::of(b) })
}
