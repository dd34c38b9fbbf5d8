//! The stability map: the largest fixed rk4 step that stays stable and accurate as Ξ goes from
//! 1e3 to 1e-6 (the smallest Ξ the parameter table accepts), against the steps the adaptive methods take (dopri5 is stability-limited, rodas4
//! is not); the behaviour approaching a stop; and a plain integrator on the chattering switch.

use crate::ours;
use crate::scenario::StudyScenario;
use avalanche_simsol::model::Form;
use avalanche_simsol::model::{Axis, Coefficients, Deformation, FD, GD, Jacobian, State, jacobian, rhs};
use avalanche_simsol::scenario::Inputs;
use avalanche_simsol::solver::auto::Problem;
use avalanche_simsol::solver::{Integrator, OdeSystem};
use avalanche_simsol::{Method, Tolerances};
use serde::Serialize;

/// Ξ values of the map.
pub const XIS: [f64; 10] = [1e3, 1e2, 1e1, 1e0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];

/// The map's scenario family: the strong-drag case with Ξ varied.
pub fn family(xi: f64) -> StudyScenario {
    let mut inputs = Inputs::new(Form::Dimensionless);
    let values = [
        ("eps_x", 0.2),
        ("eps_xy", 1.0),
        ("xi", xi),
        ("zeta_deg", 40.0),
        ("phi_deg", 35.0),
        ("delta_front_deg", 30.0),
        ("delta_rear_deg", 30.0),
        ("t_end", 10.0),
        ("output_dt", 0.1),
    ];
    for (k, v) in values {
        inputs.set(k, v).expect("the stability family is valid");
    }
    StudyScenario::new(format!("xi_{xi:e}"), format!("Ξ = {xi:e}"), String::new(), vec![], inputs)
        .expect("the stability family is valid")
}

#[derive(Debug, Clone, Serialize)]
pub struct Row {
    pub xi: f64,
    /// Largest rk4 step (of the halving ladder) that finishes and is within 1e-3 of the
    /// reference; None if none down to the smallest tried.
    pub rk4_h_max: Option<f64>,
    /// Largest rk4 step that finishes at all (stable, maybe inaccurate).
    pub rk4_h_stable: Option<f64>,
    /// What rk4 said at the next larger step.
    pub rk4_failure: String,
    /// Mean step t_end/steps of dopri5, rodas4 and auto at rtol 1e-6 (None if failed).
    pub dopri5_mean_h: Option<f64>,
    pub rodas4_mean_h: Option<f64>,
    pub auto_mean_h: Option<f64>,
    pub dopri5_rhs: u64,
    pub rodas4_rhs: u64,
}

fn rel_err(a: &[[f64; 6]], b: &[[f64; 6]]) -> f64 {
    let mut scale = [0.0f64; 6];
    for r in b {
        for i in 0..6 {
            scale[i] = scale[i].max(r[i].abs());
        }
    }
    let mut e = 0.0f64;
    for (x, y) in a.iter().zip(b) {
        for i in 0..6 {
            if scale[i] > 0.0 {
                e = e.max((x[i] - y[i]).abs() / scale[i]);
            }
        }
    }
    if a.len() != b.len() { f64::INFINITY } else { e }
}

/// The rk4 ladder: 0.2 · 2^-k down to ~1e-6.
pub fn ladder() -> Vec<f64> {
    (0..18).map(|k| 0.2 * 0.5f64.powi(k)).collect()
}

pub fn map_row(sc: &StudyScenario) -> Row {
    // Reference: rodas4 and dop853 at tight tolerance (rodas4 where dop853 is stiff-limited).
    let reference = ours::solve(sc, Method::Rodas4, ours::tolerances(1e-11))
        .or_else(|_| ours::solve(sc, Method::Dop853, ours::tolerances(1e-12)))
        .expect("a reference");
    let mut rk4_h_max = None;
    let mut rk4_h_stable = None;
    let mut failure = String::new();
    for h in ladder() {
        match ours::solve(sc, Method::Rk4, ours::rk4_tolerances(h)) {
            Ok(t) => {
                if rk4_h_stable.is_none() {
                    rk4_h_stable = Some(h);
                }
                if rel_err(&t.y, &reference.y) <= 1e-3 {
                    rk4_h_max = Some(h);
                    break;
                }
            }
            Err(e) => {
                if rk4_h_stable.is_none() {
                    failure = e.chars().take(140).collect();
                }
            }
        }
    }
    let mean = |m: Method| match ours::solve(sc, m, ours::tolerances(1e-6)) {
        Ok(t) if t.steps > 0 => (Some(sc.t_end / t.steps as f64), t.rhs_evals),
        _ => (None, 0),
    };
    let (d, dr) = mean(Method::Dopri5);
    let (r, rr) = mean(Method::Rodas4);
    let (a, _) = mean(Method::Auto);
    Row {
        xi: sc.parameters().tunables.xi,
        rk4_h_max,
        rk4_h_stable,
        rk4_failure: failure,
        dopri5_mean_h: d,
        rodas4_mean_h: r,
        auto_mean_h: a,
        dopri5_rhs: dr,
        rodas4_rhs: rr,
    }
}

