//! The kinematic chains of the digits, forward kinematics and point Jacobians.

use crate::params::JointLimits;
use crate::{Digit, HandParams, Joint, JointId, ModelError, NUM_ACTUATED, NUM_JOINTS};
use nalgebra::{Isometry3, Point3, SMatrix, Translation3, Unit, UnitQuaternion, Vector3};

/// Number of link frames per digit (see [`Link`]).
pub const NUM_LINKS: usize = 8;
/// Number of elementary revolute joints per digit: the abduction joint and two per
/// rolling-contact flexion joint.
pub(crate) const NUM_REVOLUTES: usize = 7;

/// The link frames of a digit, proximal to distal.
///
/// A rolling-contact joint is two revolutes at the two profile centres; the `Roll*`
/// links are the massless segments between them (they carry the line joining the
/// centres). A phalanx frame has its origin at the centre of its proximal profile and
/// its x axis along the link.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Link {
    /// After the abduction revolute θ1 (the 2-DOF base joint's middle piece).
    Abduction,
    /// Between the two revolutes of flexion joint θ2.
    Roll2,
    /// First moving link (finger proximal phalanx, thumb metacarpal).
    Phalanx1,
    /// Between the two revolutes of flexion joint θ3.
    Roll3,
    /// Second moving link (finger middle phalanx, thumb proximal phalanx).
    Phalanx2,
    /// Between the two revolutes of flexion joint θ4.
    Roll4,
    /// Distal phalanx.
    Phalanx3,
    /// Frame at the fingertip, fixed to the distal phalanx.
    Tip,
}

impl Link {
    /// All links in chain order.
    pub const ALL: [Link; NUM_LINKS] = [
        Link::Abduction,
        Link::Roll2,
        Link::Phalanx1,
        Link::Roll3,
        Link::Phalanx2,
        Link::Roll4,
        Link::Phalanx3,
        Link::Tip,
    ];

    /// Position in the chain (0..8).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Name used for URDF links, without the digit prefix.
    pub const fn name(self) -> &'static str {
        match self {
            Link::Abduction => "abduction",
            Link::Roll2 => "roll2",
            Link::Phalanx1 => "phalanx1",
            Link::Roll3 => "roll3",
            Link::Phalanx2 => "phalanx2",
            Link::Roll4 => "roll4",
            Link::Phalanx3 => "phalanx3",
            Link::Tip => "tip",
        }
    }

    /// The phalanx links, which carry mass.
    pub const PHALANGES: [Link; 3] = [Link::Phalanx1, Link::Phalanx2, Link::Phalanx3];
}

/// A validated vector of the 20 joint angles θ1..θ4 of digits A..E (rad), within
/// limits and obeying the finger coupling. Made by [`Hand::check_angles`] or
/// [`Hand::expand`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointAngles([f64; NUM_JOINTS]);

impl JointAngles {
    /// The angles, in [`JointId::index`] order.
    pub fn as_array(&self) -> &[f64; NUM_JOINTS] {
        &self.0
    }

    /// The angle of one joint.
    pub fn get(&self, joint: JointId) -> f64 {
        self.0[joint.index()]
    }

    /// θ1..θ4 of one digit.
    pub fn digit(&self, digit: Digit) -> [f64; 4] {
        let i = digit.index() * 4;
        [self.0[i], self.0[i + 1], self.0[i + 2], self.0[i + 3]]
    }
}

/// One elementary revolute joint of a digit's chain.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Revolute {
    /// Pose of the joint frame in its parent link frame (at zero angle).
    pub(crate) origin: Isometry3<f64>,
    /// Rotation axis in the joint frame.
    pub(crate) axis: Unit<Vector3<f64>>,
    /// Which of θ1..θ4 drives it.
    pub(crate) source: Joint,
    /// Its angle is `weight · θ_source`.
    pub(crate) weight: f64,
}

