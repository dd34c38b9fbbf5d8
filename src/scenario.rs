//! Scenario files (TOML, read with serde) in either parameter form, with an optional sweep of
//! one parameter (the family of curves of a figure panel).

use crate::model::{DimensionlessInputs, Parameters, PhysicalInputs};
use crate::simulation::{Model, Options};
use crate::solver::{Method, Tolerances};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// A scenario that could not be read: the message says what and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError(pub String);

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ScenarioError {}

/// A number, or "inf" / "infinity" for no Voellmy drag.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
enum MaybeInf {
    Num(f64),
    Word(InfWord),
}

#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
enum InfWord {
    #[serde(rename = "inf", alias = "infinity", alias = "Inf", alias = "Infinity")]
    Inf,
}

impl MaybeInf {
    fn value(self) -> f64 {
        match self {
            MaybeInf::Num(v) => v,
            MaybeInf::Word(_) => f64::INFINITY,
        }
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    description: Option<String>,
    dimensionless: Option<Dimless>,
    pile: Option<Pile>,
    friction: Option<Friction>,
    slope: Option<Slope>,
    run: Run,
    sweep: Option<Sweep>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Dimless {
    eps_x: f64,
    eps_xy: f64,
    xi: MaybeInf,
    zeta_deg: f64,
    phi_deg: f64,
    delta_front_deg: f64,
    delta_rear_deg: f64,
    #[serde(default)]
    u0: f64,
    #[serde(default = "one")]
    length_scale_m: f64,
    #[serde(default = "gravity")]
    gravity_m_per_s2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Pile {
    semi_length_m: f64,
    semi_width_m: f64,
    height_m: f64,
    #[serde(default)]
    initial_speed_m_per_s: f64,
    #[serde(default = "gravity")]
    gravity_m_per_s2: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Friction {
    internal_deg: f64,
    bed_front_deg: f64,
    bed_rear_deg: f64,
    voellmy_xi_m_per_s2: Option<MaybeInf>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Slope {
    angle_deg: f64,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Run {
    t_end: Option<f64>,
    output_dt: Option<f64>,
    t_end_s: Option<f64>,
    output_dt_s: Option<f64>,
    method: Option<Method>,
    rtol: Option<f64>,
    atol: Option<f64>,
    /// Step of the fixed-step method, in the scenario's time unit.
    rk4_step: Option<f64>,
    model: Option<Model>,
}

/// The family of one figure panel: `parameter` (a key of `[dimensionless]`, or `section.key`)
/// takes each of `values` in turn.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub parameter: String,
    pub values: Vec<MaybeInfPub>,
}

/// A sweep value: a number or "inf".
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(transparent)]
pub struct MaybeInfPub(MaybeInf);

impl MaybeInfPub {
    pub fn value(self) -> f64 {
        self.0.value()
    }
}

fn one() -> f64 {
    1.0
}
fn gravity() -> f64 {
    9.81
}

/// The form the scenario was written in; it sets the unit of times given and written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    Physical,
    Dimensionless,
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    pub name: String,
    pub description: Option<String>,
    pub form: Form,
    pub params: Parameters,
    pub options: Options,
    /// End time, dimensionless.
    pub t_end: f64,
    /// Output interval, dimensionless.
    pub output_dt: f64,
    pub sweep: Option<Sweep>,
    /// The table the scenario was read from (to apply sweep cases).
    source: toml::Table,
}

impl Scenario {
    /// Reads a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let text =
            std::fs::read_to_string(path).map_err(|e| ScenarioError(format!("cannot read {}: {e}", path.display())))?;
        let name = path.file_stem().map_or("scenario".into(), |s| s.to_string_lossy().into_owned());
        Self::from_toml(&text, &name).map_err(|e| ScenarioError(format!("{}: {}", path.display(), e.0)))
    }

    /// Parses a scenario from TOML text.
    pub fn from_toml(text: &str, default_name: &str) -> Result<Self, ScenarioError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| ScenarioError(e.to_string()))?;
        Self::from_table(table, default_name)
    }

