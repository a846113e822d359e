//! The URDF parser: urdf-rs reads the XML, this module checks it and builds the
//! [`Model`] (tree order, mimics resolved, numbers checked). All URDF-specific code is
//! here.

use crate::error::{Problem, UrdfError};
use crate::model::{
    Collision, Coordinate, Geometry, Inertial, Joint, JointId, JointKind, Limits, Link, LinkId,
    Mimic, Model, Visual,
};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// Largest URDF file read, bytes (64 MiB): a larger one is refused before it is read.
pub const MAX_URDF_BYTES: u64 = 64 << 20;

/// The bytes of the URDF at `path`, at most [`MAX_URDF_BYTES`] (a larger file is
/// refused before more is read).
///
/// # Errors
/// [`UrdfError::Read`], [`UrdfError::TooLarge`].
pub fn read_urdf_bytes(path: &Path) -> Result<Vec<u8>, UrdfError> {
    let read = |source| UrdfError::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(read)?;
    let mut bytes = Vec::new();
    file.take(MAX_URDF_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(read)?;
    if bytes.len() as u64 > MAX_URDF_BYTES {
        return Err(UrdfError::TooLarge {
            path: path.to_path_buf(),
            limit: MAX_URDF_BYTES,
        });
    }
    Ok(bytes)
}

impl Model {
    /// Reads and checks the URDF at `path`.
    ///
    /// # Errors
    /// [`UrdfError::Read`] or [`UrdfError::TooLarge`] for the file, [`UrdfError::Invalid`]
    /// naming the element (and its line) for a description the model cannot take.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, UrdfError> {
        let path = path.as_ref();
        Model::from_urdf_bytes(&read_urdf_bytes(path)?, path)
    }

    /// Checks the URDF whose bytes were read from `path` ([`read_urdf_bytes`]): for a
    /// caller that needs the bytes too (to hash them, say) without reading twice.
    ///
    /// # Errors
    /// [`UrdfError::Invalid`] as [`Model::from_urdf_file`], for bytes that are not UTF-8
    /// too.
    pub fn from_urdf_bytes(bytes: &[u8], path: &Path) -> Result<Model, UrdfError> {
        let text = std::str::from_utf8(bytes).map_err(|e| UrdfError::Invalid {
            origin: path.display().to_string(),
            problem: Problem::Xml {
                message: format!("not UTF-8: {e}"),
            },
        })?;
        parse(text).map_err(|problem| UrdfError::Invalid {
            origin: path.display().to_string(),
            problem,
        })
    }

    /// Reads and checks a URDF given as text (errors name it `<string>`).
    ///
    /// # Example
    /// ```
    /// let model = urdf_model::Model::from_urdf_str(r#"<robot name="r">
    ///   <link name="base"/><link name="arm"/>
    ///   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    ///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    /// </robot>"#)?;
    /// assert_eq!(model.dof(), 1);
    /// # Ok::<(), urdf_model::UrdfError>(())
    /// ```
    pub fn from_urdf_str(text: &str) -> Result<Model, UrdfError> {
        parse(text).map_err(|problem| UrdfError::Invalid {
            origin: "<string>".to_owned(),
            problem,
        })
    }
}

