//! Collision checking for any URDF robot: its links' `<collision>` shapes (primitives,
//! and STL, COLLADA or OBJ meshes as convex hulls), an allowed-collision matrix as
//! MoveIt's setup assistant computes it (written and read as SRDF), obstacles from a
//! scene file, and checks of configurations and of straight joint-space segments with
//! a stated guarantee (see [`checker`]).
//!
//! Built on `parry3d-f64` (shapes, distances, contacts) and `mesh-loader` (mesh files).
//!
//! # Example
//! ```
//! use robot_collision::{AcmOptions, AllowedCollisions, CollisionModel, MissingMeshes, PackagePaths, RobotGeometry, Scene};
//! let urdf = r#"<robot name="two">
//!   <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
//!   <link name="arm"><collision><origin xyz="0.25 0 0"/><geometry><box size="0.5 0.05 0.05"/></geometry></collision></link>
//!   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
//!     <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
//! </robot>"#;
//! let model = urdf_model::Model::from_urdf_str(urdf)?;
//! let geometry = RobotGeometry::from_urdf(&model, "robot.urdf".as_ref(), &PackagePaths::default(), MissingMeshes::Error)?;
//! let scene = Scene::parse(r#"{"obstacles": [{"name": "table", "box": [2, 2, 0.02], "xyz": [0, 0, -0.07]}]}"#, "scene.json".as_ref())?;
//! let allowed = AllowedCollisions::compute(&model, &geometry, &AcmOptions { samples: 200, ..AcmOptions::default() })?;
//! let checker = CollisionModel::new(&model, geometry, allowed, &scene)?;
//! let mut data = checker.data();
//! assert!(checker.is_free(&mut data, &[0.0])?);
//! // Pitched down by 1.2 rad, the arm goes through the table.
//! let hit = checker.contacts(&mut data, &[1.2])?;
//! assert_eq!((hit[0].a.as_str(), hit[0].b.as_str()), ("arm", "table"));
//! let segment = checker.check_segment(&mut data, &[0.0], &[1.2], 1e-3)?;
//! assert!(!segment.is_free());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod acm;
pub mod checker;
mod error;
pub mod geometry;
mod package;
pub mod scene;

pub use acm::{AcmOptions, AllowedCollisions, Reason};
pub use checker::{Clearance, CollisionData, CollisionModel, Contact, SegmentCheck};
pub use error::CollisionError;
pub use geometry::{
    Body, BodyShape, MAX_MESH_BYTES, MissingMeshes, RobotGeometry, Triangles, read_triangles,
};
pub use package::PackagePaths;
pub use scene::{Obstacle, Scene};
