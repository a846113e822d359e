//! Grouped distances: every distance is taken inside one group, one subgroup or a
//! set of groups, never across kinds of data by accident.
//!
//! The kernels work on slices and allocate nothing.

use crate::GroupError;
use crate::{GroupId, Layout};
use std::ops::Range;

/// Squared Euclidean distance of two slices of equal length: four independent
/// accumulators over fixed-size blocks (no bounds checks, vectorizable), then the tail.
#[inline]
pub fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let (blocks_a, blocks_b) = (a.chunks_exact(4), b.chunks_exact(4));
    let (tail_a, tail_b) = (blocks_a.remainder(), blocks_b.remainder());
    let mut acc = [0.0; 4];
    for (x, y) in blocks_a.zip(blocks_b) {
        let x: &[f64; 4] = x.try_into().expect("blocks of 4");
        let y: &[f64; 4] = y.try_into().expect("blocks of 4");
        for k in 0..4 {
            let d = x[k] - y[k];
            acc[k] += d * d;
        }
    }
    let mut tail = 0.0;
    for (x, y) in tail_a.iter().zip(tail_b) {
        let d = x - y;
        tail += d * d;
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Euclidean distance of two slices of equal length.
#[inline]
pub fn distance(a: &[f64], b: &[f64]) -> f64 {
    squared_distance(a, b).sqrt()
}

/// A set of groups, sorted and without repeats; distances over a set are Euclidean
/// over the union of its groups' columns.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct GroupSet {
    ids: Vec<GroupId>,
    ranges: Vec<Range<usize>>,
}

impl GroupSet {
    /// The set of the given groups of `layout`.
    ///
    /// # Errors
    /// [`GroupError::NoGroups`] for an empty set, [`GroupError::UnknownGroup`] for an id
    /// that is not a group of the layout.
    pub fn new(
        layout: &Layout,
        ids: impl IntoIterator<Item = GroupId>,
    ) -> Result<GroupSet, GroupError> {
        let mut ids: Vec<GroupId> = ids.into_iter().collect();
        ids.sort_unstable();
        ids.dedup();
        if ids.is_empty() {
            return Err(GroupError::NoGroups);
        }
        if let Some(&id) = ids.iter().find(|&&g| layout.check_group(g).is_none()) {
            return Err(GroupError::UnknownGroup {
                id,
                groups: layout.groups().len(),
            });
        }
        let ranges = ids.iter().map(|&g| layout.group(g).range()).collect();
        Ok(GroupSet { ids, ranges })
    }

    /// All groups of a layout.
    pub fn all(layout: &Layout) -> GroupSet {
        GroupSet::new(layout, layout.group_ids()).expect("a layout has at least one group")
    }

    /// The groups in the set.
    pub fn ids(&self) -> &[GroupId] {
        &self.ids
    }

    /// The column ranges of the set's groups.
    pub fn ranges(&self) -> &[Range<usize>] {
        &self.ranges
    }

    /// `true` if the set holds `id`.
    pub fn contains(&self, id: GroupId) -> bool {
        self.ids.binary_search(&id).is_ok()
    }

    /// Squared distance of two full vectors over the set's columns.
    #[inline]
    pub fn squared_distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.ranges
            .iter()
            .map(|r| squared_distance(&a[r.clone()], &b[r.clone()]))
            .sum()
    }

    /// Distance of two full vectors over the set's columns.
    #[inline]
    pub fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        self.squared_distance(a, b).sqrt()
    }
}

impl Layout {
    /// Distance of two full vectors on group `g`.
    #[inline]
    pub fn group_distance(&self, g: GroupId, a: &[f64], b: &[f64]) -> f64 {
        let r = self.group(g).range();
        distance(&a[r.clone()], &b[r])
    }

    /// Distance of two full vectors on subgroup `k` of group `g`.
    #[inline]
    pub fn subgroup_distance(&self, g: GroupId, k: usize, a: &[f64], b: &[f64]) -> f64 {
        let r = self.group(g).subgroups()[k].range();
        distance(&a[r.clone()], &b[r])
    }
}
