//! Every number of the hand, with its documented default, and the checks that turn
//! a [`HandParams`] into a validated [`Hand`].

use crate::{Digit, Hand, Joint, JointId, ModelError};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Named defaults and the anthropometric data they come from.
///
/// Lengths are ratios of the hand length (wrist crease to tip of the middle finger)
/// unless stated otherwise, so [`HandParams::human`] scales the whole hand.
pub mod defaults {
    /// Default hand length, m: an adult human hand (the Kanguera is human-sized).
    pub const HAND_LENGTH: f64 = 0.190;

    /// Segment lengths as ratios of hand length, per digit A..E, as
    /// `[metacarpal, proximal, middle, distal]`, from Buchholz, Armstrong and
    /// Goldstein (1992), *Anthropometric data for describing the kinematics of the
    /// human hand*, Ergonomics 35(3). The thumb has no middle phalanx (0).
    pub const BUCHHOLZ_SEGMENT_RATIOS: [[f64; 4]; 5] = [
        [0.251, 0.196, 0.0, 0.158],
        [0.374, 0.265, 0.143, 0.097],
        [0.373, 0.277, 0.170, 0.108],
        [0.336, 0.259, 0.165, 0.107],
        [0.295, 0.206, 0.117, 0.093],
    ];

    /// Radii of the three moving links of the thumb (metacarpal, proximal, distal), ratio of hand length.
    pub const THUMB_LINK_RADIUS_RATIOS: [f64; 3] = [0.060, 0.050, 0.045];
    /// Radii of the three phalanges of a finger (proximal, middle, distal), ratio of hand length.
    pub const FINGER_LINK_RADIUS_RATIOS: [f64; 3] = [0.045, 0.040, 0.035];

    /// Radius of both rolling profiles of a flexion joint, as a fraction of the radius
    /// of the link distal to the joint (equal radii by default: r1 = r2).
    pub const ROLLING_RADIUS_FRACTION: f64 = 0.6;

    /// Offset of the flexor and extensor routing holes from the link's centre line,
    /// as a fraction of the rolling radius.
    pub const ROUTING_OFFSET_FRACTION: f64 = 0.8;

    /// Radius of the drum that drives an abduction joint, ratio of hand length.
    pub const ABDUCTION_DRUM_RATIO: f64 = 0.03;

    /// Density of the castor-oil (ricinus) polyurethane the hand is made of, kg/m³.
    pub const POLYURETHANE_DENSITY: f64 = 1100.0;

    /// Centre of mass of a link, as a fraction of its length from its proximal contact point.
    pub const COM_FRACTION: f64 = 0.5;

    /// Coupling of a finger's distal joint to its middle joint: θ4 = c·θ3.
    pub const COUPLING: f64 = 2.0 / 3.0;

    /// Standard gravity, m/s².
    pub const GRAVITY: f64 = 9.806_65;

    /// Palm box size (x distal, y radial, z dorsal), ratio of hand length.
    pub const PALM_SIZE_RATIOS: [f64; 3] = [0.37, 0.45, 0.12];

    /// Base (thumb CMC, finger MCP) positions in the palm frame, ratio of hand length.
    /// Finger x positions are the Buchholz metacarpal ratios; y spacing ≈ 19 mm at 190 mm.
    pub const BASE_POSITION_RATIOS: [[f64; 3]; 5] = [
        [0.100, 0.150, -0.040],
        [0.374, 0.150, 0.0],
        [0.373, 0.050, 0.0],
        [0.336, -0.050, 0.0],
        [0.295, -0.140, 0.0],
    ];

    /// Base orientations as URDF roll-pitch-yaw (rad): R = Rz(yaw)·Ry(pitch)·Rx(roll).
    /// The thumb points radially (yaw 45°), dips palmar (pitch 20°) and is rolled −60°
    /// about its own axis so that it flexes across the palm (opposition); the fingers splay.
    pub const BASE_RPY: [[f64; 3]; 5] = [
        [-60.0 * super::DEG, 20.0 * super::DEG, 45.0 * super::DEG],
        [0.0, 0.0, 5.0 * super::DEG],
        [0.0, 0.0, 0.0],
        [0.0, 0.0, -5.0 * super::DEG],
        [0.0, 0.0, -10.0 * super::DEG],
    ];

