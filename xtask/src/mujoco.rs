//! The hand in MuJoCo: trajectories written as cases for `xtask/oracles/mujoco_replay.py`,
//! which loads the exported URDF in MuJoCo, plays each trajectory's joint angles and
//! reports MuJoCo's fingertips against the hand model's and any self-collision.

use anyhow::{Context, Result, bail};
use kanguera_data::ANGLES;
use kanguera_model::{Digit, Hand, JointId, Link, NUM_ACTUATED};
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;
use stragen_plan::Trajectory;

/// One trajectory as a replay case: per row the independent URDF joints' positions and
/// the hand model's fingertips (palm frame = the URDF's root frame). The 16 actuated
/// angles of a row are clamped to their limits first (a node is an average of noisy
/// samples); a finger's θ4 follows θ3 through the URDF's mimic, as in the hand.
pub(crate) fn case(name: &str, t: &Trajectory) -> Result<Value> {
    let hand = Hand::kanguera();
    let start = t
        .columns
        .iter()
        .position(|c| c == "A.theta1")
        .with_context(|| format!("{name}: no {ANGLES} columns"))?;
    let mut joints = Vec::new();
    let mut q = Vec::new();
    let mut tips = Vec::new();
    for row in &t.rows {
        let mut theta = [0.0; NUM_ACTUATED];
        for (k, joint) in JointId::actuated().enumerate() {
            let limits = hand.limits(joint);
            theta[k] = row[start + joint.index()].clamp(limits.lower, limits.upper);
        }
        let coordinates = hand.urdf_coordinates(&theta);
        if joints.is_empty() {
            joints = coordinates.iter().map(|(n, _)| n.clone()).collect();
        }
        q.push(coordinates.iter().map(|(_, v)| *v).collect::<Vec<f64>>());
        let angles = hand.expand(&theta)?;
        tips.push(
            hand.fingertips(&angles)
                .iter()
                .map(|p| [p.x, p.y, p.z])
                .collect::<Vec<_>>(),
        );
    }
    Ok(json!({
        "name": name,
        "joints": joints,
        "tips": Digit::ALL.map(|d| kanguera_model::urdf::link_name(d, Link::Tip)),
        "q": q,
        "tip_positions": tips,
    }))
}

/// Runs the replay of `cases` on the URDF at `urdf` and returns its report (see
/// `mujoco_replay.py`): per case the largest fingertip deviation (m) and the
/// self-collisions.
pub(crate) fn replay(python: &Path, urdf: &Path, cases: &[Value], dir: &Path) -> Result<Value> {
    let input = dir.join("mujoco-cases.json");
    let output = dir.join("mujoco-replay.json");
    std::fs::write(
        &input,
        serde_json::to_string(&json!({"urdf": urdf, "cases": cases}))?,
    )?;
    let script = crate::ci::workspace_root().join("xtask/oracles/mujoco_replay.py");
    let status = Command::new(python)
        .arg(&script)
        .arg(&input)
        .arg(&output)
        .current_dir(dir)
        .status()
        .context("could not start the MuJoCo replay")?;
    if !status.success() {
        bail!("the MuJoCo replay failed ({status})");
    }
    let text = std::fs::read_to_string(&output)
        .with_context(|| format!("cannot read {}", output.display()))?;
    Ok(serde_json::from_str(&text)?)
}
