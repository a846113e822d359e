//! What xtask's commands share: the workspace's place, the Panda fixture they measure,
//! figures of a plan, memory and percentiles. No command is called from here, so the
//! commands depend on this module and on the library crates, never on each other's
//! helpers.

use std::path::PathBuf;
use stragen_groups::names::{ANGLES, POSITIONS};
use stragen_map::Map;
use stragen_plan::metrics;

/// The workspace root (the parent of this crate's directory).
pub(crate) fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

/// The robot's URDF, inside the workspace.
pub(crate) const PANDA_URDF: &str = "fixtures/robots/panda/panda.urdf";
/// The link whose origin is the positions group.
pub(crate) const PANDA_TIP: &str = "panda_hand_tcp";
/// Figures of one planned trajectory, in physical units.
pub(crate) struct Travel {
    /// Σ‖Δq‖ over the rows, rad (the arm's seven joints and the finger's metres
    /// together, as the angles group measures them).
    pub(crate) angles: f64,
    /// Σ‖Δp‖ of the tip, m.
    pub(crate) tip: f64,
    /// ‖p_last − p_first‖, m.
    pub(crate) tip_displacement: f64,
}

/// Travel figures of the rows of a trajectory (or of any sequence of states), by
/// [`stragen_plan::metrics`].
pub(crate) fn travel(map: &Map, rows: &[Vec<f64>]) -> Travel {
    let layout = map.layout();
    let angles = layout
        .group(layout.group_id(ANGLES).expect("angles"))
        .range();
    let tip = layout
        .group(layout.group_id(POSITIONS).expect("positions"))
        .range();
    Travel {
        angles: metrics::travel(rows, angles),
        tip: metrics::travel(rows, tip.clone()),
        tip_displacement: metrics::displacement(rows, tip),
    }
}

pub(crate) fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let k = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[k]
}

pub(crate) fn peak_rss_mib() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or_else(
            || "unknown".to_owned(),
            |kib| format!("{:.0} MiB", kib / 1024.0),
        )
}
