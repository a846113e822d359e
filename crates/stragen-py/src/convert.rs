//! numpy arrays, pandas DataFrames and dicts in; arrays and dicts out.

use crate::errors::{data_error, plan_error};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use stragen_groups::Layout;
use stragen_plan::Query;

/// An `n × d` float64 array of `values` (row-major).
pub(crate) fn array2<T: numpy::Element>(
    py: Python<'_>,
    values: Vec<T>,
    d: usize,
) -> PyResult<Bound<'_, PyArray2<T>>> {
    let n = values.len().checked_div(d).unwrap_or(0);
    PyArray1::from_vec(py, values).reshape([n, d])
}

/// A JSON value as the Python object `json.loads` makes of it.
pub(crate) fn json_to_py<'py>(
    py: Python<'py>,
    value: &serde_json::Value,
) -> PyResult<Bound<'py, PyAny>> {
    py.import("json")?
        .call_method1("loads", (value.to_string(),))
}

/// The rows of a data argument: a C-contiguous float64 array, read in place, or the
/// values of a DataFrame, reordered to the layout's columns.
pub(crate) enum Rows<'py> {
    Borrowed(PyReadonlyArray2<'py, f64>),
    Owned(Vec<f64>),
}

impl Rows<'_> {
    /// The values, row-major (in place when borrowed).
    pub(crate) fn values(&self) -> &[f64] {
        match self {
            Rows::Borrowed(a) => a
                .as_slice()
                .expect("rows_from checked C order and alignment"),
            Rows::Owned(v) => v,
        }
    }

    /// The values, row-major, owned (a copy when borrowed).
    pub(crate) fn into_values(self) -> Vec<f64> {
        match self {
            Rows::Owned(v) => v,
            borrowed => borrowed.values().to_vec(),
        }
    }
}

fn describe(data: &Bound<'_, PyAny>) -> String {
    let ty = data
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    match (data.getattr("dtype"), data.getattr("shape")) {
        (Ok(dtype), Ok(shape)) => format!("{ty} of dtype {dtype} and shape {shape}"),
        _ => ty,
    }
}

/// Checks every value is finite; the error names the row and column.
fn check_finite(values: &[f64], layout: &Layout) -> PyResult<()> {
    let d = layout.dim();
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        let column = &layout.columns()[k % d].name;
        return Err(data_error(
            format!(
                "data row {}, column `{column}`: {} is not a finite number",
                k / d,
                values[k]
            ),
            None,
            Some(k / d),
            Some(column),
        ));
    }
    Ok(())
}

pub(crate) fn rows_from<'py>(
    py: Python<'py>,
    data: &Bound<'py, PyAny>,
    layout: &Layout,
) -> PyResult<Rows<'py>> {
    rows_from_with(py, data, layout, stragen_groups::ExtraColumns::Refuse)
}

/// `extra=` of `read_csv` and `train`: `"error"` (the default) or `"ignore"`.
pub(crate) fn extra_of(extra: &str) -> PyResult<stragen_groups::ExtraColumns> {
    match extra {
        "error" => Ok(stragen_groups::ExtraColumns::Refuse),
        "ignore" => Ok(stragen_groups::ExtraColumns::Ignore),
        other => Err(pyo3::exceptions::PyValueError::new_err(format!(
            "extra must be \"error\" or \"ignore\", not {other:?}"
        ))),
    }
}

/// A `UserWarning` naming the columns not in the layout that `source` left out.
pub(crate) fn warn_ignored(py: Python<'_>, source: &str, ignored: &[String]) -> PyResult<()> {
    if ignored.is_empty() {
        return Ok(());
    }
    let shown: Vec<&str> = ignored.iter().take(20).map(String::as_str).collect();
    let more = ignored.len() - shown.len();
    let message = format!(
        "{source}: {} column(s) not in the layout left out: {}{}",
        ignored.len(),
        shown.join(", "),
        if more > 0 {
            format!(" and {more} more")
        } else {
            String::new()
        }
    );
    py.import("warnings")?.call_method1(
        "warn",
        (message, py.get_type::<pyo3::exceptions::PyUserWarning>(), 2),
    )?;
    Ok(())
}

