//! Scenarios: the values a user gives, by the keys of the parameter table, in either form, and
//! the validated run they make. [`Inputs`] is the one scenario structure of the TOML files, the
//! study's and the tests' JSON data, the CLI's overrides and the Python package; every value goes
//! through the table's ranges, and every message names the key the user wrote.

use crate::model::table::{MAX_ROWS, ParamKind};
use crate::model::{
    DimensionlessInputs, MaybeInf, ParamId, ParamSpec, ParameterError, Parameters, PhysicalInputs, Scales,
};
use crate::simulation::Options;
use crate::solver::Tolerances;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

pub use crate::model::Form;

/// A scenario that could not be read or built: the message says what and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioError(pub String);

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ScenarioError {}

/// A scenario file that could not be read (with the OS error's kind: a missing file, a
/// directory, no permission), or was read and is not a valid scenario.
#[derive(Debug, Clone, PartialEq)]
pub enum FileError {
    Unreadable { kind: std::io::ErrorKind, message: String },
    Invalid(ScenarioError),
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FileError::Unreadable { message, .. } => f.write_str(message),
            FileError::Invalid(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for FileError {}

/// The text of the default scenario, [`Scenario::default_physical`].
pub const DEFAULT_SCENARIO_TOML: &str = include_str!("../examples/physical_100m.toml");

/// The largest scenario file read (a scenario with a thousand probes is about 100 kB).
pub const MAX_SCENARIO_BYTES: u64 = 4 << 20;

/// The sections that hold no parameter of the run: the scenario's description, its sweep, and
/// what the field is evaluated at (read by [`FieldSetup::from_toml`]).
const META: &[&str] = &["name", "description", "sweep", "probe", "section", "grid"];

/// The values of one scenario as a user gives them: by parameter, in the display units of the
/// table (degrees for angles, 1-based positions for a choice), in one form.
#[derive(Debug, Clone, PartialEq)]
pub struct Inputs {
    pub form: Form,
    /// The value given of each parameter, at its [`ParamId::index`] (a flat array: an ensemble
    /// member sets and reads its values without a map's look-ups or allocation).
    values: [Option<Given>; ParamId::COUNT],
}

/// A value as it was given: in the display unit (a file, Python, the CLI), or in SI (the FMU's
/// variables), kept exactly so that neither is converted there and back.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Given {
    Display(f64),
    Si(f64),
}

impl Given {
    fn display(self, spec: &ParamSpec) -> f64 {
        match self {
            Given::Display(v) => v,
            Given::Si(v) => spec.to_display(v),
        }
    }

    fn si(self, spec: &ParamSpec) -> f64 {
        match self {
            Given::Display(v) => spec.to_si(v),
            Given::Si(v) => v,
        }
    }
}

impl Inputs {
    pub fn new(form: Form) -> Self {
        Inputs { form, values: [None; ParamId::COUNT] }
    }

    /// The key of `id` in this form (the name users see in messages).
    pub fn key_of(&self, id: ParamId) -> String {
        key_name(self.form, id)
    }

    /// The parameter of `key` in this form; an unknown key, or one of the other form, is an
    /// error that says which keys there are.
    pub fn spec(&self, key: &str) -> Result<&'static ParamSpec, ScenarioError> {
        if let Some(s) = ParamSpec::by_key(self.form, key) {
            return Ok(s);
        }
        let other = match self.form {
            Form::Physical => Form::Dimensionless,
            Form::Dimensionless => Form::Physical,
        };
        if ParamSpec::by_key(other, key).is_some() {
            return Err(ScenarioError(format!(
                "`{key}` is a key of the {} form, but this scenario is {}: its keys are {}",
                other.name(),
                self.form.name(),
                keys(self.form).join(", ")
            )));
        }
        Err(ScenarioError(format!(
            "unknown key `{key}`: the {} form's keys are {}",
            self.form.name(),
            keys(self.form).join(", ")
        )))
    }

    /// Sets `key` to `value` (in the key's display unit), checked against its range.
    pub fn set(&mut self, key: &str, value: f64) -> Result<(), ScenarioError> {
        let spec = self.spec(key)?;
        self.set_id(spec.id, value)
    }

    /// Sets the parameter `id` to `value` (display unit), checked against its range.
    pub fn set_id(&mut self, id: ParamId, value: f64) -> Result<(), ScenarioError> {
        let spec = id.spec();
        spec.check(spec.to_si(value)).map_err(|e| self.error(&e))?;
        self.values[id.index()] = Some(Given::Display(value));
        Ok(())
    }

    /// Sets the parameter `id` to `value` in SI (an FMU variable's unit), checked against its range
    /// and held as given.
    pub fn set_si(&mut self, id: ParamId, value: f64) -> Result<(), ParameterError> {
        id.spec().check(value)?;
        self.values[id.index()] = Some(Given::Si(value));
        Ok(())
    }

    /// Sets `key` from a word: a choice's name (`method = "rodas4"`), or `inf` for a real that
    /// accepts infinity.
    pub fn set_text(&mut self, key: &str, text: &str) -> Result<(), ScenarioError> {
        let spec = self.spec(key)?;
        match spec.kind {
            ParamKind::Choice { names } => match spec.choice(text) {
                Some(v) => self.set_id(spec.id, v),
                None => Err(ScenarioError(format!("`{key}` = \"{text}\" is not one of {}", names.join(", ")))),
            },
            ParamKind::Real { range, .. } if range.max.is_infinite() => match MaybeInf::parse(text) {
                Some(v) => self.set_id(spec.id, v),
                None => Err(ScenarioError(format!(
                    "`{key}` = \"{text}\" is not a number: give a number in {}, or \"inf\"",
                    spec.allowed()
                ))),
            },
            _ => Err(ScenarioError(format!("`{key}` = \"{text}\" is not a number: give {}", spec.allowed()))),
        }
    }

