//! Forward kinematics and point Jacobians, evaluated into a [`Data`] workspace.

use crate::UrdfError;
use crate::model::{JointKind, LinkId, Model};
use nalgebra::{Isometry3, Matrix3xX, Point3, Translation3, UnitQuaternion, Vector3};

/// The workspace of one evaluation (Pinocchio's `Data`): the configuration it was last
/// evaluated at, the link poses and the joints' world axes, plus the buffers the
/// statics need. Make one per thread with [`Model::data`] and reuse it: evaluating
/// allocates nothing.
#[derive(Debug, Clone)]
pub struct Data {
    /// Actuated coordinates of the last [`Model::forward`].
    pub(crate) q: Vec<f64>,
    /// Pose of every link in the root frame.
    pub(crate) link: Vec<Isometry3<f64>>,
    /// Every joint's unit axis in the root frame.
    pub(crate) axis: Vec<Vector3<f64>>,
    /// Every joint frame's origin in the root frame.
    pub(crate) origin: Vec<Vector3<f64>>,
    /// Subtree masses (statics).
    pub(crate) mass: Vec<f64>,
    /// Subtree first moments Σ m·c (statics).
    pub(crate) moment: Vec<Vector3<f64>>,
}

impl Model {
    /// A workspace for this model.
    pub fn data(&self) -> Data {
        let n = self.links.len();
        Data {
            q: vec![0.0; self.dof()],
            link: vec![Isometry3::identity(); n],
            axis: vec![Vector3::zeros(); n - 1],
            origin: vec![Vector3::zeros(); n - 1],
            mass: vec![0.0; n],
            moment: vec![Vector3::zeros(); n],
        }
    }

    /// The position of every joint (actuated ones and mimics) for actuated coordinates
    /// `q`, in [`Model::joints`] order (0 for fixed joints).
    pub fn joint_positions(&self, q: &[f64]) -> Result<Vec<f64>, UrdfError> {
        self.check_q(q)?;
        Ok(self
            .joints
            .iter()
            .map(|j| {
                j.coordinate
                    .map_or(0.0, |c| c.multiplier * q[c.actuated] + c.offset)
            })
            .collect())
    }

    fn check_q(&self, q: &[f64]) -> Result<(), UrdfError> {
        if q.len() != self.dof() {
            return Err(UrdfError::WrongLength {
                what: "q",
                expected: self.dof(),
                got: q.len(),
            });
        }
        match q.iter().position(|v| !v.is_finite()) {
            Some(index) => Err(UrdfError::NotFiniteInput {
                what: "q",
                index,
                value: q[index],
            }),
            None => Ok(()),
        }
    }

    /// Evaluates every link pose at actuated coordinates `q` (length [`Model::dof`]).
    ///
    /// # Errors
    /// [`UrdfError::WrongLength`] or [`UrdfError::NotFiniteInput`]; `data` is then
    /// unchanged.
    ///
    /// # Complexity
    /// O(links), no allocation.
    pub fn forward(&self, data: &mut Data, q: &[f64]) -> Result<(), UrdfError> {
        self.check_q(q)?;
        data.q.copy_from_slice(q);
        data.link[0] = Isometry3::identity();
        for (k, joint) in self.joints.iter().enumerate() {
            let frame = data.link[joint.parent.index()] * joint.origin;
            let position = joint
                .coordinate
                .map_or(0.0, |c| c.multiplier * q[c.actuated] + c.offset);
            let motion = match joint.kind {
                JointKind::Fixed => Isometry3::identity(),
                JointKind::Revolute | JointKind::Continuous => Isometry3::from_parts(
                    Translation3::identity(),
                    UnitQuaternion::from_axis_angle(&joint.axis, position),
                ),
                JointKind::Prismatic => Isometry3::from_parts(
                    Translation3::from(joint.axis.into_inner() * position),
                    UnitQuaternion::identity(),
                ),
            };
            data.axis[k] = frame.rotation * joint.axis.into_inner();
            data.origin[k] = frame.translation.vector;
            data.link[k + 1] = frame * motion;
        }
        Ok(())
    }

    /// The pose of `link` in the root frame at the last [`Model::forward`].
    pub fn link_pose<'d>(&self, data: &'d Data, link: LinkId) -> &'d Isometry3<f64> {
        &data.link[link.index()]
    }

    /// The columns of a point's Jacobian: calls `column(actuated, multiplier, ∂p/∂q_joint)`
    /// for every movable joint between the root and `link`, for the point `p` (root
    /// frame) fixed to `link`.
    pub(crate) fn jacobian_columns(
        &self,
        data: &Data,
        link: LinkId,
        p: &Vector3<f64>,
        mut column: impl FnMut(usize, f64, Vector3<f64>),
    ) {
        let mut at = link;
        while let Some(j) = self.parent_joint(at) {
            let joint = &self.joints[j.index()];
            if let Some(c) = joint.coordinate {
                let k = j.index();
                let d = match joint.kind {
                    JointKind::Prismatic => data.axis[k],
                    _ => data.axis[k].cross(&(p - data.origin[k])),
                };
                column(c.actuated, c.multiplier, d);
            }
            at = joint.parent;
        }
    }

    /// The Jacobian ∂p/∂q (3 × [`Model::dof`], root frame) of the point `point` given
    /// in `link`'s frame, at the last [`Model::forward`]. Mimic joints add their
    /// column times their multiplier (the chain rule).
    ///
    /// # Complexity
    /// O(depth of `link`) after the zeroing of `out`; no allocation.
    pub fn point_jacobian_into(
        &self,
        data: &Data,
        link: LinkId,
        point: &Point3<f64>,
        out: &mut Matrix3xX<f64>,
    ) -> Result<(), UrdfError> {
        if out.ncols() != self.dof() {
            return Err(UrdfError::WrongLength {
                what: "Jacobian columns",
                expected: self.dof(),
                got: out.ncols(),
            });
        }
        out.fill(0.0);
        let p = (data.link[link.index()] * point).coords;
        self.jacobian_columns(data, link, &p, |a, m, d| {
            let mut col = out.column_mut(a);
            col += m * d;
        });
        Ok(())
    }

    /// [`Model::point_jacobian_into`] into a new matrix.
    pub fn point_jacobian(&self, data: &Data, link: LinkId, point: &Point3<f64>) -> Matrix3xX<f64> {
        let mut out = Matrix3xX::zeros(self.dof());
        self.point_jacobian_into(data, link, point, &mut out)
            .expect("the matrix has dof columns");
        out
    }

    /// The centre of mass of the whole robot in the root frame, at the last
    /// [`Model::forward`]; `None` when the robot has no mass.
    pub fn center_of_mass(&self, data: &Data) -> Option<Point3<f64>> {
        let mass = self.mass();
        (mass > 0.0).then(|| {
            let moment: Vector3<f64> = self
                .links
                .iter()
                .zip(&data.link)
                .map(|(l, pose)| l.inertial.mass * (pose * l.inertial.com).coords)
                .sum();
            Point3::from(moment / mass)
        })
    }
}

impl Data {
    /// The actuated coordinates of the last evaluation.
    pub fn q(&self) -> &[f64] {
        &self.q
    }
}
