//! States of the robot a map records (spec section 12): [`StateModel`], what a robot
//! crate implements so that every planned row is a state of its robot, and the rules a
//! planner applies to rows with or without one.
//!
//! * With a model, a row's **joint columns** are planned (clamped to the joint limits,
//!   interpolated along straight segments) and every **computed column** is the model's
//!   value at those joints — never an interpolation, never a node's learned value.
//! * Without one, every column is planned, clamped to the data's range (the map's
//!   normalization bounds); rows between nodes are interpolations, flagged as such.

use crate::PlanError;
use std::fmt;
use std::sync::Arc;
use stragen_map::Map;

/// The error a [`StateModel`] returns.
pub type ModelError = Box<dyn std::error::Error + Send + Sync>;

/// A robot's model of the rows of a map: which columns are its independent joints, their
/// limits, and the other columns it computes from them. Implemented by the crates that
/// join maps to robots (`stragen-robot`: a URDF's tips and torques, the Kanguera hand's);
/// this crate knows no robot.
///
/// Column indices are the map layout's; [`Planner::with_model`](crate::Planner::with_model)
/// checks them.
pub trait StateModel: fmt::Debug + Send + Sync {
    /// The robot, for messages and the trajectory JSON (`panda (/…/panda.urdf)`).
    fn name(&self) -> &str;
    /// The joint columns: the robot's independent coordinates.
    fn joint_columns(&self) -> &[usize];
    /// Each joint column's `(lower, upper)` limit, physical units (infinite: none).
    fn joint_limits(&self) -> &[(f64, f64)];
    /// The columns [`StateModel::compute`] writes (disjoint from the joint columns).
    fn computed_columns(&self) -> &[usize];
    /// Writes every computed column of each row from the row's joint columns (physical
    /// units, inside the limits).
    ///
    /// # Errors
    /// Whatever the model refuses (an angle it cannot take).
    fn compute(&self, rows: &mut [Vec<f64>]) -> Result<(), ModelError>;
}

/// How a planner turns a map's nodes and segments into rows: the robot's model when the
/// map has one, else the data's range. Built once per planner.
#[derive(Clone, Debug)]
pub(crate) struct States {
    model: Option<Arc<dyn StateModel>>,
    /// Per column, the bounds a row is clamped to (physical units).
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per column, whether it is planned (interpolated); the others are computed.
    planned: Vec<bool>,
}

impl States {
    /// The data's range: every column planned, clamped to the normalization's bounds.
    pub(crate) fn of_data(map: &Map) -> States {
        let n = map.normalization();
        States {
            model: None,
            lower: n.min().to_vec(),
            upper: n.max().to_vec(),
            planned: vec![true; map.layout().dim()],
        }
    }

    /// The robot's model: its joint columns planned inside their limits, the rest
    /// computed.
    ///
    /// # Errors
    /// [`PlanError::Model`] for a model whose columns do not fit the layout (out of range,
    /// repeated, a joint also computed, limits not one per joint or not ordered).
    pub(crate) fn of_model(map: &Map, model: Arc<dyn StateModel>) -> Result<States, PlanError> {
        let dim = map.layout().dim();
        let bad = |problem: String| PlanError::Model {
            robot: model.name().to_owned(),
            problem,
        };
        let joints = model.joint_columns();
        let limits = model.joint_limits();
        if limits.len() != joints.len() {
            return Err(bad(format!(
                "{} limits for {} joint columns",
                limits.len(),
                joints.len()
            )));
        }
        let mut role = vec![0u8; dim];
        for (&c, what) in joints
            .iter()
            .map(|c| (c, 1u8))
            .chain(model.computed_columns().iter().map(|c| (c, 2u8)))
        {
            if c >= dim {
                return Err(bad(format!("column {c} of a layout of {dim}")));
            }
            if role[c] != 0 {
                return Err(bad(format!(
                    "column `{}` named twice",
                    map.layout().columns()[c].name
                )));
            }
            role[c] = what;
        }
        let mut lower = vec![f64::NEG_INFINITY; dim];
        let mut upper = vec![f64::INFINITY; dim];
        for (&c, &(lo, hi)) in joints.iter().zip(limits) {
            if lo.is_nan() || hi.is_nan() || lo > hi {
                return Err(bad(format!(
                    "joint column `{}`: limits [{lo}, {hi}]",
                    map.layout().columns()[c].name
                )));
            }
            (lower[c], upper[c]) = (lo, hi);
        }
        // Columns the model neither plans nor computes are planned as without a model,
        // inside the data's range.
        let n = map.normalization();
        for c in (0..dim).filter(|&c| role[c] == 0) {
            (lower[c], upper[c]) = (n.min()[c], n.max()[c]);
        }
        Ok(States {
            planned: role.iter().map(|&r| r != 2).collect(),
            model: Some(model),
            lower,
            upper,
        })
    }

    /// The model, if the map has one.
    pub(crate) fn model(&self) -> Option<&Arc<dyn StateModel>> {
        self.model.as_ref()
    }

    /// The robot's name, if there is a model.
    pub(crate) fn robot(&self) -> Option<String> {
        self.model.as_ref().map(|m| m.name().to_owned())
    }

    /// The columns a model computes (none without one).
    pub(crate) fn computed(&self) -> impl Iterator<Item = usize> + '_ {
        self.planned
            .iter()
            .enumerate()
            .filter(|(_, p)| !**p)
            .map(|(c, _)| c)
    }

    /// Whether a query giving `columns` fixes a state: every joint column with a model,
    /// every column of `zeta` without one.
    pub(crate) fn determined_by(&self, map: &Map, columns: &[usize]) -> bool {
        let needed: Vec<usize> = match &self.model {
            Some(m) => m.joint_columns().to_vec(),
            None => map
                .layout()
                .group(map.params().given().zeta)
                .range()
                .collect(),
        };
        needed.iter().all(|c| columns.contains(c))
    }

    /// The first planned column of `row` outside its bounds: `(column, lower, upper)`.
    pub(crate) fn outside(&self, row: &[f64], columns: &[usize]) -> Option<(usize, f64, f64)> {
        columns
            .iter()
            .copied()
            .filter(|&c| self.planned[c])
            .find(|&c| !(row[c] >= self.lower[c] && row[c] <= self.upper[c]))
            .map(|c| (c, self.lower[c], self.upper[c]))
    }

    /// Clamps the planned columns of `row` into their bounds.
    pub(crate) fn clamp(&self, row: &mut [f64]) {
        for (c, v) in row.iter_mut().enumerate() {
            if self.planned[c] {
                *v = v.clamp(self.lower[c], self.upper[c]);
            }
        }
    }

    /// The point `t` of the way from `a` to `b` on the planned columns, into `out` (its
    /// computed columns are left for [`States::complete`]); `t = 1` gives `b`'s exactly.
    pub(crate) fn lerp_into(&self, a: &[f64], b: &[f64], t: f64, out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            *o = if t >= 1.0 {
                b[c]
            } else if self.planned[c] {
                a[c] + t * (b[c] - a[c])
            } else {
                f64::NAN
            };
        }
    }

    /// Computes the rows' computed columns (a no-op without a model).
    pub(crate) fn complete(&self, rows: &mut [Vec<f64>]) -> Result<(), PlanError> {
        let Some(model) = &self.model else {
            return Ok(());
        };
        model.compute(rows).map_err(|e| PlanError::Model {
            robot: model.name().to_owned(),
            problem: e.to_string(),
        })
    }
}