    /// Sets `key` from a TOML value (a number, or a word as [`Inputs::set_text`] takes).
    fn set_toml(&mut self, key: &str, v: &toml::Value) -> Result<(), ScenarioError> {
        match v {
            toml::Value::Float(x) => self.set(key, *x),
            toml::Value::Integer(i) => self.set(key, *i as f64),
            toml::Value::String(s) => self.set_text(key, s),
            other => {
                let spec = self.spec(key)?;
                Err(ScenarioError(format!("`{key}` = {other} is not a value: give {}", spec.allowed())))
            }
        }
    }

    /// The value of `id` as given (display unit), or its default.
    pub fn get(&self, id: ParamId) -> Option<f64> {
        let spec = id.spec();
        self.values[id.index()].map(|g| g.display(spec)).or(spec.default)
    }

    /// The value of `id` in SI, or the error that it is missing.
    pub fn si(&self, id: ParamId) -> Result<f64, ParameterError> {
        let spec = id.spec();
        match self.values[id.index()] {
            Some(g) => Ok(g.si(spec)),
            None => spec.default_si().ok_or(ParameterError::Missing { id }),
        }
    }

    /// A parameter error in this form's words.
    pub fn error(&self, e: &ParameterError) -> ScenarioError {
        ScenarioError(e.render(&|id| self.key_of(id)))
    }

    /// Every value given, by key, in `ParamId`'s order.
    pub fn given(&self) -> Vec<(&'static str, f64)> {
        ParamId::ALL
            .iter()
            .zip(&self.values)
            .filter_map(|(id, v)| {
                let spec = id.spec();
                v.and_then(|v| spec.key(self.form).map(|k| (k.key, v.display(spec))))
            })
            .collect()
    }

    /// The inputs of a data row that names its values by key (a JSON object of the study or of
    /// the reference data): `value` is a number, or a word as [`Inputs::set_text`] takes; keys
    /// that are not parameters of `form` are left to the caller (`extra` says which may appear).
    pub fn from_pairs<'a>(
        form: Form,
        pairs: impl IntoIterator<Item = (&'a str, &'a InputValue)>,
        extra: &[&str],
    ) -> Result<Self, ScenarioError> {
        let mut inputs = Inputs::new(form);
        for (key, v) in pairs {
            if extra.contains(&key) {
                continue;
            }
            match v {
                InputValue::Number(x) => inputs.set(key, *x)?,
                InputValue::Text(t) => inputs.set_text(key, t)?,
            }
        }
        Ok(inputs)
    }

    /// Reads the parameter tables of a scenario file: every table but the meta sections holds
    /// keys of the form, each in its own section.
    fn from_toml(form: Form, table: &toml::Table) -> Result<Self, ScenarioError> {
        let mut inputs = Inputs::new(form);
        for (section, body) in table {
            if META.contains(&section.as_str()) {
                continue;
            }
            let here = section_keys(form, section);
            if here.is_empty() {
                let shown = if body.is_array() { format!("[[{section}]]") } else { format!("[{section}]") };
                let hint = nearest_table(form, section).map_or(String::new(), |t| format!("did you mean {t}? "));
                return Err(ScenarioError(format!(
                    "unknown table {shown}: {hint}a {} scenario has [{}] (and name, description, [sweep], [[probe]], \
                     [[section]], [grid])",
                    form.name(),
                    sections(form).join("], [")
                )));
            }
            let toml::Value::Table(body) = body else {
                return Err(ScenarioError(format!("`{section}` must be a table [{section}]")));
            };
            for (key, v) in body {
                let spec = match inputs.spec(key) {
                    Ok(s) => s,
                    Err(_)
                        if ParamSpec::by_key(form, key).is_none()
                            && !keys_of_other_form(form).contains(&key.as_str()) =>
                    {
                        return Err(ScenarioError(format!(
                            "unknown key `{key}` in [{section}]: its keys are {}",
                            here.join(", ")
                        )));
                    }
                    Err(e) => return Err(ScenarioError(format!("[{section}] {}", e.0))),
                };
                let want = spec.key(form).map_or("", |k| k.section);
                if want != section {
                    return Err(ScenarioError(format!("`{key}` belongs in [{want}], not in [{section}]")));
                }
                inputs.set_toml(key, v)?;
            }
        }
        Ok(inputs)
    }

    /// The physical inputs (SI) of a physical scenario's values.
    pub fn physical(&self) -> Result<PhysicalInputs, ParameterError> {
        use ParamId::*;
        Ok(PhysicalInputs {
            semi_length_m: self.si(SemiLength)?,
            semi_width_m: self.si(SemiWidth)?,
            height_m: self.si(Height)?,
            gravity_m_per_s2: self.si(Gravity)?,
            slope_rad: self.si(Slope)?,
            internal_friction_rad: self.si(InternalFriction)?,
            bed_front_rad: self.si(BedFront)?,
            bed_rear_rad: self.si(BedRear)?,
            voellmy_xi_m_per_s2: self.si(VoellmyXi)?,
            u0_m_per_s: self.si(InitialSpeed)?,
        })
    }

    /// Validates everything and forms the run's plan, the error in this form's words.
    pub fn build(&self) -> Result<Plan, ScenarioError> {
        self.plan().map_err(|e| self.error(&e))
    }

    /// Validates everything and forms the run's plan, the error typed (for a face that names the
    /// parameters in its own words: the FMU's variables).
    pub fn plan(&self) -> Result<Plan, ParameterError> {
        use ParamId::*;
        let params = match self.form {
            Form::Dimensionless => Parameters::from_dimensionless(&DimensionlessInputs {
                eps_x: self.si(EpsX)?,
                eps_xy: self.si(EpsXy)?,
                xi: self.si(Xi)?,
                zeta: self.si(Slope)?,
                phi: self.si(InternalFriction)?,
                delta_front: self.si(BedFront)?,
                delta_rear: self.si(BedRear)?,
                u0: self.si(U0)?,
                length_scale_m: self.si(LengthScale)?,
                gravity_m_per_s2: self.si(Gravity)?,
            })?,
            Form::Physical => Parameters::from_physical(&self.physical()?)?,
        };
        let time = Times { form: self.form, scales: params.scales };
        let t_end = time.dimensionless(self, TEnd, TEndS)?;
        let output_dt = time.dimensionless(self, OutputDt, OutputDtS)?;
        let rows = (t_end / output_dt).floor() + 1.0;
        if rows > MAX_ROWS {
            return Err(ParameterError::TooManyRows { rows });
        }
        let h_fixed = time.dimensionless(self, Rk4Step, Rk4StepS)?;
        let options = Options {
            method: crate::solver::Method::ALL[self.si(ParamId::Method)? as usize - 1],
            tol: Tolerances { rtol: self.si(Rtol)?, atol: self.si(Atol)?, h_fixed, h_max: f64::INFINITY },
            model: if self.si(ParamId::Model)? == 2.0 {
                crate::simulation::Model::Rigid
            } else {
                crate::simulation::Model::Spreading
            },
            max_steps: self.si(MaxSteps)? as u64,
        };
        options.validate()?;
        Ok(Plan { params, options, t_end, output_dt, density: self.si(ParamId::Density)? })
    }
}

