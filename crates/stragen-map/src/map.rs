//! The trained map: nodes in normalized units with their layout and normalization.

use crate::graph::Graph;
use crate::search::index::EtaIndex;
use crate::search::scan::BlockedPoints;
use crate::{NodeId, Params, PruneReport, Schedule, TrainStats};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::ops::Range;
use std::sync::OnceLock;
use stragen_groups::{Layout, Normalization, squared_distance};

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
    pub(crate) graph: Graph,
    pub(crate) eta_range: Range<usize>,
    /// The η columns of every node, contiguous and blocked for the scan; derived state.
    pub(crate) eta: BlockedPoints,
    pub(crate) rng: RngState,
    pub(crate) stats: TrainStats,
    pub(crate) prune: Option<PruneReport>,
    /// Best-matching index over `eta`, from [`INDEX_MIN_NODES`] nodes on and only where
    /// it prunes well; derived state, rebuilt on load.
    /// Built on the first search after a (re)build was due — after pruning or loading,
    /// say, not inside them. `None` inside: the scan is used.
    pub(crate) index: OnceLock<Option<EtaIndex>>,
    /// Node count at which the index is next (re)built.
    pub(crate) index_next_build: usize,
}

/// Below this many nodes the plain scan is faster than the index.
pub const INDEX_MIN_NODES: usize = 512;

impl Map {
    pub(crate) fn empty(
        layout: Layout,
        normalization: Normalization,
        params: Params,
        schedule: Schedule,
    ) -> Map {
        let eta_range = layout.group(params.given().eta).range();
        let eta_dim = eta_range.len();
        let rng = RngState::of(&ChaCha8Rng::seed_from_u64(params.given().seed));
        Map {
            graph: Graph::new(layout.dim()),
            layout,
            normalization,
            params,
            schedule,
            eta_range,
            eta: BlockedPoints::new(eta_dim),
            rng,
            stats: TrainStats::default(),
            prune: None,
            index: OnceLock::from(None),
            index_next_build: INDEX_MIN_NODES,
        }
    }

    pub(crate) fn add_node(&mut self, w: &[f64]) -> u32 {
        self.eta.push(&w[self.eta_range.clone()]);
        let id = self.graph.add_node(w);
        let n = self.graph.len();
        match self.index.get_mut() {
            Some(Some(index)) if n <= 2 * index.built_with() => index.insert(self.eta.values(), id),
            // Built at INDEX_MIN_NODES and again whenever the map has doubled.
            _ if n >= self.index_next_build => self.build_index(),
            _ => {}
        }
        id
    }

    /// Schedules a (re)build of the index, made at the next search and kept only if it
    /// prunes well on the nodes of then; the next one comes when the map has doubled.
    fn build_index(&mut self) {
        let n = self.graph.len();
        self.index_next_build = (2 * n).max(INDEX_MIN_NODES);
        self.index = OnceLock::new();
    }

    /// The index, built now if a build is pending; `None` where the scan is used.
    pub(crate) fn index(&self) -> Option<&EtaIndex> {
        self.index
            .get_or_init(|| {
                (self.graph.len() >= INDEX_MIN_NODES)
                    .then(|| EtaIndex::build(self.eta.values(), self.eta_range.len()))
                    .filter(|index| index.prunes_well(self.eta.values()))
            })
            .as_ref()
    }

    /// Moves node `n` towards `xi` by `rate`, every group.
    pub(crate) fn move_node(&mut self, n: u32, xi: &[f64], rate: f64) {
        for (w, &x) in self.graph.weight_mut(n).iter_mut().zip(xi) {
            *w += rate * (x - *w);
        }
        let w = &self.graph.weights[n as usize * self.graph.dim..][self.eta_range.clone()];
        self.eta.set(n as usize, w);
        if let Some(Some(index)) = self.index.get_mut() {
            index.moved(self.eta.values(), n);
        }
    }

