//! Cases for `xtask/oracles/test_collisions.py`: `robot-collision`'s verdicts on seeded
//! configurations of the URDF fixtures with meshes, which pybullet recomputes with the
//! same meshes and the same allowed-collision matrix.

use crate::shared::workspace_root;
use anyhow::{Context, Result};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use robot_collision::{
    AcmOptions, AllowedCollisions, CollisionModel, MissingMeshes, PackagePaths, RobotGeometry,
    Scene,
};
use serde_json::json;
use std::path::Path;
use urdf_model::Model;

/// Random configurations per robot.
pub(super) const CONFIGS: usize = 1000;

/// The robots with collision meshes: (name, URDF under `fixtures/robots/`).
pub(super) const ROBOTS: [(&str, &str); 2] =
    [("panda", "panda/panda.urdf"), ("ur5", "ur5/ur5_robot.urdf")];

/// The committed robots' collision checker, with the matrix computed as MoveIt does.
pub(super) fn checker(urdf: &Path) -> Result<CollisionModel> {
    let root = workspace_root().join("fixtures/robots");
    let model = Model::from_urdf_file(urdf)?;
    let packages = PackagePaths::new([root.join("packages")]);
    let g = RobotGeometry::from_urdf(&model, urdf, &packages, MissingMeshes::Error)?;
    let acm = AllowedCollisions::compute(&model, &g, &AcmOptions::default())?;
    Ok(CollisionModel::new(&model, g, acm, &Scene::empty())?)
}

/// Writes one case file per robot; the number of configurations written.
pub(super) fn write(dir: &Path) -> Result<usize> {
    let root = workspace_root().join("fixtures/robots");
    let mut written = 0;
    for (name, file) in ROBOTS {
        let urdf = root.join(file);
        let checker = checker(&urdf).with_context(|| format!("the {name}'s collision model"))?;
        let model = checker.model();
        let mut data = checker.data();
        let mut rng = ChaCha8Rng::seed_from_u64(0x0C01_11DE);
        let mut configs = Vec::with_capacity(CONFIGS);
        for _ in 0..CONFIGS {
            let q: Vec<f64> = (0..model.dof())
                .map(|k| model.sampling_range(k).lerp(rng.random::<f64>()))
                .collect();
            let distances = checker.distances(&mut data, &q)?;
            let contacts = checker.contacts(&mut data, &q)?;
            let joints: serde_json::Map<String, serde_json::Value> = model
                .joints()
                .iter()
                .zip(model.joint_positions(&q)?)
                .filter(|(j, _)| j.kind.is_movable())
                .map(|(j, v)| (j.name.clone(), json!(v)))
                .collect();
            configs.push(json!({
                "joints": joints,
                "distances": distances,
                "contacts": contacts,
            }));
        }
        written += configs.len();
        let doc = json!({
            "robot": name,
            "urdf": urdf,
            "packages": root.join("packages"),
            "pairs": checker.pairs().map(|(a, b)| [a, b]).collect::<Vec<_>>(),
            "allowed": checker.allowed().len(),
            "configs": configs,
        });
        crate::output::write_atomic(
            dir.join(format!("{name}.json")),
            serde_json::to_string(&doc)?,
        )?;
    }
    Ok(written)
}

/// The robots planned on: the two arms with meshes, and the Allegro hand (boxes).
pub(super) const PLAN_ROBOTS: [(&str, &str); 3] = [
    ROBOTS[0],
    ROBOTS[1],
    ("allegro", "allegro/allegro_right_hand.urdf"),
];

/// Rows babbled per robot for the plans, and the activity percentage.
const PLAN_ROWS: u64 = 2000;
const PLAN_P: f64 = 0.05;
/// Pairs of free data rows planned between, per robot.
const PLAN_PAIRS: usize = 6;

