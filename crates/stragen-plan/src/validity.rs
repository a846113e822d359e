//! Which rows and straight segments a plan may use: [`Validity`], what a robot crate
//! implements to keep plans out of collision (OMPL's `StateValidityChecker` and
//! `MotionValidator` in one), and the planner's prepared view of a map under it.
//!
//! With a validity, a [`Planner`](crate::Planner) checks once, in parallel, every node
//! (its row as the planner would plan it) and every map edge (the straight segment
//! between two valid nodes' rows), and searches a copy of the map that keeps only the
//! valid nodes' valid edges — diffusion, optimal and roadmap planners alike. Roadmap
//! edges are checked when the roadmap is first used. The ends, their joins to nodes and
//! every other segment between consecutive rows of the trajectory (a roadmap's or a
//! shortcut's samples) are checked before it is returned.

use crate::ModelError;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Why a row or segment is refused.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Blocked {
    /// Where along a segment (fraction from its first row, 0 for a row).
    pub at: f64,
    /// What blocks it, for counting (`panda_link2 × panda_link6`).
    pub by: String,
    /// The whole reason (`panda_link2 and panda_link6 overlap by 3.10 mm`).
    pub reason: String,
}

impl fmt::Display for Blocked {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.reason)
    }
}

/// A test of rows and of the straight segments between rows (physical units, the map
/// layout's columns, as a planner plans them: with a robot model, joint columns inside
/// their limits and the computed columns the model's).
pub trait Validity: fmt::Debug + Send + Sync {
    /// What it checks, for messages (`collisions`).
    fn name(&self) -> &str;
    /// `None` when the row is valid.
    ///
    /// # Errors
    /// A row the test cannot judge.
    fn row(&self, row: &[f64]) -> Result<Option<Blocked>, ModelError>;
    /// `None` when every row of the straight segment from `from` to `to` (the joint
    /// columns interpolated) is valid, ends included, to the test's own guarantee.
    ///
    /// # Errors
    /// A row the test cannot judge.
    fn segment(&self, from: &[f64], to: &[f64]) -> Result<Option<Blocked>, ModelError>;
}

/// What blocked a map's nodes and edges: each cause with how many it blocked, most
/// first.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BlockedSummary {
    /// Nodes whose row is invalid.
    pub nodes: usize,
    /// Edges between valid nodes whose segment is invalid.
    pub edges: usize,
    /// Nodes of the map.
    pub of_nodes: usize,
    /// Edges of the map.
    pub of_edges: usize,
    /// `(cause, count)`, most first.
    pub causes: Vec<(String, usize)>,
}

impl BlockedSummary {
    /// Adds these to the causes' counts.
    pub(crate) fn count<'a>(&mut self, blocked: impl IntoIterator<Item = &'a Blocked>) {
        let mut counts: std::collections::BTreeMap<String, usize> = self.causes.drain(..).collect();
        for b in blocked {
            *counts.entry(b.by.clone()).or_insert(0) += 1;
        }
        self.causes = counts.into_iter().collect();
        self.causes
            .sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    }

    /// The three commonest causes, as text.
    pub fn commonest(&self) -> String {
        if self.causes.is_empty() {
            return "nothing".to_owned();
        }
        self.causes
            .iter()
            .take(3)
            .map(|(c, n)| format!("{c} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl fmt::Display for BlockedSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} of {} nodes and {} of {} edges blocked, most by {}",
            self.nodes,
            self.of_nodes,
            self.edges,
            self.of_edges,
            self.commonest()
        )
    }
}
