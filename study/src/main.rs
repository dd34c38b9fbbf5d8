//! `avalanche-study`: runs the work-precision study and the stability map, writes every chart
//! and table into docs/. See study/README.md; `scripts/study.sh` runs it all.

use avalanche_simsol::Method;
use avalanche_study::measure::{self, Errors, Point, Repeat, Timing, Traj};
use avalanche_study::peers::{self, OdeSolversDopri5, PeerSegment};
use avalanche_study::progress::Progress;
use avalanche_study::scenario::{self, Reference, StudyScenario};
use avalanche_study::{bare, baseline, chart, floor, ours, report, stability};
use clap::Parser;
use serde::Deserialize;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[derive(Parser)]
#[command(name = "avalanche-study", about = "Work-precision study and stability map of avalanche-simsol")]
struct Cli {
    /// Repository root (scenarios, references).
    #[arg(long, default_value = ".")]
    root: PathBuf,
    /// Where to write charts and tables.
    #[arg(long, default_value = "docs")]
    out: PathBuf,
    /// The SciPy peers' results (from study/python/scipy_peers.py); skipped if absent.
    #[arg(long, default_value = "study/out/scipy.json")]
    scipy: PathBuf,
    /// A tiny sweep (smoke test): two tolerances, two rk4 steps, few repeats, no stability map.
    #[arg(long)]
    quick: bool,
    /// Only these scenarios (comma-separated).
    #[arg(long)]
    scenarios: Option<String>,
    /// Skip the stability map.
    #[arg(long)]
    no_stability: bool,
    /// The timing program built against this tree (`study-timing`), for the comparison with
    /// the baseline commit; with `--baseline-timing`.
    #[arg(long, requires = "baseline_timing")]
    timing: Option<PathBuf>,
    /// The timing program built against the baseline commit (see `scripts/study.sh`).
    #[arg(long, requires = "timing")]
    baseline_timing: Option<PathBuf>,
    /// The baseline commit's name, as the report shows it.
    #[arg(long, default_value = "0a1601a")]
    baseline: String,
}

#[derive(Deserialize)]
struct ScipyFile {
    python: String,
    numpy: String,
    scipy: String,
    runs: Vec<ScipyRun>,
}

#[derive(Deserialize)]
struct ScipyRun {
    scenario: String,
    solver: String,
    rtol: f64,
    atol: f64,
    status: String,
    wall: Vec<f64>,
    #[serde(default)]
    y: Option<Vec<Option<[f64; 6]>>>,
    #[serde(default)]
    events: Vec<(String, f64)>,
    #[serde(default)]
    nfev: u64,
    #[serde(default)]
    njev: u64,
}

/// What a point was measured with: scenario, solver, its family and its tolerances or step.
struct Setting<'a> {
    scenario: &'a str,
    solver: &'a str,
    family: &'a str,
    rtol: f64,
    atol: f64,
    h: f64,
}