    /// Rebuilds the η buffer from the weights (after nodes were removed).
    pub(crate) fn rebuild_eta(&mut self) {
        self.eta.clear();
        for n in 0..self.graph.len() as u32 {
            let w = &self.graph.weight(n)[self.eta_range.clone()];
            self.eta.push(w);
        }
        self.build_index();
    }

    /// Distance on η between two nodes.
    pub(crate) fn eta_distance(&self, a: u32, b: u32) -> f64 {
        squared_distance(self.eta.point(a as usize), self.eta.point(b as usize)).sqrt()
    }

    /// The best and second-best matching nodes of `x` (its η part, `D_η` values), by the
    /// index where it prunes well, else by an exact scan of the contiguous η buffer.
    /// Both use one distance kernel, and ties go to the lower id. Needs two nodes.
    pub(crate) fn two_nearest_eta(&self, x: &[f64]) -> (u32, u32) {
        match self.index() {
            Some(index) => index.two_nearest(self.eta.values(), x),
            None => self.scan_two_nearest(x),
        }
    }

    /// The plain exact scan behind [`Map::two_nearest_eta`] (and its reference in
    /// tests): every node, through the single-precision filter of [`BlockedPoints`].
    pub(crate) fn scan_two_nearest(&self, x: &[f64]) -> (u32, u32) {
        let t = self.eta.two_nearest(x);
        (t.first, t.second)
    }

    /// [`Map::two_nearest_eta`] for one query at a time on a large map: the scan is
    /// split over the rayon pool (the index, where there is one, is already fast).
    pub(crate) fn two_nearest_eta_parallel(&self, x: &[f64]) -> (u32, u32) {
        match self.index() {
            Some(index) => index.two_nearest(self.eta.values(), x),
            None => {
                let t = self.eta.two_nearest_parallel(x);
                (t.first, t.second)
            }
        }
    }

    /// [`Map::two_nearest_eta`] of many points (η parts) on the calling thread: the
    /// index per point where there is one, else the scan four points at a time.
    pub(crate) fn two_nearest_eta_batch(&self, xs: &[&[f64]]) -> Vec<(u32, u32)> {
        match self.index() {
            Some(index) => xs
                .iter()
                .map(|x| index.two_nearest(self.eta.values(), x))
                .collect(),
            None => self
                .eta
                .two_nearest_batch(xs)
                .into_iter()
                .map(|t| (t.first, t.second))
                .collect(),
        }
    }

    /// [`Map::best_two`] by the plain exact scan, whatever the map's size: the
    /// brute-force side of the benchmarks (feature `bench-internals`).
    #[cfg(feature = "bench-internals")]
    #[doc(hidden)]
    pub fn best_two_scan(&self, eta_values: &[f64]) -> (NodeId, NodeId) {
        assert!(self.node_count() >= 2, "best_two_scan needs two nodes");
        assert_eq!(eta_values.len(), self.eta_range.len(), "a point of group η");
        let (a, b) = self.scan_two_nearest(eta_values);
        (NodeId(a), NodeId(b))
    }

    /// The best- and second-best-matching nodes of a point given by its η columns
    /// (`D_η` normalized values); ties go to the lower id. This is the search training,
    /// pruning and validation use: the index from [`INDEX_MIN_NODES`] nodes on, the scan
    /// below.
    ///
    /// # Panics
    /// If the map has fewer than two nodes or `eta_values` is not `D_η` long.
    pub fn best_two(&self, eta_values: &[f64]) -> (NodeId, NodeId) {
        assert!(self.node_count() >= 2, "best_two needs two nodes");
        assert_eq!(eta_values.len(), self.eta_range.len(), "a point of group η");
        let (a, b) = self.two_nearest_eta(eta_values);
        (NodeId(a), NodeId(b))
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
        self.graph.len()
    }

    /// Number of edges.
    pub fn edge_count(&self) -> usize {
        self.graph.edge_count
    }

