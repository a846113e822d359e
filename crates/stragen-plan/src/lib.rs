//! Trajectory planning on a STRAGEN map (spec sections 7 and 8).
//!
//! * [`diffusion_path`] — the paper's planner: energy diffuses from the target until
//!   the start has some, then the walk climbs to the neighbour of greatest energy.
//!   Energies are plain f64 with a power-of-two scale per BFS layer (log-domain energies
//!   as the fallback), so paths of any length work, exactly as the recurrence computes.
//! * [`optimal_path`] — beyond the paper: the exact minimum-cost path where an edge
//!   costs a [`Criterion`] (a group's distance, or a weighted sum).
//! * [`Roadmap`], [`roadmap_path`] — beyond the paper (spec section 13): the nodes
//!   joined to their k nearest neighbours on η where the straight segment is known to
//!   the map, and the criterion-optimal path on that graph.
//! * [`shortcut`] — any path's sub-paths replaced by known straight segments; with
//!   [`PlanOptions::shortcut`] a trajectory's rows are nodes and segment samples, all
//!   known to the map.
//! * [`smooth_polyline`] — a polyline's corners dropped, slid or cut inside the known
//!   set; with [`PlanOptions::smooth`] a trajectory's known stretches tighten between the
//!   nodes ([`Trajectory::smoothing`] says by how much).
//! * [`Query`], [`match_query`], [`complete`] — full or partial start and target
//!   vectors in physical units, matched on the columns they give; pattern completion.
//! * [`metrics`] — a plan's travel, largest step, and the data's own geodesic.
//! * [`Planner`] — queries to [`Trajectory`]s (rows in physical units, hops, costs under
//!   every group, match distances, optional timing), one at a time or in parallel.
//!
//! Planning only reads the map.
//!
//! # Example
//! ```
//! use stragen_groups::Layout;
//! use stragen_map::{MapParams, TrainingSet, train};
//! use stragen_plan::{Criterion, Method, Planner, Query};
//! let layout = Layout::from_json(r#"{"groups": [
//!   {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
//!   {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]}]}"#)?;
//! let rows: Vec<f64> = (0..300).flat_map(|i| [f64::from(i).sin(), f64::from(i) / 100.0]).collect();
//! let data = TrainingSet::new(layout.clone(), rows)?;
//! let map = train(&data, &MapParams::default().with_p(0.02).check(&layout)?)?;
//! let planner = Planner::new(map)?;
//! let from = Query::parse_pairs(&layout, "q=0.1")?;
//! let to = Query::parse_pairs(&layout, "q=2.9")?;
//! let by_angle = Method::Optimal(Criterion::named(&layout, "ang")?);
//! let t = planner.plan(&from, &to, &by_angle)?;
//! assert!(t.path().hops >= 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod bytes;
mod criterion;
mod diffusion;
mod error;
pub mod metrics;
mod optimal;
mod path;
mod planner;
mod query;
mod roadmap;
pub mod ros;
mod shortcut;
mod smooth;
mod state;
mod timing;
mod trajectory;
mod validity;

pub use bytes::{TRAJECTORY_MAGIC, TrajectoryBytesError};
pub use criterion::Criterion;
pub use diffusion::{DiffusionEngine, DiffusionOptions, diffusion_path};
pub use error::PlanError;
pub use optimal::optimal_path;
pub use path::{Details, GroupCost, HopKind, Path, UnknownMotion};
pub use planner::{Method, PlanOptions, Planner, PlannerKind, RoadmapOptions};
pub use query::{
    Completion, MAX_QUERY_BYTES, MAX_TRAJECTORY_QUERY_BYTES, Match, Query, QueryRow,
    TRAJECTORY_COLUMNS, complete, match_query,
};
pub use roadmap::{
    DEFAULT_K, MAX_K, MAX_TOLERANCE, MIN_TOLERANCE, ROADMAP_MAGIC, Roadmap, map_content_hash,
    roadmap_path,
};
pub use shortcut::{is_known_path, shortcut, shortcut_with_tolerance};
pub use smooth::{
    SMOOTH_BISECTIONS, SMOOTH_ROUNDS, SmoothMode, Smoothed, Smoothing, smooth_polyline,
};
pub use state::{ModelError, StateModel};
pub use timing::{COLLINEAR, JointLimit, REPEAT, TimedPoint, Timing, time_parameterize};
pub use trajectory::{
    ColumnTiming, End, GroupDifference, LearnedRow, MAX_TRAJECTORY_JSON_BYTES, MAX_TRAJECTORY_ROWS,
    RowKind, TIES_WORTH_A_WARNING, Trajectory, trajectory_csv_prefix,
};
pub use validity::{Blocked, BlockedSummary, Validity};

// The common path in one crate: layouts, training, pruning and validation re-exported.
pub use stragen_groups::{GroupId, Layout, LayoutBuilder, LayoutError};
pub use stragen_map::{
    Known, KnownCheck, Map, MapError, MapParams, NodeId, ParamError, Params, PruneOptions,
    PruneReport, TrainingSet, Validation, prune, train, validate,
};

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeDoctests;

/// [`PlanError::EmptyMap`] or [`PlanError::TooFewNodes`] below two nodes.
pub(crate) fn usable(map: &Map) -> Result<(), PlanError> {
    match map.node_count() {
        0 => Err(PlanError::EmptyMap),
        1 => Err(PlanError::TooFewNodes { nodes: 1 }),
        _ => Ok(()),
    }
}

/// [`PlanError::EmptyMap`], [`PlanError::TooFewNodes`] or [`PlanError::UnknownNode`] for the first node that is
/// not in the map.
pub(crate) fn unknown_node(map: &Map, nodes: &[NodeId]) -> Option<PlanError> {
    let count = map.node_count();
    if let Err(e) = usable(map) {
        return Some(e);
    }
    nodes
        .iter()
        .find(|n| n.index() >= count)
        .map(|&node| PlanError::UnknownNode { node, nodes: count })
}

/// The [`PlanError::NoRoute`] for two nodes of different components, given every
/// node's component label.
pub(crate) fn no_route(start: NodeId, target: NodeId, labels: &[u32]) -> PlanError {
    PlanError::NoRoute {
        start,
        target,
        start_component: labels[start.index()],
        target_component: labels[target.index()],
    }
}

/// Checks that both nodes exist and share a component (computed, or from `components`).
pub(crate) fn check_route(
    map: &Map,
    start: NodeId,
    target: NodeId,
    components: Option<&[u32]>,
) -> Result<(), PlanError> {
    if let Some(e) = unknown_node(map, &[start, target]) {
        return Err(e);
    }
    let owned;
    let labels = match components {
        Some(c) => c,
        None => {
            owned = map.components().0;
            &owned
        }
    };
    if labels[start.index()] != labels[target.index()] {
        return Err(no_route(start, target, labels));
    }
    Ok(())
}
