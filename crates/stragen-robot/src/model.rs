//! The robot a map records, as its planner's model ([`stragen_plan::StateModel`]): the
//! joints a row is planned on, their limits, and every other column computed from them
//! — a URDF robot's tips and torques (`urdf-data`), the Kanguera hand's positions,
//! coupled angles and torques (`kanguera-data`).

use crate::RobotError;
use kanguera_data::{HandRobot, HandRowModel};
use kanguera_model::Hand;
use std::path::Path;
use std::sync::Arc;
use stragen_groups::Layout;
use stragen_plan::{ModelError, StateModel};
use urdf_data::{RowModel, UrdfRobot};

/// How a robot crate makes a whole row from its joint columns: what [`RobotStates`]
/// wraps as a planner's model.
pub trait RowFunction: std::fmt::Debug + Send + Sync {
    /// The joint columns (layout indices).
    fn joint_columns(&self) -> Vec<usize>;
    /// Their `(lower, upper)` limits.
    fn joint_limits(&self) -> Vec<(f64, f64)>;
    /// The columns it computes.
    fn computed_columns(&self) -> Vec<usize>;
    /// Writes each row's computed columns from its joints.
    ///
    /// # Errors
    /// What the robot's model refuses.
    fn complete_rows(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError>;
}

/// A URDF robot's rows ([`RowModel`]: tips by forward kinematics, gravity torques).
impl RowFunction for RowModel {
    fn joint_columns(&self) -> Vec<usize> {
        RowModel::joint_columns(self).collect()
    }

    fn joint_limits(&self) -> Vec<(f64, f64)> {
        RowModel::joint_limits(self)
    }

    fn computed_columns(&self) -> Vec<usize> {
        RowModel::computed_columns(self)
    }

    fn complete_rows(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError> {
        let mut ws = self.workspace();
        let joints = RowModel::joint_columns(self);
        for row in rows {
            if let Some(c) = joints.clone().find(|&c| !row[c].is_finite()) {
                return Err(format!(
                    "joint `{}` = {} is not a number",
                    self.layout().columns()[c].name,
                    row[c]
                )
                .into());
            }
            self.complete_row(&mut ws, row);
        }
        Ok(())
    }
}

/// The Kanguera hand's rows ([`HandRowModel`]: from its 16 actuated angles).
impl RowFunction for HandRowModel {
    fn joint_columns(&self) -> Vec<usize> {
        HandRowModel::joint_columns(self)
    }

    fn joint_limits(&self) -> Vec<(f64, f64)> {
        HandRowModel::joint_limits(self)
    }

    fn computed_columns(&self) -> Vec<usize> {
        HandRowModel::computed_columns(self)
    }

    fn complete_rows(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError> {
        for row in rows {
            self.complete_row(row)?;
        }
        Ok(())
    }
}

/// A robot's rows as a planner's model: its name and columns, fixed once, beside the
/// function that makes the rows.
#[derive(Debug)]
pub struct RobotStates<R> {
    name: String,
    joints: Vec<usize>,
    limits: Vec<(f64, f64)>,
    computed: Vec<usize>,
    rows: R,
}

/// A URDF robot's rows as a planner's model.
pub type UrdfStates = RobotStates<RowModel>;
/// The Kanguera hand's rows as a planner's model.
pub type HandStates = RobotStates<HandRowModel>;

impl<R: RowFunction> RobotStates<R> {
    /// The model of `rows` (whose columns are the map's), named `name` in messages.
    pub fn new(name: impl Into<String>, rows: R) -> RobotStates<R> {
        RobotStates {
            name: name.into(),
            joints: rows.joint_columns(),
            limits: rows.joint_limits(),
            computed: rows.computed_columns(),
            rows,
        }
    }

    /// The rows' function.
    pub fn rows(&self) -> &R {
        &self.rows
    }
}

impl<R: RowFunction> StateModel for RobotStates<R> {
    fn name(&self) -> &str {
        &self.name
    }

    fn joint_columns(&self) -> &[usize] {
        &self.joints
    }

    fn joint_limits(&self) -> &[(f64, f64)] {
        &self.limits
    }

    fn computed_columns(&self) -> &[usize] {
        &self.computed
    }

