//! The STRAGEN map: an incremental self-organizing map whose nodes hold grouped state
//! vectors, grown from samples in Motor Babbling order and pruned to what is used
//! (spec sections 2–6 and 9). It works for any [`stragen_groups::Layout`].
//!
//! The main types and functions:
//! * [`MapParams`] — ζ, η, P, ε_b, α_f, σ_f, Q, t_max, noise, I, seed with the paper's
//!   defaults; [`MapParams::check`] gives the validated [`Params`] or a [`ParamError`].
//! * [`TrainingSet`] — the samples, normalized.
//! * [`MotorBabbling`] — the input order, shared by training, pruning and validation.
//! * [`train`], [`prune`], [`validate`] — the three phases, as free functions;
//!   [`Map::learn`] — one training step on a sample, for online learning.
//! * [`Map`] — nodes ([`NodeId`]), edges, statistics; [`Map::save`] / [`Map::load`]
//!   write and read map files.
//! * [`Known`] ([`Map::known`], [`Map::is_known`]) — whether a state or a straight
//!   segment is known to the map: training on it would insert no node (spec section 13).
//!
//! Everything random comes from one seeded generator: the same data, parameters and
//! seed give the same map, bit for bit.
//!
//! # Example
//! ```
//! use stragen_groups::Layout;
//! use stragen_map::{MapParams, PruneOptions, TrainingSet, prune, train, validate};
//! let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
//!   {"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#)?;
//! let rows: Vec<f64> = (0..500).flat_map(|i| [f64::from(i), f64::from(i % 50)]).collect();
//! let data = TrainingSet::new(layout, rows)?;
//! let params = MapParams::default().with_p(0.02).with_seed(7).check(data.layout())?;
//! let mut map = train(&data, &params)?;
//! let options = PruneOptions::default();
//! let report = prune(&mut map, &data, options)?;
//! let v = validate(&map, &data, 1000)?;
//! assert_eq!(report.after_isolated.nodes, map.node_count());
//! assert!(v.error.is_finite());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod activity;
mod babbling;
mod error;
pub mod export;
mod file;
mod graph;
mod known;
mod map;
mod params;
mod prune;
mod samples;
mod search;
mod segment;
mod stats;
mod store;
mod train;
mod validate;

pub use babbling::MotorBabbling;
pub use error::{Corruption, Inconsistency, MapError, MapFileError};
pub use file::{FORMAT_VERSION, MAGIC, MAX_PAYLOAD};
pub use graph::NodeId;
pub use known::{Known, KnownCheck, KnownRows};
pub use map::Map;
pub use params::{GroupRole, MAX_NOISE, MapParams, ParamError, Params, Schedule};
pub use prune::{
    GraphCounts, PruneOptions, PruneReport, Pruning, prune, prune_used, prune_with_progress,
};
pub use samples::{MAX_NORMALIZED, TrainingSet};
pub use segment::{SAFETY, SegmentCover};
pub use stats::{EpochStats, HistoryPoint, TrainStats};
pub use store::INDEX_MIN_NODES;
pub use train::{
    Learned, continue_training, continue_training_with_control, train, train_with_control,
    train_with_progress,
};
pub use validate::{
    ColumnValidation, GroupValidation, Validation, ValidationSums, validate, validation_draws,
};

pub use search::BestTwo;
// The benchmarks' handle on the scan: not part of the documented API.
#[doc(hidden)]
pub use search::BlockedPoints;
