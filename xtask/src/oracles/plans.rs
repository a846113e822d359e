//! Cases for `xtask/oracles/test_plans.py`: plans on maps of the URDF fixtures (the
//! Panda, the UR5, the Allegro hand), each map trained on babbled data that records its
//! robot, planned as a user plans (full data rows as ends, a partial target that names
//! one joint, every planner, shortcut or not) and timed for ROS under the URDF's velocity
//! limits. Pinocchio then recomputes every row's tips and gravity torques from the row's
//! joints, checks every row and ROS point against the URDF's limits, and the ends
//! against the queries.

use crate::shared::workspace_root;
use anyhow::{Context, Result};
use serde_json::json;
use std::path::Path;
use stragen_map::{MapParams, PruneOptions, TrainingSet, prune, train};
use stragen_plan::{Criterion, JointLimit, Method, PlanOptions, Query};
use urdf_data::{ANGLES, DatasetParams, Mode, UrdfSource};

/// The robots: URDF, tips (empty: the leaves).
const ROBOTS: [(&str, &str, &[&str]); 3] = [
    (
        "panda",
        crate::shared::PANDA_URDF,
        &[crate::shared::PANDA_TIP],
    ),
    ("ur5", "fixtures/robots/ur5/ur5_robot.urdf", &[]),
    (
        "allegro",
        "fixtures/robots/allegro/allegro_right_hand.urdf",
        &[],
    ),
];

/// Rows babbled per robot, and the activity percentage.
const ROWS: u64 = 3000;
const P: f64 = 0.05;
/// The ROS timing's acceleration limit (rad/s², m/s²).
const ACCELERATION: f64 = 5.0;

/// Writes the cases and `plans.json` (their list) into `dir`; returns how many plans.
pub(super) fn write(dir: &Path) -> Result<usize> {
    let root = workspace_root();
    let mut cases = Vec::new();
    for (name, urdf, tips) in ROBOTS {
        let urdf = root.join(urdf);
        let (source, model) = UrdfSource::read(&urdf)?;
        let data = DatasetParams::new(Mode::Babble { period: 300.0 }, ROWS)
            .with_tips(tips.iter().copied())
            .check(&model)?
            .with_source(&source);
        let layout = data.layout().clone();
        let rows = data.values();
        let set = TrainingSet::new(layout.clone(), rows.clone())?;
        let angles = layout.group_id(ANGLES).context("an angles group")?;
        let params = MapParams::default()
            .with_p(P)
            .with_zeta(angles)
            .with_eta(angles)
            .check(&layout)?;
        let mut map = train(&set, &params)?;
        prune(
            &mut map,
            &set,
            PruneOptions::default().with_preserve_connectivity(true),
        )?;
        // The map finds its robot from the record alone.
        let planner = stragen_robot::planner_for(map, None)?;
        let dim = layout.dim();
        let row = |i: usize| &rows[i * dim..(i + 1) * dim];
        let joints: Vec<usize> = layout.group(angles).range().collect();
        let limits: Vec<JointLimit> = joints
            .iter()
            .map(|&c| {
                let joint = &layout.columns()[c].name;
                let j = model.joint(model.joint_id(joint)?);
                let velocity = j
                    .limits
                    .map(|l| l.velocity)
                    .filter(|v| *v > 0.0)
                    .unwrap_or(2.0);
                Ok(JointLimit::new(joint, velocity, ACCELERATION)?)
            })
            .collect::<Result<_>>()?;
        let n = ROWS as usize;
        // Full data rows as ends, and a target naming one joint (the rest kept).
        let first_joint = layout.columns()[joints[0]].name.clone();
        let mut queries: Vec<(String, Query, Query)> = Vec::new();
        for (a, b) in [(0, n / 2), (n / 3, n - 1), (n / 7, 5 * n / 7)] {
            queries.push((
                format!("rows-{a}-{b}"),
                Query::full(&layout, row(a))?,
                Query::full(&layout, row(b))?,
            ));
        }
        let value = row(n / 2)[joints[0]];
        queries.push((
            "one-joint".into(),
            Query::full(&layout, row(n / 5))?,
            Query::pairs(&layout, [(first_joint.as_str(), value)])?,
        ));
        let criterion = Criterion::group(&layout, angles)?;
        let methods = [
            ("diffusion", Method::diffusion(), false),
            ("optimal", Method::optimal(criterion.clone()), false),
            (
                "roadmap",
                Method::roadmap(criterion, stragen_plan::DEFAULT_K),
                true,
            ),
        ];
        for (label, from, to) in &queries {
            for (method_name, method, shortcut) in &methods {
                let options = PlanOptions {
                    shortcut: *shortcut,
                    ..PlanOptions::default()
                };
                let mut t = planner.plan_with(from, to, method, options)?;
                let timed = t.time_by_limits(&joints, &limits)?;
                let ros =
                    stragen_plan::ros::JointTrajectoryMessage::new(&timed.columns, &timed.timing)?;
                let stem = format!("{name}-{label}-{method_name}");
                let csv = dir.join(format!("{stem}.csv"));
                let ros_path = dir.join(format!("{stem}-ros.json"));
                t.write_csv(&csv)?;
                crate::output::write_atomic(&ros_path, ros.to_json())?;
                let query = |q: &Query| {
                    json!({
                        "columns": q.columns().iter().map(|&c| layout.columns()[c].name.clone()).collect::<Vec<_>>(),
                        "values": q.values(),
                    })
                };
                cases.push(json!({
                    "name": stem,
                    "urdf": urdf,
                    "tips": t.columns().iter().filter_map(|c| c.strip_suffix(".x")).collect::<Vec<_>>(),
                    "gravity": urdf_model::STANDARD_GRAVITY,
                    "csv": csv,
                    "ros": ros_path,
                    "start": query(from),
                    "target": query(to),
                    "start_exact": t.start().is_some_and(|e| e.exact),
                    "target_exact": t.target().is_some_and(|e| e.exact),
                    "kept": t.target().map(|e| e.kept.clone()).unwrap_or_default(),
                    "robot": t.robot(),
                }));
            }
        }
    }
    let count = cases.len();
    crate::output::write_atomic(
        dir.join("plans.json"),
        serde_json::to_string_pretty(&cases)?,
    )?;
    Ok(count)
}
