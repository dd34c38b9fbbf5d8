//! Every method against the independent oracle (tests/oracle/make_reference.py: SciPy at
//! rtol 1e-13 with events, written from docs/model.md alone), on every reference scenario: gentle,
//! steep, δ = φ, ε_xy = 0.5, strong drag, stick, contract, stop, rest, rigid.

use crate::common;

use avalanche_simsol::Method;
use avalanche_simsol::simulation::{Event, EventKind, Mode, SimError, Simulation};
use avalanche_simsol::solver::SolverError;

/// Max over rows and components of |y − y_ref| / max(1, |y_ref|), and the mode mismatches.
fn run_against_reference(name: &str, method: Method, rtol: f64, h_fixed: f64) -> (f64, usize, Vec<Event>, Simulation) {
    let sc = common::scenario(name);
    let rows = common::rows(name);
    let mut events = Vec::new();
    let mut sim =
        Simulation::new_with(sc.params(), sc.options(method, rtol, h_fixed), &mut |e| events.push(*e)).unwrap();
    let mut worst: f64 = 0.0;
    let mut mode_mismatch = 0;
    for r in &rows {
        sim.advance_to_with(r.t, &mut |e| events.push(*e)).unwrap_or_else(|e| panic!("{name} {method}: {e}"));
        let y = sim.state();
        for i in 0..6 {
            let e = (y[i] - r.y[i]).abs() / r.y[i].abs().max(1.0);
            worst = worst.max(e);
        }
        if sim.mode().name() != r.mode {
            mode_mismatch += 1;
        }
    }
    (worst, mode_mismatch, events, sim)
}

/// (method, rtol, fixed step, allowed error): the promise is the tolerance at every output row,
/// from the dense output between steps, within 10× (the global error may exceed the local
/// tolerance by the accumulation over the run); loose tolerances are held to it too.
const CASES: [(Method, f64, f64, f64); 14] = [
    (Method::Dopri5, 1e-4, 0.0, 1e-3),
    (Method::Dop853, 1e-4, 0.0, 1e-3),
    (Method::Rodas4, 1e-4, 0.0, 1e-3),
    (Method::Auto, 1e-4, 0.0, 1e-3),
    (Method::Dopri5, 1e-6, 0.0, 1e-5),
    (Method::Dop853, 1e-6, 0.0, 1e-5),
    (Method::Rodas4, 1e-6, 0.0, 1e-5),
    (Method::Dopri5, 1e-8, 0.0, 1e-7),
    (Method::Dopri5, 1e-11, 0.0, 1e-10),
    (Method::Dop853, 1e-11, 0.0, 1e-10),
    (Method::Rodas4, 1e-8, 0.0, 1e-7),
    (Method::Auto, 1e-8, 0.0, 1e-7),
    (Method::Auto, 1e-11, 0.0, 1e-10),
    (Method::Rk4, 1e-8, 2e-3, 2e-8),
];

/// The scenarios on which rk4's fixed step must hold the tolerance; on the others (stiff: a stop,
/// drag, the friction threshold, a start from a tiny speed) it may refuse instead, saying so.
const RK4_HOLDS: [&str; 10] = [
    "fig4_stick",
    "gentle",
    "steep",
    "delta_eq_phi",
    "eps_xy_half",
    "rest",
    "rigid_drag",
    "contract",
    "stick_start",
    "direct_contract",
];

/// The reference scenarios whose runs warn that their switches amplify errors: `contract`
/// (A ≈ 3.4, the stick ending as f grows), `switch_pair` (A ≈ 20, four slow stick exits).
const SENSITIVE: [&str; 2] = ["contract", "switch_pair"];

fn check_scenario(name: &str) {
    let refs = common::events(name);
    for (method, rtol, h, allowed) in CASES {
        if method == Method::Rk4 && !RK4_HOLDS.contains(&name) {
            // A fixed explicit step either holds the tolerance or says that it cannot, and what
            // to use instead.
            let sc = common::scenario(name);
            let mut sim = Simulation::new(sc.params(), sc.options(method, rtol, h)).unwrap();
            if let Err(err) = sim.advance_to(sc.t_end) {
                let refused =
                    matches!(err, SimError::Solver(SolverError::Unstable { .. } | SolverError::Inaccurate { .. }));
                assert!(refused, "{name}: {err}");
                assert!(err.to_string().contains("auto, dop"), "{err}");
                continue;
            }
        }
        let (err, mism, events, sim) = run_against_reference(name, method, rtol, if h > 0.0 { h } else { 1e-2 });
        let a = sim.validity().conditioning.amplification;
        eprintln!(
            "{name:16} {method:7} rtol {rtol:e}: max error {err:.2e} (allowed {allowed:e}), amplification {a:.2}"
        );
        // The estimate of how much a run's switches amplify errors is a property of the problem,
        // not of the method: the same warning (or none) with every method and tolerance. It is
        // conservative: the two scenarios that warn keep the promise all the same.
        assert_eq!(
            sim.validity().conditioning.holds(),
            !SENSITIVE.contains(&name),
            "{name} {method} rtol {rtol:e}: {:?}",
            sim.validity().warnings()
        );
        assert!(err <= allowed, "{name} {method} rtol {rtol:e}: max error {err:e} > {allowed:e}");
        assert_eq!(mism, 0, "{name} {method}: {mism} rows with a mode other than the reference's");
        // The same switches at the same times.
        let ours: Vec<&Event> = events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::XSwitch { .. } | EventKind::YSwitch { .. } | EventKind::Deposit))
            .collect();
        let theirs: Vec<&common::RefEvent> = refs.iter().filter(|e| e.kind != "handover").collect();
        assert_eq!(
            ours.len(),
            theirs.len(),
            "{name} {method}: events {ours:?} vs reference {:?}",
            theirs.iter().map(|e| (&e.kind, e.t, &e.detail)).collect::<Vec<_>>()
        );
        for (a, b) in ours.iter().zip(&theirs) {
            let kind_ok = b.kind == a.kind.name() && b.detail.starts_with(&a.kind.detail());
            assert!(kind_ok, "{name} {method}: event {a:?} vs reference {} {}", b.kind, b.detail);
            let dt = (a.t - b.t).abs();
            assert!(
                dt <= allowed * 10.0 * b.t.max(1.0),
                "{name} {method}: event at {} vs reference {} (|dt| = {dt:e})",
                a.t,
                b.t
            );
        }
    }
}

