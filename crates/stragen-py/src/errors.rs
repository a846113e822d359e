//! The Rust crates' typed errors as Python exceptions.
//!
//! `StragenError` is the base of all; `DataError` (bad data: `path`, `line`, `row`,
//! `column`, each `None` where it does not apply), `ParameterError` (`parameter`),
//! `NoRouteError` (`start`, `target`, `start_component`, `target_component`) and
//! `MapFileError` (an unreadable or corrupt map file, `path`) and `CollisionError`
//! (`which`, `pair`, `start`, `target`) derive from it.
//! Ctrl-C during training raises Python's own `KeyboardInterrupt`.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use std::path::Path;
use stragen_groups::TableError;
use stragen_map::{GroupRole, MapError, MapFileError as RustMapFileError, ParamError};
use stragen_plan::PlanError;

create_exception!(
    stragen,
    StragenError,
    PyException,
    "Every error of the stragen package."
);
create_exception!(
    stragen,
    DataError,
    StragenError,
    "Bad data: attributes path, line, row, column (None where they do not apply)."
);
create_exception!(
    stragen,
    ParameterError,
    StragenError,
    "A rejected parameter: attribute parameter names it."
);
create_exception!(
    stragen,
    NoRouteError,
    StragenError,
    "Start and target in different components: attributes start, target, start_component, target_component."
);
create_exception!(
    stragen,
    CollisionError,
    StragenError,
    "A start, target or row in collision, or no collision-free route: attributes which (the end, or None), pair (the first blocking pair, or None), start and target (nodes, or None)."
);
create_exception!(
    stragen,
    MapFileError,
    StragenError,
    "A map file that cannot be read, or is not a valid map: attribute path."
);

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("StragenError", py.get_type::<StragenError>())?;
    m.add("DataError", py.get_type::<DataError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("NoRouteError", py.get_type::<NoRouteError>())?;
    m.add("MapFileError", py.get_type::<MapFileError>())?;
    m.add("CollisionError", py.get_type::<CollisionError>())?;
    Ok(())
}

fn with_attrs(
    err: PyErr,
    attrs: &[(&str, Option<String>)],
    numbers: &[(&str, Option<u64>)],
) -> PyErr {
    Python::attach(|py| {
        let value = err.value(py);
        for (name, v) in attrs {
            let _ = value.setattr(*name, v.clone());
        }
        for (name, v) in numbers {
            let _ = value.setattr(*name, *v);
        }
    });
    err
}

/// A `DataError`; `row` is 0-based (arrays), `line` 1-based (files).
pub(crate) fn data_error(
    message: String,
    path: Option<&Path>,
    row: Option<usize>,
    column: Option<&str>,
) -> PyErr {
    data_error_at(message, path, None, row, column)
}

fn data_error_at(
    message: String,
    path: Option<&Path>,
    line: Option<u64>,
    row: Option<usize>,
    column: Option<&str>,
) -> PyErr {
    with_attrs(
        DataError::new_err(message),
        &[
            ("path", path.map(|p| p.display().to_string())),
            ("column", column.map(str::to_owned)),
        ],
        &[("line", line), ("row", row.map(|r| r as u64))],
    )
}

/// A `ParameterError` naming `parameter`.
pub(crate) fn param_error(message: String, parameter: &str) -> PyErr {
    with_attrs(
        ParameterError::new_err(message),
        &[("parameter", Some(parameter.to_owned()))],
        &[],
    )
}

fn parameter_of(e: &ParamError) -> &'static str {
    match e {
        ParamError::ActivityPercentage(_) => "p",
        ParamError::LearningRate(_) => "epsilon_b",
        ParamError::FinalRateFactor(_) => "alpha_f",
        ParamError::SigmaF(_) => "sigma_f",
        ParamError::Candidates(_) => "q",
        ParamError::TrainingIterations(_) => "t_max",
        ParamError::Noise(_) => "noise",
        ParamError::PruneIterations(_) => "iterations",
        ParamError::UnknownGroup {
            which: GroupRole::Activity,
            ..
        } => "zeta",
        ParamError::UnknownGroup {
            which: GroupRole::Neighbourhood,
            ..
        } => "eta",
        ParamError::TooFewSamples(_) => "data",
        _ => "parameters",
    }
}

