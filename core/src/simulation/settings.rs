//! What a run is asked for besides its parameters: the model and the integration options.

use super::DEFAULT_MAX_STEPS;
use crate::model::{ParamId, ParameterError, SERIES_ORDER, Series};
use crate::solver::{Method, Tolerances};
use serde::{Deserialize, Serialize};

/// Which model a scene asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// The similarity solution: centre of mass and both spreads (six states).
    #[default]
    Spreading,
    /// The classical Voellmy point mass: the centre only, spreads frozen (closed form).
    Rigid,
}

/// Numerical options.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Options {
    pub method: Method,
    pub tol: Tolerances,
    pub model: Model,
    /// Most integrator steps one call of [`Simulation::advance_to_with`] may take.
    pub max_steps: u64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dopri5,
            tol: Tolerances::default(),
            model: Model::Spreading,
            max_steps: DEFAULT_MAX_STEPS,
        }
    }
}

impl Options {
    /// The order of the early-time series of a run with these options: by the tolerance
    /// ([`Series::order_for`], measured with DOPRI5) for DOPRI5 and `auto`, the highest for the
    /// others, whose steps make every step the series saves count (Fig. 4 at rtol 1e-5, DOP853:
    /// 239 right-hand sides with the series of order 12, 195 with order 24; at 1e-6, RODAS4:
    /// 328 k instructions with order 16, 318 k with 24, strong drag 217 k and 207 k; rk4's fixed
    /// steps alike).
    pub fn series_order(&self) -> usize {
        match self.method {
            Method::Dopri5 | Method::Auto => Series::order_for(self.tol.rtol),
            Method::Dop853 | Method::Rodas4 | Method::Rk4 => SERIES_ORDER,
        }
    }

    /// Checks every option against the parameter table (atol > 0: a component can be exactly 0
    /// for good, g' while the pile sticks, and a pure relative scale would divide by zero there).
    pub fn validate(&self) -> Result<(), ParameterError> {
        let t = &self.tol;
        ParamId::Rtol.spec().check(t.rtol)?;
        ParamId::Atol.spec().check(t.atol)?;
        ParamId::Rk4Step.spec().check(t.h_fixed)?;
        ParamId::HMax.spec().check(t.h_max)?;
        ParamId::MaxSteps.spec().check(self.max_steps as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_out_of_range_name_their_parameter_and_value() {
        assert_eq!(Options::default().validate(), Ok(()));
        let bad = |o: Options| o.validate().unwrap_err();
        let d = Options::default();
        let tol = |rtol: f64, atol: f64| Tolerances { rtol, atol, ..d.tol };
        assert_eq!(
            bad(Options { tol: tol(0.0, d.tol.atol), ..d }),
            ParameterError::Range { id: ParamId::Rtol, value: 0.0 }
        );
        assert!(matches!(
            bad(Options { tol: tol(f64::NAN, d.tol.atol), ..d }),
            ParameterError::Range { id: ParamId::Rtol, .. }
        ));
        assert_eq!(
            bad(Options { tol: tol(d.tol.rtol, -1.0), ..d }),
            ParameterError::Range { id: ParamId::Atol, value: -1.0 }
        );
        assert_eq!(bad(Options { max_steps: 0, ..d }), ParameterError::Range { id: ParamId::MaxSteps, value: 0.0 });
    }

    #[test]
    fn dopri5_and_auto_runs_take_the_tolerances_order_of_series_the_others_the_highest() {
        for rtol in [1e-3, 1e-6, 1e-8, 1e-11] {
            for method in Method::ALL {
                let o = Options {
                    method,
                    tol: Tolerances { rtol, atol: 1e-3 * rtol, ..Tolerances::default() },
                    ..Options::default()
                };
                let by_tolerance = matches!(method, Method::Dopri5 | Method::Auto);
                let expect = if by_tolerance { Series::order_for(rtol) } else { SERIES_ORDER };
                assert_eq!(o.series_order(), expect, "{method} at rtol {rtol:e}");
            }
        }
    }
}
