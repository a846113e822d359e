//! BFS layers around the target, found lazily, with their adjacency as jagged diagonals.

use stragen_map::{Map, NodeId};

/// BFS layers around the target, discovered lazily, in a local numbering where layer
/// d is the contiguous range `layer_start[d]..layer_start[d + 1]`, its nodes by
/// decreasing degree (ties in BFS order).
///
/// Every layer but the last has its adjacency stored as jagged diagonals: slot s of
/// layer d lists the s-th neighbour (in the map's order) of each of the layer's first
/// nodes that have more than s neighbours, so that a step adds one slot at a time over
/// a contiguous run of nodes. Each entry is `local << 2 | (layer difference + 1)`.
pub(super) struct Layers<'m> {
    pub(super) map: &'m Map,
    pub(super) local_of: Vec<u32>,
    pub(super) node_of: Vec<u32>,
    pub(super) layer_start: Vec<u32>,
    pub(super) layer_of: Vec<u32>,
    /// Layer d's slots are `entries[slot_start[s]..slot_start[s + 1]]` for s in
    /// `slot_base[d]..slot_base[d + 1]`.
    pub(super) slot_base: Vec<u32>,
    pub(super) slot_start: Vec<u32>,
    pub(super) entries: Vec<u32>,
    /// Per layer with slots: has it an edge between two of its own nodes?
    pub(super) intra: Vec<bool>,
    /// Scratch: the layer being discovered, in map ids.
    pub(super) fresh: Vec<u32>,
}

pub(super) const UNSEEN: u32 = u32::MAX;
pub(super) const PENDING: u32 = u32::MAX - 1;

impl<'m> Layers<'m> {
    pub(super) fn new(map: &'m Map, target: NodeId) -> Layers<'m> {
        let mut local_of = vec![UNSEEN; map.node_count()];
        local_of[target.index()] = 0;
        Layers {
            map,
            local_of,
            node_of: vec![target.0],
            layer_start: vec![0, 1],
            layer_of: vec![0],
            slot_base: vec![0],
            slot_start: vec![0],
            entries: Vec::new(),
            intra: Vec::new(),
            fresh: Vec::new(),
        }
    }

    /// Layers discovered so far (the last may be empty: the component is exhausted).
    pub(super) fn discovered(&self) -> usize {
        self.layer_start.len() - 1
    }

    pub(super) fn range(&self, d: usize) -> std::ops::Range<usize> {
        self.layer_start[d] as usize..self.layer_start[d + 1] as usize
    }

    /// The slots of layer d (which has rows), each a run of entries.
    pub(super) fn slots(&self, d: usize) -> impl Iterator<Item = &[u32]> + '_ {
        let slots = self.slot_base[d] as usize..self.slot_base[d + 1] as usize;
        slots.map(|s| &self.entries[self.slot_start[s] as usize..self.slot_start[s + 1] as usize])
    }

    /// Discovers layer `discovered()` from the last one, then builds the last one's rows.
    /// Returns the number of nodes added.
    pub(super) fn grow(&mut self) -> usize {
        let d = self.discovered() - 1;
        let before = self.node_of.len();
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        for k in self.range(d) {
            for &m in self.map.neighbor_indices(NodeId(self.node_of[k])) {
                if self.local_of[m as usize] == UNSEEN {
                    self.local_of[m as usize] = PENDING;
                    fresh.push(m);
                }
            }
        }
        fresh.sort_by_key(|&m| std::cmp::Reverse(self.map.degree(NodeId(m))));
        for &m in &fresh {
            self.local_of[m as usize] = self.node_of.len() as u32;
            self.node_of.push(m);
            self.layer_of.push(d as u32 + 1);
        }
        self.fresh = fresh;
        self.layer_start.push(self.node_of.len() as u32);
        // Layer d's jagged diagonals.
        let range = self.range(d);
        let width = range
            .clone()
            .next()
            .map_or(0, |k| self.map.degree(NodeId(self.node_of[k])));
        let mut intra = false;
        for s in 0..width {
            for k in range.clone() {
                let neighbours = self.map.neighbor_indices(NodeId(self.node_of[k]));
                let Some(&m) = neighbours.get(s) else { break };
                let j = self.local_of[m as usize];
                let rel = self.layer_of[j as usize] + 1 - d as u32;
                intra |= rel == 1;
                self.entries.push(j << 2 | rel);
            }
            self.slot_start.push(self.entries.len() as u32);
        }
        self.slot_base.push(self.slot_start.len() as u32 - 1);
        self.intra.push(intra);
        self.node_of.len() - before
    }
}
