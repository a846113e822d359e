//! `cargo xtask oracles`: the URDF model checked against Pinocchio and MuJoCo, the hand's
//! URDF loaded by every common loader, the map exports against networkx.
//!
//! Our side writes cases into `target/oracles/`: for each URDF (the Kanguera fixture,
//! the real robots under `fixtures/robots/`, and seeded random trees written here),
//! configurations with every link's position, the Jacobian of every link's origin,
//! the actuated joints' gravity torques and the centre of mass, as `urdf-model`
//! computes them. `xtask/oracles/test_pinocchio.py` (pytest, in the oracle venv)
//! loads each URDF with Pinocchio, resolves the mimics itself, and compares.
//! `xtask/oracles/test_plans.py` checks plans on maps of the URDF fixtures
//! (`oracles/plans.rs`): every row's tips and gravity torques recomputed by Pinocchio
//! from its joints, every row and ROS point inside the limits, the ends exact.

mod collisions;
mod graphs;
mod hand;
mod plans;
mod subchains;
mod trees;
mod verdicts;

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::Command;
use urdf_model::Model;

/// Random trees compared with Pinocchio.
pub(crate) const RANDOM_TREES: usize = 400;
/// Configurations per random tree.
const CONFIGS_PER_TREE: usize = 8;
/// Configurations per committed robot.
const CONFIGS_PER_ROBOT: usize = 60;

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask oracles` takes no arguments, got `{extra}`");
    }
    let python = crate::venv::python()?;
    let root = workspace_root();
    let dir = root.join("target/oracles");
    if dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(dir.join("trees"))?;
    std::fs::create_dir_all(dir.join("graphs"))?;
    std::fs::create_dir_all(dir.join("mujoco"))?;
    std::fs::create_dir_all(dir.join("plans"))?;
    std::fs::create_dir_all(dir.join("collisions"))?;
    std::fs::create_dir_all(dir.join("verdicts"))?;
    std::fs::create_dir_all(dir.join("subchains"))?;
    let subchain_rows = subchains::write(&dir.join("subchains"))?;
    println!(
        "    {subchain_rows} rows of sub-chains of the PR2 (the other joints held), for Pinocchio's reduced models, written to {}",
        dir.join("subchains").display()
    );
    let verdicts = verdicts::write(&dir.join("verdicts"))?;
    println!(
        "    {verdicts} URDFs (shipped by real robots, or malformed) with our verdicts, for Pinocchio's, written to {}",
        dir.join("verdicts").display()
    );
    let replays = hand::write(&root.join("fixtures/kanguera.urdf"), &dir.join("mujoco"))?;
    println!(
        "    {replays} simulation-1 trajectories for MuJoCo written to {}",
        dir.join("mujoco").display()
    );
    let plans = graphs::write(&dir.join("graphs"))?;
    println!(
        "    {plans} plans on two maps written to {}",
        dir.join("graphs").display()
    );
    let planned = plans::write(&dir.join("plans"))?;
    println!(
        "    {planned} plans on maps of the URDF fixtures written to {}",
        dir.join("plans").display()
    );
    let configs = collisions::write(&dir.join("collisions"))?;
    println!(
        "    {configs} configurations of {} robots with meshes, with our collision verdicts, written to {}",
        collisions::ROBOTS.len(),
        dir.join("collisions").display()
    );
    let collision_plans = collisions::write_plans(&dir.join("collisions"))?;
    println!(
        "    {collision_plans} plans with collisions on (and the same without) on maps of {} robots, written to {}",
        collisions::PLAN_ROBOTS.len() + 1,
        dir.join("collisions").display()
    );
    let mut robots: Vec<PathBuf> = vec![root.join("fixtures/kanguera.urdf")];
    for entry in std::fs::read_dir(root.join("fixtures/robots"))? {
        for file in std::fs::read_dir(entry?.path()).into_iter().flatten() {
            let path = file?.path();
            if path.extension().is_some_and(|e| e == "urdf") {
                robots.push(path);
            }
        }
    }
    robots.sort();
    let mut rng = ChaCha8Rng::seed_from_u64(0x0_5eed);
    let mut cases = Vec::new();
    for (k, urdf) in robots.iter().enumerate() {
        let name = urdf.file_stem().unwrap().to_string_lossy().into_owned();
        let out = dir.join(format!("robot-{k}-{name}.json"));
        dump(urdf, CONFIGS_PER_ROBOT, &mut rng, &out)?;
        cases.push(out);
    }
    for t in 0..RANDOM_TREES {
        let urdf = dir.join(format!("trees/tree-{t:03}.urdf"));
        crate::output::write_atomic(&urdf, trees::random_tree(&mut rng, t))?;
        let out = dir.join(format!("tree-{t:03}.json"));
        dump(&urdf, CONFIGS_PER_TREE, &mut rng, &out)?;
        cases.push(out);
    }
    crate::output::write_atomic(
        dir.join("manifest.json"),
        serde_json::to_string_pretty(&json!({
            "robots": robots.len(),
            "random_trees": RANDOM_TREES,
        }))?,
    )?;
    println!(
        "    {} robots and {RANDOM_TREES} random trees written to {}",
        robots.len(),
        dir.display()
    );
    // The binary whose `import` reads the bags the outside writers make (test_ros_bags.py);
    // `cargo test --release` in `cargo xtask ci` built it already.
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    crate::venv::run(
        Command::new(&cargo)
            .current_dir(&root)
            .args(["build", "--release", "-p", "stragen-cli"]),
        "cargo build --release -p stragen-cli",
    )?;
    crate::venv::run(
        Command::new(&python)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider"])
            .arg(root.join("xtask/oracles"))
            .env("STRAGEN_ORACLE_CASES", &dir)
            .env("STRAGEN_BIN", root.join("target/release/stragen")),
        "pytest xtask/oracles (the oracle venv)",
    )?;
    for (robot, _) in collisions::ROBOTS {
        let path = dir.join(format!("collisions/{robot}-measured.json"));
        let m: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(&path)
                .context("test_collisions.py writes <robot>-measured.json")?,
        )?;
        println!(
            "    {robot}: {} configurations × {} pairs against pybullet: both colliding {}, both free {}, ours only {}, pybullet's only {}, within 2 mm of contact {}; distances pybullet − ours {:.2e} … {:.2e} m, depths ours − pybullet {:.2e} … {:.2e} m (Bullet's 1 mm hull rounding)",
            m["configurations"],
            m["pairs"],
            m["confusion"]["both"],
            m["confusion"]["neither"],
            m["confusion"]["ours_only"],
            m["confusion"]["theirs_only"],
            m["within_tolerance"],
            m["distance_difference_m"][0].as_f64().unwrap_or(f64::NAN),
            m["distance_difference_m"][1].as_f64().unwrap_or(f64::NAN),
            m["depth_difference_m"][0].as_f64().unwrap_or(f64::NAN),
            m["depth_difference_m"][1].as_f64().unwrap_or(f64::NAN),
        );
    }
    for robot in collisions::PLAN_ROBOTS
        .map(|r| r.0)
        .into_iter()
        .chain(["kanguera"])
    {
        let path = dir.join(format!("collisions/{robot}-plans-measured.json"));
        let m: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(&path)
                .context("test_collisions.py writes <robot>-plans-measured.json")?,
        )?;
        println!(
            "    {robot}: {} of {} plans collision-free, replayed in pybullet {}× finer than their rows: deepest contact {:.2e} m; the same {} planned without collisions: {} collide; the map: {}",
            m["collision_free"],
            m["plans"],
            20,
            m["deepest_contact_replayed_m"].as_f64().unwrap_or(f64::NAN),
            m["plans"],
            m["without_collisions_colliding"],
            m["blocked"].as_str().unwrap_or("–")
        );
    }
    // What Pinocchio found on the plans' rows (test_plans.py writes it).
    let measured: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("plans/measured.json"))
            .context("test_plans.py writes plans/measured.json")?,
    )?;
    for (robot, m) in measured.as_object().into_iter().flatten() {
        println!(
            "    {robot}: {} plans, {} rows; against Pinocchio, tips within {:.1e} m, gravity torques within {:.1e} of the largest",
            m["plans"],
            m["rows"],
            m["tip_m"].as_f64().unwrap_or(f64::NAN),
            m["torque_rel"].as_f64().unwrap_or(f64::NAN)
        );
    }
    Ok(())
}

/// Our results for `configs` seeded configurations of the URDF at `urdf`, as JSON.
fn dump(urdf: &Path, configs: usize, rng: &mut ChaCha8Rng, out: &Path) -> Result<()> {
    let model =
        Model::from_urdf_file(urdf).with_context(|| format!("loading {}", urdf.display()))?;
    let mut data = model.data();
    let n = model.dof();
    let mut cases = Vec::with_capacity(configs);
    for c in 0..configs {
        let q: Vec<f64> = (0..n)
            .map(|k| model.sampling_range(k).lerp(rng.random::<f64>()))
            .collect();
        // Standard gravity, and every other configuration a random direction.
        let gravity = if c % 2 == 0 {
            Vector3::from(urdf_model::STANDARD_GRAVITY)
        } else {
            let v = Vector3::new(
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
                rng.random::<f64>() - 0.5,
            );
            v.normalize() * 9.80665
        };
        model.forward(&mut data, &q)?;
        let mut positions = Vec::new();
        let mut jacobians = Vec::new();
        for l in 0..model.links().len() {
            let link = model.link_id(&model.links()[l].name)?;
            positions.push(
                model
                    .link_pose(&data, link)
                    .translation
                    .vector
                    .as_slice()
                    .to_vec(),
            );
            let j = model.point_jacobian(&data, link, &nalgebra::Point3::origin());
            // Row-major 3 × n.
            jacobians.push(
                (0..3)
                    .flat_map(|r| (0..n).map(move |c| (r, c)))
                    .map(|(r, c)| j[(r, c)])
                    .collect::<Vec<f64>>(),
            );
        }
        let mut torques = vec![0.0; n];
        model.gravity_torques(&mut data, &gravity, &mut torques)?;
        let com = model
            .center_of_mass(&data)
            .map(|p| p.coords.as_slice().to_vec());
        cases.push(json!({
            "q": q,
            "gravity": gravity.as_slice(),
            "positions": positions,
            "jacobians": jacobians,
            "torques": torques,
            "com": com,
        }));
    }
    let doc = json!({
        "urdf": urdf,
        "actuated": model.actuated().iter().map(|&j| model.joint(j).name.clone()).collect::<Vec<_>>(),
        "links": model.links().iter().map(|l| l.name.clone()).collect::<Vec<_>>(),
        "configs": cases,
    });
    crate::output::write_atomic(out, serde_json::to_string(&doc)?)?;
    Ok(())
}