/// A plain integrator without the stick mode: k_x chosen by the sign of g' at every evaluation
/// (the naive model), so the RHS jumps whenever g' crosses 0.
struct Plain<'a> {
    c: &'a Coefficients,
}

impl OdeSystem for Plain<'_> {
    fn rhs(&self, y: &State) -> State {
        let m = Deformation {
            x: if y[GD] >= 0.0 { Axis::Extend } else { Axis::Contract },
            y: if y[FD] >= 0.0 { Axis::Extend } else { Axis::Contract },
        };
        rhs(self.c, m, y)
    }
    fn jacobian(&self, y: &State) -> Jacobian {
        let m = Deformation {
            x: if y[GD] >= 0.0 { Axis::Extend } else { Axis::Contract },
            y: if y[FD] >= 0.0 { Axis::Extend } else { Axis::Contract },
        };
        jacobian(self.c, m, y)
    }
}

/// What a plain adaptive integrator (no stick mode, no events) does on the Fig. 4 case after
/// the switch: the time it reaches within a step budget, steps, rejections, smallest h.
#[derive(Debug, Clone, Serialize)]
pub struct Chatter {
    pub method: String,
    pub reached_t: f64,
    pub steps: u64,
    pub rejected: u64,
    pub rhs_evals: u64,
    pub steps_after_switch: u64,
    pub h_last: f64,
    pub outcome: String,
}

pub fn chatter(sc: &StudyScenario, method: Method, budget_steps: u64) -> Chatter {
    let p = sc.parameters();
    let c = Coefficients::new(&p);
    let sys = Plain { c: &c };
    // Start past the series, from our own solution at t = 1 (smooth there).
    let start =
        ours::solve(&sc.until(1.0).expect("a shorter run"), Method::Dop853, ours::tolerances(1e-12)).expect("start");
    let y0 = start.y.last().copied().expect("a row");
    let tol = Tolerances { rtol: 1e-6, atol: 1e-9, ..Tolerances::default() };
    let mut integ = Integrator::new(method, tol, Problem { drag_rate: c.drag_rate(p.u0), stopping: c.u1() <= 0.0 });
    integ.reset(&sys, 1.0, State::from_column_slice(&y0));
    let t_switch = 6.62;
    let mut outcome = "reached t_end".to_string();
    let mut after = 0;
    while integ.t() < sc.t_end {
        if integ.stats().steps >= budget_steps {
            outcome = format!("step budget of {budget_steps} steps used up");
            break;
        }
        if let Err(e) = integ.step(&sys, sc.t_end) {
            outcome = format!("{e}");
            break;
        }
        if integ.t() > t_switch {
            after += 1;
        }
    }
    let st = integ.stats();
    Chatter {
        method: method.name().into(),
        reached_t: integ.t(),
        steps: st.steps,
        rejected: st.rejected,
        rhs_evals: st.rhs_evals,
        steps_after_switch: after,
        h_last: integ.t() - integ.t_prev(),
        outcome,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_member_of_the_family_is_the_fig4_pile_with_its_own_drag() {
        for xi in XIS {
            let s = family(xi);
            let p = &s.scenario.params;
            assert_eq!(p.tunables.xi, xi, "{}", s.name);
            assert_eq!((p.eps_x, p.eps_xy, p.u0), (0.2, 1.0, 0.0), "{}", s.name);
            assert!((p.tunables.zeta.to_degrees() - 40.0).abs() < 1e-12, "{}", s.name);
            assert_eq!((s.t_end, s.output_dt), (10.0, 0.1), "{}", s.name);
        }
    }
}
