//! An exact best-matching index over the η columns that follows insertions and moved
//! nodes: a k-d tree whose nodes keep bounding boxes, widened (never shrunk) when a
//! point moves, so every point always lies inside the boxes above it. Queries prune
//! a subtree only when its box is strictly farther than the current second best, so the
//! answers, ties included (lower id), are exactly those of the plain scan.

/// Points per leaf before it splits.
const LEAF: usize = 16;

#[derive(Clone, Debug)]
struct TreeNode {
    lo: Vec<f64>,
    hi: Vec<f64>,
    parent: u32,
    kind: Kind,
}

#[derive(Clone, Debug)]
enum Kind {
    Leaf(Vec<u32>),
    Inner {
        axis: usize,
        split: f64,
        left: u32,
        right: u32,
    },
}

/// The index. Points are identified by their node id and read from the caller's
/// row-major η buffer (`dim` values per point).
#[derive(Clone, Debug)]
pub(crate) struct EtaIndex {
    dim: usize,
    nodes: Vec<TreeNode>,
    leaf_of: Vec<u32>,
    built_with: usize,
}

use super::best::BestTwo;
use stragen_groups::squared_distance as dist_sq;

fn box_dist_sq(lo: &[f64], hi: &[f64], x: &[f64]) -> f64 {
    let mut s = 0.0;
    for ((&l, &h), &v) in lo.iter().zip(hi).zip(x) {
        let t = if v < l {
            l - v
        } else if v > h {
            v - h
        } else {
            0.0
        };
        s += t * t;
    }
    s
}

impl EtaIndex {
    /// Builds the index of all points of `eta` (row-major, `dim` per point).
    pub(crate) fn build(eta: &[f64], dim: usize) -> EtaIndex {
        let n = eta.len() / dim;
        let mut index = EtaIndex {
            dim,
            nodes: Vec::new(),
            leaf_of: vec![0; n],
            built_with: n,
        };
        let mut ids: Vec<u32> = (0..n as u32).collect();
        index.build_node(eta, &mut ids, u32::MAX);
        index
    }

    /// Points the index was last built with.
    pub(crate) fn built_with(&self) -> usize {
        self.built_with
    }

