//! The crate's error type.

/// What can go wrong making a data set from a robot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// The robot's model refused a name or an input (a tip that is not a link).
    #[error(transparent)]
    Model(#[from] urdf_model::UrdfError),
    /// A data-set parameter is out of range.
    #[error("{what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The parameter.
        what: &'static str,
        /// The value given.
        value: String,
        /// Why.
        reason: &'static str,
    },
    /// The joints chosen to vary or be held ([`crate::Joints`]) do not fit the robot.
    #[error("{problem}")]
    Joints {
        /// The option the wrong name or value came from: `joints`, `chain` or `hold`.
        option: &'static str,
        /// What is wrong, naming the joint or link.
        problem: String,
    },
    /// The joint and link names make an invalid layout (two columns of one name).
    #[error("the data set's columns: {0}")]
    Layout(#[from] stragen_groups::LayoutError),
    /// A layout's robot record is not a URDF robot's.
    #[error("the robot record: {problem}")]
    RobotRecord {
        /// What is wrong.
        problem: String,
    },
    /// The robot's URDF is not where the record (or the option) says.
    #[error("{}: cannot read the robot's URDF ({source}){}", path.display(), if *given { "" } else { "; the map records this file: give the robot's URDF with --urdf (Python: urdf=)" })]
    RobotFileMissing {
        /// The file.
        path: std::path::PathBuf,
        /// Whether it was given (else recorded).
        given: bool,
        /// Why.
        source: std::io::Error,
    },
    /// The robot's URDF is not the one the data set was made from.
    #[error("{}: not the URDF the data set was made from (SHA-256 {found}, recorded {recorded})", path.display())]
    RobotFileChanged {
        /// The file.
        path: std::path::PathBuf,
        /// The recorded hash.
        recorded: String,
        /// The file's.
        found: String,
    },
    /// Too few collision-free rows among those drawn.
    #[error(
        "only {free} of {drawn} rows drawn are free of collisions, {wanted} wanted: the robot is (almost) always in collision; check its allowed pairs (--srdf) and meshes"
    )]
    TooFewFree {
        /// Free rows found.
        free: u64,
        /// Rows drawn.
        drawn: u64,
        /// Rows wanted.
        wanted: u64,
    },
    /// The collision checker refused (another robot's, or a configuration).
    #[error(transparent)]
    Collision(#[from] robot_collision::CollisionError),
    /// A data-set output could not be written (the old file, if any, is untouched).
    #[error(transparent)]
    Write(#[from] stragen_groups::fsio::WriteError),
}