    /// Joint limits (degrees) of the thumb, θ1..θ4, as `[lower, upper]`.
    pub const THUMB_LIMITS_DEG: [[f64; 2]; 4] =
        [[-30.0, 30.0], [-10.0, 70.0], [-10.0, 60.0], [-15.0, 80.0]];
    /// Joint limits (degrees) of a finger, θ1..θ3, as `[lower, upper]`; θ4's are
    /// `c` times θ3's.
    pub const FINGER_LIMITS_DEG: [[f64; 2]; 3] = [[-15.0, 15.0], [-10.0, 90.0], [0.0, 100.0]];
}

const DEG: f64 = PI / 180.0;

/// Tolerance (rad) of limit and coupling checks on joint angles.
pub const ANGLE_TOLERANCE: f64 = 1e-12;

/// A joint's range of motion, rad.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lowest angle, rad.
    pub lower: f64,
    /// Highest angle, rad.
    pub upper: f64,
}

impl JointLimits {
    /// `[lower, upper]`.
    pub const fn new(lower: f64, upper: f64) -> JointLimits {
        JointLimits { lower, upper }
    }

    /// `upper − lower`.
    pub fn range(&self) -> f64 {
        self.upper - self.lower
    }

    /// `true` if `value` is inside the limits (within [`ANGLE_TOLERANCE`]).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lower - ANGLE_TOLERANCE && value <= self.upper + ANGLE_TOLERANCE
    }

    fn limits_end(&self, which: &str) -> f64 {
        if which == "lower" {
            self.lower
        } else {
            self.upper
        }
    }

    /// The angle at fraction `t` ∈ [0, 1] of the range.
    pub fn lerp(&self, t: f64) -> f64 {
        self.lower + t * (self.upper - self.lower)
    }
}

/// A rigid link (phalanx, or the thumb's metacarpal) modelled as a solid cylinder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhalanxParams {
    /// Distance between the link's proximal and distal contact points in the straight pose, m.
    pub length: f64,
    /// Radius of the link's cylinder (inertia, visual), m.
    pub radius: f64,
    /// Mass, kg (0 allowed).
    pub mass: f64,
    /// Centre of mass as a fraction of `length` from the proximal contact point.
    pub com_fraction: f64,
}

/// The two circular profiles of a rolling-contact joint.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RollingParams {
    /// Radius of the proximal link's profile, m.
    pub r1: f64,
    /// Radius of the distal link's profile, m.
    pub r2: f64,
}

/// Where the flexor and extensor cables cross a flexion joint: holes on each link at
/// the profile centre, this far from the link's centre line (flexor palmar, extensor dorsal).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RoutingParams {
    /// Offset of the flexor holes from the centre line, m.
    pub flexor_offset: f64,
    /// Offset of the extensor holes from the centre line, m.
    pub extensor_offset: f64,
}

/// Everything about one digit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DigitParams {
    /// Position of the base joint (centre of the abduction axis and of the base
    /// flexion joint's proximal profile) in the palm frame, m.
    pub base_position: [f64; 3],
    /// Orientation of the base frame in the palm frame, URDF roll-pitch-yaw, rad.
    pub base_rpy: [f64; 3],
    /// The three moving links, proximal to distal.
    pub phalanges: [PhalanxParams; 3],
    /// Rolling profiles of the flexion joints θ2, θ3, θ4.
    pub rolling: [RollingParams; 3],
    /// Cable routing across the flexion joints θ2, θ3, θ4.
    pub routing: [RoutingParams; 3],
    /// Limits of θ1..θ4.
    pub limits: [JointLimits; 4],
    /// Radius of the drum on the abduction axis that its cables wrap, m.
    pub abduction_drum_radius: f64,
}

/// The palm: a fixed box, carried for the URDF's inertial and visual.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PalmParams {
    /// Box size along x (distal), y (radial), z (dorsal), m.
    pub size: [f64; 3],
    /// Centre of the box in the palm frame, m.
    pub center: [f64; 3],
    /// Mass, kg.
    pub mass: f64,
}

/// All parameters of the hand, in SI units (m, rad, kg, m/s²).
///
/// The default is a 190 mm human-sized hand ([`HandParams::human`]). Change any
/// field, then call [`check`](HandParams::check) to get a validated [`Hand`].
///
/// # Frames
/// The **palm frame** has its origin at the centre of the wrist, x pointing
/// distally (towards the middle finger), y radially (towards the thumb) and
/// z dorsally (out of the back of the hand). This is a right hand. Flexion is
/// positive and curls a digit towards −z (palmar) of its base frame.
///
/// # Example
/// ```
/// use kanguera_model::{Digit, HandParams};
/// let mut params = HandParams::human(0.20).with_coupling(0.8);
/// params.digit_mut(Digit::B).phalanges[0].length = 0.055;
/// let hand = params.check().unwrap();
/// assert_eq!(hand.params().coupling, 0.8);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandParams {
    /// Hand length the anthropometric defaults were scaled to, m (informational).
    pub hand_length: f64,
    /// Finger coupling c in θ4 = c·θ3.
    pub coupling: f64,
    /// Magnitude of gravity, m/s².
    pub gravity: f64,
    /// The palm.
    pub palm: PalmParams,
    /// Digits A..E.
    pub digits: [DigitParams; 5],
}

