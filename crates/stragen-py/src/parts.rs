//! What `stragen.dask` runs on its workers, each one Rust call: a data set's CSV in
//! parts, a validation in parts, and the pickling of layouts and trajectories (a map
//! pickles through its file bytes, in `lib.rs`).
//!
//! The Python side (`python/stragen/dask.py`) only cuts the work into parts and puts
//! them together again; the parts are these functions, so the files and figures are
//! those of the local calls (validation: up to the order of summation).

use crate::convert::rows_from;
use crate::errors::{map_error, param_error};
use crate::{PyLayout, PyMap, PyTrajectory};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyTuple};
use stragen_groups::Normalization;
use stragen_map::{TrainingSet, ValidationSums};

/// The CSV header line `stragen generate` writes for `layout`.
#[pyfunction]
fn _csv_header<'py>(py: Python<'py>, layout: &PyLayout) -> Bound<'py, PyBytes> {
    let names: Vec<String> = layout
        .inner
        .columns()
        .iter()
        .map(|c| c.name.clone())
        .collect();
    PyBytes::new(py, &stragen_groups::table::csv_header(&names))
}

/// `rows` (of `layout`) as the CSV lines `stragen generate` writes for them.
#[pyfunction]
fn _csv_lines<'py>(
    py: Python<'py>,
    rows: &Bound<'py, PyAny>,
    layout: &PyLayout,
) -> PyResult<Bound<'py, PyBytes>> {
    let d = layout.inner.dim();
    let rows = rows_from(py, rows, &layout.inner)?;
    let values = rows.values();
    let bytes = py
        .detach(|| stragen_groups::table::csv_lines(values, d))
        .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))?;
    Ok(PyBytes::new(py, &bytes))
}

/// The normalization a data set of these column bounds gets (as `Map.validate` fits
/// it on the whole set).
fn normalization(map: &PyMap, mins: Vec<f64>, maxs: Vec<f64>) -> PyResult<Normalization> {
    let layout = map.inner.layout();
    if mins.len() != layout.dim() {
        return Err(param_error(
            format!("{} column bounds for {} columns", mins.len(), layout.dim()),
            "mins",
        ));
    }
    Normalization::from_bounds(mins, maxs)
        .map(|n| n.with_layout(layout))
        .map_err(|e| param_error(format!("column bounds: {e}"), "mins"))
}

/// `Map.validate`'s draws, in order (row indices into the whole data set), made from
/// the η columns (`eta_rows`, physical units, every row of the set) and the whole set's
/// column bounds.
#[pyfunction]
fn _validation_draws<'py>(
    py: Python<'py>,
    map: &PyMap,
    eta_rows: &Bound<'py, PyAny>,
    mins: Vec<f64>,
    maxs: Vec<f64>,
    iterations: Option<u64>,
) -> PyResult<Bound<'py, PyArray1<u64>>> {
    let norm = normalization(map, mins, maxs)?;
    let eta = map.inner.eta_columns();
    // Any 2-D float array: copied only if it is not C-ordered and aligned already.
    let numpy = py.import("numpy")?;
    let eta_rows = numpy.call_method1("require", (eta_rows, numpy.getattr("float64")?, "CA"))?;
    let eta_rows: PyReadonlyArray2<'py, f64> = eta_rows
        .extract()
        .map_err(|_| param_error("the η rows must be a 2-D float array".into(), "eta_rows"))?;
    let values = eta_rows.as_slice().expect("required C-ordered and aligned");
    if eta_rows.shape()[1] != eta.len() {
        return Err(param_error(
            format!(
                "η has {} columns, the rows {}",
                eta.len(),
                eta_rows.shape()[1]
            ),
            "eta_rows",
        ));
    }
    let normalized: Vec<f64> = values
        .chunks_exact(eta.len())
        .flat_map(|row| {
            row.iter()
                .zip(eta.clone())
                .map(|(&v, j)| norm.normalize(j, v))
        })
        .collect();
    let i = iterations.unwrap_or(map.inner.params().given().iterations);
    let draws = py
        .detach(|| stragen_map::validation_draws(&map.inner, &normalized, i))
        .map_err(map_error)?;
    Ok(draws
        .into_iter()
        .map(|r| r as u64)
        .collect::<Vec<_>>()
        .into_pyarray(py))
}

/// The validation sums of the draws `rows` (indices into `block`, a part of the data set
/// in physical units) under the whole set's column bounds: opaque bytes for
/// [`_validation_finish`].
#[pyfunction]
fn _validation_sums<'py>(
    py: Python<'py>,
    map: &PyMap,
    block: &Bound<'py, PyAny>,
    mins: Vec<f64>,
    maxs: Vec<f64>,
    rows: Vec<usize>,
) -> PyResult<Bound<'py, PyBytes>> {
    let norm = normalization(map, mins, maxs)?;
    let layout = map.inner.layout().clone();
    let values = rows_from(py, block, &layout)?.into_values();
    let set = TrainingSet::with_normalization(layout, norm, values).map_err(map_error)?;
    let mut sums = ValidationSums::new(map.inner.layout());
    py.detach(|| sums.add_draws(&map.inner, &set, &rows))
        .map_err(map_error)?;
    let bytes = serde_json::to_vec(&sums).expect("finite sums serialize");
    Ok(PyBytes::new(py, &bytes))
}

