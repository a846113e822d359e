//! The crate's error type.

use kanguera_model::ModelError;
use stragen_groups::fsio::WriteError;

/// Everything that can go wrong when specifying or writing a data set.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// A layout's robot record is not the hand's.
    #[error("the robot record: {problem}")]
    RobotRecord {
        /// What is wrong.
        problem: String,
    },
    /// L = 0.
    #[error("the number of samples must be at least 1, got 0")]
    ZeroSamples,
    /// Fewer samples than the mode needs.
    #[error("mode `{mode}` needs at least {min} samples, got {got}")]
    TooFewSamples {
        /// The mode.
        mode: &'static str,
        /// Its minimum.
        min: u64,
        /// Samples asked for.
        got: u64,
    },
    /// A mode name that is not one of the four.
    #[error(
        "unknown mode `{given}`; expected one of: sequential, parallel, independent, workspace"
    )]
    UnknownMode {
        /// The name given.
        given: String,
    },
    /// A parameter is NaN or infinite.
    #[error("{what} must be finite, got {value}")]
    NotFinite {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A parameter is out of range.
    #[error("{what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// Which parameter.
        what: &'static str,
        /// The value given.
        value: f64,
        /// Why.
        reason: &'static str,
    },
    /// The digit order of the sequential mode is not a permutation of A..E.
    #[error("the digit order must name each of A..E once, got {given}")]
    InvalidOrder {
        /// The order given.
        given: String,
    },
    /// A pose is outside the hand's limits, or the hand model rejected an input.
    #[error("{context}: {source}")]
    Model {
        /// What was being done.
        context: String,
        /// The model's error.
        #[source]
        source: ModelError,
    },
    /// Rows that lack one of the hand's joint-angle columns.
    #[error("no column `{name}` (the hand's joint angles are `A.theta1` … `E.theta4`)")]
    MissingColumn {
        /// The column looked for.
        name: String,
    },
    /// A row of another width than its column names.
    #[error("row {row} has {got} values for {expected} columns")]
    RowWidth {
        /// The row (0-based).
        row: usize,
        /// Columns named.
        expected: usize,
        /// Values in the row.
        got: usize,
    },
    /// An output file could not be written (no partial file is left).
    #[error(transparent)]
    Write(#[from] WriteError),
}
