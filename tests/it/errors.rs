//! Every error path: a typed error naming the parameter, its value and the allowed range; the
//! simulation unchanged after a refused call; scenario files with unknown keys or missing values.

use avalanche_simsol::model::{DimensionlessInputs, ParamId, PhysicalInputs};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{EventKind, Mode, SimError, Simulation};
use avalanche_simsol::{Method, Options, Parameters, Tolerances, Tunables};

fn dimless() -> DimensionlessInputs {
    DimensionlessInputs { eps_x: 0.2, ..DimensionlessInputs::FIG4 }.with_degrees(40.0, 35.0, 30.0, 30.0)
}

fn physical() -> PhysicalInputs {
    PhysicalInputs {
        semi_length_m: 100.0,
        semi_width_m: 100.0,
        height_m: 10.0,
        gravity_m_per_s2: 9.81,
        slope_rad: 40f64.to_radians(),
        internal_friction_rad: 35f64.to_radians(),
        bed_front_rad: 35f64.to_radians(),
        bed_rear_rad: 25f64.to_radians(),
        voellmy_xi_m_per_s2: 1000.0,
        u0_m_per_s: 0.0,
    }
}

fn dimless_err(f: impl Fn(&mut DimensionlessInputs)) -> (Vec<ParamId>, String) {
    let mut d = dimless();
    f(&mut d);
    let e = Parameters::from_dimensionless(&d).expect_err("must be refused");
    (e.params(), e.to_string())
}

#[test]
fn invalid_dimensionless_parameters_are_named_with_value_and_range() {
    type Change = Box<dyn Fn(&mut DimensionlessInputs)>;
    use ParamId::*;
    let cases: Vec<(ParamId, Change)> = vec![
        (EpsX, Box::new(|d| d.eps_x = 0.0)),
        (EpsX, Box::new(|d| d.eps_x = f64::NAN)),
        (EpsX, Box::new(|d| d.eps_x = f64::INFINITY)),
        (EpsXy, Box::new(|d| d.eps_xy = -1.0)),
        (EpsXy, Box::new(|d| d.eps_xy = 0.0)),
        (Xi, Box::new(|d| d.xi = 0.0)),
        (Xi, Box::new(|d| d.xi = f64::NAN)),
        (Xi, Box::new(|d| d.xi = -5.0)),
        (Slope, Box::new(|d| d.zeta = 90f64.to_radians())),
        (Slope, Box::new(|d| d.zeta = -0.1)),
        (InternalFriction, Box::new(|d| d.phi = -0.01)),
        (BedFront, Box::new(|d| d.delta_front = f64::NAN)),
        (BedRear, Box::new(|d| d.delta_rear = -0.01)),
        (U0, Box::new(|d| d.u0 = -1.0)),
        (U0, Box::new(|d| d.u0 = f64::INFINITY)),
        (LengthScale, Box::new(|d| d.length_scale_m = 0.0)),
    ];
    for (id, f) in cases {
        let (ids, msg) = dimless_err(f);
        assert_eq!(ids, vec![id], "{msg}");
        assert!(msg.contains(id.spec().name) && msg.contains("allowed"), "{msg}");
    }
    let (ids, msg) = dimless_err(|d| d.delta_front = 40f64.to_radians());
    assert_eq!(ids, vec![BedFront, BedRear, InternalFriction]);
    assert!(msg.contains("exceeds `friction.internal` = 35"), "{msg}");
}

#[test]
fn delta_equal_to_phi_and_infinite_xi_are_valid() {
    let mut d = dimless();
    d.delta_front = d.phi;
    d.delta_rear = d.phi;
    d.xi = f64::INFINITY;
    Parameters::from_dimensionless(&d).expect("δ = φ is the limit, allowed");
}

#[test]
fn invalid_physical_parameters_are_named() {
    use ParamId::*;
    for (ids, f) in [
        (vec![SemiLength], (|p: &mut PhysicalInputs| p.semi_length_m = 0.0) as fn(&mut PhysicalInputs)),
        (vec![SemiLength], |p| p.semi_length_m = 1e308),
        (vec![SemiWidth], |p| p.semi_width_m = -3.0),
        (vec![Height], |p| p.height_m = f64::NAN),
        (vec![Gravity], |p| p.gravity_m_per_s2 = 0.0),
        (vec![Gravity], |p| p.gravity_m_per_s2 = 1e-308),
        (vec![VoellmyXi], |p| p.voellmy_xi_m_per_s2 = 0.0),
        (vec![InitialSpeed], |p| p.u0_m_per_s = f64::NAN),
        (vec![Slope], |p| p.slope_rad = 2.0),
        (vec![Height, SemiLength], |p| p.height_m = 1e-5),
        (vec![SemiWidth, SemiLength], |p| p.semi_width_m = 1e6),
    ] {
        let mut p = physical();
        f(&mut p);
        let e = Parameters::from_physical(&p).expect_err("refused");
        assert_eq!(e.params(), ids, "{e}");
    }
    let mut p = physical();
    p.voellmy_xi_m_per_s2 = f64::INFINITY;
    assert!(Parameters::from_physical(&p).unwrap().tunables.xi.is_infinite());
}

