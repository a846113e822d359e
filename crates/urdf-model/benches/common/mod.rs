//! The fixture robots the URDF benchmarks run on, shared by `urdf-model`'s bench and
//! `urdf-data`'s (which includes this file by path).

#![allow(dead_code)] // each bench uses part of it

use std::path::PathBuf;
use urdf_model::Model;

/// A file of `fixtures/`.
pub(crate) fn fixture(path: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(path)
}

/// The robots' names in benchmark ids.
pub(crate) const ROBOT_NAMES: [&str; 3] = ["panda-7-arm-joints", "ur5", "kanguera-16"];
/// Their URDFs, under `fixtures/`.
pub(crate) const ROBOT_FILES: [&str; 3] = [
    "robots/panda/panda.urdf",
    "robots/ur5/ur5_robot.urdf",
    "kanguera.urdf",
];

/// Each robot, named.
pub(crate) fn robots() -> Vec<(&'static str, Model)> {
    ROBOT_NAMES
        .into_iter()
        .zip(ROBOT_FILES)
        .map(|(name, path)| (name, Model::from_urdf_file(fixture(path)).unwrap()))
        .collect()
}
