//! The crate's error types.

use std::path::PathBuf;

/// What is wrong with a robot description. Every variant names the element (link or
/// joint) and, where the URDF text is at hand, the line it starts on (1-based; 0 when
/// it could not be located).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Problem {
    /// The text is not a URDF that urdf-rs can read.
    #[error("not a readable URDF: {message}")]
    Xml {
        /// What the XML reader said.
        message: String,
    },
    /// The text is not well-formed XML, or not one `<robot>` document, or nests deeper
    /// than [`crate::MAX_XML_DEPTH`].
    #[error("line {line}: not a readable URDF: {message}")]
    XmlAt {
        /// What is wrong.
        message: String,
        /// Where.
        line: usize,
    },
    /// More links, joints or elements than the reader takes.
    #[error("line {line}: more {what} than the limit of {limit}")]
    TooMany {
        /// Links, joints, or URDF elements.
        what: &'static str,
        /// The limit.
        limit: usize,
        /// Line of the first one over it.
        line: usize,
    },
    /// An element lacks an attribute the URDF specification requires.
    #[error("line {line}: <{element}> needs the attribute `{attribute}`")]
    MissingAttribute {
        /// The element.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// Its line.
        line: usize,
    },
    /// A `<collision>`'s `<geometry>` holds no URDF shape (a `<visual>`'s is skipped).
    #[error("line {line}: not a readable URDF: <geometry> {}, not a URDF shape (box, cylinder, capsule, sphere or mesh); a collision shape cannot be left out", found.as_ref().map_or_else(|| "holds no shape".to_owned(), |f| format!("holds <{f}>")))]
    NoShape {
        /// The element it holds instead, if any.
        found: Option<String>,
        /// The line of the `<geometry>`.
        line: usize,
    },
    /// An attribute that holds numbers holds something else, or another count.
    #[error("line {line}: <{element} {attribute}=\"{value}\">: expected {expected} number(s)")]
    BadNumbers {
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// Its value (at most 80 characters).
        value: String,
        /// How many numbers it holds.
        expected: usize,
        /// Its line.
        line: usize,
    },
    /// A revolute or prismatic joint without `<limit>` (the URDF specification requires
    /// one; Pinocchio and urdfdom refuse it too).
    #[error(
        "line {line}: joint `{joint}` is {kind} but has no <limit> (required for revolute and prismatic joints; use type=\"continuous\" for a joint without limits)"
    )]
    NoLimit {
        /// The joint.
        joint: String,
        /// `revolute` or `prismatic`.
        kind: &'static str,
        /// Its line.
        line: usize,
    },
    /// The robot has no `<link>`.
    #[error("the robot has no <link>")]
    NoLinks,
    /// Two links with one name.
    #[error("line {line}: link `{link}` is defined twice")]
    DuplicateLink {
        /// The name.
        link: String,
        /// Line of the second definition.
        line: usize,
    },
    /// Two joints with one name.
    #[error("line {line}: joint `{joint}` is defined twice")]
    DuplicateJoint {
        /// The name.
        joint: String,
        /// Line of the second definition.
        line: usize,
    },
    /// A joint's parent or child is not a link of the robot.
    #[error("line {line}: joint `{joint}`: its {role} link `{link}` does not exist")]
    MissingLink {
        /// The joint.
        joint: String,
        /// `parent` or `child`.
        role: &'static str,
        /// The link it names.
        link: String,
        /// Line of the joint.
        line: usize,
    },
    /// A link is the child of two joints (a closed loop: URDF describes trees).
    #[error("line {line}: link `{link}` is the child of two joints, `{first}` and `{second}`")]
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second one.
        second: String,
        /// Line of the second joint.
        line: usize,
    },
    /// More than one link has no parent joint.
    #[error("line {line}: link `{}` is a second root: the robot has {} root links (links that are no joint's child): {}; a URDF has one", roots[1], roots.len(), first_few(roots))]
    SeveralRoots {
        /// The parentless links (at least two).
        roots: Vec<String>,
        /// Line of the second one.
        line: usize,
    },
    /// The joints form a cycle (every link has a parent, or a set of links is cut off
    /// from the root in a loop).
    #[error("the joints form a cycle through link `{link}`")]
    Cycle {
        /// A link on the cycle.
        link: String,
    },
    /// A joint type the model does not support (the base is fixed).
    #[error(
        "line {line}: joint `{joint}` is of type `{kind}`; supported: fixed, revolute, continuous, prismatic"
    )]
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type (`floating`, `planar`, `spherical`).
        kind: &'static str,
        /// Line of the joint.
        line: usize,
    },
    /// A joint's axis is zero.
    #[error("line {line}: joint `{joint}`: the axis is zero")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// Line of the joint.
        line: usize,
    },
    /// A `<mimic>` names a joint that does not exist.
    #[error("line {line}: joint `{joint}` mimics `{source_joint}`, which does not exist")]
    MimicMissing {
        /// The mimicking joint.
        joint: String,
        /// The joint it names.
        source_joint: String,
        /// Line of the mimicking joint.
        line: usize,
    },
    /// A `<mimic>` names a fixed joint, which cannot move.
    #[error("line {line}: joint `{joint}` mimics `{source_joint}`, a fixed joint")]
    MimicOfFixed {
        /// The mimicking joint.
        joint: String,
        /// The fixed joint it names.
        source_joint: String,
        /// Line of the mimicking joint.
        line: usize,
    },
    /// Mimics that mimic each other in a loop.
    #[error("the mimics form a cycle: {}", joints.join(" → "))]
    MimicCycle {
        /// The joints of the cycle, each mimicking the next.
        joints: Vec<String>,
    },
    /// A number that is NaN or infinite.
    #[error("line {line}: {element}: {field} is {value}, not a finite number")]
    NotFinite {
        /// `joint `j1`` or `link `l1``.
        element: String,
        /// The attribute, e.g. `<origin xyz>`.
        field: &'static str,
        /// The value read.
        value: f64,
        /// Line of the element.
        line: usize,
    },
    /// A joint's lower limit is above its upper limit.
    #[error("line {line}: joint `{joint}`: lower limit {lower} > upper limit {upper}")]
    LimitsReversed {
        /// The joint.
        joint: String,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
        /// Line of the joint.
        line: usize,
    },
    /// A link's mass is negative.
    #[error("line {line}: link `{link}`: mass {mass} is negative")]
    NegativeMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
        /// Line of the link.
        line: usize,
    },
    /// A `<visual>`'s geometry has a negative size.
    #[error("line {line}: link `{link}`: {field} {value} is negative")]
    NegativeSize {
        /// The link.
        link: String,
        /// The attribute (`<box size>`, `<cylinder radius>`, …).
        field: &'static str,
        /// The value.
        value: f64,
        /// Line of the link.
        line: usize,
    },
    /// No joint can move on its own.
    #[error("the robot has no actuated joint (a movable joint that is not a mimic)")]
    NoActuatedJoint,
}

