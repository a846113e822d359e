//! The crate's error type.

use crate::JointId;

/// Everything that can go wrong when building or evaluating the hand model.
///
/// Every variant names the parameter or joint it is about.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter that must be finite is NaN or infinite.
    #[error("parameter `{name}` must be finite, got {value}")]
    NotFinite {
        /// Dotted path of the parameter, e.g. `B.phalanx1.length`.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A length, radius, mass or other parameter that must be positive is not.
    #[error("parameter `{name}` must be positive, got {value}")]
    NonPositive {
        /// Dotted path of the parameter.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A parameter is out of its admissible range for another reason.
    #[error("parameter `{name}` = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Dotted path of the parameter.
        name: String,
        /// The value given.
        value: f64,
        /// Why it is rejected.
        reason: String,
    },
    /// A joint's lower limit is not below its upper limit.
    #[error("joint {joint}: lower limit {lower} rad is not below upper limit {upper} rad")]
    InvalidLimits {
        /// The joint.
        joint: JointId,
        /// Lower limit given (rad).
        lower: f64,
        /// Upper limit given (rad).
        upper: f64,
    },
    /// An angle vector has the wrong length.
    #[error("expected {expected} joint angles, got {got}")]
    WrongAngleCount {
        /// Length expected (20 joint angles or 16 actuated angles).
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// A joint angle is NaN or infinite.
    #[error("joint {joint}: angle is not finite ({value})")]
    AngleNotFinite {
        /// The joint.
        joint: JointId,
        /// The value given.
        value: f64,
    },
    /// A joint angle is outside the joint's limits.
    #[error("joint {joint}: angle {value} rad is outside its limits [{lower}, {upper}] rad")]
    OutOfLimits {
        /// The joint.
        joint: JointId,
        /// The value given (rad).
        value: f64,
        /// Lower limit (rad).
        lower: f64,
        /// Upper limit (rad).
        upper: f64,
    },
    /// A finger's distal angle does not equal `c·θ3`.
    #[error("joint {joint}: coupled angle {value} rad differs from c·θ3 = {expected} rad")]
    CouplingViolated {
        /// The coupled joint (a finger's θ4).
        joint: JointId,
        /// The value given (rad).
        value: f64,
        /// `c·θ3` (rad).
        expected: f64,
    },
    /// A non-finite value where a finite vector was expected (palm orientation, force, angle).
    #[error("{what} is not finite")]
    InputNotFinite {
        /// What the value is, e.g. `fingertip force of digit B`.
        what: String,
    },
    /// A joint asked for a transmission that has none (a coupled joint).
    #[error("joint {joint} is coupled and has no motor of its own")]
    NotActuated {
        /// The joint.
        joint: JointId,
    },
    /// A cable's length is not monotone over a joint's range, so no cam can linearize it.
    #[error(
        "cable across {joint} is not monotone over its range (dL/dθ = {derivative} at θ = {angle} rad)"
    )]
    TendonNotMonotone {
        /// The joint.
        joint: JointId,
        /// Angle where the derivative vanishes or changes sign (rad).
        angle: f64,
        /// dL/dθ there (m/rad).
        derivative: f64,
    },
    /// A motor angle or cable displacement outside the transmission's range.
    #[error("{what} = {value} is outside the transmission's range [{lower}, {upper}]")]
    OutOfRange {
        /// `motor angle` or `cable displacement`.
        what: &'static str,
        /// The value given.
        value: f64,
        /// Lower end of the range.
        lower: f64,
        /// Upper end of the range.
        upper: f64,
    },
    /// The URDF writer failed.
    #[error("URDF serialization failed: {0}")]
    Urdf(String),
}
