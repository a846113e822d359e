//! Statistics of a training run.

use serde::{Deserialize, Serialize};

/// Counts at the end of one Motor Babbling epoch of training.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct EpochStats {
    /// Epoch number, from 1.
    pub epoch: u64,
    /// Iteration at which the epoch ended.
    pub end_iteration: u64,
    /// Nodes then.
    pub nodes: u64,
    /// Edges then.
    pub edges: u64,
    /// Insertions during the epoch.
    pub insertions: u64,
}

/// Nodes and edges at one iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct HistoryPoint {
    /// Iteration t (0 = the two initial nodes).
    pub iteration: u64,
    /// Nodes.
    pub nodes: u64,
    /// Edges.
    pub edges: u64,
}

/// What training did.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrainStats {
    /// Iterations run (t_max).
    pub iterations: u64,
    /// Steps that inserted a node.
    pub insertions: u64,
    /// Steps that moved the winner.
    pub moves: u64,
    /// Per-epoch counts.
    pub epochs: Vec<EpochStats>,
    /// Nodes and edges every [`TrainStats::history_step`] iterations, and at the end.
    pub history: Vec<HistoryPoint>,
    /// Iterations between two history points.
    pub history_step: u64,
}
