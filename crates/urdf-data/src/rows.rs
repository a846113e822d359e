//! [`RowModel`]: a URDF data set's columns and how a row follows from its joints — the
//! one place a row's tip positions and static torques are computed, for the data sets'
//! rows and for any row a planner makes (spec section 12: the model is the truth for
//! every column it determines).

use crate::selection::{Joints, Resolved, Vary};
use crate::{ANGLES, DataError, EFFORTS, POSITIONS, TORQUES};
use nalgebra::Vector3;
use std::ops::Range;
use stragen_groups::{Column, Layout, RobotRecord};
use urdf_model::Data;
use urdf_model::model::{LinkId, Model};

/// A robot's data-set columns (`<tip>.x/.y/.z`, `<joint>`, `<joint>.tau`) and their
/// model: given a row's joint columns, the tips' origins in the root frame and the
/// static torques under gravity, exactly as every row of a [`crate::Dataset`] is made.
///
/// # Example
/// ```
/// use urdf_data::RowModel;
/// let urdf = r#"<robot name="arm"><link name="base"/><link name="tip"/>
///   <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/>
///     <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
///     <limit lower="-1" upper="1" effort="5" velocity="1"/></joint></robot>"#;
/// let model = urdf_model::Model::from_urdf_str(urdf)?;
/// let rows = RowModel::new(&model, &[], urdf_model::STANDARD_GRAVITY)?;
/// let mut row = vec![0.0; rows.layout().dim()]; // tip.x, tip.y, tip.z, j1, j1.tau
/// row[3] = 0.5;
/// rows.complete_row(&mut rows.workspace(), &mut row);
/// assert_eq!(row[2], 0.3); // the tip is the joint's origin: it does not move
/// assert_eq!(rows.joint_limits(), vec![(-1.0, 1.0)]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct RowModel {
    model: Model,
    tips: Vec<LinkId>,
    /// The actuated coordinate of each angle column.
    order: Vec<usize>,
    /// The varying coordinates and the held configuration.
    joints: Resolved,
    /// Whether the layout ends with the measured efforts (a recording's, not computed).
    measured: bool,
    layout: Layout,
    gravity: [f64; 3],
}

/// The buffers one thread needs to make rows ([`RowModel::workspace`]).
#[derive(Debug, Clone)]
pub struct RowWorkspace {
    data: Data,
    pub(crate) q: Vec<f64>,
    tau: Vec<f64>,
}

impl RowModel {
    /// The columns of `model` with `tips` (link names; empty: the tree's leaves) as the
    /// positions, under `gravity` (m/s², root frame).
    ///
    /// # Errors
    /// [`DataError::InvalidParameter`] for a non-finite gravity or a tip named twice;
    /// [`DataError::Model`] for a tip that is not a link; [`DataError::Layout`] when
    /// joint and link names make two columns of one name.
    pub fn new(model: &Model, tips: &[String], gravity: [f64; 3]) -> Result<RowModel, DataError> {
        RowModel::with_joints(model, tips, gravity, &Joints::all())
    }

    /// As [`RowModel::new`], only `joints` varying: the others are held (every row's
    /// tips and torques are those of the whole robot with them where they are held)
    /// and have no columns. Without `tips`, the tips are a chain's last link
    /// ([`Vary::Chain`]), or else the leaves that a varying joint moves (every leaf
    /// when every joint varies).
    ///
    /// # Errors
    /// As [`RowModel::new`], and [`Joints::resolve`]'s.
    pub fn with_joints(
        model: &Model,
        tips: &[String],
        gravity: [f64; 3],
        joints: &Joints,
    ) -> Result<RowModel, DataError> {
        let resolved = if joints.is_all() {
            Resolved::all(model)
        } else {
            joints.resolve(model)?
        };
        let invalid = |what, value: String, reason| DataError::InvalidParameter {
            what,
            value,
            reason,
        };
        if gravity.iter().any(|g| !g.is_finite()) {
            return Err(invalid("gravity", format!("{gravity:?}"), "must be finite"));
        }
        let tips: Vec<LinkId> = if !tips.is_empty() {
            tips.iter()
                .map(|t| model.link_id(t))
                .collect::<Result<_, _>>()?
        } else if joints.is_all() {
            model.leaves()
        } else if let Vary::Chain { tip, .. } = &joints.vary {
            vec![model.link_id(tip)?]
        } else {
            let mut varies = vec![false; model.dof()];
            for &a in resolved.varying() {
                varies[a] = true;
            }
            model
                .leaves()
                .into_iter()
                .filter(|&leaf| {
                    model.path(leaf).iter().any(|&j| {
                        let joint = model.joint(j);
                        joint.is_actuated() && joint.coordinate.is_some_and(|c| varies[c.actuated])
                    })
                })
                .collect()
        };
        for (k, tip) in tips.iter().enumerate() {
            if tips[..k].contains(tip) {
                return Err(invalid("tip", model.link(*tip).name.clone(), "named twice"));
            }
        }
        let (order, layout) = layout_for(model, &tips, resolved.varying(), false)?;
        // What `generate` writes, `train` must read: refused here, before any row.
        layout.check_file_limits()?;
        Ok(RowModel {
            model: model.clone(),
            tips,
            order,
            joints: resolved,
            measured: false,
            layout,
            gravity,
        })
    }

