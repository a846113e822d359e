//! The immutable description of a robot: links, joints, and the actuated coordinates.
//!
//! # Conventions
//! * Frames: every link has a frame; a joint's frame is its parent link's frame moved by
//!   the joint's `<origin>` (translation xyz, then the fixed-axis rotation
//!   R = Rz(yaw)·Ry(pitch)·Rx(roll), as in URDF); the child link's frame is the joint's
//!   frame turned about (revolute, continuous) or slid along (prismatic) the joint's
//!   unit axis by the joint's position. Poses are given in the root link's frame.
//! * Units: SI — m, rad, kg, kg·m², N, N·m.
//! * Coordinates: the **actuated** joints are the movable joints that are not mimics,
//!   in depth-first order of the tree (children in document order). A mimic joint's
//!   position is `multiplier·q_source + offset`, chains of mimics resolved down to one
//!   actuated joint.
//! * Signs: a positive joint position turns the child counter-clockwise about the axis
//!   (right-hand rule) or slides it along the axis; a torque is positive when it acts
//!   towards increasing position.

use nalgebra::{Isometry3, Matrix3, Point3, Unit, Vector3};

/// A link, by its index in [`Model::links`]: 0 is the root, and every link comes after
/// its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LinkId(pub(crate) u32);

impl LinkId {
    /// The root link.
    pub const ROOT: LinkId = LinkId(0);

    /// The index in [`Model::links`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A joint, by its index in [`Model::joints`]. Joint `k` is the parent joint of link
/// `k + 1`, so joints too come in tree order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct JointId(pub(crate) u32);

impl JointId {
    /// The index in [`Model::joints`].
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The link this joint moves.
    pub fn child(self) -> LinkId {
        LinkId(self.0 + 1)
    }
}

/// How a joint moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum JointKind {
    /// Rigid.
    Fixed,
    /// A rotation about the axis, between limits (rad).
    Revolute,
    /// A rotation about the axis without limits (rad).
    Continuous,
    /// A translation along the axis, between limits (m).
    Prismatic,
}

impl JointKind {
    /// Whether the joint has a position.
    pub fn is_movable(self) -> bool {
        self != JointKind::Fixed
    }

    /// The URDF name of the type.
    pub fn name(self) -> &'static str {
        match self {
            JointKind::Fixed => "fixed",
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
        }
    }

    /// The unit of the joint's position (`rad` or `m`).
    pub fn position_unit(self) -> &'static str {
        if self == JointKind::Prismatic {
            "m"
        } else {
            "rad"
        }
    }

    /// The unit of the joint's generalized force (`N·m` or `N`).
    pub fn torque_unit(self) -> &'static str {
        if self == JointKind::Prismatic {
            "N"
        } else {
            "N·m"
        }
    }
}

/// A joint's `<limit>`: position range, velocity and effort.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Lowest position (rad or m).
    pub lower: f64,
    /// Highest position.
    pub upper: f64,
    /// Largest speed (rad/s or m/s); 0 when the URDF gives none.
    pub velocity: f64,
    /// Largest effort (N·m or N); 0 when the URDF gives none.
    pub effort: f64,
}

impl Limits {
    /// The position `lower + s·(upper − lower)` for s in [0, 1]: exactly `lower` at 0,
    /// exactly `upper` at 1, never outside the limits.
    pub fn lerp(&self, s: f64) -> f64 {
        if s >= 1.0 {
            self.upper
        } else {
            (self.lower + s * (self.upper - self.lower)).clamp(self.lower, self.upper)
        }
    }
}

/// How a movable joint's position follows the actuated coordinates:
/// `q_joint = multiplier·q[actuated] + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coordinate {
    /// Index of the actuated coordinate (in [`Model::actuated`]).
    pub actuated: usize,
    /// 1 for an actuated joint; the product of the multipliers along a mimic chain.
    pub multiplier: f64,
    /// 0 for an actuated joint; the composed offsets along a mimic chain.
    pub offset: f64,
}

/// Mass properties of a link, in the link's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass, kg (0 for a link without a body).
    pub mass: f64,
    /// Centre of mass in the link frame, m.
    pub com: Point3<f64>,
    /// Rotational inertia about the centre of mass, in the link frame's axes, kg·m²
    /// (the URDF's `<inertia>` turned by the `<inertial>` origin's rotation).
    pub inertia: Matrix3<f64>,
}

