//! The activity of a stimulus at a node and the threshold that decides insertion
//! (spec section 3).

use crate::ParamError;
use std::ops::Range;
use stragen_groups::{GroupId, Layout, distance};

/// Per-subgroup activity thresholds of the activity group ζ:
/// ā_k = exp(−P·√D_ζk), where √D_ζk is the largest distance inside the unit
/// hypercube of subgroup k.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ActivityThresholds {
    group: GroupId,
    ranges: Vec<Range<usize>>,
    thresholds: Vec<f64>,
}

impl ActivityThresholds {
    /// Thresholds for group `zeta` of `layout` with activity percentage `p` (0 < p < 1).
    ///
    /// # Errors
    /// [`ParamError::UnknownGroup`] if `zeta` is not a group of the layout,
    /// [`ParamError::ActivityPercentage`] if `p` is outside (0, 1).
    pub(crate) fn new(
        layout: &Layout,
        zeta: GroupId,
        p: f64,
    ) -> Result<ActivityThresholds, ParamError> {
        layout.check_group(zeta).ok_or(ParamError::UnknownGroup {
            which: crate::GroupRole::Activity,
            id: zeta,
            groups: layout.groups().len(),
        })?;
        if !(p > 0.0 && p < 1.0) {
            return Err(ParamError::ActivityPercentage(p));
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

    #[cfg(test)]
    /// The activity group ζ.
    pub(crate) fn group(&self) -> GroupId {
        self.group
    }

    #[cfg(test)]
    /// ā_k for each subgroup k of ζ.
    pub(crate) fn thresholds(&self) -> &[f64] {
        &self.thresholds
    }

    #[cfg(test)]
    /// Activities a_k = exp(−‖ξ_ζk − w_ζk‖) of a stimulus `xi` at a node `w` (full
    /// vectors), into `out` (one per subgroup).
    pub(crate) fn activities(&self, xi: &[f64], w: &[f64], out: &mut [f64]) {
        for (o, r) in out.iter_mut().zip(&self.ranges) {
            *o = (-distance(&xi[r.clone()], &w[r.clone()])).exp();
        }
    }

    /// `true` if some activity is below its threshold: a_k < ā_k for some k.
    pub(crate) fn needs_new_node(&self, xi: &[f64], w: &[f64]) -> bool {
        self.ranges
            .iter()
            .zip(&self.thresholds)
            .any(|(r, &t)| (-distance(&xi[r.clone()], &w[r.clone()])).exp() < t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Positions (five 3-D subgroups), then angles.
    fn layout() -> Layout {
        let mut b = Layout::builder().group("positions");
        for d in ["A", "B", "C", "D", "E"] {
            b = b.subgroup(d, ["x", "y", "z"].map(|a| format!("{d}.{a}")), "m");
        }
        b.group("angles")
            .subgroup("q", ["q1", "q2"], "rad")
            .build()
            .unwrap()
    }

    #[test]
    fn thresholds_of_a_3d_subgroup() {
        let a = ActivityThresholds::new(&layout(), GroupId(0), 0.01).unwrap();
        assert!((a.thresholds()[0] - (-0.01 * 3f64.sqrt()).exp()).abs() < 1e-15);
    }

    /// Spec section 3: with P = 1 % a 3-D subgroup inserts beyond 0.01·√3 ≈ 0.0173.
    #[test]
    fn activity_threshold_is_p_times_the_diagonal() {
        let layout = layout();
        let zeta = layout.group_id("positions").unwrap();
        let a = ActivityThresholds::new(&layout, zeta, 0.01).unwrap();
        assert_eq!(a.thresholds().len(), 5);
        assert_eq!(a.group(), zeta);
        let w = vec![0.5; layout.dim()];
        let radius = 0.01 * 3f64.sqrt();
        for k in 0..5 {
            let mut xi = w.clone();
            xi[3 * k] += radius * 0.999;
            assert!(!a.needs_new_node(&xi, &w), "subgroup {k} inside");
            xi[3 * k] = 0.5 + radius * 1.001;
            assert!(a.needs_new_node(&xi, &w), "subgroup {k} outside");
            let mut act = [0.0; 5];
            a.activities(&xi, &w, &mut act);
            assert!(act[k] < a.thresholds()[k]);
            assert!(act.iter().enumerate().all(|(j, &v)| j == k || v == 1.0));
        }
        // A change in another group never triggers insertion.
        let mut xi = w.clone();
        xi[16] = 1.0;
        assert!(!a.needs_new_node(&xi, &w));
        assert_eq!(
            ActivityThresholds::new(&layout, zeta, 0.0),
            Err(ParamError::ActivityPercentage(0.0))
        );
        assert!(ActivityThresholds::new(&layout, zeta, 1.0).is_err());
        assert!(matches!(
            ActivityThresholds::new(&layout, GroupId(3), 0.5),
            Err(ParamError::UnknownGroup { .. })
        ));
    }
}
