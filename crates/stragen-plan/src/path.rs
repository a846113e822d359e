//! [`Path`]: what every planner returns — the node chain, its hops, its cost under
//! every group, and what the planner did.

use serde::{Deserialize, Serialize};
use stragen_groups::distance;
use stragen_map::export::edge_costs;
use stragen_map::{Map, NodeId};

/// The cost of a path under one group's distance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupCost {
    /// The group.
    pub group: String,
    /// Σ of edge distances on the group, normalized units.
    pub normalized: f64,
    /// Σ of edge distances on the group's columns in physical units (meaningful when
    /// the group's columns share a unit).
    pub physical: f64,
}

/// What the planner that found a path did.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
#[non_exhaustive]
pub enum Details {
    /// The paper's energy diffusion.
    Diffusion {
        /// Diffusion steps run (the start's hop distance, plus any resumed steps).
        iterations: u64,
    },
    /// The exact minimum-cost path under a criterion.
    Optimal {
        /// The criterion's name.
        criterion: String,
        /// The path's cost under it.
        cost: f64,
    },
    /// The criterion-optimal path on a roadmap of known segments (spec section 13).
    Roadmap {
        /// The criterion's name.
        criterion: String,
        /// The path's cost under it.
        cost: f64,
        /// Nearest neighbours each node was offered to.
        k: usize,
    },
}

/// Motion outside the known set along a path (spec section 13), each hop decided
/// exactly ([`stragen_map::SegmentCover`]): lengths in normalized units on ζ.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnknownMotion {
    /// The path's length outside the known set.
    pub length: f64,
    /// Per hop, its length outside (0: a known hop).
    pub hops: Vec<f64>,
    /// The largest distance-to-threshold ratio on the hops that leave the known set
    /// (above 1; 0 when none does).
    pub worst: f64,
    /// Where it is: the hop and the fraction along it ((0, 0) when no hop leaves).
    pub worst_at: (usize, f64),
}

/// What a hop of a path is (spec section 13).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HopKind {
    /// A straight segment every point of which is known to the map.
    Known,
    /// An edge of the map (samples joined these nodes), not known everywhere between.
    Data,
}

/// A path on a map, as every planner returns it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Path {
    /// `diffusion` or `optimal (<criterion>)`.
    pub planner: String,
    /// The node chain, start and target included.
    pub nodes: Vec<NodeId>,
    /// Hops = nodes − 1.
    pub hops: usize,
    /// Per hop: `true` where the hop is a straight segment known to the map (a roadmap
    /// edge or a shortcut), which a trajectory samples; `false` for an edge of the map,
    /// whose ends are its rows.
    pub straight: Vec<bool>,
    /// Whether the path was shortcut ([`crate::shortcut`]).
    pub shortcut: bool,
    /// The cost under every group's distance, in the layout's group order.
    pub costs: Vec<GroupCost>,
    /// Per hop, its cost under every group (normalized units, the order of `costs`):
    /// [`stragen_map::export::edge_costs`], whose sums in path order are `costs`.
    pub hop_costs: Vec<Vec<f64>>,
    /// What the planner did.
    pub details: Details,
    /// Its motion outside the known set, where it was measured (roadmap and shortcut
    /// paths; [`Path::measure_unknown`] for any).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unknown: Option<UnknownMotion>,
}

impl Path {
    /// The path `nodes` of `map` along map edges, its costs computed.
    pub(crate) fn new(map: &Map, nodes: Vec<NodeId>, details: Details) -> Path {
        let straight = vec![false; nodes.len().saturating_sub(1)];
        Path::with_segments(map, nodes, straight, details)
    }

