//! The trained map: nodes in normalized units with their layout and normalization.

use crate::store::{Search, Store};
use crate::{NodeId, Params, PruneReport, Schedule, TrainStats};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use stragen_groups::{Layout, Normalization};

/// The state of the map's random generator, so that pruning and validation continue
/// the training's stream, also across map files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct RngState {
    pub(crate) seed: [u8; 32],
    pub(crate) stream: u64,
    pub(crate) word_pos: u128,
}

impl RngState {
    pub(crate) fn of(rng: &ChaCha8Rng) -> RngState {
        RngState {
            seed: rng.get_seed(),
            stream: rng.get_stream(),
            word_pos: rng.get_word_pos(),
        }
    }

    pub(crate) fn rng(&self) -> ChaCha8Rng {
        let mut rng = ChaCha8Rng::from_seed(self.seed);
        rng.set_stream(self.stream);
        rng.set_word_pos(self.word_pos);
        rng
    }
}

/// A STRAGEN map: a graph whose nodes hold whole state vectors (normalized), grown by
/// [`train`](crate::train), thinned by [`prune`](crate::prune).
///
/// Node weights are kept row-major; the neighbourhood group η is also kept in its own
/// contiguous buffer, so best-matching search streams through memory.
#[derive(Clone, Debug)]
pub struct Map {
    pub(crate) layout: Layout,
    pub(crate) normalization: Normalization,
    pub(crate) params: Params,
    pub(crate) schedule: Schedule,
    /// The nodes, edges, η buffer and index, kept consistent ([`Store`]).
    pub(crate) store: Store,
    pub(crate) rng: RngState,
    pub(crate) stats: TrainStats,
    pub(crate) prune: Option<PruneReport>,
}

impl Map {
    pub(crate) fn empty(
        layout: Layout,
        normalization: Normalization,
        params: Params,
        schedule: Schedule,
    ) -> Map {
        let eta_range = layout.group(params.given().eta).range();
        let rng = RngState::of(&ChaCha8Rng::seed_from_u64(params.given().seed));
        Map {
            store: Store::new(layout.dim(), eta_range),
            layout,
            normalization,
            params,
            schedule,
            rng,
            stats: TrainStats::default(),
            prune: None,
        }
    }

    /// The columns of group η, the group best matches are found on (a range of the
    /// layout's columns).
    pub fn eta_columns(&self) -> std::ops::Range<usize> {
        self.store.eta_range()
    }

    /// [`Map::best_two`] by the plain exact scan, whatever the map's size: the
    /// brute-force side of the benchmarks and tests; not part of the documented API.
    #[doc(hidden)]
    pub fn best_two_scan(&self, eta_values: &[f64]) -> (NodeId, NodeId) {
        assert!(self.node_count() >= 2, "best_two_scan needs two nodes");
        assert_eq!(
            eta_values.len(),
            self.store.eta_range().len(),
            "a point of group η"
        );
        let (a, b) = self.store.best_two(eta_values, Search::Scan).ids();
        (NodeId(a), NodeId(b))
    }

    /// The best- and second-best-matching nodes of a point given by its η columns
    /// (`D_η` normalized values); ties go to the lower id. This is the search training,
    /// pruning and validation use: the index from [`INDEX_MIN_NODES`](crate::INDEX_MIN_NODES) nodes on, the scan
    /// below.
    ///
    /// # Panics
    /// If the map has fewer than two nodes or `eta_values` is not `D_η` long.
    pub fn best_two(&self, eta_values: &[f64]) -> (NodeId, NodeId) {
        assert!(self.node_count() >= 2, "best_two needs two nodes");
        assert_eq!(
            eta_values.len(),
            self.store.eta_range().len(),
            "a point of group η"
        );
        let (a, b) = self.store.best_two(eta_values, Search::Auto).ids();
        (NodeId(a), NodeId(b))
    }