/// The fixed geometry of one digit derived from its parameters.
#[derive(Clone, Debug)]
pub(crate) struct DigitChain {
    pub(crate) revolutes: [Revolute; NUM_REVOLUTES],
    /// Pose of the tip frame in the distal phalanx frame.
    pub(crate) tip: Isometry3<f64>,
    /// Centre of mass of each phalanx in its own frame.
    pub(crate) com: [Point3<f64>; 3],
    /// x of the proximal contact point of each phalanx in its own frame (−r2 of its proximal joint).
    pub(crate) proximal_contact_x: [f64; 3],
    /// Mass of each phalanx.
    pub(crate) mass: [f64; 3],
}

impl DigitChain {
    fn new(params: &HandParams, digit: Digit) -> DigitChain {
        let p = params.digit(digit);
        let [bx, by, bz] = p.base_position;
        let [roll, pitch, yaw] = p.base_rpy;
        let base = Isometry3::from_parts(
            Translation3::new(bx, by, bz),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        );
        let x_offset = |x: f64| Isometry3::translation(x, 0.0, 0.0);
        let mut revolutes = [Revolute {
            origin: base,
            axis: Vector3::z_axis(),
            source: Joint::Theta1,
            weight: 1.0,
        }; NUM_REVOLUTES];
        let mut proximal_contact_x = [0.0; 3];
        for k in 0..3 {
            let rolling = p.rolling[k];
            let sum = rolling.r1 + rolling.r2;
            // Offset from the previous link frame to this joint's proximal profile centre.
            let before = if k == 0 {
                0.0
            } else {
                // The previous phalanx frame sits at its proximal profile centre.
                p.phalanges[k - 1].length - p.rolling[k - 1].r2 - rolling.r1
            };
            let source = Joint::ALL[k + 1];
            revolutes[1 + 2 * k] = Revolute {
                origin: x_offset(before),
                axis: Vector3::y_axis(),
                source,
                weight: rolling.r2 / sum,
            };
            revolutes[2 + 2 * k] = Revolute {
                origin: x_offset(sum),
                axis: Vector3::y_axis(),
                source,
                weight: rolling.r1 / sum,
            };
            proximal_contact_x[k] = -rolling.r2;
        }
        let com = std::array::from_fn(|k| {
            let link = p.phalanges[k];
            Point3::new(
                proximal_contact_x[k] + link.com_fraction * link.length,
                0.0,
                0.0,
            )
        });
        DigitChain {
            revolutes,
            tip: x_offset(proximal_contact_x[2] + p.phalanges[2].length),
            com,
            proximal_contact_x,
            mass: p.phalanges.map(|l| l.mass),
        }
    }

    /// All link frames in the palm frame for the digit's four angles (no checks).
    pub(crate) fn frames(&self, q: &[f64; 4]) -> [Isometry3<f64>; NUM_LINKS] {
        let mut frames = [Isometry3::identity(); NUM_LINKS];
        let mut frame = Isometry3::identity();
        for (e, rev) in self.revolutes.iter().enumerate() {
            let angle = rev.weight * q[rev.source.index()];
            frame = frame * rev.origin * UnitQuaternion::from_axis_angle(&rev.axis, angle);
            frames[e] = frame;
        }
        frames[NUM_LINKS - 1] = frame * self.tip;
        frames
    }

    /// Adds to `out[j]` (j = θ1..θ4) the generalized force `Jᵀ·force` of a force
    /// `force` (palm frame) applied at `point` (palm frame) of link `link`.
    pub(crate) fn add_point_force(
        &self,
        frames: &[Isometry3<f64>; NUM_LINKS],
        link: Link,
        point: &Point3<f64>,
        force: &Vector3<f64>,
        out: &mut [f64; 4],
    ) {
        let moving = link.index().min(NUM_REVOLUTES - 1);
        for (e, rev) in self.revolutes.iter().enumerate().take(moving + 1) {
            let axis = frames[e].rotation * rev.axis.into_inner();
            let lever = point - Point3::from(frames[e].translation.vector);
            out[rev.source.index()] += rev.weight * axis.dot(&lever.cross(force));
        }
    }

