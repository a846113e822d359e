//! Training sets for STRAGEN from the Kanguera hand model.
//!
//! Each sample is a row of D = 55 values in physical units, in the paper's group
//! order: the fingertip `x y z` of digits A..E (m, 15), the joint angles θ1..θ4
//! (rad, 20, coupled ones included), the static joint torques τ1..τ4 (N·m, 20).
//! [`layout()`] gives the matching [`stragen_groups::Layout`].
//!
//! The main types: [`DatasetParams`] (mode, L, seed, palm orientation, grip force,
//! poses) validated by [`DatasetParams::check`] into a [`Dataset`], whose
//! [`rows`](Dataset::rows) are generated on demand and whose
//! [`write_csv`](Dataset::write_csv) streams them to disk in bounded memory.
//!
//! # Example
//! ```
//! use kanguera_data::{DatasetParams, Mode, layout};
//! use kanguera_model::Hand;
//! let hand = Hand::kanguera();
//! let data = DatasetParams::new("sequential".parse()?, 1000).check(&hand)?;
//! let rows: Vec<_> = data.rows().collect();
//! // The first row is the closed fist, the last the open hand.
//! let b2 = layout().column_index("B.theta2").unwrap();
//! assert!(rows[0][b2] > 1.4 && rows[999][b2] == 0.0);
//! # Ok::<(), kanguera_data::DataError>(())
//! ```

mod dataset;
mod error;
mod layout;
mod motors;
mod poses;
mod robot;
mod urdf;
mod write;

pub use dataset::{Dataset, DatasetParams, Mode, check_variation, parse_order};
pub use error::DataError;
pub use layout::{ANGLES, DIM, POSITIONS, TORQUES, column_names, layout};
pub use motors::MotorDrives;
pub use poses::{CLOSED_DEG, OPEN_DEG, Poses};
pub use robot::{HandRobot, HandRowModel};
pub use urdf::{UrdfRows, urdf_rows};
pub use write::{PROGRESS_EVERY, RowSource, layout_path_for};
