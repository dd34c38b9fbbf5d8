//! The FMU from outside: the shipped descriptions against the table, the dependency tree, and
//! the FMU's exported functions of both versions against the same simulation advanced directly
//! in Rust, its probes and sections against the core's stations. (The C programs of tests/c are
//! compiled and run by tests/python/test_fmu_c_abi.py against the shared library of the packaged
//! FMUs.)

mod common;

use avalanche_fmu::ffi3::*;
use avalanche_fmu::fmi2::*;
use avalanche_fmu::fmi3::{fmi3Instance, fmi3OK};
use avalanche_fmu::state_machine::Version;
use avalanche_simsol::field::Units;
use avalanche_simsol::field::history::{Scan, Timeline, Work};
use avalanche_simsol::field::stations::Stations;
use avalanche_simsol::outputs::{Group, Kind, OUTPUTS, Output, Record};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::Budget;
use avalanche_simsol::{Parameters, Simulation};
use common::{Fmu, fig4, fig4_settings, points, vrs};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::ptr;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

#[test]
fn shipped_model_descriptions_are_the_generated_ones() {
    for (file, version) in [("modelDescription.xml", Version::Fmi2), ("fmu/modelDescription.fmi3.xml", Version::Fmi3)] {
        let shipped = std::fs::read_to_string(repo().join(file)).unwrap_or_default();
        let fresh = avalanche_fmu::model_description(version);
        if shipped != fresh {
            let line = shipped.lines().zip(fresh.lines()).position(|(a, b)| a != b).map_or(0, |i| i + 1);
            panic!(
                "{file} differs from the variable table (first at line {line}): regenerate both with\n  cargo run -p avalanche-fmu --bin gen-model-description -- modelDescription.xml fmu/modelDescription.fmi3.xml"
            );
        }
    }
}

#[test]
fn fmu_links_neither_zenoh_nor_an_async_runtime() {
    let out = Command::new(env!("CARGO"))
        .args(["tree", "-p", "avalanche-fmu", "-e", "normal,build", "--prefix", "none", "--offline"])
        .current_dir(repo())
        .output()
        .expect("cargo tree runs");
    assert!(out.status.success(), "cargo tree failed: {}", String::from_utf8_lossy(&out.stderr));
    let tree = String::from_utf8_lossy(&out.stdout);
    assert!(tree.contains("avalanche-simsol"), "unexpected tree:\n{tree}");
    for bad in ["zenoh", "tokio", "async-std", "async-io", "smol"] {
        assert!(!tree.lines().any(|l| l.starts_with(bad)), "the FMU depends on {bad}:\n{tree}");
    }
}

#[test]
fn start_values_are_the_default_scenario() {
    let s = Scenario::from_file(&repo().join("examples/physical_100m.toml")).unwrap();
    let d = avalanche_fmu::variables::Settings::default();
    let plan = d.plan(None).unwrap();
    assert_eq!(plan.params, s.params);
    assert_eq!(plan.options, s.options);
    let md = avalanche_fmu::model_description(Version::Fmi2);
    let stop = s.t_end * s.params.scales.time();
    let step = s.output_dt * s.params.scales.time();
    assert!((stop - avalanche_fmu::model_description::DEFAULT_STOP_TIME).abs() < 1e-9, "{stop}");
    assert!((step - avalanche_fmu::model_description::DEFAULT_STEP_SIZE).abs() < 1e-9, "{step}");
    assert!(md.contains("<DefaultExperiment startTime=\"0.0\" stopTime=\"60.0\" tolerance=\"1e-8\" stepSize=\"0.5\""));
}

/// The fixture is the paper's Fig. 4 (examples/fig04_eps_xy_1.toml, eps_x = 0.5) in physical
/// form.
#[test]
fn fig4_is_the_papers_figure_4() {
    let paper = Scenario::from_file(&repo().join("examples/fig04_eps_xy_1.toml")).unwrap().params;
    let p = Parameters::from_physical(&fig4()).unwrap();
    let (a, b) = (p.tunables, paper.tunables);
    for (x, y) in [
        (p.eps_x, paper.eps_x),
        (p.eps_xy, paper.eps_xy),
        (p.phi, paper.phi),
        (p.u0, paper.u0),
        (a.zeta, b.zeta),
        (a.delta_front, b.delta_front),
        (a.delta_rear, b.delta_rear),
        (a.xi, b.xi),
    ] {
        assert!((x - y).abs() < 1e-12, "{x} against {y}");
    }
}

