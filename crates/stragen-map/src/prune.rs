//! Pruning (spec section 6).

use crate::graph::Graph;
use crate::map::RngState;
use crate::{Map, MapError, NodeId, TrainingSet};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// How to prune: each option the map's own parameter ([`crate::MapParams`]) unless
/// set. `PruneOptions::default()` prunes as the map was configured.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PruneOptions {
    /// I: Motor Babbling draws that decide what is used.
    pub iterations: Option<u64>,
    /// Keep an unused node when deleting it would separate used nodes of its component.
    pub preserve_connectivity: Option<bool>,
}

impl PruneOptions {
    /// Sets I.
    pub fn with_iterations(mut self, iterations: u64) -> PruneOptions {
        self.iterations = Some(iterations);
        self
    }

    /// Sets `preserve_connectivity`.
    pub fn with_preserve_connectivity(mut self, preserve: bool) -> PruneOptions {
        self.preserve_connectivity = Some(preserve);
        self
    }

    /// The options for `map` pruned on `rows` rows of data: those set here, the map's
    /// parameters for the rest — with I at least `rows` unless set here, so that a data
    /// set larger than the paper's I = 3000 is drawn as often as it has rows (with
    /// I < L, nodes that only undrawn rows use are deleted, and the pruned map no longer
    /// knows those rows: measured, 2.2 % of a 20 000-row UR5 set at I = 3000, none at
    /// I = L). The paper's sets (L ≤ 3000) are pruned exactly as before.
    pub fn resolve(&self, map: &Map, rows: usize) -> Pruning {
        let p = map.params().given();
        Pruning {
            iterations: self.iterations.unwrap_or(p.iterations.max(rows as u64)),
            preserve_connectivity: self
                .preserve_connectivity
                .unwrap_or(p.preserve_connectivity),
        }
    }
}

/// The options a pruning ran with ([`PruneOptions::resolve`]), as its report keeps them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Pruning {
    /// I: Motor Babbling draws that decided what is used (0 for [`prune_used`]).
    pub iterations: u64,
    /// Whether unused bridges between used nodes were kept.
    pub preserve_connectivity: bool,
}

/// Nodes, edges and connected components at one point of pruning.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GraphCounts {
    /// Nodes.
    pub nodes: usize,
    /// Edges.
    pub edges: usize,
    /// Connected components.
    pub components: usize,
}

impl GraphCounts {
    fn of(g: &Graph) -> GraphCounts {
        GraphCounts {
            nodes: g.len(),
            edges: g.edge_count,
            components: g.components().1,
        }
    }
}

/// What pruning did, step by step.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PruneReport {
    /// The options used.
    pub options: Pruning,
    /// Nodes that won at least one of the I draws.
    pub used_nodes: usize,
    /// Edges s1–s2 seen in the I draws.
    pub used_edges: usize,
    /// Before pruning.
    pub before: GraphCounts,
    /// After deleting the unused edges that do not disconnect (step 2).
    pub after_edges: GraphCounts,
    /// After deleting the unused nodes (step 3, first half).
    pub after_unused_nodes: GraphCounts,
    /// After deleting the isolated nodes (step 3, second half).
    pub after_isolated: GraphCounts,
    /// Unused nodes kept by `preserve_connectivity`.
    pub preserved_nodes: usize,
    /// The old id of every node of the pruned map.
    pub old_ids: Vec<NodeId>,
}

/// Prunes `map` in place (spec section 6).
///
/// 1. I Motor Babbling draws of clean samples (a fresh run on the map's generator):
///    each winner s1 is used, and the edge s1–s2 if it exists.
/// 2. Every unused edge whose deletion does not disconnect its component is deleted,
///    longest first (length on η; ties by the lower pair of ids): equivalently a
///    union-find seeded with the used edges takes the unused edges shortest first and
///    keeps those that join two sets. The components are exactly those before.
/// 3. The unused nodes are deleted (with `preserve_connectivity`, visited in id order,
///    one is kept when its deletion would separate used nodes of its component), then
///    every isolated node.
///
/// # Arguments
/// * `map` — a trained map; its nodes are renumbered (see [`NodeId`]).
/// * `data` — the training set (same layout as the map).
/// * `options` — I and `preserve_connectivity` (`PruneOptions::default()`: the map's own).
///
/// # Returns
/// The report, also kept in the map.
///
/// # Complexity
/// O(I·N·D_η) for the draws, O(E log E) for the edges; without preservation O(N + E)
/// for the nodes, with it O(U·(N + E)) in the worst case for U unused nodes.
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, PruneOptions, TrainingSet, prune, train};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout, (0..300).map(|i| f64::from(i)).collect()).unwrap();
/// let params = MapParams::default().with_p(0.02).check(data.layout()).unwrap();
/// let mut map = train(&data, &params).unwrap();
/// let options = PruneOptions::default();
/// let report = prune(&mut map, &data, options).unwrap();
/// assert_eq!(report.after_isolated.nodes, map.node_count());
/// assert!(report.after_edges.components == report.before.components);
/// ```
pub fn prune(
    map: &mut Map,
    data: &TrainingSet,
    options: PruneOptions,
) -> Result<PruneReport, MapError> {
    prune_with_progress(map, data, options, |_| {})
}

