//! `<visual>` shapes: read as written (origin, geometry, colour of the element or of
//! the robot-level material of its name), and rejected when a number is not finite or
//! a size is negative.

use nalgebra::Vector3;
use urdf_model::{Geometry, Model, Problem, UrdfError};

fn robot(visuals: &str) -> String {
    format!(
        r#"<robot name="r">
<material name="steel"><color rgba="0.5 0.5 0.6 1"/></material>
<link name="base">
{visuals}
</link>
<link name="arm"/>
<joint name="hinge" type="continuous"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/></joint>
</robot>"#
    )
}

#[test]
fn every_geometry_is_read_with_its_origin_and_colour() {
    let text = robot(
        r#"<visual><origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
  <geometry><box size="0.1 0.2 0.3"/></geometry>
  <material name="red"><color rgba="1 0 0 1"/></material></visual>
<visual><geometry><cylinder radius="0.02" length="0.5"/></geometry>
  <material name="steel"/></visual>
<visual><geometry><sphere radius="0.03"/></geometry></visual>
<visual><geometry><mesh filename="package://r/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry></visual>
<visual><geometry><mesh filename="base.dae"/></geometry></visual>"#,
    );
    let model = Model::from_urdf_str(&text).unwrap();
    let visuals = &model.links()[0].visuals;
    assert_eq!(visuals.len(), 5);
    assert_eq!(
        visuals[0].geometry,
        Geometry::Box {
            size: Vector3::new(0.1, 0.2, 0.3)
        }
    );
    assert_eq!(
        visuals[0].origin.translation.vector,
        Vector3::new(0.1, 0.0, 0.0)
    );
    // rpy (0, π/2, 0) turns the box's x axis onto the link's −z.
    let x = visuals[0].origin.rotation * Vector3::x();
    assert!((x - Vector3::new(0.0, 0.0, -1.0)).norm() < 1e-15);
    assert_eq!(visuals[0].rgba, Some([1.0, 0.0, 0.0, 1.0]));
    assert_eq!(
        visuals[1].geometry,
        Geometry::Cylinder {
            radius: 0.02,
            length: 0.5
        }
    );
    assert_eq!(
        visuals[1].rgba,
        Some([0.5, 0.5, 0.6, 1.0]),
        "the named material"
    );
    assert_eq!(visuals[2].geometry, Geometry::Sphere { radius: 0.03 });
    assert_eq!(visuals[2].rgba, None);
    assert_eq!(
        visuals[3].geometry,
        Geometry::Mesh {
            filename: "package://r/meshes/base.stl".into(),
            scale: Vector3::new(0.001, 0.001, 0.001)
        }
    );
    assert!(
        matches!(&visuals[4].geometry, Geometry::Mesh { scale, .. } if *scale == Vector3::new(1.0, 1.0, 1.0))
    );
    assert!(model.links()[1].visuals.is_empty());
}

fn problem(text: &str) -> Problem {
    match Model::from_urdf_str(text) {
        Err(UrdfError::Invalid { problem, .. }) => problem,
        other => panic!("expected an invalid description, got {other:?}"),
    }
}

#[test]
fn a_negative_radius_is_refused_naming_the_link_and_line() {
    let p = problem(&robot(
        r#"<visual><geometry><cylinder radius="-0.02" length="0.5"/></geometry></visual>"#,
    ));
    assert_eq!(
        p,
        Problem::NegativeSize {
            link: "base".into(),
            field: "<cylinder radius>",
            value: -0.02,
            line: 3
        }
    );
    assert_eq!(
        p.to_string(),
        "line 3: link `base`: <cylinder radius> -0.02 is negative"
    );
}

#[test]
fn a_negative_box_edge_is_refused() {
    assert!(matches!(
        problem(&robot(
            r#"<visual><geometry><box size="1 -1 1"/></geometry></visual>"#
        )),
        Problem::NegativeSize {
            field: "<box size>",
            ..
        }
    ));
}

#[test]
fn a_mirrored_mesh_is_taken() {
    let model = Model::from_urdf_str(&robot(
        r#"<visual><geometry><mesh filename="m.stl" scale="-1 1 1"/></geometry></visual>"#,
    ))
    .unwrap();
    assert_eq!(model.links()[0].visuals.len(), 1);
}

#[test]
fn a_non_finite_visual_number_is_refused() {
    for visual in [
        r#"<visual><origin xyz="NaN 0 0"/><geometry><sphere radius="1"/></geometry></visual>"#,
        r#"<visual><origin rpy="0 inf 0"/><geometry><sphere radius="1"/></geometry></visual>"#,
        r#"<visual><geometry><sphere radius="inf"/></geometry></visual>"#,
        r#"<visual><geometry><mesh filename="m" scale="1 NaN 1"/></geometry></visual>"#,
        r#"<visual><geometry><sphere radius="1"/></geometry><material name="x"><color rgba="1 NaN 0 1"/></material></visual>"#,
    ] {
        assert!(
            matches!(problem(&robot(visual)), Problem::NotFinite { line: 3, .. }),
            "{visual}"
        );
    }
}

#[test]
fn the_kanguera_fixture_has_a_shape_on_the_palm_and_every_phalanx() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/kanguera.urdf");
    let model = Model::from_urdf_file(path).unwrap();
    let shaped = model
        .links()
        .iter()
        .filter(|l| !l.visuals.is_empty())
        .count();
    assert_eq!(shaped, 16);
}
