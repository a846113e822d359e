//! The map's graph: nodes with weight vectors and firing counts, undirected edges.

use serde::{Deserialize, Serialize};
use std::fmt;

/// A node of a [`Map`](crate::Map).
///
/// Ids are dense, 0..node_count. **Stability:** training only appends nodes, so an id
/// stays valid and names the same node for the whole training. Pruning removes nodes
/// and renumbers the survivors densely *in their old order* (a node with a smaller old
/// id keeps a smaller new id); [`PruneReport::old_ids`](crate::PruneReport) maps new
/// ids back to old ones. Ids are saved as-is in map files.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct NodeId(pub u32);

impl NodeId {
    /// The id as an index.
    pub const fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for NodeId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "n{}", self.0)
    }
}

/// Nodes (weights of dimension `dim`, firing counts) and undirected edges as sorted
/// adjacency lists.
#[derive(Clone, Debug, PartialEq, Default)]
pub(crate) struct Graph {
    pub(crate) dim: usize,
    /// Row-major weights, `dim` per node.
    pub(crate) weights: Vec<f64>,
    pub(crate) firings: Vec<u64>,
    pub(crate) adjacency: Vec<Vec<u32>>,
    pub(crate) edge_count: usize,
}

impl Graph {
    pub(crate) fn new(dim: usize) -> Graph {
        Graph {
            dim,
            ..Graph::default()
        }
    }

    pub(crate) fn len(&self) -> usize {
        self.firings.len()
    }

    #[inline]
    pub(crate) fn weight(&self, n: u32) -> &[f64] {
        let i = n as usize * self.dim;
        &self.weights[i..i + self.dim]
    }

    pub(crate) fn weight_mut(&mut self, n: u32) -> &mut [f64] {
        let i = n as usize * self.dim;
        &mut self.weights[i..i + self.dim]
    }

    pub(crate) fn add_node(&mut self, w: &[f64]) -> u32 {
        debug_assert_eq!(w.len(), self.dim);
        let id = self.len() as u32;
        self.weights.extend_from_slice(w);
        self.firings.push(0);
        self.adjacency.push(Vec::new());
        id
    }

    pub(crate) fn has_edge(&self, a: u32, b: u32) -> bool {
        self.adjacency[a as usize].binary_search(&b).is_ok()
    }

    /// Adds the edge a–b if absent; `true` if it was added.
    pub(crate) fn add_edge(&mut self, a: u32, b: u32) -> bool {
        debug_assert_ne!(a, b);
        let list = &mut self.adjacency[a as usize];
        match list.binary_search(&b) {
            Ok(_) => false,
            Err(pos) => {
                list.insert(pos, b);
                let other = &mut self.adjacency[b as usize];
                let pos = other.binary_search(&a).unwrap_err();
                other.insert(pos, a);
                self.edge_count += 1;
                true
            }
        }
    }

    /// Removes the edge a–b if present; `true` if it was there.
    pub(crate) fn remove_edge(&mut self, a: u32, b: u32) -> bool {
        let list = &mut self.adjacency[a as usize];
        match list.binary_search(&b) {
            Ok(pos) => {
                list.remove(pos);
                let other = &mut self.adjacency[b as usize];
                let pos = other.binary_search(&a).expect("adjacency is symmetric");
                other.remove(pos);
                self.edge_count -= 1;
                true
            }
            Err(_) => false,
        }
    }

    /// Removes many edges at once (each present, listed once): O(R log R + E), where
    /// one `remove_edge` each would shift the lists R times.
    pub(crate) fn remove_edges(&mut self, edges: &[(u32, u32)]) {
        let mut ends: Vec<(u32, u32)> = edges.iter().flat_map(|&(a, b)| [(a, b), (b, a)]).collect();
        ends.sort_unstable();
        for run in ends.chunk_by(|x, y| x.0 == y.0) {
            let list = &mut self.adjacency[run[0].0 as usize];
            // Both sorted: a merge drops the listed neighbours.
            let mut gone = run.iter().map(|&(_, m)| m).peekable();
            list.retain(|&m| {
                while gone.peek().is_some_and(|&g| g < m) {
                    gone.next();
                }
                gone.peek() != Some(&m)
            });
        }
        self.edge_count -= edges.len();
    }

