//! The activity of a stimulus at a node and the threshold that decides insertion
//! (spec section 3).

use crate::GroupError;
use crate::{GroupId, Layout};
use std::ops::Range;

/// Per-subgroup activity thresholds of the activity group ζ:
/// ā_k = exp(−P·√D_ζk), where √D_ζk is the largest distance inside the unit
/// hypercube of subgroup k.
///
/// # Example
/// ```
/// use stragen_groups::{ActivityThresholds, GroupId, Layout};
/// # let json = r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "A", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}, {"name": "z", "unit": "m"}]}]}]}"#;
/// # let layout = Layout::from_json(json).unwrap();
/// let a = ActivityThresholds::new(&layout, GroupId(0), 0.01).unwrap();
/// assert!((a.thresholds()[0] - (-0.01 * 3f64.sqrt()).exp()).abs() < 1e-15);
/// let node = [0.5, 0.5, 0.5];
/// assert!(!a.needs_new_node(&[0.51, 0.5, 0.5], &node)); // 0.01 < 0.0173
/// assert!(a.needs_new_node(&[0.52, 0.5, 0.5], &node));
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ActivityThresholds {
    group: GroupId,
    ranges: Vec<Range<usize>>,
    thresholds: Vec<f64>,
}

impl ActivityThresholds {
    /// Thresholds for group `zeta` of `layout` with activity percentage `p` (0 < p < 1).
    ///
    /// # Errors
    /// [`GroupError::UnknownGroup`] if `zeta` is not a group of the layout,
    /// [`GroupError::ActivityPercentage`] if `p` is outside (0, 1).
    pub fn new(layout: &Layout, zeta: GroupId, p: f64) -> Result<ActivityThresholds, GroupError> {
        layout.check_group(zeta).ok_or(GroupError::UnknownGroup {
            id: zeta,
            groups: layout.groups().len(),
        })?;
        if !(p > 0.0 && p < 1.0) {
            return Err(GroupError::ActivityPercentage { p });
        }
        let subgroups = layout.group(zeta).subgroups();
        Ok(ActivityThresholds {
            group: zeta,
            ranges: subgroups.iter().map(|s| s.range()).collect(),
            thresholds: subgroups
                .iter()
                .map(|s| (-p * (s.dim() as f64).sqrt()).exp())
                .collect(),
        })
    }

    /// The activity group ζ.
    pub fn group(&self) -> GroupId {
        self.group
    }

    /// ā_k for each subgroup k of ζ.
    pub fn thresholds(&self) -> &[f64] {
        &self.thresholds
    }

    /// Activities a_k = exp(−‖ξ_ζk − w_ζk‖) of a stimulus `xi` at a node `w` (full
    /// vectors), into `out` (one per subgroup).
    pub fn activities(&self, xi: &[f64], w: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.ranges) {
            *o = (-crate::distance(&xi[r.clone()], &w[r.clone()])).exp();
        }
    }

    /// `true` if some activity is below its threshold: a_k < ā_k for some k.
    pub fn needs_new_node(&self, xi: &[f64], w: &[f64]) -> bool {
        self.ranges
            .iter()
            .zip(&self.thresholds)
            .any(|(r, &t)| (-crate::distance(&xi[r.clone()], &w[r.clone()])).exp() < t)
    }
}
