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

impl BodyShape {
    /// The shape as triangles in its body's frame (what a viewer draws): the vertices
    /// (m), and each triangle's three vertex indices. Balls, cylinders and capsules are
    /// subdivided; a hull is its own faces.
    pub fn triangles(&self) -> Triangles {
        let s = &*self.shape;
        let (vertices, triangles) = if let Some(c) = s.as_cuboid() {
            c.to_trimesh()
        } else if let Some(b) = s.as_ball() {
            b.to_trimesh(16, 10)
        } else if let Some(c) = s.as_cylinder() {
            c.to_trimesh(20)
        } else if let Some(c) = s.as_capsule() {
            // parry's capsule mesh lies along y about the origin: laid on the segment.
            let (v, t) = c.to_trimesh(16, 6);
            let (a, b) = (c.segment.a, c.segment.b);
            let turn = Rotation::from_rotation_arc(Vector::Y, (b - a).normalize_or(Vector::Y));
            let mid = (a + b) * 0.5;
            (v.into_iter().map(|p| mid + turn * p).collect(), t)
        } else if let Some(p) = s.as_convex_polyhedron() {
            p.to_trimesh()
        } else {
            (Vec::new(), Vec::new())
        };
        (
            vertices
                .into_iter()
                .map(|p| {
                    let w = self.local.transform_point(p);
                    [w.x, w.y, w.z]
                })
                .collect(),
            triangles,
        )
    }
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

/// A triangle mesh: vertices (m), and each triangle's three vertex indices.
pub type Triangles = (Vec<[f64; 3]>, Vec<[u32; 3]>);

/// The triangles of an STL, COLLADA or OBJ file (every mesh of it), scaled per axis:
/// vertices (m) and each triangle's vertex indices. Bounded as collision meshes are
/// ([`MAX_MESH_BYTES`]).
///
/// # Errors
/// The problem, as text: a missing or unreadable file, another format, no triangles.
pub fn read_triangles(path: &Path, scale: [f64; 3]) -> Result<Triangles, String> {
    let scene = read_scene(path)?;
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for mesh in &scene.meshes {
        let base = u32::try_from(vertices.len()).map_err(|_| "too many vertices".to_owned())?;
        vertices.extend(mesh.vertices.iter().map(|v| {
            [
                f64::from(v[0]) * scale[0],
                f64::from(v[1]) * scale[1],
                f64::from(v[2]) * scale[2],
            ]
        }));
        let count = mesh.vertices.len() as u32;
        for f in &mesh.faces {
            if f.iter().any(|&i| i >= count) {
                return Err(format!(
                    "a face names vertex {} of {count}",
                    f.iter().max().unwrap_or(&0)
                ));
            }
            triangles.push([f[0] + base, f[1] + base, f[2] + base]);
        }
    }
    if triangles.is_empty() {
        return Err("it has no triangles".to_owned());
    }
    if vertices.iter().flatten().any(|v| !v.is_finite()) {
        return Err("a vertex is not finite".to_owned());
    }
    Ok((vertices, triangles))
}

/// An STL, COLLADA or OBJ file, size and format checked.
fn read_scene(path: &Path) -> Result<mesh_loader::Scene, String> {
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
    mesh_loader::Loader::default()
        .load(path)
        .map_err(|e| e.to_string())
}

/// Every vertex of an STL, COLLADA or OBJ file.
fn read_vertices(path: &Path) -> Result<Vec<[f32; 3]>, String> {
    let scene = read_scene(path)?;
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