    /// Every edge once, as (lower, higher) id, in increasing order.
    pub(crate) fn edges(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        self.adjacency.iter().enumerate().flat_map(|(a, list)| {
            list.iter()
                .filter(move |&&b| b > a as u32)
                .map(move |&b| (a as u32, b))
        })
    }

    /// Component label of every node (labels 0.. in order of their lowest node) and
    /// the number of components.
    pub(crate) fn components(&self) -> (Vec<u32>, usize) {
        let mut label = vec![u32::MAX; self.len()];
        let mut stack = Vec::new();
        let mut count = 0;
        for start in 0..self.len() {
            if label[start] != u32::MAX {
                continue;
            }
            label[start] = count;
            stack.push(start as u32);
            while let Some(n) = stack.pop() {
                for &m in &self.adjacency[n as usize] {
                    if label[m as usize] == u32::MAX {
                        label[m as usize] = count;
                        stack.push(m);
                    }
                }
            }
            count += 1;
        }
        (label, count as usize)
    }

    /// The number of components of the subgraph of the nodes with `keep[n]`.
    pub(crate) fn components_among(&self, keep: &[bool]) -> usize {
        let mut seen: Vec<bool> = keep.iter().map(|k| !k).collect();
        let mut stack = Vec::new();
        let mut count = 0;
        for start in 0..self.len() {
            if seen[start] {
                continue;
            }
            seen[start] = true;
            stack.push(start as u32);
            while let Some(n) = stack.pop() {
                for &m in &self.adjacency[n as usize] {
                    if !seen[m as usize] {
                        seen[m as usize] = true;
                        stack.push(m);
                    }
                }
            }
            count += 1;
        }
        count
    }

    /// Keeps the nodes with `keep[n]`, renumbered densely in order, and their edges.
    /// Returns the old id of every new node.
    pub(crate) fn retain(&mut self, keep: &[bool]) -> Vec<u32> {
        let mut new_id = vec![u32::MAX; self.len()];
        let mut old_ids = Vec::new();
        for (n, &k) in keep.iter().enumerate() {
            if k {
                new_id[n] = old_ids.len() as u32;
                old_ids.push(n as u32);
            }
        }
        // In place: survivors move down (new id ≤ old id), and each adjacency list is
        // filtered and renamed where it lies; renaming is increasing, so it stays sorted.
        let dim = self.dim;
        let mut old_lists = std::mem::take(&mut self.adjacency);
        let mut ends = 0;
        for (new, &old) in old_ids.iter().enumerate() {
            let old = old as usize;
            if new != old {
                self.weights
                    .copy_within(old * dim..(old + 1) * dim, new * dim);
                self.firings[new] = self.firings[old];
            }
            let mut list = std::mem::take(&mut old_lists[old]);
            list.retain_mut(|m| {
                let id = new_id[*m as usize];
                *m = id;
                id != u32::MAX
            });
            ends += list.len();
            self.adjacency.push(list);
        }
        self.weights.truncate(old_ids.len() * dim);
        self.firings.truncate(old_ids.len());
        self.edge_count = ends / 2;
        old_ids
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edges_are_symmetric_and_counted_once() {
        let mut g = Graph::new(1);
        for x in 0..4 {
            g.add_node(&[x as f64]);
        }
        assert!(g.add_edge(0, 2));
        assert!(!g.add_edge(2, 0));
        assert!(g.add_edge(3, 2));
        assert_eq!(g.edge_count, 2);
        assert_eq!(g.edges().collect::<Vec<_>>(), vec![(0, 2), (2, 3)]);
        assert!(g.remove_edge(2, 0));
        assert!(!g.remove_edge(0, 2));
        assert_eq!(g.edge_count, 1);
        let (labels, count) = g.components();
        assert_eq!(count, 3);
        assert_eq!(labels, vec![0, 1, 2, 2]);
        let old = g.retain(&[false, true, true, true]);
        assert_eq!(old, vec![1, 2, 3]);
        assert_eq!(g.edges().collect::<Vec<_>>(), vec![(1, 2)]);
        assert_eq!(g.weight(0), &[1.0]);
    }
}
