//! `simulate`: one run of a scenario, its output columns at the output times, its events and its
//! validity warnings.

use crate::scenario::PyScenario;
use avalanche_simsol::field::history::{Scan, Timeline, Work};
use avalanche_simsol::field::section::SectionHistory;
use avalanche_simsol::field::{Snapshot, Units};
use avalanche_simsol::model::table::{MAX_ROWS, TIME_LIMIT_MAX_S, short};
use avalanche_simsol::outputs::{self, Record};
use avalanche_simsol::runner::{self, RunError};
use avalanche_simsol::scenario::Scenario;
use avalanche_simsol::simulation::{Budget, Event, SimError, Simulation};
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use std::convert::Infallible;
use std::sync::OnceLock;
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

/// A wall-clock time limit of `seconds`; `None`: none. Anything but seconds in
/// (0, [`TIME_LIMIT_MAX_S`]] (the CLI's `--time-limit` range) is a `ValueError`.
pub(crate) fn time_limit(seconds: Option<f64>) -> PyResult<Option<Duration>> {
    seconds
        .map(|s| {
            Some(s)
                .filter(|s| *s > 0.0 && *s <= TIME_LIMIT_MAX_S)
                .and_then(|s| Duration::try_from_secs_f64(s).ok())
                .ok_or_else(|| {
                    crate::value_error(format!(
                        "time_limit = {} is not a time limit: give seconds in (0, {}]",
                        short(s),
                        short(TIME_LIMIT_MAX_S)
                    ))
                })
        })
        .transpose()
}

/// A finished run: its output records, from which each column is computed when it is asked for,
/// and (made on the first question about the field) its whole trajectory.
#[pyclass(frozen, name = "Run", module = "avalanche_simsol._native")]
pub(crate) struct PyRun {
    /// The scenario run (shared with the caller's object, not copied).
    scenario: Py<PyScenario>,
    dimensionless: bool,
    time_unit: f64,
    records: Vec<Record>,
    events: Vec<Event>,
    /// The time the run reached (dimensionless).
    t_last: f64,
    timeline: OnceLock<Result<Timeline, String>>,
}

impl PyRun {
    fn scenario(&self) -> &Scenario {
        &self.scenario.get().inner
    }

    /// The run's trajectory from its start to its last output time, recorded once (the same
    /// steps as the run itself: a trajectory is bit-identical to `advance_to`).
    fn timeline(&self, py: Python<'_>) -> PyResult<&Timeline> {
        let s = self.scenario();
        py.detach(|| {
            self.timeline.get_or_init(|| {
                let mut sim = Simulation::new(s.params, s.options).map_err(|e| e.to_string())?;
                sim.set_horizon(self.t_last);
                let budget = Budget { max_steps: s.options.max_steps, ..Budget::default() };
                Timeline::record(&mut sim, self.t_last, &budget).map_err(|e| e.to_string())
            })
        })
        .as_ref()
        .map_err(|e| crate::SimulationError::new_err(format!("{}: {e}", s.name)))
    }

    fn units(&self) -> Units {
        Units::new(self.scenario().params.scales, self.scenario().density)
    }

    /// Dimensionless times of times in the result's unit, each within the run (a time beyond
    /// the run's last by no more than rounding is its last).
    fn times(&self, t: &[f64]) -> PyResult<Vec<f64>> {
        t.iter()
            .map(|&v| {
                let d = v / self.time_unit;
                if d >= 0.0 && d <= self.t_last {
                    Ok(d)
                } else if d > self.t_last && d <= self.t_last * (1.0 + 4.0 * f64::EPSILON) {
                    Ok(self.t_last)
                } else {
                    Err(crate::value_error(format!(
                        "t = {v} is not a time of this run: it covers [0, {}] (simulate with a later end time)",
                        self.t_last * self.time_unit
                    )))
                }
            })
            .collect()
    }

