//! The core's tables as Python sees them: the parameters of each form (keyword names, units,
//! ranges, defaults, descriptions: the package's signatures, docstrings and messages are made from
//! them) and the output columns (names, units, kinds).

use avalanche_simsol::Mode;
use avalanche_simsol::model::table::ParamKind;
use avalanche_simsol::model::{Form, PARAMETERS};
use avalanche_simsol::outputs;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The form named `name` ("physical" or "dimensionless").
pub(crate) fn form(name: &str) -> PyResult<Form> {
    [Form::Physical, Form::Dimensionless]
        .into_iter()
        .find(|f| f.name() == name)
        .ok_or_else(|| crate::value_error(format!("`{name}` is not a form: give \"physical\" or \"dimensionless\"")))
}

/// The parameters of `form`, in the table's order: dicts with `key`, `section`, `kind` ("real",
/// "count" or "choice"), `unit` (the unit a user writes), `min`, `max`, `default` (None: none of
/// its own), `required` (no default and no other parameter standing in), `choices`, `allowed`
/// (the accepted values in words) and `description`.
#[pyfunction]
pub(crate) fn parameters<'py>(py: Python<'py>, form: &str) -> PyResult<Vec<Bound<'py, PyDict>>> {
    crate::guard(|| {
        let f = self::form(form)?;
        let mut out = Vec::new();
        for p in PARAMETERS {
            let Some(key) = p.key(f) else { continue };
            let d = PyDict::new(py);
            d.set_item("key", key.key)?;
            d.set_item("section", key.section)?;
            d.set_item("unit", p.display_unit())?;
            d.set_item("allowed", p.allowed())?;
            d.set_item("description", p.description)?;
            d.set_item("required", p.required())?;
            let (kind, range, choices): (&str, _, &[&str]) = match p.kind {
                ParamKind::Real { range, .. } => ("real", Some(range), &[]),
                ParamKind::Count { range } => ("count", Some(range), &[]),
                ParamKind::Choice { names } => ("choice", None, names),
            };
            d.set_item("kind", kind)?;
            d.set_item("min", range.map(|r| r.min))?;
            d.set_item("max", range.map(|r| r.max))?;
            d.set_item("choices", choices.to_vec())?;
            match (p.kind, p.default) {
                (ParamKind::Choice { names }, Some(v)) => d.set_item("default", names[v as usize - 1])?,
                (ParamKind::Count { .. }, Some(v)) => d.set_item("default", v as i64)?,
                (_, v) => d.set_item("default", v)?,
            }
            out.push(d);
        }
        Ok(out)
    })
}

/// A column for Python: `(header, output name, unit, kind, description)`.
type Column = (String, &'static str, &'static str, &'static str, &'static str);

/// The columns of a result in the CSV's order.
#[pyfunction]
pub(crate) fn columns(dimensionless: bool) -> PyResult<Vec<Column>> {
    crate::guard(|| {
        Ok(outputs::csv_columns(dimensionless)
            .into_iter()
            .map(|(h, o)| (h, o.name, o.unit, o.kind.name(), o.description))
            .collect())
    })
}

/// The names of the modes in the order of their codes (code 1 first).
#[pyfunction]
pub(crate) fn mode_names() -> Vec<&'static str> {
    Mode::ALL.iter().map(|m| m.name()).collect()
}