    fn from_table(table: toml::Table, default_name: &str) -> Result<Self, ScenarioError> {
        let file: File = table.clone().try_into().map_err(|e: toml::de::Error| ScenarioError(e.to_string()))?;
        let (form, params) = match (&file.dimensionless, &file.pile, &file.friction, &file.slope) {
            (Some(d), None, None, None) => (
                Form::Dimensionless,
                Parameters::from_dimensionless(&DimensionlessInputs {
                    eps_x: d.eps_x,
                    eps_xy: d.eps_xy,
                    xi: d.xi.value(),
                    zeta: d.zeta_deg.to_radians(),
                    phi: d.phi_deg.to_radians(),
                    delta_front: d.delta_front_deg.to_radians(),
                    delta_rear: d.delta_rear_deg.to_radians(),
                    u0: d.u0,
                    length_scale_m: d.length_scale_m,
                    gravity_m_per_s2: d.gravity_m_per_s2,
                }),
            ),
            (None, Some(p), Some(f), Some(s)) => (
                Form::Physical,
                Parameters::from_physical(&PhysicalInputs {
                    semi_length_m: p.semi_length_m,
                    semi_width_m: p.semi_width_m,
                    height_m: p.height_m,
                    gravity_m_per_s2: p.gravity_m_per_s2,
                    slope_rad: s.angle_deg.to_radians(),
                    internal_friction_rad: f.internal_deg.to_radians(),
                    bed_front_rad: f.bed_front_deg.to_radians(),
                    bed_rear_rad: f.bed_rear_deg.to_radians(),
                    voellmy_xi_m_per_s2: f.voellmy_xi_m_per_s2.map_or(f64::INFINITY, MaybeInf::value),
                    u0_m_per_s: p.initial_speed_m_per_s,
                }),
            ),
            (None, None, None, None) => {
                return Err(ScenarioError(
                    "no parameters: give either a [dimensionless] table or the physical tables [pile], [friction] and [slope]".into(),
                ));
            }
            (Some(_), _, _, _) => {
                return Err(ScenarioError(
                    "give either [dimensionless] or the physical tables [pile], [friction], [slope], not both".into(),
                ));
            }
            _ => {
                return Err(ScenarioError(
                    "the physical form needs all three tables [pile], [friction] and [slope]".into(),
                ));
            }
        };
        let params = params.map_err(|e| ScenarioError(format!("{e}")))?;
        let time_scale = match form {
            Form::Physical => params.scales.time(),
            Form::Dimensionless => 1.0,
        };
        let r = &file.run;
        let pick = |dimless: Option<f64>, phys: Option<f64>, what: &str| -> Result<f64, ScenarioError> {
            match (form, dimless, phys) {
                (Form::Dimensionless, Some(v), None) => Ok(v),
                (Form::Physical, None, Some(v)) => Ok(v / time_scale),
                (Form::Dimensionless, _, Some(_)) => Err(ScenarioError(format!(
                    "[run] {what}_s is for the physical form; the dimensionless form takes {what}"
                ))),
                (Form::Physical, Some(_), _) => Err(ScenarioError(format!(
                    "[run] {what} is for the dimensionless form; the physical form takes {what}_s (seconds)"
                ))),
                (Form::Dimensionless, None, None) => {
                    Err(ScenarioError(format!("[run] needs {what} (dimensionless time)")))
                }
                (Form::Physical, None, None) => Err(ScenarioError(format!("[run] needs {what}_s (seconds)"))),
            }
        };
        let t_end = pick(r.t_end, r.t_end_s, "t_end")?;
        let output_dt = pick(r.output_dt, r.output_dt_s, "output_dt")?;
        let defaults = Options::default();
        let options = Options {
            method: r.method.unwrap_or(defaults.method),
            tol: Tolerances {
                rtol: r.rtol.unwrap_or(defaults.tol.rtol),
                atol: r.atol.unwrap_or(defaults.tol.atol),
                h_fixed: r.rk4_step.map_or(defaults.tol.h_fixed, |h| h / time_scale),
                h_max: defaults.tol.h_max,
            },
            model: r.model.unwrap_or_default(),
        };
        let s = Scenario {
            name: file.name.clone().unwrap_or_else(|| default_name.to_string()),
            description: file.description.clone(),
            form,
            params,
            options,
            t_end,
            output_dt,
            sweep: file.sweep.clone(),
            source: table,
        };
        s.validate_run()?;
        Ok(s)
    }

    /// Checks the run settings (times and numerical options).
    pub fn validate_run(&self) -> Result<(), ScenarioError> {
        if !(self.t_end.is_finite() && self.t_end >= 0.0) {
            return Err(ScenarioError(format!("t_end = {} must be a finite time ≥ 0", self.t_end)));
        }
        if !(self.output_dt.is_finite() && self.output_dt > 0.0) {
            return Err(ScenarioError(format!("output_dt = {} must be a finite interval > 0", self.output_dt)));
        }
        if self.t_end / self.output_dt > 1e8 {
            return Err(ScenarioError(format!(
                "t_end / output_dt = {:e} rows is more than 1e8: choose a larger output_dt",
                self.t_end / self.output_dt
            )));
        }
        self.options.validate().map_err(|e| ScenarioError(e.to_string()))
    }

    /// The number of cases of the sweep (1 without a sweep).
    pub fn cases(&self) -> usize {
        self.sweep.as_ref().map_or(1, |s| s.values.len())
    }

    /// The scenario with the sweep's `k`-th value applied.
    pub fn case(&self, k: usize) -> Result<Scenario, ScenarioError> {
        let Some(sweep) = &self.sweep else {
            return if k == 0 {
                Ok(self.clone())
            } else {
                Err(ScenarioError(format!("case {k}: the scenario has no [sweep]")))
            };
        };
        let v = sweep.values.get(k).ok_or_else(|| {
            ScenarioError(format!(
                "case {k} does not exist: the sweep of {} has {} values (0..{})",
                sweep.parameter,
                sweep.values.len(),
                sweep.values.len().saturating_sub(1)
            ))
        })?;
        let (section, key) = match sweep.parameter.split_once('.') {
            Some((s, k)) => (s.to_string(), k.to_string()),
            None => ("dimensionless".to_string(), sweep.parameter.clone()),
        };
        let mut table = self.source.clone();
        let sec = table
            .get_mut(&section)
            .and_then(|s| s.as_table_mut())
            .ok_or_else(|| ScenarioError(format!("sweep parameter {}: no table [{section}]", sweep.parameter)))?;
        let val = v.value();
        sec.insert(key, if val.is_infinite() { toml::Value::String("inf".into()) } else { toml::Value::Float(val) });
        let mut s = Scenario::from_table(table, &self.name)?;
        s.name = format!(
            "{}[{}={}]",
            self.name,
            sweep.parameter,
            if val.is_infinite() { "inf".into() } else { format!("{val}") }
        );
        Ok(s)
    }

    /// Converts a time given in the scenario's unit to dimensionless time.
    pub fn to_dimensionless_time(&self, t: f64) -> f64 {
        match self.form {
            Form::Physical => t / self.params.scales.time(),
            Form::Dimensionless => t,
        }
    }
}
