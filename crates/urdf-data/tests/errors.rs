//! Data-set parameters a robot cannot be sampled with: each refused, naming the parameter.

use urdf_data::{DataError, DatasetParams, Mode};
use urdf_model::{Model, UrdfError};

const HINGE: &str = r#"<joint name="hinge" type="revolute">
  <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/>
</joint>"#;

fn robot(body: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\"/>\n{body}\n</robot>\n")
}

#[test]
fn a_tip_that_is_not_a_link() {
    let model = Model::from_urdf_str(&robot(HINGE)).unwrap();
    let err = DatasetParams::new(Mode::Workspace, 10)
        .with_tips(["hand"])
        .check(&model)
        .unwrap_err();
    assert!(matches!(err, DataError::Model(UrdfError::UnknownLink { name }) if name == "hand"));
}

#[test]
fn bad_data_set_parameters() {
    let model = Model::from_urdf_str(&robot(HINGE)).unwrap();
    let check = |p: DatasetParams| p.check(&model).unwrap_err();
    assert!(matches!(
        check(DatasetParams::new(Mode::Workspace, 0)),
        DataError::InvalidParameter {
            what: "samples",
            ..
        }
    ));
    assert!(matches!(
        check(DatasetParams::new(Mode::Sweep, 1)),
        DataError::InvalidParameter {
            what: "samples",
            ..
        }
    ));
    assert!(matches!(
        check(DatasetParams::new(Mode::Babble { period: 1.0 }, 10)),
        DataError::InvalidParameter { what: "period", .. }
    ));
    assert!(matches!(
        check(DatasetParams::new(Mode::Workspace, 10).with_gravity([0.0, f64::NAN, 0.0])),
        DataError::InvalidParameter {
            what: "gravity",
            ..
        }
    ));
    assert!(matches!(
        check(DatasetParams::new(Mode::Workspace, 10).with_tips(["arm", "arm"])),
        DataError::InvalidParameter { what: "tip", .. }
    ));
    assert!("spiral".parse::<Mode>().is_err());
}
