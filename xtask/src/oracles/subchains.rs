//! Sub-chains of a big robot for Pinocchio (`test_pinocchio.py`): data sets of the
//! PR2's right arm (and of its torso and head) made from its full URDF with the other
//! joints held, which Pinocchio reproduces with `buildReducedModel` — the joints not
//! varying locked at the held values.

use anyhow::Result;
use serde_json::json;
use std::path::Path;
use urdf_data::{DatasetParams, Joints, Mode, UrdfSource};

/// The sub-chains: (name, joints that vary and are held, tips).
fn cases() -> Vec<(&'static str, Joints, Vec<&'static str>)> {
    vec![
        (
            "pr2-right-arm",
            Joints::chain("torso_lift_link", "r_gripper_tool_frame")
                .holding("torso_lift_joint", 0.2)
                .holding("l_shoulder_lift_joint", 0.4)
                .holding("l_elbow_flex_joint", -1.1)
                .holding("r_gripper_l_finger_joint", 0.3),
            vec!["r_gripper_tool_frame", "l_gripper_tool_frame"],
        ),
        (
            "pr2-torso-and-head",
            Joints::only(["torso_lift_joint", "head_pan_joint", "head_tilt_joint"])
                .holding("r_shoulder_lift_joint", 0.5),
            vec!["head_plate_frame", "r_gripper_tool_frame"],
        ),
    ]
}

/// Writes each sub-chain's data set (its rows, the joints that vary, those held) into
/// `dir`; returns how many rows.
pub(crate) fn write(dir: &Path) -> Result<usize> {
    let urdf = crate::shared::workspace_root().join("fixtures/robots/pr2/pr2.urdf");
    let (source, model) = UrdfSource::read(&urdf)?;
    let mut written = 0;
    for (name, joints, tips) in cases() {
        let data = DatasetParams::new(Mode::Workspace, 40)
            .with_seed(3)
            .with_tips(tips)
            .with_joints(joints)
            .check(&model)?
            .with_source(&source);
        let rows = data.row_model();
        let columns: Vec<&str> = data
            .layout()
            .columns()
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let values: Vec<Vec<f64>> = data.rows().collect();
        written += values.len();
        let doc = json!({
            "urdf": urdf,
            "tips": rows.tip_names(),
            "varying": columns[rows.joint_columns()],
            "held": rows.held(),
            "gravity": rows.gravity(),
            "columns": columns,
            "rows": values,
        });
        crate::output::write_atomic(
            dir.join(format!("{name}.json")),
            serde_json::to_string(&doc)?,
        )?;
    }
    Ok(written)
}