    /// The path `nodes` of `map` whose hop h is a straight known segment where
    /// `straight[h]`, its costs computed.
    pub(crate) fn with_segments(
        map: &Map,
        nodes: Vec<NodeId>,
        straight: Vec<bool>,
        details: Details,
    ) -> Path {
        debug_assert_eq!(straight.len(), nodes.len().saturating_sub(1));
        let layout = map.layout();
        let mut a = vec![0.0; layout.dim()];
        let mut b = vec![0.0; layout.dim()];
        let mut costs: Vec<GroupCost> = layout
            .groups()
            .iter()
            .map(|g| GroupCost {
                group: g.name().to_owned(),
                normalized: 0.0,
                physical: 0.0,
            })
            .collect();
        let mut hop_costs = Vec::with_capacity(nodes.len().saturating_sub(1));
        for w in nodes.windows(2) {
            map.weight_physical(w[0], &mut a);
            map.weight_physical(w[1], &mut b);
            let hop = edge_costs(map, w[0], w[1]);
            for ((cost, g), h) in costs.iter_mut().zip(layout.groups()).zip(&hop) {
                cost.normalized += h;
                cost.physical += distance(&a[g.range()], &b[g.range()]);
            }
            hop_costs.push(hop);
        }
        let planner = match &details {
            Details::Diffusion { .. } => "diffusion".to_owned(),
            Details::Optimal { criterion, .. } => format!("optimal ({criterion})"),
            Details::Roadmap { criterion, k, .. } => format!("roadmap ({criterion}, k = {k})"),
        };
        Path {
            planner,
            hops: nodes.len().saturating_sub(1),
            nodes,
            straight,
            shortcut: false,
            costs,
            hop_costs,
            details,
            unknown: None,
        }
    }

    /// Measures [`Path::unknown`]: every hop's segment decided exactly against `map`'s
    /// known set.
    pub fn measure_unknown(&mut self, map: &Map) {
        self.measure_unknown_with(map, 1.0);
    }

    /// [`Path::measure_unknown`] against the known set widened to `tolerance` times the
    /// map's threshold.
    pub fn measure_unknown_with(&mut self, map: &Map, tolerance: f64) {
        self.measure(map, tolerance, false);
    }

    /// [`Path::measure_unknown_with`] for a roadmap's path, whose straight hops the
    /// roadmap decided known at this tolerance already: only the other hops are tested.
    pub(crate) fn measure_data_hops(&mut self, map: &Map, tolerance: f64) {
        self.measure(map, tolerance, true);
    }

    fn measure(&mut self, map: &Map, tolerance: f64, straight_known: bool) {
        let mut known = map.known().with_tolerance(tolerance);
        let mut motion = UnknownMotion {
            length: 0.0,
            hops: Vec::with_capacity(self.hops),
            worst: 0.0,
            worst_at: (0, 0.0),
        };
        for (h, (w, &straight)) in self.nodes.windows(2).zip(&self.straight).enumerate() {
            if straight && straight_known {
                motion.hops.push(0.0);
                continue;
            }
            let cover = known.cover_normalized(map.weight(w[0]), map.weight(w[1]), false);
            let length = cover.unknown_length();
            motion.length += length;
            motion.hops.push(length);
            if length > 0.0 && cover.worst > motion.worst {
                (motion.worst, motion.worst_at) = (cover.worst, (h, cover.worst_at));
            }
        }
        self.unknown = Some(motion);
    }

    /// Each hop's kind: [`HopKind::Known`] for a straight known segment, else
    /// [`HopKind::Data`] (a map edge).
    pub fn hop_kinds(&self) -> Vec<HopKind> {
        self.straight
            .iter()
            .map(|&s| if s { HopKind::Known } else { HopKind::Data })
            .collect()
    }

    /// Hops that are map edges, not straight known segments: all of them for the
    /// paper's planners, none for a roadmap path whose known edges sufficed.
    pub fn map_edges(&self) -> usize {
        self.straight.iter().filter(|s| !**s).count()
    }

    /// The cost under the group called `name`, normalized units.
    pub fn cost(&self, name: &str) -> Option<f64> {
        self.costs
            .iter()
            .find(|c| c.group == name)
            .map(|c| c.normalized)
    }
}