/// Everything that can go wrong when loading a robot, evaluating it or making a data
/// set from it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The file is larger than [`crate::MAX_URDF_BYTES`].
    #[error("{}: larger than the limit of {limit} bytes for a URDF", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit.
        limit: u64,
    },
    /// The description is invalid.
    #[error("{origin}: {problem}")]
    Invalid {
        /// The file's path, or `<string>` for text given directly.
        origin: String,
        /// What is wrong.
        problem: Problem,
    },
    /// A link name that the robot does not have (e.g. a `--tip`).
    #[error("the robot has no link `{name}`")]
    UnknownLink {
        /// The name asked for.
        name: String,
    },
    /// A joint name that the robot does not have.
    #[error("the robot has no joint `{name}`")]
    UnknownJoint {
        /// The name asked for.
        name: String,
    },
    /// Named columns without one for an actuated joint.
    #[error("no column named as the actuated joint `{joint}` (columns: {})", columns.join(", "))]
    MissingColumn {
        /// The actuated joint.
        joint: String,
        /// The columns there are.
        columns: Vec<String>,
    },
    /// A vector of the wrong length.
    #[error("{what} has {got} values, the robot needs {expected}")]
    WrongLength {
        /// Which vector.
        what: &'static str,
        /// Length expected.
        expected: usize,
        /// Length given.
        got: usize,
    },
    /// An input value is NaN or infinite.
    #[error("{what}[{index}] is {value}, not a finite number")]
    NotFiniteInput {
        /// Which vector.
        what: &'static str,
        /// The position in it.
        index: usize,
        /// The value.
        value: f64,
    },
}

/// The first five names, and how many more.
fn first_few(names: &[String]) -> String {
    let shown: Vec<&str> = names.iter().take(5).map(String::as_str).collect();
    if names.len() > 5 {
        format!("{} and {} more", shown.join(", "), names.len() - 5)
    } else {
        shown.join(", ")
    }
}
