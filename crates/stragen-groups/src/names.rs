//! The group names every robot's data sets use, defined once: both generators (the
//! Kanguera hand's, any URDF's) lay their rows out in these three groups, and the CLI's
//! defaults (`--joint-group`, `--speed-group`, `--graph-group`) look them up by these
//! names. A layout of your own may name its groups as it likes.

/// The tip-position group (m): the fingertips of the hand, a URDF's tip links.
pub const POSITIONS: &str = "positions";
/// The joint-position group (rad, or m for a prismatic joint).
pub const ANGLES: &str = "angles";
/// The static-torque group (N·m, or N).
pub const TORQUES: &str = "torques";
