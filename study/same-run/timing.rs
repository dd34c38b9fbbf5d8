//! The study's full solves, timed, as a program built against any revision of the library: the
//! study builds it twice (against this tree and against the baseline commit, each in its own
//! directory under target/, see `scripts/study.sh`) and sends both the same jobs in turns, so that
//! the comparison with the baseline is measured in one run on one machine.
//!
//! It uses only the API both revisions have: `Parameters::from_dimensionless` with the inputs
//! spelled out, `Simulation::new`, `advance_to` on the output grid, `set_tunables` at a slope
//! change, `stats()`.
//!
//! Protocol: one job a line on stdin, one answer a line on stdout.
//! `full METHOD RTOL ATOL EPS_X EPS_XY XI ZETA PHI FRONT REAR U0 T_END OUTPUT_DT SCHEDULE BATCHES`
//! (angles in degrees, XI `inf` for no drag, SCHEDULE `-` or `t:zeta,t:zeta`) answers
//! `ok MEDIAN_S MIN_S RHS STEPS` (seconds per full solve: the median and minimum over BATCHES
//! batches of about 20 ms each) or `failed MESSAGE`. With BATCHES 0 it solves once, untimed (for
//! counting instructions under callgrind: the difference of a run with the job twice and once).

use avalanche_simsol::model::DimensionlessInputs;
use avalanche_simsol::simulation::Simulation;
use avalanche_simsol::{Method, Options, Parameters, Tolerances, Tunables};
use std::hint::black_box;
use std::io::{BufRead, Write};
use std::time::Instant;

struct Job {
    params: Parameters,
    opts: Options,
    t_end: f64,
    output_dt: f64,
    schedule: Vec<(f64, f64)>,
    batches: usize,
}

fn number(s: &str) -> Result<f64, String> {
    if s == "inf" { Ok(f64::INFINITY) } else { s.parse().map_err(|e| format!("{s}: {e}")) }
}

fn parse(line: &str) -> Result<Job, String> {
    let w: Vec<&str> = line.split_whitespace().collect();
    if w.len() != 16 || w[0] != "full" {
        return Err(format!("expected 16 words starting with full, got {line:?}"));
    }
    let method = Method::from_name(w[1]).ok_or_else(|| format!("no method {}", w[1]))?;
    let n: Vec<f64> = w[2..14].iter().map(|s| number(s)).collect::<Result<_, _>>()?;
    let d = DimensionlessInputs {
        eps_x: n[2],
        eps_xy: n[3],
        xi: n[4],
        zeta: n[5].to_radians(),
        phi: n[6].to_radians(),
        delta_front: n[7].to_radians(),
        delta_rear: n[8].to_radians(),
        u0: n[9],
        length_scale_m: 1.0,
        gravity_m_per_s2: 9.81,
    };
    let params = Parameters::from_dimensionless(&d).map_err(|e| e.to_string())?;
    let tol = Tolerances { rtol: n[0], atol: n[1], ..Tolerances::default() };
    let schedule = if w[14] == "-" {
        Vec::new()
    } else {
        w[14]
            .split(',')
            .map(|p| {
                let (t, z) = p.split_once(':').ok_or_else(|| format!("schedule entry {p:?}"))?;
                Ok((number(t)?, number(z)?))
            })
            .collect::<Result<_, String>>()?
    };
    let batches = w[15].parse().map_err(|e| format!("batches: {e}"))?;
    Ok(Job {
        params,
        opts: Options { method, tol, ..Options::default() },
        t_end: n[10],
        output_dt: n[11],
        schedule,
        batches,
    })
}

/// One full solve as the study's `ours::solve` does it: the state at every output time, the
/// slope changes applied at their times. Returns the work and the sum of the states (kept).
fn solve(j: &Job) -> Result<(u64, u64, f64), String> {
    let mut sim = Simulation::new(black_box(j.params), j.opts).map_err(|e| e.to_string())?;
    let steps = (j.t_end / j.output_dt).round() as usize;
    let mut changes = j.schedule.iter().peekable();
    let mut sum = 0.0;
    for k in 0..=steps {
        let t = (k as f64 * j.output_dt).min(j.t_end);
        while let Some(&&(tc, zeta)) = changes.peek() {
            if tc > t {
                break;
            }
            sim.advance_to(tc).map_err(|e| e.to_string())?;
            let tunables = Tunables { zeta: zeta.to_radians(), ..j.params.tunables };
            sim.set_tunables(tunables).map_err(|e| e.to_string())?;
            changes.next();
        }
        sim.advance_to(t).map_err(|e| e.to_string())?;
        sum += sim.state().sum();
    }
    Ok((sim.stats().rhs_evals, sim.stats().steps, black_box(sum)))
}

fn answer(line: &str) -> String {
    let job = match parse(line) {
        Ok(j) => j,
        Err(e) => return format!("failed {e}"),
    };
    let (rhs, steps, _) = match solve(&job) {
        Ok(w) => w,
        Err(e) => return format!("failed {}", e.replace('\n', " ")),
    };
    if job.batches == 0 {
        return format!("ok 0 0 {rhs} {steps}");
    }
    let t0 = Instant::now();
    let mut n = 0u32;
    while n == 0 || t0.elapsed().as_secs_f64() < 0.02 {
        let _ = solve(&job);
        n += 1;
    }
    let mut samples: Vec<f64> = (0..job.batches.max(1))
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                let _ = solve(&job);
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    format!("ok {:e} {:e} {rhs} {steps}", samples[samples.len() / 2], samples[0])
}

fn main() {
    let stdin = std::io::stdin();
    let mut out = std::io::stdout();
    for line in stdin.lock().lines() {
        let Ok(line) = line else { break };
        if line.trim().is_empty() {
            continue;
        }
        if writeln!(out, "{}", answer(&line)).and_then(|()| out.flush()).is_err() {
            break;
        }
    }
}