    /// Adds the 3×4 positional Jacobian of a point of `link` to `out` (columns θ1..θ4).
    pub(crate) fn add_point_jacobian(
        &self,
        frames: &[Isometry3<f64>; NUM_LINKS],
        link: Link,
        point: &Point3<f64>,
        mut column: impl FnMut(usize, Vector3<f64>),
    ) {
        let moving = link.index().min(NUM_REVOLUTES - 1);
        for (e, rev) in self.revolutes.iter().enumerate().take(moving + 1) {
            let axis = frames[e].rotation * rev.axis.into_inner();
            let lever = point - Point3::from(frames[e].translation.vector);
            column(rev.source.index(), rev.weight * axis.cross(&lever));
        }
    }
}

/// The validated Kanguera hand: parameters plus the derived kinematic chains.
///
/// # Example
/// ```
/// use kanguera_model::{Digit, Hand};
/// let hand = Hand::kanguera();
/// let open = hand.expand(&[0.0; 16]).unwrap();
/// let tips = hand.fingertips(&open);
/// // With every joint straight the middle finger points along the palm's x axis.
/// assert!(tips[Digit::C.index()].x > 0.15);
/// ```
#[derive(Clone, Debug)]
pub struct Hand {
    params: HandParams,
    chains: [DigitChain; 5],
}

/// All link frames of the hand in the palm frame.
#[derive(Clone, Debug)]
pub struct HandFrames {
    frames: [[Isometry3<f64>; NUM_LINKS]; 5],
}

impl HandFrames {
    /// The frame of one link of one digit, in the palm frame.
    pub fn get(&self, digit: Digit, link: Link) -> &Isometry3<f64> {
        &self.frames[digit.index()][link.index()]
    }

    /// All frames of one digit, in [`Link::ALL`] order.
    pub fn digit(&self, digit: Digit) -> &[Isometry3<f64>; NUM_LINKS] {
        &self.frames[digit.index()]
    }

    /// The five fingertip positions.
    pub fn fingertips(&self) -> [Point3<f64>; 5] {
        self.frames
            .map(|f| Point3::from(f[Link::Tip.index()].translation.vector))
    }
}

impl Hand {
    pub(crate) fn from_checked(params: HandParams) -> Hand {
        let chains = Digit::ALL.map(|d| DigitChain::new(&params, d));
        Hand { params, chains }
    }

    /// The default Kanguera hand ([`HandParams::default`], 190 mm).
    pub fn kanguera() -> Hand {
        HandParams::default()
            .check()
            .expect("the default parameters are valid (tested)")
    }

    /// The parameters the hand was built from.
    pub fn params(&self) -> &HandParams {
        &self.params
    }

    /// The limits of one joint.
    pub fn limits(&self, joint: JointId) -> JointLimits {
        self.params.limits(joint)
    }

    /// The finger coupling c (θ4 = c·θ3).
    pub fn coupling(&self) -> f64 {
        self.params.coupling
    }

    pub(crate) fn chain(&self, digit: Digit) -> &DigitChain {
        &self.chains[digit.index()]
    }

    /// Checks 20 joint angles (rad, [`JointId::index`] order): count, finiteness,
    /// limits and the finger coupling θ4 = c·θ3 (within [`crate::ANGLE_TOLERANCE`]).
    pub fn check_angles(&self, angles: &[f64]) -> Result<JointAngles, ModelError> {
        let values: [f64; NUM_JOINTS] =
            angles.try_into().map_err(|_| ModelError::WrongAngleCount {
                expected: NUM_JOINTS,
                got: angles.len(),
            })?;
        for joint in JointId::all() {
            let value = values[joint.index()];
            self.check_one(joint, value)?;
            if joint.is_coupled() {
                let expected = self.coupling() * values[joint.index() - 1];
                if (value - expected).abs() > crate::ANGLE_TOLERANCE {
                    return Err(ModelError::CouplingViolated {
                        joint,
                        value,
                        expected,
                    });
                }
            }
        }
        Ok(JointAngles(values))
    }

    fn check_one(&self, joint: JointId, value: f64) -> Result<(), ModelError> {
        if !value.is_finite() {
            return Err(ModelError::AngleNotFinite { joint, value });
        }
        let limits = self.limits(joint);
        if !limits.contains(value) {
            return Err(ModelError::OutOfLimits {
                joint,
                value,
                lower: limits.lower,
                upper: limits.upper,
            });
        }
        Ok(())
    }

