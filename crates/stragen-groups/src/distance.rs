//! Grouped distances: every distance is taken inside one group, one subgroup or a
//! set of groups, never across kinds of data by accident.
//!
//! The kernels work on slices and allocate nothing.

use crate::{GroupId, Layout};
use std::ops::Range;

/// Squared Euclidean distance of two slices of equal length.
#[inline]
pub fn squared_distance(a: &[f64], b: &[f64]) -> f64 {
    debug_assert_eq!(a.len(), b.len());
    let mut acc = [0.0; 4];
    let chunks = a.len() / 4;
    for i in 0..chunks {
        for k in 0..4 {
            let d = a[4 * i + k] - b[4 * i + k];
            acc[k] += d * d;
        }
    }
    let mut tail = 0.0;
    for i in 4 * chunks..a.len() {
        let d = a[i] - b[i];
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
    /// The set of the given groups of `layout`; `None` if one is not a group of it or
    /// the set is empty.
    pub fn new(layout: &Layout, ids: impl IntoIterator<Item = GroupId>) -> Option<GroupSet> {
        let mut ids: Vec<GroupId> = ids.into_iter().collect();
        ids.sort_unstable();
        ids.dedup();
        if ids.is_empty() || ids.iter().any(|&g| layout.check_group(g).is_none()) {
            return None;
        }
        let ranges = ids.iter().map(|&g| layout.group(g).range()).collect();
        Some(GroupSet { ids, ranges })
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