/// A time of the scenario's form made dimensionless (seconds divided by T = sqrt(L_x/g)), and
/// checked against the dimensionless range.
struct Times {
    form: Form,
    scales: Scales,
}

impl Times {
    fn dimensionless(&self, inputs: &Inputs, dimless: ParamId, seconds: ParamId) -> Result<f64, ParameterError> {
        match self.form {
            Form::Dimensionless => inputs.si(dimless),
            Form::Physical if seconds.spec().fallback == Some(dimless) && inputs.values[seconds.index()].is_none() => {
                inputs.si(dimless)
            }
            Form::Physical => {
                let t = inputs.si(seconds)? / self.scales.time();
                let from: &'static [ParamId] = match seconds {
                    ParamId::TEndS => &[ParamId::TEndS, ParamId::SemiLength, ParamId::Gravity],
                    ParamId::OutputDtS => &[ParamId::OutputDtS, ParamId::SemiLength, ParamId::Gravity],
                    _ => &[ParamId::Rk4StepS, ParamId::SemiLength, ParamId::Gravity],
                };
                dimless.spec().check(t).map_err(|_| ParameterError::Derived { id: dimless, value: t, from })?;
                Ok(t)
            }
        }
    }
}

/// The key of `id` in `form`, or its canonical name when it has none there.
fn key_name(form: Form, id: ParamId) -> String {
    let spec = id.spec();
    spec.key(form).map_or(spec.name, |k| k.key).to_string()
}

/// The keys of a form, in the table's order.
fn keys(form: Form) -> Vec<&'static str> {
    crate::model::PARAMETERS.iter().filter_map(|p| p.key(form).map(|k| k.key)).collect()
}

/// The keys of one section of a form.
fn section_keys(form: Form, section: &str) -> Vec<&'static str> {
    crate::model::PARAMETERS
        .iter()
        .filter_map(|p| p.key(form).filter(|k| k.section == section).map(|k| k.key))
        .collect()
}

/// The sections of a form, in the table's order of first use.
fn sections(form: Form) -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for k in crate::model::PARAMETERS.iter().filter_map(|p| p.key(form)) {
        if !out.contains(&k.section) {
            out.push(k.section);
        }
    }
    out
}

/// The table a misspelt table name most likely means (`[[probes]]`: `[[probe]]`): one whose name
/// is within two edits of it, written as a scenario file writes it.
fn nearest_table(form: Form, name: &str) -> Option<String> {
    let tables = sections(form).into_iter().map(|t| format!("[{t}]"));
    let meta = ["[sweep]", "[[probe]]", "[[section]]", "[grid]"].map(String::from);
    let name = name.to_ascii_lowercase();
    tables
        .chain(meta)
        .map(|t| (edits(&name, t.trim_matches(['[', ']'])), t))
        .filter(|(d, _)| *d <= 2 && *d < name.len())
        .min_by_key(|(d, _)| *d)
        .map(|(_, t)| t)
}

/// The Levenshtein distance of two short names.
fn edits(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diag = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let next = (row[j + 1] + 1).min(row[j] + 1).min(diag + usize::from(ca != *cb));
            diag = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

/// The keys of the form other than `form`.
fn keys_of_other_form(form: Form) -> Vec<&'static str> {
    keys(match form {
        Form::Physical => Form::Dimensionless,
        Form::Dimensionless => Form::Physical,
    })
}

