//! `exceedance_map`: the core's exceedance counts of an ensemble (members as in `simulate_many`:
//! the base scenario with each member's values of some keys), with the GIL released, Ctrl-C and
//! progress checked on the calling thread; and the automatic extent and raster it starts from.

use crate::batch::with_signals;
use crate::scenario::PyScenario;
use avalanche_simsol::field::map::{Extent, Frame, Grid, Projection, Thickness};
use avalanche_simsol::hazard::{self, Drive, MAX_MEMBERS, Member, Quantity, Spec};
use avalanche_simsol::model::ParamId;
use avalanche_simsol::model::table::ParamKind;
use avalanche_simsol::scenario::Inputs;
use numpy::ndarray::Array3;
use numpy::{PyArray3, PyReadonlyArray1};
use pyo3::prelude::*;

/// The members of an ensemble: the base's inputs, and per key its parameter and one value per
/// member.
struct Members {
    inputs: Inputs,
    keys: Vec<(ParamId, Vec<f64>)>,
    n: usize,
}

impl Members {
    /// Checks the keys (of the base's form, numbers) and the arrays (one length, at least one
    /// member), then builds every member: an invalid member is a `ValueError` naming it and how
    /// many are invalid, before any run.
    fn new(base: &PyScenario, keys: &[String], values: &[PyReadonlyArray1<'_, f64>]) -> PyResult<Members> {
        let inputs = base.inner.inputs.clone();
        if keys.len() != values.len() {
            return Err(crate::value_error(format!("{} keys but {} arrays of values", keys.len(), values.len())));
        }
        let mut out = Vec::with_capacity(keys.len());
        for (key, v) in keys.iter().zip(values) {
            let spec = inputs.spec(key).map_err(|e| crate::type_error(e.0))?;
            if matches!(spec.kind, ParamKind::Choice { .. }) {
                return Err(crate::type_error(format!(
                    "`{key}` takes a name, not numbers per member: set it on the base scenario"
                )));
            }
            out.push((spec.id, v.as_array().to_vec()));
        }
        let n = out.first().map_or(0, |(_, v)| v.len());
        if let Some((k, (_, v))) = keys.iter().zip(&out).find(|(_, (_, v))| v.len() != n) {
            return Err(crate::value_error(format!(
                "the arrays of values must have one length: `{}` has {n}, `{k}` has {}",
                keys[0],
                v.len()
            )));
        }
        if n == 0 || n as u64 > MAX_MEMBERS {
            return Err(crate::value_error(format!("{n} members: give 1 to {MAX_MEMBERS} members")));
        }
        let members = Members { inputs, keys: out, n };
        let (mut bad, mut first) = (0usize, None);
        for i in 0..n {
            if let Err(e) = members.member(i) {
                bad += 1;
                first.get_or_insert(e);
            }
        }
        if let Some(e) = first {
            return Err(crate::value_error(format!(
                "{e}; {bad} of {n} members are not valid scenarios: narrow the values (or move them inside the keys' \
                 ranges)"
            )));
        }
        Ok(members)
    }

    /// Member `i`'s run.
    fn member(&self, i: usize) -> Result<Member, String> {
        let mut inputs = self.inputs.clone();
        for (id, column) in &self.keys {
            inputs.set_id(*id, column[i]).map_err(|e| format!("member {i}: {}", e.0))?;
        }
        inputs.build().map_err(|e| format!("member {i}: {}", e.0))
    }
}

/// An extent `(xmin, xmax, ymin, ymax)` [m].
type Bounds = (f64, f64, f64, f64);
/// The failed members' `(index, error)`.
type Failed = Vec<(usize, String)>;

/// The map's quantity, frame and thickness from their names.
fn choices(quantity: &str, frame: &str, thickness: &str) -> PyResult<(Quantity, Projection, Thickness)> {
    let q = Quantity::parse(quantity).ok_or_else(|| {
        crate::value_error(format!("quantity = {quantity:?}: give \"depth\", \"speed\" or \"pressure\""))
    })?;
    let p = match frame {
        "plane" => Projection::Plane,
        "horizontal" => Projection::Horizontal,
        _ => return Err(crate::value_error(format!("frame = {frame:?}: give \"plane\" or \"horizontal\""))),
    };
    let t = match thickness {
        "normal" => Thickness::Normal,
        "vertical" => Thickness::Vertical,
        _ => return Err(crate::value_error(format!("thickness = {thickness:?}: give \"normal\" or \"vertical\""))),
    };
    Ok((q, p, t))
}

/// The union of the members' footprints over their runs in the frame (`(xmin, xmax, ymin,
/// ymax)` [m]) and the failed members' `(index, error)`.
#[pyfunction]
#[pyo3(signature = (base, keys, values, frame, thickness, time_limit = None, progress = None))]
#[expect(clippy::too_many_arguments, reason = "the arguments of the Python call, one each")]
pub(crate) fn exceedance_extent<'py>(
    py: Python<'py>,
    base: &PyScenario,
    keys: Vec<String>,
    values: Vec<PyReadonlyArray1<'py, f64>>,
    frame: &str,
    thickness: &str,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Option<Bounds>, Failed)> {
    crate::guard(|| {
        // The extent needs the frame and the release only: a spec of one cell, any quantity.
        let spec = map_spec(base, "depth", vec![1.0], (1, 1, 0.0, 0.0, 1.0), frame, thickness, 0.0)?;
        let members = Members::new(base, &keys, &values)?;
        let (ext, driven) = on_all_cores(py, progress.as_ref(), time_limit, |d| {
            hazard::ensemble_extent(&spec, members.n, d, |i| members.member(i))
        })?;
        Ok((ext.map(|e| (e.xmin, e.xmax, e.ymin, e.ymax)), driven.failed))
    })
}

