//! The Rust peers on the same model: the core's right-hand side, series and switch rules (so the
//! equations are identical), driven by the peer's integrator with an event loop written here the
//! way a user of that crate would write it: detect a switching function falling through zero at
//! a step end, locate the zero on the peer's own dense output (Illinois), restart in the new mode.

use crate::measure::Traj;
use crate::scenario::StudyScenario;
use avalanche_simsol::model::{
    Axis, Coefficients, Deformation, F, FD, G, GD, Series, State, UC, decide, jacobian, rhs, x_switch, y_switch,
};
use avalanche_simsol::simulation::U_STOP;
use std::cell::Cell;

/// The switching functions in the current modes; each fires when it falls from > 0 to ≤ 0.
/// Index: 0 x (extend: g', contract: −g', stick: −a), 1 x-stick p, 2 y (as x), 3 y-stick p,
/// 4 stop (u_c − U_STOP, only when A ≤ C).
pub fn switches(c: &Coefficients, m: Deformation, y: &State) -> [f64; 5] {
    let off = f64::INFINITY;
    let (xa, xp) = match m.x {
        Axis::Extend => (y[GD], off),
        Axis::Contract => (-y[GD], off),
        Axis::Stick => {
            let (a, p) = x_switch(c, y[G], y[F]);
            (-a, p)
        }
    };
    let (ya, yp) = match m.y {
        Axis::Extend => (y[FD], off),
        Axis::Contract => (-y[FD], off),
        Axis::Stick => {
            let (a, p) = y_switch(c, m.x, y[G], y[F]);
            (-a, p)
        }
    };
    let stop = if c.u1() > 0.0 { off } else { y[UC] - U_STOP };
    [xa, xp, ya, yp, stop]
}

/// Index of the first switch that falls over a step from s0 to s1, if any.
pub fn fallen(s0: &[f64; 5], s1: &[f64; 5]) -> Option<usize> {
    (0..5).find(|&j| s0[j] > 0.0 && s1[j] <= 0.0)
}

/// Illinois on `s(t)` over [ta, tb] with s(ta) > 0 ≥ s(tb): the first zero, to rounding.
pub fn locate(mut s: impl FnMut(f64) -> f64, mut ta: f64, mut sa: f64, mut tb: f64, mut sb: f64) -> f64 {
    let mut side = 0;
    for _ in 0..100 {
        if (tb - ta).abs() <= 4.0 * f64::EPSILON * tb.abs().max(1.0) {
            break;
        }
        let tc = ((ta * sb - tb * sa) / (sb - sa)).clamp(ta, tb);
        let tc = if tc <= ta || tc >= tb { 0.5 * (ta + tb) } else { tc };
        let sc = s(tc);
        if sc > 0.0 {
            ta = tc;
            sa = sc;
            if side == -1 {
                sb *= 0.5;
            }
            side = -1;
        } else {
            tb = tc;
            sb = sc;
            if side == 1 {
                sa *= 0.5;
            }
            side = 1;
        }
    }
    tb
}

/// What happens at a located switch `j` at state `y`: the new modes (and rates zeroed), or a
/// deposit (None).
pub fn apply_switch(c: &Coefficients, m: &mut Deformation, j: usize, y: &mut State) -> Option<&'static str> {
    match j {
        0 | 1 => {
            if m.x == Axis::Stick {
                m.x = if j == 0 { Axis::Extend } else { Axis::Contract };
            } else {
                y[GD] = 0.0;
                let (a, p) = x_switch(c, y[G], y[F]);
                m.x = decide(a, p);
            }
            Some("x_switch")
        }
        2 | 3 => {
            if m.y == Axis::Stick {
                m.y = if j == 2 { Axis::Extend } else { Axis::Contract };
            } else {
                y[FD] = 0.0;
                let (a, p) = y_switch(c, m.x, y[G], y[F]);
                m.y = decide(a, p);
            }
            Some("y_switch")
        }
        _ => {
            y[UC] = 0.0;
            y[GD] = 0.0;
            y[FD] = 0.0;
            None
        }
    }
}

/// Modes for axes whose rate is 0 (start, or re-anchoring after a slope change).
pub fn decide_modes(c: &Coefficients, m: &mut Deformation, y: &State) {
    if y[GD] == 0.0 {
        let (a, p) = x_switch(c, y[G], y[F]);
        m.x = decide(a, p);
    } else if m.x == Axis::Stick {
        m.x = if y[GD] > 0.0 { Axis::Extend } else { Axis::Contract };
    }
    if y[FD] == 0.0 {
        let (a, p) = y_switch(c, m.x, y[G], y[F]);
        m.y = decide(a, p);
    }
}

