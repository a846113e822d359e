//! The pruning edge step done the obvious way — one connectivity search per edge —
//! as the reference for `prune_used` (test) and its baseline (benchmark).

use std::collections::{HashSet, VecDeque};
use stragen_map::{Map, NodeId};

/// The edges kept by spec section 6, step 2, done literally: every unused edge, longest
/// first on η (ties: the lower pair of ids), is removed, and put back if a
/// breadth-first search no longer finds a path between its ends.
pub(crate) fn naive_kept_edges(map: &Map, used: &HashSet<(u32, u32)>) -> Vec<(u32, u32)> {
    let n = map.node_count();
    let eta = map.layout().group(map.params().given().eta).range();
    let length = |a: u32, b: u32| {
        let (x, y) = (
            &map.weight(NodeId(a))[eta.clone()],
            &map.weight(NodeId(b))[eta.clone()],
        );
        stragen_groups::distance(x, y)
    };
    let mut adjacency: Vec<HashSet<u32>> = vec![HashSet::new(); n];
    let mut unused = Vec::new();
    for (a, b) in map.edges() {
        adjacency[a.index()].insert(b.0);
        adjacency[b.index()].insert(a.0);
        if !used.contains(&(a.0, b.0)) {
            unused.push((length(a.0, b.0), a.0, b.0));
        }
    }
    unused.sort_by(|x, y| y.0.total_cmp(&x.0).then((x.1, x.2).cmp(&(y.1, y.2))));
    let mut seen = vec![u32::MAX; n];
    let mut queue = VecDeque::new();
    for (round, &(_, a, b)) in unused.iter().enumerate() {
        adjacency[a as usize].remove(&b);
        adjacency[b as usize].remove(&a);
        // Breadth-first search from a for b.
        let round = round as u32;
        queue.clear();
        queue.push_back(a);
        seen[a as usize] = round;
        let mut connected = false;
        while let Some(v) = queue.pop_front() {
            if v == b {
                connected = true;
                break;
            }
            for &w in &adjacency[v as usize] {
                if seen[w as usize] != round {
                    seen[w as usize] = round;
                    queue.push_back(w);
                }
            }
        }
        if !connected {
            adjacency[a as usize].insert(b);
            adjacency[b as usize].insert(a);
        }
    }
    let mut kept: Vec<(u32, u32)> = (0..n as u32)
        .flat_map(|a| {
            adjacency[a as usize]
                .iter()
                .filter(move |&&b| a < b)
                .map(move |&b| (a, b))
        })
        .collect();
    kept.sort_unstable();
    kept
}