/// [`prune`], calling `progress(draws)` every 1024 Motor Babbling draws and at the end.
pub fn prune_with_progress(
    map: &mut Map,
    data: &TrainingSet,
    options: PruneOptions,
    mut progress: impl FnMut(u64),
) -> Result<PruneReport, MapError> {
    if !data.layout().same_columns(map.layout()) {
        return Err(MapError::LayoutMismatch);
    }
    map.require_nodes(2)?;
    let options = options.resolve(map, data.len());
    if options.iterations == 0 {
        return Err(crate::ParamError::PruneIterations(0).into());
    }
    let mut rng = map.rng.rng();
    let mut used_nodes = vec![false; map.node_count()];
    let mut used_edges = HashSet::new();
    crate::babbling::clean_winners(
        map,
        data,
        &mut rng,
        options.iterations,
        |draw, _, s1, s2| {
            if draw % 1024 == 0 {
                progress(draw);
            }
            used_nodes[s1 as usize] = true;
            if map.store.graph().has_edge(s1, s2) {
                used_edges.insert((s1.min(s2), s1.max(s2)));
            }
        },
    );
    progress(options.iterations);
    map.rng = RngState::of(&rng);
    Ok(apply(map, &used_nodes, &used_edges, options))
}

/// Pruning steps 2 and 3 with the usage given instead of drawn: for usage measured
/// elsewhere (recorded trajectories, another data set), and for timing the graph part
/// on its own. `used_edges` may list an edge in either direction, and more than once.
///
/// # Arguments
/// * `map` — the map; its nodes are renumbered (see [`NodeId`]).
/// * `used_nodes` — one flag per node.
/// * `used_edges` — edges of the map that count as used.
/// * `preserve_connectivity` — as in [`PruneOptions`].
///
/// # Returns
/// The report (with `options.iterations` = 0: no draws), also kept in the map;
/// [`MapError::DimensionMismatch`] if `used_nodes` is not one flag per node,
/// [`MapError::UnknownEdge`] for a pair that is not an edge.
///
/// # Complexity
/// O(E log E + N) without preservation (a sort, then near-linear union-find and
/// deletions).
///
/// # Example
/// ```
/// # use stragen_groups::{Layout, Normalization};
/// # use stragen_map::{Map, MapParams, NodeId, prune_used};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#).unwrap();
/// # let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
/// # let params = MapParams::default().check(&layout).unwrap();
/// // A triangle 0–1–2 with node 3 hanging off 2; 3 was never used.
/// let weights = vec![0.0, 0.1, 0.2, 0.3];
/// let mut map = Map::from_parts(layout, norm, params, weights, &[(0, 1), (1, 2), (0, 2), (2, 3)]).unwrap();
/// let used = [true, true, true, false];
/// let report = prune_used(&mut map, &used, &[(NodeId(0), NodeId(1))], false).unwrap();
/// // The longest unused edge of the triangle, 0–2, goes; node 3 goes.
/// assert_eq!((map.node_count(), map.edge_count()), (3, 2));
/// assert_eq!(report.after_edges.edges, 3);
/// ```
pub fn prune_used(
    map: &mut Map,
    used_nodes: &[bool],
    used_edges: &[(NodeId, NodeId)],
    preserve_connectivity: bool,
) -> Result<PruneReport, MapError> {
    if used_nodes.len() != map.node_count() {
        return Err(MapError::DimensionMismatch {
            what: "the used-node flags",
            expected: map.node_count(),
            got: used_nodes.len(),
        });
    }
    map.require_nodes(2)?;
    let mut set = HashSet::with_capacity(used_edges.len());
    for &(a, b) in used_edges {
        if a.index() >= map.node_count() || b.index() >= map.node_count() || !map.has_edge(a, b) {
            return Err(MapError::UnknownEdge { a, b });
        }
        set.insert((a.0.min(b.0), a.0.max(b.0)));
    }
    let options = Pruning {
        iterations: 0,
        preserve_connectivity,
    };
    // A used edge between used nodes survives with its two ends. Without one, pruning
    // could leave fewer than two nodes: then the map is kept as it was and that is an
    // error (the copy is made only in that rare case).
    let safe = set
        .iter()
        .any(|&(a, b)| used_nodes[a as usize] && used_nodes[b as usize]);
    let before = (!safe).then(|| map.clone());
    let report = apply(map, used_nodes, &set, options);
    if let Some(before) = before
        && map.node_count() < 2
    {
        let nodes = map.node_count();
        *map = before;
        return Err(MapError::TooFewNodes { nodes, needed: 2 });
    }
    Ok(report)
}