    /// The `k` nodes nearest a point given by its η columns (`D_η` normalized values),
    /// nearest first with their squared distances; ties go to the lower id — exactly the
    /// first `k` of every node sorted by (squared distance, id). Fewer when the map has
    /// fewer nodes. By the best-matching index where it prunes well, else by a scan.
    ///
    /// # Panics
    /// If `eta_values` is not `D_η` long.
    ///
    /// # Complexity
    /// About O(k·log N) distance computations on a well-pruning index; O(N) by the scan.
    pub fn k_nearest(&self, eta_values: &[f64], k: usize) -> Vec<(NodeId, f64)> {
        assert_eq!(
            eta_values.len(),
            self.store.eta_range().len(),
            "a point of group η"
        );
        self.store
            .k_nearest(eta_values, k)
            .into_iter()
            .map(|(n, d)| (NodeId(n), d))
            .collect()
    }

    /// `Err(TooFewNodes)` below `needed` nodes (a map is trained from two; pruning,
    /// validation and planning need two).
    pub(crate) fn require_nodes(&self, needed: usize) -> Result<(), crate::MapError> {
        if self.node_count() < needed {
            return Err(crate::MapError::TooFewNodes {
                nodes: self.node_count(),
                needed,
            });
        }
        Ok(())
    }

    /// The layout of the nodes' vectors.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The normalization between physical and normalized units.
    pub fn normalization(&self) -> &Normalization {
        &self.normalization
    }

    /// The parameters the map was trained with.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// t_max and σ_f as resolved for the training's data.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// The learning rate ρ of a winner that has fired σ times ([`Schedule::rate`]).
    pub fn rate(&self, sigma: u64) -> f64 {
        self.schedule.rate(self.params.given(), sigma)
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.store.graph().len()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.store.graph().edge_count
    }

    /// All node ids.
    pub fn node_ids(&self) -> impl Iterator<Item = NodeId> + use<> {
        (0..self.store.graph().len() as u32).map(NodeId)
    }

    /// A node's whole vector, normalized.
    #[inline]
    pub fn weight(&self, n: NodeId) -> &[f64] {
        self.store.graph().weight(n.0)
    }

    /// A node's whole vector in physical units, into `out` (length D).
    pub fn weight_physical(&self, n: NodeId, out: &mut [f64]) {
        self.normalization.denormalize_row(self.weight(n), out);
    }

    /// How many times a node has won (σ).
    pub fn firings(&self, n: NodeId) -> u64 {
        self.store.graph().firings[n.index()]
    }

    /// A node's neighbours, by increasing id.
    pub fn neighbors(&self, n: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.store.graph().adjacency[n.index()]
            .iter()
            .map(|&m| NodeId(m))
    }

    /// A node's neighbours as raw indices, by increasing id (for graph algorithms).
    #[inline]
    pub fn neighbor_indices(&self, n: NodeId) -> &[u32] {
        &self.store.graph().adjacency[n.index()]
    }

    /// Number of neighbours of a node.
    pub fn degree(&self, n: NodeId) -> usize {
        self.store.graph().adjacency[n.index()].len()
    }

    /// `true` if a and b are joined.
    pub fn has_edge(&self, a: NodeId, b: NodeId) -> bool {
        self.store.graph().has_edge(a.0, b.0)
    }