macro_rules! reference_tests {
    ($($name:ident),*) => { $( #[test] fn $name() { check_scenario(stringify!($name)); } )* };
}

reference_tests!(
    fig4_stick,
    gentle,
    steep,
    delta_eq_phi,
    eps_xy_half,
    strong_drag,
    stop_nodrag,
    stop_drag,
    rest,
    rigid_drag,
    contract,
    stick_start,
    direct_contract,
    threshold,
    tiny_u0,
    moderate_drag,
    switch_pair,
    early_switch
);

#[test]
fn every_reference_scenario_is_tested() {
    let tested = [
        "fig4_stick",
        "gentle",
        "steep",
        "delta_eq_phi",
        "eps_xy_half",
        "strong_drag",
        "stop_nodrag",
        "stop_drag",
        "rest",
        "rigid_drag",
        "contract",
        "stick_start",
        "direct_contract",
        "threshold",
        "tiny_u0",
        "moderate_drag",
        "switch_pair",
        "early_switch",
    ];
    for s in common::scenarios() {
        assert!(tested.contains(&s.name.as_str()), "reference scenario {} has no test", s.name);
    }
}

#[test]
fn fig4_stick_finishes_in_a_few_hundred_steps_and_holds_g_dot_at_zero() {
    let (_, _, events, sim) = run_against_reference("fig4_stick", Method::Dopri5, 1e-8, 1e-2);
    let st = sim.stats();
    assert!(st.steps + st.rejected < 400, "{st:?}");
    let stick = events.iter().find(|e| matches!(e.kind, EventKind::XSwitch { .. })).unwrap();
    assert!((stick.t - 6.62).abs() < 0.01, "{stick:?}");
    assert_eq!(sim.state()[3], 0.0);
    assert_eq!(sim.deformation().x, avalanche_simsol::model::Axis::Stick);
    assert_eq!(sim.deformation().y, avalanche_simsol::model::Axis::Extend);
}

#[test]
fn loose_tolerances_still_find_the_stop_quickly() {
    // A stage overshooting below u_c = 0 must not hold the speed near 0 (a sliding mode that hid
    // the stop from dop853 at rtol 1e-3 for 10^6 evaluations): every adaptive method deposits
    // near the reference time with little work, at every tolerance.
    for name in ["stop_drag", "stop_nodrag"] {
        let sc = common::scenario(name);
        let t_ref = common::events(name).iter().find(|e| e.kind == "deposit").unwrap().t;
        for method in [Method::Dopri5, Method::Dop853, Method::Rodas4, Method::Auto] {
            for rtol in [1e-3, 1e-4, 1e-5, 1e-6] {
                let mut deposit = None;
                let mut sim = Simulation::new(sc.params(), sc.options(method, rtol, 1e-2)).unwrap();
                sim.advance_to_with(sc.t_end, &mut |e| {
                    if e.kind == EventKind::Deposit {
                        deposit = Some(e.t)
                    }
                })
                .unwrap();
                let t = deposit.unwrap_or_else(|| panic!("{name} {method} rtol {rtol:e}: no deposit"));
                assert!((t - t_ref).abs() < 100.0 * rtol, "{name} {method} rtol {rtol:e}: deposit at {t} vs {t_ref}");
                assert!(sim.stats().rhs_evals < 3000, "{name} {method} rtol {rtol:e}: {:?}", sim.stats());
            }
        }
    }
}

#[test]
fn auto_runs_as_dop853_or_dopri5_by_the_tolerance_and_the_drag() {
    // Its drag relaxes Fig. 4's speed at a rate of about 0.4, strong drag's (Xi = 1e-5) at about
    // 400: auto is step for step the method it picks.
    for (name, rtol, picks) in [
        ("fig4_stick", 1e-7, Method::Dopri5),
        ("fig4_stick", 1e-8, Method::Dop853),
        ("strong_drag", 1e-9, Method::Dopri5),
        ("strong_drag", 1e-12, Method::Dopri5),
    ] {
        let sc = common::scenario(name);
        let run = |method| {
            let mut sim = Simulation::new(sc.params(), sc.options(method, rtol, 1e-3)).unwrap();
            sim.advance_to(sc.t_end).unwrap();
            (sim.stats(), *sim.state())
        };
        assert_eq!(run(Method::Auto), run(picks), "{name} rtol {rtol:e}");
    }
}

#[test]
fn auto_takes_dopri5_from_where_a_flattened_slope_sets_the_pile_on_its_way_to_a_stop() {
    // At rtol 5e-9 auto runs as DOP853 on a 40° slope, and as DOPRI5 from where the slope
    // flattens to 20° (A < C): its work goes on from DOP853's, and it deposits where DOP853 does.
    use avalanche_simsol::model::DimensionlessInputs;
    use avalanche_simsol::{Options, Parameters, Tolerances};
    let d = DimensionlessInputs { eps_x: 0.2, xi: 100.0, ..DimensionlessInputs::FIG4 };
    let p = Parameters::from_dimensionless(&d.with_degrees(40.0, 35.0, 30.0, 30.0)).unwrap();
    let mut flat = p.tunables;
    flat.zeta = 20f64.to_radians();
    let run = |method| {
        let tol = Tolerances { rtol: 5e-9, atol: 5e-12, ..Tolerances::default() };
        let mut sim = Simulation::new(p, Options { method, tol, ..Options::default() }).unwrap();
        sim.advance_to(3.0).unwrap();
        let before = sim.stats();
        sim.set_tunables(flat).unwrap();
        sim.advance_to(10.0).unwrap();
        assert_eq!(sim.mode(), Mode::Deposited, "{method}");
        (before, sim.stats(), *sim.state())
    };
    let (auto_before, auto_after, auto_end) = run(Method::Auto);
    let (dop853_before, _, dop853_end) = run(Method::Dop853);
    let (_, dopri5_after, _) = run(Method::Dopri5);
    assert_eq!(auto_before, dop853_before);
    let (rhs, steps) = (auto_after.rhs_evals - auto_before.rhs_evals, auto_after.steps - auto_before.steps);
    assert!(rhs < 7 * steps, "after the change {rhs} evaluations in {steps} steps: not DOPRI5's 6 a step");
    assert!(auto_after.rhs_evals < dopri5_after.rhs_evals + auto_before.rhs_evals, "{auto_after:?}");
    let far = (auto_end - dop853_end).amax();
    assert!(far < 1e-7, "deposits {far} apart");
}

#[test]
fn a_pile_decelerating_to_its_stop_is_not_stepped_with_alternating_rejections() {
    // Toward the stop each step's error grows with the step over the time left: a controller
    // that sizes the next step for the error just seen has every other step rejected there (the
    // PI rule alone: 9-14 rejections in each of these runs, 2-6 with dop853 at rtol 1e-5 and
    // 1e-6; with the predictive factor 0-3).
    for name in ["stop_drag", "stop_nodrag"] {
        let sc = common::scenario(name);
        for method in [Method::Dopri5, Method::Dop853] {
            for rtol in [1e-5, 1e-6, 1e-7, 1e-8, 1e-9] {
                let mut sim = Simulation::new(sc.params(), sc.options(method, rtol, 1e-2)).unwrap();
                sim.advance_to(sc.t_end).unwrap();
                assert_eq!(sim.mode(), Mode::Deposited, "{name} {method} rtol {rtol:e}");
                let st = sim.stats();
                assert!(st.rejected <= 3, "{name} {method} rtol {rtol:e}: {st:?}");
            }
        }
    }
}

#[test]
fn dop853_finds_the_switch_pair_inside_one_step_at_the_tolerances_that_missed_it() {
    // contract -> stick at t ~ 24.88 and stick -> contract at 25.14: at rtol 1e-8 and 1e-9
    // DOP853's steps there are longer than the pair, so the ends of one step hide both.
    let refs = common::events("switch_pair");
    let want: Vec<f64> = refs.iter().filter(|e| e.kind == "x_switch").map(|e| e.t).collect();
    assert_eq!(want.len(), 8);
    for rtol in [1e-8, 1e-9] {
        let (err, _, events, sim) = run_against_reference("switch_pair", Method::Dop853, rtol, 1e-2);
        let got: Vec<f64> =
            events.iter().filter(|e| matches!(e.kind, EventKind::XSwitch { .. })).map(|e| e.t).collect();
        assert_eq!(got.len(), 8, "rtol {rtol:e}: {got:?}");
        for (a, b) in got.iter().zip(&want) {
            assert!((a - b).abs() < 1e-6, "rtol {rtol:e}: {a} vs {b}");
        }
        assert!(err < 100.0 * rtol, "rtol {rtol:e}: error {err:e}");
        // The pair is shorter than the steps around it.
        assert!(sim.stats().steps < 200, "{:?}", sim.stats());
    }
}
