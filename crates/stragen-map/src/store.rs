//! [`Store`]: the map's nodes and edges with the structures derived from them — the η
//! columns of every node (for the scan) and the best-matching index — kept consistent
//! by construction: every change of a weight goes through here.

use crate::graph::Graph;
use crate::search::BestTwo;
use crate::search::index::EtaIndex;
use crate::search::scan::BlockedPoints;
use std::ops::Range;
use std::sync::OnceLock;
use stragen_groups::squared_distance;

/// Below this many nodes the plain scan is faster than the index.
pub const INDEX_MIN_NODES: usize = 512;

/// η distances between the nodes of a graph being restructured, by their ids before.
#[derive(Clone, Copy)]
pub(crate) struct EtaLengths<'a>(&'a BlockedPoints);

impl EtaLengths<'_> {
    /// Distance on η between nodes `a` and `b`.
    pub(crate) fn length(&self, a: u32, b: u32) -> f64 {
        squared_distance(self.0.point(a as usize), self.0.point(b as usize)).sqrt()
    }
}

/// How one best-two search runs. Every way gives the same answer ([`BestTwo`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Search {
    /// The index where it prunes well, else the scan on this thread.
    Auto,
    /// The index where it prunes well, else the scan split over the rayon pool (one
    /// query at a time on a large map).
    Parallel,
    /// The plain scan, whatever the map's size (the reference of tests and
    /// benchmarks).
    Scan,
}

/// The graph, the η buffer and the index.
///
/// **Invariant:** `eta` holds the η columns of every node's weights, in id order, and
/// the index (when built) indexes exactly `eta`. Only this type changes weights.
#[derive(Clone, Debug)]
pub(crate) struct Store {
    graph: Graph,
    eta_range: Range<usize>,
    eta: BlockedPoints,
    /// Best-matching index over `eta`, from [`INDEX_MIN_NODES`] nodes on and only where
    /// it prunes well; built on the first search after a (re)build was due — after
    /// pruning or loading, say, not inside them. `None` inside: the scan is used.
    index: OnceLock<Option<EtaIndex>>,
    /// Node count at which the index is next (re)built.
    index_next_build: usize,
}

impl Store {
    /// No nodes, weights of `dim` columns, η the columns `eta_range`.
    pub(crate) fn new(dim: usize, eta_range: Range<usize>) -> Store {
        Store {
            graph: Graph::new(dim),
            eta: BlockedPoints::new(eta_range.len()),
            eta_range,
            index: OnceLock::from(None),
            index_next_build: INDEX_MIN_NODES,
        }
    }

    /// The graph (weights, firings, edges), read only.
    pub(crate) fn graph(&self) -> &Graph {
        &self.graph
    }

    /// The η columns of the layout.
    pub(crate) fn eta_range(&self) -> Range<usize> {
        self.eta_range.clone()
    }

    /// A node's η columns.
    pub(crate) fn eta_point(&self, n: u32) -> &[f64] {
        self.eta.point(n as usize)
    }

    /// Distance on η between two nodes.
    pub(crate) fn eta_distance(&self, a: u32, b: u32) -> f64 {
        squared_distance(self.eta_point(a), self.eta_point(b)).sqrt()
    }

    /// Adds a node at `w` (a whole vector); its id.
    pub(crate) fn add_node(&mut self, w: &[f64]) -> u32 {
        self.eta.push(&w[self.eta_range.clone()]);
        let id = self.graph.add_node(w);
        let n = self.graph.len();
        match self.index.get_mut() {
            Some(Some(index)) if n <= 2 * index.built_with() => index.insert(self.eta.values(), id),
            // Built at INDEX_MIN_NODES and again whenever the map has doubled.
            _ if n >= self.index_next_build => self.schedule_index(),
            _ => {}
        }
        id
    }

    /// Moves node `n` towards `xi` by `rate`, every group.
    pub(crate) fn move_node(&mut self, n: u32, xi: &[f64], rate: f64) {
        for (w, &x) in self.graph.weight_mut(n).iter_mut().zip(xi) {
            *w += rate * (x - *w);
        }
        let w = &self.graph.weight(n)[self.eta_range.clone()];
        self.eta.set(n as usize, w);
        if let Some(Some(index)) = self.index.get_mut() {
            index.moved(self.eta.values(), n);
        }
    }