/// A value as data files write it: a number, or a word (a choice's name, `inf`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(untagged)]
pub enum InputValue {
    Number(f64),
    Text(String),
}

/// The validated plan of the run a scenario's inputs make: what [`crate::runner::start`] builds
/// the run from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plan {
    pub params: Parameters,
    pub options: Options,
    /// End time, dimensionless.
    pub t_end: f64,
    /// Output interval, dimensionless.
    pub output_dt: f64,
    /// Flow density ρ [kg/m³] of the dynamic pressure ρ|u|².
    pub density: f64,
}

/// The family of one figure panel: `parameter` (a key of the scenario's form) takes each of
/// `values` in turn.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    pub parameter: String,
    pub values: Vec<MaybeInf>,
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
    /// Flow density ρ [kg/m³] of the dynamic pressure ρ|u|².
    pub density: f64,
    pub sweep: Option<Sweep>,
    /// The values it was built from.
    pub inputs: Inputs,
    /// Probes, sections and raster frame for the field.
    pub field: FieldSetup,
}

impl Scenario {
    /// Reads a scenario file: a regular file of at most [`MAX_SCENARIO_BYTES`], refused before it
    /// is read otherwise (a device, a pipe, a huge file).
    pub fn from_file(path: &Path) -> Result<Self, FileError> {
        let text = crate::files::read_text(path, MAX_SCENARIO_BYTES, "scenario file")
            .map_err(|e| FileError::Unreadable { kind: e.kind, message: e.message })?;
        let name = path.file_stem().map_or("scenario".into(), |s| s.to_string_lossy().into_owned());
        Self::from_toml(&text, &name)
            .map_err(|e| FileError::Invalid(ScenarioError(format!("{}: {}", path.display(), e.0))))
    }

    /// Parses a scenario from TOML text.
    pub fn from_toml(text: &str, default_name: &str) -> Result<Self, ScenarioError> {
        let table: toml::Table = text.parse().map_err(|e: toml::de::Error| ScenarioError(e.to_string()))?;
        let text_of = |key: &str| -> Result<Option<String>, ScenarioError> {
            match table.get(key) {
                None => Ok(None),
                Some(toml::Value::String(s)) => Ok(Some(s.clone())),
                Some(v) => Err(ScenarioError(format!("`{key}` must be a string, not {v}"))),
            }
        };
        let name = text_of("name")?.unwrap_or_else(|| default_name.to_string());
        let description = text_of("description")?;
        let sweep = match table.get("sweep") {
            None => None,
            Some(v) => {
                Some(v.clone().try_into::<Sweep>().map_err(|e| ScenarioError(format!("[sweep]: {}", e.message())))?)
            }
        };
        let form = form_of(&table)?;
        let inputs = Inputs::from_toml(form, &table)?;
        let field = FieldSetup::from_toml(&table)?;
        Self::new(name, description, inputs, sweep)?.with_field(field)
    }

    /// The default scenario, `examples/physical_100m.toml`: the FMU's start values and every
    /// face's defaults are this scenario's values, read from that file (not copied from it).
    pub fn default_physical() -> Scenario {
        Scenario::from_toml(DEFAULT_SCENARIO_TOML, "physical_100m").expect("examples/physical_100m.toml is valid")
    }

    /// The validated plan of the run (what [`crate::runner::start`] builds the run from).
    pub fn plan(&self) -> Plan {
        Plan {
            params: self.params,
            options: self.options,
            t_end: self.t_end,
            output_dt: self.output_dt,
            density: self.density,
        }
    }

    /// The scenario with the probes, sections and raster frame of `field`, checked: each a
    /// name that can name its outputs (`<name>.<quantity>`), no name twice, positions in range.
    pub fn with_field(self, field: FieldSetup) -> Result<Scenario, ScenarioError> {
        field.check().map_err(ScenarioError)?;
        Ok(Scenario { field, ..self })
    }

    /// The scenario with other inputs, validated again (its name, description, sweep and field
    /// setup kept).
    pub fn with_inputs(&self, inputs: Inputs) -> Result<Scenario, ScenarioError> {
        self.rebuilt(inputs)
    }

    /// A scenario from its inputs.
    pub fn new(
        name: String,
        description: Option<String>,
        inputs: Inputs,
        sweep: Option<Sweep>,
    ) -> Result<Self, ScenarioError> {
        let run = inputs.build()?;
        Ok(Scenario {
            name,
            description,
            form: inputs.form,
            params: run.params,
            options: run.options,
            t_end: run.t_end,
            output_dt: run.output_dt,
            density: run.density,
            sweep,
            inputs,
            field: FieldSetup::default(),
        })
    }

    /// The scenario with `key` set to `value` (display unit), validated again.
    pub fn with(&self, key: &str, value: f64) -> Result<Scenario, ScenarioError> {
        let mut inputs = self.inputs.clone();
        inputs.set(key, value)?;
        self.rebuilt(inputs)
    }

    /// The scenario with each `key` set to its `value` (display units), validated once, after all
    /// are set: a new `t_end` and `output_dt` are checked together, as the run will have them. The
    /// error says which value is out of its own range (`Some(index)`), or that the values together
    /// make no valid run (`None`).
    pub fn with_all(&self, values: &[(&str, f64)]) -> Result<Scenario, (Option<usize>, ScenarioError)> {
        let mut inputs = self.inputs.clone();
        for (i, (key, value)) in values.iter().enumerate() {
            inputs.set(key, *value).map_err(|e| (Some(i), e))?;
        }
        self.rebuilt(inputs).map_err(|e| (None, e))
    }