fn point(s: Setting, res: Result<Traj, String>, wall: Timing, r: &Reference) -> Point {
    let Setting { scenario: sc, solver, family, rtol, atol, h } = s;
    match res {
        Ok(t) => {
            let Errors { state, event, extra_events } = measure::errors(&t, r);
            Point {
                scenario: sc.into(),
                solver: solver.into(),
                family: family.into(),
                rtol,
                atol,
                h,
                status: "ok".into(),
                err_state: state,
                err_event: event,
                extra_events,
                wall,
                rhs_evals: t.rhs_evals,
                jac_evals: t.jac_evals,
                steps: t.steps,
            }
        }
        Err(e) => Point {
            scenario: sc.into(),
            solver: solver.into(),
            family: family.into(),
            rtol,
            atol,
            h,
            status: format!("failed: {e}"),
            err_state: f64::NAN,
            err_event: f64::NAN,
            extra_events: 0,
            wall,
            rhs_evals: 0,
            jac_evals: 0,
            steps: 0,
        },
    }
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("error: {e}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<(), String> {
    let cli = Cli::parse();
    let machine = avalanche_study::machine();
    eprintln!("machine: {machine}");
    eprintln!("build: {}", if cfg!(debug_assertions) { "debug (timings are not representative)" } else { "release" });
    let mut scenarios = scenario::load(&cli.root.join("study/scenarios.json"))?;
    if let Some(only) = &cli.scenarios {
        let keep: Vec<&str> = only.split(',').collect();
        scenarios.retain(|s| keep.contains(&s.name.as_str()));
    }
    let refs: Vec<Reference> =
        scenarios.iter().map(|s| scenario::load_reference(&cli.root, s)).collect::<Result<_, _>>()?;
    let mut points = measure_rust(&cli, &scenarios, &refs);
    let against = against_baseline(&cli, &scenarios)?;
    let near_floor = near_floor(&cli, &scenarios, &points)?;
    let bare_steppers = bare_steppers(&cli, &scenarios)?;
    let scipy_versions = read_scipy(&cli, &scenarios, &refs, &mut points)?;
    eprintln!("peers: {scipy_versions}");
    write_report(&cli, &scenarios, &points, &machine, &scipy_versions, &[&against, &near_floor, &bare_steppers])?;
    if !cli.quick && !cli.no_stability {
        stability_map(&cli.root, &cli.out)?;
    }
    Ok(())
}

/// Our methods and the Rust peers on every scenario, timed here.
fn measure_rust(cli: &Cli, scenarios: &[StudyScenario], refs: &[Reference]) -> Vec<Point> {
    let rtols: Vec<f64> = if cli.quick { vec![1e-3, 1e-6] } else { ours::RTOLS.to_vec() };
    let steps: Vec<f64> = if cli.quick { vec![0.1, 0.01] } else { ours::RK4_STEPS.to_vec() };
    let rep = if cli.quick { Repeat { min: 1, max: 2, target_s: 0.01 } } else { Repeat::default() };
    let adaptive = [Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto];
    let n_rust_peers = 1;
    let total = scenarios.len() * (steps.len() + rtols.len() * (adaptive.len() + n_rust_peers));
    let mut prog = Progress::new(total as u64, "rust");
    let mut points: Vec<Point> = Vec::new();
    let mut keep = |p: Point| {
        prog.tick(&line(&p));
        points.push(p);
    };
    for (sc, r) in scenarios.iter().zip(refs) {
        for &h in &steps {
            let tol = ours::rk4_tolerances(h);
            let (res, wall) = measure::timed(rep, || ours::solve(sc, Method::Rk4, tol));
            let s =
                Setting { scenario: &sc.name, solver: "ours/rk4", family: "ours", rtol: f64::NAN, atol: f64::NAN, h };
            keep(point(s, res, wall, r));
        }
        // The adaptive methods at one tolerance in turns: `auto` is compared with the fastest.
        for &rtol in &rtols {
            let tol = ours::tolerances(rtol);
            let mut solves: Vec<Box<dyn FnMut() -> Result<Traj, String>>> =
                adaptive.iter().map(|&m| Box::new(move || ours::solve(sc, m, tol)) as Box<dyn FnMut() -> _>).collect();
            let mut fs: Vec<&mut dyn FnMut() -> Result<Traj, String>> =
                solves.iter_mut().map(|f| f.as_mut() as &mut dyn FnMut() -> _).collect();
            for (&m, (res, wall)) in adaptive.iter().zip(measure::timed_in_turns(rep, &mut fs)) {
                let solver = format!("ours/{}", m.name());
                let s =
                    Setting { scenario: &sc.name, solver: &solver, family: "ours", rtol, atol: tol.atol, h: f64::NAN };
                keep(point(s, res, wall, r));
            }
        }
        for &rtol in &rtols {
            let atol = ours::ATOL_FACTOR * rtol;
            let peer = OdeSolversDopri5 { rtol, atol };
            let (res, wall) = measure::timed(rep, || peers::solve_peer(sc, &peer, rtol, atol));
            let solver = peer.name();
            let s = Setting { scenario: &sc.name, solver: &solver, family: "peer", rtol, atol, h: f64::NAN };
            keep(point(s, res, wall, r));
        }
    }
    prog.finish();
    points
}

/// The comparison with the baseline commit (markdown), if both timing programs are given.
fn against_baseline(cli: &Cli, scenarios: &[StudyScenario]) -> Result<String, String> {
    let (Some(now), Some(before)) = (&cli.timing, &cli.baseline_timing) else {
        return Ok(
            "Not measured in this run (`--timing` and `--baseline-timing` not given; `scripts/study.sh` gives them).\n"
                .to_string(),
        );
    };
    let mut now = baseline::Timer::spawn(now)?;
    let mut before = baseline::Timer::spawn(before)?;
    let rtols: Vec<f64> = if cli.quick { vec![1e-3, 1e-6] } else { ours::RTOLS.to_vec() };
    let methods = [Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto];
    let mut prog = Progress::new((scenarios.len() * rtols.len() * methods.len()) as u64, "baseline");
    let rows = baseline::compare(&mut now, &mut before, scenarios, &methods, &rtols, |r| {
        prog.tick(&format!(
            "{:14} {:7} rtol {:.0e}  now/{} {:.2} (min {:.2})  {}",
            r.scenario, r.method, r.rtol, cli.baseline, r.ratio_median.median, r.ratio_median.min, r.status
        ))
    });
    prog.finish();
    Ok(baseline::section(&rows, &cli.baseline))
}

/// The full Fig. 4 solves against their floor (RHS evaluations × the chained cost of one, measured
/// here), and the instruction profile `scripts/profile.sh` wrote (docs/study/profile.md), markdown.
fn near_floor(cli: &Cli, scenarios: &[StudyScenario], points: &[measure::Point]) -> Result<String, String> {
    let Some(fig4) = scenarios.iter().find(|s| s.name == "fig4_stick") else {
        return Ok("Not measured (scenario fig4_stick not in this run).\n".into());
    };
    let cost = floor::rhs_cost(fig4, 3.0)?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "One evaluation of the right-hand side on the Fig. 4 coefficients at the state of t = 3: **{:.1} ns chained** (each waiting for the one before, as an explicit step's stages do; median {:.1}) and {:.1} ns independent (median {:.1}), the minimum of {} repeats. Floor = RHS evaluations × the chained minimum; the full solve is the minimum of the study's repeats above (minima on both sides: the least each costs, which other work on the machine can only raise), its median beside it.\n",
        cost.chained_ns.min,
        cost.chained_ns.median,
        cost.independent_ns.min,
        cost.independent_ns.median,
        cost.chained_ns.repeats
    );
    let _ = writeln!(
        md,
        "| method | rtol | RHS | steps | full solve: min | median | floor | full (min) / floor |\n|---|---|---|---|---|---|---|---|"
    );
    for solver in ["ours/dopri5", "ours/dop853"] {
        for rtol in [1e-6, 1e-8, 1e-10] {
            let Some(p) =
                points.iter().find(|p| p.scenario == fig4.name && p.solver == solver && p.rtol == rtol && p.ok())
            else {
                continue;
            };
            let floor_s = p.rhs_evals as f64 * cost.chained_ns.min * 1e-9;
            let _ = writeln!(
                md,
                "| {} | {rtol:.0e} | {} | {} | {} | {} | {} | {:.2} |",
                solver.trim_start_matches("ours/"),
                p.rhs_evals,
                p.steps,
                report::fmt_time(p.wall.min),
                report::fmt_time(p.wall.median),
                report::fmt_time(floor_s),
                p.wall.min / floor_s
            );
        }
    }
    let profile = cli.out.join("study/profile.md");
    match std::fs::read_to_string(&profile) {
        Ok(text) => {
            let _ = writeln!(md, "\n{text}");
        }
        Err(_) => {
            let _ = writeln!(md, "\nNo instruction profile ({} not written: `scripts/profile.sh`).", profile.display());
        }
    }
    Ok(md)
}

