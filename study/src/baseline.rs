//! The comparison with a baseline commit, measured in one run: two builds of the timing program
//! `study/same-run/timing.rs` (one against this tree, one against the baseline commit, which
//! `scripts/study.sh` checks out as a git worktree under `target/` and builds there) are sent the
//! same full solves in turns, so that both see the same machine at the same moment.

use crate::measure::Timing;
use crate::ours;
use crate::report::fmt_time;
use crate::scenario::StudyScenario;
use avalanche_simsol::Method;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// One build of the timing program, running, answering one job a line.
pub struct Timer {
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

/// A timed full solve: seconds per solve (median and minimum over the batches) and its work.
#[derive(Debug, Clone, Copy)]
pub struct Answer {
    pub median_s: f64,
    pub min_s: f64,
    pub rhs: u64,
    pub steps: u64,
}

impl Timer {
    pub fn spawn(program: &Path) -> Result<Timer, String> {
        let mut child = Command::new(program)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = BufReader::new(child.stdout.take().ok_or("no stdout")?);
        Ok(Timer { child, stdin, stdout })
    }

    /// Sends one job line and reads its answer.
    pub fn ask(&mut self, job: &str) -> Result<Answer, String> {
        writeln!(self.stdin, "{job}").and_then(|()| self.stdin.flush()).map_err(|e| e.to_string())?;
        let mut line = String::new();
        self.stdout.read_line(&mut line).map_err(|e| e.to_string())?;
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            ["ok", med, min, rhs, steps] => {
                let f = |s: &str| s.parse::<f64>().map_err(|e| format!("{s}: {e}"));
                let u = |s: &str| s.parse::<u64>().map_err(|e| format!("{s}: {e}"));
                Ok(Answer { median_s: f(med)?, min_s: f(min)?, rhs: u(rhs)?, steps: u(steps)? })
            }
            _ if line.is_empty() => Err("the timing program ended".into()),
            _ => Err(line.trim().trim_start_matches("failed ").to_string()),
        }
    }
}