const STATE: [&str; 6] = ["x_c_dimless", "u_c_dimless", "g", "g_dot", "f", "f_dot"];

/// The FMU stepped with h = 0.01 s over Fig. 4 is bit-identical to the simulation advanced
/// directly to the same points.
#[test]
fn fmu_steps_are_bit_identical_to_the_native_simulation() {
    let fmu = Fmu::new("native-compare", fmi2CoSimulation);
    let (names, values) = fig4_settings();
    assert_eq!(fmu.set_real(&names, &values), fmi2OK);
    fmu.init(0.0);
    let params = Parameters::from_physical(&fig4()).unwrap();
    let mut sim = Simulation::new(params, Default::default()).unwrap();
    let ts = params.scales.time();
    let (h, t_end) = (0.01, 10.0 * ts);
    for (k, t) in points(h, t_end).enumerate() {
        assert_eq!(fmu.step(t, h), fmi2OK);
        sim.advance_to((t + h) / ts).unwrap();
        let steps = k + 1;
        if steps % 97 == 0 {
            let y = sim.state();
            assert_eq!(fmu.get_real(&STATE), y.iter().copied().collect::<Vec<_>>(), "at step {steps}");
        }
    }
    let y = sim.state();
    assert_eq!(fmu.get_real(&STATE), y.iter().copied().collect::<Vec<_>>());
    assert_eq!(sim.mode(), avalanche_simsol::Mode::Stick, "Fig. 4 sticks from t = 6.6");
}

/// An FMI 3.0 Co-Simulation instance, stepped through its exported functions.
struct Fmu3(fmi3Instance);

impl Fmu3 {
    fn new(name: &str) -> Fmu3 {
        let name = CString::new(name).unwrap();
        let token = CString::new(avalanche_fmu::token(Version::Fmi3)).unwrap();
        // SAFETY: valid strings; no callbacks.
        let c = unsafe {
            fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                false,
                false,
                false,
                false,
                ptr::null(),
                0,
                ptr::null_mut(),
                None,
                None,
            )
        };
        assert!(!c.is_null());
        Fmu3(c)
    }
    fn set_real(&self, names: &[&str], values: &[f64]) {
        let vrs = vrs(names);
        // SAFETY: matching lengths.
        assert_eq!(unsafe { fmi3SetFloat64(self.0, vrs.as_ptr(), vrs.len(), values.as_ptr(), values.len()) }, fmi3OK);
    }
    fn get_real(&self, names: &[&str]) -> Vec<f64> {
        let vrs = vrs(names);
        let mut out = vec![0.0; vrs.len()];
        // SAFETY: matching lengths.
        assert_eq!(unsafe { fmi3GetFloat64(self.0, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len()) }, fmi3OK);
        out
    }
    fn step(&self, t: f64, h: f64) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, 0.0);
        // SAFETY: a live instance, valid out-parameters.
        let s = unsafe { fmi3DoStep(self.0, t, h, false, &mut event, &mut terminate, &mut early, &mut last) };
        assert_eq!(s, fmi3OK);
        assert!(!event && !terminate && !early);
        assert_eq!(last, t + h);
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi3FreeInstance(self.0) };
    }
}