/// A peer integrator over one segment: from (t0, y0) in a fixed mode until a switch falls at a
/// step end or t_stop is reached; it hands each accepted step's dense output to `on_step`,
/// which returns true to stop (a switch fell in that step).
/// Called with each accepted step `[ta, tb]` and its dense output; returns true to stop.
pub type OnStep<'a> = dyn FnMut(f64, f64, &dyn Fn(f64) -> State) -> bool + 'a;

pub trait PeerSegment {
    fn name(&self) -> String;
    #[allow(clippy::too_many_arguments)]
    fn segment(
        &self,
        c: &Coefficients,
        m: Deformation,
        t0: f64,
        y0: State,
        t_stop: f64,
        counter: &Cell<u64>,
        on_step: &mut OnStep,
    ) -> Result<(), String>;
}

/// The common event loop of the Rust peers: series start, segments, grid outputs, events,
/// slope schedule, deposit.
pub fn solve_peer(sc: &StudyScenario, peer: &dyn PeerSegment, rtol: f64, atol: f64) -> Result<Traj, String> {
    let _ = (rtol, atol);
    let params = sc.parameters();
    let mut c = Coefficients::new(&params);
    let grid = sc.grid();
    let mut rows: Vec<[f64; 6]> = Vec::with_capacity(grid.len());
    let mut events = Vec::new();
    let counter = Cell::new(0u64);
    let mut y = State::new(0.0, params.u0, 1.0, 0.0, 1.0, 0.0);
    let mut t = 0.0;
    let mut m = Deformation { x: Axis::Extend, y: Axis::Extend };
    let mut moving = true;
    if params.u0 == 0.0 {
        match Series::new(&c, 0.0, 1.0, 1.0) {
            Some(s) => {
                let th = s.handover_time(rtol, atol, 0.5);
                m = s.mode;
                while rows.len() < grid.len() && grid[rows.len()] <= th {
                    let v = s.eval(grid[rows.len()]);
                    rows.push(arr(&v));
                }
                y = s.eval(th);
                t = th;
            }
            None => moving = false,
        }
    } else {
        decide_modes(&c, &mut m, &y);
    }
    let mut schedule = sc.slope_schedule.iter().copied().peekable();
    let mut n_events = 0usize;
    while rows.len() < grid.len() {
        let t_stop = schedule.peek().map_or(sc.t_end, |&(tc, _)| tc);
        while moving && t < t_stop {
            let mut hit: Option<(f64, State, usize)> = None;
            {
                let mut s_prev = switches(&c, m, &y);
                let mut on_step = |ta: f64, tb: f64, dense: &dyn Fn(f64) -> State| -> bool {
                    let yb = dense(tb);
                    let sb = switches(&c, m, &yb);
                    let (t_end, j) = match fallen(&s_prev, &sb) {
                        Some(j) => {
                            let sa = s_prev[j];
                            let te = locate(|tt| switches(&c, m, &dense(tt))[j], ta, sa, tb, sb[j]);
                            (te, Some(j))
                        }
                        None => (tb, None),
                    };
                    while rows.len() < grid.len()
                        && grid[rows.len()] <= t_end + 1e-12 * t_end.max(1.0)
                        && grid[rows.len()] > ta - 1e-15
                    {
                        let tg = grid[rows.len()].min(tb);
                        rows.push(arr(&dense(tg)));
                    }
                    s_prev = sb;
                    if let Some(j) = j {
                        hit = Some((t_end, dense(t_end), j));
                        return true;
                    }
                    false
                };
                peer.segment(&c, m, t, y, t_stop, &counter, &mut on_step)?;
            }
            match hit {
                None => {
                    t = t_stop;
                    // the segment ends exactly at t_stop: its last dense value is the state
                    // (stored by the driver through the last row when t_stop is on the grid)
                    y = LAST.with(|l| l.get());
                }
                Some((te, mut ye, j)) => {
                    n_events += 1;
                    if n_events > 2000 {
                        return Err("more than 2000 events (chattering)".into());
                    }
                    t = te;
                    match apply_switch(&c, &mut m, j, &mut ye) {
                        Some(kind) => events.push((kind.to_string(), te)),
                        None => {
                            events.push(("deposit".to_string(), te));
                            moving = false;
                        }
                    }
                    y = ye;
                }
            }
        }
        if !moving {
            while rows.len() < grid.len() && grid[rows.len()] <= t_stop + 1e-12 {
                rows.push(arr(&y));
            }
        }
        match schedule.next() {
            Some((tc, zeta)) => {
                t = tc;
                let mut p = params;
                p.tunables = sc.tunables_with_slope(zeta);
                c = Coefficients::new(&p);
                if moving {
                    decide_modes(&c, &mut m, &y);
                }
            }
            None => break,
        }
    }
    if rows.len() != grid.len() {
        return Err(format!("{} of {} output rows", rows.len(), grid.len()));
    }
    Ok(Traj { y: rows, events, rhs_evals: counter.get(), jac_evals: 0, steps: 0 })
}