impl Drop for Timer {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The job line of one full solve of `sc` (the protocol of `study/same-run/timing.rs`).
pub fn job(sc: &StudyScenario, method: Method, rtol: f64, batches: usize) -> String {
    let p = sc.parameters();
    let t = p.tunables;
    let deg = |r: f64| r.to_degrees();
    let xi = if t.xi.is_finite() { format!("{:e}", t.xi) } else { "inf".into() };
    let schedule = if sc.slope_schedule.is_empty() {
        "-".to_string()
    } else {
        sc.slope_schedule.iter().map(|(t, z)| format!("{t:e}:{z:e}")).collect::<Vec<_>>().join(",")
    };
    let tol = ours::tolerances(rtol);
    format!(
        "full {} {:e} {:e} {:e} {:e} {xi} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {schedule} {batches}",
        method.name(),
        tol.rtol,
        tol.atol,
        p.eps_x,
        p.eps_xy,
        deg(t.zeta),
        deg(p.phi),
        deg(t.delta_front),
        deg(t.delta_rear),
        p.u0,
        sc.t_end,
        sc.output_dt
    )
}

/// One setting compared: the ratios now / baseline of each round (< 1: now is faster).
#[derive(Debug, Clone)]
pub struct Row {
    pub scenario: String,
    pub method: &'static str,
    pub rtol: f64,
    /// now / baseline of the rounds' medians and of the rounds' minima.
    pub ratio_median: Timing,
    pub ratio_min: Timing,
    pub now: Answer,
    pub before: Answer,
    pub status: String,
}

/// How many rounds (each: both programs once, in alternating order) and batches per answer.
pub const ROUNDS: usize = 4;
pub const BATCHES: usize = 3;

/// Compares every adaptive method at every tolerance on every scenario, in turns.
pub fn compare(
    now: &mut Timer,
    before: &mut Timer,
    scenarios: &[StudyScenario],
    methods: &[Method],
    rtols: &[f64],
    mut tick: impl FnMut(&Row),
) -> Vec<Row> {
    let mut rows = Vec::new();
    for sc in scenarios {
        for &m in methods {
            for &rtol in rtols {
                let line = job(sc, m, rtol, BATCHES);
                let mut med = Vec::new();
                let mut min = Vec::new();
                let mut last = Err(String::new());
                for round in 0..ROUNDS {
                    let pair = if round % 2 == 0 {
                        now.ask(&line).and_then(|a| before.ask(&line).map(|b| (a, b)))
                    } else {
                        before.ask(&line).and_then(|b| now.ask(&line).map(|a| (a, b)))
                    };
                    match pair {
                        Ok((a, b)) => {
                            med.push(a.median_s / b.median_s);
                            min.push(a.min_s / b.min_s);
                            last = Ok((a, b));
                        }
                        Err(e) => {
                            last = Err(e);
                            break;
                        }
                    }
                }
                let nan = Answer { median_s: f64::NAN, min_s: f64::NAN, rhs: 0, steps: 0 };
                let (status, (a, b)) = match last {
                    Ok(ab) => ("ok".to_string(), ab),
                    Err(e) => (format!("failed: {e}"), (nan, nan)),
                };
                let row = Row {
                    scenario: sc.name.clone(),
                    method: m.name(),
                    rtol,
                    ratio_median: Timing::of(med),
                    ratio_min: Timing::of(min),
                    now: a,
                    before: b,
                    status,
                };
                tick(&row);
                rows.push(row);
            }
        }
    }
    rows
}

/// The markdown section: a summary per method, then every setting.
pub fn section(rows: &[Row], baseline: &str) -> String {
    let mut md = String::new();
    let _ = writeln!(
        md,
        "Each setting is solved in full by two builds of `study/same-run/timing.rs`, one against this tree and one against commit `{baseline}` (a git worktree under `target/`, built by `scripts/study.sh`), sent the same job in turns: {ROUNDS} rounds, the order alternating, each answer the median and the minimum over {BATCHES} batches of about 20 ms of solves. **ratio = now / {baseline}** (< 1: now is faster), per round; the table gives the minimum and the median of the rounds' ratios of the medians, and the median of the ratios of the minima. RHS: evaluations per solve, now / then.\n"
    );
    let _ = writeln!(
        md,
        "| method | settings | ratio of medians: min | median | max | slower than {baseline} (median ratio > 1.02) |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|");
    let mut methods: Vec<&str> = Vec::new();
    for r in rows {
        if !methods.contains(&r.method) {
            methods.push(r.method);
        }
    }
    for m in methods {
        let ok: Vec<&Row> = rows.iter().filter(|r| r.method == m && r.status == "ok").collect();
        let t = Timing::of(ok.iter().map(|r| r.ratio_median.median).collect());
        let slower: Vec<String> = ok
            .iter()
            .filter(|r| r.ratio_median.median > 1.02)
            .map(|r| format!("{} {:.0e} ({:.2})", r.scenario, r.rtol, r.ratio_median.median))
            .collect();
        let _ = writeln!(
            md,
            "| {m} | {} | {:.2} | {:.2} | {:.2} | {} |",
            ok.len(),
            t.min,
            t.median,
            t.max,
            if slower.is_empty() { "none".to_string() } else { slower.join(", ") }
        );
    }
    let _ = writeln!(md, "\n<details><summary>Every setting</summary>\n");
    let _ = writeln!(
        md,
        "| scenario | method | rtol | now | {baseline} | ratio: min | median | median of the minima' ratios | RHS now / then |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    for r in rows {
        if r.status != "ok" {
            let _ = writeln!(
                md,
                "| {} | {} | {:.0e} | {} | | | | | |",
                r.scenario,
                r.method,
                r.rtol,
                r.status.replace('|', "/")
            );
            continue;
        }
        let _ = writeln!(
            md,
            "| {} | {} | {:.0e} | {} | {} | {:.2} | {:.2} | {:.2} | {} / {} |",
            r.scenario,
            r.method,
            r.rtol,
            fmt_time(r.now.median_s),
            fmt_time(r.before.median_s),
            r.ratio_median.min,
            r.ratio_median.median,
            r.ratio_min.median,
            r.now.rhs,
            r.before.rhs
        );
    }
    let _ = writeln!(md, "\n</details>");
    md
}