impl Default for HandParams {
    fn default() -> Self {
        HandParams::human(defaults::HAND_LENGTH)
    }
}

fn cylinder_mass(radius: f64, length: f64) -> f64 {
    defaults::POLYURETHANE_DENSITY * PI * radius * radius * length
}

impl HandParams {
    /// A human-proportioned hand of the given length (m), every default scaled to it.
    /// Masses follow the links' cylinder volumes.
    pub fn human(hand_length: f64) -> HandParams {
        use defaults::*;
        let hl = hand_length;
        let digits = Digit::ALL.map(|digit| {
            let i = digit.index();
            let ratios = BUCHHOLZ_SEGMENT_RATIOS[i];
            let (lengths, radii) = if digit.is_thumb() {
                ([ratios[0], ratios[1], ratios[3]], THUMB_LINK_RADIUS_RATIOS)
            } else {
                ([ratios[1], ratios[2], ratios[3]], FINGER_LINK_RADIUS_RATIOS)
            };
            let phalanges = std::array::from_fn(|k| {
                let (length, radius) = (lengths[k] * hl, radii[k] * hl);
                PhalanxParams {
                    length,
                    radius,
                    mass: cylinder_mass(radius, length),
                    com_fraction: COM_FRACTION,
                }
            });
            let rolling = std::array::from_fn(|k| {
                let r = ROLLING_RADIUS_FRACTION * radii[k] * hl;
                RollingParams { r1: r, r2: r }
            });
            let routing = std::array::from_fn(|k: usize| {
                let d = ROUTING_OFFSET_FRACTION * ROLLING_RADIUS_FRACTION * radii[k] * hl;
                RoutingParams {
                    flexor_offset: d,
                    extensor_offset: d,
                }
            });
            let limits = if digit.is_thumb() {
                THUMB_LIMITS_DEG.map(|[lo, hi]| JointLimits::new(lo * DEG, hi * DEG))
            } else {
                let [a, b, c] =
                    FINGER_LIMITS_DEG.map(|[lo, hi]| JointLimits::new(lo * DEG, hi * DEG));
                [
                    a,
                    b,
                    c,
                    JointLimits::new(COUPLING * c.lower, COUPLING * c.upper),
                ]
            };
            DigitParams {
                base_position: BASE_POSITION_RATIOS[i].map(|r| r * hl),
                base_rpy: BASE_RPY[i],
                phalanges,
                rolling,
                routing,
                limits,
                abduction_drum_radius: ABDUCTION_DRUM_RATIO * hl,
            }
        });
        let size = PALM_SIZE_RATIOS.map(|r| r * hl);
        HandParams {
            hand_length: hl,
            coupling: COUPLING,
            gravity: GRAVITY,
            palm: PalmParams {
                size,
                center: [size[0] / 2.0, 0.0, 0.0],
                mass: POLYURETHANE_DENSITY * size[0] * size[1] * size[2],
            },
            digits,
        }
    }

    /// Sets the finger coupling c and makes each finger's θ4 limits `c` times its θ3
    /// limits, which the coupling requires.
    pub fn with_coupling(mut self, coupling: f64) -> HandParams {
        self.coupling = coupling;
        for digit in Digit::ALL.into_iter().filter(|d| !d.is_thumb()) {
            let p = self.digit_mut(digit);
            let theta3 = p.limits[2];
            p.limits[3] = JointLimits::new(coupling * theta3.lower, coupling * theta3.upper);
        }
        self
    }

    /// The parameters of one digit.
    pub fn digit(&self, digit: Digit) -> &DigitParams {
        &self.digits[digit.index()]
    }

    /// The parameters of one digit, to change them.
    pub fn digit_mut(&mut self, digit: Digit) -> &mut DigitParams {
        &mut self.digits[digit.index()]
    }

    /// The limits of one joint.
    pub fn limits(&self, joint: JointId) -> JointLimits {
        self.digit(joint.digit).limits[joint.joint.index()]
    }