#[test]
fn invalid_options_are_refused() {
    let p = Parameters::from_dimensionless(&dimless()).unwrap();
    use ParamId::*;
    for (id, tol) in [
        (Rtol, Tolerances { rtol: 0.0, ..Tolerances::default() }),
        (Rtol, Tolerances { rtol: f64::NAN, ..Tolerances::default() }),
        (Rtol, Tolerances { rtol: 2.0, ..Tolerances::default() }),
        (Atol, Tolerances { atol: -1.0, ..Tolerances::default() }),
        (Atol, Tolerances { atol: 0.0, ..Tolerances::default() }),
        (Rk4Step, Tolerances { h_fixed: 0.0, ..Tolerances::default() }),
        (HMax, Tolerances { h_max: 0.0, ..Tolerances::default() }),
    ] {
        let e = Simulation::new(p, Options { tol, ..Options::default() }).expect_err("refused");
        assert!(matches!(&e, SimError::Parameter(pe) if pe.params() == vec![id]), "{e}");
    }
}

#[test]
fn refused_calls_leave_the_simulation_unchanged() {
    let p = Parameters::from_dimensionless(&dimless()).unwrap();
    let mut s = Simulation::new(p, Options::default()).unwrap();
    s.advance_to(1.0).unwrap();
    let before = s;
    for t in [0.5, f64::NAN, f64::INFINITY, -1.0] {
        let e = s.advance_to(t).expect_err("backwards or not finite");
        assert!(matches!(e, SimError::BadTime { .. }), "{e}");
        assert!(e.to_string().contains("only moves forward"));
    }
    let bad = Tunables { delta_front: 50f64.to_radians(), ..p.tunables };
    let e = s.set_tunables(bad).expect_err("δ̄ > φ");
    assert!(e.to_string().contains("mean bed friction angle"), "{e}");
    let bad = Tunables { zeta: f64::NAN, ..p.tunables };
    assert!(s.set_tunables(bad).is_err());
    assert_eq!(s, before);
}

#[test]
fn a_pile_that_cannot_start_stays_at_rest_and_costs_nothing() {
    let mut d = dimless();
    d.zeta = 20f64.to_radians();
    let mut s = Simulation::new(Parameters::from_dimensionless(&d).unwrap(), Options::default()).unwrap();
    s.advance_to(100.0).unwrap();
    assert_eq!(s.mode(), Mode::Rest);
    assert_eq!(*s.state(), avalanche_simsol::model::State::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0));
    assert_eq!(s.stats().rhs_evals, 0);
}

#[test]
fn flattening_slope_deposits_the_pile_and_steepening_restarts_it() {
    let p = Parameters::from_dimensionless(&dimless()).unwrap();
    for method in [Method::Dopri5, Method::Rodas4, Method::Auto, Method::Dop853] {
        let mut s = Simulation::new(p, Options { method, ..Options::default() }).unwrap();
        let mut kinds = Vec::new();
        let mut log = |e: &avalanche_simsol::simulation::Event| kinds.push(e.kind);
        s.advance_to_with(3.0, &mut log).unwrap();
        assert_eq!(s.mode(), Mode::Extend);
        s.set_tunables_with(Tunables { zeta: 15f64.to_radians(), ..p.tunables }, &mut log).unwrap();
        s.advance_to_with(40.0, &mut log).unwrap();
        assert_eq!(s.mode(), Mode::Deposited, "{method}");
        let x_dep = s.state()[0];
        s.advance_to_with(50.0, &mut log).unwrap();
        assert_eq!(s.state()[0], x_dep, "deposited means constant");
        s.set_tunables_with(Tunables { zeta: 45f64.to_radians(), ..p.tunables }, &mut log).unwrap();
        s.advance_to_with(52.0, &mut log).unwrap();
        assert!(s.state()[0] > x_dep && s.state()[1] > 0.0, "{method}: started again");
        assert_eq!(kinds.iter().filter(|k| **k == EventKind::Deposit).count(), 1);
        assert_eq!(kinds.iter().filter(|k| **k == EventKind::Start).count(), 1, "the restart: {kinds:?}");
    }
}

