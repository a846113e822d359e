//! BFS layers around the target, found lazily, with their adjacency as jagged diagonals.

use stragen_map::{Map, NodeId};

/// BFS layers around the target, discovered lazily, in a local numbering where layer
/// d is the contiguous range `layer_start[d]..layer_start[d + 1]`, its nodes by
/// decreasing degree (ties in BFS order).
///
/// Every layer but the last has its adjacency stored as jagged diagonals: slot s of
/// layer d lists the s-th neighbour (in the map's order) of each of the layer's first
/// nodes that have more than s neighbours, so that a step adds one slot at a time over
/// a contiguous run of nodes.
///
/// A layer's neighbours lie in its *window*, layers d − 1, d and d + 1. When the window
/// holds at most [`WINDOW`] nodes (nearly always: the layers of a 10⁵-node grid hold a
/// few hundred), the layer is *narrow* and each entry is a `u16`, the neighbour's local
/// number less `window[d]` — the window's start, placed as late as it can be
/// (`layer_start[d + 2] − WINDOW`, or 0), so that `WINDOW` energies from it are always
/// numbered once the map has that many: the step reads them through a fixed-size array
/// and needs neither a bounds check nor a shift. A *wide* layer's entries are `u32`
/// local numbers.
pub(super) struct Layers<'m> {
    pub(super) map: &'m Map,
    pub(super) local_of: Vec<u32>,
    pub(super) node_of: Vec<u32>,
    pub(super) layer_start: Vec<u32>,
    pub(super) layer_of: Vec<u32>,
    /// Layer d's slots are `narrow[slot_start[s]..slot_start[s + 1]]` (or `wide[..]`)
    /// for s in `slots[d].0..slots[d].1`.
    pub(super) slots: Vec<(u32, u32)>,
    pub(super) slot_start: Vec<u32>,
    pub(super) narrow: Vec<u16>,
    pub(super) wide: Vec<u32>,
    /// Per layer with slots: is it wide (its entries in `wide`)?
    pub(super) is_wide: Vec<bool>,
    /// Per layer with slots: the local number its narrow entries count from (0 if wide).
    pub(super) window: Vec<u32>,
    /// Per layer with slots: has it an edge between two of its own nodes?
    pub(super) intra: Vec<bool>,
    /// Scratch: the layer being discovered, in map ids.
    pub(super) fresh: Vec<u32>,
}

pub(super) const UNSEEN: u32 = u32::MAX;
/// Nodes a narrow layer's window may hold: its entries are `u16`.
pub(super) const WINDOW: usize = 1 << 16;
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
            slots: Vec::new(),
            slot_start: vec![0],
            narrow: Vec::new(),
            wide: Vec::new(),
            is_wide: Vec::new(),
            window: Vec::new(),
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

    /// The slots of layer d (which has rows and is narrow), each a run of entries.
    pub(super) fn narrow_slots(&self, d: usize) -> impl Iterator<Item = &[u16]> + '_ {
        self.slot_ranges(d).map(|r| &self.narrow[r])
    }

    /// The slots of layer d (which has rows and is wide), each a run of entries.
    pub(super) fn wide_slots(&self, d: usize) -> impl Iterator<Item = &[u32]> + '_ {
        self.slot_ranges(d).map(|r| &self.wide[r])
    }

    fn slot_ranges(&self, d: usize) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
        let (first, end) = self.slots[d];
        (first as usize..end as usize)
            .map(|s| self.slot_start[s] as usize..self.slot_start[s + 1] as usize)
    }

    /// The local numbers of the neighbours of the node at position `p` of layer d (which
    /// has rows), in the map's order.
    pub(super) fn neighbors(&self, d: usize, p: usize, f: &mut dyn FnMut(u32)) {
        if self.is_wide[d] {
            for slot in self.wide_slots(d) {
                let Some(&x) = slot.get(p) else { break };
                f(x);
            }
        } else {
            let base = self.window[d];
            for slot in self.narrow_slots(d) {
                let Some(&x) = slot.get(p) else { break };
                f(base + u32::from(x));
            }
        }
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
        let first = self.layer_start[d.saturating_sub(1)] as usize;
        let end = self.node_of.len();
        let base = end.saturating_sub(WINDOW);
        let wide = first < base;
        let filled = |l: &Self| if wide { l.wide.len() } else { l.narrow.len() };
        // Slot ranges run on from the last one; a layer of the other kind starts anew.
        if self.slot_start.last().copied() != Some(filled(self) as u32) {
            self.slot_start.push(filled(self) as u32);
        }
        let first_slot = self.slot_start.len() as u32 - 1;
        let mut intra = false;
        for s in 0..width {
            for k in range.clone() {
                let neighbours = self.map.neighbor_indices(NodeId(self.node_of[k]));
                let Some(&m) = neighbours.get(s) else { break };
                let j = self.local_of[m as usize];
                intra |= self.layer_of[j as usize] as usize == d;
                if wide {
                    self.wide.push(j);
                } else {
                    // In the window: base <= first <= j < end <= base + WINDOW.
                    self.narrow.push((j as usize - base) as u16);
                }
            }
            self.slot_start.push(filled(self) as u32);
        }
        self.slots
            .push((first_slot, self.slot_start.len() as u32 - 1));
        self.is_wide.push(wide);
        self.window.push(if wide { 0 } else { base as u32 });
        self.intra.push(intra);
        self.node_of.len() - before
    }
}
