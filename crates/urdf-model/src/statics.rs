//! Static torques: gravity through the whole tree, and forces at tip links.

use crate::UrdfError;
use crate::kinematics::Data;
use crate::model::{JointKind, LinkId, Model};
use nalgebra::{Point3, Vector3};

/// Standard gravity in the root frame, m/s² (z up).
pub const STANDARD_GRAVITY: [f64; 3] = [0.0, 0.0, -9.80665];

/// A force that a point of a link exerts on the environment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipForce {
    /// The link.
    pub link: LinkId,
    /// The point, in the link's frame (the origin for a tip).
    pub point: Point3<f64>,
    /// The force, N, root frame.
    pub force: Vector3<f64>,
}

impl Model {
    /// The actuated joints' torques that hold the robot against gravity `gravity`
    /// (m/s², root frame) at the last [`Model::forward`]: τ = ∂V/∂q for the potential
    /// energy V = −Σ mᵢ·⟨g, cᵢ⟩, through the mimics by the chain rule (Pinocchio's
    /// generalized gravity, for a model without mimics). Written into `out`
    /// (length [`Model::dof`]).
    ///
    /// # Complexity
    /// O(links): one backward pass accumulating subtree masses and first moments; no
    /// allocation.
    pub fn gravity_torques(
        &self,
        data: &mut Data,
        gravity: &Vector3<f64>,
        out: &mut [f64],
    ) -> Result<(), UrdfError> {
        self.check_out(out)?;
        out.fill(0.0);
        for (l, link) in self.links.iter().enumerate() {
            data.mass[l] = link.inertial.mass;
            data.moment[l] = link.inertial.mass * (data.link[l] * link.inertial.com).coords;
        }
        for k in (0..self.joints.len()).rev() {
            let joint = &self.joints[k];
            let child = k + 1;
            let (m, s) = (data.mass[child], data.moment[child]);
            if let Some(c) = joint.coordinate {
                let a = data.axis[k];
                let tau = match joint.kind {
                    JointKind::Prismatic => -m * gravity.dot(&a),
                    _ => -gravity.dot(&a.cross(&(s - m * data.origin[k]))),
                };
                out[c.actuated] += c.multiplier * tau;
            }
            let parent = joint.parent.index();
            data.mass[parent] += m;
            data.moment[parent] += s;
        }
        Ok(())
    }

    /// Adds Jᵀ·F to `out` for each force (the torques the actuated joints must supply
    /// for the links to exert those forces), at the last [`Model::forward`].
    pub fn add_force_torques(
        &self,
        data: &Data,
        forces: &[TipForce],
        out: &mut [f64],
    ) -> Result<(), UrdfError> {
        self.check_out(out)?;
        for f in forces {
            if let Some(index) = f.force.iter().position(|v| !v.is_finite()) {
                return Err(UrdfError::NotFiniteInput {
                    what: "force",
                    index,
                    value: f.force[index],
                });
            }
            let p = (data.link[f.link.index()] * f.point).coords;
            self.jacobian_columns(data, f.link, &p, |a, m, d| out[a] += m * d.dot(&f.force));
        }
        Ok(())
    }

    /// Gravity torques plus Jᵀ·F for the given forces.
    pub fn static_torques(
        &self,
        data: &mut Data,
        gravity: &Vector3<f64>,
        forces: &[TipForce],
        out: &mut [f64],
    ) -> Result<(), UrdfError> {
        self.gravity_torques(data, gravity, out)?;
        self.add_force_torques(data, forces, out)
    }

    fn check_out(&self, out: &[f64]) -> Result<(), UrdfError> {
        if out.len() == self.dof() {
            Ok(())
        } else {
            Err(UrdfError::WrongLength {
                what: "torques",
                expected: self.dof(),
                got: out.len(),
            })
        }
    }
}
