//! The Rust peers on the same model: the core's right-hand side, series and switching rules
//! (`avalanche_simsol::model::switching`, so the equations and the rules are identical), driven
//! by the peer's integrator with an event loop written here the way a user of that crate would
//! write it: detect a switching function falling through zero at a step end, locate the zero on
//! the peer's own dense output (the core's Illinois), restart in the new mode.

use crate::measure::Traj;
use crate::scenario::StudyScenario;
use avalanche_simsol::model::switching::{self, After, Switch};
use avalanche_simsol::model::{Axis, Coefficients, Deformation, Series, State, rhs};
use avalanche_simsol::solver::events;
use std::cell::Cell;

/// The first armed switch whose function falls over a step from `ya` to `yb`, with its values.
fn fallen(c: &Coefficients, m: Deformation, ya: &State, yb: &State) -> Option<(Switch, f64, f64)> {
    Switch::ALL.into_iter().filter(|&sw| switching::armed(c, sw)).find_map(|sw| {
        let (sa, sb) = (switching::value(c, m, sw, ya), switching::value(c, m, sw, yb));
        events::falls(sa, sb).then_some((sw, sa, sb))
    })
}

/// Called with each accepted step `[ta, tb]` and its dense output; returns true to stop.
pub type OnStep<'a> = dyn FnMut(f64, f64, &dyn Fn(f64) -> State) -> bool + 'a;

/// What a segment integrates: the right-hand side in one deformation mode, and the counter of
/// its evaluations.
pub struct Segment<'a> {
    pub c: &'a Coefficients,
    pub m: Deformation,
    pub counter: &'a Cell<u64>,
}

impl Segment<'_> {
    /// The right-hand side, counted.
    pub fn rhs(&self, y: &State) -> State {
        self.counter.set(self.counter.get() + 1);
        rhs(self.c, self.m, y)
    }
}

/// A peer integrator over one segment: from (t0, y0) in a fixed mode towards t_stop, handing
/// each accepted step's dense output to `on_step`, which returns true to stop (a switch fell in
/// that step). Returns the state at the end of its last step.
pub trait PeerSegment {
    fn name(&self) -> String;
    fn segment(&self, seg: &Segment, t0: f64, y0: State, t_stop: f64, on_step: &mut OnStep) -> Result<State, String>;
}

/// Where the run is: time, state, modes, whether the pile moves.
struct Now {
    t: f64,
    y: State,
    m: Deformation,
    moving: bool,
}

/// The common event loop of the Rust peers: series start, segments, grid outputs, events,
/// slope schedule, deposit.
pub fn solve_peer(sc: &StudyScenario, peer: &dyn PeerSegment, rtol: f64, atol: f64) -> Result<Traj, String> {
    let params = sc.parameters();
    let mut c = Coefficients::new(&params);
    let grid = sc.grid();
    let mut rows: Vec<[f64; 6]> = Vec::with_capacity(grid.len());
    let mut events = Vec::new();
    let counter = Cell::new(0u64);
    let mut now = start(&c, &params, rtol, atol, &grid, &mut rows);
    let mut schedule = sc.slope_schedule.iter().copied().peekable();
    while rows.len() < grid.len() {
        let t_stop = schedule.peek().map_or(sc.t_end, |&(tc, _)| tc);
        while now.moving && now.t < t_stop {
            let seg = Segment { c: &c, m: now.m, counter: &counter };
            run_segment(peer, &seg, &mut now, t_stop, &grid, &mut rows, &mut events)?;
            if events.len() > 2000 {
                return Err("more than 2000 events (chattering)".into());
            }
        }
        if !now.moving {
            while rows.len() < grid.len() && grid[rows.len()] <= t_stop + 1e-12 {
                rows.push(arr(&now.y));
            }
        }
        let Some((tc, zeta)) = schedule.next() else { break };
        now.t = tc;
        let mut p = params;
        p.tunables = sc.tunables_with_slope(zeta);
        c = Coefficients::new(&p);
        if now.moving {
            now.m = switching::modes(&c, &now.y);
        }
    }
    if rows.len() != grid.len() {
        return Err(format!("{} of {} output rows", rows.len(), grid.len()));
    }
    Ok(Traj { y: rows, events, rhs_evals: counter.get(), jac_evals: 0, steps: 0 })
}

/// The start: from rest the core's series up to its hand-over time (the grid rows it covers
/// from it), or at rest for good; with u0 > 0 the modes of the state.
fn start(
    c: &Coefficients,
    params: &avalanche_simsol::Parameters,
    rtol: f64,
    atol: f64,
    grid: &[f64],
    rows: &mut Vec<[f64; 6]>,
) -> Now {
    let y = State::new(0.0, params.u0, 1.0, 0.0, 1.0, 0.0);
    if params.u0 > 0.0 {
        return Now { t: 0.0, y, m: switching::modes(c, &y), moving: true };
    }
    let rest = Deformation { x: Axis::Extend, y: Axis::Extend };
    let Some(s) = Series::new(c, 0.0, 1.0, 1.0, Series::order_for(rtol)) else {
        return Now { t: 0.0, y, m: rest, moving: false };
    };
    let th = s.handover_time(rtol, atol, 0.5);
    while rows.len() < grid.len() && grid[rows.len()] <= th {
        rows.push(arr(&s.eval(grid[rows.len()])));
    }
    Now { t: th, y: s.eval(th), m: s.mode, moving: true }
}