    /// All node ids.
    pub fn node_ids(&self) -> impl Iterator<Item = NodeId> + use<> {
        (0..self.graph.len() as u32).map(NodeId)
    }

    /// A node's whole vector, normalized.
    pub fn weight(&self, n: NodeId) -> &[f64] {
        self.graph.weight(n.0)
    }

    /// A node's whole vector in physical units, into `out` (length D).
    pub fn weight_physical(&self, n: NodeId, out: &mut [f64]) {
        self.normalization.denormalize_row(self.weight(n), out);
    }

    /// How many times a node has won (σ).
    pub fn firings(&self, n: NodeId) -> u64 {
        self.graph.firings[n.index()]
    }

    /// A node's neighbours, by increasing id.
    pub fn neighbors(&self, n: NodeId) -> impl Iterator<Item = NodeId> + '_ {
        self.graph.adjacency[n.index()].iter().map(|&m| NodeId(m))
    }

    /// A node's neighbours as raw indices, by increasing id (for graph algorithms).
    pub fn neighbor_indices(&self, n: NodeId) -> &[u32] {
        &self.graph.adjacency[n.index()]
    }

    /// Number of neighbours of a node.
    pub fn degree(&self, n: NodeId) -> usize {
        self.graph.adjacency[n.index()].len()
    }

    /// `true` if a and b are joined.
    pub fn has_edge(&self, a: NodeId, b: NodeId) -> bool {
        self.graph.has_edge(a.0, b.0)
    }

    /// Every edge once, (lower id, higher id), in increasing order.
    pub fn edges(&self) -> impl Iterator<Item = (NodeId, NodeId)> + '_ {
        self.graph.edges().map(|(a, b)| (NodeId(a), NodeId(b)))
    }

    /// The component of every node (numbered from 0 in order of their lowest node)
    /// and the number of components.
    pub fn components(&self) -> (Vec<u32>, usize) {
        self.graph.components()
    }

    /// `hist[k]` = number of nodes of degree k.
    pub fn degree_histogram(&self) -> Vec<usize> {
        let mut hist = Vec::new();
        for list in &self.graph.adjacency {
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
    use crate::MapParams;
    use rand::{RngExt, SeedableRng};
    use stragen_groups::{Column, GroupSpec, LayoutSpec, SubgroupSpec};

    /// The reference: every distance sorted, lowest id on ties.
    fn reference(map: &Map, x: &[f64]) -> (u32, u32) {
        let d = map.eta_range.len();
        let mut all: Vec<(f64, u32)> = map
            .eta
            .values()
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
                assert_eq!(map.two_nearest_eta(&x), reference(&map, &x));
            }
            if nodes < INDEX_MIN_NODES {
                assert!(map.index().is_none());
            }
            // A node's own position: itself first.
            let own = map.eta.point(0).to_vec();
            assert_eq!(map.two_nearest_eta(&own).0, 0);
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
                map.add_node(&w);
            } else {
                let n = rng.random_range(0..map.node_count() as u32);
                let target: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
                map.move_node(n, &target, 0.05);
            }
            if map.node_count() >= 2 && step % 3 == 0 {
                let x: Vec<f64> = (0..5).map(|_| rng.random::<f64>()).collect();
                assert_eq!(map.two_nearest_eta(&x), reference(&map, &x), "step {step}");
                checked += 1;
            }
        }
        assert!(map.index().is_some() && map.node_count() > 4 * INDEX_MIN_NODES);
        assert!(checked > 1000);
        // Exact ties: a duplicate of node 5's position; the lower id wins.
        let dup = map.eta.point(5).to_vec();
        let mut w = map.graph.weight(5).to_vec();
        w[..5].copy_from_slice(&dup);
        let copy = map.add_node(&w);
        assert_eq!(map.two_nearest_eta(&dup), (5, copy));
        assert_eq!(reference(&map, &dup), (5, copy));
    }
}
