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