/// A body of the tree.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// Mass properties.
    pub inertial: Inertial,
    /// The joints whose parent this link is, in document order.
    pub children: Vec<JointId>,
    /// Its `<visual>` shapes, in document order (drawn by viewers; no effect on
    /// kinematics or statics).
    pub visuals: Vec<Visual>,
    /// Its `<collision>` shapes, in document order (read by collision checkers; no
    /// effect on kinematics or statics).
    pub collisions: Vec<Collision>,
}

/// A link's shape for collision checking: a `<collision>` element.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// The shape's frame in the link's frame (`<origin>`).
    pub origin: Isometry3<f64>,
    /// The shape, in its own frame.
    pub geometry: Geometry,
    /// The 1-based line of the `<collision>` element in the URDF (0 when not found).
    pub line: usize,
}

/// A shape drawn for a link: a `<visual>` element.
#[derive(Debug, Clone, PartialEq)]
pub struct Visual {
    /// The shape's frame in the link's frame (`<origin>`).
    pub origin: Isometry3<f64>,
    /// The shape, in its own frame.
    pub geometry: Geometry,
    /// Its colour, red, green, blue, alpha in [0, 1]: the `<material>`'s `<color>`, or
    /// that of the robot-level `<material>` of that name; `None` without either.
    pub rgba: Option<[f64; 4]>,
}

/// A `<visual>`'s or `<collision>`'s `<geometry>`, in metres (URDF conventions: a box centred on its
/// frame; a cylinder or capsule along its frame's z axis, centred; a sphere centred).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Geometry {
    /// A box of edge lengths x, y, z.
    Box {
        /// Edge lengths, m.
        size: Vector3<f64>,
    },
    /// A cylinder.
    Cylinder {
        /// Radius, m.
        radius: f64,
        /// Length along z, m.
        length: f64,
    },
    /// A capsule: a cylinder with hemispherical ends.
    Capsule {
        /// Radius, m.
        radius: f64,
        /// Length of the cylindrical part along z, m.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius, m.
        radius: f64,
    },
    /// A mesh file, not read here.
    Mesh {
        /// The file as written (`package://…`, `file://…` or a path).
        filename: String,
        /// Scale per axis (1, 1, 1 when not given).
        scale: Vector3<f64>,
    },
}

/// A joint between two links.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// The link it is attached to.
    pub parent: LinkId,
    /// The link it moves.
    pub child: LinkId,
    /// The joint frame in the parent link's frame (`<origin>`).
    pub origin: Isometry3<f64>,
    /// The unit axis in the joint frame (`<axis>`, normalized).
    pub axis: Unit<Vector3<f64>>,
    /// Position limits, for revolute and prismatic joints.
    pub limits: Option<Limits>,
    /// The `<mimic>` of a movable joint (ignored on a fixed one).
    pub mimic: Option<Mimic>,
    /// How its position follows the actuated coordinates (movable joints only).
    pub coordinate: Option<Coordinate>,
}

impl Joint {
    /// Whether this joint is one of the actuated ones (movable and no mimic).
    pub fn is_actuated(&self) -> bool {
        self.kind.is_movable() && self.mimic.is_none()
    }
}

/// A `<mimic>` as written: this joint's position is `multiplier·q_joint + offset`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mimic {
    /// The joint mimicked (itself possibly a mimic).
    pub joint: JointId,
    /// Default 1.
    pub multiplier: f64,
    /// Default 0.
    pub offset: f64,
}

/// A robot: its kinematic tree and mass properties, immutable once built. The
/// positions it is evaluated at, and every buffer, live in a [`crate::Data`].
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) actuated: Vec<JointId>,
    /// Links and joints by name (look-ups in constant time: a robot of 10⁴ links is
    /// looked up once per link when a viewer or a data set is made).
    pub(crate) names: Names,
}

/// A model's links and joints by name.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Names {
    links: std::collections::HashMap<String, LinkId>,
    joints: std::collections::HashMap<String, JointId>,
}

