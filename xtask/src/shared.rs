//! What xtask's commands share: the workspace's place, the Panda fixture they measure, a
//! babbled arm's map on its joint angles, figures of a plan, memory and percentiles. No command is called from here, so the
//! commands depend on this module and on the library crates, never on each other's
//! helpers.

use anyhow::{Context, Result};
use std::path::PathBuf;
use stragen_groups::names::{ANGLES, POSITIONS};
use stragen_groups::{GroupId, Layout};
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet, prune, train};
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

/// A babbled arm from its URDF and the map of it that planning measures: ζ = η = the
/// joint angles, `preserve_connectivity`, trained, then pruned.
pub(crate) struct BabbledArm {
    pub(crate) layout: Layout,
    pub(crate) rows: Vec<Vec<f64>>,
    pub(crate) angles: GroupId,
    /// Nodes after training, before pruning.
    pub(crate) trained: usize,
    pub(crate) map: Map,
}

/// [`BabbledArm`] of `samples` rows of `--mode babble --period period` of the URDF
/// `urdf` (relative to the workspace) with `tip` as its positions, P = `p`, one `seed`
/// for the data and the map.
pub(crate) fn babbled_arm(
    urdf: &str,
    tip: &str,
    (samples, period): (u64, f64),
    p: f64,
    seed: u64,
) -> Result<BabbledArm> {
    use urdf_data::{DatasetParams, Mode};
    let model = urdf_model::Model::from_urdf_file(workspace_root().join(urdf))?;
    let data = DatasetParams::new(Mode::Babble { period }, samples)
        .with_seed(seed)
        .with_tips([tip])
        .check(&model)?;
    let layout = data.layout().clone();
    let rows: Vec<Vec<f64>> = data.rows().collect();
    let set = TrainingSet::new(layout.clone(), rows.concat())?;
    let angles = layout.group_id(ANGLES).context("angles group")?;
    let params = MapParams::default()
        .with_p(p)
        .with_seed(seed)
        .with_preserve_connectivity(true)
        .with_zeta(angles)
        .with_eta(angles)
        .check(&layout)?;
    let mut map = train(&set, &params)?;
    let trained = map.node_count();
    prune(&mut map, &set, PruneOptions::default())?;
    Ok(BabbledArm {
        layout,
        rows,
        angles,
        trained,
        map,
    })
}