/// Plans with collisions on (and the same plans without) on a map of each robot with
/// meshes trained on collision-free babbling (`urdf_data::CollisionFree`), every row as
/// its movable joints' positions, for pybullet to replay 20× finer than the rows.
/// Returns how many plans.
pub(super) fn write_plans(dir: &Path) -> Result<usize> {
    use std::sync::Arc;
    use stragen_map::{MapParams, TrainingSet, train};
    use stragen_plan::{Criterion, Method, PlanOptions, Query};
    use stragen_robot::collision::{CollisionCheck, CollisionOptions};
    use urdf_data::{ANGLES, DatasetParams, Mode, UrdfSource};

    let root = workspace_root().join("fixtures/robots");
    let mut written = 0;
    for (name, file) in PLAN_ROBOTS {
        let urdf = root.join(file);
        let (source, model) = UrdfSource::read(&urdf)?;
        let tips: &[&str] = if name == "panda" {
            &[crate::shared::PANDA_TIP]
        } else {
            &[]
        };
        let data = DatasetParams::new(Mode::Babble { period: 300.0 }, PLAN_ROWS)
            .with_tips(tips.iter().copied())
            .check(&model)?
            .with_source(&source);
        let layout = data.layout().clone();
        let options = CollisionOptions {
            packages: PackagePaths::new([root.join("packages")]),
            ..CollisionOptions::default()
        };
        let check = CollisionCheck::for_layout(&layout, None, &options)?;
        let data = urdf_data::CollisionFree::new(data, check.checker())?;
        let rows = stragen_groups::table::RowSource::values(&data);
        let set = TrainingSet::new(layout.clone(), rows.clone())?;
        let angles = layout.group_id(ANGLES).context("an angles group")?;
        let params = MapParams::default()
            .with_p(PLAN_P)
            .with_zeta(angles)
            .with_eta(angles)
            .check(&layout)?;
        let map = Arc::new(train(&set, &params)?);
        let plain = stragen_robot::planner_for(Arc::clone(&map), None)?;
        let planner =
            stragen_robot::planner_for(map, None)?.with_validity(Arc::new(check.clone()))?;
        let dim = layout.dim();
        let row = |i: usize| &rows[i * dim..(i + 1) * dim];
        let free: Vec<usize> = (0..PLAN_ROWS as usize)
            .filter(|&i| check.contacts(row(i)).is_ok_and(|c| c.is_empty()))
            .collect();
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
        let joints: Vec<String> = model
            .joints()
            .iter()
            .filter(|j| j.kind.is_movable())
            .map(|j| j.name.clone())
            .collect();
        let as_joints = |rows: &[Vec<f64>]| -> Result<Vec<Vec<f64>>> {
            rows.iter()
                .map(|r| {
                    let q = check.configuration(r)?;
                    Ok(model
                        .joints()
                        .iter()
                        .zip(model.joint_positions(&q)?)
                        .filter(|(j, _)| j.kind.is_movable())
                        .map(|(_, v)| v)
                        .collect())
                })
                .collect()
        };
        let mut plans = Vec::new();
        let n = free.len();
        for k in 0..PLAN_PAIRS {
            let (a, b) = (
                free[k * n / (2 * PLAN_PAIRS)],
                free[n - 1 - k * n / (2 * PLAN_PAIRS)],
            );
            let from = Query::full(&layout, row(a))?;
            let to = Query::full(&layout, row(b))?;
            for (label, method, shortcut) in &methods {
                let options = PlanOptions {
                    shortcut: *shortcut,
                    ..PlanOptions::default()
                };
                let without = plain.plan_with(&from, &to, method, options)?;
                let with = match planner.plan_with(&from, &to, method, options) {
                    Ok(t) => Some(as_joints(t.rows())?),
                    Err(stragen_plan::PlanError::NoValidRoute { .. }) => None,
                    Err(e) => return Err(e.into()),
                };
                plans.push(json!({
                    "label": format!("rows-{a}-{b}-{label}"),
                    "collision_free": with,
                    "without_collisions": as_joints(without.rows())?,
                }));
            }
        }
        written += plans.len();
        let doc = json!({
            "robot": name,
            "urdf": urdf,
            "packages": root.join("packages"),
            "joints": joints,
            "pairs": check.checker().pairs().map(|(a, b)| [a, b]).collect::<Vec<_>>(),
            "margin": check.margin(),
            "blocked": planner.blocked().map(ToString::to_string),
            "drawn": data.drawn(),
            "plans": plans,
        });
        crate::output::write_atomic(
            dir.join(format!("plans-{name}.json")),
            serde_json::to_string(&doc)?,
        )?;
    }
    Ok(written)
}
