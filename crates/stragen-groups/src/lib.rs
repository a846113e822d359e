//! Grouped state vectors for STRAGEN: the column [`Layout`] (groups and subgroups of
//! named columns), per-column [`Normalization`], grouped distances ([`GroupSet`],
//! [`Layout::group_distance`]) and the activity test that decides when the map grows
//! ([`ActivityThresholds`]), and [`BlockedPoints`], the exact nearest-neighbour scan the
//! map's searches run on (vectorized, single-precision filter, double-precision answer).
//! Nothing here knows of any robot.
//!
//! # Example
//! ```
//! use stragen_groups::{ActivityThresholds, GroupSet, Layout, Normalization};
//! let layout = Layout::from_json(r#"{"groups": [
//!   {"name": "positions", "subgroups": [
//!     {"name": "tip", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]},
//!   {"name": "angles", "subgroups": [
//!     {"name": "j", "columns": [{"name": "q", "unit": "rad"}]}]}]}"#)?;
//! let positions = layout.group_id("positions").unwrap();
//! let rows = [0.0, 0.0, 0.0, 2.0, 1.0, 3.0];
//! let norm = Normalization::fit(&rows, layout.dim())?;
//! let mut a = [0.0; 3];
//! let mut b = [0.0; 3];
//! norm.normalize_row(&rows[..3], &mut a);
//! norm.normalize_row(&rows[3..], &mut b);
//! assert_eq!(layout.group_distance(positions, &a, &b), 2f64.sqrt());
//! assert_eq!(GroupSet::all(&layout).distance(&a, &b), 3f64.sqrt());
//! let activity = ActivityThresholds::new(&layout, positions, 0.01).unwrap();
//! assert!(activity.needs_new_node(&a, &b));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod activity;
mod blocked;
mod distance;
pub mod fsio;
mod layout;
mod normalize;
pub mod table;
mod table_writer;

pub use activity::ActivityThresholds;
pub use blocked::{BlockedPoints, TwoNearest};
pub use distance::{GroupSet, distance, squared_distance};
pub use layout::{
    Column, Group, GroupError, GroupId, GroupSpec, Layout, LayoutBuilder, LayoutError, LayoutSpec,
    Subgroup, SubgroupSpec,
};
pub use normalize::{Normalization, NormalizationError};
pub use table::{Table, TableError, read_csv};
