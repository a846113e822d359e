//! Joint torques that hold a posture: gravity on the links and fingertip forces.

use crate::kinematics::Link;
use crate::{Digit, Hand, HandFrames, JointAngles, ModelError, NUM_JOINTS};
use nalgebra::{Point3, UnitQuaternion, Vector3};

/// How the palm is held: the rotation from the palm frame to the world frame, whose
/// z axis points up (gravity along −z).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PalmOrientation(UnitQuaternion<f64>);

impl Default for PalmOrientation {
    fn default() -> Self {
        PalmOrientation::palm_down()
    }
}

impl PalmOrientation {
    /// Palm facing the floor, fingers horizontal (the palm frame is the world frame).
    pub fn palm_down() -> PalmOrientation {
        PalmOrientation(UnitQuaternion::identity())
    }

    /// Palm facing up, fingers horizontal (rolled 180° about the fingers' axis).
    pub fn palm_up() -> PalmOrientation {
        PalmOrientation(UnitQuaternion::from_euler_angles(
            std::f64::consts::PI,
            0.0,
            0.0,
        ))
    }

    /// Fingers pointing up, palm facing −y of the world.
    pub fn fingers_up() -> PalmOrientation {
        PalmOrientation(UnitQuaternion::from_euler_angles(
            0.0,
            -std::f64::consts::FRAC_PI_2,
            0.0,
        ))
    }

    /// From URDF roll-pitch-yaw (rad) of the palm in the world.
    pub fn from_rpy(roll: f64, pitch: f64, yaw: f64) -> Result<PalmOrientation, ModelError> {
        if !(roll.is_finite() && pitch.is_finite() && yaw.is_finite()) {
            return Err(ModelError::InputNotFinite {
                what: format!("palm orientation (roll {roll}, pitch {pitch}, yaw {yaw})"),
            });
        }
        Ok(PalmOrientation(UnitQuaternion::from_euler_angles(
            roll, pitch, yaw,
        )))
    }

    /// From a rotation palm → world.
    pub fn from_rotation(rotation: UnitQuaternion<f64>) -> Result<PalmOrientation, ModelError> {
        if !rotation.coords.iter().all(|c| c.is_finite()) {
            return Err(ModelError::InputNotFinite {
                what: "palm orientation quaternion".to_owned(),
            });
        }
        Ok(PalmOrientation(rotation))
    }

    /// The rotation palm → world.
    pub fn rotation(&self) -> &UnitQuaternion<f64> {
        &self.0
    }

    /// The gravity vector of magnitude `g` expressed in the palm frame.
    pub fn gravity_in_palm(&self, g: f64) -> Vector3<f64> {
        self.0.inverse_transform_vector(&Vector3::new(0.0, 0.0, -g))
    }
}

/// Forces the five fingertips exert on the environment (N, palm frame), digits A..E.
pub type FingertipForces = [[f64; 3]; 5];

impl Hand {
    /// Gravitational potential energy of the links (J), zero at the palm frame's origin.
    /// `V = −Σ mᵢ·⟨g, pᵢ⟩` over the phalanges' centres of mass.
    pub fn potential_energy(&self, angles: &JointAngles, palm: &PalmOrientation) -> f64 {
        let g = palm.gravity_in_palm(self.params().gravity);
        Digit::ALL
            .iter()
            .map(|&d| self.digit_potential(d, &angles.digit(d), &g))
            .sum()
    }

    pub(crate) fn digit_potential(&self, digit: Digit, q: &[f64; 4], g: &Vector3<f64>) -> f64 {
        let chain = self.chain(digit);
        let frames = chain.frames(q);
        Link::PHALANGES
            .iter()
            .enumerate()
            .map(|(k, link)| {
                let p = frames[link.index()] * chain.com[k];
                -chain.mass[k] * g.dot(&p.coords)
            })
            .sum()
    }

    /// Joint torques (N·m, [`crate::JointId::index`] order) that hold the posture against
    /// gravity: `τ = ∂V/∂θ = −Σ mᵢ·Jᵢᵀ·g`, with Jᵢ the Jacobian of link i's centre of mass.
    /// A positive torque acts in the direction of increasing angle.
    pub fn gravity_torques(
        &self,
        angles: &JointAngles,
        palm: &PalmOrientation,
    ) -> [f64; NUM_JOINTS] {
        let g = palm.gravity_in_palm(self.params().gravity);
        self.accumulate(&self.forward(angles), Some(&g), None)
            .expect("no forces, nothing to reject")
    }

    /// Joint torques (N·m) that make the fingertips exert `forces` (N, palm frame) on
    /// the environment: `τ = Σ J_tipᵀ·F`.
    pub fn fingertip_torques(
        &self,
        angles: &JointAngles,
        forces: &FingertipForces,
    ) -> Result<[f64; NUM_JOINTS], ModelError> {
        self.accumulate(&self.forward(angles), None, Some(forces))
    }

