//! The crate's error types.

use crate::ParamError;
use std::path::PathBuf;
use stragen_groups::NormalizationError;
use stragen_groups::fsio::WriteError;

/// Everything that can go wrong when building, training or pruning a map.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapError {
    /// A parameter was rejected.
    #[error(transparent)]
    Params(#[from] ParamError),
    /// The data could not be normalized (empty, ragged, not finite).
    #[error(transparent)]
    Normalization(#[from] NormalizationError),
    /// Two things that must have one dimension do not.
    #[error("{what} has dimension {got}, expected {expected}")]
    DimensionMismatch {
        /// What was compared.
        what: &'static str,
        /// The dimension expected.
        expected: usize,
        /// The dimension found.
        got: usize,
    },
    /// The data's layout is not the map's.
    #[error("the data's layout differs from the map's")]
    LayoutMismatch,
    /// The caller stopped training ([`crate::train_with_control`]).
    #[error("training interrupted after {iterations} iterations")]
    Interrupted {
        /// Iterations done.
        iterations: u64,
    },
    /// A sample holds a NaN or an infinity.
    #[error("the sample's column {column} is not a finite number")]
    SampleNotFinite {
        /// The column (0-based).
        column: usize,
    },
    /// A row normalizes to a value that is not finite or beyond
    /// [`crate::MAX_NORMALIZED`]: far outside the range the normalization knows.
    #[error(
        "row {row}, column `{column}`: normalized value {value:e} is outside every range the map can measure (|v| ≤ 1e100)"
    )]
    OutOfRange {
        /// Row (0-based).
        row: usize,
        /// The column.
        column: String,
        /// The normalized value.
        value: f64,
    },
    /// A pair of nodes given as an edge is not one.
    #[error("{a}–{b} is not an edge of the map")]
    UnknownEdge {
        /// One end.
        a: crate::NodeId,
        /// The other end.
        b: crate::NodeId,
    },
    /// The operation needs more nodes than the map has.
    #[error("the map has {nodes} nodes, {needed} needed")]
    TooFewNodes {
        /// Nodes in the map.
        nodes: usize,
        /// Nodes needed.
        needed: usize,
    },
    /// A row index beyond the data set (validation draws given by a caller).
    #[error("row {row} is beyond the data set's {rows} rows")]
    RowOutOfRange {
        /// The index given.
        row: usize,
        /// The data set's rows.
        rows: usize,
    },

    /// No two samples differ, so the map cannot start.
    #[error("all {0} samples are equal: the map needs two different samples to start")]
    AllSamplesEqual(usize),
    /// A map's parts break its invariants ([`crate::Map::from_parts`]).
    #[error("the map's parts are inconsistent: {0}")]
    Inconsistent(#[from] Inconsistency),
    /// A map file could not be read.
    #[error(transparent)]
    File(#[from] MapFileError),
    /// A map file could not be written (the previous file is intact).
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// Why a map file could not be read. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum MapFileError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The file does not start with the map magic number.
    #[error("{} is not a STRAGEN map file (wrong magic number)", path.display())]
    NotAMapFile {
        /// The file.
        path: PathBuf,
    },
    /// The file was written by a newer format version.
    #[error("{} has map format version {found}; this build reads versions up to {supported}", path.display())]
    NewerVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Newest version this build reads.
        supported: u32,
    },
    /// The file is shorter than its header says.
    #[error("{} is truncated: {found} bytes of payload, the header says {expected}", path.display())]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Payload bytes announced.
        expected: u64,
        /// Payload bytes present.
        found: u64,
    },
    /// The content is damaged: checksum mismatch, undecodable payload, or a map that
    /// breaks its own invariants.
    #[error("{} is corrupted: {reason}", path.display())]
    Corrupted {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        reason: Corruption,
    },
    /// The header announces more than this build will load.
    #[error("{} announces {size} bytes of payload, more than the {limit}-byte limit", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Bytes announced.
        size: u64,
        /// The limit.
        limit: u64,
    },
}

impl MapFileError {
    /// The file the error is about (every variant names one).
    pub fn path(&self) -> Option<&std::path::Path> {
        match self {
            MapFileError::Io { path, .. }
            | MapFileError::NotAMapFile { path }
            | MapFileError::NewerVersion { path, .. }
            | MapFileError::Truncated { path, .. }
            | MapFileError::Corrupted { path, .. }
            | MapFileError::TooLarge { path, .. } => Some(path),
        }
    }
}

/// How a map file's content is damaged.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Corruption {
    /// The header's format version is 0 (never written).
    #[error("format version 0")]
    VersionZero,
    /// The payload's CRC-32 is not the header's.
    #[error("checksum mismatch")]
    Checksum,
    /// The payload is not a map's encoding.
    #[error("undecodable payload: {0}")]
    Undecodable(String),
    /// Bytes after the encoded map.
    #[error("trailing bytes in the payload")]
    TrailingBytes,
    /// More payload bytes than the header announces.
    #[error("{found} payload bytes, the header announces {announced}")]
    LengthMismatch {
        /// Bytes present.
        found: u64,
        /// Bytes announced.
        announced: u64,
    },
    /// The decoded map breaks one of its invariants.
    #[error(transparent)]
    Inconsistent(#[from] Inconsistency),
}

/// An invariant that the parts of a map break ([`crate::Map::from_parts`], map files).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Inconsistency {
    /// The layout is invalid.
    #[error("invalid layout: {0}")]
    Layout(#[from] stragen_groups::LayoutError),
    /// The layout's robot record is not a record.
    #[error("the robot record is unreadable: {0}")]
    RobotRecord(String),
    /// The stored dimension is not the layout's.
    #[error("dimension {dim} but the layout has {columns} columns")]
    Dimension {
        /// Stored.
        dim: usize,
        /// The layout's.
        columns: usize,
    },
    /// The normalization has another number of columns than the layout.
    #[error("normalization of {got} columns for {dim}")]
    NormalizationColumns {
        /// The normalization's.
        got: usize,
        /// The layout's.
        dim: usize,
    },
    /// The normalization's bounds are not finite and ordered.
    #[error("normalization bounds: {0}")]
    Normalization(#[from] NormalizationError),
    /// The parameters are invalid for the layout.
    #[error("invalid parameters: {0}")]
    Params(#[from] ParamError),
    /// The weights are not a whole number of nodes.
    #[error("{len} weights are not a whole number of nodes of {dim}")]
    RaggedWeights {
        /// Weights given.
        len: usize,
        /// Values per node.
        dim: usize,
    },
    /// A weight is NaN or infinite.
    #[error("node {node}'s column {column}: the weight is not finite")]
    WeightNotFinite {
        /// The node.
        node: usize,
        /// The column.
        column: usize,
    },
    /// An edge names a node that does not exist, or itself.
    #[error("edge ({a}, {b}) is not between two of the {nodes} nodes in order")]
    EdgeOutOfRange {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
        /// Nodes in the map.
        nodes: usize,
    },
    /// An edge is listed twice.
    #[error("edge ({a}, {b}) appears twice")]
    DuplicateEdge {
        /// One end.
        a: u32,
        /// The other end.
        b: u32,
    },
    /// The firing counts are not one per node.
    #[error("{got} firing counts for {nodes} nodes (weights)")]
    FiringCounts {
        /// Counts given.
        got: usize,
        /// Nodes.
        nodes: usize,
    },
    /// The pruning report names another number of nodes.
    #[error("pruning report lists {got} nodes for {nodes}")]
    PruneReportNodes {
        /// Nodes listed.
        got: usize,
        /// Nodes.
        nodes: usize,
    },
}
