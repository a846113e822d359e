//! Every link's collision shapes, read from its URDF `<collision>` elements.
//!
//! # Conventions
//! * A shape is placed in its link's frame by its `<origin>`; URDF's cylinders and
//!   capsules lie along their frame's z axis (parry's along y: the shape is turned
//!   by +90° about x to match).
//! * A mesh (STL, COLLADA `.dae`, OBJ, read by `mesh-loader`) is checked as the convex
//!   hull of its vertices, scaled per axis by the URDF's `scale`, as pybullet and
//!   MuJoCo check meshes by default. A link's hull therefore covers its concave parts.
//! * Units: metres.

use crate::CollisionError;
use crate::package::PackagePaths;
use nalgebra::Isometry3;
use parry3d_f64::math::{Pose, Rotation, Vector};
use parry3d_f64::shape::SharedShape;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use urdf_model::{Geometry, Model};

/// The largest mesh file read (bytes): a bigger file is refused, not loaded.
pub const MAX_MESH_BYTES: u64 = 256 << 20;

/// What to do with a `<collision>` mesh that is missing or unreadable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum MissingMeshes {
    /// Refuse the robot, naming the link, the file and the URDF line.
    #[default]
    Error,
    /// Leave the shape out and say so in [`RobotGeometry::skipped`].
    Skip,
}

/// One collision shape of a body, in the body's frame.
#[derive(Clone)]
pub struct BodyShape {
    /// The shape's pose in the body's frame.
    pub local: Pose,
    /// The shape.
    pub shape: SharedShape,
    /// What it is, for messages (`box`, `mesh link3.stl (hull of 1204 vertices)`).
    pub what: String,
    /// The centre of a sphere holding the shape, in the body's frame, and its radius.
    pub sphere: (Vector, f64),
}

impl std::fmt::Debug for BodyShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BodyShape")
            .field("local", &self.local)
            .field("what", &self.what)
            .field("sphere", &self.sphere)
            .finish_non_exhaustive()
    }
}

/// A link's or an obstacle's shapes.
#[derive(Debug, Clone)]
pub struct Body {
    /// The link's (or obstacle's) name.
    pub name: String,
    /// Its shapes; none for a link without `<collision>`.
    pub shapes: Vec<BodyShape>,
}

impl Body {
    /// The radius of a sphere about the body's frame origin that holds every shape.
    pub fn reach(&self) -> f64 {
        self.shapes
            .iter()
            .map(|s| s.sphere.0.length() + s.sphere.1)
            .fold(0.0, f64::max)
    }
}

/// Every link's collision shapes, indexed as [`Model::links`].
#[derive(Debug, Clone)]
pub struct RobotGeometry {
    pub(crate) links: Vec<Body>,
    skipped: Vec<String>,
}

impl RobotGeometry {
    /// Reads every link's `<collision>` shapes; meshes are found through `packages`
    /// (relative names from the URDF's folder).
    ///
    /// # Errors
    /// [`CollisionError::MeshMissing`] and [`CollisionError::MeshUnreadable`], naming
    /// the link, the file and the URDF line (with [`MissingMeshes::Skip`], those shapes
    /// are left out and listed in [`RobotGeometry::skipped`] instead).
    pub fn from_urdf(
        model: &Model,
        urdf: &Path,
        packages: &PackagePaths,
        missing: MissingMeshes,
    ) -> Result<RobotGeometry, CollisionError> {
        let base = urdf.parent().unwrap_or(Path::new("."));
        let mut meshes = MeshCache::default();
        let mut skipped = Vec::new();
        let mut links = Vec::with_capacity(model.links().len());
        for link in model.links() {
            let mut shapes = Vec::new();
            for c in &link.collisions {
                let made = match &c.geometry {
                    Geometry::Mesh { filename, scale } => match packages.resolve(filename, base) {
                        Ok(path) => meshes
                            .hull(&path, [scale.x, scale.y, scale.z])
                            .map_err(|problem| CollisionError::MeshUnreadable {
                                urdf: urdf.to_path_buf(),
                                line: c.line,
                                link: link.name.clone(),
                                path: path.clone(),
                                problem,
                            })
                            .map(|(shape, what)| (shape, what, Rotation::IDENTITY)),
                        Err(tried) => Err(CollisionError::MeshMissing {
                            urdf: urdf.to_path_buf(),
                            line: c.line,
                            link: link.name.clone(),
                            filename: filename.clone(),
                            tried,
                        }),
                    },
                    other => Ok(primitive(other)),
                };
                match made {
                    Ok((shape, what, turn)) => {
                        let mut local = pose(&c.origin);
                        local.rotation *= turn;
                        shapes.push(body_shape(local, shape, what));
                    }
                    Err(e) if missing == MissingMeshes::Skip => skipped.push(e.to_string()),
                    Err(e) => return Err(e),
                }
            }
            links.push(Body {
                name: link.name.clone(),
                shapes,
            });
        }
        Ok(RobotGeometry { links, skipped })
    }

