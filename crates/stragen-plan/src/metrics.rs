//! How good a plan is: its travel in physical and normalized units, its largest step,
//! and the data's own geodesic to measure it against.
//!
//! Free functions over rows (a trajectory's, or any sequence of states), as petgraph's
//! algorithms are: `cargo xtask roadmap`, the pipeline's report and users' own
//! evaluations call the same ones.

use petgraph::graph::{NodeIndex, UnGraph};
use rayon::prelude::*;
use std::ops::Range;
use stragen_groups::GroupId;
use stragen_map::Map;

fn euclidean(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Σ‖Δ‖ over consecutive rows on `columns`, in the rows' own (physical) units.
pub fn travel(rows: &[Vec<f64>], columns: Range<usize>) -> f64 {
    rows.windows(2)
        .map(|w| euclidean(&w[0][columns.clone()], &w[1][columns.clone()]))
        .sum()
}

/// ‖last − first‖ on `columns` (0 for fewer than two rows).
pub fn displacement(rows: &[Vec<f64>], columns: Range<usize>) -> f64 {
    match (rows.first(), rows.last()) {
        (Some(a), Some(b)) => euclidean(&a[columns.clone()], &b[columns]),
        _ => 0.0,
    }
}

/// The steps between consecutive rows on `group`, normalized units (the planners' and
/// the map's own measure).
fn normalized_steps<'a>(
    map: &'a Map,
    rows: &'a [Vec<f64>],
    group: GroupId,
) -> impl Iterator<Item = f64> + 'a {
    let r = map.layout().group(group).range();
    let norm = map.normalization();
    rows.windows(2).map(move |w| {
        r.clone()
            .map(|j| {
                let d = norm.normalize(j, w[1][j]) - norm.normalize(j, w[0][j]);
                d * d
            })
            .sum::<f64>()
            .sqrt()
    })
}

/// The length of a sequence of states (physical units, the map's layout) on `group`,
/// normalized units.
///
/// # Panics
/// If `group` is not of the map's layout.
pub fn normalized_travel(map: &Map, rows: &[Vec<f64>], group: GroupId) -> f64 {
    normalized_steps(map, rows, group).sum()
}

/// The largest step between consecutive rows on `group`, normalized units.
///
/// # Panics
/// If `group` is not of the map's layout.
pub fn largest_normalized_step(map: &Map, rows: &[Vec<f64>], group: GroupId) -> f64 {
    normalized_steps(map, rows, group).fold(0.0, f64::max)
}

/// The rows normalized by the map's normalization.
pub fn normalized_rows(map: &Map, rows: &[Vec<f64>]) -> Vec<Vec<f64>> {
    rows.iter()
        .map(|row| {
            let mut out = vec![0.0; row.len()];
            map.normalization().normalize_row(row, &mut out);
            out
        })
        .collect()
}

/// The data's own geodesic: the shortest path through recorded samples, on the graph
/// joining each sample to its k nearest and to every sample within a radius (Euclidean,
/// on chosen columns) — the reference a planner's path is measured against. Babbled
/// samples lie close together along the motion, so the k nearest alone only join a
/// sample to its own stretch of motion; the radius (the map's threshold distance, say)
/// also joins the stretches that pass near each other. Dijkstra is petgraph's (A* with a
/// zero heuristic, which returns the path), independent of the planners measured.
///
/// # Example
/// ```
/// use stragen_plan::metrics::SampleGraph;
/// let rows: Vec<Vec<f64>> = (0..50).map(|i| vec![f64::from(i) * 0.1]).collect();
/// // Each row joined to its nearest and to every row within 0.15: its two neighbours.
/// let g = SampleGraph::new(&rows, 0..1, 1, 0.15);
/// let (path, length) = g.path(0, 49).unwrap();
/// assert_eq!(path.len(), 50);
/// assert!((length - 4.9).abs() < 1e-9);
/// ```
#[derive(Debug, Clone)]
pub struct SampleGraph {
    graph: UnGraph<(), f64>,
    ids: Vec<NodeIndex>,
}