    /// Dimensionless positions of positions in the result's unit (m for the physical one).
    fn positions(&self, x: &[f64], y: &[f64]) -> PyResult<(Vec<f64>, Vec<f64>)> {
        if let Some(bad) = x.iter().chain(y).find(|v| !v.is_finite()) {
            return Err(crate::value_error(format!("x and y must be finite positions, not {bad}")));
        }
        let u = self.units();
        let dimless = self.dimensionless;
        let xs = x.iter().map(|&v| if dimless { v } else { u.x_of_m(v) }).collect();
        let ys = y.iter().map(|&v| if dimless { v } else { u.y_of_m(v) }).collect();
        Ok((xs, ys))
    }
}

#[pymethods]
impl PyRun {
    /// The number of output rows.
    #[getter]
    fn rows(&self) -> usize {
        self.records.len()
    }

    /// The run's events `(time, kind, detail)`, times in the unit of the time column.
    fn events(&self) -> Vec<(f64, &'static str, String)> {
        self.events.iter().map(|e| (e.t * self.time_unit, e.kind.name(), e.kind.detail())).collect()
    }

    /// Column `j` of the result (in the order of `columns(dimensionless)`) as numbers: reals as
    /// they are, a mode by its 1-based code, a boolean as 0/1, an integer as a real. A value that
    /// is not finite is a `SimulationError` (as the CLI refuses to write it).
    fn column<'py>(&self, py: Python<'py>, j: usize) -> PyResult<Bound<'py, PyArray1<f64>>> {
        crate::guard(|| {
            let columns = outputs::csv_columns(self.dimensionless);
            let (header, o) = columns
                .get(j)
                .ok_or_else(|| crate::value_error(format!("column {j} does not exist: there are {}", columns.len())))?;
            let mut values = Vec::with_capacity(self.records.len());
            for r in &self.records {
                let v = (o.value)(r);
                if !v.is_finite() {
                    return Err(crate::SimulationError::new_err(format!(
                        "{}: `{header}` is not finite at t = {} ({v:?})",
                        self.scenario().name,
                        r.t * self.time_unit
                    )));
                }
                values.push(v.number());
            }
            Ok(PyArray1::from_vec(py, values))
        })
    }

    /// The flow at points `(x[i], y[i])` at times `t[i]` (the result's units: m, m, s for the
    /// physical one): depth, down-slope and cross-slope velocity, each 0 outside the footprint
    /// (docs/model.md section 10, the core's field).
    fn field<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
        t: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<(Array<'py>, Array<'py>, Array<'py>)> {
        crate::guard(|| {
            let (x, y, t) = (x.as_array().to_vec(), y.as_array().to_vec(), t.as_array().to_vec());
            if x.len() != y.len() || x.len() != t.len() {
                return Err(crate::value_error("x, y and t must have one length".into()));
            }
            let (x, y) = self.positions(&x, &y)?;
            let t = self.times(&t)?;
            let tl = self.timeline(py)?;
            let u = self.units();
            let physical = !self.dimensionless;
            let (h, vu, vv) = py.detach(|| {
                let (mut h, mut vu, mut vv) = (vec![0.0; x.len()], vec![0.0; x.len()], vec![0.0; x.len()]);
                let mut at: Option<(f64, Snapshot)> = None;
                for i in 0..x.len() {
                    let snap = match at {
                        Some((ti, snap)) if ti == t[i] => snap,
                        _ => {
                            let snap = tl.snapshot(t[i]);
                            at = Some((t[i], snap));
                            snap
                        }
                    };
                    let f = snap.at(x[i], y[i]);
                    (h[i], vu[i], vv[i]) =
                        if physical { (u.depth_m(f.h), u.u_m_per_s(f.u), u.v_m_per_s(f.v)) } else { (f.h, f.u, f.v) };
                }
                (h, vu, vv)
            });
            Ok((PyArray1::from_vec(py, h), PyArray1::from_vec(py, vu), PyArray1::from_vec(py, vv)))
        })
    }

    /// What happens at points `(x[i], y[i])` over the run (the core's point histories): arrival
    /// and passage-end times, passages, whether covered at the end, and the peaks of depth, speed
    /// and dynamic pressure (rho |u|^2: its peak is the speed's) with their times, in the result's
    /// units; NaN where there is none.
    fn probes<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        y: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Vec<(&'static str, Array<'py>)>> {
        crate::guard(|| {
            let (x, y) = (x.as_array().to_vec(), y.as_array().to_vec());
            if x.len() != y.len() {
                return Err(crate::value_error("x and y must have one length".into()));
            }
            let (x, y) = self.positions(&x, &y)?;
            self.probe_columns(py, &x, &y)
        })
    }

    /// As `probes` at the scenario's probes: their names and the columns.
    fn scenario_probes<'py>(&self, py: Python<'py>) -> PyResult<Named<'py>> {
        crate::guard(|| {
            let u = self.units();
            let field = &self.scenario().field;
            let x: Vec<f64> = field.probes.iter().map(|p| p.x.x(&u)).collect();
            let y: Vec<f64> = field.probes.iter().map(|p| p.y.y(&u)).collect();
            let names = field.probes.iter().map(|p| p.name.clone()).collect();
            Ok((names, self.probe_columns(py, &x, &y)?))
        })
    }

    /// What passes through the scenario's sections over the run: their names and the columns
    /// `first` and `last` (the times the first and the last material crosses; NaN: not in the
    /// run), `covered_at_end`, `volume_passed` (over the run) and `volume_total` (the pile's), in
    /// the result's units (s and m^3 for the physical one; sqrt(L_x/g) and H L_x L_y).
    fn sections<'py>(&self, py: Python<'py>) -> PyResult<Named<'py>> {
        crate::guard(|| {
            let tl = self.timeline(py)?;
            let u = self.units();
            let field = &self.scenario().field;
            let scan = Scan::new(tl, u.eps_xy()).map_err(|e| crate::SimulationError::new_err(e.to_string()))?;
            let (unit, dimless) = (self.time_unit, self.dimensionless);
            let volume = |v: f64| if dimless { v } else { u.volume_m3(v) };
            let xs: Vec<f64> = field.sections.iter().map(|c| c.x.x(&u)).collect();
            let columns = py.detach(|| {
                let mut work = Work::default();
                let mut c: [Vec<f64>; 5] = Default::default();
                for &xs in &xs {
                    let h = SectionHistory::new(&scan, xs, &mut work);
                    let time = |t: Option<f64>| t.map_or(f64::NAN, |t| t * unit);
                    let row = [
                        time(h.first),
                        time(h.last),
                        h.covered_at_end as u8 as f64,
                        volume(h.total),
                        volume(std::f64::consts::FRAC_PI_2),
                    ];
                    for (col, v) in c.iter_mut().zip(row) {
                        col.push(v);
                    }
                }
                c
            });
            let names = field.sections.iter().map(|c| c.name.clone()).collect();
            Ok((
                names,
                SECTION_COLUMNS.iter().zip(columns).map(|(name, c)| (*name, PyArray1::from_vec(py, c))).collect(),
            ))
        })
    }
}

