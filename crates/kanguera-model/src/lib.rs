//! A parameterized model of the **Kanguera** hand: a 16-DOF, tendon-driven,
//! anthropomorphic robot hand with rolling-contact joints and cams in place of
//! pulleys. SI units throughout (m, rad, kg, N, N·m).
//!
//! The main types:
//! * [`HandParams`] — every number of the hand with a documented default
//!   ([`params::defaults`]); [`HandParams::check`] validates it into a [`Hand`].
//! * [`Hand`] — forward kinematics ([`Hand::forward`], [`Hand::fingertips`]), point
//!   Jacobians ([`Hand::point_jacobian`]), statics ([`Hand::gravity_torques`],
//!   [`Hand::fingertip_torques`]), tendons ([`Hand::tendon`]) and URDF export
//!   ([`Hand::to_urdf`]).
//! * [`Digit`], [`Joint`], [`JointId`] — A is the **thumb**, B..E index to little;
//!   θ1 abduction, θ2..θ4 flexion. In the fingers θ4 = c·θ3 ([`HandParams::coupling`]),
//!   so 16 of the 20 angles are actuated.
//! * [`JointAngles`] — 20 angles checked against limits and coupling.
//! * [`RollingContact`], [`CableRoute`] — a rolling-contact joint and a cable across it.
//! * [`Tendon`], [`Cam`], [`Pulley`], [`Transmission`] — motor angle ↔ cable
//!   displacement ↔ joint angle.
//!
//! # In a few lines
//! ```
//! use kanguera_model::{Hand, PalmOrientation};
//!
//! let hand = Hand::kanguera();                       // 190 mm, every number in HandParams
//! let q = hand.expand(&[0.2; 16])?;                  // 16 actuated angles → 20 (θ4 = c·θ3)
//! let tips = hand.fingertips(&q);                    // palm frame, m
//! let tau = hand.gravity_torques(&q, &PalmOrientation::palm_down()); // N·m
//! let urdf = hand.urdf_string()?;                    // fixtures/kanguera.urdf is this
//! # assert!(tips[0].x > 0.0 && tau.iter().all(|t| t.is_finite()) && urdf.starts_with("<robot"));
//! # Ok::<(), kanguera_model::ModelError>(())
//! ```
//!
//! # Example
//! ```
//! use kanguera_model::{Cable, Cam, CamParams, Digit, Hand, Joint, JointId, PalmOrientation, Spool, Transmission};
//!
//! let hand = Hand::kanguera();
//! // Half-closed fingers, thumb straight.
//! let mut actuated = [0.0; 16];
//! for j in JointId::actuated().filter(|j| !j.digit.is_thumb() && j.joint != Joint::Theta1) {
//!     actuated[j.actuated_index().unwrap()] = hand.limits(j).lerp(0.5);
//! }
//! let q = hand.expand(&actuated)?;
//! let tips = hand.fingertips(&q);
//! let torques = hand.gravity_torques(&q, &PalmOrientation::palm_down());
//! assert!(tips[Digit::B.index()].z < 0.0); // flexed towards the palm
//! // Palm down, gravity pulls the fingers into flexion: the joints must hold back
//! // with an extending (negative) torque.
//! assert!(torques[JointId::new(Digit::B, Joint::Theta2).index()] < 0.0);
//!
//! // The cam that makes B.θ3 linear in its motor angle.
//! let joint = JointId::new(Digit::B, Joint::Theta3);
//! let tendon = hand.tendon(joint, Cable::Flexor)?;
//! let cam = Cam::design(&tendon, hand.limits(joint), &CamParams::default())?;
//! let drive = Transmission::new(tendon, hand.limits(joint), cam)?;
//! assert!(drive.linearity(1000).percent_of_range < 0.1);
//! # Ok::<(), kanguera_model::ModelError>(())
//! ```

mod cable;
mod error;
mod ids;
mod kinematics;
pub mod params;
mod statics;
mod transmission;
pub mod urdf;

pub use cable::{CableRoute, RollingContact};
pub use error::ModelError;
pub use ids::{Digit, Joint, JointId, NUM_ACTUATED, NUM_DIGITS, NUM_JOINTS};
pub use kinematics::{Hand, HandFrames, JointAngles, Link, NUM_LINKS};
pub use params::{
    ANGLE_TOLERANCE, DigitParams, HandParams, JointLimits, PalmParams, PhalanxParams,
    RollingParams, RoutingParams,
};
pub use statics::{FingertipForces, PalmOrientation};
pub use transmission::{
    Cable, Cam, CamParams, Drives, Linearity, Pulley, Spool, Tendon, TendonSegment, Transmission,
};