/// [`rows_from`], a DataFrame's columns that the layout does not name refused or left out
/// (with a warning) as `extra` says.
pub(crate) fn rows_from_with<'py>(
    py: Python<'py>,
    data: &Bound<'py, PyAny>,
    layout: &Layout,
    extra: stragen_groups::ExtraColumns,
) -> PyResult<Rows<'py>> {
    let d = layout.dim();
    // A pandas DataFrame: its columns by name, in the layout's order.
    if data.hasattr("columns")? && data.hasattr("to_numpy")? {
        let names: Vec<String> = data
            .getattr("columns")?
            .try_iter()?
            .map(|c| c?.str().map(|s| s.to_string()))
            .collect::<PyResult<_>>()?;
        for c in layout.columns() {
            if !names.contains(&c.name) {
                return Err(data_error(
                    format!("the DataFrame has no column `{}` of the layout", c.name),
                    None,
                    None,
                    Some(&c.name),
                ));
            }
        }
        let unknown: Vec<String> = names
            .iter()
            .filter(|n| layout.column_index(n).is_none())
            .cloned()
            .collect();
        if let Some(first) = unknown.first() {
            if extra == stragen_groups::ExtraColumns::Refuse {
                return Err(data_error(
                    format!(
                        "the DataFrame's column `{first}` is not in the layout ({} such; extra=\"ignore\" leaves them out)",
                        unknown.len()
                    ),
                    None,
                    None,
                    Some(first),
                ));
            }
            warn_ignored(py, "the DataFrame", &unknown)?;
        }
        let ordered: Vec<&str> = layout.columns().iter().map(|c| c.name.as_str()).collect();
        let numpy = py.import("numpy")?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("dtype", numpy.getattr("float64")?)?;
        let array = data
            .get_item(ordered)?
            .call_method("to_numpy", (), Some(&kwargs))?;
        let array = numpy.call_method1("ascontiguousarray", (array,))?;
        let array: PyReadonlyArray2<'py, f64> = array.extract()?;
        let values = array.as_slice().expect("made contiguous").to_vec();
        check_finite(&values, layout)?;
        return Ok(Rows::Owned(values));
    }
    let array: PyReadonlyArray2<'py, f64> = data.extract().map_err(|_| {
        data_error(
            format!(
                "data must be a 2-D float64 numpy array (L × {d}) or a pandas DataFrame, got {}",
                describe(data)
            ),
            None,
            None,
            None,
        )
    })?;
    let shape = array.shape();
    if shape[1] != d {
        return Err(data_error(
            format!(
                "data has {} columns, the layout has {d} ({}, …)",
                shape[1],
                layout.columns()[0].name
            ),
            None,
            None,
            None,
        ));
    }
    // (`as_slice` also takes Fortran order, whose slice is not row-major.)
    if !array.is_c_contiguous() {
        return Err(data_error(
            "data is not C-contiguous (a slice or a transpose): pass numpy.ascontiguousarray(data)"
                .into(),
            None,
            None,
            None,
        ));
    }
    let Ok(values) = array.as_slice() else {
        // C order but not aligned (say, unpickled from a buffer received over the
        // network, as Dask's workers do): an aligned copy.
        let numpy = py.import("numpy")?;
        let copy = numpy.call_method1("require", (data, numpy.getattr("float64")?, "CA"))?;
        let copy: PyReadonlyArray2<'py, f64> = copy.extract()?;
        let values = copy
            .as_slice()
            .expect("required aligned and C-contiguous")
            .to_vec();
        check_finite(&values, layout)?;
        return Ok(Rows::Owned(values));
    };
    check_finite(values, layout)?;
    Ok(Rows::Borrowed(array))
}

/// A query: a dict column → value (any subset of the columns), or a full row.
pub(crate) fn query(layout: &Layout, value: &Bound<'_, PyAny>) -> PyResult<Query> {
    if let Ok(dict) = value.cast::<PyDict>() {
        let mut pairs: Vec<(String, f64)> = Vec::with_capacity(dict.len());
        for (k, v) in dict.iter() {
            let name: String = k.extract()?;
            let v: f64 = v.extract().map_err(|_| {
                data_error(
                    format!("query column `{name}`: {v} is not a number"),
                    None,
                    None,
                    Some(&name),
                )
            })?;
            pairs.push((name, v));
        }
        return Query::pairs(layout, pairs.iter().map(|(n, v)| (n.as_str(), *v)))
            .map_err(plan_error);
    }
    let row: Vec<f64> = value.extract().map_err(|_| {
        data_error(
            format!(
                "a query is a dict column → value or a full row of {} numbers, got {}",
                layout.dim(),
                describe(value)
            ),
            None,
            None,
            None,
        )
    })?;
    Query::full(layout, &row).map_err(plan_error)
}

/// `smooth=`: `False` (none), `True` (`"length"`), or a mode's name (`"length"`,
/// `"corners"`).
pub(crate) fn smooth_mode(value: &Bound<'_, PyAny>) -> PyResult<Option<stragen_plan::SmoothMode>> {
    if let Ok(on) = value.extract::<bool>() {
        return Ok(on.then_some(stragen_plan::SmoothMode::Length));
    }
    let name: String = value.extract().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err("smooth: True, False, \"length\" or \"corners\"")
    })?;
    name.parse().map(Some).map_err(plan_error)
}