/// The bare steppers against ode_solvers' (markdown).
fn bare_steppers(cli: &Cli, scenarios: &[StudyScenario]) -> Result<String, String> {
    let Some(fig4) = scenarios.iter().find(|s| s.name == "fig4_stick") else {
        return Ok("Not measured (scenario fig4_stick not in this run).\n".into());
    };
    let rtols: Vec<f64> = if cli.quick { vec![1e-3, 1e-6] } else { ours::RTOLS.to_vec() };
    let rows = bare::compare(fig4, &rtols)?;
    for r in &rows {
        eprintln!(
            "bare {} rtol {:.0e}: ode_solvers/ours {:.2} (min {:.2})",
            r.method, r.rtol, r.ratio.median, r.ratio.min
        );
    }
    Ok(bare::section(&rows))
}

/// The SciPy peers' points from the file `scripts/study.sh` wrote; returns their versions.
fn read_scipy(
    cli: &Cli,
    scenarios: &[StudyScenario],
    refs: &[Reference],
    points: &mut Vec<Point>,
) -> Result<String, String> {
    let scipy_path = cli.root.join(&cli.scipy);
    let Ok(text) = std::fs::read_to_string(&scipy_path) else {
        return Ok(format!("SciPy peers not run (no {})", scipy_path.display()));
    };
    let f: ScipyFile = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", scipy_path.display()))?;
    for run in f.runs {
        let Some(i) = scenarios.iter().position(|s| s.name == run.scenario) else { continue };
        let wall = Timing::of(run.wall.clone());
        let res = if run.status == "ok" {
            match run.y {
                Some(rows) if rows.iter().all(|r| r.is_some()) => Ok(Traj {
                    y: rows.into_iter().map(|r| r.expect("checked")).collect(),
                    events: run.events.clone(),
                    rhs_evals: run.nfev,
                    jac_evals: run.njev,
                    steps: 0,
                }),
                _ => Err("incomplete output".to_string()),
            }
        } else {
            Err(run.status.trim_start_matches("failed: ").to_string())
        };
        let s = Setting {
            scenario: &run.scenario,
            solver: &run.solver,
            family: "peer",
            rtol: run.rtol,
            atol: run.atol,
            h: f64::NAN,
        };
        let mut p = point(s, res, wall, &refs[i]);
        if run.status.starts_with("skipped") {
            p.status = run.status.clone();
        }
        points.push(p);
    }
    Ok(format!("Python {}, numpy {}, SciPy {}", f.python, f.numpy, f.scipy))
}