    /// σ_n += 1; the new count.
    pub(crate) fn fire(&mut self, n: u32) -> u64 {
        let f = &mut self.graph.firings[n as usize];
        *f += 1;
        *f
    }

    /// Joins two nodes; `false` if they were joined.
    pub(crate) fn add_edge(&mut self, a: u32, b: u32) -> bool {
        self.graph.add_edge(a, b)
    }

    /// Separates two nodes; `false` if they were not joined.
    pub(crate) fn remove_edge(&mut self, a: u32, b: u32) -> bool {
        self.graph.remove_edge(a, b)
    }

    /// Sets every firing count (one per node).
    pub(crate) fn set_firings(&mut self, firings: Vec<u64>) {
        assert_eq!(firings.len(), self.graph.len(), "one firing count per node");
        self.graph.firings = firings;
    }

    /// Changes the graph as a whole (pruning, loading) — `change` gets the graph and the
    /// η lengths of the nodes as they were — then rebuilds the η buffer from the
    /// weights and schedules the index.
    pub(crate) fn restructure<T>(
        &mut self,
        change: impl FnOnce(&mut Graph, EtaLengths<'_>) -> T,
    ) -> T {
        let out = change(&mut self.graph, EtaLengths(&self.eta));
        self.eta.clear();
        for n in 0..self.graph.len() as u32 {
            self.eta.push(&self.graph.weight(n)[self.eta_range.clone()]);
        }
        self.schedule_index();
        out
    }

    /// Schedules a (re)build of the index, made at the next search and kept only if it
    /// prunes well on the nodes of then; the next one comes when the map has doubled.
    fn schedule_index(&mut self) {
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

    /// The best two nodes of `x` (its η part, `D_η` values), ties to the lower id; the
    /// one search every phase uses. Needs two nodes.
    pub(crate) fn best_two(&self, x: &[f64], how: Search) -> BestTwo {
        self.best_two_near(x, how, &[])
    }

    /// [`Store::best_two`] given nodes likely near `x` (a scan's head start; the
    /// answer is the same whatever they are).
    pub(crate) fn best_two_near(&self, x: &[f64], how: Search, hints: &[u32]) -> BestTwo {
        match (how, self.index()) {
            (Search::Auto | Search::Parallel, Some(index)) => {
                index.two_nearest(self.eta.values(), x)
            }
            (Search::Parallel, None) => self.eta.two_nearest_parallel_near(x, hints),
            (Search::Auto | Search::Scan, _) => self.eta.two_nearest_near(x, hints),
        }
    }

    /// [`Store::best_two`] (`Search::Auto`) of many points on the calling thread: the
    /// index per point where there is one, else the scan four points at a time.
    pub(crate) fn best_two_batch(&self, xs: &[&[f64]]) -> Vec<BestTwo> {
        match self.index() {
            Some(index) => xs
                .iter()
                .map(|x| index.two_nearest(self.eta.values(), x))
                .collect(),
            None => self.eta.two_nearest_batch(xs),
        }
    }

    /// Every node's η columns, row-major (the tests' references).
    #[cfg(test)]
    pub(crate) fn eta_values(&self) -> &[f64] {
        self.eta.values()
    }

    /// The `k` nearest nodes of `x` (its η part), nearest first, ties to the lower id:
    /// by the index where it prunes well, else by an exact scan.
    pub(crate) fn k_nearest(&self, x: &[f64], k: usize) -> Vec<(u32, f64)> {
        let k = k.min(self.graph.len());
        if let Some(index) = self.index() {
            return index.k_nearest(self.eta.values(), x, k);
        }
        let mut all: Vec<(u32, f64)> = (0..self.graph.len())
            .map(|i| (i as u32, squared_distance(self.eta.point(i), x)))
            .collect();
        let order = |a: &(u32, f64), b: &(u32, f64)| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0));
        if k < all.len() && k > 0 {
            all.select_nth_unstable_by(k - 1, order);
        }
        all.truncate(k);
        all.sort_unstable_by(order);
        all
    }

    /// The `k` nearest nodes of each point by the scan, nearest first, ties to the
    /// lower id (training's look-ahead).
    pub(crate) fn k_nearest_batch(&self, xs: &[&[f64]], k: usize) -> Vec<Vec<(u32, f64)>> {
        self.eta.k_nearest_batch(xs, k)
    }
}
