//! Obstacles around the robot: a scene file.
//!
//! A scene is JSON: a list of obstacles, each a box, sphere, cylinder, capsule or mesh
//! with a pose in the robot's root frame (xyz in m, rpy in rad as in URDF), for example
//! a table under an arm:
//!
//! ```json
//! {"obstacles": [
//!   {"name": "table", "box": [1.2, 0.8, 0.04], "xyz": [0.4, 0.0, -0.02]},
//!   {"name": "post", "cylinder": {"radius": 0.05, "length": 1.0}, "xyz": [0.6, 0.4, 0.5]},
//!   {"name": "ball", "sphere": 0.1, "xyz": [0.5, -0.3, 0.4]},
//!   {"name": "bin", "mesh": "bin.stl", "scale": [0.001, 0.001, 0.001], "xyz": [0.5, 0, 0], "rpy": [0, 0, 1.57]}
//! ]}
//! ```
//!
//! A box gives its edge lengths; cylinders and capsules lie along their frame's z axis;
//! a mesh file is relative to the scene file and checked as its convex hull.

use crate::CollisionError;
use crate::geometry::{Body, MeshCache, body_shape, pose};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use parry3d_f64::math::Rotation;
use parry3d_f64::shape::SharedShape;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The largest scene file read (bytes).
pub const MAX_SCENE_BYTES: u64 = 16 << 20;

/// Obstacles, each a [`Body`] placed in the root frame.
#[derive(Debug, Clone, Default)]
pub struct Scene {
    bodies: Vec<Body>,
}

/// A cylinder's or capsule's size.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Round {
    /// Radius, m.
    pub radius: f64,
    /// Length along z, m (a capsule's cylindrical part).
    pub length: f64,
}

/// One obstacle as a scene file writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Its name (unique in the scene).
    pub name: String,
    /// A box's edge lengths, m.
    #[serde(default, rename = "box", skip_serializing_if = "Option::is_none")]
    pub cuboid: Option<[f64; 3]>,
    /// A sphere's radius, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sphere: Option<f64>,
    /// A cylinder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<Round>,
    /// A capsule.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub capsule: Option<Round>,
    /// A mesh file, relative to the scene file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mesh: Option<String>,
    /// A mesh's scale per axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<[f64; 3]>,
    /// Position in the root frame, m.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Orientation, roll pitch yaw (rad), as URDF's `<origin rpy>`.
    #[serde(default)]
    pub rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    obstacles: Vec<Obstacle>,
}

impl Scene {
    /// No obstacles.
    pub fn empty() -> Scene {
        Scene::default()
    }

