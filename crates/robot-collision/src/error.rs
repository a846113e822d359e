//! The crate's one error type.

use std::path::PathBuf;

/// What went wrong reading collision geometry, an SRDF, a scene, or checking a
/// configuration.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A `<collision>` mesh that is not found.
    #[error(
        "{urdf}:{line}: link `{link}`: collision mesh `{filename}` not found (tried {}); give the folder holding its package with --package-path",
        tried.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
    )]
    MeshMissing {
        /// The URDF.
        urdf: PathBuf,
        /// The line of the `<collision>` element (0 when not known).
        line: usize,
        /// The link.
        link: String,
        /// The filename as the URDF writes it.
        filename: String,
        /// Every path tried.
        tried: Vec<PathBuf>,
    },
    /// A mesh that is found but cannot be read or has no volume.
    #[error("{urdf}:{line}: link `{link}`: collision mesh {}: {problem}", path.display())]
    MeshUnreadable {
        /// The URDF (or scene file) naming the mesh.
        urdf: PathBuf,
        /// The line of the element naming it.
        line: usize,
        /// The link (or obstacle).
        link: String,
        /// The mesh file.
        path: PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// An SRDF that cannot be read or names links the robot does not have.
    #[error("{}:{line}: {problem}", file.display())]
    Srdf {
        /// The file.
        file: PathBuf,
        /// The 1-based line (0 for the file as a whole).
        line: usize,
        /// What is wrong.
        problem: String,
    },
    /// A scene file that cannot be read.
    #[error("{}:{line}: {problem}", file.display())]
    Scene {
        /// The file.
        file: PathBuf,
        /// The 1-based line (0 for the file as a whole).
        line: usize,
        /// What is wrong, naming the field.
        problem: String,
    },
    /// A file that cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// A configuration of the wrong length or with a value that is not finite.
    #[error("{problem}")]
    Configuration {
        /// What is wrong.
        problem: String,
    },
    /// The robot's kinematics refused a configuration.
    #[error(transparent)]
    Urdf(#[from] urdf_model::UrdfError),
    /// Options that do not make sense (a margin that is not positive, …).
    #[error("{problem}")]
    Options {
        /// What is wrong.
        problem: String,
    },
}
