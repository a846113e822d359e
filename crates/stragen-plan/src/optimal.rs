//! Criterion-optimal planning: Dijkstra over the map's own adjacency.

use crate::{Criterion, Details, Path, PlanError, no_route, unknown_node};
use std::collections::BinaryHeap;
use stragen_map::{Map, NodeId};

/// A heap entry: a cost and a node as one integer, `!(cost bits << 32 | node)`. Costs
/// are sums of non-negative finite edge costs, so they are `+0.0` or positive, where the
/// bits' order is `f64::total_cmp`'s; complemented, the max-heap pops the least cost
/// first, ties to the lower id — one branch-free 128-bit compare per sift step.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
struct Entry(u128);

impl Entry {
    fn new(cost: f64, node: u32) -> Entry {
        debug_assert!(cost.is_sign_positive() && cost.is_finite(), "{cost}");
        Entry(!((u128::from(cost.to_bits()) << 32) | u128::from(node)))
    }

    fn cost(self) -> f64 {
        f64::from_bits((!self.0 >> 32) as u64)
    }

    fn node(self) -> u32 {
        !self.0 as u32
    }
}

/// The exact minimum-cost path from `start` to `target`, an edge costing
/// [`Criterion::edge_cost`] (beyond the paper, whose diffusion minimizes hops).
///
/// # Arguments
/// * `map` — the map, read only.
/// * `start`, `target` — nodes of the map.
/// * `criterion` — the edge cost.
///
/// # Returns
/// The [`Path`] (its [`Details::Optimal`] carries the cost under the criterion);
/// [`PlanError::NoRoute`] if the two are not connected.
///
/// # Complexity
/// O((N + E) log N) time, O(N) memory; edge costs are computed on the fly from the
/// nodes' vectors, no graph is copied.
///
/// # Example
/// ```
/// # use stragen_groups::{Layout, Normalization};
/// # use stragen_map::{Map, MapParams, NodeId};
/// # use stragen_plan::{Criterion, optimal_path};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#).unwrap();
/// # let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
/// # let params = MapParams::default().check(&layout).unwrap();
/// // A square 0-1-2 with a long diagonal 0-2.
/// let map = Map::from_parts(layout.clone(), norm, params, vec![0.0, 0.1, 0.2], &[(0, 1), (1, 2), (0, 2)]).unwrap();
/// let criterion = Criterion::named(&layout, "p").unwrap();
/// let path = optimal_path(&map, NodeId(0), NodeId(2), &criterion).unwrap();
/// assert_eq!(path.nodes, vec![NodeId(0), NodeId(2)]);
/// assert!((path.cost("p").unwrap() - 0.2).abs() < 1e-15);
/// ```
pub fn optimal_path(
    map: &Map,
    start: NodeId,
    target: NodeId,
    criterion: &Criterion,
) -> Result<Path, PlanError> {
    if let Some(e) = unknown_node(map, &[start, target]) {
        return Err(e);
    }
    // The search itself finds whether the two are connected: the components are only
    // labelled (O(N + E)) for the error when they are not.
    match dijkstra(map, start, target, criterion, |n| map.neighbor_indices(n)) {
        Some((nodes, cost)) => Ok(optimal(map, nodes, criterion, cost)),
        None => Err(no_route(start, target, &map.components().0)),
    }
}

fn optimal(map: &Map, nodes: Vec<NodeId>, criterion: &Criterion, cost: f64) -> Path {
    Path::new(
        map,
        nodes,
        Details::Optimal {
            criterion: criterion.name().to_owned(),
            cost,
        },
    )
}

/// The optimal path between two nodes known to be connected.
pub(crate) fn found(map: &Map, start: NodeId, target: NodeId, criterion: &Criterion) -> Path {
    let (nodes, cost) = dijkstra(map, start, target, criterion, |n| map.neighbor_indices(n))
        .expect("start and target are connected");
    optimal(map, nodes, criterion, cost)
}

