//! Cases for `xtask/oracles/test_mujoco.py`: the paper's simulation 1 trained and pruned
//! (`preserve_connectivity`), closed fist ↔ open hand planned by diffusion and by the
//! positions-optimal planner, each trajectory a replay case for MuJoCo and a ROS
//! `JointTrajectory` (YAML and JSON) timed on the URDF's joints.

use anyhow::Result;
use kanguera_data::{DatasetParams, Mode, POSITIONS};
use kanguera_model::{Digit, Hand};
use serde_json::json;
use std::path::Path;
use stragen_map::{MapParams, PruneOptions, TrainingSet, prune, train};
use stragen_plan::{Criterion, DiffusionOptions, Method, Planner, Query};

/// Writes `cases.json` (the URDF at `urdf` and four trajectories) into `dir`.
pub(super) fn write(urdf: &Path, dir: &Path) -> Result<usize> {
    let data =
        DatasetParams::new(Mode::Sequential { order: Digit::ALL }, 1000).check(&Hand::kanguera())?;
    let rows: Vec<_> = data.rows().collect();
    let set = TrainingSet::new(
        kanguera_data::layout(),
        rows.iter().flatten().copied().collect(),
    )?;
    let mut map = train(
        &set,
        &MapParams::default().with_p(0.01).check(set.layout())?,
    )?;
    prune(
        &mut map,
        &set,
        PruneOptions::default().with_preserve_connectivity(true),
    )?;
    let layout = map.layout().clone();
    let closed = Query::full(&layout, &rows[0])?;
    let open = Query::full(&layout, rows.last().expect("rows"))?;
    let planner = Planner::new(map.clone())?;
    let mut cases = Vec::new();
    for (direction, from, to) in [
        ("fist-to-open", &closed, &open),
        ("open-to-fist", &open, &closed),
    ] {
        for (name, method) in [
            ("diffusion", Method::Diffusion(DiffusionOptions::default())),
            (
                "optimal",
                Method::Optimal(Criterion::named(&layout, POSITIONS)?),
            ),
        ] {
            let mut t = planner.plan(from, to, &method)?;
            let stem = format!("sim1-{direction}-{name}");
            cases.push(crate::mujoco::case(&stem, &t)?);
            let ros = crate::mujoco::hand_joint_trajectory(&stem, &mut t)?;
            crate::output::write_atomic(
                dir.join(format!("{stem}-ros.json")),
                serde_json::to_string(&ros)?,
            )?;
            crate::output::write_atomic(dir.join(format!("{stem}-ros.yaml")), ros.to_yaml())?;
        }
    }
    crate::output::write_atomic(
        dir.join("cases.json"),
        serde_json::to_string(&json!({
            "urdf": urdf,
            "cases": cases,
            "acceleration_limit": crate::mujoco::HAND_ACCELERATION,
        }))?,
    )?;
    Ok(cases.len())
}
