//! Our methods, called the way a user calls them: `Simulation::new_with`, `advance_to_with` at
//! every output time, `set_tunables` at a slope change.

use crate::measure::Traj;
use crate::scenario::StudyScenario;
use avalanche_simsol::simulation::{Event, EventKind};
use avalanche_simsol::{Method, Options, Simulation, Tolerances};

/// The kind name of an event as the references write it (None: not compared).
pub fn kind_name(e: &Event) -> Option<&'static str> {
    match e.kind {
        EventKind::XSwitch { .. } => Some("x_switch"),
        EventKind::YSwitch { .. } => Some("y_switch"),
        EventKind::Deposit => Some("deposit"),
        _ => None,
    }
}

/// One full solve of `sc` with `method` and `tol`.
pub fn solve(sc: &StudyScenario, method: Method, tol: Tolerances) -> Result<Traj, String> {
    let opts = Options { method, tol, ..Options::default() };
    let mut events: Vec<(String, f64)> = Vec::new();
    let mut on_event = |e: &Event| {
        if let Some(k) = kind_name(e) {
            events.push((k.to_string(), e.t));
        }
    };
    let mut sim = Simulation::new_with(sc.parameters(), opts, &mut on_event).map_err(|e| e.to_string())?;
    let grid = sc.grid();
    let mut y = Vec::with_capacity(grid.len());
    let mut changes = sc.slope_schedule.iter().peekable();
    for &t in &grid {
        while let Some(&&(tc, zeta)) = changes.peek() {
            if tc > t {
                break;
            }
            sim.advance_to_with(tc, &mut on_event).map_err(|e| e.to_string())?;
            sim.set_tunables_with(sc.tunables_with_slope(zeta), &mut on_event).map_err(|e| e.to_string())?;
            changes.next();
        }
        sim.advance_to_with(t, &mut on_event).map_err(|e| e.to_string())?;
        let s = sim.state();
        y.push([s[0], s[1], s[2], s[3], s[4], s[5]]);
    }
    let st = sim.stats();
    Ok(Traj { y, events, rhs_evals: st.rhs_evals, jac_evals: st.jac_evals, steps: st.steps })
}

/// The tolerance sweep of the adaptive methods (rtol; atol = ATOL_FACTOR · rtol).
pub const RTOLS: [f64; 10] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12];
/// atol = ATOL_FACTOR · rtol for every adaptive method of the study, ours and the peers'.
pub const ATOL_FACTOR: f64 = 1e-3;
/// The fixed steps of rk4 (dimensionless time).
pub const RK4_STEPS: [f64; 8] = [0.1, 0.05, 0.02, 0.01, 5e-3, 2e-3, 1e-3, 5e-4];

pub fn tolerances(rtol: f64) -> Tolerances {
    Tolerances { rtol, atol: ATOL_FACTOR * rtol, ..Tolerances::default() }
}

/// rk4 at the fixed step `h`, its per-step error check at the loosest relative tolerance the
/// parameter table accepts (0.1): the study measures what the fixed step itself achieves.
pub fn rk4_tolerances(h: f64) -> Tolerances {
    Tolerances { h_fixed: h, rtol: 0.1, atol: 1e-4, ..Tolerances::default() }
}