    /// The scenario with `key` set from a word (a method's name, `inf`), validated again.
    pub fn with_text(&self, key: &str, text: &str) -> Result<Scenario, ScenarioError> {
        let mut inputs = self.inputs.clone();
        inputs.set_text(key, text)?;
        self.rebuilt(inputs)
    }

    /// The scenario with other inputs (its field setup kept).
    fn rebuilt(&self, inputs: Inputs) -> Result<Scenario, ScenarioError> {
        let s = Scenario::new(self.name.clone(), self.description.clone(), inputs, self.sweep.clone())?;
        Ok(Scenario { field: self.field.clone(), ..s })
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
        let key = sweep.parameter.rsplit('.').next().unwrap_or_default();
        let mut s = self.with(key, v.0).map_err(|e| ScenarioError(format!("[sweep] case {k}: {}", e.0)))?;
        let shown = if v.0.is_infinite() { "inf".to_string() } else { format!("{}", v.0) };
        s.name = format!("{}[{}={shown}]", self.name, sweep.parameter);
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

/// The form of a scenario file: [dimensionless], or the physical tables [pile], [friction],
/// [slope].
fn form_of(table: &toml::Table) -> Result<Form, ScenarioError> {
    let has = |s: &str| table.contains_key(s);
    let physical = ["pile", "friction", "slope"];
    match (has("dimensionless"), physical.iter().filter(|s| has(s)).count()) {
        (true, 0) => Ok(Form::Dimensionless),
        (false, 3) => Ok(Form::Physical),
        (false, 0) => Err(ScenarioError(
            "no parameters: give either a [dimensionless] table or the physical tables [pile], [friction] and [slope]"
                .into(),
        )),
        (true, _) => Err(ScenarioError(
            "give either [dimensionless] or the physical tables [pile], [friction], [slope], not both".into(),
        )),
        (false, _) => {
            let missing: Vec<&str> = physical.iter().copied().filter(|s| !has(s)).collect();
            Err(ScenarioError(format!(
                "the physical form needs all three tables [pile], [friction] and [slope]: [{}] is missing",
                missing.join("], [")
            )))
        }
    }
}

/// A length as a scenario gives it: metres on the plane, or dimensionless (`L_x` down-slope,
/// `L_y` across).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Length {
    Metres(f64),
    Scaled(f64),
}

impl Length {
    /// Down-slope, dimensionless (unit `L_x`).
    pub fn x(self, units: &crate::field::Units) -> f64 {
        match self {
            Length::Metres(v) => units.x_of_m(v),
            Length::Scaled(v) => v,
        }
    }

    /// Across the slope, dimensionless (unit `L_y`).
    pub fn y(self, units: &crate::field::Units) -> f64 {
        match self {
            Length::Metres(v) => units.y_of_m(v),
            Length::Scaled(v) => v,
        }
    }
}

/// A probe: a point on the plane, from the release centre (`x` down-slope, `y` across).
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSpec {
    pub name: String,
    pub x: Length,
    pub y: Length,
}

/// A section: the line `x = x_s` across the slope.
#[derive(Debug, Clone, PartialEq)]
pub struct SectionSpec {
    pub name: String,
    pub x: Length,
}

/// What a scenario asks of the field: probes `[[probe]]`, sections `[[section]]` and where the
/// release centre lies in the raster frame `[grid]`.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldSetup {
    pub probes: Vec<ProbeSpec>,
    pub sections: Vec<SectionSpec>,
    /// The release centre in the raster frame [m].
    pub x0_m: f64,
    pub y0_m: f64,
}

impl Default for FieldSetup {
    fn default() -> Self {
        FieldSetup { probes: Vec::new(), sections: Vec::new(), x0_m: 0.0, y0_m: 0.0 }
    }
}

/// A key of the field's tables: where it is written, its unit, closed accepted range and
/// default (the field's rows of the parameter table, checked and reported the same way).
#[derive(Debug, Clone, Copy)]
pub struct FieldKey {
    pub section: &'static str,
    pub key: &'static str,
    pub unit: &'static str,
    pub range: crate::model::table::Range,
    pub default: Option<f64>,
    pub description: &'static str,
}

const fn field_key(
    section: &'static str,
    key: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    default: Option<f64>,
    description: &'static str,
) -> FieldKey {
    FieldKey { section, key, unit, range: crate::model::table::Range { min, max }, default, description }
}

/// Farthest probe or section from the release centre: 1e9 m, or 1e6 semi-axes.
const FAR_M: f64 = 1e9;
const FAR: f64 = 1e6;