/// The points CSV, the charts and the study's page.
fn write_report(
    cli: &Cli,
    scenarios: &[StudyScenario],
    points: &[Point],
    machine: &str,
    scipy_versions: &str,
    [against, near_floor, bare_steppers]: &[&str; 3],
) -> Result<(), String> {
    std::fs::create_dir_all(cli.out.join("study")).map_err(|e| e.to_string())?;
    let csv_path = cli.out.join("study/points.csv");
    std::fs::write(&csv_path, report::csv(points)).map_err(|e| e.to_string())?;
    eprintln!("wrote {}", csv_path.display());
    for sc in scenarios {
        let ps: Vec<Point> = points.iter().filter(|p| p.scenario == sc.name).cloned().collect();
        let png = cli.out.join(format!("study/wp_{}.png", sc.name));
        chart::work_precision(&ps, &format!("Work-precision: {} — scenario `{}`", sc.title, sc.name), &png)?;
        eprintln!("wrote {}", png.display());
    }
    let titles: Vec<(String, String)> = scenarios.iter().map(|s| (s.name.clone(), s.name.clone())).collect();
    let mut md = String::new();
    let _ = writeln!(md, "# Work-precision study\n");
    let _ = writeln!(
        md,
        "Generated by `scripts/study.sh` (do not edit by hand). Machine: {machine}. Rust peers: ode_solvers 0.6.2; {scipy_versions}.\n"
    );
    let _ = writeln!(md, "{}", METHOD_NOTES);
    let _ = writeln!(md, "\n## Headline\n\n![Fig. 4 work-precision](study/wp_fig4_stick.png)\n");
    let _ = writeln!(md, "{}", report::headline(points, &titles));
    let _ = writeln!(md, "\n## Targets\n{}", report::targets(points, &titles));
    let _ = writeln!(md, "\n## Against the baseline commit {} (same run)\n\n{against}", cli.baseline);
    let _ = writeln!(md, "\n## Near the floor: the Fig. 4 solve against its right-hand side\n\n{near_floor}");
    let _ = writeln!(
        md,
        "\n## Against ode_solvers 0.6 on identical work\n\nThe same right-hand side (the core's), the same tolerances, the same events and output grid (the full solves above), per tolerance; ratio = ode_solvers / ours (> 1: we are faster). ode_solvers' Dop853 has no continuous output model (its dense output is read on a fixed grid only), so it cannot locate the events of a full solve and is not in this table; both are compared as bare steppers below.\n\n{}",
        report::peer_ratios(points, "ours/dopri5", "ode_solvers/dopri5")
    );
    let _ = writeln!(md, "\n### The bare steppers, Dopri5 and Dop853\n\n{bare_steppers}");
    let _ = writeln!(md, "\n## Charts\n");
    for sc in scenarios {
        let _ = writeln!(md, "### {}: {}\n\n![{}](study/wp_{}.png)\n", sc.name, sc.title, sc.name, sc.name);
    }
    let _ = writeln!(md, "\n## Failures\n");
    let _ = writeln!(md, "| scenario | solver | setting | status |\n|---|---|---|---|");
    for p in points.iter().filter(|p| !p.ok()) {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} |",
            p.scenario,
            p.solver,
            p.setting(),
            p.status.chars().take(160).collect::<String>().replace('|', "/")
        );
    }
    let md_path = cli.out.join(if cli.quick { "study/quick.md" } else { "study.md" });
    std::fs::write(&md_path, md).map_err(|e| e.to_string())?;
    eprintln!("wrote {}", md_path.display());
    Ok(())
}