thread_local! {
    /// The last state a segment reached (set by each peer at the end of a segment).
    pub static LAST: Cell<State> = Cell::new(State::zeros());
}

fn arr(v: &State) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

// ------------------------------------------------------------------------------------------
// ode_solvers
// ------------------------------------------------------------------------------------------

/// `ode_solvers::Dopri5` with its continuous output model (the crate's dense output; its Dop853
/// has none, so it is not in the study).
pub struct OdeSolversDopri5 {
    pub rtol: f64,
    pub atol: f64,
}

type OVec = ode_solvers::SVector<f64, 6>;

struct OsSystem<'a, 'b> {
    c: &'a Coefficients,
    m: Deformation,
    counter: &'a Cell<u64>,
    /// Called at each step end with (t, y): returns true to stop.
    stop: &'a mut dyn FnMut(f64, &OVec) -> bool,
    _p: std::marker::PhantomData<&'b ()>,
}

impl ode_solvers::System<f64, OVec> for OsSystem<'_, '_> {
    fn system(&self, _t: f64, y: &OVec, dy: &mut OVec) {
        self.counter.set(self.counter.get() + 1);
        let s = State::from_column_slice(y.as_slice());
        let r = rhs(self.c, self.m, &s);
        dy.copy_from_slice(r.as_slice());
    }
    fn solout(&mut self, t: f64, y: &OVec, _dy: &OVec) -> bool {
        (self.stop)(t, y)
    }
}

impl PeerSegment for OdeSolversDopri5 {
    fn name(&self) -> String {
        "ode_solvers/dopri5".into()
    }
    fn segment(
        &self,
        c: &Coefficients,
        m: Deformation,
        t0: f64,
        y0: State,
        t_stop: f64,
        counter: &Cell<u64>,
        on_step: &mut OnStep,
    ) -> Result<(), String> {
        // solout sees only the step end; the switches are checked there with the previous step
        // end, and the step's dense output is taken from the continuous output model afterwards.
        let fell = Cell::new(false);
        let mut s_prev = switches(c, m, &y0);
        let mut stop = |_t: f64, y: &OVec| -> bool {
            let s = switches(c, m, &State::from_column_slice(y.as_slice()));
            let f = fallen(&s_prev, &s).is_some();
            s_prev = s;
            if f {
                fell.set(true);
            }
            f
        };
        let sys = OsSystem { c, m, counter, stop: &mut stop, _p: std::marker::PhantomData };
        let mut solver = ode_solvers::Dopri5::new(
            sys,
            t0,
            t_stop,
            t_stop - t0,
            OVec::from_column_slice(y0.as_slice()),
            self.rtol,
            self.atol,
        );
        let mut model = ode_solvers::continuous_output_model::ContinuousOutputModel::default();
        solver.integrate_with_continuous_output_model(&mut model).map_err(|e| format!("ode_solvers: {e}"))?;
        // x_out holds the step ends (the continuous mode does not store the initial point).
        let mut xs = vec![t0];
        xs.extend(solver.x_out().iter().copied());
        let mut ys = vec![OVec::from_column_slice(y0.as_slice())];
        ys.extend(solver.y_out().iter().cloned());
        drop(solver);
        let dense = |t: f64| -> State {
            match model.evaluate(t) {
                Some(v) => State::from_column_slice(v.as_slice()),
                None => State::from_column_slice(ys.last().expect("a step").as_slice()),
            }
        };
        for w in xs.windows(2) {
            if on_step(w[0], w[1], &dense) {
                return Ok(());
            }
        }
        let _ = fell.get();
        LAST.with(|l| l.set(State::from_column_slice(ys.last().expect("a step").as_slice())));
        Ok(())
    }
}

/// The analytic Jacobian (for the implicit peers).
pub fn jac(c: &Coefficients, m: Deformation, y: &State) -> avalanche_simsol::model::Jacobian {
    jacobian(c, m, y)
}
