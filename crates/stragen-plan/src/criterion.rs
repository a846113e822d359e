//! The cost of a path: distances on chosen groups, weighted.

use crate::PlanError;
use std::ops::Range;
use stragen_groups::{GroupId, Layout, distance};
use stragen_map::{Map, NodeId};

/// Edge cost = Σ_g w_g · ‖a_g − b_g‖ over chosen groups g, normalized units: the
/// Cartesian distance of the fingertips, the joint-angle variation, the torque
/// variation, or a weighted sum of them.
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    terms: Vec<(GroupId, Range<usize>, f64)>,
    name: String,
}

impl Criterion {
    /// Distance on one group.
    pub fn group(layout: &Layout, group: GroupId) -> Result<Criterion, PlanError> {
        Criterion::weighted(layout, &[(group, 1.0)])
    }

    /// Distance on the group called `name`.
    pub fn named(layout: &Layout, name: &str) -> Result<Criterion, PlanError> {
        let g = layout
            .group_id(name)
            .ok_or_else(|| stragen_groups::UnknownGroup::new(layout, name))?;
        Criterion::group(layout, g)
    }

    /// Σ w_g·distance_g; weights must be finite, ≥ 0, and not all 0.
    pub fn weighted(layout: &Layout, weights: &[(GroupId, f64)]) -> Result<Criterion, PlanError> {
        let mut terms = Vec::new();
        let mut names = Vec::new();
        for &(g, w) in weights {
            if layout.check_group(g).is_none() {
                return Err(stragen_groups::UnknownGroup::new(layout, g.to_string()).into());
            }
            if !(w.is_finite() && w >= 0.0) {
                return Err(PlanError::InvalidWeight {
                    group: layout.group(g).name().to_owned(),
                    weight: w,
                });
            }
            if w > 0.0 {
                terms.push((g, layout.group(g).range(), w));
                names.push(if w == 1.0 {
                    layout.group(g).name().to_owned()
                } else {
                    format!("{w}·{}", layout.group(g).name())
                });
            }
        }
        if terms.is_empty() {
            return Err(PlanError::NoPositiveWeight);
        }
        Ok(Criterion {
            terms,
            name: names.join(" + "),
        })
    }

    /// A readable name, e.g. `positions` or `positions + 0.5·torques`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The cost of the edge between two nodes.
    #[inline]
    pub fn edge_cost(&self, map: &Map, a: NodeId, b: NodeId) -> f64 {
        self.cost_between(map.weight(a), map.weight(b))
    }

    /// The cost between two whole vectors (what [`Criterion::edge_cost`] computes for
    /// two nodes' vectors).
    #[inline]
    pub(crate) fn cost_between(&self, wa: &[f64], wb: &[f64]) -> f64 {
        self.terms
            .iter()
            .map(|(_, r, w)| w * distance(&wa[r.clone()], &wb[r.clone()]))
            .sum()
    }

    /// The cost of a path (sum over its edges).
    pub fn path_cost(&self, map: &Map, path: &[NodeId]) -> f64 {
        path.windows(2)
            .map(|w| self.edge_cost(map, w[0], w[1]))
            .sum()
    }
}