pub(crate) fn map_error(e: MapError) -> PyErr {
    let message = e.to_string();
    match e {
        MapError::Params(p) => param_error(message, parameter_of(&p)),
        MapError::File(f) => map_file_error(message, &f),
        MapError::Interrupted { .. } => pyo3::exceptions::PyKeyboardInterrupt::new_err(message),
        MapError::Normalization(_)
        | MapError::DimensionMismatch { .. }
        | MapError::LayoutMismatch
        | MapError::SampleNotFinite { .. }
        | MapError::AllSamplesEqual(_) => data_error(message, None, None, None),
        _ => StragenError::new_err(message),
    }
}

fn map_file_error(message: String, e: &RustMapFileError) -> PyErr {
    let path = e.path().map(|p| p.display().to_string());
    with_attrs(MapFileError::new_err(message), &[("path", path)], &[])
}

pub(crate) fn plan_error(e: PlanError) -> PyErr {
    let message = e.to_string();
    match &e {
        PlanError::NoRoute {
            start,
            target,
            start_component,
            target_component,
        } => with_attrs(
            NoRouteError::new_err(message),
            &[],
            &[
                ("start", Some(u64::from(start.0))),
                ("target", Some(u64::from(target.0))),
                ("start_component", Some(u64::from(*start_component))),
                ("target_component", Some(u64::from(*target_component))),
            ],
        ),
        PlanError::Blocked { which, blocked, .. } => with_attrs(
            CollisionError::new_err(message),
            &[
                ("which", Some(which.clone())),
                ("pair", Some(blocked.by.clone())),
            ],
            &[("start", None), ("target", None)],
        ),
        PlanError::NoValidRoute {
            start,
            target,
            summary,
            ..
        } => with_attrs(
            CollisionError::new_err(message),
            &[
                ("which", None),
                ("pair", summary.causes.first().map(|c| c.0.clone())),
            ],
            &[
                ("start", Some(u64::from(start.0))),
                ("target", Some(u64::from(target.0))),
            ],
        ),
        PlanError::UnknownColumn { name } | PlanError::DuplicateColumn { name } => {
            data_error(message, None, None, Some(name))
        }
        PlanError::NotFinite { column, .. } => data_error(message, None, None, Some(column)),
        PlanError::WrongWidth { .. }
        | PlanError::UnknownQuery { .. }
        | PlanError::UnknownJoin { .. } => data_error(message, None, None, None),
        PlanError::OutsideLimits { column, .. } => data_error(message, None, None, Some(column)),
        PlanError::QueryFile { path, line, .. } => {
            data_error_at(message, Some(path), Some(*line), None, None)
        }
        PlanError::UnknownGroup { .. }
        | PlanError::InvalidWeight { .. }
        | PlanError::NoPositiveWeight => param_error(message, "criterion"),
        PlanError::UnknownPlanner { .. } => param_error(message, "planner"),
        PlanError::OptionNotApplicable { option, .. } => param_error(message, option),
        PlanError::InvalidK { .. } => param_error(message, "k"),
        PlanError::InvalidTolerance { .. } => param_error(message, "tolerance"),
        PlanError::InvalidLimit { column, .. } => param_error(message, column),
        _ => StragenError::new_err(message),
    }
}

pub(crate) fn table_error(e: TableError) -> PyErr {
    let message = e.to_string();
    let (path, line, column) = match &e {
        TableError::Io { path, .. }
        | TableError::Header { path, .. }
        | TableError::TooFewRows { path, .. } => (Some(path.as_path()), None, None),
        TableError::Malformed { path, line, .. }
        | TableError::JsonLine { path, line, .. }
        | TableError::LineTooLong { path, line, .. }
        | TableError::FieldCount { path, line, .. } => (Some(path.as_path()), Some(*line), None),
        TableError::EmptyField { path, line, column }
        | TableError::NotANumber {
            path, line, column, ..
        }
        | TableError::NotFinite {
            path, line, column, ..
        } => (Some(path.as_path()), Some(*line), Some(column.as_str())),
        _ => (None, None, None),
    };
    data_error_at(message, path, line, None, column)
}

/// A robot a map records that cannot be opened (a moved or changed URDF): a `DataError`
/// naming the file when there is one.
pub(crate) fn robot_error(e: stragen_robot::RobotError) -> PyErr {
    let message = e.to_string();
    match &e {
        stragen_robot::RobotError::UrdfData(
            urdf_data::DataError::RobotFileMissing { path, .. }
            | urdf_data::DataError::RobotFileChanged { path, .. },
        ) => data_error(message, Some(path), None, None),
        _ => data_error(message, None, None, None),
    }
}
