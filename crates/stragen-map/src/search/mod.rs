//! Best-matching search over the η columns of the nodes: [`scan`] (every node, a
//! single-precision filter then exact distances) and [`index`] (an exact k-d tree for
//! large structured maps). Both answer exactly as a plain scan with
//! `stragen_groups::squared_distance` does, ties to the lower id.

pub(crate) mod best;
pub(crate) mod index;
pub(crate) mod scan;

pub use best::BestTwo;
pub use scan::BlockedPoints;