    /// Every link's body, indexed as [`Model::links`].
    pub fn links(&self) -> &[Body] {
        &self.links
    }

    /// The shapes left out by [`MissingMeshes::Skip`], each with its reason.
    pub fn skipped(&self) -> &[String] {
        &self.skipped
    }

    /// The number of shapes.
    pub fn shape_count(&self) -> usize {
        self.links.iter().map(|b| b.shapes.len()).sum()
    }
}

/// A primitive as a parry shape, with the turn that lays parry's y axis on URDF's z.
fn primitive(g: &Geometry) -> (SharedShape, String, Rotation) {
    let y_to_z = Rotation::from_rotation_x(std::f64::consts::FRAC_PI_2);
    match g {
        Geometry::Box { size } => (
            SharedShape::cuboid(size.x / 2.0, size.y / 2.0, size.z / 2.0),
            format!("box {} × {} × {} m", size.x, size.y, size.z),
            Rotation::IDENTITY,
        ),
        Geometry::Cylinder { radius, length } => (
            SharedShape::cylinder(length / 2.0, *radius),
            format!("cylinder r {radius} m, length {length} m"),
            y_to_z,
        ),
        Geometry::Capsule { radius, length } => (
            SharedShape::capsule_z(length / 2.0, *radius),
            format!("capsule r {radius} m, length {length} m"),
            Rotation::IDENTITY,
        ),
        Geometry::Sphere { radius } => (
            SharedShape::ball(*radius),
            format!("sphere r {radius} m"),
            Rotation::IDENTITY,
        ),
        Geometry::Mesh { .. } => unreachable!("meshes are read from their files"),
        // `Geometry` is non-exhaustive: a shape this crate does not know is a point.
        #[allow(unreachable_patterns)]
        _ => (
            SharedShape::ball(0.0),
            "unknown shape".to_owned(),
            Rotation::IDENTITY,
        ),
    }
}

/// A shape with its bounding sphere in the body's frame.
pub(crate) fn body_shape(local: Pose, shape: SharedShape, what: String) -> BodyShape {
    let s = shape.compute_local_bounding_sphere();
    BodyShape {
        sphere: (local.transform_point(s.center), s.radius),
        local,
        shape,
        what,
    }
}

/// An isometry of `urdf-model` as a parry pose.
pub fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let q = iso.rotation.quaternion();
    Pose::from_parts(
        Vector::new(t.x, t.y, t.z),
        Rotation::from_xyzw(q.i, q.j, q.k, q.w).normalize(),
    )
}

/// Meshes read once per file and scale.
#[derive(Default)]
pub(crate) struct MeshCache {
    hulls: HashMap<(PathBuf, [u64; 3]), (SharedShape, String)>,
}

impl MeshCache {
    /// The convex hull of the file's vertices, scaled; the problem as text.
    pub(crate) fn hull(
        &mut self,
        path: &Path,
        scale: [f64; 3],
    ) -> Result<(SharedShape, String), String> {
        let key = (path.to_path_buf(), scale.map(f64::to_bits));
        if let Some(found) = self.hulls.get(&key) {
            return Ok(found.clone());
        }
        let points = read_vertices(path)?;
        let scaled: Vec<Vector> = points
            .iter()
            .map(|p| {
                Vector::new(
                    f64::from(p[0]) * scale[0],
                    f64::from(p[1]) * scale[1],
                    f64::from(p[2]) * scale[2],
                )
            })
            .collect();
        if scaled.iter().any(|p| !p.is_finite()) {
            return Err("a vertex is not finite".to_owned());
        }
        let shape = SharedShape::convex_hull(&scaled).ok_or_else(|| {
            format!(
                "its {} vertices have no volume (a convex hull needs four points not in one plane)",
                scaled.len()
            )
        })?;
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        let what = format!("mesh {name} (hull of {} vertices)", scaled.len());
        self.hulls.insert(key, (shape.clone(), what.clone()));
        Ok((shape, what))
    }
}

/// Every vertex of an STL, COLLADA or OBJ file.
fn read_vertices(path: &Path) -> Result<Vec<[f32; 3]>, String> {
    let size = std::fs::metadata(path).map_err(|e| e.to_string())?.len();
    if size > MAX_MESH_BYTES {
        return Err(format!(
            "{size} bytes, more than the {MAX_MESH_BYTES} this reads"
        ));
    }
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if !matches!(ext.as_str(), "stl" | "dae" | "obj") {
        return Err(format!(
            "`.{ext}` is not a mesh format read here (STL, COLLADA .dae, OBJ)"
        ));
    }
    let scene = mesh_loader::Loader::default()
        .load(path)
        .map_err(|e| e.to_string())?;
    let points: Vec<[f32; 3]> = scene
        .meshes
        .iter()
        .flat_map(|m| m.vertices.iter().copied())
        .collect();
    if points.is_empty() {
        return Err("it has no vertices".to_owned());
    }
    Ok(points)
}