/// One segment in the current mode up to the first switch (applied) or `t_stop`, writing the
/// grid rows it covers.
fn run_segment(
    peer: &dyn PeerSegment,
    seg: &Segment,
    now: &mut Now,
    t_stop: f64,
    grid: &[f64],
    rows: &mut Vec<[f64; 6]>,
    events: &mut Vec<(String, f64)>,
) -> Result<(), String> {
    let (c, m) = (seg.c, seg.m);
    let mut hit: Option<(f64, State, Switch)> = None;
    let mut y_prev = now.y;
    let mut on_step = |ta: f64, tb: f64, dense: &dyn Fn(f64) -> State| -> bool {
        let yb = dense(tb);
        let found = fallen(c, m, &y_prev, &yb);
        let t_end = match found {
            Some((sw, sa, sb)) => events::locate(|t| switching::value(c, m, sw, &dense(t)), ta, sa, tb, sb),
            None => tb,
        };
        while rows.len() < grid.len()
            && grid[rows.len()] <= t_end + 1e-12 * t_end.max(1.0)
            && grid[rows.len()] > ta - 1e-15
        {
            rows.push(arr(&dense(grid[rows.len()].min(tb))));
        }
        y_prev = yb;
        match found {
            Some((sw, ..)) => {
                hit = Some((t_end, dense(t_end), sw));
                true
            }
            None => false,
        }
    };
    let y_end = peer.segment(seg, now.t, now.y, t_stop, &mut on_step)?;
    match hit {
        None => {
            now.t = t_stop;
            now.y = y_end;
        }
        Some((te, mut ye, sw)) => {
            now.t = te;
            match switching::apply(c, m, sw, &mut ye) {
                After::Moving(to) => {
                    let kind = if sw == Switch::X { "x_switch" } else { "y_switch" };
                    events.push((kind.to_string(), te));
                    now.m = to;
                }
                After::Deposit => {
                    events.push(("deposit".to_string(), te));
                    now.moving = false;
                }
            }
            now.y = ye;
        }
    }
    Ok(())
}

fn arr(v: &State) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

// ------------------------------------------------------------------------------------------
// ode_solvers
// ------------------------------------------------------------------------------------------

/// `ode_solvers::Dopri5` with its continuous output model (the crate's interpolant between steps;
/// its Dop853 has none, its dense output is read on a fixed grid only, so it is not in the full
/// solves).
pub struct OdeSolversDopri5 {
    pub rtol: f64,
    pub atol: f64,
}

type OVec = ode_solvers::SVector<f64, 6>;

struct OsSystem<'a, 'b> {
    seg: &'a Segment<'b>,
    /// Called at each step end with y: returns true to stop.
    stop: &'a mut dyn FnMut(&OVec) -> bool,
}

impl ode_solvers::System<f64, OVec> for OsSystem<'_, '_> {
    fn system(&self, _t: f64, y: &OVec, dy: &mut OVec) {
        let r = self.seg.rhs(&State::from_column_slice(y.as_slice()));
        dy.copy_from_slice(r.as_slice());
    }
    fn solout(&mut self, _t: f64, y: &OVec, _dy: &OVec) -> bool {
        (self.stop)(y)
    }
}

impl PeerSegment for OdeSolversDopri5 {
    fn name(&self) -> String {
        "ode_solvers/dopri5".into()
    }
    fn segment(&self, seg: &Segment, t0: f64, y0: State, t_stop: f64, on_step: &mut OnStep) -> Result<State, String> {
        // solout sees only the step end; the switches are checked there against the previous step
        // end, and the step's dense output is taken from the continuous output model afterwards.
        let mut y_prev = y0;
        let mut stop = |y: &OVec| -> bool {
            let y = State::from_column_slice(y.as_slice());
            let f = fallen(seg.c, seg.m, &y_prev, &y).is_some();
            y_prev = y;
            f
        };
        let sys = OsSystem { seg, stop: &mut stop };
        let y0v = OVec::from_column_slice(y0.as_slice());
        let mut solver = ode_solvers::Dopri5::new(sys, t0, t_stop, t_stop - t0, y0v, self.rtol, self.atol);
        let mut model = ode_solvers::continuous_output_model::ContinuousOutputModel::default();
        solver.integrate_with_continuous_output_model(&mut model).map_err(|e| format!("ode_solvers: {e}"))?;
        // x_out holds the step ends (the continuous mode does not store the initial point).
        let mut xs = vec![t0];
        xs.extend(solver.x_out().iter().copied());
        let y_end = solver.y_out().last().map_or(y0, |v| State::from_column_slice(v.as_slice()));
        drop(solver);
        let dense = |t: f64| -> State { model.evaluate(t).map_or(y_end, |v| State::from_column_slice(v.as_slice())) };
        for w in xs.windows(2) {
            if on_step(w[0], w[1], &dense) {
                break;
            }
        }
        Ok(y_end)
    }
}