/// FMI 3.0 Co-Simulation is the same instance core as FMI 2.0: the same steps give the same
/// bits.
#[test]
fn fmi_3_co_simulation_is_bit_identical_to_fmi_2() {
    let (names, values) = fig4_settings();
    let two = Fmu::new("two", fmi2CoSimulation);
    assert_eq!(two.set_real(&names, &values), fmi2OK);
    two.init(0.0);
    let three = Fmu3::new("three");
    three.set_real(&names, &values);
    // SAFETY: a live instance.
    unsafe {
        assert_eq!(fmi3EnterInitializationMode(three.0, false, 0.0, 0.0, false, 0.0), fmi3OK);
        assert_eq!(fmi3ExitInitializationMode(three.0), fmi3OK);
    }
    let mut t = 0.0;
    for _ in 0..500 {
        assert_eq!(two.step(t, 0.05), fmi2OK);
        three.step(t, 0.05);
        t += 0.05;
        assert_eq!(two.get_real(&STATE), three.get_real(&STATE));
    }
}

#[test]
fn readme_lists_every_variable_with_its_value_reference() {
    let readme = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    for v in avalanche_fmu::variables::variables() {
        let row = format!("| {} | `{}` |", v.vr, v.name);
        assert!(readme.contains(&row), "fmu/README.md has no row {row}");
    }
}

/// The probes of examples/physical_dam.toml and a third one 300 m down-slope, 30 m across; its
/// section and a second one 200 m down-slope; in metres from the release centre.
const DAM_PROBES: [(f64, f64); 3] = [(800.0, 0.0), (800.0, 60.0), (300.0, -30.0)];
const DAM_SECTIONS: [f64; 2] = [800.0, 200.0];

/// An FMI 2.0 Co-Simulation instance of examples/physical_dam.toml (the FMU's default scenario
/// with its density) following [`DAM_PROBES`] and [`DAM_SECTIONS`], initialized at 0.
fn dam_fmu(name: &str, density: f64) -> Fmu {
    let fmu = Fmu::new(name, fmi2CoSimulation);
    let mut names = vec!["flow.density".to_string()];
    let mut values = vec![density];
    for (k, (x, y)) in DAM_PROBES.iter().enumerate() {
        names.extend([format!("probe[{k}].x"), format!("probe[{k}].y")]);
        values.extend([*x, *y]);
    }
    for (k, x) in DAM_SECTIONS.iter().enumerate() {
        names.push(format!("section[{k}].x"));
        values.push(*x);
    }
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    assert_eq!(fmu.set_real(&names, &values), fmi2OK);
    let counts = [DAM_PROBES.len() as i32, DAM_SECTIONS.len() as i32];
    assert_eq!(fmu.set_integer(&["probe_count", "section_count"], &counts), fmi2OK);
    fmu.init(0.0);
    fmu
}

/// Every probe and section output, in table order.
fn station_outputs() -> Vec<&'static Output> {
    OUTPUTS.iter().filter(|o| matches!(o.group, Group::Probe | Group::Section)).collect()
}

/// The FMU's values of `outputs` (a Boolean as 0 or 1).
fn fmu_values(fmu: &Fmu, outputs: &[&Output]) -> Vec<f64> {
    outputs
        .iter()
        .map(|o| match o.kind {
            Kind::Boolean => fmu.get_boolean(&[o.name])[0] as i32 as f64,
            _ => fmu.get_real(&[o.name])[0],
        })
        .collect()
}