/// Every key of `[grid]`, `[[probe]]` and `[[section]]` (besides the probes' and sections'
/// `name`).
pub const FIELD_KEYS: &[FieldKey] = &[
    field_key(
        "grid",
        "x0_m",
        "m",
        -FAR_M,
        FAR_M,
        Some(0.0),
        "down-slope coordinate of the release centre in the raster frame",
    ),
    field_key(
        "grid",
        "y0_m",
        "m",
        -FAR_M,
        FAR_M,
        Some(0.0),
        "cross-slope coordinate of the release centre in the raster frame",
    ),
    field_key("probe", "x_m", "m", -FAR_M, FAR_M, None, "down-slope distance from the release centre"),
    field_key("probe", "y_m", "m", -FAR_M, FAR_M, None, "cross-slope distance from the release centre"),
    field_key("probe", "x", "1", -FAR, FAR, None, "down-slope distance from the release centre in L_x"),
    field_key("probe", "y", "1", -FAR, FAR, None, "cross-slope distance from the release centre in L_y"),
    field_key("section", "x_m", "m", -FAR_M, FAR_M, None, "down-slope distance of the section from the release centre"),
    field_key(
        "section",
        "x",
        "1",
        -FAR,
        FAR,
        None,
        "down-slope distance of the section from the release centre in L_x",
    ),
];

impl FieldKey {
    /// The key without its unit's suffix (`x` of `x_m`): the stem of the quantity's name in
    /// every face (the FMU's slot setting `probe[0].x`).
    pub fn stem(&self) -> &'static str {
        self.key.strip_suffix(&crate::model::table::unit_suffix(self.unit)).unwrap_or(self.key)
    }

    /// The row of `key` in `section`.
    pub fn of(section: &str, key: &str) -> Option<&'static FieldKey> {
        FIELD_KEYS.iter().find(|k| k.section == section && k.key == key)
    }

    /// `v` if it lies in the range, else the message naming the key, the value and the range.
    pub fn check(&self, v: f64) -> Result<f64, String> {
        use crate::model::table::short;
        let unit = |s: String| if self.unit == "1" { s } else { format!("{s} {}", self.unit) };
        if self.range.contains(v) {
            Ok(v)
        } else {
            Err(format!("`{}` = {} is out of range: allowed {}", self.key, unit(short(v)), unit(self.range.describe())))
        }
    }

    /// The value of this key in `body`, checked; `None` when it is not there.
    fn read(&self, body: &toml::Table) -> Result<Option<f64>, String> {
        match body.get(self.key) {
            None => Ok(None),
            Some(toml::Value::Float(x)) => self.check(*x).map(Some),
            Some(toml::Value::Integer(i)) => self.check(*i as f64).map(Some),
            Some(v) => Err(format!("`{}` = {v} is not a number", self.key)),
        }
    }
}

/// Why `name` cannot name a probe or a section, if it cannot: it names their outputs
/// (`<name>.<quantity>`: Python's columns, CSV fields), so it is an identifier, letters, digits
/// and `_`, not starting with a digit.
pub fn station_name_error(name: &str) -> Option<String> {
    let mut chars = name.chars();
    let ok = chars.next().is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    (!ok).then(|| {
        format!(
            "`name` = \"{}\" cannot name its outputs (`<name>.<quantity>`): give a name of letters, digits and _ \
             that does not start with a digit",
            name.escape_debug()
        )
    })
}

/// The name of a probe or a section in a scenario file.
fn station_name(v: Option<&toml::Value>, what: &str) -> Result<String, String> {
    match v {
        Some(toml::Value::String(s)) => station_name_error(s).map_or(Ok(s.clone()), Err),
        Some(v) => Err(format!("`name` = {v} is not a string")),
        None => Err(format!("`name` is missing: give each {what} a name")),
    }
}

/// The keys allowed in a table of the field.
fn allowed_keys(section: &str, with_name: bool) -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = if with_name { vec!["name"] } else { vec![] };
    keys.extend(FIELD_KEYS.iter().filter(|k| k.section == section).map(|k| k.key));
    keys
}

/// Refuses keys of `body` that are not in `section`.
fn only_known(body: &toml::Table, section: &str, with_name: bool, place: &str) -> Result<(), String> {
    let keys = allowed_keys(section, with_name);
    match body.keys().find(|k| !keys.contains(&k.as_str())) {
        Some(k) => Err(format!("unknown key `{k}` in {place}: its keys are {}", keys.join(", "))),
        None => Ok(()),
    }
}

/// The tables `[[name]]` of a scenario file, each with its position.
fn array_of_tables<'t>(table: &'t toml::Table, name: &str) -> Result<Vec<&'t toml::Table>, String> {
    match table.get(name) {
        None => Ok(Vec::new()),
        Some(toml::Value::Array(items)) => items
            .iter()
            .enumerate()
            .map(|(i, v)| match v {
                toml::Value::Table(t) => Ok(t),
                _ => Err(format!("[[{name}]] {i} must be a table")),
            })
            .collect(),
        Some(_) => Err(format!("`{name}` must be a list of tables [[{name}]]")),
    }
}

