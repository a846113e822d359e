//! Grouped state vectors for STRAGEN: the column [`Layout`] (groups and subgroups of
//! named columns, from JSON or [`Layout::builder`]), per-column [`Normalization`],
//! grouped distances ([`GroupSet`], [`Layout::group_distance`], the slice kernel
//! [`squared_distance`]), data tables ([`table::read_csv`], [`table::write_rows`]) and
//! atomic file writes ([`fsio::write_atomic`]), and the [`RobotRecord`] a layout carries
//! for the robot crates. Nothing here knows of any robot or map.
//!
//! # Example
//! ```
//! use stragen_groups::{GroupSet, Layout, Normalization};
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
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod distance;
pub mod fsio;
mod layout;
pub mod names;
mod normalize;
mod robot;
pub mod stream;
pub mod table;
mod table_writer;

pub use distance::{GroupSet, distance, squared_distance};
pub use layout::{
    Column, Group, GroupError, GroupId, GroupSpec, Layout, LayoutBuilder, LayoutError, LayoutSpec,
    MAX_LAYOUT_BYTES, Subgroup, SubgroupSpec, UnknownGroup,
};
pub use normalize::{ColumnOutside, NEAR_CONSTANT, Normalization, NormalizationError, OutOfRange};
pub use robot::RobotRecord;
pub use table::{ExtraColumns, ReadOptions, Table, TableError, read_csv, read_csv_with};
