//! The collision geometry and allowed-collision matrices of the committed robots.

use robot_collision::{
    AcmOptions, AllowedCollisions, CollisionError, CollisionModel, MissingMeshes, PackagePaths,
    Reason, RobotGeometry, Scene,
};
use std::path::{Path, PathBuf};
use urdf_model::Model;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots")
}

fn packages() -> PackagePaths {
    PackagePaths::new([fixtures().join("packages")])
}

fn robot(name: &str) -> (Model, PathBuf) {
    let urdf = match name {
        "panda" => fixtures().join("panda/panda.urdf"),
        "ur5" => fixtures().join("ur5/ur5_robot.urdf"),
        _ => fixtures().join("allegro/allegro_right_hand.urdf"),
    };
    (Model::from_urdf_file(&urdf).unwrap(), urdf)
}

#[test]
fn every_collision_shape_of_the_fixtures_is_read() {
    for (name, shapes) in [("panda", 17), ("ur5", 8), ("allegro", 21)] {
        let (model, urdf) = robot(name);
        let g = RobotGeometry::from_urdf(&model, &urdf, &packages(), MissingMeshes::Error).unwrap();
        assert_eq!(g.shape_count(), shapes, "{name}");
        assert!(g.skipped().is_empty());
    }
}

#[test]
fn a_missing_mesh_names_link_file_and_line_or_is_skipped_aloud() {
    let (model, urdf) = robot("panda");
    let e = RobotGeometry::from_urdf(
        &model,
        &urdf,
        &PackagePaths::default(),
        MissingMeshes::Error,
    )
    .unwrap_err();
    let CollisionError::MeshMissing {
        line,
        link,
        filename,
        ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(link, "panda_link0");
    assert!(filename.ends_with("collision/link0.stl"));
    let text = std::fs::read_to_string(&urdf).unwrap();
    let at = text.lines().nth(line - 1).unwrap();
    assert!(at.contains("<collision"), "line {line}: {at}");
    assert!(e.to_string().contains("--package-path"), "{e}");
    let g = RobotGeometry::from_urdf(&model, &urdf, &PackagePaths::default(), MissingMeshes::Skip)
        .unwrap();
    assert_eq!(g.skipped().len(), 9);
    assert_eq!(g.shape_count(), 17 - 9);
}

/// MoveIt's setup assistant made the Panda's SRDF that its package ships: the matrix
/// computed here, at MoveIt's default 10 000 samples, is theirs pair for pair and
/// reason for reason. (The UR5's SRDF is written by hand, every reason `User`, and
/// names no pair of `ee_link`, whose small box came later: its other adjacent pairs
/// are ours.)
#[test]
fn the_computed_matrix_is_moveits_and_reads_back_from_its_srdf() {
    for (name, srdf) in [
        ("panda", "panda_description/srdf/panda.srdf"),
        ("ur5", "ur_description/srdf/ur5.srdf"),
    ] {
        let (model, urdf) = robot(name);
        let g = RobotGeometry::from_urdf(&model, &urdf, &packages(), MissingMeshes::Error).unwrap();
        let ours = AllowedCollisions::compute(&model, &g, &AcmOptions::default()).unwrap();
        let srdf = fixtures()
            .join("packages/example-robot-data/robots")
            .join(srdf);
        let theirs = AllowedCollisions::read_srdf(&srdf, &model).unwrap();
        let listed = |acm: &AllowedCollisions| -> Vec<String> {
            acm.pairs()
                .map(|(a, b, r)| format!("{a} {b} {r:?}"))
                .collect()
        };
        if name == "panda" {
            assert_eq!(listed(&ours), listed(&theirs), "{name}");
        } else {
            let adjacent = ours
                .pairs()
                .filter(|p| p.2 == Reason::Adjacent && p.0 != "ee_link" && p.1 != "ee_link");
            for (a, b, _) in adjacent {
                assert!(theirs.allows(a, b), "{name}: {a} {b}");
            }
        }
        // Written and read back: the same matrix.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("robot.srdf");
        std::fs::write(&path, ours.to_srdf()).unwrap();
        assert_eq!(AllowedCollisions::read_srdf(&path, &model).unwrap(), ours);
        let checker = CollisionModel::new(&model, g, ours, &Scene::empty()).unwrap();
        assert!(checker.pair_count() > 0);
    }
}

#[test]
fn an_srdf_naming_an_unknown_link_is_refused_with_its_line() {
    let (model, _) = robot("ur5");
    let e = AllowedCollisions::parse_srdf(
        "<robot name=\"ur5\">\n<disable_collisions link1=\"base_link\" link2=\"nose\" reason=\"Never\"/>\n</robot>",
        Path::new("ur5.srdf"),
        &model,
    )
    .unwrap_err()
    .to_string();
    assert!(e.starts_with("ur5.srdf:2:") && e.contains("nose"), "{e}");
}
