//! Any robot from its URDF, for STRAGEN: the kinematic tree, link poses, point
//! Jacobians and static torques (spec section 12) — kinematics and statics only; the
//! data sets made from them are `urdf-data`'s. Nothing here knows of maps or layouts.
//!
//! The main types: [`Model`] (the immutable description, read by
//! [`Model::from_urdf_file`]: `fixed`, `revolute`, `continuous` and `prismatic` joints,
//! `<mimic>` chains resolved, inertials with their own frames), [`Data`] (the
//! workspace an evaluation writes into: [`Model::forward`], [`Model::link_pose`],
//! [`Model::point_jacobian`], [`Model::gravity_torques`], [`Model::add_force_torques`]).
//! The conventions
//! (frames, units, signs) are in the [`model`] module's documentation; they match
//! Pinocchio's, which the tests use as the oracle.
//!
//! # Example
//! ```
//! use nalgebra::Vector3;
//! use urdf_model::{Model, STANDARD_GRAVITY};
//! let model = Model::from_urdf_str(r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="rod">
//!     <inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
//!       <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
//!   </link>
//!   <joint name="hinge" type="continuous">
//!     <parent link="base"/><child link="rod"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#)?;
//! let mut data = model.data();
//! model.forward(&mut data, &[std::f64::consts::FRAC_PI_2])?;
//! // Turned a quarter about y, the rod's centre of mass is 0.5 m out along −x.
//! let com = model.center_of_mass(&data).unwrap();
//! assert!((com.x + 0.5).abs() < 1e-12 && com.z.abs() < 1e-12);
//! // Holding it horizontal takes m·g·0.5 = 9.80665 N·m.
//! let mut tau = [0.0];
//! model.gravity_torques(&mut data, &Vector3::from(STANDARD_GRAVITY), &mut tau)?;
//! assert!((tau[0] - 9.80665).abs() < 1e-12);
//! # Ok::<(), urdf_model::UrdfError>(())
//! ```

mod error;
mod kinematics;
pub mod model;
mod parse;
mod prescan;
mod statics;

pub use error::{Problem, UrdfError};
pub use kinematics::Data;
pub use model::{
    Collision, Coordinate, Geometry, Inertial, Joint, JointId, JointKind, Limits, Link, LinkId,
    Mimic, Model, Visual,
};
pub use parse::{MAX_URDF_BYTES, read_urdf_bytes};
pub use prescan::{MAX_ATTRIBUTE_BYTES, MAX_JOINTS, MAX_KEPT_ELEMENTS, MAX_LINKS, MAX_XML_DEPTH};
pub use statics::{STANDARD_GRAVITY, TipForce};