const METHOD_NOTES: &str = "How it is measured: every solver solves each scenario completely (start from rest by the early-time series, every switch located as an event, a restart after it, the slope change applied at its time), with outputs on the scenario's grid (`output_dt` = 0.1). **Error**: max over the six outputs (x_c, u_c, g, g', f, f') and over the output grid of |y − y_ref| divided by the output's largest |y_ref|, against the independent SciPy oracle of `tests/data/reference` (DOP853/Radau at rtol 1e-13, written from [model.md](model.md) alone) and, for `slope_flattens`, `study/data/reference` (the same oracle model with the slope schedule, DOP853 at rtol 1e-13, checked against Radau to 3e-14). **Event error**: max |t − t_ref| over the reference's switch and deposit times (a missing event counts as ∞). **Wall time**: median of repeated full solves in one process after one warm-up run (release build for Rust), spread in the CSV (min, quartiles, max); our four adaptive methods at one tolerance are timed in turns, one solve of each per round. **RHS evaluations**: as counted by each solver (ours: `Simulation::stats()`; SciPy: `nfev`, which includes the finite-difference Jacobians of Radau and LSODA; Rust peers: a counter in the closure). Tolerances: rtol 1e-3 … 1e-12, atol = 1e-3 · rtol for every adaptive solver; rk4 at fixed steps 0.1 … 5e-4. Peers get the same model (SciPy: the oracle's Python model; Rust peers: the core's right-hand side) and the events their API allows (SciPy: terminal events and a restart loop; ode_solvers: a stop in `solout` and location on its continuous output model). A run that fails or exceeds its budget (SciPy: 30 s per solve) is listed under Failures and drawn as × above the chart, never dropped.";

fn line(p: &Point) -> String {
    format!(
        "{:14} {:18} {:12} {}  err {:.1e}  {}  rhs {}",
        p.scenario,
        p.solver,
        p.setting(),
        if p.ok() { "ok" } else { "FAILED" },
        p.err_state,
        report::fmt_time(p.wall.median),
        p.rhs_evals
    )
}