fn scenario_err(text: &str) -> String {
    Scenario::from_toml(text, "t").expect_err("must be refused").to_string()
}

const GOOD: &str = r#"
[dimensionless]
eps_x = 0.5
eps_xy = 1.0
xi = 10.0
zeta_deg = 40.0
phi_deg = 35.0
delta_front_deg = 35.0
delta_rear_deg = 25.0
[run]
t_end = 10.0
output_dt = 0.1
"#;

#[test]
fn scenario_files_with_unknown_keys_missing_values_or_bad_ranges_are_refused_clearly() {
    Scenario::from_toml(GOOD, "t").expect("the good one parses");
    let e = scenario_err(&GOOD.replace("eps_xy = 1.0", "eps_xy = 1.0\nepsx = 3"));
    assert!(e.starts_with("unknown key `epsx` in [dimensionless]: its keys are"), "{e}");
    let e = scenario_err(&GOOD.replace("phi_deg = 35.0\n", ""));
    assert!(e.starts_with("`phi_deg` is missing: give [0, 89] deg"), "{e}");
    for word in ["lots", "nan", "INFX"] {
        let e = scenario_err(&GOOD.replace("xi = 10.0", &format!("xi = \"{word}\"")));
        assert_eq!(
            e,
            format!("`xi` = \"{word}\" is not a number: give a number in [1e-6, inf] (inf: none), or \"inf\"")
        );
    }
    let e = scenario_err(&GOOD.replace("delta_front_deg = 35.0", "delta_front_deg = 60.0"));
    assert!(e.contains("exceeds `phi_deg` = 35"), "{e}");
    let e = scenario_err(&GOOD.replace("output_dt = 0.1", "output_dt = 0"));
    assert!(e.starts_with("`output_dt` = 0 is out of range"), "{e}");
    let e = scenario_err(&GOOD.replace("output_dt = 0.1", "output_dt = 1e-9"));
    assert!(e.contains("1e10 output rows, more than 1e6: choose a larger `output_dt`"), "{e}");
    let e = scenario_err(&GOOD.replace("t_end = 10.0", "t_end_s = 10.0"));
    assert!(e.starts_with("[run] `t_end_s` is a key of the physical form"), "{e}");
    let e = scenario_err(&GOOD.replace("eps_x = 0.5", "eps_x = nan"));
    assert!(e.starts_with("`eps_x` = nan is out of range"), "{e}");
    let e = scenario_err(&GOOD.replace("[run]", "[run]\neps_xy = 0.5"));
    assert!(e.starts_with("`eps_xy` belongs in [dimensionless], not in [run]"), "{e}");
    let e = scenario_err(&format!("{GOOD}[output]\nx = 1\n"));
    assert!(e.starts_with("unknown table [output]"), "{e}");
    let e = scenario_err(&GOOD.replace("[run]", "[run]\nmethod = \"euler\""));
    assert!(e.contains("euler"), "{e}");
    let e = scenario_err("[run]\nt_end = 1.0\noutput_dt = 0.1\n");
    assert!(e.contains("no parameters"), "{e}");
    let e = scenario_err(&format!("{GOOD}\n[slope]\nangle_deg = 30.0\n"));
    assert!(e.contains("not both"), "{e}");
    assert!(
        Scenario::from_toml(&GOOD.replace("xi = 10.0", "xi = \"inf\""), "t").unwrap().params.tunables.xi.is_infinite()
    );
}

#[test]
fn sweep_cases_apply_their_values_and_refuse_out_of_range_cases() {
    let s = Scenario::from_toml(&format!("{GOOD}\n[sweep]\nparameter = \"eps_x\"\nvalues = [0.1, 0.2, 0.5]\n"), "t")
        .unwrap();
    assert_eq!(s.cases(), 3);
    assert_eq!(s.case(1).unwrap().params.eps_x, 0.2);
    assert!(s.case(3).unwrap_err().to_string().contains("does not exist"));
    let s =
        Scenario::from_toml(&format!("{GOOD}\n[sweep]\nparameter = \"xi\"\nvalues = [1.0, \"inf\"]\n"), "t").unwrap();
    assert!(s.case(1).unwrap().params.tunables.xi.is_infinite());
}