    /// Every edge once, (lower id, higher id), in increasing order.
    pub fn edges(&self) -> impl Iterator<Item = (NodeId, NodeId)> + '_ {
        self.store
            .graph()
            .edges()
            .map(|(a, b)| (NodeId(a), NodeId(b)))
    }

    /// The component of every node (numbered from 0 in order of their lowest node)
    /// and the number of components.
    pub fn components(&self) -> (Vec<u32>, usize) {
        self.store.graph().components()
    }

    /// `hist[k]` = number of nodes of degree k.
    pub fn degree_histogram(&self) -> Vec<usize> {
        let mut hist = Vec::new();
        for list in &self.store.graph().adjacency {
            if hist.len() <= list.len() {
                hist.resize(list.len() + 1, 0);
            }
            hist[list.len()] += 1;
        }
        hist
    }

    /// Training statistics.
    pub fn stats(&self) -> &TrainStats {
        &self.stats
    }

    /// The pruning report, if the map was pruned.
    pub fn prune_report(&self) -> Option<&PruneReport> {
        self.prune.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::INDEX_MIN_NODES;
    use crate::MapParams;
    use rand::{RngExt, SeedableRng};
    use stragen_groups::{Column, GroupSpec, LayoutSpec, SubgroupSpec};

    /// The reference: every distance sorted, lowest id on ties.
    fn reference(map: &Map, x: &[f64]) -> (u32, u32) {
        let d = map.store.eta_range().len();
        let mut all: Vec<(f64, u32)> = map
            .store
            .eta_values()
            .chunks_exact(d)
            .enumerate()
            .map(|(n, w)| {
                (
                    w.iter().zip(x).map(|(a, b)| (a - b) * (a - b)).sum(),
                    n as u32,
                )
            })
            .collect();
        all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        (all[0].1, all[1].1)
    }

    #[test]
    fn search_matches_the_sorted_reference() {
        let cols = |g: &str, n: usize| SubgroupSpec {
            name: g.into(),
            columns: (0..n)
                .map(|k| Column {
                    name: format!("{g}{k}"),
                    unit: String::new(),
                })
                .collect(),
        };
        let layout = Layout::new(LayoutSpec {
            groups: vec![
                GroupSpec {
                    name: "a".into(),
                    subgroups: vec![cols("x", 2)],
                },
                GroupSpec {
                    name: "eta".into(),
                    subgroups: vec![cols("p", 7), cols("q", 8)],
                },
            ],
        })
        .unwrap();
        let params = MapParams::default()
            .with_eta(stragen_groups::GroupId(1))
            .check(&layout)
            .unwrap();
        let norm = Normalization::from_bounds(vec![0.0; 17], vec![1.0; 17]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for nodes in [2usize, 3, 50, 2000] {
            let weights = (0..nodes * 17).map(|_| rng.random::<f64>()).collect();
            let map = Map::assemble(
                layout.clone(),
                norm.clone(),
                params.clone(),
                params.fit(nodes).unwrap(),
                weights,
                &[],
            )
            .unwrap();
            for _ in 0..200 {
                let x: Vec<f64> = (0..15).map(|_| rng.random::<f64>()).collect();
                assert_eq!(
                    map.store.best_two(&x, Search::Auto).ids(),
                    reference(&map, &x)
                );
            }
            if nodes < INDEX_MIN_NODES {
                assert!(map.store.index().is_none());
            }
            // A node's own position: itself first.
            let own = map.store.eta_point(0).to_vec();
            assert_eq!(map.store.best_two(&own, Search::Auto).ids().0, 0);
        }
    }

    /// The index follows insertions and moves exactly: after every change it gives the
    /// plain scan's answers.
    #[test]
    fn index_follows_insertions_and_moves() {
        let layout = Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [
              {"name": "a", "columns": [{"name": "x", "unit": ""}, {"name": "y", "unit": ""}, {"name": "z", "unit": ""}]},
              {"name": "b", "columns": [{"name": "u", "unit": ""}, {"name": "v", "unit": ""}]}]}]}"#,
        )
        .unwrap();
        let params = MapParams::default().check(&layout).unwrap();
        let norm = Normalization::from_bounds(vec![0.0; 5], vec![1.0; 5]).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(8);
        let schedule = params.fit(2).unwrap();
        let mut map = Map::empty(layout, norm, params, schedule);
        let mut checked = 0;
        for step in 0..12000 {
            if map.node_count() < 2 || rng.random::<f64>() < 0.3 {
                let w: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
                map.store.add_node(&w);
            } else {
                let n = rng.random_range(0..map.node_count() as u32);
                let target: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
                map.store.move_node(n, &target, 0.05);
            }
            if map.node_count() >= 2 && step % 3 == 0 {
                let x: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
                assert_eq!(
                    map.store.best_two(&x, Search::Auto).ids(),
                    reference(&map, &x),
                    "step {step}"
                );
                checked += 1;
            }
        }
        assert!(map.store.index().is_some() && map.node_count() > 4 * INDEX_MIN_NODES);
        assert!(checked > 1000);
        // Exact ties: a duplicate of node 5's position; the lower id wins.
        let dup = map.store.eta_point(5).to_vec();
        let mut w = map.store.graph().weight(5).to_vec();
        w[..5].copy_from_slice(&dup);
        let copy = map.store.add_node(&w);
        assert_eq!(map.store.best_two(&dup, Search::Auto).ids(), (5, copy));
        assert_eq!(reference(&map, &dup), (5, copy));
    }
}
