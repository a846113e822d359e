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
    /// The joint and link names make an invalid layout (two columns of one name).
    #[error("the data set's columns: {0}")]
    Layout(#[from] stragen_groups::LayoutError),
    /// A data-set output could not be written (the old file, if any, is untouched).
    #[error(transparent)]
    Write(#[from] stragen_groups::fsio::WriteError),
}