impl Names {
    /// The index of `links` and `joints` (names are unique: the parser refuses twice).
    pub(crate) fn new(links: &[Link], joints: &[Joint]) -> Names {
        Names {
            links: links
                .iter()
                .enumerate()
                .map(|(i, l)| (l.name.clone(), LinkId(i as u32)))
                .collect(),
            joints: joints
                .iter()
                .enumerate()
                .map(|(i, j)| (j.name.clone(), JointId(i as u32)))
                .collect(),
        }
    }
}

impl Model {
    /// The robot's name (`<robot name>`).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Every link, the root first, each after its parent.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// Every joint; joint `k` moves link `k + 1`.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// A link.
    pub fn link(&self, id: LinkId) -> &Link {
        &self.links[id.index()]
    }

    /// A joint.
    pub fn joint(&self, id: JointId) -> &Joint {
        &self.joints[id.index()]
    }

    /// The joint that moves `link` (none for the root).
    pub fn parent_joint(&self, link: LinkId) -> Option<JointId> {
        link.0.checked_sub(1).map(JointId)
    }

    /// The actuated joints, in coordinate order: `q[k]` is the position of
    /// `actuated()[k]`.
    pub fn actuated(&self) -> &[JointId] {
        &self.actuated
    }

    /// The number of actuated coordinates.
    pub fn dof(&self) -> usize {
        self.actuated.len()
    }

    /// The limits used to sample actuated coordinate `k`: the joint's limits, or
    /// [−π, π] for a continuous joint.
    pub fn sampling_range(&self, k: usize) -> Limits {
        let joint = self.joint(self.actuated[k]);
        joint.limits.unwrap_or(Limits {
            lower: -std::f64::consts::PI,
            upper: std::f64::consts::PI,
            velocity: 0.0,
            effort: 0.0,
        })
    }

    /// The link named `name`.
    pub fn link_id(&self, name: &str) -> Result<LinkId, crate::UrdfError> {
        self.names
            .links
            .get(name)
            .copied()
            .ok_or_else(|| crate::UrdfError::UnknownLink {
                name: name.to_owned(),
            })
    }

    /// The joint named `name`.
    pub fn joint_id(&self, name: &str) -> Result<JointId, crate::UrdfError> {
        self.names
            .joints
            .get(name)
            .copied()
            .ok_or_else(|| crate::UrdfError::UnknownJoint {
                name: name.to_owned(),
            })
    }

    /// The links no joint is attached to (the tree's leaves), in tree order.
    pub fn leaves(&self) -> Vec<LinkId> {
        (0..self.links.len() as u32)
            .map(LinkId)
            .filter(|&l| self.link(l).children.is_empty())
            .collect()
    }

    /// The joints from the root down to `link`, root side first.
    pub fn path(&self, link: LinkId) -> Vec<JointId> {
        let mut path: Vec<JointId> = std::iter::successors(self.parent_joint(link), |&j| {
            self.parent_joint(self.joint(j).parent)
        })
        .collect();
        path.reverse();
        path
    }

    /// Where each actuated coordinate is among named columns (a data set's or a
    /// trajectory's, whose joint columns are named as the joints): `index[k]` is the
    /// column of `actuated()[k]`.
    ///
    /// # Errors
    /// [`crate::UrdfError::MissingColumn`] naming the first actuated joint without a
    /// column.
    pub fn actuated_columns<S: AsRef<str>>(
        &self,
        columns: &[S],
    ) -> Result<Vec<usize>, crate::UrdfError> {
        // First column of each name (a column named twice is found at its first).
        let mut by_name: std::collections::HashMap<&str, usize> =
            std::collections::HashMap::with_capacity(columns.len());
        for (k, c) in columns.iter().enumerate() {
            by_name.entry(c.as_ref()).or_insert(k);
        }
        self.actuated
            .iter()
            .map(|&j| {
                let name = &self.joint(j).name;
                by_name
                    .get(name.as_str())
                    .copied()
                    .ok_or_else(|| crate::UrdfError::MissingColumn {
                        joint: name.clone(),
                        columns: columns.iter().map(|c| c.as_ref().to_owned()).collect(),
                    })
            })
            .collect()
    }

    /// The total mass, kg.
    pub fn mass(&self) -> f64 {
        self.links.iter().map(|l| l.inertial.mass).sum()
    }
}
