//! `Scenario`: an immutable, validated scenario of the core ([`Scenario`]), built from a file or
//! from keyword values through the one scenario structure [`Inputs`] (the parameter table's keys,
//! ranges and messages).

use avalanche_simsol::model::ParamSpec;
use avalanche_simsol::model::table::ParamKind;
use avalanche_simsol::scenario::{FieldSetup, FileError, Inputs, Length, Scenario};
use pyo3::exceptions::{PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyString};
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::io::ErrorKind;
use std::path::PathBuf;

#[pyclass(frozen, name = "Scenario", module = "avalanche_simsol._native")]
pub(crate) struct PyScenario {
    pub(crate) inner: Scenario,
}

/// Sets `key` of `inputs` from a Python value: a number, or a word (a choice's name, "inf").
/// A key the form does not have, or a value of the wrong type, is a `TypeError`; a value the
/// table does not accept is a `ValueError`; both carry the core's message.
pub(crate) fn set_value(inputs: &mut Inputs, key: &str, v: &Bound<'_, PyAny>) -> PyResult<()> {
    let spec = inputs.spec(key).map_err(|e| crate::type_error(e.0))?;
    if let Ok(s) = v.cast::<PyString>() {
        return inputs.set_text(key, s.to_str()?).map_err(|e| crate::value_error(e.0));
    }
    let number = if v.is_instance_of::<PyBool>() { None } else { v.extract::<f64>().ok() };
    match number {
        Some(x) => inputs.set(key, x).map_err(|e| crate::value_error(e.0)),
        None => Err(crate::type_error(format!(
            "`{key}` = {} ({}) is not a value: give {}",
            v.repr().map_or_else(|_| "?".into(), |r| r.to_string()),
            v.get_type().name().map_or_else(|_| "?".into(), |n| n.to_string()),
            spec.allowed()
        ))),
    }
}

/// A value of the table as Python shows it: a choice by its name, a count as an int.
pub(crate) fn to_python<'py>(py: Python<'py>, spec: &ParamSpec, v: f64) -> PyResult<Bound<'py, PyAny>> {
    match spec.kind {
        ParamKind::Choice { names } if v.fract() == 0.0 && v >= 1.0 && (v as usize) <= names.len() => {
            Ok(names[v as usize - 1].into_pyobject(py)?.into_any())
        }
        ParamKind::Count { .. } => Ok((v as i64).into_pyobject(py)?.into_any()),
        _ => Ok(v.into_pyobject(py)?.into_any()),
    }
}

/// The error of a scenario file that could not be read: the OS error's Python class (a missing
/// file is `FileNotFoundError`), with the core's message; a file that was read but is not a valid
/// scenario is a `ValueError`.
fn file_error(e: FileError) -> PyErr {
    match e {
        FileError::Invalid(e) => crate::value_error(e.0),
        FileError::Unreadable { kind, message } => match kind {
            ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
            ErrorKind::PermissionDenied => PyPermissionError::new_err(message),
            ErrorKind::IsADirectory => PyIsADirectoryError::new_err(message),
            _ => PyOSError::new_err(message),
        },
    }
}

/// A value of a probe, section or grid table from Python, as a scenario file writes it: a name,
/// or a number.
fn toml_value(place: &str, key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(s) = v.cast::<PyString>() {
        return Ok(toml::Value::String(s.to_str()?.to_string()));
    }
    let number = if v.is_instance_of::<PyBool>() { None } else { v.extract::<f64>().ok() };
    number.map(toml::Value::Float).ok_or_else(|| {
        crate::type_error(format!(
            "{place}: `{key}` = {} is not a number or a name",
            v.repr().map_or_else(|_| "?".into(), |r| r.to_string())
        ))
    })
}

/// A table of a scenario file from a Python dict of its keys.
fn toml_table(place: &str, d: &Bound<'_, PyDict>) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k.extract().map_err(|_| crate::type_error(format!("{place}: the keys must be names (str)")))?;
        t.insert(k.clone(), toml_value(place, &k, &v)?);
    }
    Ok(t)
}