/// The raster covering `extent` (`(xmin, xmax, ymin, ymax)` [m] of the frame) with cells of
/// `cell` [m] (None: 1, 2 or 5 times a power of ten, at most 400 cells along the longer side),
/// the release centre of `base` a cell centre: `(ncols, nrows, xll, yll, cell)`.
#[pyfunction]
pub(crate) fn exceedance_grid(
    base: &PyScenario,
    extent: (f64, f64, f64, f64),
    cell: Option<f64>,
) -> PyResult<(usize, usize, f64, f64, f64)> {
    crate::guard(|| {
        let (xmin, xmax, ymin, ymax) = extent;
        let ext = Extent { xmin, xmax, ymin, ymax };
        let s = &base.inner;
        let frame = Frame::plane(s.field.x0_m, s.field.y0_m);
        if let Some(c) = cell
            && !(c.is_finite() && c > 0.0)
        {
            return Err(crate::value_error(format!("cell = {c}: give the cell size as a positive length in metres")));
        }
        let c = cell.unwrap_or_else(|| avalanche_simsol::field::map::auto_cell(&ext, 400.0));
        let g = Grid::covering(&ext, c, &frame).map_err(|e| crate::value_error(format!("extent {extent:?}: {e}")))?;
        Ok((g.ncols, g.nrows, g.xll, g.yll, g.cell))
    })
}

/// The exceedance counts `[threshold, row, column]` (row 0 the top) of the members on the raster
/// `grid = (ncols, nrows, xll, yll, cell)`, the members counted, those reaching beyond the raster,
/// and the failed members' `(index, error)`.
#[pyfunction]
#[pyo3(signature = (base, keys, values, quantity, thresholds, grid, frame, thickness, min_depth, time_limit = None, progress = None))]
#[expect(clippy::too_many_arguments, reason = "the arguments of the Python call, one each")]
pub(crate) fn exceedance_counts<'py>(
    py: Python<'py>,
    base: &PyScenario,
    keys: Vec<String>,
    values: Vec<PyReadonlyArray1<'py, f64>>,
    quantity: &str,
    thresholds: Vec<f64>,
    grid: (usize, usize, f64, f64, f64),
    frame: &str,
    thickness: &str,
    min_depth: f64,
    time_limit: Option<f64>,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<(Bound<'py, PyArray3<u32>>, u64, u64, Failed)> {
    crate::guard(|| {
        let spec = map_spec(base, quantity, thresholds, grid, frame, thickness, min_depth)?;
        let members = Members::new(base, &keys, &values)?;
        let (counts, driven) = on_all_cores(py, progress.as_ref(), time_limit, |d| {
            hazard::exceedance(&spec, members.n, d, |i| members.member(i))
        })?
        .map_err(|e| crate::value_error(e.to_string()))?;
        let shape = (spec.thresholds.len(), spec.grid.nrows, spec.grid.ncols);
        let array = Array3::from_shape_vec(shape, counts.counts()).expect("the counts of the grid");
        Ok((PyArray3::from_owned_array(py, array), counts.members(), counts.outside(), driven.failed))
    })
}

