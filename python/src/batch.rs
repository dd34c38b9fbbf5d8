//! `simulate_many`: one run per member, each member the base scenario with its own values of some
//! keys, on all cores (rayon) with the GIL released. Each member is bounded (the core's step limit
//! and a wall-clock deadline) and guarded (`catch_unwind`): a member that is invalid, fails or
//! panics gets its error text as its status and NaN values; the others are computed as if alone,
//! so the result of a member depends on its inputs only (not on the batch, its order or its
//! chunks). While the members run, the calling thread checks for Ctrl-C and reports progress.

use crate::scenario::PyScenario;
use avalanche_simsol::field::Units;
use avalanche_simsol::model::ParamId;
use avalanche_simsol::model::table::ParamKind;
use avalanche_simsol::outputs::{self, Output, Record};
use avalanche_simsol::runner::{self, Findings, LocatedColumn};
use avalanche_simsol::scenario::{FieldSetup, Inputs};
use avalanche_simsol::simulation::{Budget, Mode, Simulation};
use numpy::ndarray::{Array2, ArrayView1};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1};
use pyo3::prelude::*;
use rayon::prelude::*;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, mpsc};
use std::time::{Duration, Instant};

/// How often the calling thread looks at Ctrl-C and the progress while members run: Ctrl-C
/// stops a batch within about this time (plus the few steps a running member takes to see it).
const POLL: Duration = Duration::from_millis(25);
/// Most members one task of the pool runs with one copy of the inputs.
const CHUNK_MAX: usize = 4096;

/// What a batch computed: `values[[k, i]]` is output `k` of member `i` (NaN if it failed), `ok[i]`
/// whether member `i` succeeded, `errors` the failed members' indices and texts, `notes` the
/// succeeded members' with an output that does not occur in their run (NaN: a probe never
/// reached) and what it is.
struct Outcome {
    values: Array2<f64>,
    ok: Vec<bool>,
    errors: Vec<(usize, String)>,
    notes: Vec<(usize, String)>,
}

/// What one task of the pool gives back besides its values: its members' errors and notes.
type Said = (Vec<(usize, String)>, Vec<(usize, String)>);

/// The members `start..start + ok.len()` of a batch, run by one task: `columns[k]` is output `k`
/// of these members, a slice of the batch's result (each task writes its own part in place).
struct Chunk<'a> {
    start: usize,
    columns: Vec<&'a mut [f64]>,
    ok: &'a mut [bool],
}

