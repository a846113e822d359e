//! Hand trajectories in URDF terms: as cases for `xtask/oracles/mujoco_replay.py`, which
//! loads the exported URDF in MuJoCo, plays each trajectory's joint angles and reports
//! MuJoCo's fingertips against the hand model's and any self-collision; and timed on the
//! URDF's joints as ROS `JointTrajectory` messages.

use anyhow::{Context, Result};
use kanguera_data::UrdfRows;
use kanguera_model::{Digit, Hand, Link};
use serde_json::{Value, json};
use std::path::Path;
use std::process::Command;
use stragen_plan::Trajectory;

/// A hand trajectory in URDF terms (see [`kanguera_data::urdf_rows`]).
pub(crate) fn urdf_rows(name: &str, t: &Trajectory) -> Result<UrdfRows> {
    kanguera_data::urdf_rows(&Hand::kanguera(), t.columns(), t.rows())
        .with_context(|| name.to_owned())
}

/// One trajectory as a replay case: per row the independent URDF joints' positions and
/// the hand model's fingertips (palm frame = the URDF's root frame).
pub(crate) fn case(name: &str, t: &Trajectory) -> Result<Value> {
    let hand = Hand::kanguera();
    let rows = urdf_rows(name, t)?;
    let mut tips = Vec::with_capacity(rows.theta.len());
    for theta in &rows.theta {
        let angles = hand.expand(theta)?;
        tips.push(
            hand.fingertips(&angles)
                .iter()
                .map(|p| [p.x, p.y, p.z])
                .collect::<Vec<_>>(),
        );
    }
    Ok(json!({
        "name": name,
        "joints": rows.joints,
        "tips": Digit::ALL.map(|d| kanguera_model::urdf::link_name(d, Link::Tip)),
        "q": rows.q,
        "tip_positions": tips,
    }))
}

/// Acceleration limit of the hand's URDF joints for timed trajectories, rad/s² (the URDF
/// has no acceleration limits; its velocity limit is
/// [`kanguera_model::urdf::JOINT_VELOCITY_LIMIT`]).
pub(crate) const HAND_ACCELERATION: f64 = 20.0;

/// Times a hand trajectory on its URDF joints ([`stragen_robot::time_hand_trajectory`]
/// under the URDF's velocity limit and [`HAND_ACCELERATION`]) and returns its ROS message.
pub(crate) fn hand_joint_trajectory(
    name: &str,
    t: &mut Trajectory,
) -> Result<stragen_plan::ros::JointTrajectoryMessage> {
    Ok(
        stragen_robot::time_hand_trajectory(t, None, HAND_ACCELERATION)
            .with_context(|| name.to_owned())?
            .message,
    )
}

/// Runs the replay of `cases` on the URDF at `urdf` and returns its report (see
/// `mujoco_replay.py`): per case the largest fingertip deviation (m) and the
/// self-collisions.
pub(crate) fn replay(python: &Path, urdf: &Path, cases: &[Value], dir: &Path) -> Result<Value> {
    let input = dir.join("mujoco-cases.json");
    let output = dir.join("mujoco-replay.json");
    crate::output::write_atomic(
        &input,
        serde_json::to_string(&json!({"urdf": urdf, "cases": cases}))?,
    )?;
    let script = crate::shared::workspace_root().join("xtask/oracles/mujoco_replay.py");
    crate::venv::run(
        Command::new(python)
            .arg(&script)
            .arg(&input)
            .arg(&output)
            .current_dir(dir),
        "the MuJoCo replay (xtask/oracles/mujoco_replay.py)",
    )?;
    let text = std::fs::read_to_string(&output)
        .with_context(|| format!("cannot read {}", output.display()))?;
    Ok(serde_json::from_str(&text)?)
}