/// A URDF `<geometry>` in the model's terms.
fn geometry(g: &urdf_rs::Geometry) -> Geometry {
    match g {
        urdf_rs::Geometry::Box { size } => Geometry::Box {
            size: Vector3::from(size.0),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Geometry::Cylinder {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Geometry::Capsule {
            radius: *radius,
            length: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Geometry::Sphere { radius: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Geometry::Mesh {
            filename: filename.clone(),
            scale: scale.map_or(Vector3::new(1.0, 1.0, 1.0), |s| Vector3::from(s.0)),
        },
    }
}

/// Checks that every value is finite.
fn finite(
    values: &[f64],
    element: impl Fn() -> String,
    field: &'static str,
    line: impl Fn() -> usize,
) -> Result<(), Problem> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(&value) => Err(Problem::NotFinite {
            element: element(),
            field,
            value,
            line: line(),
        }),
        None => Ok(()),
    }
}

fn isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = pose.xyz.0;
    let [roll, pitch, yaw] = pose.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

fn parse(text: &str) -> Result<Model, Problem> {
    // Bounded first (depth, counts, attribute sizes), foreign elements dropped, lines
    // noted; urdf-rs reads what is kept.
    let scan = crate::prescan::prescan(text)?;
    let robot = urdf_rs::read_from_string(&scan.text).map_err(|e| Problem::Xml {
        message: e.to_string(),
    })?;
    if robot.links.is_empty() {
        return Err(Problem::NoLinks);
    }
    let mut doc = Document::index(&robot, &scan)?;
    let kinds = doc.check_joints()?;
    doc.check_links()?;
    let tree = doc.tree_order()?;
    let mimics = doc.mimics(&kinds, &tree)?;
    let links = doc.links(&tree);
    let mut joints = doc.joints(&kinds, &tree, &mimics);
    let actuated = resolve_coordinates(&mut joints)?;
    let names = crate::model::Names::new(&links, &joints);
    Ok(Model {
        name: robot.name,
        links,
        joints,
        actuated,
        names,
    })
}

/// The URDF as read, its text (for line numbers) and its name indices.
struct Document<'a> {
    robot: &'a urdf_rs::Robot,
    /// Where each link, joint and collision was in the text.
    scan: &'a crate::prescan::Prescan,
    link_index: HashMap<&'a str, usize>,
    joint_index: HashMap<&'a str, usize>,
    /// The joint whose child each link is (document indices).
    parent_of: Vec<Option<usize>>,
    /// The joints whose parent each link is, in document order.
    children: Vec<Vec<usize>>,
}

/// The tree order: links depth first from the root, children in document order.
struct Tree {
    /// Document index of the k-th link in tree order.
    order: Vec<usize>,
    /// Tree index of each document link.
    new_link: Vec<u32>,
    /// Document index of tree joint k (the parent joint of tree link k + 1).
    joint_order: Vec<usize>,
    /// Tree index of each document joint.
    new_joint: Vec<u32>,
}

impl<'a> Document<'a> {
    /// Name indices; duplicate names refused.
    fn index(
        robot: &'a urdf_rs::Robot,
        scan: &'a crate::prescan::Prescan,
    ) -> Result<Document<'a>, Problem> {
        let mut link_index = HashMap::with_capacity(robot.links.len());
        for (i, link) in robot.links.iter().enumerate() {
            if link_index.insert(link.name.as_str(), i).is_some() {
                return Err(Problem::DuplicateLink {
                    link: link.name.clone(),
                    line: scan.link_lines.get(i).copied().unwrap_or(0),
                });
            }
        }
        let mut joint_index = HashMap::with_capacity(robot.joints.len());
        for (i, joint) in robot.joints.iter().enumerate() {
            if joint_index.insert(joint.name.as_str(), i).is_some() {
                return Err(Problem::DuplicateJoint {
                    joint: joint.name.clone(),
                    line: scan.joint_lines.get(i).copied().unwrap_or(0),
                });
            }
        }
        Ok(Document {
            robot,
            scan,
            link_index,
            joint_index,
            parent_of: vec![None; robot.links.len()],
            children: vec![Vec::new(); robot.links.len()],
        })
    }

    /// The line of the (first) joint named `name`.
    fn joint_line(&self, name: &str) -> usize {
        self.joint_index
            .get(name)
            .and_then(|&j| self.scan.joint_lines.get(j))
            .copied()
            .unwrap_or(0)
    }

    /// The line of the (first) link named `name`.
    fn link_line(&self, name: &str) -> usize {
        self.link_index
            .get(name)
            .and_then(|&l| self.scan.link_lines.get(l))
            .copied()
            .unwrap_or(0)
    }

    /// Every joint's type, ends and numbers; fills the parent and child lists.
    fn check_joints(&mut self) -> Result<Vec<JointKind>, Problem> {
        let mut kinds = Vec::with_capacity(self.robot.joints.len());
        for (i, joint) in self.robot.joints.iter().enumerate() {
            let kind = self.joint_kind(joint)?;
            kinds.push(kind);
            let (parent, child) = self.ends(joint)?;
            if let Some(first) = self.parent_of[child] {
                return Err(Problem::TwoParents {
                    link: joint.child.link.clone(),
                    first: self.robot.joints[first].name.clone(),
                    second: joint.name.clone(),
                    line: self.joint_line(&joint.name),
                });
            }
            self.parent_of[child] = Some(i);
            self.children[parent].push(i);
            self.check_joint_numbers(joint, kind)?;
        }
        Ok(kinds)
    }

    fn joint_kind(&self, joint: &urdf_rs::Joint) -> Result<JointKind, Problem> {
        Ok(match joint.joint_type {
            urdf_rs::JointType::Fixed => JointKind::Fixed,
            urdf_rs::JointType::Revolute => JointKind::Revolute,
            urdf_rs::JointType::Continuous => JointKind::Continuous,
            urdf_rs::JointType::Prismatic => JointKind::Prismatic,
            ref other => {
                return Err(Problem::UnsupportedJoint {
                    joint: joint.name.clone(),
                    kind: match other {
                        urdf_rs::JointType::Floating => "floating",
                        urdf_rs::JointType::Planar => "planar",
                        _ => "spherical",
                    },
                    line: self.joint_line(&joint.name),
                });
            }
        })
    }

    /// The document indices of a joint's parent and child links.
    fn ends(&self, joint: &urdf_rs::Joint) -> Result<(usize, usize), Problem> {
        let end = |role: &'static str, name: &str| {
            self.link_index
                .get(name)
                .copied()
                .ok_or_else(|| Problem::MissingLink {
                    joint: joint.name.clone(),
                    role,
                    link: name.to_owned(),
                    line: self.joint_line(&joint.name),
                })
        };
        Ok((
            end("parent", &joint.parent.link)?,
            end("child", &joint.child.link)?,
        ))
    }

    /// Origin, axis, limits and mimic numbers of one joint.
    fn check_joint_numbers(&self, joint: &urdf_rs::Joint, kind: JointKind) -> Result<(), Problem> {
        let line = || self.joint_line(&joint.name);
        let element = || format!("joint `{}`", joint.name);
        finite(&joint.origin.xyz.0, element, "<origin xyz>", line)?;
        finite(&joint.origin.rpy.0, element, "<origin rpy>", line)?;
        if kind.is_movable() {
            finite(&joint.axis.xyz.0, element, "<axis xyz>", line)?;
            if Vector3::from(joint.axis.xyz.0).norm() == 0.0 {
                return Err(Problem::ZeroAxis {
                    joint: joint.name.clone(),
                    line: line(),
                });
            }
        }
        if matches!(kind, JointKind::Revolute | JointKind::Prismatic) {
            let has_limit = self
                .joint_index
                .get(joint.name.as_str())
                .and_then(|&j| self.scan.joint_has_limit.get(j))
                .copied()
                .unwrap_or(true);
            if !has_limit {
                return Err(Problem::NoLimit {
                    joint: joint.name.clone(),
                    kind: if kind == JointKind::Revolute {
                        "revolute"
                    } else {
                        "prismatic"
                    },
                    line: line(),
                });
            }
            let l = &joint.limit;
            finite(&[l.lower], element, "<limit lower>", line)?;
            finite(&[l.upper], element, "<limit upper>", line)?;
            if l.lower > l.upper {
                return Err(Problem::LimitsReversed {
                    joint: joint.name.clone(),
                    lower: l.lower,
                    upper: l.upper,
                    line: line(),
                });
            }
            // Velocity and effort may be absent (infinite), never NaN.
            for (field, value) in [
                ("<limit velocity>", l.velocity),
                ("<limit effort>", l.effort),
            ] {
                if value.is_nan() {
                    return Err(Problem::NotFinite {
                        element: element(),
                        field,
                        value,
                        line: line(),
                    });
                }
            }
        }
        if let (true, Some(m)) = (kind.is_movable(), &joint.mimic) {
            finite(
                &[m.multiplier.unwrap_or(1.0)],
                element,
                "<mimic multiplier>",
                line,
            )?;
            finite(&[m.offset.unwrap_or(0.0)], element, "<mimic offset>", line)?;
        }
        Ok(())
    }

    /// Every link's mass properties.
    fn check_links(&self) -> Result<(), Problem> {
        for link in &self.robot.links {
            let line = || self.link_line(&link.name);
            let element = || format!("link `{}`", link.name);
            let inertial = &link.inertial;
            finite(&[inertial.mass.value], element, "<mass value>", line)?;
            if inertial.mass.value < 0.0 {
                return Err(Problem::NegativeMass {
                    link: link.name.clone(),
                    mass: inertial.mass.value,
                    line: line(),
                });
            }
            finite(
                &inertial.origin.xyz.0,
                element,
                "<inertial><origin xyz>",
                line,
            )?;
            finite(
                &inertial.origin.rpy.0,
                element,
                "<inertial><origin rpy>",
                line,
            )?;
            let i = &inertial.inertia;
            finite(
                &[i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz],
                element,
                "<inertia>",
                line,
            )?;
            for visual in &link.visual {
                self.check_shape(&link.name, "<visual>", &visual.origin, &visual.geometry)?;
                if let Some(rgba) = visual
                    .material
                    .as_ref()
                    .and_then(|m| m.color.as_ref())
                    .map(|c| c.rgba.0)
                {
                    finite(&rgba, element, "<visual><material><color rgba>", line)?;
                }
            }
            for collision in &link.collision {
                self.check_shape(
                    &link.name,
                    "<collision>",
                    &collision.origin,
                    &collision.geometry,
                )?;
            }
        }
        Ok(())
    }

    /// A `<visual>` or `<collision>`: finite origin, finite non-negative sizes.
    fn check_shape(
        &self,
        link: &str,
        what: &'static str,
        origin: &urdf_rs::Pose,
        geometry: &urdf_rs::Geometry,
    ) -> Result<(), Problem> {
        let line = || self.link_line(link);
        let element = || format!("link `{link}`");
        let (xyz, rpy) = if what == "<visual>" {
            ("<visual><origin xyz>", "<visual><origin rpy>")
        } else {
            ("<collision><origin xyz>", "<collision><origin rpy>")
        };
        finite(&origin.xyz.0, element, xyz, line)?;
        finite(&origin.rpy.0, element, rpy, line)?;
        let sizes: Vec<(&'static str, f64)> = match geometry {
            urdf_rs::Geometry::Box { size } => size.0.iter().map(|&v| ("<box size>", v)).collect(),
            urdf_rs::Geometry::Cylinder { radius, length } => {
                vec![
                    ("<cylinder radius>", *radius),
                    ("<cylinder length>", *length),
                ]
            }
            urdf_rs::Geometry::Capsule { radius, length } => {
                vec![("<capsule radius>", *radius), ("<capsule length>", *length)]
            }
            urdf_rs::Geometry::Sphere { radius } => vec![("<sphere radius>", *radius)],
            urdf_rs::Geometry::Mesh { scale, .. } => scale
                .iter()
                .flat_map(|s| s.0)
                .map(|v| ("<mesh scale>", v))
                .collect(),
        };
        for (field, value) in sizes {
            finite(&[value], element, field, line)?;
            // A mesh may be mirrored by a negative scale; a size may not be negative.
            if value < 0.0 && field != "<mesh scale>" {
                return Err(Problem::NegativeSize {
                    link: link.to_owned(),
                    field,
                    value,
                    line: line(),
                });
            }
        }
        Ok(())
    }

    /// A link's `<collision>`s, each with the line of its element.
    fn collisions(&self, link: &urdf_rs::Link) -> Vec<Collision> {
        let lines = self
            .link_index
            .get(link.name.as_str())
            .and_then(|&l| self.scan.collision_lines.get(l))
            .map_or(&[][..], Vec::as_slice);
        link.collision
            .iter()
            .enumerate()
            .map(|(k, c)| Collision {
                origin: isometry(&c.origin),
                geometry: geometry(&c.geometry),
                line: lines.get(k).copied().unwrap_or(0),
            })
            .collect()
    }

    /// A link's `<visual>`s, the colours of named materials resolved.
    fn visuals(&self, link: &urdf_rs::Link) -> Vec<Visual> {
        let named = |name: &str| {
            self.robot
                .materials
                .iter()
                .find(|m| m.name == name)
                .and_then(|m| m.color.as_ref())
                .map(|c| c.rgba.0)
        };
        link.visual
            .iter()
            .map(|v| Visual {
                origin: isometry(&v.origin),
                geometry: geometry(&v.geometry),
                rgba: v.material.as_ref().and_then(|m| {
                    m.color
                        .as_ref()
                        .map(|c| c.rgba.0)
                        .or_else(|| named(&m.name))
                        .map(|c| c.map(|x| x.clamp(0.0, 1.0)))
                }),
            })
            .collect()
    }

    /// One root, every link reached from it; the tree order.
    fn tree_order(&self) -> Result<Tree, Problem> {
        let links = &self.robot.links;
        let roots: Vec<usize> = (0..links.len())
            .filter(|&l| self.parent_of[l].is_none())
            .collect();
        let root = match roots.as_slice() {
            [] => {
                return Err(Problem::Cycle {
                    link: links[0].name.clone(),
                });
            }
            [root] => *root,
            _ => {
                return Err(Problem::SeveralRoots {
                    roots: roots.iter().map(|&l| links[l].name.clone()).collect(),
                    line: self.scan.link_lines.get(roots[1]).copied().unwrap_or(0),
                });
            }
        };
        let mut order = Vec::with_capacity(links.len());
        let mut stack = vec![root];
        while let Some(l) = stack.pop() {
            order.push(l);
            stack.extend(
                self.children[l]
                    .iter()
                    .rev()
                    .map(|&j| self.link_index[self.robot.joints[j].child.link.as_str()]),
            );
        }
        if order.len() < links.len() {
            // Links that have a parent but are not reached hang on a cycle.
            let mut seen = vec![false; links.len()];
            for &l in &order {
                seen[l] = true;
            }
            let cut = (0..links.len())
                .find(|&l| !seen[l])
                .expect("a link was not reached");
            return Err(Problem::Cycle {
                link: links[cut].name.clone(),
            });
        }
        let mut new_link = vec![0u32; links.len()];
        for (k, &l) in order.iter().enumerate() {
            new_link[l] = k as u32;
        }
        let joint_order: Vec<usize> = order[1..]
            .iter()
            .map(|&l| self.parent_of[l].expect("only the root has no parent"))
            .collect();
        let mut new_joint = vec![0u32; self.robot.joints.len()];
        for (k, &j) in joint_order.iter().enumerate() {
            new_joint[j] = k as u32;
        }
        Ok(Tree {
            order,
            new_link,
            joint_order,
            new_joint,
        })
    }

    /// The mimics as written, in tree ids (ignored on fixed joints), by document joint.
    fn mimics(&self, kinds: &[JointKind], tree: &Tree) -> Result<Vec<Option<Mimic>>, Problem> {
        let mut mimic = vec![None; self.robot.joints.len()];
        for (i, joint) in self.robot.joints.iter().enumerate() {
            let (true, Some(m)) = (kinds[i].is_movable(), &joint.mimic) else {
                continue;
            };
            let Some(&source) = self.joint_index.get(m.joint.as_str()) else {
                return Err(Problem::MimicMissing {
                    joint: joint.name.clone(),
                    source_joint: m.joint.clone(),
                    line: self.joint_line(&joint.name),
                });
            };
            if !kinds[source].is_movable() {
                return Err(Problem::MimicOfFixed {
                    joint: joint.name.clone(),
                    source_joint: m.joint.clone(),
                    line: self.joint_line(&joint.name),
                });
            }
            mimic[i] = Some(Mimic {
                joint: JointId(tree.new_joint[source]),
                multiplier: m.multiplier.unwrap_or(1.0),
                offset: m.offset.unwrap_or(0.0),
            });
        }
        Ok(mimic)
    }

    /// The links in tree order, inertias turned into the link frames.
    fn links(&self, tree: &Tree) -> Vec<Link> {
        tree.order
            .iter()
            .map(|&l| {
                let link = &self.robot.links[l];
                let inertial = &link.inertial;
                let frame = isometry(&inertial.origin);
                let i = &inertial.inertia;
                let local = Matrix3::new(
                    i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
                );
                let r = frame.rotation.to_rotation_matrix();
                Link {
                    name: link.name.clone(),
                    inertial: Inertial {
                        mass: inertial.mass.value,
                        com: Point3::from(frame.translation.vector),
                        inertia: r.matrix() * local * r.matrix().transpose(),
                    },
                    children: self.children[l]
                        .iter()
                        .map(|&j| JointId(tree.new_joint[j]))
                        .collect(),
                    visuals: self.visuals(link),
                    collisions: self.collisions(link),
                }
            })
            .collect()
    }

    /// The joints in tree order, coordinates not yet resolved.
    fn joints(&self, kinds: &[JointKind], tree: &Tree, mimics: &[Option<Mimic>]) -> Vec<Joint> {
        tree.joint_order
            .iter()
            .map(|&j| {
                let joint = &self.robot.joints[j];
                let kind = kinds[j];
                let l = &joint.limit;
                let finite_or_zero = |v: f64| if v.is_finite() { v } else { 0.0 };
                Joint {
                    name: joint.name.clone(),
                    kind,
                    parent: LinkId(tree.new_link[self.link_index[joint.parent.link.as_str()]]),
                    child: LinkId(tree.new_link[self.link_index[joint.child.link.as_str()]]),
                    origin: isometry(&joint.origin),
                    axis: Unit::try_new(Vector3::from(joint.axis.xyz.0), 0.0)
                        .unwrap_or(Vector3::x_axis()),
                    limits: matches!(kind, JointKind::Revolute | JointKind::Prismatic).then_some(
                        Limits {
                            lower: l.lower,
                            upper: l.upper,
                            velocity: finite_or_zero(l.velocity),
                            effort: finite_or_zero(l.effort),
                        },
                    ),
                    mimic: mimics[j],
                    coordinate: None,
                }
            })
            .collect()
    }
}

