//! Collision-free data sets of the Panda: no row in collision, in every mode.

use robot_collision::{
    AcmOptions, AllowedCollisions, CollisionModel, MissingMeshes, PackagePaths, RobotGeometry,
    Scene,
};
use std::path::Path;
use stragen_groups::table::RowSource;
use urdf_data::{CollisionFree, DatasetParams, Mode};
use urdf_model::Model;

fn robot(file: &str) -> (Model, CollisionModel) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots");
    let urdf = root.join(file);
    let model = Model::from_urdf_file(&urdf).unwrap();
    let g = RobotGeometry::from_urdf(
        &model,
        &urdf,
        &PackagePaths::new([root.join("packages")]),
        MissingMeshes::Error,
    )
    .unwrap();
    let acm = AllowedCollisions::compute(
        &model,
        &g,
        &AcmOptions {
            samples: 2000,
            ..AcmOptions::default()
        },
    )
    .unwrap();
    let checker = CollisionModel::new(&model, g, acm, &Scene::empty()).unwrap();
    (model, checker)
}

/// The Panda in workspace and babble mode; a sweep on the Allegro hand (the Panda's
/// sweep starts with every joint at its lower limit, a configuration in collision, and is
/// refused — checked too).
#[test]
fn every_mode_keeps_only_free_rows_and_a_sweep_stops_at_contact() {
    let (panda, panda_checker) = robot("panda/panda.urdf");
    let refused = CollisionFree::new(
        DatasetParams::new(Mode::Sweep, 100).check(&panda).unwrap(),
        &panda_checker,
    );
    assert!(matches!(
        refused,
        Err(urdf_data::DataError::InvalidParameter { what: "mode", .. })
    ));
    let (hand, hand_checker) = robot("allegro/allegro_right_hand.urdf");
    for mode in [Mode::Workspace, Mode::Babble { period: 100.0 }, Mode::Sweep] {
        let (model, checker) = if matches!(mode, Mode::Sweep) {
            (&hand, &hand_checker)
        } else {
            (&panda, &panda_checker)
        };
        let mut data = checker.data();
        let set = DatasetParams::new(mode, 600).check(model).unwrap();
        let order = set.joint_order().to_vec();
        let plain = set.clone();
        let free = CollisionFree::new(set, checker).unwrap();
        let columns = free.layout().dim();
        let rows = free.values();
        let n = rows.len() / columns;
        let angles = free
            .layout()
            .group(free.layout().group_id(urdf_data::ANGLES).unwrap())
            .range();
        let q_of = |row: &[f64]| {
            let mut q = vec![0.0; model.dof()];
            for (c, &a) in angles.clone().zip(&order) {
                q[a] = row[c];
            }
            q
        };
        for row in rows.chunks(columns) {
            assert!(
                checker.is_free(&mut data, &q_of(row)).unwrap(),
                "{}",
                mode.name()
            );
        }
        match mode {
            Mode::Sweep => {
                // Fewer rows when a joint stopped, one joint moving at a time.
                assert!(n <= 600 && n > 1);
                for w in rows.chunks(columns).collect::<Vec<_>>().windows(2) {
                    let moved = angles.clone().filter(|&c| w[0][c] != w[1][c]).count();
                    assert!(moved <= 1, "{moved} joints moved between two sweep rows");
                }
                // The plain sweep collides where this one stopped, or there was nothing
                // to stop.
                let collided = plain
                    .values()
                    .chunks(columns)
                    .any(|r| !checker.is_free(&mut data, &q_of(r)).unwrap());
                assert_eq!(collided, n < 600);
            }
            _ => {
                assert_eq!(n, 600);
                assert!(free.drawn() >= 600);
            }
        }
    }
}