    /// Expands the 16 actuated angles ([`JointId::actuated`] order) into all 20,
    /// setting each finger's θ4 = c·θ3, and checks them.
    pub fn expand(&self, actuated: &[f64]) -> Result<JointAngles, ModelError> {
        if actuated.len() != NUM_ACTUATED {
            return Err(ModelError::WrongAngleCount {
                expected: NUM_ACTUATED,
                got: actuated.len(),
            });
        }
        let mut values = [0.0; NUM_JOINTS];
        for (joint, &value) in JointId::actuated().zip(actuated) {
            self.check_one(joint, value)?;
            values[joint.index()] = value;
        }
        for joint in JointId::all().filter(|j| j.is_coupled()) {
            values[joint.index()] = self.coupling() * values[joint.index() - 1];
        }
        self.check_angles(&values)
    }

    /// The 16 actuated angles of a full angle vector.
    pub fn actuated(&self, angles: &JointAngles) -> [f64; NUM_ACTUATED] {
        let mut out = [0.0; NUM_ACTUATED];
        for (k, joint) in JointId::actuated().enumerate() {
            out[k] = angles.get(joint);
        }
        out
    }

    /// Maps joint torques (20, [`JointId::index`] order) to generalized forces of the
    /// 16 actuated angles: `Gᵀ·τ`, where a finger's θ3 also carries `c·τ4`.
    pub fn actuated_torques(&self, torques: &[f64; NUM_JOINTS]) -> [f64; NUM_ACTUATED] {
        let mut out = [0.0; NUM_ACTUATED];
        for (k, joint) in JointId::actuated().enumerate() {
            out[k] = torques[joint.index()];
            if !joint.digit.is_thumb() && joint.joint == Joint::Theta3 {
                out[k] += self.coupling() * torques[joint.index() + 1];
            }
        }
        out
    }

    /// All link frames, in the palm frame.
    pub fn forward(&self, angles: &JointAngles) -> HandFrames {
        HandFrames {
            frames: Digit::ALL.map(|d| self.chain(d).frames(&angles.digit(d))),
        }
    }

    /// The five fingertip positions in the palm frame (m), digits A..E.
    pub fn fingertips(&self, angles: &JointAngles) -> [Point3<f64>; 5] {
        self.forward(angles).fingertips()
    }

    /// The 3×20 positional Jacobian ∂p/∂θ of a point fixed to `link` of `digit`,
    /// given in that link's frame. Columns follow [`JointId::index`]; only the four
    /// columns of `digit` are non-zero. Each rolling-contact joint contributes its
    /// two revolutes, weighted r2/(r1+r2) and r1/(r1+r2).
    pub fn point_jacobian(
        &self,
        angles: &JointAngles,
        digit: Digit,
        link: Link,
        point: &Point3<f64>,
    ) -> SMatrix<f64, 3, NUM_JOINTS> {
        let chain = self.chain(digit);
        let frames = chain.frames(&angles.digit(digit));
        let world = frames[link.index()] * point;
        let mut jacobian = SMatrix::<f64, 3, NUM_JOINTS>::zeros();
        chain.add_point_jacobian(&frames, link, &world, |j, col| {
            let mut c = jacobian.column_mut(digit.index() * 4 + j);
            c += col;
        });
        jacobian
    }

    /// The 20×16 coupling matrix G with θ = G·θ_actuated.
    pub fn coupling_matrix(&self) -> SMatrix<f64, NUM_JOINTS, NUM_ACTUATED> {
        let mut g = SMatrix::<f64, NUM_JOINTS, NUM_ACTUATED>::zeros();
        for (k, joint) in JointId::actuated().enumerate() {
            g[(joint.index(), k)] = 1.0;
            if !joint.digit.is_thumb() && joint.joint == Joint::Theta3 {
                g[(joint.index() + 1, k)] = self.coupling();
            }
        }
        g
    }
}