/// The probes, sections and grid given as Python dicts of a scenario file's keys
/// (`{"name": "dam", "x_m": 99.0, "y_m": -10.0}`), read by the file's reader: the same keys, ranges,
/// name rules and messages as `[[probe]]`, `[[section]]` and `[grid]` of a file.
fn field_of(
    probes: &[Bound<'_, PyDict>],
    sections: &[Bound<'_, PyDict>],
    grid: Option<&Bound<'_, PyDict>>,
) -> PyResult<FieldSetup> {
    let mut table = toml::Table::new();
    for (key, items) in [("probe", probes), ("section", sections)] {
        let list = items
            .iter()
            .enumerate()
            .map(|(i, d)| toml_table(&format!("[[{key}]] {i}"), d).map(toml::Value::Table))
            .collect::<PyResult<Vec<_>>>()?;
        if !list.is_empty() {
            table.insert(key.into(), toml::Value::Array(list));
        }
    }
    if let Some(g) = grid {
        table.insert("grid".into(), toml::Value::Table(toml_table("[grid]", g)?));
    }
    FieldSetup::from_toml(&table).map_err(|e| crate::value_error(e.0))
}

/// A position of a probe or section as the file's key it is written with: `x_m` (metres) or `x`
/// (semi-axes).
fn length_item(d: &Bound<'_, PyDict>, axis: &str, l: Length) -> PyResult<()> {
    match l {
        Length::Metres(v) => d.set_item(format!("{axis}_m"), v),
        Length::Scaled(v) => d.set_item(axis, v),
    }
}

impl PyScenario {
    fn with_inputs(&self, inputs: Inputs) -> PyResult<Self> {
        self.inner.with_inputs(inputs).map(|inner| PyScenario { inner }).map_err(|e| crate::value_error(e.0))
    }

    /// The scenario with `values` set (keys of its form), validated again.
    pub(crate) fn replaced(&self, values: &[(String, Bound<'_, PyAny>)]) -> PyResult<Self> {
        let mut inputs = self.inner.inputs.clone();
        for (k, v) in values {
            set_value(&mut inputs, k, v)?;
        }
        self.with_inputs(inputs)
    }
}

#[pymethods]
impl PyScenario {
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        crate::guard(|| py.detach(|| Scenario::from_file(&path)).map(|inner| PyScenario { inner }).map_err(file_error))
    }

    #[staticmethod]
    #[pyo3(signature = (form, values, name = None, description = None, probes = Vec::new(), sections = Vec::new(), grid = None))]
    fn from_values(
        form: &str,
        values: Vec<(String, Bound<'_, PyAny>)>,
        name: Option<String>,
        description: Option<String>,
        probes: Vec<Bound<'_, PyDict>>,
        sections: Vec<Bound<'_, PyDict>>,
        grid: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        crate::guard(|| {
            let mut inputs = Inputs::new(crate::tables::form(form)?);
            for (k, v) in &values {
                set_value(&mut inputs, k, v)?;
            }
            let field = field_of(&probes, &sections, grid.as_ref())?;
            Scenario::new(name.unwrap_or_else(|| "scenario".into()), description, inputs, None)
                .and_then(|inner| inner.with_field(field))
                .map(|inner| PyScenario { inner })
                .map_err(|e| crate::value_error(e.0))
        })
    }

    /// The probes, sections and grid as dicts of a scenario file's keys: `([{"name", "x_m" or
    /// "x", "y_m" or "y"}], [{"name", "x_m" or "x"}], {"x0_m", "y0_m"})`.
    #[expect(clippy::type_complexity, reason = "the three lists of the Python call")]
    fn field<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Vec<Bound<'py, PyDict>>, Vec<Bound<'py, PyDict>>, Bound<'py, PyDict>)> {
        crate::guard(|| {
            let f = &self.inner.field;
            let mut probes = Vec::new();
            for p in &f.probes {
                let d = PyDict::new(py);
                d.set_item("name", &p.name)?;
                length_item(&d, "x", p.x)?;
                length_item(&d, "y", p.y)?;
                probes.push(d);
            }
            let mut sections = Vec::new();
            for c in &f.sections {
                let d = PyDict::new(py);
                d.set_item("name", &c.name)?;
                length_item(&d, "x", c.x)?;
                sections.push(d);
            }
            let grid = PyDict::new(py);
            grid.set_item("x0_m", f.x0_m)?;
            grid.set_item("y0_m", f.y0_m)?;
            Ok((probes, sections, grid))
        })
    }

    fn replace(&self, values: Vec<(String, Bound<'_, PyAny>)>) -> PyResult<Self> {
        crate::guard(|| self.replaced(&values))
    }

    #[getter]
    fn form(&self) -> &'static str {
        self.inner.form.name()
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    #[getter]
    fn description(&self) -> Option<String> {
        self.inner.description.clone()
    }

    /// Seconds per dimensionless time unit, T = sqrt(L_x / g).
    #[getter]
    fn time_scale(&self) -> f64 {
        self.inner.params.scales.time()
    }

    /// The values given, `(key, value)` in the table's order.
    fn given<'py>(&self, py: Python<'py>) -> PyResult<Vec<(&'static str, Bound<'py, PyAny>)>> {
        crate::guard(|| {
            let form = self.inner.form;
            self.inner
                .inputs
                .given()
                .into_iter()
                .map(|(k, v)| {
                    let spec = ParamSpec::by_key(form, k).ok_or_else(|| crate::type_error(format!("`{k}`")))?;
                    Ok((k, to_python(py, spec, v)?))
                })
                .collect()
        })
    }

    /// The value of `key`: as given, else the table's default, else None.
    fn get<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
        crate::guard(|| {
            let spec = self.inner.inputs.spec(key).map_err(|e| crate::type_error(e.0))?;
            self.inner.inputs.get(spec.id).map(|v| to_python(py, spec, v)).transpose()
        })
    }

    fn __eq__(&self, other: &Self) -> bool {
        let (a, b) = (&self.inner, &other.inner);
        a.inputs == b.inputs && a.name == b.name && a.description == b.description && a.field == b.field
    }

    fn __hash__(&self) -> u64 {
        let mut h = DefaultHasher::new();
        self.inner.name.hash(&mut h);
        self.inner.form.hash(&mut h);
        for (k, v) in self.inner.inputs.given() {
            k.hash(&mut h);
            (v + 0.0).to_bits().hash(&mut h); // -0.0 == 0.0: one hash
        }
        h.finish()
    }
}
