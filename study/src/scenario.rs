//! The study's scenarios and their high-accuracy references.

use avalanche_simsol::model::Form;
use avalanche_simsol::scenario::{InputValue, Inputs, Scenario};
use avalanche_simsol::{Parameters, Tunables};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One scenario of `study/scenarios.json`: the core's scenario (read from the same keys as a
/// scenario file's dimensionless form) with the study's own fields.
#[derive(Debug, Clone)]
pub struct StudyScenario {
    pub name: String,
    pub title: String,
    /// Directory of the reference, relative to the repository root.
    pub reference: String,
    /// Slope changes during the run: (t, ζ in degrees).
    pub slope_schedule: Vec<(f64, f64)>,
    pub scenario: Scenario,
    /// End time and output interval, dimensionless.
    pub t_end: f64,
    pub output_dt: f64,
}

/// The study's own fields of a row; every other key is a parameter.
const OWN: [&str; 4] = ["name", "title", "reference", "slope_schedule"];

#[derive(Deserialize)]
struct Row {
    name: String,
    title: String,
    #[serde(default)]
    reference: String,
    #[serde(default)]
    slope_schedule: Vec<(f64, f64)>,
    #[serde(flatten)]
    values: BTreeMap<String, InputValue>,
}

#[derive(Deserialize)]
struct File {
    scenarios: Vec<Row>,
}

/// Reads the scenario set.
pub fn load(path: &Path) -> Result<Vec<StudyScenario>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let f: File = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    f.scenarios
        .into_iter()
        .map(|r| {
            let pairs = r.values.iter().map(|(k, v)| (k.as_str(), v));
            let inputs =
                Inputs::from_pairs(Form::Dimensionless, pairs, &OWN).map_err(|e| format!("{}: {e}", r.name))?;
            StudyScenario::new(r.name, r.title, r.reference, r.slope_schedule, inputs)
        })
        .collect()
}

impl StudyScenario {
    pub fn new(
        name: String,
        title: String,
        reference: String,
        slope_schedule: Vec<(f64, f64)>,
        inputs: Inputs,
    ) -> Result<Self, String> {
        let scenario = Scenario::new(name.clone(), None, inputs, None).map_err(|e| format!("{name}: {e}"))?;
        let (t_end, output_dt) = (scenario.t_end, scenario.output_dt);
        Ok(StudyScenario { name, title, reference, slope_schedule, scenario, t_end, output_dt })
    }

    /// The same scenario ending at `t_end` instead.
    pub fn until(&self, t_end: f64) -> Result<Self, String> {
        let scenario = self.scenario.with("t_end", t_end).map_err(|e| e.to_string())?;
        Ok(StudyScenario { scenario, t_end, ..self.clone() })
    }

    pub fn parameters(&self) -> Parameters {
        self.scenario.params
    }

    /// The tunables after a slope change to `zeta_deg`.
    pub fn tunables_with_slope(&self, zeta_deg: f64) -> Tunables {
        let mut t = self.parameters().tunables;
        t.zeta = zeta_deg.to_radians();
        t
    }

    /// The output grid `k·dt` (as the core's runner and the oracle build it).
    pub fn grid(&self) -> Vec<f64> {
        avalanche_simsol::runner::output_times(self.t_end, self.output_dt).collect()
    }

    pub fn reference_path(&self, root: &Path) -> PathBuf {
        root.join(&self.reference).join(format!("{}.csv", self.name))
    }
}

/// A reference trajectory: the six states on the output grid, and the events that matter
/// (x_switch, y_switch, deposit; not the series hand-over).
#[derive(Debug, Clone)]
pub struct Reference {
    pub t: Vec<f64>,
    pub y: Vec<[f64; 6]>,
    pub events: Vec<(String, f64)>,
}

/// Reads `<dir>/<name>.csv` (`t,x_c,u_c,g,g_dot,f,f_dot[,mode]`) and `<name>_events.csv`.
pub fn load_reference(root: &Path, sc: &StudyScenario) -> Result<Reference, String> {
    let p = sc.reference_path(root);
    let text = std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
    let mut t = Vec::new();
    let mut y = Vec::new();
    for (i, line) in text.lines().enumerate().skip(1) {
        let cols: Vec<&str> = line.split(',').collect();
        if cols.len() < 7 {
            return Err(format!("{}:{}: expected 7 columns", p.display(), i + 1));
        }
        let v: Result<Vec<f64>, _> = cols[..7].iter().map(|c| c.parse::<f64>()).collect();
        let v = v.map_err(|e| format!("{}:{}: {e}", p.display(), i + 1))?;
        t.push(v[0]);
        y.push([v[1], v[2], v[3], v[4], v[5], v[6]]);
    }
    let pe = root.join(&sc.reference).join(format!("{}_events.csv", sc.name));
    let text = std::fs::read_to_string(&pe).map_err(|e| format!("cannot read {}: {e}", pe.display()))?;
    let mut events = Vec::new();
    for line in text.lines().skip(1) {
        let mut cols = line.splitn(3, ',');
        let (Some(te), Some(kind)) = (cols.next(), cols.next()) else { continue };
        if kind == "handover" {
            continue;
        }
        let te: f64 = te.parse().map_err(|e| format!("{}: {e}", pe.display()))?;
        events.push((kind.to_string(), te));
    }
    let grid = sc.grid();
    if grid.len() != t.len() || grid.iter().zip(&t).any(|(a, b)| (a - b).abs() > 1e-9) {
        return Err(format!(
            "{}: its time grid is not the scenario's ({} rows, expected {})",
            p.display(),
            t.len(),
            grid.len()
        ));
    }
    Ok(Reference { t, y, events })
}