/// Steps 2 and 3 on the map, keeping the report in it.
fn apply(
    map: &mut Map,
    used_nodes: &[bool],
    used_edges: &HashSet<(u32, u32)>,
    options: Pruning,
) -> PruneReport {
    // The graph is changed in place while the η buffer (of the nodes before) measures
    // the edges; the store rebuilds η and the index after.
    let mut report = map.store.restructure(|graph, lengths| {
        prune_graph(
            graph,
            used_nodes,
            used_edges,
            |a, b| lengths.length(a, b),
            options.preserve_connectivity,
        )
    });
    report.options = options;
    map.prune = Some(report.clone());
    report
}

/// Steps 2 and 3 on a graph with given used sets; `length` measures an edge.
pub(crate) fn prune_graph(
    graph: &mut Graph,
    used_nodes: &[bool],
    used_edges: &HashSet<(u32, u32)>,
    length: impl Fn(u32, u32) -> f64,
    preserve: bool,
) -> PruneReport {
    let before = GraphCounts::of(graph);
    // Step 2: union-find seeded with the used edges, unused edges shortest first.
    let mut used: Vec<(u32, u32)> = used_edges.iter().copied().collect();
    used.sort_unstable();
    let mut sets = UnionFind::new(graph.len());
    for &(a, b) in &used {
        sets.union(a, b);
    }
    // Both lists are in increasing (a, b) order: a merge finds the unused edges.
    let mut unused: Vec<(f64, u32, u32)> =
        Vec::with_capacity(graph.edge_count.saturating_sub(used.len()));
    let mut next_used = used.iter().peekable();
    for e in graph.edges() {
        while next_used.peek().is_some_and(|&&u| u < e) {
            next_used.next();
        }
        if next_used.peek() != Some(&&e) {
            unused.push((length(e.0, e.1), e.0, e.1));
        }
    }
    // Keeping in ascending (length, higher pair first) order is deleting in the
    // spec's order, reversed: longest first, ties the lower pair first. Pairs are
    // distinct, so the order is total and an unstable sort is exact.
    unused.sort_unstable_by(|x, y| x.0.total_cmp(&y.0).then((y.1, y.2).cmp(&(x.1, x.2))));
    let dropped: Vec<(u32, u32)> = unused
        .iter()
        .filter(|&&(_, a, b)| !sets.union(a, b))
        .map(|&(_, a, b)| (a, b))
        .collect();
    graph.remove_edges(&dropped);
    // The union-find now joins exactly along the remaining edges: its sets are the
    // components (the same as before, as the spec requires; the tests check it).
    let after_edges = GraphCounts {
        nodes: graph.len(),
        edges: graph.edge_count,
        components: sets.sets,
    };

    // Step 3a: unused nodes.
    let mut removed = vec![false; graph.len()];
    let mut preserved = 0;
    let mut search = Search::new(graph.len());
    for v in 0..graph.len() as u32 {
        if used_nodes[v as usize] {
            continue;
        }
        if preserve && search.separates_used(graph, &removed, used_nodes, v) {
            preserved += 1;
        } else {
            removed[v as usize] = true;
        }
    }
    // Counts after 3a on the graph as it is, nodes masked; then one rebuild drops the
    // unused nodes and the nodes they leave isolated (3b) together.
    let kept: Vec<bool> = removed.iter().map(|r| !r).collect();
    let mut kept_edges = 0;
    let mut isolated = 0;
    for (n, list) in graph.adjacency.iter().enumerate() {
        if !kept[n] {
            continue;
        }
        let live = list.iter().filter(|&&m| kept[m as usize]).count();
        kept_edges += live;
        isolated += usize::from(live == 0);
    }
    let after_unused_nodes = GraphCounts {
        nodes: kept.iter().filter(|k| **k).count(),
        edges: kept_edges / 2,
        components: graph.components_among(&kept),
    };
    // Step 3b: isolated nodes, each a component of its own.
    let keep: Vec<bool> = (0..graph.len())
        .map(|n| kept[n] && graph.adjacency[n].iter().any(|&m| kept[m as usize]))
        .collect();
    let old_ids = graph.retain(&keep);
    let after_isolated = GraphCounts {
        nodes: graph.len(),
        edges: graph.edge_count,
        components: after_unused_nodes.components - isolated,
    };

    PruneReport {
        options: Pruning {
            iterations: 0,
            preserve_connectivity: preserve,
        },
        used_nodes: used_nodes.iter().filter(|u| **u).count(),
        used_edges: used_edges.len(),
        before,
        after_edges,
        after_unused_nodes,
        after_isolated,
        preserved_nodes: preserved,
        old_ids: old_ids.into_iter().map(NodeId).collect(),
    }
}