/// `Map.validate`'s dict from the parts' sums (in any order).
#[pyfunction]
fn _validation_finish<'py>(
    py: Python<'py>,
    map: &PyMap,
    parts: Vec<Vec<u8>>,
) -> PyResult<Bound<'py, PyAny>> {
    let layout = map.inner.layout();
    let mut sums = ValidationSums::new(layout);
    for part in &parts {
        let part: ValidationSums = serde_json::from_slice(part)
            .map_err(|e| param_error(format!("not validation sums: {e}"), "parts"))?;
        sums.merge(&part).map_err(map_error)?;
    }
    let v = sums.finish(layout).map_err(map_error)?;
    crate::convert::json_to_py(
        py,
        &serde_json::to_value(&v).expect("a validation serializes"),
    )
}

/// The columns of the map's group η, `(first, end)`.
#[pyfunction]
fn _eta_columns(map: &PyMap) -> (usize, usize) {
    let r = map.inner.eta_columns();
    (r.start, r.end)
}

/// A layout from its JSON text (unpickling).
#[pyfunction]
fn _layout_from_json(json: &str) -> PyResult<PyLayout> {
    stragen_groups::Layout::from_json(json)
        .map(|inner| PyLayout { inner })
        .map_err(|e| param_error(format!("not a layout: {e}"), "json"))
}

/// A trajectory from its bytes (`Trajectory::to_bytes`: unpickling).
#[pyfunction]
fn _trajectory_from_bytes(bytes: &[u8]) -> PyResult<PyTrajectory> {
    stragen_plan::Trajectory::from_bytes(bytes)
        .map(|inner| PyTrajectory { inner })
        .map_err(|e| param_error(e.to_string(), "bytes"))
}

/// Many trajectories as one bytes object: each one's bytes, a u64 length before each
/// (a cluster's worker sends a chunk's plans so, in one message, and made on every core).
#[pyfunction]
fn _trajectories_to_bytes<'py>(
    py: Python<'py>,
    trajectories: Vec<PyRef<'py, PyTrajectory>>,
) -> Bound<'py, PyBytes> {
    use rayon::prelude::*;
    let inner: Vec<&stragen_plan::Trajectory> = trajectories.iter().map(|t| &t.inner).collect();
    let out = py.detach(|| {
        let parts: Vec<Vec<u8>> = inner.par_iter().map(|t| t.to_bytes()).collect();
        let mut out = Vec::with_capacity(parts.iter().map(|p| p.len() + 8).sum());
        for p in parts {
            out.extend_from_slice(&(p.len() as u64).to_le_bytes());
            out.extend_from_slice(&p);
        }
        out
    });
    PyBytes::new(py, &out)
}

/// The trajectories of [`_trajectories_to_bytes`], decoded on every core.
#[pyfunction]
fn _trajectories_from_bytes(py: Python<'_>, bytes: &[u8]) -> PyResult<Vec<PyTrajectory>> {
    use rayon::prelude::*;
    let mut parts = Vec::new();
    let mut rest = bytes;
    while !rest.is_empty() {
        let bad = || param_error("truncated trajectory bytes".into(), "bytes");
        let (len, tail) = rest.split_first_chunk::<8>().ok_or_else(bad)?;
        let len = usize::try_from(u64::from_le_bytes(*len)).map_err(|_| bad())?;
        if len > tail.len() {
            return Err(bad());
        }
        let (part, tail) = tail.split_at(len);
        parts.push(part);
        rest = tail;
    }
    let decoded = py.detach(|| {
        parts
            .par_iter()
            .map(|p| stragen_plan::Trajectory::from_bytes(p))
            .collect::<Result<Vec<_>, _>>()
    });
    Ok(decoded
        .map_err(|e| param_error(e.to_string(), "bytes"))?
        .into_iter()
        .map(|inner| PyTrajectory { inner })
        .collect())
}

/// `(constructor, args)` for `__reduce__`.
pub(crate) fn reduce<'py>(
    py: Python<'py>,
    constructor: &str,
    arg: Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyTuple>> {
    let f = py.import("stragen._stragen")?.getattr(constructor)?;
    let args = PyTuple::new(py, [arg])?;
    PyTuple::new(py, [f.into_any(), args.into_any()])
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_csv_header, m)?)?;
    m.add_function(wrap_pyfunction!(_csv_lines, m)?)?;
    m.add_function(wrap_pyfunction!(_validation_draws, m)?)?;
    m.add_function(wrap_pyfunction!(_validation_sums, m)?)?;
    m.add_function(wrap_pyfunction!(_validation_finish, m)?)?;
    m.add_function(wrap_pyfunction!(_eta_columns, m)?)?;
    m.add_function(wrap_pyfunction!(_layout_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(_trajectory_from_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(_trajectories_to_bytes, m)?)?;
    m.add_function(wrap_pyfunction!(_trajectories_from_bytes, m)?)?;
    Ok(())
}
