//! Stage 5: the hand in MuJoCo. The exported URDF is loaded in MuJoCo (the oracle venv's
//! pinned wheel), each closed fist → open hand trajectory is played there, and MuJoCo's
//! fingertips are compared with the hand model's; self-collisions are reported.

use super::Options;
use super::plots::Planned;
use anyhow::Result;
use std::fmt::Write as _;

pub(crate) fn run(options: &Options, planned: &[Planned]) -> Result<String> {
    let python = crate::venv::python()?;
    let dir = options.out.join("hand");
    let urdf = dir.join("kanguera.urdf");
    let cases = planned
        .iter()
        .map(|p| crate::mujoco::case(&p.label, &p.trajectory))
        .collect::<Result<Vec<_>>>()?;
    let report = crate::mujoco::replay(&python, &urdf, &cases, &dir)?;
    let mut body = format!(
        "MuJoCo {} loads [the URDF](hand/kanguera.urdf) without error or warning: {} bodies \
         (the five `<digit>_tip` frames kept), {} joints ({} mimics as joint equalities, \
         checked against the XML), {} collision geoms. Each closed fist → open hand \
         diffusion trajectory is played in MuJoCo (its 16 actuated angles, clamped to \
         their limits; the mimics set from the XML) and MuJoCo's fingertips are compared \
         with the hand model's. Self-collisions: contacts MuJoCo finds between links not \
         joined directly (consecutive phalanges and palm–first phalanx touch by design); \
         details in [mujoco-replay.json](hand/mujoco-replay.json).\n\n\
         | trajectory | rows | largest fingertip deviation (mm) | rows with a self-collision | colliding pairs | deepest (mm) | deepest pairs |\n\
         |---|---:|---:|---:|---:|---:|---|\n",
        report["mujoco"].as_str().unwrap_or("?"),
        report["bodies"],
        report["joints"],
        report["equalities"],
        report["collision_geoms"],
    );
    let mut deepest_pairs = String::new();
    for case in report["cases"].as_array().into_iter().flatten() {
        let collisions = case["collisions"].as_array().cloned().unwrap_or_default();
        let depth = |c: &serde_json::Value| c["depth"].as_f64().unwrap_or(f64::NAN);
        let deepest = collisions.iter().map(depth).fold(0.0, f64::max);
        let mut by_depth = collisions.clone();
        by_depth.sort_by(|a, b| depth(b).total_cmp(&depth(a)));
        let pair = |c: &serde_json::Value| {
            format!(
                "{}–{} ({} rows, {:.1} mm)",
                c["bodies"][0].as_str().unwrap_or("?"),
                c["bodies"][1].as_str().unwrap_or("?"),
                c["rows"],
                1e3 * depth(c)
            )
        };
        writeln!(
            body,
            "| {} | {} | {:.1e} | {} | {} | {:.1} | {} |",
            case["name"].as_str().unwrap_or("?"),
            case["rows"],
            1e3 * case["tip_deviation"].as_f64().unwrap_or(f64::NAN),
            case["colliding_rows"],
            collisions.len(),
            1e3 * deepest,
            by_depth
                .iter()
                .take(3)
                .map(pair)
                .collect::<Vec<_>>()
                .join("; ")
        )?;
        if deepest_pairs.is_empty() && !collisions.is_empty() {
            deepest_pairs = pair(&by_depth[0]);
        }
    }
    if !deepest_pairs.is_empty() {
        writeln!(
            body,
            "\nThe training poses are not free of contact in this geometry, the closed fist \
             (row 0 of each fist → open trajectory) included: the thumb's phalanges \
             (cylinders of the phalanx radii) pass through the fingers' (deepest: \
             {deepest_pairs}). The joint ranges and motions come from the paper, which models \
             no contact; the map learns the poses as they are, and a plan for the real hand \
             must avoid them."
        )?;
    }
    Ok(body)
}