/// Disjoint sets with path halving and union by size.
struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
    /// Number of sets.
    sets: usize,
}

impl UnionFind {
    fn new(n: usize) -> UnionFind {
        UnionFind {
            parent: (0..n as u32).collect(),
            size: vec![1; n],
            sets: n,
        }
    }

    fn find(&mut self, mut x: u32) -> u32 {
        while self.parent[x as usize] != x {
            let grand = self.parent[self.parent[x as usize] as usize];
            self.parent[x as usize] = grand;
            x = grand;
        }
        x
    }

    /// Joins the sets of a and b; `false` if they were one already.
    fn union(&mut self, a: u32, b: u32) -> bool {
        let (mut a, mut b) = (self.find(a), self.find(b));
        if a == b {
            return false;
        }
        if self.size[a as usize] < self.size[b as usize] {
            std::mem::swap(&mut a, &mut b);
        }
        self.parent[b as usize] = a;
        self.size[a as usize] += self.size[b as usize];
        self.sets -= 1;
        true
    }
}

/// Reusable breadth-first search state (generation-stamped marks, no clearing).
struct Search {
    mark: Vec<u32>,
    generation: u32,
    queue: Vec<u32>,
}

impl Search {
    fn new(n: usize) -> Search {
        Search {
            mark: vec![0; n],
            generation: 0,
            queue: Vec::new(),
        }
    }

    /// Marks everything reachable from `start` avoiding `removed` and `avoid`; returns
    /// whether a used node was reached.
    fn flood(
        &mut self,
        g: &Graph,
        removed: &[bool],
        used: &[bool],
        avoid: u32,
        start: u32,
    ) -> bool {
        let gen_ = self.generation;
        self.mark[start as usize] = gen_;
        self.queue.clear();
        self.queue.push(start);
        let mut found = used[start as usize];
        while let Some(n) = self.queue.pop() {
            for &m in &g.adjacency[n as usize] {
                if m != avoid && !removed[m as usize] && self.mark[m as usize] != gen_ {
                    self.mark[m as usize] = gen_;
                    found |= used[m as usize];
                    self.queue.push(m);
                }
            }
        }
        found
    }