    /// These rows with a group `efforts` after the torques: each varying joint's
    /// measured effort (`<joint>.effort`, N·m or N), as a recording has it — carried as
    /// data, never computed (the model's torques are the static ones).
    ///
    /// # Errors
    /// [`DataError::Layout`] when a column would be named twice; the file limits.
    pub fn with_measured_efforts(mut self) -> Result<RowModel, DataError> {
        if self.measured {
            return Ok(self);
        }
        // A robot recorded already records the efforts too.
        let robot = match self.layout.robot() {
            Some(record) => {
                let mut robot = crate::UrdfRobot::from_record(record)?;
                robot.measured_efforts = true;
                Some(robot.record())
            }
            None => None,
        };
        let (order, layout) = layout_for(&self.model, &self.tips, self.joints.varying(), true)?;
        layout.check_file_limits()?;
        self.order = order;
        self.layout = layout.with_robot(robot);
        self.measured = true;
        Ok(self)
    }

    /// Whether the layout ends with measured efforts ([`RowModel::with_measured_efforts`]).
    pub fn has_measured_efforts(&self) -> bool {
        self.measured
    }

    /// The measured efforts' columns (empty without them).
    pub fn effort_columns(&self) -> Range<usize> {
        let start = 3 * self.tips.len() + 2 * self.order.len();
        start..start + if self.measured { self.order.len() } else { 0 }
    }

    /// The columns (with the robot's record once one is given).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Records `robot` in the layout.
    fn record(&mut self, robot: RobotRecord) {
        self.layout = self.layout.clone().with_robot(Some(robot));
    }

    /// These rows recording their robot in the layout (so in the layout file written
    /// and every map trained on it): `source`, the tips, gravity, the held joints and
    /// whether efforts were measured ([`crate::UrdfRobot`]).
    pub fn with_source(mut self, source: &crate::UrdfSource) -> RowModel {
        let robot = crate::UrdfRobot {
            source: source.clone(),
            tips: self.tip_names(),
            gravity: self.gravity,
            held: self.joints.held_map(&self.model),
            measured_efforts: self.measured,
        };
        self.record(robot.record());
        self
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The tip links, in column order.
    pub fn tips(&self) -> &[LinkId] {
        &self.tips
    }

    /// The tip links' names, in column order.
    pub fn tip_names(&self) -> Vec<String> {
        self.tips
            .iter()
            .map(|&t| self.model.link(t).name.clone())
            .collect()
    }

    /// Gravity, m/s², root frame.
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }

    /// The actuated coordinate (index into [`Model::actuated`]) of each angle column.
    pub fn joint_order(&self) -> &[usize] {
        &self.order
    }

    /// The varying actuated coordinates (indices into [`Model::actuated`]), ascending:
    /// every one unless joints are held.
    pub fn varying(&self) -> &[usize] {
        self.joints.varying()
    }

    /// The held joints and their values, in coordinate order (none unless a
    /// [`Joints`] selection held some).
    pub fn held(&self) -> Vec<(String, f64)> {
        self.joints.held(&self.model)
    }

    /// A whole configuration of the robot: the held joints at their values, the
    /// varying ones at 0 — what a row's joint columns are written over
    /// ([`RowModel::configuration_of`]).
    pub fn base_configuration(&self) -> &[f64] {
        self.joints.base()
    }

    /// The robot's whole configuration in `row` (D values): its joint columns, and the
    /// held joints where they are held.
    ///
    /// # Panics
    /// If `row` is not D long or `q` not the robot's dof long (a caller's bug).
    pub fn configuration_of(&self, row: &[f64], q: &mut [f64]) {
        assert_eq!(row.len(), self.layout.dim(), "a row has D values");
        q.copy_from_slice(self.joints.base());
        for (&a, &v) in self.order.iter().zip(&row[self.joint_columns()]) {
            q[a] = v;
        }
    }

    /// The joint columns (the group `angles`): what a row's other columns follow from.
    pub fn joint_columns(&self) -> Range<usize> {
        let tips = 3 * self.tips.len();
        tips..tips + self.order.len()
    }

    /// The columns the model computes from the joints: the positions and the torques
    /// (not the measured efforts).
    pub fn computed_columns(&self) -> Vec<usize> {
        let torques = self.joint_columns().end..self.joint_columns().end + self.order.len();
        (0..3 * self.tips.len()).chain(torques).collect()
    }