impl PyRun {
    /// The point histories at dimensionless positions, as the columns of `Run.probes`.
    fn probe_columns<'py>(&self, py: Python<'py>, x: &[f64], y: &[f64]) -> PyResult<Vec<(&'static str, Array<'py>)>> {
        let tl = self.timeline(py)?;
        let u = self.units();
        let scan = Scan::new(tl, u.eps_xy()).map_err(|e| crate::SimulationError::new_err(e.to_string()))?;
        let (unit, dimless) = (self.time_unit, self.dimensionless);
        let depth = |h: f64| if dimless { h } else { u.depth_m(h) };
        let speed = |sq: f64| if dimless { sq.sqrt() } else { u.speed_m_per_s(sq) };
        let pressure = |sq: f64| if dimless { sq } else { u.pressure_pa(sq) };
        let columns = py.detach(|| {
            let mut work = Work::default();
            let mut c: [Vec<f64>; 10] = Default::default();
            for (&xi, &yi) in x.iter().zip(y) {
                let h = scan.analyse(xi, yi, &mut work);
                let time = |t: Option<f64>| t.map_or(f64::NAN, |t| t * unit);
                let row = [
                    time(h.arrival),
                    time(h.passage_end),
                    h.passages as f64,
                    h.covered_at_end as u8 as f64,
                    h.depth.map_or(f64::NAN, |p| depth(p.value)),
                    time(h.depth.map(|p| p.t)),
                    h.speed_sq.map_or(f64::NAN, |p| speed(p.value)),
                    time(h.speed_sq.map(|p| p.t)),
                    h.speed_sq.map_or(f64::NAN, |p| pressure(p.value)),
                    time(h.speed_sq.map(|p| p.t)),
                ];
                for (col, v) in c.iter_mut().zip(row) {
                    col.push(v);
                }
            }
            c
        });
        Ok(PROBE_COLUMNS.iter().zip(columns).map(|(name, c)| (*name, PyArray1::from_vec(py, c))).collect())
    }
}