    /// `true` if deleting `v` would leave used nodes of its component in two or more
    /// separate pieces.
    fn separates_used(&mut self, g: &Graph, removed: &[bool], used: &[bool], v: u32) -> bool {
        self.generation += 1;
        let neighbours: Vec<u32> = g.adjacency[v as usize]
            .iter()
            .copied()
            .filter(|&m| !removed[m as usize])
            .collect();
        if neighbours.len() < 2 {
            return false;
        }
        let mut pieces_with_used = 0;
        for &start in &neighbours {
            if self.mark[start as usize] == self.generation {
                continue;
            }
            if self.flood(g, removed, used, v, start) {
                pieces_with_used += 1;
                if pieces_with_used >= 2 {
                    return true;
                }
            }
        }
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn graph_of(n: usize, edges: &[(u32, u32)]) -> Graph {
        let mut g = Graph::new(1);
        for i in 0..n {
            g.add_node(&[i as f64]);
        }
        for &(a, b) in edges {
            if a != b {
                g.add_edge(a, b);
            }
        }
        g
    }

    /// Nodes, edges, used-node flags, used-edge flags, lengths.
    type Case = (usize, Vec<(u32, u32)>, Vec<bool>, Vec<bool>, Vec<f64>);

    fn arb_case() -> impl Strategy<Value = Case> {
        (2usize..40).prop_flat_map(|n| {
            let edges = proptest::collection::vec((0..n as u32, 0..n as u32), 0..n * 3);
            (
                Just(n),
                edges,
                proptest::collection::vec(any::<bool>(), n),
                proptest::collection::vec(any::<bool>(), n * 3),
                proptest::collection::vec(0.0f64..1.0, n * 3),
            )
        })
    }

    /// Builds a case: the used edges are a random subset of the graph's edges, and
    /// lengths are random per edge.
    fn setup(
        n: usize,
        edges: &[(u32, u32)],
        used_edge_flags: &[bool],
    ) -> (Graph, HashSet<(u32, u32)>) {
        let g = graph_of(n, edges);
        let used = g
            .edges()
            .enumerate()
            .filter(|(k, _)| used_edge_flags[*k % used_edge_flags.len()])
            .map(|(_, e)| e)
            .collect();
        (g, used)
    }

    fn same_partition(a: &[u32], b: &[u32]) -> bool {
        a.iter()
            .zip(b)
            .all(|(x, y)| a.iter().zip(b).all(|(p, q)| (x == p) == (y == q)))
    }

    proptest! {
        #[test]
        fn edge_step_keeps_components_and_deletes_only_unused(
            (n, edges, used_nodes, flags, lens) in arb_case()
        ) {
            let (g0, used_edges) = setup(n, &edges, &flags);
            let length = |a: u32, b: u32| lens[(a as usize * 7 + b as usize) % lens.len()];
            let mut g = g0.clone();
            // Only step 2: mark every node used so step 3 deletes nothing but isolated.
            let all_used = vec![true; n];
            let report = prune_graph(&mut g, &all_used, &used_edges, length, false);
            prop_assert_eq!(report.after_edges.components, report.before.components);
            // Rebuild the graph after step 2 to compare partitions (isolated nodes
            // removed later renumber ids, so recompute from a fresh run of step 2).
            let mut g2 = g0.clone();
            let mut sets = UnionFind::new(n);
            for &(a, b) in &used_edges { sets.union(a, b); }
            let mut unused: Vec<_> = g0.edges().filter(|e| !used_edges.contains(e)).map(|(a, b)| (length(a, b), a, b)).collect();
            unused.sort_by(|x, y| x.0.total_cmp(&y.0).then((y.1, y.2).cmp(&(x.1, x.2))));
            for &(_, a, b) in &unused { if !sets.union(a, b) { g2.remove_edge(a, b); } }
            prop_assert!(same_partition(&g0.components().0, &g2.components().0));
            for e in g0.edges() {
                if !g2.has_edge(e.0, e.1) {
                    prop_assert!(!used_edges.contains(&e), "deleted a used edge {:?}", e);
                }
            }
            for &e in &used_edges {
                prop_assert!(g2.has_edge(e.0, e.1));
            }
            // The kept unused edges form a forest over the used structure: no cycle
            // among them once used edges are contracted.
            let kept_unused = g2.edges().filter(|e| !used_edges.contains(e)).count();
            let used_components = {
                let mut s = UnionFind::new(n);
                let mut c = n;
                for &(a, b) in &used_edges { if s.union(a, b) { c -= 1; } }
                c
            };
            prop_assert_eq!(kept_unused, used_components - g0.components().1);
            // The pruned graph itself is the naive reference's, in old ids (step 3
            // removed only isolated nodes, renumbering the rest in their old order).
            let old: Vec<u32> = report.old_ids.iter().map(|n| n.0).collect();
            let pruned: std::collections::BTreeSet<(u32, u32)> =
                g.edges().map(|(a, b)| (old[a as usize], old[b as usize])).collect();
            let naive: std::collections::BTreeSet<(u32, u32)> = g2.edges().collect();
            prop_assert_eq!(pruned, naive);
            let _ = used_nodes;
        }

        #[test]
        fn preserve_connectivity_keeps_used_nodes_connected(
            (n, edges, used_nodes, flags, lens) in arb_case()
        ) {
            let (g0, used_edges) = setup(n, &edges, &flags);
            let length = |a: u32, b: u32| lens[(a as usize * 7 + b as usize) % lens.len()];
            let (labels0, _) = g0.components();
            let mut g = g0.clone();
            let report = prune_graph(&mut g, &used_nodes, &used_edges, length, true);
            let old: Vec<u32> = report.old_ids.iter().map(|n| n.0).collect();
            let (labels, _) = g.components();
            // No edge refers to a removed node.
            for (a, b) in g.edges() {
                prop_assert!((a as usize) < g.len() && (b as usize) < g.len());
                prop_assert!(g0.has_edge(old[a as usize], old[b as usize]));
            }
            // Any two used nodes connected before are connected after (a used node
            // that was isolated from every other used node may be gone).
            let survivors: std::collections::HashMap<u32, u32> =
                old.iter().enumerate().map(|(new, &o)| (o, new as u32)).collect();
            for a in 0..n as u32 {
                for b in (a + 1)..n as u32 {
                    if used_nodes[a as usize] && used_nodes[b as usize]
                        && labels0[a as usize] == labels0[b as usize]
                    {
                        let (na, nb) = (survivors.get(&a), survivors.get(&b));
                        prop_assert!(na.is_some() && nb.is_some(), "used nodes {} {} lost", a, b);
                        prop_assert_eq!(labels[*na.unwrap() as usize], labels[*nb.unwrap() as usize]);
                    }
                }
            }
        }

        #[test]
        fn plain_pruning_removes_every_unused_and_isolated_node(
            (n, edges, used_nodes, flags, lens) in arb_case()
        ) {
            let (g0, used_edges) = setup(n, &edges, &flags);
            let length = |a: u32, b: u32| lens[(a as usize * 7 + b as usize) % lens.len()];
            let mut g = g0.clone();
            let report = prune_graph(&mut g, &used_nodes, &used_edges, length, false);
            prop_assert_eq!(report.preserved_nodes, 0);
            for (new, old) in report.old_ids.iter().enumerate() {
                prop_assert!(used_nodes[old.index()]);
                prop_assert!(!g.adjacency[new].is_empty());
            }
            for (a, b) in g.edges() {
                prop_assert!(g0.has_edge(report.old_ids[a as usize].0, report.old_ids[b as usize].0));
            }
        }
    }

    /// The spec's example: an unused node that is the only bridge between used ones is
    /// deleted by the paper's rule and kept with `preserve_connectivity`.
    #[test]
    fn bridge_node_is_kept_only_when_preserving() {
        // 0 – 1 – 2, only 0 and 2 used.
        let g0 = graph_of(3, &[(0, 1), (1, 2)]);
        let used = [true, false, true];
        let none = HashSet::new();
        let mut g = g0.clone();
        let plain = prune_graph(&mut g, &used, &none, |_, _| 1.0, false);
        assert_eq!(
            plain.after_isolated.nodes, 0,
            "both used nodes end isolated"
        );
        let mut g = g0.clone();
        let kept = prune_graph(&mut g, &used, &none, |_, _| 1.0, true);
        assert_eq!(kept.preserved_nodes, 1);
        assert_eq!(kept.after_isolated.nodes, 3);
        assert_eq!(kept.after_isolated.components, 1);
    }

    #[test]
    fn longest_unused_edge_goes_first() {
        // Triangle 0-1-2 with no used edge: the longest (0, 2) is deleted.
        let g0 = graph_of(3, &[(0, 1), (1, 2), (0, 2)]);
        let mut g = g0.clone();
        let len = |a: u32, b: u32| if (a, b) == (0, 2) { 5.0 } else { 1.0 };
        prune_graph(&mut g, &[true; 3], &HashSet::new(), len, false);
        assert!(g.has_edge(0, 1) && g.has_edge(1, 2) && !g.has_edge(0, 2));
        // Ties: the lower pair of ids is deleted first, so (0, 1) goes and the other
        // two are then needed.
        let mut g = g0.clone();
        prune_graph(&mut g, &[true; 3], &HashSet::new(), |_, _| 1.0, false);
        assert!(!g.has_edge(0, 1) && g.has_edge(0, 2) && g.has_edge(1, 2));
    }
}
