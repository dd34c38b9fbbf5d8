//! The FMU from outside: the shipped descriptions against the table, the dependency tree, and
//! the FMU's exported functions of both versions against the same simulation advanced directly
//! in Rust. (The C programs of tests/c are compiled and run by tests/python/test_fmu_c_abi.py
//! against the shared library of the packaged FMUs.)

mod common;

use avalanche_fmu::ffi3::*;
use avalanche_fmu::fmi2::*;
use avalanche_fmu::fmi3::{fmi3Instance, fmi3OK};
use avalanche_fmu::state_machine::Version;
use avalanche_simsol::scenario::Scenario;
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
    let (params, opts) = d.parameters(None).unwrap();
    assert_eq!(params, s.params);
    assert_eq!(opts, s.options);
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