fn stability_map(root: &Path, out: &Path) -> Result<(), String> {
    let _ = root;
    let mut prog = Progress::new(stability::XIS.len() as u64 + 3, "stability");
    let mut rows = Vec::new();
    for &xi in &stability::XIS {
        let r = stability::map_row(&stability::family(xi));
        prog.tick(&format!(
            "Xi = {xi:e}: rk4 h_max {:?}, dopri5 mean h {:?}, rodas4 mean h {:?}",
            r.rk4_h_max, r.dopri5_mean_h, r.rodas4_mean_h
        ));
        rows.push(r);
    }
    let scen = scenario::load(&root.join("study/scenarios.json"))?;
    let fig4 = scen.iter().find(|s| s.name == "fig4_stick").ok_or("fig4_stick missing")?;
    let stop = scen.iter().find(|s| s.name == "stop_drag").ok_or("stop_drag missing")?;
    let mut chat = Vec::new();
    for m in [Method::Dopri5, Method::Rodas4, Method::Dop853] {
        let c = stability::chatter(fig4, m, 200_000);
        prog.tick(&format!("plain {} on the Fig. 4 switch: {}", c.method, c.outcome));
        chat.push(c);
    }
    prog.finish();
    // Approaching a stop: rk4 ladder on stop_drag.
    let mut stop_rows = Vec::new();
    for h in stability::ladder().into_iter().take(12) {
        let r = ours::solve(stop, Method::Rk4, ours::rk4_tolerances(h));
        stop_rows.push((h, r.map(|_| "finished".to_string()).unwrap_or_else(|e| e)));
    }
    let stop_adaptive: Vec<(String, String)> = [Method::Dopri5, Method::Rodas4, Method::Auto]
        .iter()
        .map(|&m| {
            let r = ours::solve(stop, m, ours::tolerances(1e-6));
            (
                m.name().to_string(),
                r.map(|t| format!("{} steps, {} RHS evaluations", t.steps, t.rhs_evals)).unwrap_or_else(|e| e),
            )
        })
        .collect();
    stability_chart(&rows, &out.join("stability.png"))?;
    let mut md = String::new();
    let _ = writeln!(
        md,
        "# Where the methods fail: the stability map\n\nGenerated by `scripts/study.sh` (do not edit by hand). Machine: {}.\n",
        avalanche_study::machine()
    );
    let _ = writeln!(md, "![stability map](stability.png)\n");
    let _ = writeln!(md, "{STABILITY_TEXT}\n");
    let _ = writeln!(
        md,
        "| Ξ | rk4: largest accurate h (error ≤ 1e-3) | rk4: largest h that finishes | rk4 failure above it | dopri5 mean step (rtol 1e-6) | rodas4 mean step | auto mean step | dopri5 RHS | rodas4 RHS |"
    );
    let _ = writeln!(md, "|---|---|---|---|---|---|---|---|---|");
    let f = |v: Option<f64>| v.map_or("none".to_string(), |x| format!("{x:.2e}"));
    for r in &rows {
        let _ = writeln!(
            md,
            "| {:.0e} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.xi,
            f(r.rk4_h_max),
            f(r.rk4_h_stable),
            if r.rk4_failure.is_empty() { "–".into() } else { r.rk4_failure.replace('|', "/") },
            f(r.dopri5_mean_h),
            f(r.rodas4_mean_h),
            f(r.auto_mean_h),
            r.dopri5_rhs,
            r.rodas4_rhs
        );
    }
    let _ = writeln!(md, "\n## Approaching a stop (scenario `stop_drag`)\n\n| rk4 step h | outcome |\n|---|---|");
    for (h, s) in &stop_rows {
        let _ = writeln!(md, "| {h:.2e} | {} |", s.chars().take(200).collect::<String>().replace('|', "/"));
    }
    let _ = writeln!(md, "\n| adaptive method (rtol 1e-6) | work |\n|---|---|");
    for (m, s) in &stop_adaptive {
        let _ = writeln!(md, "| {m} | {s} |");
    }
    let _ = writeln!(md, "\n## A plain integrator on the chattering switch (Fig. 4 case, no stick mode, no events)\n");
    let _ = writeln!(
        md,
        "The right-hand side chooses k_x by the sign of g' at every evaluation, as a naive implementation would; our integrators run on it from t = 1 at rtol 1e-6 with a budget of 200 000 steps.\n"
    );
    let _ = writeln!(
        md,
        "| method | reached t | steps | rejected | steps after t = 6.62 | last step | outcome |\n|---|---|---|---|---|---|---|"
    );
    for c in &chat {
        let _ = writeln!(
            md,
            "| {} | {:.4} | {} | {} | {} | {:.1e} | {} |",
            c.method,
            c.reached_t,
            c.steps,
            c.rejected,
            c.steps_after_switch,
            c.h_last,
            c.outcome.replace('|', "/")
        );
    }
    std::fs::write(out.join("stability.md"), md).map_err(|e| e.to_string())?;
    eprintln!("wrote {} and {}", out.join("stability.png").display(), out.join("stability.md").display());
    Ok(())
}