    /// Validates every parameter and returns the hand, or the first invalid
    /// parameter by name.
    pub fn check(self) -> Result<Hand, ModelError> {
        positive("hand_length", self.hand_length)?;
        positive("coupling", self.coupling)?;
        non_negative("gravity", self.gravity)?;
        for (axis, v) in ["x", "y", "z"].iter().zip(self.palm.size) {
            positive(&format!("palm.size.{axis}"), v)?;
        }
        for (axis, v) in ["x", "y", "z"].iter().zip(self.palm.center) {
            finite(&format!("palm.center.{axis}"), v)?;
        }
        non_negative("palm.mass", self.palm.mass)?;
        for digit in Digit::ALL {
            self.check_digit(digit)?;
        }
        Ok(Hand::from_checked(self))
    }

    fn check_digit(&self, digit: Digit) -> Result<(), ModelError> {
        let p = self.digit(digit);
        for (axis, v) in ["x", "y", "z"].iter().zip(p.base_position) {
            finite(&format!("{digit}.base_position.{axis}"), v)?;
        }
        for (axis, v) in ["roll", "pitch", "yaw"].iter().zip(p.base_rpy) {
            finite(&format!("{digit}.base_rpy.{axis}"), v)?;
        }
        positive(
            &format!("{digit}.abduction_drum_radius"),
            p.abduction_drum_radius,
        )?;
        for (k, link) in p.phalanges.iter().enumerate() {
            let name = format!("{digit}.phalanx{}", k + 1);
            positive(&format!("{name}.length"), link.length)?;
            positive(&format!("{name}.radius"), link.radius)?;
            non_negative(&format!("{name}.mass"), link.mass)?;
            finite(&format!("{name}.com_fraction"), link.com_fraction)?;
            if !(0.0..=1.0).contains(&link.com_fraction) {
                return Err(invalid(
                    format!("{name}.com_fraction"),
                    link.com_fraction,
                    "must be within [0, 1]",
                ));
            }
        }
        for (k, (rolling, routing)) in p.rolling.iter().zip(&p.routing).enumerate() {
            let joint = Joint::ALL[k + 1].name();
            positive(&format!("{digit}.{joint}.r1"), rolling.r1)?;
            positive(&format!("{digit}.{joint}.r2"), rolling.r2)?;
            positive(
                &format!("{digit}.{joint}.flexor_offset"),
                routing.flexor_offset,
            )?;
            positive(
                &format!("{digit}.{joint}.extensor_offset"),
                routing.extensor_offset,
            )?;
        }
        // The straight part of every link between its two profile centres must be positive.
        for k in 0..3 {
            let proximal_r2 = p.rolling[k].r2;
            let distal_r1 = if k < 2 { p.rolling[k + 1].r1 } else { 0.0 };
            let length = p.phalanges[k].length;
            if length <= proximal_r2 + distal_r1 {
                return Err(invalid(
                    format!("{digit}.phalanx{}.length", k + 1),
                    length,
                    &format!(
                        "must exceed the rolling radii at its ends ({} m)",
                        proximal_r2 + distal_r1
                    ),
                ));
            }
        }
        for joint in Joint::ALL {
            let id = JointId::new(digit, joint);
            let JointLimits { lower, upper } = p.limits[joint.index()];
            finite(&format!("{id}.lower"), lower)?;
            finite(&format!("{id}.upper"), upper)?;
            if lower >= upper {
                return Err(ModelError::InvalidLimits {
                    joint: id,
                    lower,
                    upper,
                });
            }
        }
        if !digit.is_thumb() {
            let theta3 = p.limits[2];
            let theta4 = p.limits[3];
            let id = JointId::new(digit, Joint::Theta4);
            for (end, which) in [(theta3.lower, "lower"), (theta3.upper, "upper")] {
                let coupled = self.coupling * end;
                if !theta4.contains(coupled) {
                    return Err(invalid(
                        format!("{id}.{which}"),
                        theta4.limits_end(which),
                        &format!(
                            "the coupled angle c·θ3 reaches {coupled} rad, outside θ4's limits"
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

fn invalid(name: String, value: f64, reason: &str) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value,
        reason: reason.to_owned(),
    }
}

fn finite(name: &str, value: f64) -> Result<(), ModelError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ModelError::NotFinite {
            name: name.to_owned(),
            value,
        })
    }
}

fn positive(name: &str, value: f64) -> Result<(), ModelError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ModelError::NonPositive {
            name: name.to_owned(),
            value,
        })
    }
}

fn non_negative(name: &str, value: f64) -> Result<(), ModelError> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name.to_owned(), value, "must not be negative"))
    }
}
