//! The data's own geodesic: the shortest path through the recorded samples, on the
//! graph joining each sample to its k nearest and to every sample within a radius
//! (Euclidean, on chosen columns) — the reference a planner's path is measured against.
//! Babbled samples lie close together along the motion, so the k nearest alone only
//! join a sample to its own stretch of motion; the radius (the map's threshold distance)
//! also joins the stretches that pass near each other. Dijkstra is petgraph's (A* with a
//! zero heuristic, which returns the path), independent of the planners measured.

use petgraph::graph::{NodeIndex, UnGraph};
use rayon::prelude::*;
use std::ops::Range;

/// The graph of recorded rows joining each to its `k` nearest and to all within
/// `radius`, measured on some columns.
pub(crate) struct SampleGraph {
    graph: UnGraph<(), f64>,
    ids: Vec<NodeIndex>,
}

impl SampleGraph {
    /// Joins each of `rows` to its `k` nearest on `columns` and to every row within
    /// `radius` (Euclidean).
    ///
    /// O(L²·D) for the neighbours (an exact scan on all cores).
    pub(crate) fn new(
        rows: &[Vec<f64>],
        columns: Range<usize>,
        k: usize,
        radius: f64,
    ) -> SampleGraph {
        let dist = |a: &[f64], b: &[f64]| {
            a[columns.clone()]
                .iter()
                .zip(&b[columns.clone()])
                .map(|(x, y)| (x - y) * (x - y))
                .sum::<f64>()
                .sqrt()
        };
        let near: Vec<Vec<(usize, f64)>> = (0..rows.len())
            .into_par_iter()
            .map(|i| {
                let mut all: Vec<(usize, f64)> = (0..rows.len())
                    .filter(|&j| j != i)
                    .map(|j| (j, dist(&rows[i], &rows[j])))
                    .collect();
                let k = k.min(all.len());
                if k > 0 && all.len() > k {
                    all.select_nth_unstable_by(k - 1, |a, b| {
                        a.1.total_cmp(&b.1).then(a.0.cmp(&b.0))
                    });
                }
                let mut kept: Vec<(usize, f64)> = all[..k].to_vec();
                kept.extend(all[k..].iter().filter(|&&(_, d)| d <= radius));
                kept
            })
            .collect();
        let mut graph = UnGraph::<(), f64>::with_capacity(rows.len(), rows.len() * k);
        let ids: Vec<NodeIndex> = (0..rows.len()).map(|_| graph.add_node(())).collect();
        for (i, list) in near.iter().enumerate() {
            for &(j, d) in list {
                graph.add_edge(ids[i], ids[j], d);
            }
        }
        SampleGraph { graph, ids }
    }

    /// The shortest path from row `from` to row `to`: its row indices and its length;
    /// `None` if the graph does not join them. O(L·k log L).
    pub(crate) fn path(&self, from: usize, to: usize) -> Option<(Vec<usize>, f64)> {
        let target = self.ids[to];
        let (length, path) = petgraph::algo::astar(
            &self.graph,
            self.ids[from],
            |n| n == target,
            |e| *e.weight(),
            |_| 0.0,
        )?;
        Some((path.into_iter().map(NodeIndex::index).collect(), length))
    }
}
