//! `simulate_many`: one run per member, each member the base scenario with its own values of some
//! keys, on all cores (rayon) with the GIL released. Each member is bounded (the core's step limit
//! and a wall-clock deadline) and guarded (`catch_unwind`): a member that is invalid, fails or
//! panics gets its error text as its status and NaN values; the others are computed as if alone,
//! so the result of a member depends on its inputs only (not on the batch, its order or its
//! chunks). While the members run, the calling thread checks for Ctrl-C and reports progress.

use crate::scenario::PyScenario;
use avalanche_simsol::model::ParamId;
use avalanche_simsol::model::table::Kind;
use avalanche_simsol::outputs::{self, Output, Record};
use avalanche_simsol::scenario::Inputs;
use avalanche_simsol::simulation::{Budget, Simulation};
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
/// whether member `i` succeeded, `errors` the failed members' indices and texts.
struct Outcome {
    values: Array2<f64>,
    ok: Vec<bool>,
    errors: Vec<(usize, String)>,
}

/// The members `start..start + ok.len()` of a batch, run by one task: `columns[k]` is output `k`
/// of these members, a slice of the batch's result (each task writes its own part in place).
struct Chunk<'a> {
    start: usize,
    columns: Vec<&'a mut [f64]>,
    ok: &'a mut [bool],
}

/// Runs members `0..n` on the pool, each by `member(state, i, cancel, row)` writing its `width`
/// values into `row`; `init` makes a task's state (made again after a member panicked). Ctrl-C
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
    F: Fn(&mut S, usize, &AtomicBool, &mut [f64]) -> Result<(), String> + Sync,
{
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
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
    let run_chunk = |mut c: Chunk| -> Vec<(usize, String)> {
        let mut state = init();
        let mut errors = Vec::new();
        let mut row = vec![f64::NAN; width];
        for j in 0..c.ok.len() {
            if cancel.load(Ordering::Relaxed) {
                break;
            }
            let i = c.start + j;
            row.fill(f64::NAN);
            let result =
                catch_unwind(AssertUnwindSafe(|| member(&mut state, i, &cancel, &mut row))).unwrap_or_else(|p| {
                    state = init();
                    Err(crate::internal_message(p.as_ref()))
                });
            match result {
                Ok(()) => {
                    c.ok[j] = true;
                    for (column, v) in c.columns.iter_mut().zip(&row) {
                        column[j] = *v;
                    }
                }
                Err(e) => errors.push((i, e)),
            }
        }
        done.fetch_add(c.ok.len(), Ordering::Relaxed);
        errors
    };
    let (tx, rx) = mpsc::channel::<()>();
    // A receiver is not Sync; the waits happen with the GIL released, on this thread only.
    let rx = Mutex::new(rx);
    let (errors, interrupted) = std::thread::scope(|scope| {
        let worker = scope.spawn(move || {
            let errors: Vec<Vec<(usize, String)>> = chunks.into_par_iter().map(run_chunk).collect();
            let _ = tx.send(());
            errors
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
    let errors = errors.map_err(|p| crate::InternalError::new_err(crate::internal_message(p.as_ref())))?;
    if let Some(e) = interrupted {
        return Err(e);
    }
    if let Some(p) = progress {
        p.call1((n,))?;
    }
    let values = Array2::from_shape_vec((width, n), values)
        .map_err(|e| crate::InternalError::new_err(format!("the batch's result has the wrong shape: {e}")))?;
    Ok(Outcome { values, ok, errors: errors.into_iter().flatten().collect() })
}

/// One member: the base's inputs with the member's values set, validated, run to its end time
/// within its bound; its outputs at the end time into `row`.
fn member(
    inputs: &mut Inputs,
    overrides: &[(ParamId, ArrayView1<'_, f64>)],
    outputs: &[(String, &'static Output)],
    limit: Option<Duration>,
    i: usize,
    cancel: &AtomicBool,
    row: &mut [f64],
) -> Result<(), String> {
    for (id, column) in overrides {
        inputs.set_id(*id, column[i]).map_err(|e| e.0)?;
    }
    let run = inputs.build().map_err(|e| e.0)?;
    let budget =
        Budget { max_steps: run.options.max_steps, deadline: limit.map(|d| Instant::now() + d), cancel: Some(cancel) };
    let mut sim = Simulation::new(run.params, run.options).map_err(|e| e.to_string())?;
    sim.set_horizon(run.t_end);
    sim.advance_to_within(run.t_end, &mut |_| {}, &budget).map_err(|e| e.to_string())?;
    let record = Record::of(&sim);
    for ((header, o), slot) in outputs.iter().zip(row.iter_mut()) {
        let v = (o.value)(&record);
        if !v.is_finite() {
            return Err(format!("`{header}` is not finite at the end time ({v:?})"));
        }
        *slot = v.number();
    }
    Ok(())
}

/// The result of a batch for Python: the values (`outputs × members`), whether each member
/// succeeded, and the failed members' `(index, error text)`.
type Batch<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>, Vec<(usize, String)>);

fn to_python(py: Python<'_>, o: Outcome) -> Batch<'_> {
    (PyArray2::from_owned_array(py, o.values), PyArray1::from_vec(py, o.ok), o.errors)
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
            if let Kind::Choice { names } = spec.kind {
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
        let columns = outputs::csv_columns(dimensionless);
        let wanted = outputs
            .iter()
            .map(|name| {
                columns.iter().find(|(h, _)| h == name).cloned().ok_or_else(|| {
                    let other = outputs::csv_columns(!dimensionless).iter().any(|(h, _)| h == name);
                    let names: Vec<&str> = columns.iter().map(|(h, _)| h.as_str()).collect();
                    crate::value_error(if other {
                        format!(
                            "`{name}` is a column of the {} results: pass dimensionless={}, or ask for one of {}",
                            if dimensionless { "physical" } else { "dimensionless" },
                            if dimensionless { "False" } else { "True" },
                            names.join(", ")
                        )
                    } else {
                        format!("`{name}` is not an output: the outputs are {}", names.join(", "))
                    })
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        let limit = crate::solve::time_limit(time_limit)?;
        let outcome = drive(
            py,
            n,
            wanted.len(),
            progress.as_ref(),
            || inputs.clone(),
            |state, i, cancel, row| member(state, &overrides, &wanted, limit, i, cancel, row),
        )?;
        Ok(to_python(py, outcome))
    })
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
                Ok(())
            },
        )?;
        Ok(to_python(py, outcome))
    })
}