/// Runs `work` with the members' drive on every core, each member bounded by `time_limit` [s]
/// (checked first), while this thread takes Ctrl-C and reports progress ([`with_signals`]).
fn on_all_cores<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    time_limit: Option<f64>,
    work: impl FnOnce(Drive<'_>) -> T + Send,
) -> PyResult<T> {
    let limit = crate::solve::time_limit(time_limit)?;
    let threads = std::thread::available_parallelism().map_or(1, |t| t.get());
    with_signals(py, progress, |cancel, done| {
        work(Drive { threads, time_limit: limit, cancel: Some(cancel), done: Some(done) })
    })
}

/// The map's spec from the Python arguments, checked: the quantity, frame and thickness by name,
/// the grid `(ncols, nrows, xll, yll, cell)`, the release centre of `base`'s field.
fn map_spec(
    base: &PyScenario,
    quantity: &str,
    thresholds: Vec<f64>,
    (ncols, nrows, xll, yll, cell): (usize, usize, f64, f64, f64),
    frame: &str,
    thickness: &str,
    min_depth: f64,
) -> PyResult<Spec> {
    let (quantity, projection, thickness) = choices(quantity, frame, thickness)?;
    let grid = Grid::new(ncols, nrows, xll, yll, cell).map_err(|e| crate::value_error(e.to_string()))?;
    let field = &base.inner.field;
    let spec = Spec { quantity, thresholds, min_depth, grid, x0: field.x0_m, y0: field.y0_m, projection, thickness };
    spec.check().map_err(|e| crate::value_error(e.to_string()))?;
    Ok(spec)
}

/// Checks a map's arguments as [`exceedance_counts`] does (the spec, every member built), without
/// running a member: what a Dask client checks before it sends anything.
#[pyfunction]
#[expect(clippy::too_many_arguments, reason = "the arguments of the Python call, one each")]
pub(crate) fn exceedance_check<'py>(
    base: &PyScenario,
    keys: Vec<String>,
    values: Vec<PyReadonlyArray1<'py, f64>>,
    quantity: &str,
    thresholds: Vec<f64>,
    grid: (usize, usize, f64, f64, f64),
    frame: &str,
    thickness: &str,
    min_depth: f64,
) -> PyResult<()> {
    crate::guard(|| {
        map_spec(base, quantity, thresholds, grid, frame, thickness, min_depth)?;
        Members::new(base, &keys, &values).map(|_| ())
    })
}

/// Writes `values` (rows from the top) on `grid = (ncols, nrows, xll, yll, cell)` as an ESRI ASCII
/// grid at `path` (the core's writer, as the CLI writes its rasters).
#[pyfunction]
pub(crate) fn write_asc(
    path: std::path::PathBuf,
    grid: (usize, usize, f64, f64, f64),
    values: Vec<f64>,
) -> PyResult<()> {
    crate::guard(|| {
        let (ncols, nrows, xll, yll, cell) = grid;
        let grid = Grid::new(ncols, nrows, xll, yll, cell).map_err(|e| crate::value_error(e.to_string()))?;
        if values.len() != grid.len() {
            return Err(crate::value_error(format!("{} values for {} cells", values.len(), grid.len())));
        }
        avalanche_simsol::raster::Raster { grid, nodata: None, values }
            .write(&path)
            .map_err(pyo3::exceptions::PyOSError::new_err)
    })
}

/// Adds this module's functions to the native module.
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(exceedance_extent, m)?)?;
    m.add_function(wrap_pyfunction!(exceedance_grid, m)?)?;
    m.add_function(wrap_pyfunction!(exceedance_counts, m)?)?;
    m.add_function(wrap_pyfunction!(exceedance_check, m)?)?;
    m.add_function(wrap_pyfunction!(write_asc, m)?)
}