/// The dam through the FMU, stepped by 0.5 s to 80 s, against the core's `Stations` followed
/// over a plain simulation to the same points (the same steps): every probe and section output
/// bit-identical at every point, the slot not in use at its defaults; the arrivals those the
/// CLI's `probe` locates on the whole run; an FMU state taken before the dam is reached, restored
/// (and serialized into another instance), replays the arrivals and every value bit-exactly.
#[test]
fn probes_and_sections_are_the_cores_stations_and_survive_an_fmu_state() {
    let s = Scenario::from_file(&repo().join("examples/physical_dam.toml")).unwrap();
    let plan = avalanche_fmu::variables::Settings::default().plan(None).unwrap();
    assert_eq!((plan.params, plan.options), (s.params, s.options), "the dam's pile is the FMU's default one");
    let fmu = dam_fmu("dam", s.density);
    let units = Units::new(s.params.scales, s.density);
    let mut sim = Simulation::new(s.params, s.options).unwrap();
    let probes: Vec<(f64, f64)> = DAM_PROBES.iter().map(|&(x, y)| (units.x_of_m(x), units.y_of_m(y))).collect();
    let sections: Vec<f64> = DAM_SECTIONS.iter().map(|&x| units.x_of_m(x)).collect();
    let mut st = Stations::new(&sim, &probes, &sections, s.density).unwrap();
    let outputs = station_outputs();
    let ts = s.params.scales.time();
    let (h, t_end) = (0.5, 80.0);
    let budget = Budget { max_steps: s.options.max_steps, ..Budget::default() };
    let mut saved = None;
    let mut at_saved = Vec::new();
    for t in points(h, t_end) {
        assert_eq!(fmu.step(t, h), fmi2OK);
        let target = ((t + h) / ts).max(sim.t());
        st.advance(&mut sim, target, &mut |_| {}, &budget).unwrap();
        let r = Record::of(&sim).with_stations(&st);
        let core: Vec<f64> = outputs.iter().map(|o| o.value(&r).number()).collect();
        let got = fmu_values(&fmu, &outputs);
        for ((o, a), b) in outputs.iter().zip(&got).zip(&core) {
            assert_eq!(a.to_bits(), b.to_bits(), "{} at {} s: FMU {a}, core {b}", o.name, t + h);
        }
        let unused = &r.stations.probes[DAM_PROBES.len()];
        assert_eq!((unused.depth_m, unused.arrived, unused.arrival_s), (0.0, false, -1.0));
        if saved.is_none() && t + h >= 20.0 {
            assert!(r.stations.probes[2].arrived && !r.stations.probes[0].arrived, "{:?}", r.stations.probes);
            saved = Some(fmu.get_state());
            at_saved = got;
        }
    }
    let end = fmu_values(&fmu, &outputs);
    let arrival: Vec<f64> = fmu.get_real(&["probe[0].arrival_time", "probe[1].arrival_time", "probe[2].arrival_time"]);
    assert!(arrival.iter().all(|a| *a > 0.0), "every probe reached: {arrival:?}");
    let pile = units.volume_m3(std::f64::consts::FRAC_PI_2);
    for v in fmu.get_real(&["section[0].volume", "section[1].volume"]) {
        assert!((v - pile).abs() <= 1e-9 * pile, "the whole pile has passed by 80 s: {v} m3 of {pile} m3");
    }
    // The CLI's `probe`: the whole run to t_end, scanned at once.
    let mut whole = Simulation::new(s.params, s.options).unwrap();
    let tl = Timeline::record(&mut whole, t_end / ts, &Budget::default()).unwrap();
    let scan = Scan::new(&tl, units.eps_xy()).unwrap();
    let mut work = Work::default();
    for (k, &(x, y)) in probes.iter().enumerate() {
        let a = units.time_s(scan.crossings(x, y, &mut work).arrival.unwrap());
        assert!((arrival[k] - a).abs() <= 1e-9, "probe {k}: FMU {} s, whole run {a} s", arrival[k]);
    }
    // Restored: the values at the state's time, the arrivals before it; stepped on, the same end.
    let state = saved.unwrap();
    let bytes = fmu.serialize(state);
    fmu.set_state(state);
    assert_eq!(fmu_values(&fmu, &outputs), at_saved);
    let t_saved = fmu.get_real(&["time"])[0];
    for t in points(h, t_end).filter(|t| *t >= t_saved - 1e-9) {
        assert_eq!(fmu.step(t, h), fmi2OK);
    }
    assert_eq!(fmu_values(&fmu, &outputs), end);
    fmu.free_state(state);
    // Serialized and read by an instance of the default settings (no probes): the state brings
    // its settings and stations.
    let other = Fmu::new("other", fmi2CoSimulation);
    other.init(0.0);
    let state = other.deserialize(&bytes);
    other.set_state(state);
    assert_eq!(fmu_values(&other, &outputs), at_saved);
    for t in points(h, t_end).filter(|t| *t >= t_saved - 1e-9) {
        assert_eq!(other.step(t, h), fmi2OK);
    }
    assert_eq!(fmu_values(&other, &outputs), end);
    other.free_state(state);
}