impl SampleGraph {
    /// Joins each of `rows` to its `k` nearest on `columns` and to every row within
    /// `radius` (Euclidean).
    ///
    /// # Complexity
    /// O(L²·D) for the neighbours (an exact scan on all cores).
    pub fn new(rows: &[Vec<f64>], columns: Range<usize>, k: usize, radius: f64) -> SampleGraph {
        let dist = |a: &[f64], b: &[f64]| euclidean(&a[columns.clone()], &b[columns.clone()]);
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

    /// This graph without the edges whose straight segment leaves `map`'s known set
    /// widened to `tolerance` thresholds (the exact test, [`stragen_map::Known`]):
    /// `rows` are the graph's rows normalized by the map. Its shortest paths are the
    /// samples' geodesics through the known set.
    ///
    /// # Complexity
    /// One exact segment test per edge, on every core.
    pub fn known_only(&self, map: &Map, rows: &[Vec<f64>], tolerance: f64) -> SampleGraph {
        let edges: Vec<(usize, usize, f64)> = self
            .graph
            .edge_indices()
            .filter_map(|e| {
                let (a, b) = self.graph.edge_endpoints(e)?;
                Some((a.index(), b.index(), self.graph[e]))
            })
            .collect();
        let kept: Vec<bool> = edges
            .par_iter()
            .map_init(
                || map.known().with_tolerance(tolerance),
                |known, &(a, b, _)| known.segment_normalized(&rows[a], &rows[b]),
            )
            .collect();
        let mut graph = UnGraph::<(), f64>::with_capacity(self.ids.len(), edges.len());
        let ids: Vec<NodeIndex> = (0..self.ids.len()).map(|_| graph.add_node(())).collect();
        for (&(a, b, w), _) in edges.iter().zip(&kept).filter(|(_, k)| **k) {
            graph.add_edge(ids[a], ids[b], w);
        }
        SampleGraph { graph, ids }
    }

    /// The shortest path from row `from` to row `to`: its row indices and its length;
    /// `None` if the graph does not join them (or a row is out of range).
    ///
    /// # Complexity
    /// O(L·k log L).
    pub fn path(&self, from: usize, to: usize) -> Option<(Vec<usize>, f64)> {
        let (&start, &target) = (self.ids.get(from)?, self.ids.get(to)?);
        let (length, path) = petgraph::algo::astar(
            &self.graph,
            start,
            |n| n == target,
            |e| *e.weight(),
            |_| 0.0,
        )?;
        Some((path.into_iter().map(NodeIndex::index).collect(), length))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use stragen_groups::Layout;
    use stragen_map::{MapParams, TrainingSet, train};

    /// Samples on an L: the k nearest join samples across its corner; through the known
    /// set the geodesic goes round it.
    #[test]
    fn the_geodesic_through_the_known_set_does_not_cut_a_corner() {
        let layout = Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
        )
        .unwrap();
        let mut rows: Vec<Vec<f64>> = (0..=200).map(|i| vec![f64::from(i) / 200.0, 0.0]).collect();
        rows.extend((1..=200).map(|i| vec![0.0, f64::from(i) / 200.0]));
        let data = TrainingSet::new(layout.clone(), rows.concat()).unwrap();
        let map = train(
            &data,
            &MapParams::default().with_p(0.01).check(&layout).unwrap(),
        )
        .unwrap();
        let normalized = normalized_rows(&map, &rows);
        // The two arms' samples 0.3 from the corner: 0.42 apart across it.
        let (a, b) = (60, 260);
        let all = SampleGraph::new(&normalized, 0..2, 10, 0.5);
        let (_, straight) = all.path(a, b).unwrap();
        assert!(straight < 0.5, "{straight}");
        let (_, round) = all.known_only(&map, &normalized, 1.0).path(a, b).unwrap();
        // Round the corner, cutting it only within the threshold (0.014) of its nodes.
        assert!(round > 0.58 && round <= 0.6 + 1e-9, "{round}");
    }
}
