//! `simulate`: one run of a scenario, its output columns at the output times, its events and its
//! validity warnings.

use crate::scenario::PyScenario;
use crate::tables::column_outputs;
use avalanche_simsol::outputs::Record;
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Event, EventKind, SimError, Simulation};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use std::convert::Infallible;
use std::time::{Duration, Instant};

/// A failed run as the Python exception users expect: the inputs or the requested times are a
/// `ValueError`; a run that used up its work bound or whose integrator failed is a
/// `SimulationError`.
pub(crate) fn sim_error(name: &str, e: SimError) -> PyErr {
    match e {
        SimError::Parameter(_) | SimError::BadTime { .. } => crate::value_error(format!("{name}: {e}")),
        _ => crate::SimulationError::new_err(format!("{name}: {e}")),
    }
}

/// The deadline `seconds` from now; `None`: none. Anything but a positive number of seconds is a
/// `ValueError`.
pub(crate) fn deadline(seconds: Option<f64>) -> PyResult<Option<Instant>> {
    seconds
        .map(|s| {
            Duration::try_from_secs_f64(s)
                .ok()
                .filter(|d| !d.is_zero())
                .map(|d| Instant::now() + d)
                .ok_or_else(|| crate::value_error(format!("time_limit = {s} is not a time limit: give seconds > 0")))
        })
        .transpose()
}

/// The name and detail of an event, as the Zenoh node's status messages and the oracle's event
/// files write them.
fn event_words(kind: EventKind) -> (&'static str, String) {
    match kind {
        EventKind::Start => ("start", String::new()),
        EventKind::Handover => ("handover", String::new()),
        EventKind::XSwitch { from, to } => ("x_switch", format!("{}->{}", from.name(), to.name())),
        EventKind::YSwitch { from, to } => ("y_switch", format!("{}->{}", from.name(), to.name())),
        EventKind::Deposit => ("deposit", String::new()),
        EventKind::RearUpslope => ("rear_upslope", String::new()),
    }
}

/// Runs `s` to each of `times` (dimensionless, in order) within `budget`: the output records and
/// the events. The same loop as [`runner::run_within`] over given times instead of the grid.
fn run_at(s: &Scenario, times: &[f64], budget: &Budget) -> Result<(Vec<Record>, Vec<Event>, Simulation), SimError> {
    let mut events = Vec::new();
    let mut sim = Simulation::new_with(s.params, s.options, &mut |e| events.push(*e))?;
    sim.set_horizon(times.last().copied().unwrap_or(0.0));
    let mut records = Vec::with_capacity(times.len());
    for &t in times {
        let left = Budget { max_steps: budget.max_steps.saturating_sub(sim.stats().steps), ..*budget };
        sim.advance_to_within(t, &mut |e| events.push(*e), &left)?;
        records.push(Record::of(&sim));
    }
    Ok((records, events, sim))
}

/// A finished run: its output records, from which each column is computed when it is asked for.
#[pyclass(frozen, name = "Run", module = "avalanche_simsol._native")]
pub(crate) struct PyRun {
    name: String,
    dimensionless: bool,
    time_unit: f64,
    records: Vec<Record>,
}

#[pymethods]
impl PyRun {
    /// The number of output rows.
    #[getter]
    fn rows(&self) -> usize {
        self.records.len()
    }

    /// Column `j` of the result (in the order of `columns(dimensionless)`) as numbers: reals as
    /// they are, a mode by its 1-based code, a boolean as 0/1, an integer as a real. A value that
    /// is not finite is a `SimulationError` (as the CLI refuses to write it).
    fn column<'py>(&self, py: Python<'py>, j: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        crate::guard(|| {
            let columns = column_outputs(self.dimensionless);
            let (header, o) = columns
                .get(j)
                .ok_or_else(|| crate::value_error(format!("column {j} does not exist: there are {}", columns.len())))?;
            let mut values = Vec::with_capacity(self.records.len());
            for r in &self.records {
                let v = (o.value)(r);
                if !v.is_finite() {
                    return Err(crate::SimulationError::new_err(format!(
                        "{}: `{header}` is not finite at t = {} ({v:?})",
                        self.name,
                        r.t * self.time_unit
                    )));
                }
                values.push(v.number());
            }
            Ok(PyArray1::from_vec(py, values))
        })
    }
}

/// The result of one run for Python: the run, its events and its validity warnings.
type Finished = (PyRun, Vec<(f64, &'static str, String)>, Vec<String>);

/// Runs `scenario` and returns the run (its columns on demand), its events `(time, kind,
/// detail)` with times in the unit of the time column, and its validity warnings. `times` are in
/// the scenario's time unit (s for the physical form); None: the scenario's output grid.
#[pyfunction]
#[pyo3(signature = (scenario, dimensionless, times = None, time_limit = None))]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    dimensionless: bool,
    times: Option<PyReadonlyArray1<'py, f64>>,
    time_limit: Option<f64>,
) -> PyResult<Finished> {
    crate::guard(|| {
        let s = &scenario.inner;
        let times: Option<Vec<f64>> = times.map(|t| t.as_array().iter().map(|&v| s.to_dimensionless_time(v)).collect());
        let budget = Budget { max_steps: s.options.max_steps, deadline: deadline(time_limit)?, cancel: None };
        let run = py.detach(|| match &times {
            None => {
                let mut records = Vec::new();
                runner::run_within(
                    s,
                    &budget,
                    |r| {
                        records.push(*r);
                        Ok::<(), Infallible>(())
                    },
                    |_| {},
                )
                .map(|summary| (records, summary.events, summary.sim))
                .map_err(|e| match e {
                    RunError::Sim(e) => e,
                    RunError::Sink(never) => match never {},
                })
            }
            Some(t) => run_at(s, t, &budget),
        });
        let (records, events, sim) = run.map_err(|e| sim_error(&s.name, e))?;
        let unit = time_unit(s, dimensionless);
        let events = events
            .iter()
            .map(|e| {
                let (kind, detail) = event_words(e.kind);
                (e.t * unit, kind, detail)
            })
            .collect();
        let run = PyRun { name: s.name.clone(), dimensionless, time_unit: unit, records };
        Ok((run, events, sim.validity().warnings()))
    })
}

/// Seconds per unit of the result's time column: 1 for the dimensionless columns, T for the
/// physical ones.
fn time_unit(s: &Scenario, dimensionless: bool) -> f64 {
    if dimensionless { 1.0 } else { s.params.scales.time() }
}
