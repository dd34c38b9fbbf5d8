//! The error measure and the timing statistics.

use crate::scenario::Reference;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// A solver's output: the six states on the output grid, the events (kind, t), and its work.
#[derive(Debug, Clone, Default)]
pub struct Traj {
    pub y: Vec<[f64; 6]>,
    pub events: Vec<(String, f64)>,
    pub rhs_evals: u64,
    pub jac_evals: u64,
    pub steps: u64,
}

/// Achieved error of a trajectory against the reference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Errors {
    /// max over the six outputs i and the output grid k of |y_ki − r_ki| / max_k |r_ki|.
    pub state: f64,
    /// max over the reference's events of |t − t_ref| (dimensionless time); ∞ if one is missing.
    pub event: f64,
    /// Events the solver reported that the reference does not have.
    pub extra_events: usize,
}

/// The error measure of the study (see [`Errors`]).
pub fn errors(traj: &Traj, r: &Reference) -> Errors {
    let mut scale = [0.0f64; 6];
    for row in &r.y {
        for i in 0..6 {
            scale[i] = scale[i].max(row[i].abs());
        }
    }
    let mut state = 0.0f64;
    if traj.y.len() != r.y.len() {
        state = f64::INFINITY;
    } else {
        for (a, b) in traj.y.iter().zip(&r.y) {
            for i in 0..6 {
                if scale[i] > 0.0 {
                    let e = (a[i] - b[i]).abs() / scale[i];
                    state = if e.is_nan() { f64::INFINITY } else { state.max(e) };
                }
            }
        }
    }
    // Match each reference event to the nearest unused event of the same kind.
    let mut used = vec![false; traj.events.len()];
    let mut event = 0.0f64;
    for (kind, te) in &r.events {
        let best = traj
            .events
            .iter()
            .enumerate()
            .filter(|(j, (k, _))| !used[*j] && k == kind)
            .min_by(|a, b| (a.1.1 - te).abs().total_cmp(&(b.1.1 - te).abs()));
        match best {
            Some((j, (_, t))) => {
                used[j] = true;
                event = event.max((t - te).abs());
            }
            None => event = f64::INFINITY,
        }
    }
    Errors { state, event, extra_events: used.iter().filter(|u| !**u).count() }
}

/// Wall-time statistics of repeated runs [s].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Timing {
    pub median: f64,
    pub min: f64,
    pub max: f64,
    pub p25: f64,
    pub p75: f64,
    pub repeats: usize,
    /// Timed in turns with others ([`timed_in_turns`]): the median over the rounds of this
    /// solve's time over that of the solve with the least median in the same round; NaN else.
    pub to_fastest: f64,
}

impl Timing {
    pub fn of(mut w: Vec<f64>) -> Timing {
        if w.is_empty() {
            return Timing {
                median: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
                p25: f64::NAN,
                p75: f64::NAN,
                repeats: 0,
                to_fastest: f64::NAN,
            };
        }
        w.sort_by(f64::total_cmp);
        let q = |p: f64| {
            let x = p * (w.len() - 1) as f64;
            let (i, f) = (x.floor() as usize, x.fract());
            if i + 1 < w.len() { w[i] * (1.0 - f) + w[i + 1] * f } else { w[i] }
        };
        Timing {
            median: q(0.5),
            min: w[0],
            max: w[w.len() - 1],
            p25: q(0.25),
            p75: q(0.75),
            repeats: w.len(),
            to_fastest: f64::NAN,
        }
    }
}

/// How long to measure: at least `min` repeats, more until about `target_s` of runs, at most
/// `max` (one warm-up run first, not timed, whose result is the one checked).
#[derive(Debug, Clone, Copy)]
pub struct Repeat {
    pub min: usize,
    pub max: usize,
    pub target_s: f64,
}

impl Default for Repeat {
    fn default() -> Self {
        Repeat { min: 5, max: 200, target_s: 0.3 }
    }
}

/// Runs `f` warm, then repeatedly; returns the warm-up's result and the timing.
pub fn timed<T, E>(rep: Repeat, mut f: impl FnMut() -> Result<T, E>) -> (Result<T, E>, Timing) {
    let mut one = timed_in_turns(rep, &mut [&mut f]);
    one.pop().expect("one solve timed")
}

/// As [`timed`] for several solves of one setting, timed in turns: each round runs every solve
/// once, so that a change of the machine's load reaches all of them alike (the ratios between
/// them are the figures to read; [`Timing::to_fastest`] is the ratio of each to the fastest,
/// round by round, when there are several). The rounds are as many as [`timed`] would give their
/// sum. A solve whose warm-up run fails is not repeated: its timing is that run's.
pub fn timed_in_turns<T, E>(rep: Repeat, fs: &mut [&mut dyn FnMut() -> Result<T, E>]) -> Vec<(Result<T, E>, Timing)> {
    let mut firsts = Vec::with_capacity(fs.len());
    let mut walls: Vec<Vec<f64>> = Vec::with_capacity(fs.len());
    for f in fs.iter_mut() {
        let t0 = Instant::now();
        firsts.push(f());
        walls.push(vec![t0.elapsed().as_secs_f64()]);
    }
    let w0: f64 = walls.iter().map(|w| w[0]).sum();
    let rounds = ((fs.len() as f64 * rep.target_s / w0.max(1e-9)) as usize).clamp(rep.min, rep.max);
    let repeated: Vec<usize> = (0..fs.len()).filter(|&k| firsts[k].is_ok()).collect();
    for &k in &repeated {
        walls[k].clear();
    }
    for _ in 0..rounds {
        for &k in &repeated {
            let t = Instant::now();
            let r = fs[k]();
            walls[k].push(t.elapsed().as_secs_f64());
            std::hint::black_box(&r.is_ok());
        }
    }
    let mut timings: Vec<Timing> = walls.iter().map(|w| Timing::of(w.clone())).collect();
    let fastest = repeated.iter().copied().min_by(|&a, &b| timings[a].median.total_cmp(&timings[b].median));
    if let Some(f) = fastest.filter(|_| fs.len() > 1) {
        for &k in &repeated {
            let ratios: Vec<f64> = walls[k].iter().zip(&walls[f]).map(|(a, b)| a / b).collect();
            timings[k].to_fastest = Timing::of(ratios).median;
        }
    }
    firsts.into_iter().zip(timings).collect()
}

/// One point of the study: a solver at one setting on one scenario.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Point {
    pub scenario: String,
    /// e.g. `ours/dopri5`, `scipy/RK45`, `ode_solvers/dopri5`, `diffsol/tsit45`.
    pub solver: String,
    /// `ours` or `peer`.
    pub family: String,
    /// rtol (adaptive) or NaN.
    pub rtol: f64,
    pub atol: f64,
    /// Fixed step (rk4) or NaN.
    pub h: f64,
    /// `ok`, or `failed: why`.
    pub status: String,
    pub err_state: f64,
    pub err_event: f64,
    pub extra_events: usize,
    pub wall: Timing,
    pub rhs_evals: u64,
    pub jac_evals: u64,
    pub steps: u64,
}

impl Point {
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
    /// The setting as text.
    pub fn setting(&self) -> String {
        if self.h.is_finite() { format!("h = {:.0e}", self.h) } else { format!("rtol = {:.0e}", self.rtol) }
    }
}