impl FieldSetup {
    /// Checks a field setup however it was made: every probe's and section's name can name its
    /// outputs, no name is given twice (probes and sections share the outputs' names), and every
    /// position and the raster frame lie in their ranges.
    pub fn check(&self) -> Result<(), String> {
        let names =
            self.probes.iter().map(|p| ("probe", &p.name)).chain(self.sections.iter().map(|c| ("section", &c.name)));
        let mut seen: Vec<(&str, usize, &String)> = Vec::new();
        let mut counts = (0, 0);
        for (what, name) in names {
            let k = if what == "probe" { &mut counts.0 } else { &mut counts.1 };
            let place = format!("{what} {} (`{name}`)", *k);
            *k += 1;
            if let Some(e) = station_name_error(name) {
                return Err(format!("{place}: {e}"));
            }
            if let Some((w, j, _)) = seen.iter().find(|(_, _, n)| *n == name) {
                return Err(format!(
                    "{place}: the name `{name}` is also {w} {j}'s: give each probe and section its own name, as it names \
                     their outputs (`{name}.<quantity>`)"
                ));
            }
            seen.push((what, *k - 1, name));
        }
        let key = |section: &str, key: &str| FieldKey::of(section, key).expect("a field key");
        let length = |section: &str, axis: &str, l: Length| match l {
            Length::Metres(v) => key(section, &format!("{axis}_m")).check(v),
            Length::Scaled(v) => key(section, axis).check(v),
        };
        for (k, p) in self.probes.iter().enumerate() {
            length("probe", "x", p.x)
                .and(length("probe", "y", p.y))
                .map_err(|e| format!("probe {k} (`{}`): {e}", p.name))?;
        }
        for (k, c) in self.sections.iter().enumerate() {
            length("section", "x", c.x).map_err(|e| format!("section {k} (`{}`): {e}", c.name))?;
        }
        key("grid", "x0_m")
            .check(self.x0_m)
            .and(key("grid", "y0_m").check(self.y0_m))
            .map_err(|e| format!("[grid] {e}"))?;
        Ok(())
    }

    /// Reads `[[probe]]`, `[[section]]` and `[grid]` of a scenario file.
    pub fn from_toml(table: &toml::Table) -> Result<Self, ScenarioError> {
        Self::read(table).map_err(ScenarioError)
    }

