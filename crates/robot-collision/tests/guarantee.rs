//! The segment check's documented guarantee, as a property: on a segment called free,
//! no point of one body lies deeper than the margin inside another. With balls, a
//! contact's depth is exactly the deepest point's, so dense sampling measures it.

use proptest::prelude::*;
use robot_collision::{
    AllowedCollisions, CollisionModel, MissingMeshes, PackagePaths, RobotGeometry, Scene,
};

/// A three-joint arm (axes z, y, z) whose links end in balls, and a ball obstacle.
fn robot(lengths: [f64; 3], radii: [f64; 3], obstacle: [f64; 4]) -> CollisionModel {
    let link = |name: &str, r: f64, l: f64| {
        format!(
            r#"<link name="{name}"><collision><origin xyz="{l} 0 0"/><geometry><sphere radius="{r}"/></geometry></collision></link>"#
        )
    };
    let joint = |name: &str, parent: &str, child: &str, x: f64, axis: &str| {
        format!(
            r#"<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/><origin xyz="{x} 0 0"/><axis xyz="{axis}"/><limit lower="-3.2" upper="3.2" effort="1" velocity="1"/></joint>"#
        )
    };
    let urdf = format!(
        r#"<robot name="arm"><link name="base"/>{}{}{}{}{}{}</robot>"#,
        link("l1", radii[0], lengths[0]),
        link("l2", radii[1], lengths[1]),
        link("l3", radii[2], lengths[2]),
        joint("j1", "base", "l1", 0.0, "0 0 1"),
        joint("j2", "l1", "l2", lengths[0], "0 1 0"),
        joint("j3", "l2", "l3", lengths[1], "0 0 1"),
    );
    let model = urdf_model::Model::from_urdf_str(&urdf).unwrap();
    let geometry = RobotGeometry::from_urdf(
        &model,
        "arm.urdf".as_ref(),
        &PackagePaths::default(),
        MissingMeshes::Error,
    )
    .unwrap();
    let scene = Scene::parse(
        &format!(
            r#"{{"obstacles": [{{"name": "ball", "sphere": {}, "xyz": [{}, {}, {}]}}]}}"#,
            obstacle[3], obstacle[0], obstacle[1], obstacle[2]
        ),
        "scene.json".as_ref(),
    )
    .unwrap();
    // Only the adjacent pairs allowed: l1 × l3 and every link × the ball are checked.
    let mut allowed = AllowedCollisions::none("arm");
    allowed.insert("l1", "l2", robot_collision::Reason::Adjacent);
    allowed.insert("l2", "l3", robot_collision::Reason::Adjacent);
    CollisionModel::new(&model, geometry, allowed, &scene).unwrap()
}

proptest! {
    #[test]
    fn a_segment_called_free_has_no_point_deeper_than_the_margin(
        lengths in prop::array::uniform3(0.1..0.6f64),
        radii in prop::array::uniform3(0.03..0.15f64),
        obstacle in (-0.8..0.8f64, -0.8..0.8f64, -0.5..0.5f64, 0.05..0.3f64),
        q0 in prop::array::uniform3(-3.1..3.1f64),
        q1 in prop::array::uniform3(-3.1..3.1f64),
        margin in 1e-3..0.05f64,
    ) {
        let checker = robot(lengths, radii, [obstacle.0, obstacle.1, obstacle.2, obstacle.3]);
        let mut data = checker.data();
        let check = checker.check_segment(&mut data, &q0, &q1, margin).unwrap();
        match &check.blocked {
            None => {
                for k in 0..=400 {
                    let t = f64::from(k) / 400.0;
                    let q: Vec<f64> = (0..3).map(|j| q0[j] + t * (q1[j] - q0[j])).collect();
                    let deepest = checker
                        .contacts(&mut data, &q)
                        .unwrap()
                        .first()
                        .map_or(0.0, |c| c.depth);
                    prop_assert!(deepest <= margin + 1e-9, "t {t}: {deepest} deeper than {margin}");
                }
            }
            Some((t, contacts)) => {
                // A blocked segment is blocked for real: the configuration it names is in
                // contact, and its contacts are that configuration's.
                let q: Vec<f64> = (0..3).map(|j| q0[j] + t * (q1[j] - q0[j])).collect();
                let found = checker.contacts(&mut data, &q).unwrap();
                prop_assert!(!found.is_empty());
                prop_assert_eq!(found.len(), contacts.len());
            }
        }
        // Both ends are checked exactly.
        for q in [&q0, &q1] {
            if !checker.is_free(&mut data, q).unwrap() {
                prop_assert!(check.blocked.is_some());
            }
        }
    }
}
