//! One smooth piece of a run (a step's dense output, the early-time series, the closed form,
//! rest): its state at any time in it.

use super::Mode;
use crate::model::{Series, State, UC, XC, centre_closed_form};
use crate::solver::DenseStep;

/// How a [`Piece`] gives its state: a trajectory holds one per step, so the common kind, a step's
/// dense output, is its coefficients alone, and the early-time series (one piece of a run, with
/// its 25 Taylor coefficients per component) is kept on the heap.
#[derive(Debug, Clone, PartialEq)]
#[expect(
    clippy::large_enum_variant,
    reason = "the dense step is the common piece; boxing it would cost an allocation a step"
)]
pub(super) enum Eval {
    Constant(State),
    Series { series: Box<Series>, t0: f64 },
    Closed { a: f64, k: f64, t0: f64, x0: f64, u0: f64, y: State },
    Dense(DenseStep),
}

/// One smooth piece `[t0, t1]` of a run (see [`Simulation::push_piece`]): its state at any time
/// in it, and its modes.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub t0: f64,
    pub t1: f64,
    pub(super) eval: Eval,
    pub mode: Mode,
    pub mode_y: Mode,
}

impl Piece {
    /// The state at `t` in `[t0, t1]`.
    pub fn state(&self, t: f64) -> State {
        match &self.eval {
            Eval::Constant(y) => *y,
            Eval::Series { series, t0 } => series.eval(t - t0),
            Eval::Closed { a, k, t0, x0, u0, y } => {
                let (x, u) = centre_closed_form(*a, *k, *x0, *u0, t - t0);
                let mut y = *y;
                y[XC] = x;
                y[UC] = u;
                y
            }
            Eval::Dense(step) => {
                if t == step.t() {
                    *step.y()
                } else {
                    step.dense(t)
                }
            }
        }
    }
}
