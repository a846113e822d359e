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

/// The robots planned on: the two arms with meshes, and the Allegro hand (boxes), each
/// with the rows babbled for its map (the UR5's joints turn ±2π: a map of fewer rows joins
/// its nodes by segments of radians, most of them through the arm).
pub(super) const PLAN_ROBOTS: [(&str, &str, u64); 3] = [
    ("panda", ROBOTS[0].1, 2000),
    ("ur5", ROBOTS[1].1, 20_000),
    ("allegro", "allegro/allegro_right_hand.urdf", 2000),
];

/// The activity percentage of the maps planned on.
const PLAN_P: f64 = 0.05;
/// Pairs of free data rows planned between, per robot.
const PLAN_PAIRS: usize = 6;

/// A robot's map and what it plans with, for [`plan_cases`].
struct Planned<'a> {
    name: &'a str,
    /// The URDF pybullet loads.
    urdf: &'a Path,
    model: &'a Model,
    layout: stragen_groups::Layout,
    rows: Vec<f64>,
    map: stragen_map::Map,
    check: stragen_robot::collision::CollisionCheck,
    methods: Vec<(&'static str, stragen_plan::Method, bool)>,
}

/// Plans with collisions on (and the same plans without) on maps of the robots with
/// meshes, trained on collision-free babbling (`urdf_data::CollisionFree`), and on the
/// Kanguera hand's simulation 1: every row as its movable joints' positions, for
/// pybullet to replay 20× finer than the rows. Returns how many plans.
pub(super) fn write_plans(dir: &Path) -> Result<usize> {
    use stragen_map::{MapParams, TrainingSet, train};
    use stragen_plan::Criterion;
    use stragen_robot::collision::{CollisionCheck, CollisionOptions};
    use urdf_data::{ANGLES, DatasetParams, Mode, UrdfSource};

    let root = workspace_root().join("fixtures/robots");
    let mut written = 0;
    for (name, file, samples) in PLAN_ROBOTS {
        let urdf = root.join(file);
        let (source, model) = UrdfSource::read(&urdf)?;
        let tips: &[&str] = if name == "panda" {
            &[crate::shared::PANDA_TIP]
        } else {
            &[]
        };
        let data = DatasetParams::new(Mode::Babble { period: 300.0 }, samples)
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
        let map = train(&set, &params)?;
        let criterion = Criterion::group(&layout, angles)?;
        written += plan_cases(
            dir,
            Planned {
                name,
                urdf: &urdf,
                model: &model,
                layout,
                rows,
                map,
                check,
                methods: methods(criterion),
            },
            json!({"drawn": data.drawn()}),
        )?;
    }
    // The hand: the paper's simulation 1 and its map, planned on the positions.
    let hand = kanguera_model::Hand::kanguera();
    let urdf = dir.join("kanguera.urdf");
    crate::output::write_atomic(&urdf, hand.urdf_string()?)?;
    let model = Model::from_urdf_file(&urdf)?;
    let data = kanguera_data::DatasetParams::new(
        kanguera_data::Mode::Sequential {
            order: kanguera_model::Digit::ALL,
        },
        1000,
    )
    .check(&hand)?;
    let layout = data.layout().clone();
    let rows = data.values();
    let set = TrainingSet::new(layout.clone(), rows.clone())?;
    let map = train(&set, &MapParams::default().with_p(0.01).check(&layout)?)?;
    let check = CollisionCheck::for_layout(&layout, None, &CollisionOptions::default())?;
    let criterion = Criterion::named(&layout, kanguera_data::POSITIONS)?;
    written += plan_cases(
        dir,
        Planned {
            name: "kanguera",
            urdf: &urdf,
            model: &model,
            layout,
            rows,
            map,
            check,
            methods: methods(criterion),
        },
        json!({}),
    )?;
    Ok(written)
}

/// Every planner, on `criterion`: diffusion, optimal, roadmap with shortcutting.
fn methods(criterion: stragen_plan::Criterion) -> Vec<(&'static str, stragen_plan::Method, bool)> {
    use stragen_plan::Method;
    vec![
        ("diffusion", Method::diffusion(), false),
        ("optimal", Method::optimal(criterion.clone()), false),
        (
            "roadmap",
            Method::roadmap(criterion, stragen_plan::DEFAULT_K),
            true,
        ),
    ]
}

/// Plans between pairs of the robot's free rows, with collisions and without, written
/// as `plans-<name>.json`; `extra` joins the document. Returns how many plans.
fn plan_cases(dir: &Path, p: Planned<'_>, extra: serde_json::Value) -> Result<usize> {
    use std::sync::Arc;
    use stragen_plan::{PlanOptions, Query};
    let Planned {
        name,
        urdf,
        model,
        layout,
        rows,
        map,
        check,
        methods,
    } = p;
    let map = Arc::new(map);
    let plain = stragen_robot::planner_for(Arc::clone(&map), None)?;
    let planner = stragen_robot::planner_for(map, None)?.with_validity(Arc::new(check.clone()))?;
    let dim = layout.dim();
    let row = |i: usize| &rows[i * dim..(i + 1) * dim];
    let free: Vec<usize> = (0..rows.len() / dim)
        .filter(|&i| check.contacts(row(i)).is_ok_and(|c| c.is_empty()))
        .collect();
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
    // Pairs of free rows, and the data's first and last rows whatever they are (the
    // hand's: the paper's fist, in collision, and the open hand).
    let mut pairs: Vec<(usize, usize)> = (0..PLAN_PAIRS)
        .map(|k| {
            (
                free[k * n / (2 * PLAN_PAIRS)],
                free[n - 1 - k * n / (2 * PLAN_PAIRS)],
            )
        })
        .collect();
    pairs.push((0, rows.len() / dim - 1));
    for (a, b) in pairs {
        let from = Query::full(&layout, row(a))?;
        let to = Query::full(&layout, row(b))?;
        for (label, method, shortcut) in &methods {
            let options = PlanOptions {
                shortcut: *shortcut,
                ..PlanOptions::default()
            };
            let without = match plain.plan_with(&from, &to, method, options) {
                Ok(t) => Some(as_joints(t.rows())?),
                Err(stragen_plan::PlanError::NoRoute { .. }) => None,
                Err(e) => return Err(e.into()),
            };
            let with = match planner.plan_with(&from, &to, method, options) {
                Ok(t) => Some(as_joints(t.rows())?),
                Err(
                    stragen_plan::PlanError::NoValidRoute { .. }
                    | stragen_plan::PlanError::NoRoute { .. }
                    | stragen_plan::PlanError::Blocked { .. },
                ) => None,
                Err(e) => return Err(e.into()),
            };
            plans.push(json!({
                "label": format!("rows-{a}-{b}-{label}"),
                "collision_free": with,
                "without_collisions": without,
            }));
        }
    }
    let mut doc = json!({
        "robot": name,
        "urdf": urdf,
        "packages": workspace_root().join("fixtures/robots/packages"),
        "joints": joints,
        "pairs": check.checker().pairs().map(|(a, b)| [a, b]).collect::<Vec<_>>(),
        "margin": check.margin(),
        "blocked": planner.blocked().map(ToString::to_string),
        "plans": plans,
    });
    if let (Some(d), Some(e)) = (doc.as_object_mut(), extra.as_object()) {
        d.extend(e.clone());
    }
    crate::output::write_atomic(
        dir.join(format!("plans-{name}.json")),
        serde_json::to_string(&doc)?,
    )?;
    Ok(plans.len())
}