    fn compute(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError> {
        self.rows.complete_rows(rows)
    }
}

/// The robot `layout` records, as a planner's model: `Ok(None)` when it records none
/// and no `urdf` is given.
///
/// * A URDF robot (`urdf_data::UrdfRobot`): its URDF read from `urdf` when given (the
///   file moved) or from the recorded path, and checked against the recorded SHA-256.
/// * The Kanguera hand (`kanguera_data::HandRobot`): the hand's own model; `urdf` (the
///   hand's exported URDF, for its velocity limits) does not change it.
/// * No record, `urdf` given: that URDF, its tips the layout's `positions` subgroups,
///   standard gravity; its columns must be the layout's.
///
/// # Errors
/// [`RobotError::UrdfData`] (a missing or changed URDF, a record it cannot read),
/// [`RobotError::Hand`], [`RobotError::Columns`] for a robot whose columns are not the
/// layout's, [`RobotError::UnknownRobot`] for a record of another kind.
pub fn robot_model(
    layout: &Layout,
    urdf: Option<&Path>,
) -> Result<Option<Arc<dyn StateModel>>, RobotError> {
    let Some(record) = layout.robot() else {
        let Some(path) = urdf else {
            return Ok(None);
        };
        let (source, rows) = unrecorded_rows(layout, path)?;
        return Ok(Some(urdf_states(layout, &source.file, rows)?));
    };
    match record.kind.as_str() {
        UrdfRobot::KIND => {
            let robot = UrdfRobot::from_record(record)?;
            let rows = robot.open(urdf)?;
            let file = urdf.map_or(robot.source.file.clone(), Path::to_path_buf);
            Ok(Some(urdf_states(layout, &file, rows)?))
        }
        HandRobot::KIND => {
            let hand = HandRobot::from_record(record)?;
            if !layout.same_columns(&kanguera_data::layout()) {
                return Err(RobotError::Columns {
                    robot: "the Kanguera hand".into(),
                    problem: "the layout is not the hand's 55 columns".into(),
                });
            }
            Ok(Some(Arc::new(HandStates::new(
                "the Kanguera hand",
                hand.rows(&Hand::kanguera())?,
            ))))
        }
        other => Err(RobotError::UnknownRobot {
            kind: other.to_owned(),
        }),
    }
}

/// The rows of the URDF at `path` for a layout that records no robot: its tips the
/// subgroups of the layout's positions group, standard gravity.
pub(crate) fn unrecorded_rows(
    layout: &Layout,
    path: &Path,
) -> Result<(urdf_data::UrdfSource, RowModel), RobotError> {
    let (source, model) = urdf_data::UrdfSource::read(path)?;
    let tips: Vec<String> = layout
        .group_id(stragen_groups::names::POSITIONS)
        .map(|g| {
            layout
                .group(g)
                .subgroups()
                .iter()
                .map(|s| s.name().to_owned())
                .collect()
        })
        .unwrap_or_default();
    let rows = RowModel::new(&model, &tips, urdf_model::STANDARD_GRAVITY)?;
    Ok((source, rows))
}

/// A planner on `map` with the robot the map records ([`robot_model`]; `urdf` as
/// there): what the CLI, the Python package and the pipeline plan with.
///
/// # Errors
/// As [`robot_model`], and [`RobotError::Plan`] for a map a planner refuses.
pub fn planner_for(
    map: impl Into<Arc<stragen_map::Map>>,
    urdf: Option<&Path>,
) -> Result<stragen_plan::Planner, RobotError> {
    let planner = stragen_plan::Planner::new(map)?;
    with_robot(planner, urdf)
}

/// `planner` with the robot its map records ([`robot_model`]), when it records one.
///
/// # Errors
/// As [`planner_for`].
pub fn with_robot(
    planner: stragen_plan::Planner,
    urdf: Option<&Path>,
) -> Result<stragen_plan::Planner, RobotError> {
    Ok(match robot_model(planner.map().layout(), urdf)? {
        Some(model) => planner.with_model(model)?,
        None => planner,
    })
}

/// The URDF model of the robot `layout` records (or of `urdf` when given), for what
/// only the URDF has (velocity limits): `Ok(None)` for a map of no URDF robot.
///
/// # Errors
/// As [`robot_model`].
pub fn urdf_of(
    layout: &Layout,
    urdf: Option<&Path>,
) -> Result<Option<urdf_model::Model>, RobotError> {
    if let Some(path) = urdf {
        if let Some(record) = layout.robot().filter(|r| r.kind == UrdfRobot::KIND) {
            return Ok(Some(
                UrdfRobot::from_record(record)?
                    .open(Some(path))?
                    .model()
                    .clone(),
            ));
        }
        return Ok(Some(urdf_model::Model::from_urdf_file(path)?));
    }
    match layout.robot().filter(|r| r.kind == UrdfRobot::KIND) {
        Some(record) => Ok(Some(
            UrdfRobot::from_record(record)?.open(None)?.model().clone(),
        )),
        None => Ok(None),
    }
}

fn urdf_states(
    layout: &Layout,
    file: &Path,
    rows: RowModel,
) -> Result<Arc<dyn StateModel>, RobotError> {
    let name = format!("{} ({})", rows.model().name(), file.display());
    if !rows.layout().same_columns(layout) {
        let theirs: Vec<&str> = rows
            .layout()
            .columns()
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let ours: Vec<&str> = layout.columns().iter().map(|c| c.name.as_str()).collect();
        let first = theirs
            .iter()
            .zip(&ours)
            .position(|(a, b)| a != b)
            .unwrap_or(theirs.len().min(ours.len()));
        return Err(RobotError::Columns {
            robot: name,
            problem: format!(
                "its data sets have {} columns, the map {} (first difference at column {}: `{}` against `{}`)",
                theirs.len(),
                ours.len(),
                first + 1,
                theirs.get(first).unwrap_or(&"–"),
                ours.get(first).unwrap_or(&"–")
            ),
        });
    }
    Ok(Arc::new(UrdfStates::new(name, rows)))
}