    /// Reads a scene file.
    ///
    /// # Errors
    /// [`CollisionError::Scene`] naming the file, the line and the field (or obstacle)
    /// that is wrong; [`CollisionError::Io`].
    pub fn read(path: &Path) -> Result<Scene, CollisionError> {
        let io = |source| CollisionError::Io {
            path: path.to_path_buf(),
            source,
        };
        let size = std::fs::metadata(path).map_err(io)?.len();
        if size > MAX_SCENE_BYTES {
            return Err(CollisionError::Scene {
                file: path.to_path_buf(),
                line: 0,
                problem: format!("{size} bytes, more than the {MAX_SCENE_BYTES} a scene may have"),
            });
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        Scene::parse(&text, path)
    }

    /// A scene from its JSON text; `path` names the file in errors and is the folder
    /// mesh files are relative to.
    ///
    /// # Errors
    /// As [`Scene::read`].
    pub fn parse(text: &str, path: &Path) -> Result<Scene, CollisionError> {
        let bad = |line: usize, problem: String| CollisionError::Scene {
            file: path.to_path_buf(),
            line,
            problem,
        };
        let mut de = serde_json::Deserializer::from_str(text);
        let file: SceneFile = serde_path_to_error::deserialize(&mut de).map_err(|e| {
            let line = e.inner().line();
            bad(line, format!("at `{}`: {}", e.path(), e.inner()))
        })?;
        let base = path.parent().unwrap_or(Path::new("."));
        let mut meshes = MeshCache::default();
        let mut bodies: Vec<Body> = Vec::new();
        for (k, o) in file.obstacles.iter().enumerate() {
            let line = line_of_obstacle(text, &o.name);
            let at = |problem: String| bad(line, format!("obstacle {k} `{}`: {problem}", o.name));
            if bodies.iter().any(|b| b.name == o.name) {
                return Err(at("a second obstacle of this name".to_owned()));
            }
            let numbers = o
                .xyz
                .iter()
                .chain(&o.rpy)
                .chain(o.cuboid.iter().flatten())
                .chain(o.sphere.iter())
                .chain(
                    o.cylinder
                        .iter()
                        .chain(&o.capsule)
                        .flat_map(|r| [&r.radius, &r.length]),
                )
                .chain(o.scale.iter().flatten());
            if let Some(v) = numbers.clone().find(|v| !v.is_finite()) {
                return Err(at(format!("{v} is not a number")));
            }
            let sizes = o.cuboid.iter().flatten().chain(o.sphere.iter()).chain(
                o.cylinder
                    .iter()
                    .chain(&o.capsule)
                    .flat_map(|r| [&r.radius, &r.length]),
            );
            if let Some(v) = sizes.clone().find(|v| **v < 0.0) {
                return Err(at(format!("a size of {v} m is negative")));
            }
            let given = [
                o.cuboid.is_some(),
                o.sphere.is_some(),
                o.cylinder.is_some(),
                o.capsule.is_some(),
                o.mesh.is_some(),
            ]
            .iter()
            .filter(|&&g| g)
            .count();
            if given != 1 {
                return Err(at(format!(
                    "give exactly one of `box`, `sphere`, `cylinder`, `capsule`, `mesh` (it gives {given})"
                )));
            }
            if o.scale.is_some() && o.mesh.is_none() {
                return Err(at("`scale` is for a mesh".to_owned()));
            }
            let (shape, what, turn) = if let Some([x, y, z]) = o.cuboid {
                (
                    SharedShape::cuboid(x / 2.0, y / 2.0, z / 2.0),
                    format!("box {x} × {y} × {z} m"),
                    Rotation::IDENTITY,
                )
            } else if let Some(r) = o.sphere {
                (
                    SharedShape::ball(r),
                    format!("sphere r {r} m"),
                    Rotation::IDENTITY,
                )
            } else if let Some(c) = o.cylinder {
                (
                    SharedShape::cylinder(c.length / 2.0, c.radius),
                    format!("cylinder r {} m, length {} m", c.radius, c.length),
                    Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2),
                )
            } else if let Some(c) = o.capsule {
                (
                    SharedShape::capsule_z(c.length / 2.0, c.radius),
                    format!("capsule r {} m, length {} m", c.radius, c.length),
                    Rotation::IDENTITY,
                )
            } else {
                let file = o.mesh.as_deref().unwrap_or_default();
                let mesh = base.join(file);
                let (shape, what) = meshes
                    .hull(&mesh, o.scale.unwrap_or([1.0; 3]))
                    .map_err(|problem| at(format!("mesh {}: {problem}", mesh.display())))?;
                (shape, what, Rotation::IDENTITY)
            };
            let iso = Isometry3::from_parts(
                Translation3::new(o.xyz[0], o.xyz[1], o.xyz[2]),
                UnitQuaternion::from_euler_angles(o.rpy[0], o.rpy[1], o.rpy[2]),
            );
            let mut local = pose(&iso);
            local.rotation *= turn;
            bodies.push(Body {
                name: o.name.clone(),
                shapes: vec![body_shape(local, shape, what)],
            });
        }
        Ok(Scene { bodies })
    }

    /// The obstacles.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The number of obstacles.
    pub fn len(&self) -> usize {
        self.bodies.len()
    }

    /// Whether there is no obstacle.
    pub fn is_empty(&self) -> bool {
        self.bodies.is_empty()
    }
}

/// The 1-based line where the obstacle's name is written (0 when not found).
fn line_of_obstacle(text: &str, name: &str) -> usize {
    let quoted = serde_json::to_string(name).unwrap_or_default();
    text.find(&format!("\"name\": {quoted}"))
        .or_else(|| text.find(&format!("\"name\":{quoted}")))
        .map_or(0, |at| {
            1 + text[..at].bytes().filter(|&b| b == b'\n').count()
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_table_is_one_line_and_errors_name_line_and_field() {
        let s = Scene::parse(
            r#"{"obstacles": [{"name": "table", "box": [1, 1, 0.04], "xyz": [0, 0, -0.02]}]}"#,
            Path::new("scene.json"),
        )
        .unwrap();
        assert_eq!(s.len(), 1);
        let e = Scene::parse(
            "{\"obstacles\": [\n {\"name\": \"t\", \"box\": [1, 1], \"xyz\": [0, 0, 0]}]}",
            Path::new("scene.json"),
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.starts_with("scene.json:2:") && e.contains("obstacles[0].box"),
            "{e}"
        );
        let e = Scene::parse(
            "{\"obstacles\": [\n {\"name\": \"t\", \"sphere\": -1}]}",
            Path::new("scene.json"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("scene.json:2:") && e.contains("negative"), "{e}");
        let e = Scene::parse(
            "{\"obstacles\": [{\"name\": \"t\", \"sphere\": 1, \"box\": [1,1,1]}]}",
            Path::new("scene.json"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("exactly one"), "{e}");
    }
}