    fn read(table: &toml::Table) -> Result<Self, String> {
        let mut out = FieldSetup::default();
        for (section, with) in [("grid", "the raster frame")] {
            let Some(body) = table.get(section) else { continue };
            let toml::Value::Table(body) = body else {
                return Err(format!("`{section}` must be a table [{section}] ({with})"));
            };
            only_known(body, section, false, &format!("[{section}]"))?;
            for k in FIELD_KEYS.iter().filter(|k| k.section == section) {
                let v = k.read(body).map_err(|e| format!("[{section}] {e}"))?.or(k.default).unwrap_or(0.0);
                match k.key {
                    "x0_m" => out.x0_m = v,
                    _ => out.y0_m = v,
                }
            }
        }
        for (i, body) in array_of_tables(table, "probe")?.into_iter().enumerate() {
            let place = format!("[[probe]] {i}");
            only_known(body, "probe", true, &place)?;
            let name = station_name(body.get("name"), "probe").map_err(|e| format!("{place}: {e}"))?;
            let place = format!("{place} (`{name}`)");
            let get = |key: &str| FieldKey::of("probe", key).expect("a probe key").read(body);
            let get = |key: &str| get(key).map_err(|e| format!("{place}: {e}"));
            let (x, y) = match (get("x_m")?, get("y_m")?, get("x")?, get("y")?) {
                (Some(x), Some(y), None, None) => (Length::Metres(x), Length::Metres(y)),
                (None, None, Some(x), Some(y)) => (Length::Scaled(x), Length::Scaled(y)),
                _ => {
                    return Err(format!(
                        "{place}: give either `x_m` and `y_m` (metres from the release centre) or `x` and `y` \
                         (dimensionless), both of one pair"
                    ));
                }
            };
            out.probes.push(ProbeSpec { name, x, y });
        }
        for (i, body) in array_of_tables(table, "section")?.into_iter().enumerate() {
            let place = format!("[[section]] {i}");
            only_known(body, "section", true, &place)?;
            let name = station_name(body.get("name"), "section").map_err(|e| format!("{place}: {e}"))?;
            let place = format!("{place} (`{name}`)");
            let get = |key: &str| FieldKey::of("section", key).expect("a section key").read(body);
            let get = |key: &str| get(key).map_err(|e| format!("{place}: {e}"));
            let x = match (get("x_m")?, get("x")?) {
                (Some(x), None) => Length::Metres(x),
                (None, Some(x)) => Length::Scaled(x),
                _ => {
                    return Err(format!(
                        "{place}: give either `x_m` (metres from the release centre) or `x` (dimensionless)"
                    ));
                }
            };
            out.sections.push(SectionSpec { name, x });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::Model;
    use crate::solver::Method;

    const GOOD: &str = "[dimensionless]\neps_x = 0.5\neps_xy = 1.0\nxi = 10.0\nzeta_deg = 40.0\nphi_deg = 35.0\n\
                        delta_front_deg = 35.0\ndelta_rear_deg = 25.0\n[run]\nt_end = 10.0\noutput_dt = 0.1\n";

    #[test]
    fn the_tables_choices_are_the_methods_and_models_in_order() {
        use crate::model::table::{METHOD_NAMES, MODEL_NAMES};
        for (i, m) in Method::ALL.iter().enumerate() {
            assert_eq!(METHOD_NAMES[i], m.name());
        }
        assert_eq!(MODEL_NAMES, ["spreading", "rigid"]);
        let s = Scenario::from_toml(&format!("{GOOD}model = \"rigid\"\n"), "t").unwrap();
        assert_eq!(s.options.model, Model::Rigid);
    }

    #[test]
    fn overrides_go_through_the_table_and_name_the_key() {
        let s = Scenario::from_toml(GOOD, "t").unwrap();
        assert_eq!(s.with("eps_x", 0.25).unwrap().params.eps_x, 0.25);
        let e = s.with("zeta_deg", -1.0).unwrap_err().0;
        assert_eq!(e, "`zeta_deg` = -1 deg is out of range: allowed [0, 89] deg");
        let e = s.with("angle_deg", 30.0).unwrap_err().0;
        assert!(e.starts_with("`angle_deg` is a key of the physical form"), "{e}");
        assert_eq!(s.with_text("method", "rodas4").unwrap().options.method, Method::Rodas4);
        assert!(s.with_text("xi", "Infinity").unwrap().params.tunables.xi.is_infinite());
    }

    #[test]
    fn a_misspelt_table_is_named_as_written_with_the_table_it_most_likely_means() {
        let cases = [
            ("[[probes]]\nname = \"p\"\nx = 1.0\ny = 0.0\n", "unknown table [[probes]]: did you mean [[probe]]? "),
            ("[[sections]]\nx = 1.0\n", "unknown table [[sections]]: did you mean [[section]]? "),
            ("[runs]\nmethod = \"rk4\"\n", "unknown table [runs]: did you mean [run]? "),
            ("[grids]\nx0_m = 1.0\n", "unknown table [grids]: did you mean [grid]? "),
            (
                "[weather]\nwind = 3.0\n",
                "unknown table [weather]: a dimensionless scenario has [dimensionless], [run], ",
            ),
        ];
        for (extra, want) in cases {
            let e = Scenario::from_toml(&format!("{GOOD}{extra}"), "t").unwrap_err().0;
            assert!(e.starts_with(want), "{extra}: {e}");
        }
        assert_eq!(edits("probes", "probe"), 1);
        assert_eq!(edits("", "run"), 3);
        assert_eq!(edits("flow", "flow"), 0);
    }

    #[test]
    fn physical_times_are_checked_in_time_scales_and_name_their_inputs() {
        let text = "[pile]\nsemi_length_m = 100.0\nsemi_width_m = 100.0\nheight_m = 10.0\n[friction]\ninternal_deg = 35.0\n\
                    bed_front_deg = 35.0\nbed_rear_deg = 25.0\n[slope]\nangle_deg = 40.0\n[run]\nt_end_s = 1e9\noutput_dt_s = 1e4\n";
        let e = Scenario::from_toml(text, "t").unwrap_err().0;
        assert!(e.starts_with("`t_end_s` and `semi_length_m` and `gravity_m_per_s2` give t_end = 3.13209e8"), "{e}");
    }

    #[test]
    fn a_value_given_in_si_is_held_exactly_and_shown_in_the_display_unit() {
        let mut inputs = Scenario::from_toml(GOOD, "t").unwrap().inputs;
        let rad = 0.7; // not a whole number of degrees: 0.7 / DEG * DEG is not 0.7
        inputs.set_si(ParamId::Slope, rad).unwrap();
        assert_eq!(inputs.si(ParamId::Slope).unwrap().to_bits(), rad.to_bits());
        assert_eq!(inputs.get(ParamId::Slope), Some(rad.to_degrees()));
        assert_eq!(inputs.plan().unwrap().params.tunables.zeta.to_bits(), rad.to_bits());
        let e = inputs.set_si(ParamId::Slope, 1.6).unwrap_err();
        assert_eq!(inputs.error(&e).0, "`zeta_deg` = 91.6732 deg is out of range: allowed [0, 89] deg");
    }

    #[test]
    fn the_default_scenario_is_the_example_file() {
        let file = Scenario::from_file(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/physical_100m.toml")))
            .unwrap();
        let d = Scenario::default_physical();
        assert_eq!((d.plan(), &d.inputs, &d.field), (file.plan(), &file.inputs, &file.field));
    }

    #[test]
    fn a_field_setup_made_elsewhere_is_checked_as_a_files() {
        let s = Scenario::from_toml(GOOD, "t").unwrap();
        let probe = |name: &str, x: f64| ProbeSpec { name: name.into(), x: Length::Scaled(x), y: Length::Scaled(0.0) };
        let section = |name: &str| SectionSpec { name: name.into(), x: Length::Metres(10.0) };
        let with = |probes: Vec<ProbeSpec>, sections: Vec<SectionSpec>| {
            s.clone().with_field(FieldSetup { probes, sections, ..FieldSetup::default() }).map(|s| s.field)
        };
        let ok = with(vec![probe("dam", 1.0), probe("_east_2", 2.0)], vec![section("line")]).unwrap();
        assert_eq!(ok.probes.len() + ok.sections.len(), 3);
        let e = with(vec![probe("dam", 1.0), probe("dam", 2.0)], vec![]).unwrap_err().0;
        assert!(e.starts_with("probe 1 (`dam`): the name `dam` is also probe 0's"), "{e}");
        let e = with(vec![probe("dam", 1.0)], vec![section("dam")]).unwrap_err().0;
        assert!(e.starts_with("section 0 (`dam`): the name `dam` is also probe 0's"), "{e}");
        for bad in ["", "a b", "a.b", "1st", "dam-2", "é"] {
            let e = with(vec![probe(bad, 1.0)], vec![]).unwrap_err().0;
            assert!(e.contains("cannot name its outputs"), "{bad:?}: {e}");
        }
        let e = with(vec![probe("far", 2e6)], vec![]).unwrap_err().0;
        assert_eq!(e, "probe 0 (`far`): `x` = 2e6 is out of range: allowed [-1e6, 1e6]");
        let e = with(vec![probe("nan", f64::NAN)], vec![]).unwrap_err().0;
        assert!(e.starts_with("probe 0 (`nan`): `x` = nan"), "{e}");
        assert_eq!(s.with_inputs(s.inputs.clone()).unwrap().field, s.field, "new inputs keep the field");
    }
}
