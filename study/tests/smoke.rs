//! Smoke test of the study on a tiny sweep, so that it cannot rot: the binary runs on two
//! scenarios with two tolerances and writes its CSV, charts and table. No timing assertions.

use std::path::PathBuf;
use std::process::Command;

#[test]
fn study_runs_on_a_tiny_sweep() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = std::env::temp_dir().join(format!("avalanche-study-smoke-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_avalanche-study"))
        .arg("--root")
        .arg(&root)
        .arg("--out")
        .arg(&out)
        .args(["--quick", "--scenarios", "fig4_stick,slope_flattens", "--scipy", "study/out/none.json"])
        .status()
        .expect("run avalanche-study");
    assert!(status.success());
    let csv = std::fs::read_to_string(out.join("study/points.csv")).expect("points.csv");
    assert!(csv.starts_with("scenario,solver,"));
    for solver in ["ours/dopri5", "ours/rk4", "ours/rodas4", "ours/auto", "ours/dop853", "ode_solvers/dopri5"] {
        assert!(csv.contains(solver), "{solver} missing from the CSV");
    }
    // Our default method reaches the reference on the Fig. 4 case at rtol 1e-6.
    let line = csv
        .lines()
        .find(|l| l.starts_with("fig4_stick,ours/dopri5,") && l.contains("rtol = 1e-6"))
        .expect("a dopri5 point");
    let err: f64 = line.split(',').nth(8).unwrap().parse().unwrap();
    assert!(err < 1e-4, "dopri5 error {err} on fig4_stick");
    for png in ["study/wp_fig4_stick.png", "study/wp_slope_flattens.png"] {
        let bytes = std::fs::read(out.join(png)).expect(png);
        assert!(bytes.starts_with(b"\x89PNG"), "{png} is not a PNG");
    }
    assert!(out.join("study/quick.md").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn error_measure_is_zero_on_the_reference_itself() {
    use avalanche_study::measure::{Traj, errors};
    use avalanche_study::scenario::{load, load_reference};
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let scs = load(&root.join("study/scenarios.json")).unwrap();
    for sc in &scs {
        let r = load_reference(&root, sc).unwrap();
        let t = Traj { y: r.y.clone(), events: r.events.clone(), ..Traj::default() };
        let e = errors(&t, &r);
        assert_eq!(e.state, 0.0, "{}", sc.name);
        assert_eq!(e.event, 0.0, "{}", sc.name);
    }
}