    /// Each joint column's position limits `(lower, upper)`, rad or m: the URDF's
    /// `<limit>` of revolute and prismatic joints; unbounded for continuous joints.
    pub fn joint_limits(&self) -> Vec<(f64, f64)> {
        self.order
            .iter()
            .map(|&a| {
                self.model
                    .joint(self.model.actuated()[a])
                    .limits
                    .map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper))
            })
            .collect()
    }

    /// Buffers for [`RowModel::complete_row`].
    pub fn workspace(&self) -> RowWorkspace {
        RowWorkspace {
            data: self.model.data(),
            q: self.joints.base().to_vec(),
            tau: vec![0.0; self.model.dof()],
        }
    }

    /// Computes `row`'s positions and torques from its joint columns (which it leaves
    /// as they are).
    ///
    /// # Panics
    /// If `row` is not D long or a joint value is not finite (a caller's bug).
    pub fn complete_row(&self, ws: &mut RowWorkspace, row: &mut [f64]) {
        assert_eq!(row.len(), self.layout.dim(), "a row has D values");
        let joints = self.joint_columns();
        for (&a, &v) in self.order.iter().zip(&row[joints]) {
            ws.q[a] = v;
        }
        self.fill(ws, row);
    }

    /// Writes the row of the configuration in `ws.q` into `out`.
    pub(crate) fn fill(&self, ws: &mut RowWorkspace, out: &mut [f64]) {
        assert_eq!(
            out.len(),
            self.layout.dim(),
            "a row of this data set has D values"
        );
        self.model
            .forward(&mut ws.data, &ws.q)
            .expect("configurations are finite and of the robot's length");
        for (k, &tip) in self.tips.iter().enumerate() {
            let p = self.model.link_pose(&ws.data, tip).translation.vector;
            out[3 * k..3 * k + 3].copy_from_slice(p.as_slice());
        }
        let g = Vector3::from(self.gravity);
        self.model
            .gravity_torques(&mut ws.data, &g, &mut ws.tau)
            .expect("the buffer has dof values");
        let (angles, torques) = out[3 * self.tips.len()..].split_at_mut(self.order.len());
        for ((angle, torque), &a) in angles.iter_mut().zip(torques.iter_mut()).zip(&self.order) {
            *angle = ws.q[a];
            *torque = ws.tau[a];
        }
    }
}

/// The column order of the joints and the layout: positions per tip; angles and
/// torques per branch (the actuated joints on the way to each tip not already on an
/// earlier tip's way, then any others as `other`); held joints have none.
fn layout_for(
    model: &Model,
    tips: &[LinkId],
    varying: &[usize],
    measured: bool,
) -> Result<(Vec<usize>, Layout), DataError> {
    // A held joint has no column: as if claimed already.
    let mut claimed = vec![true; model.dof()];
    for &a in varying {
        claimed[a] = false;
    }
    let mut branches: Vec<(String, Vec<usize>)> = Vec::new();
    for &tip in tips {
        let joints: Vec<usize> = model
            .path(tip)
            .into_iter()
            .filter(|&j| model.joint(j).is_actuated())
            .filter_map(|j| model.joint(j).coordinate)
            .map(|c| c.actuated)
            .filter(|&a| !std::mem::replace(&mut claimed[a], true))
            .collect();
        if !joints.is_empty() {
            branches.push((model.link(tip).name.clone(), joints));
        }
    }
    let rest: Vec<usize> = (0..model.dof()).filter(|&a| !claimed[a]).collect();
    if !rest.is_empty() {
        let name = if branches.iter().any(|(n, _)| n == "other") {
            "other joints"
        } else {
            "other"
        };
        branches.push((name.to_owned(), rest));
    }
    let order: Vec<usize> = branches
        .iter()
        .flat_map(|(_, j)| j.iter().copied())
        .collect();
    let joint = |a: usize| model.joint(model.actuated()[a]);
    let mut builder = Layout::builder().group(POSITIONS);
    for &tip in tips {
        let name = &model.link(tip).name;
        builder = builder.subgroup(name, ["x", "y", "z"].map(|a| format!("{name}.{a}")), "m");
    }
    // Angles and torques: one subgroup per branch, each column in its joint's unit.
    let angle = |a: usize| Column {
        name: joint(a).name.clone(),
        unit: joint(a).kind.position_unit().to_owned(),
    };
    let torque = |a: usize| Column {
        name: format!("{}.tau", joint(a).name),
        unit: joint(a).kind.torque_unit().to_owned(),
    };
    let effort = |a: usize| Column {
        name: format!("{}.effort", joint(a).name),
        unit: joint(a).kind.torque_unit().to_owned(),
    };
    let mut groups: Vec<(&str, &dyn Fn(usize) -> Column)> =
        vec![(ANGLES, &angle), (TORQUES, &torque)];
    if measured {
        groups.push((EFFORTS, &effort));
    }
    for (group, column) in groups {
        builder = builder.group(group);
        for (name, joints) in &branches {
            builder = builder.subgroup_of(name, joints.iter().map(|&a| column(a)));
        }
    }
    Ok((order, builder.build()?))
}