/// The columns of `Run.sections`, in order.
const SECTION_COLUMNS: [&str; 5] = ["first", "last", "covered_at_end", "volume_passed", "volume_total"];

/// A NumPy array of numbers.
type Array<'py> = Bound<'py, PyArray1<f64>>;

/// Named stations' values: their names and `(quantity, one value per station)`.
type Named<'py> = (Vec<String>, Vec<(&'static str, Array<'py>)>);

/// The columns of `Run.probes`, in order.
const PROBE_COLUMNS: [&str; 10] = [
    "arrival",
    "passage_end",
    "passages",
    "covered_at_end",
    "peak_depth",
    "peak_depth_time",
    "peak_speed",
    "peak_speed_time",
    "peak_pressure",
    "peak_pressure_time",
];

/// The result of one run for Python: the run and its validity warnings.
type Finished = (PyRun, Vec<String>);

/// Runs `scenario` and returns the run (its columns and events on demand) and its validity
/// warnings. `times` are in the unit of the time column (s for the physical columns); None: the
/// scenario's output grid.
#[pyfunction]
#[pyo3(signature = (scenario, dimensionless, times = None, time_limit = None))]
pub(crate) fn simulate<'py>(
    py: Python<'py>,
    scenario: Bound<'py, PyScenario>,
    dimensionless: bool,
    times: Option<PyReadonlyArray1<'py, f64>>,
    time_limit: Option<f64>,
) -> PyResult<Finished> {
    crate::guard(|| {
        let s = &scenario.get().inner;
        let unit = time_unit(s, dimensionless);
        if let Some(t) = &times
            && t.as_array().len() as f64 > MAX_ROWS
        {
            return Err(crate::value_error(format!(
                "t has {} times, more than the {} output rows a run writes (the CLI's bound): give at most {}",
                t.as_array().len(),
                short(MAX_ROWS),
                short(MAX_ROWS)
            )));
        }
        let times: Option<Vec<f64>> = times.map(|t| t.as_array().iter().map(|&v| v / unit).collect());
        let budget = Budget {
            max_steps: s.options.max_steps,
            deadline: self::time_limit(time_limit)?.map(|d| Instant::now() + d),
            cancel: None,
        };
        let mut records = Vec::new();
        let sink = |r: &Record| {
            records.push(*r);
            Ok::<(), Infallible>(())
        };
        let run = py.detach(|| match &times {
            None => runner::run_within(s, runner::Follow::Pile, &budget, sink, |_| {}),
            Some(t) => runner::run_at(s, t, &budget, sink, |_| {}),
        });
        let run = run.map(|summary| (summary.events, summary.sim)).map_err(|e| match e {
            RunError::Sim(e) => e,
            RunError::Sink(never) => match never {},
            RunError::Field(e) => unreachable!("simulate follows no stations: {e}"),
        });
        let (events, sim) = run.map_err(|e| match e {
            SimError::BadTime { now, requested } => crate::value_error(format!(
                "{}: cannot give the state at t = {}: the run is at t = {} and only moves forward (give finite, \
                 non-decreasing times)",
                s.name,
                requested * unit,
                now * unit
            )),
            e => sim_error(&s.name, e),
        })?;
        let warnings = sim.validity().warnings();
        let run = PyRun {
            scenario: scenario.clone().unbind(),
            dimensionless,
            time_unit: unit,
            t_last: sim.t(),
            records,
            events,
            timeline: OnceLock::new(),
        };
        Ok((run, warnings))
    })
}

/// Seconds per unit of the result's time column: 1 for the dimensionless columns, T for the
/// physical ones.
fn time_unit(s: &Scenario, dimensionless: bool) -> f64 {
    if dimensionless { 1.0 } else { s.params.scales.time() }
}