/// Dijkstra proper over the adjacency `neighbors` (the map's own, or a roadmap's), an
/// edge costing the criterion between its nodes' vectors; `None` if the target is
/// unreachable.
pub(crate) fn dijkstra<'a>(
    map: &Map,
    start: NodeId,
    target: NodeId,
    criterion: &Criterion,
    neighbors: impl Fn(NodeId) -> &'a [u32],
) -> Option<(Vec<NodeId>, f64)> {
    // Per node: the best cost found and the node it came from, side by side (one
    // cache line per relaxation).
    let mut best = vec![(f64::INFINITY, u32::MAX); map.node_count()];
    let mut heap = BinaryHeap::new();
    best[start.index()].0 = 0.0;
    heap.push(Entry::new(0.0, start.0));
    while let Some(entry) = heap.pop() {
        let (cost, node) = (entry.cost(), entry.node());
        if node == target.0 {
            break;
        }
        if cost > best[node as usize].0 {
            continue;
        }
        let here = map.weight(NodeId(node));
        for &m in neighbors(NodeId(node)) {
            // Edge costs are non-negative, so `cost + w ≥ cost` even rounded: a neighbour
            // already at `cost` or less (settled, or its parent) cannot improve, and its
            // edge cost — two vectors' distance and a square root — is not computed.
            let slot = &mut best[m as usize];
            if slot.0 <= cost {
                continue;
            }
            let c = cost + criterion.cost_between(here, map.weight(NodeId(m)));
            if c < slot.0 {
                *slot = (c, node);
                heap.push(Entry::new(c, m));
            }
        }
    }
    let cost = best[target.index()].0;
    if !cost.is_finite() {
        return None;
    }
    Some((walk_back(start, target, |n| best[n as usize].1), cost))
}

/// Dijkstra on (a length outside the known set, the criterion) compared
/// lexicographically: `unknown(node, index)` is the first cost of the edge from `node`
/// to its `index`-th neighbour. Ties of both to the lower node id. `None` if the target
/// is unreachable.
pub(crate) fn dijkstra_lexicographic<'a>(
    map: &Map,
    start: NodeId,
    target: NodeId,
    criterion: &Criterion,
    neighbors: impl Fn(NodeId) -> &'a [u32],
    unknown: impl Fn(NodeId, usize) -> f64,
) -> Option<(Vec<NodeId>, (f64, f64))> {
    #[derive(PartialEq)]
    struct Lex(f64, f64, u32);
    impl Eq for Lex {}
    impl PartialOrd for Lex {
        fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(other))
        }
    }
    impl Ord for Lex {
        // Reversed: the max-heap pops the least first.
        fn cmp(&self, other: &Self) -> std::cmp::Ordering {
            other
                .0
                .total_cmp(&self.0)
                .then(other.1.total_cmp(&self.1))
                .then(other.2.cmp(&self.2))
        }
    }
    let less = |a: (f64, f64), b: (f64, f64)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
    let mut best = vec![((f64::INFINITY, f64::INFINITY), u32::MAX); map.node_count()];
    let mut heap = BinaryHeap::new();
    best[start.index()].0 = (0.0, 0.0);
    heap.push(Lex(0.0, 0.0, start.0));
    while let Some(Lex(u, c, node)) = heap.pop() {
        if node == target.0 {
            break;
        }
        if less(best[node as usize].0, (u, c)) {
            continue;
        }
        let here = map.weight(NodeId(node));
        for (at, &m) in neighbors(NodeId(node)).iter().enumerate() {
            let next = (
                u + unknown(NodeId(node), at),
                c + criterion.cost_between(here, map.weight(NodeId(m))),
            );
            let slot = &mut best[m as usize];
            if less(next, slot.0) {
                *slot = (next, node);
                heap.push(Lex(next.0, next.1, m));
            }
        }
    }
    let cost = best[target.index()].0;
    if !cost.0.is_finite() {
        return None;
    }
    Some((walk_back(start, target, |n| best[n as usize].1), cost))
}

/// The path from `start` to `target` by each node's `parent`, read back from the target.
fn walk_back(start: NodeId, target: NodeId, parent: impl Fn(u32) -> u32) -> Vec<NodeId> {
    let mut path = vec![target];
    let mut at = target.0;
    while at != start.0 {
        at = parent(at);
        path.push(NodeId(at));
    }
    path.reverse();
    path
}

/// The path of fewest hops between two nodes (breadth-first, lower ids first); `None`
/// when they are not connected.
pub(crate) fn hops_path(map: &Map, start: NodeId, target: NodeId) -> Option<Vec<NodeId>> {
    let mut parent = vec![u32::MAX; map.node_count()];
    parent[start.index()] = start.0;
    let mut queue = std::collections::VecDeque::from([start.0]);
    while let Some(n) = queue.pop_front() {
        if n == target.0 {
            return Some(walk_back(start, target, |n| parent[n as usize]));
        }
        for &m in map.neighbor_indices(NodeId(n)) {
            if parent[m as usize] == u32::MAX {
                parent[m as usize] = n;
                queue.push_back(m);
            }
        }
    }
    None
}