/// Runs `work` on a thread with the GIL released while this thread, every [`POLL`], checks
/// Ctrl-C (which sets `cancel` for the work to stop and is raised) and reports the members done
/// (`done`, which the work counts) to `progress` (an error it raises stops the work too). A panic
/// of the work is an `InternalError`.
pub(crate) fn with_signals<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&AtomicBool, &AtomicUsize) -> T + Send,
) -> PyResult<T> {
    let (cancel, done) = (AtomicBool::new(false), AtomicUsize::new(0));
    let (tx, rx) = mpsc::channel::<()>();
    // A receiver is not Sync; the waits happen with the GIL released, on this thread only.
    let rx = Mutex::new(rx);
    let (result, interrupted) = std::thread::scope(|scope| {
        let (cancel, done) = (&cancel, &done);
        let worker = scope.spawn(move || {
            let result = work(cancel, done);
            let _ = tx.send(());
            result
        });
        let mut interrupted: Option<PyErr> = None;
        // Disconnected (the worker ended without a word) counts as finished: join says how.
        let wait = || rx.lock().is_ok_and(|r| matches!(r.recv_timeout(POLL), Err(mpsc::RecvTimeoutError::Timeout)));
        while py.detach(wait) {
            if interrupted.is_some() {
                continue;
            }
            let checked = py.check_signals().and_then(|()| match progress {
                Some(p) => p.call1((done.load(Ordering::Relaxed),)).map(|_| ()),
                None => Ok(()),
            });
            if let Err(e) = checked {
                cancel.store(true, Ordering::Relaxed);
                interrupted = Some(e);
            }
        }
        (worker.join(), interrupted)
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    result.map_err(|p| crate::InternalError::new_err(crate::internal_message(p.as_ref())))
}

/// Runs members `0..n` on the pool, each by `member(state, i, cancel, row)` writing its `width`
/// values into `row` (and saying, if so, which of them do not occur in its run); `init` makes a task's state (made again after a member panicked). Ctrl-C
/// (or an error raised by `progress`, called with the number of members done) stops the batch
/// and is raised: no member starts after it, and the members running stop within their next few
/// steps, so that the time it takes does not depend on the size of the batch. The results are
/// written in place into the one array returned: a member costs its outputs, its `ok` flag and
/// its error text if it failed, nothing else.
fn drive<S, I, F>(
    py: Python<'_>,
    n: usize,
    width: usize,
    progress: Option<&Bound<'_, PyAny>>,
    init: I,
    member: F,
) -> PyResult<Outcome>
where
    I: Fn() -> S + Sync,
    F: Fn(&mut S, usize, &AtomicBool, &mut [f64]) -> Result<Option<String>, String> + Sync,
{
    let chunk = (n / (rayon::current_num_threads() * 8)).clamp(1, CHUNK_MAX);
    let mut values = vec![f64::NAN; width * n];
    let mut ok = vec![false; n];
    let mut chunks: Vec<Chunk> = ok
        .chunks_mut(chunk)
        .enumerate()
        .map(|(c, ok)| Chunk { start: c * chunk, columns: Vec::with_capacity(width), ok })
        .collect();
    if n > 0 {
        for column in values.chunks_mut(n) {
            for (c, part) in chunks.iter_mut().zip(column.chunks_mut(chunk)) {
                c.columns.push(part);
            }
        }
    }
    let said = with_signals(py, progress, |cancel, done| {
        let run_chunk = |mut c: Chunk| -> Said {
            let mut state = init();
            let (mut errors, mut notes) = (Vec::new(), Vec::new());
            let mut row = vec![f64::NAN; width];
            for j in 0..c.ok.len() {
                if cancel.load(Ordering::Relaxed) {
                    break;
                }
                let i = c.start + j;
                row.fill(f64::NAN);
                let result =
                    catch_unwind(AssertUnwindSafe(|| member(&mut state, i, cancel, &mut row))).unwrap_or_else(|p| {
                        state = init();
                        Err(crate::internal_message(p.as_ref()))
                    });
                match result {
                    Ok(note) => {
                        c.ok[j] = true;
                        if let Some(note) = note {
                            notes.push((i, note));
                        }
                        for (column, v) in c.columns.iter_mut().zip(&row) {
                            column[j] = *v;
                        }
                    }
                    Err(e) => errors.push((i, e)),
                }
            }
            done.fetch_add(c.ok.len(), Ordering::Relaxed);
            (errors, notes)
        };
        chunks.into_par_iter().map(run_chunk).collect::<Vec<Said>>()
    })?;
    if let Some(p) = progress {
        p.call1((n,))?;
    }
    let values = Array2::from_shape_vec((width, n), values)
        .map_err(|e| crate::InternalError::new_err(format!("the batch's result has the wrong shape: {e}")))?;
    let (errors, notes): (Vec<_>, Vec<_>) = said.into_iter().unzip();
    Ok(Outcome {
        values,
        ok,
        errors: errors.into_iter().flatten().collect(),
        notes: notes.into_iter().flatten().collect(),
    })
}

/// An output a member computes.
#[derive(Debug, Clone, Copy)]
enum Want {
    /// A column of `simulate`'s result, at the end time.
    Column(&'static Output),
    /// A value located over the whole run at one of the scenario's probes or sections.
    Located(LocatedColumn),
    /// The front of the deposit at the end time.
    Runout,
}

/// What every member of a batch computes: `outputs` (name, what) in the result's order, of the
/// physical result or the dimensionless one (`physical`), at the stations of `field`.
struct Ask<'a> {
    outputs: Vec<(String, Want)>,
    physical: bool,
    field: &'a FieldSetup,
    /// Whether a located value is asked for, so that the whole run is recorded and scanned.
    locate: bool,
}

impl<'a> Ask<'a> {
    /// Every output a member of the physical result (or the dimensionless one) can give, by
    /// name: the result's columns, each station's located values, the run-out.
    fn choices(physical: bool, field: &FieldSetup) -> Vec<(String, Want)> {
        let columns = outputs::csv_columns(!physical).into_iter().map(|(h, o)| (h, Want::Column(o)));
        let located = runner::located_columns(field, physical).into_iter().map(|(n, c)| (n, Want::Located(c)));
        columns.chain(located).chain([(runner::runout_name(physical), Want::Runout)]).collect()
    }

    /// The outputs named `names`; a name that is not one is a `ValueError` listing them (or
    /// saying which result has it).
    fn new(names: &[String], dimensionless: bool, field: &'a FieldSetup) -> PyResult<Ask<'a>> {
        let physical = !dimensionless;
        let choices = Self::choices(physical, field);
        let outputs = names
            .iter()
            .map(|name| {
                choices.iter().find(|(n, _)| n == name).cloned().ok_or_else(|| {
                    let other = Self::choices(!physical, field).into_iter().find(|(n, _)| n == name);
                    let all: Vec<&str> = choices.iter().map(|(n, _)| n.as_str()).collect();
                    crate::value_error(if let Some((_, want)) = other {
                        format!(
                            "`{name}` is {} of the {} results: pass dimensionless={}, or ask for one of {}",
                            if matches!(want, Want::Column(_)) { "a column" } else { "an output" },
                            if dimensionless { "physical" } else { "dimensionless" },
                            if dimensionless { "False" } else { "True" },
                            all.join(", ")
                        )
                    } else {
                        format!("`{name}` is not an output: the outputs are {}", all.join(", "))
                    })
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let locate = outputs.iter().any(|(_, w)| matches!(w, Want::Located(_)));
        Ok(Ask { outputs, physical, field, locate })
    }
}

/// One member: the base's inputs with the member's values set, validated, run to its end time
/// within its bound (recorded and its stations located when `ask` needs them); its outputs into
/// `row`, and a note naming those that do not occur in its run (NaN).
fn member(
    inputs: &mut Inputs,
    overrides: &[(ParamId, ArrayView1<'_, f64>)],
    ask: &Ask,
    limit: Option<Duration>,
    i: usize,
    cancel: &AtomicBool,
    row: &mut [f64],
) -> Result<Option<String>, String> {
    for (id, column) in overrides {
        inputs.set_id(*id, column[i]).map_err(|e| e.0)?;
    }
    let run = inputs.build().map_err(|e| e.0)?;
    let budget =
        Budget { max_steps: run.options.max_steps, deadline: limit.map(|d| Instant::now() + d), cancel: Some(cancel) };
    // The simulation (4 kB) stays where it was made, with or without stations.
    let mut plain = runner::start(&run, &FieldSetup::default(), runner::Follow::Pile, run.t_end, &mut |_| {})
        .map_err(|e| e.to_string())?;
    let sim = &mut plain.sim;
    let found = if ask.locate {
        Some(runner::locate(&run, ask.field, &budget, sim).map_err(|e| e.to_string())?)
    } else {
        sim.advance_to_within(run.t_end, &mut |_| {}, &budget).map_err(|e| e.to_string())?;
        None
    };
    let sim = &*sim;
    let record = Record::of(sim);
    let mut missing = Vec::new();
    for ((name, want), slot) in ask.outputs.iter().zip(row.iter_mut()) {
        let v = match want {
            Want::Column(o) => {
                let v = o.value(&record);
                if !v.is_finite() {
                    return Err(format!("`{name}` is not finite at the end time ({v:?})"));
                }
                Some(v.number())
            }
            Want::Located(c) => found.as_ref().and_then(|f| f.value(c.quantity, c.station, ask.physical)),
            Want::Runout => runner::runout(sim, &Units::new(run.params.scales, run.density), ask.physical),
        };
        match v {
            Some(v) => *slot = v,
            None => missing.push((name.as_str(), *want)),
        }
    }
    Ok((!missing.is_empty()).then(|| note(&missing, ask.field, found.as_ref(), sim)))
}

/// Why the outputs `missing` of a member do not occur in its run: a probe never reached, a
/// section nothing crosses, a located value the table says may be absent, no deposit yet.
fn note(missing: &[(&str, Want)], field: &FieldSetup, found: Option<&Findings>, sim: &Simulation) -> String {
    let mut said: Vec<String> = Vec::new();
    let mut say = |s: String| {
        if !said.contains(&s) {
            said.push(s);
        }
    };
    for (name, want) in missing {
        match want {
            Want::Located(c)
                if c.quantity.of_probe() && found.is_some_and(|f| f.probes[c.station].arrival.is_none()) =>
            {
                say(format!("probe `{}` is never reached", field.probes[c.station].name))
            }
            Want::Located(c)
                if !c.quantity.of_probe() && found.is_some_and(|f| f.sections[c.station].first.is_none()) =>
            {
                say(format!("no material crosses section `{}`", field.sections[c.station].name))
            }
            Want::Located(c) => say(format!("no `{name}` in the run, the {}", c.quantity.description)),
            Want::Runout if sim.mode() == Mode::Rest => say(format!("no `{name}`: the pile never moves")),
            Want::Runout => say(format!("no `{name}`: the pile still moves at the end time (give a later end time)")),
            Want::Column(_) => say(format!("no `{name}` in the run")),
        }
    }
    format!("ok: {} (NaN)", said.join("; "))
}

/// The result of a batch for Python: the values (`outputs × members`), whether each member
/// succeeded, and the failed members' `(index, error text)`.
type Batch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>, Vec<(usize, String)>, Vec<(usize, String)>);

fn to_python(py: Python<'_>, o: Outcome) -> Batch<'_> {
    (PyArray2::from_owned_array(py, o.values), PyArray1::from_vec(py, o.ok), o.errors, o.notes)
}

/// Runs one member per element of the `values` arrays (all of one length), member `i` being
/// `base` with `keys[j]` set to `values[j][i]`, and returns `outputs` (column names of
/// `simulate`'s result) at each member's end time. `time_limit` bounds each member's wall-clock
/// time (seconds; None: only its step limit).
#[pyfunction]
#[pyo3(signature = (base, keys, values, outputs, dimensionless, time_limit = None, progress = None))]
#[expect(clippy::too_many_arguments, reason = "the arguments of the Python call, one each")]
pub(crate) fn simulate_many<'py>(
    py: Python<'py>,
    base: &PyScenario,
    keys: Vec<String>,
    values: Vec<PyReadonlyArray1<'py, f64>>,
    outputs: Vec<String>,
    dimensionless: bool,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Batch<'py>> {
    crate::guard(|| {
        let inputs = &base.inner.inputs;
        if keys.len() != values.len() {
            return Err(crate::value_error(format!("{} keys but {} arrays of values", keys.len(), values.len())));
        }
        let mut overrides = Vec::with_capacity(keys.len());
        let mut n = None;
        for (key, v) in keys.iter().zip(&values) {
            let spec = inputs.spec(key).map_err(|e| crate::type_error(e.0))?;
            if let ParamKind::Choice { names } = spec.kind {
                return Err(crate::type_error(format!(
                    "`{key}` takes a name ({}), not numbers per member: set it on the base scenario",
                    names.join(", ")
                )));
            }
            let column = v.as_array();
            match n {
                Some((first, len)) if len != column.len() => {
                    return Err(crate::value_error(format!(
                        "the arrays of values must have one length: `{first}` has {len}, `{key}` has {}",
                        column.len()
                    )));
                }
                Some(_) => {}
                None => n = Some((key.as_str(), column.len())),
            }
            overrides.push((spec.id, column));
        }
        let n = n.map_or(0, |(_, len)| len);
        let field = &base.inner.field;
        let ask = Ask::new(&outputs, dimensionless, field)?;
        let limit = crate::solve::time_limit(time_limit)?;
        let outcome = drive(
            py,
            n,
            ask.outputs.len(),
            progress.as_ref(),
            || inputs.clone(),
            |state, i, cancel, row| member(state, &overrides, &ask, limit, i, cancel, row),
        )?;
        Ok(to_python(py, outcome))
    })
}

/// The names of the values located at the probes and sections of `base` (`dam.arrival_time_s`;
/// `dam.arrival_time` with `dimensionless`), in the core's order: outputs `simulate_many` takes.
#[pyfunction]
pub(crate) fn station_outputs(base: &PyScenario, dimensionless: bool) -> Vec<String> {
    runner::located_columns(&base.inner.field, !dimensionless).into_iter().map(|(name, _)| name).collect()
}

/// Runs the batch machinery on `n` members of which member `panicking` panics (the others
/// return their index), to prove that a panicking member becomes that member's status
/// (tests/python/test_python_errors.py). Not part of the API.
#[pyfunction]
pub(crate) fn _member_panics_for_test(py: Python<'_>, n: usize, panicking: usize) -> PyResult<Batch<'_>> {
    crate::guard(|| {
        let outcome = drive(
            py,
            n,
            1,
            None,
            || (),
            |_, i, _, row| {
                assert!(i != panicking, "member {i} panics");
                row[0] = i as f64;
                Ok(None)
            },
        )?;
        Ok(to_python(py, outcome))
    })
}