    /// Gravity torques plus, if given, fingertip-force torques.
    pub fn static_torques(
        &self,
        angles: &JointAngles,
        palm: &PalmOrientation,
        forces: Option<&FingertipForces>,
    ) -> Result<[f64; NUM_JOINTS], ModelError> {
        self.static_torques_at(&self.forward(angles), palm, forces)
    }

    /// [`Hand::static_torques`] from the link frames of a posture already computed by
    /// [`Hand::forward`], so that a caller needing both pays for one forward pass.
    pub fn static_torques_at(
        &self,
        frames: &HandFrames,
        palm: &PalmOrientation,
        forces: Option<&FingertipForces>,
    ) -> Result<[f64; NUM_JOINTS], ModelError> {
        let g = palm.gravity_in_palm(self.params().gravity);
        self.accumulate(frames, Some(&g), forces)
    }

    /// Σ Jᵀ·F over the links' weights (if `gravity` is given) and the fingertip forces.
    fn accumulate(
        &self,
        frames: &HandFrames,
        gravity: Option<&Vector3<f64>>,
        forces: Option<&FingertipForces>,
    ) -> Result<[f64; NUM_JOINTS], ModelError> {
        let mut torques = [0.0; NUM_JOINTS];
        for digit in Digit::ALL {
            let chain = self.chain(digit);
            let f = frames.digit(digit);
            let mut out = [0.0; 4];
            if let Some(g) = gravity {
                for (k, link) in Link::PHALANGES.iter().enumerate() {
                    let p = f[link.index()] * chain.com[k];
                    chain.add_point_force(f, *link, &p, &(-chain.mass[k] * g), &mut out);
                }
            }
            if let Some(forces) = forces {
                let force = forces[digit.index()];
                if !force.iter().all(|v| v.is_finite()) {
                    return Err(ModelError::InputNotFinite {
                        what: format!("fingertip force of digit {digit}"),
                    });
                }
                let tip = Point3::from(f[Link::Tip.index()].translation.vector);
                chain.add_point_force(f, Link::Tip, &tip, &Vector3::from(force), &mut out);
            }
            torques[digit.index() * 4..digit.index() * 4 + 4].copy_from_slice(&out);
        }
        Ok(torques)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::JointId;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_angles(hand: &Hand, rng: &mut ChaCha8Rng) -> JointAngles {
        let actuated: Vec<f64> = JointId::actuated()
            .map(|j| hand.limits(j).lerp(rng.random::<f64>()))
            .collect();
        hand.expand(&actuated).unwrap()
    }

    /// Point 2 of the model issue: gravity torques are the gradient of the potential,
    /// each of the 20 angles perturbed on its own (coupling ignored for the derivative).
    #[test]
    fn gravity_torques_are_the_potential_gradient() {
        let hand = Hand::kanguera();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let palms = [
            PalmOrientation::palm_down(),
            PalmOrientation::fingers_up(),
            PalmOrientation::from_rpy(0.4, -0.9, 1.3).unwrap(),
        ];
        let h = 1e-5;
        let mut worst: f64 = 0.0;
        for _ in 0..1000 {
            let q = random_angles(&hand, &mut rng);
            for palm in &palms {
                let g = palm.gravity_in_palm(hand.params().gravity);
                let tau = hand.gravity_torques(&q, palm);
                for digit in Digit::ALL {
                    let base = q.digit(digit);
                    for j in 0..4 {
                        let (mut plus, mut minus) = (base, base);
                        plus[j] += h;
                        minus[j] -= h;
                        let numeric = (hand.digit_potential(digit, &plus, &g)
                            - hand.digit_potential(digit, &minus, &g))
                            / (2.0 * h);
                        worst = worst.max((numeric - tau[digit.index() * 4 + j]).abs());
                    }
                }
            }
        }
        println!("largest |τ − ∂V/∂θ| over 1000 configurations × 3 palms: {worst:.3e} N·m");
        assert!(worst < 1e-6, "largest |τ − ∂V/∂θ| = {worst:e} N·m");
    }

    #[test]
    fn potential_energy_matches_total_of_digit_terms() {
        let hand = Hand::kanguera();
        let q = hand.expand(&[0.1; 16]).unwrap();
        let palm = PalmOrientation::palm_up();
        let g = palm.gravity_in_palm(hand.params().gravity);
        let sum: f64 = Digit::ALL
            .iter()
            .map(|&d| hand.digit_potential(d, &q.digit(d), &g))
            .sum();
        assert_eq!(hand.potential_energy(&q, &palm), sum);
        // Palm up: gravity along the palm's +z, so raising nothing costs energy of the
        // opposite sign to palm down.
        let down = hand.potential_energy(&q, &PalmOrientation::palm_down());
        assert!((down + hand.potential_energy(&q, &palm)).abs() < 1e-12);
    }
}
