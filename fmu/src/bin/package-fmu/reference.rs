//! The reference results of the layered standard `org.fmi-standard.fmi-ls-ref`, in each archive's
//! `extra/org.fmi-standard.fmi-ls-ref/`: the layered standard's manifest and `reference.csv`,
//! the outputs of the default experiment (the default scenario, 0 to 60 s every 0.5 s,
//! tolerance 1e-8) computed by the native simulation, not by the FMU (a test runs the FMU
//! against it).

use avalanche_fmu::model_description::{DEFAULT_STEP_SIZE, DEFAULT_STOP_TIME};
use avalanche_fmu::variables::Settings;
use avalanche_simsol::Simulation;
use avalanche_simsol::outputs::{Kind, OUTPUTS, Record};

/// The folder in the archive.
pub const FOLDER: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// `fmi-ls-manifest.xml`.
pub fn manifest() -> String {
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiLayeredStandardManifest\n  \
         xmlns:fmi-ls=\"http://fmi-standard.org/fmi-ls-manifest\"\n  \
         fmi-ls:fmi-ls-name=\"org.fmi-standard.fmi-ls-ref\"\n  fmi-ls:fmi-ls-version=\"1.0.0\"\n  \
         fmi-ls:fmi-ls-description=\"Reference results: reference.csv, the outputs of the default experiment \
         (0 to {} s every {} s, tolerance {}) from the native simulation of avalanche-simsol\"/>\n",
        DEFAULT_STOP_TIME,
        DEFAULT_STEP_SIZE,
        Settings::default().get(avalanche_simsol::model::ParamId::Rtol)
    )
}

/// `reference.csv`: `time` and every output of the run's CSV groups (physical and discrete) by
/// its FMU name, at each output time of the default experiment; reals as they read back
/// exactly, modes by their enumeration value, booleans 0 or 1.
pub fn csv() -> Result<String, String> {
    let (params, opts) = Settings::default().parameters(None).map_err(|e| format!("the default scenario: {e}"))?;
    let mut sim = Simulation::new(params, opts).map_err(|e| format!("the default scenario: {e}"))?;
    let ts = params.scales.time();
    let columns: Vec<_> = OUTPUTS.iter().filter(|o| o.name != "time" && o.group.in_run_csv()).collect();
    let mut out = String::from("time");
    for o in &columns {
        out.push(',');
        out.push_str(o.name);
    }
    out.push('\n');
    let n = (DEFAULT_STOP_TIME / DEFAULT_STEP_SIZE).round() as usize;
    for k in 0..=n {
        let t = k as f64 * DEFAULT_STEP_SIZE;
        sim.advance_to(t / ts).map_err(|e| format!("the default experiment at {t} s: {e}"))?;
        let r = Record::of(&sim);
        out.push_str(&format!("{t:?}"));
        for o in &columns {
            let v = (o.value)(&r).number();
            match o.kind {
                Kind::Real => out.push_str(&format!(",{v:?}")),
                _ => out.push_str(&format!(",{}", v as i64)),
            }
        }
        out.push('\n');
    }
    Ok(out)
}