    fn point<'a>(&self, eta: &'a [f64], p: u32) -> &'a [f64] {
        &eta[p as usize * self.dim..(p as usize + 1) * self.dim]
    }

    fn bounds(&self, eta: &[f64], ids: &[u32]) -> (Vec<f64>, Vec<f64>) {
        let mut lo = vec![f64::INFINITY; self.dim];
        let mut hi = vec![f64::NEG_INFINITY; self.dim];
        for &p in ids {
            for (k, &v) in self.point(eta, p).iter().enumerate() {
                lo[k] = lo[k].min(v);
                hi[k] = hi[k].max(v);
            }
        }
        (lo, hi)
    }

    fn build_node(&mut self, eta: &[f64], ids: &mut [u32], parent: u32) -> u32 {
        let (lo, hi) = self.bounds(eta, ids);
        let me = self.nodes.len() as u32;
        if ids.len() <= LEAF {
            for &p in ids.iter() {
                self.leaf_of[p as usize] = me;
            }
            self.nodes.push(TreeNode {
                lo,
                hi,
                parent,
                kind: Kind::Leaf(ids.to_vec()),
            });
            return me;
        }
        let axis = (0..self.dim)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])))
            .expect("dim ≥ 1");
        let mid = ids.len() / 2;
        ids.select_nth_unstable_by(mid, |&a, &b| {
            self.point(eta, a)[axis].total_cmp(&self.point(eta, b)[axis])
        });
        let split = self.point(eta, ids[mid])[axis];
        self.nodes.push(TreeNode {
            lo,
            hi,
            parent,
            kind: Kind::Inner {
                axis,
                split,
                left: 0,
                right: 0,
            },
        });
        let (left_ids, right_ids) = ids.split_at_mut(mid);
        let left = self.build_node(eta, left_ids, me);
        let right = self.build_node(eta, right_ids, me);
        if let Kind::Inner {
            left: l, right: r, ..
        } = &mut self.nodes[me as usize].kind
        {
            *l = left;
            *r = right;
        }
        me
    }

    /// Widens the boxes from `node` up to the root to contain `x`.
    fn widen(&mut self, mut node: u32, x: &[f64]) {
        while node != u32::MAX {
            let n = &mut self.nodes[node as usize];
            let mut changed = false;
            for (k, &v) in x.iter().enumerate() {
                if v < n.lo[k] {
                    n.lo[k] = v;
                    changed = true;
                }
                if v > n.hi[k] {
                    n.hi[k] = v;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            node = n.parent;
        }
    }

    /// Point `p` (already appended to `eta`) joins the index.
    pub(crate) fn insert(&mut self, eta: &[f64], p: u32) {
        let dim = self.dim;
        let x = &eta[p as usize * dim..(p as usize + 1) * dim];
        let mut node = 0;
        while let Kind::Inner {
            axis,
            split,
            left,
            right,
        } = self.nodes[node as usize].kind
        {
            node = if x[axis] < split { left } else { right };
        }
        if self.leaf_of.len() <= p as usize {
            self.leaf_of.resize(p as usize + 1, 0);
        }
        self.leaf_of[p as usize] = node;
        if let Kind::Leaf(points) = &mut self.nodes[node as usize].kind {
            points.push(p);
        }
        self.widen(node, x);
        self.split_if_full(eta, node);
    }

    fn split_if_full(&mut self, eta: &[f64], leaf: u32) {
        let Kind::Leaf(points) = &self.nodes[leaf as usize].kind else {
            return;
        };
        if points.len() <= 2 * LEAF {
            return;
        }
        let mut ids = points.clone();
        let parent = self.nodes[leaf as usize].parent;
        // Build the leaf's points as a subtree, then move its root into the leaf's
        // slot (so the parent's link stays valid); the old root slot is left empty.
        let root = self.build_node(eta, &mut ids, parent);
        let moved = std::mem::replace(
            &mut self.nodes[root as usize],
            TreeNode {
                lo: Vec::new(),
                hi: Vec::new(),
                parent: u32::MAX,
                kind: Kind::Leaf(Vec::new()),
            },
        );
        self.nodes[leaf as usize] = moved;
        if let Kind::Inner { left, right, .. } = self.nodes[leaf as usize].kind {
            self.nodes[left as usize].parent = leaf;
            self.nodes[right as usize].parent = leaf;
        }
    }

    /// Point `p` moved to its current position in `eta`.
    pub(crate) fn moved(&mut self, eta: &[f64], p: u32) {
        let dim = self.dim;
        let x = &eta[p as usize * dim..(p as usize + 1) * dim];
        self.widen(self.leaf_of[p as usize], x);
    }

    /// Pushes an inner node's two children with their box distances to `x`, the farther
    /// first so the nearer is searched first.
    fn push_children(&self, stack: &mut Stack, left: u32, right: u32, x: &[f64]) {
        let (l, r) = (&self.nodes[left as usize], &self.nodes[right as usize]);
        let dl = box_dist_sq(&l.lo, &l.hi, x);
        let dr = box_dist_sq(&r.lo, &r.hi, x);
        if dl <= dr {
            stack.push((dr, right));
            stack.push((dl, left));
        } else {
            stack.push((dl, left));
            stack.push((dr, right));
        }
    }

    /// The two nearest points to `x`, (lower id on equal distances). Needs ≥ 2 points.
    pub(crate) fn two_nearest(&self, eta: &[f64], x: &[f64]) -> BestTwo {
        self.two_nearest_counted(eta, x).0
    }

    /// [`EtaIndex::two_nearest`] and the number of points whose distance it computed.
    pub(crate) fn two_nearest_counted(&self, eta: &[f64], x: &[f64]) -> (BestTwo, usize) {
        let mut examined = 0;
        let mut best = BestTwo::NONE;
        // Depth-first: the stack holds at most about one entry per level, so a fixed
        // array serves (no allocation per query); a degenerate tree spills to the heap.
        let mut stack = Stack::default();
        stack.push((0.0, 0));
        while let Some((bound, node)) = stack.pop() {
            if bound > best.second_sq {
                continue;
            }
            match &self.nodes[node as usize].kind {
                Kind::Leaf(points) => {
                    examined += points.len();
                    for &p in points {
                        best.offer(p, dist_sq(self.point(eta, p), x));
                    }
                }
                Kind::Inner { left, right, .. } => self.push_children(&mut stack, *left, *right, x),
            }
        }
        (best, examined)
    }

    /// The `k` nearest points to `x`, nearest first, ties to the lower id: exactly the
    /// first `k` of every point sorted by (squared distance, id). A subtree is skipped
    /// only when its box is strictly farther than the current k-th, so ties are kept.
    pub(crate) fn k_nearest(&self, eta: &[f64], x: &[f64], k: usize) -> Vec<(u32, f64)> {
        use std::collections::BinaryHeap;
        /// (squared distance, id), ordered as the answer is: the heap's top is the worst.
        #[derive(PartialEq)]
        struct Near(f64, u32);
        impl Eq for Near {}
        impl PartialOrd for Near {
            fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(other))
            }
        }
        impl Ord for Near {
            fn cmp(&self, other: &Self) -> std::cmp::Ordering {
                self.0.total_cmp(&other.0).then(self.1.cmp(&other.1))
            }
        }
        if k == 0 {
            return Vec::new();
        }
        let mut heap: BinaryHeap<Near> = BinaryHeap::with_capacity(k + 1);
        let mut stack = Stack::default();
        stack.push((0.0, 0));
        while let Some((bound, node)) = stack.pop() {
            if heap.len() == k && heap.peek().is_some_and(|w| bound > w.0) {
                continue;
            }
            match &self.nodes[node as usize].kind {
                Kind::Leaf(points) => {
                    for &p in points {
                        let near = Near(dist_sq(self.point(eta, p), x), p);
                        if heap.len() < k {
                            heap.push(near);
                        } else if heap.peek().is_some_and(|w| near < *w) {
                            heap.pop();
                            heap.push(near);
                        }
                    }
                }
                Kind::Inner { left, right, .. } => self.push_children(&mut stack, *left, *right, x),
            }
        }
        heap.into_sorted_vec()
            .into_iter()
            .map(|Near(d, p)| (p, d))
            .collect()
    }

    /// `true` if the tree prunes well on these points: 32 probes, each halfway between
    /// two consecutive points (a stand-in for a stimulus near the map, not on a node),
    /// examine on average under a quarter of all points. In many effective dimensions a
    /// k-d tree prunes little and the plain scan is faster.
    pub(crate) fn prunes_well(&self, eta: &[f64]) -> bool {
        let n = eta.len() / self.dim;
        let probes: Vec<Vec<f64>> = (0..32)
            .map(|k| {
                let p = (k * (n - 1) / 32) as u32;
                let (a, b) = (self.point(eta, p), self.point(eta, p + 1));
                a.iter().zip(b).map(|(x, y)| 0.5 * (x + y)).collect()
            })
            .collect();
        let examined: usize = probes
            .iter()
            .map(|x| self.two_nearest_counted(eta, x).1)
            .sum();
        examined * 4 < probes.len() * n
    }
}

/// A stack of (box distance, tree node) in a fixed array, spilling to a `Vec` only if a
/// degenerate tree is deeper than the array.
struct Stack {
    inline: [(f64, u32); 64],
    len: usize,
    spill: Vec<(f64, u32)>,
}

impl Default for Stack {
    fn default() -> Self {
        Stack {
            inline: [(0.0, 0); 64],
            len: 0,
            spill: Vec::new(),
        }
    }
}

impl Stack {
    fn push(&mut self, item: (f64, u32)) {
        if self.len < self.inline.len() {
            self.inline[self.len] = item;
            self.len += 1;
        } else {
            self.spill.push(item);
        }
    }

    fn pop(&mut self) -> Option<(f64, u32)> {
        if let Some(item) = self.spill.pop() {
            return Some(item);
        }
        if self.len == 0 {
            return None;
        }
        self.len -= 1;
        Some(self.inline[self.len])
    }
}