/// Numbers the actuated joints in tree order, then resolves every mimic down its chain
/// to one of them; the actuated joints.
fn resolve_coordinates(joints: &mut [Joint]) -> Result<Vec<JointId>, Problem> {
    let mut actuated = Vec::new();
    for (k, joint) in joints.iter_mut().enumerate() {
        if joint.is_actuated() {
            joint.coordinate = Some(Coordinate {
                actuated: actuated.len(),
                multiplier: 1.0,
                offset: 0.0,
            });
            actuated.push(JointId(k as u32));
        }
    }
    if actuated.is_empty() {
        return Err(Problem::NoActuatedJoint);
    }
    for k in 0..joints.len() {
        if joints[k].coordinate.is_some() || joints[k].mimic.is_none() {
            continue;
        }
        // Follow the chain k → source → … to an actuated (or already resolved) joint.
        let mut chain = vec![k];
        let mut at = k;
        let resolved = loop {
            let next = joints[at]
                .mimic
                .expect("only mimics are followed")
                .joint
                .index();
            if let Some(c) = joints[next].coordinate {
                break c;
            }
            if let Some(start) = chain.iter().position(|&c| c == next) {
                let mut names: Vec<String> = chain[start..]
                    .iter()
                    .map(|&c| joints[c].name.clone())
                    .collect();
                names.push(joints[next].name.clone());
                return Err(Problem::MimicCycle { joints: names });
            }
            chain.push(next);
            at = next;
        };
        // Compose from the resolved end back to k: q_c = m·q_next + o.
        let mut c = resolved;
        for &j in chain.iter().rev() {
            let m = joints[j].mimic.expect("a mimic");
            c = Coordinate {
                actuated: c.actuated,
                multiplier: m.multiplier * c.multiplier,
                offset: m.multiplier * c.offset + m.offset,
            };
            joints[j].coordinate = Some(c);
        }
    }
    Ok(actuated)
}