const STABILITY_TEXT: &str = "The family is the strong-drag scenario (ε_x = 0.2, ζ = 40°, δ = 30°, from rest, t_end = 10) with the Voellmy number Ξ taken from 1e3 down to 1e-6 (the smallest the parameter table accepts). Drag relaxes the centre speed to its terminal value on a time scale that shrinks with Ξ, so the problem's stiffness grows as Ξ falls: the Jacobian's largest eigenvalue is of order 2|u_c| π f g / (Ξ V). The fixed-step rk4 is stable only while h·|λ| stays inside its stability region (about 2.8 on the negative real axis): its largest usable step therefore falls in proportion to Ξ once drag dominates, and above it our rk4 stops with `SolverError::Unstable` (a clear error rather than garbage). dopri5 never goes unstable, because its step control rejects the growing error, but its mean step falls the same way: it is stability-limited, not accuracy-limited, and its cost grows like 1/Ξ. rodas4 (L-stable, analytic Jacobian) keeps steps set by accuracy alone at every Ξ, and `auto` follows dopri5 while that is cheap and switches to rodas4 when its stiffness test fires. Approaching a stop the term C/|u_c| of the f-equation grows without bound, so the same happens in time rather than in Ξ: a fixed rk4 step that was fine for the slide becomes unstable shortly before the deposit (table below). On a switch without the stick mode a plain adaptive integrator chatters: g' flips sign every step, the right-hand side jumps, the step size collapses and the run does not finish within its budget; the stick mode of [model.md](model.md) §6 removes this.";

fn stability_chart(rows: &[stability::Row], out: &Path) -> Result<(), String> {
    use avalanche_simsol::plot::{PALETTE, init_fonts};
    use plotters::prelude::*;
    init_fonts()?;
    let e = |e: DrawingAreaErrorKind<std::io::Error>| e.to_string();
    let _ = e;
    let root = BitMapBackend::new(out, (1200, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let mut ch = ChartBuilder::on(&root)
        .caption("Stability map: step size against the Voellmy number Ξ (strong-drag family)", ("sans-serif", 24))
        .margin(16)
        .x_label_area_size(55)
        .y_label_area_size(90)
        .build_cartesian_2d((1e-6f64..1e3f64).log_scale(), (1e-7f64..1.0f64).log_scale())
        .map_err(|e| e.to_string())?;
    ch.configure_mesh()
        .x_desc("Voellmy number Ξ [dimensionless]  (smaller = stronger drag = stiffer)")
        .y_desc("step size h [dimensionless time]")
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(|e| e.to_string())?;
    type Curve = (&'static str, RGBColor, Box<dyn Fn(&stability::Row) -> Option<f64>>);
    let series: [Curve; 5] = [
        ("rk4: largest fixed step that is stable and accurate (error ≤ 1e-3)", PALETTE[4], Box::new(|r| r.rk4_h_max)),
        ("rk4: largest fixed step that finishes (stable)", PALETTE[9], Box::new(|r| r.rk4_h_stable)),
        ("dopri5: mean step at rtol 1e-6 (stability-limited)", PALETTE[0], Box::new(|r| r.dopri5_mean_h)),
        ("rodas4: mean step at rtol 1e-6", PALETTE[2], Box::new(|r| r.rodas4_mean_h)),
        ("auto: mean step at rtol 1e-6", PALETTE[3], Box::new(|r| r.auto_mean_h)),
    ];
    for (label, col, f) in series.iter() {
        let pts: Vec<(f64, f64)> = rows.iter().filter_map(|r| f(r).map(|h| (r.xi, h))).collect();
        let col = *col;
        ch.draw_series(LineSeries::new(pts.clone(), col.stroke_width(3)))
            .map_err(|e| e.to_string())?
            .label(*label)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], col.stroke_width(3)));
        ch.draw_series(pts.iter().map(|&p| Circle::new(p, 5, col.filled()))).map_err(|e| e.to_string())?;
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .position(SeriesLabelPosition::LowerRight)
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}
