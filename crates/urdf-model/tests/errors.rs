//! Every rejected description gives its typed error, naming the element and line.

use urdf_model::{Model, Problem, UrdfError};

/// A two-link robot with `joint` (the inside of `<robot>`) added.
fn robot(body: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\"/>\n{body}\n</robot>\n")
}

const HINGE: &str = r#"<joint name="hinge" type="revolute">
  <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/>
</joint>"#;

fn problem(text: &str) -> Problem {
    match Model::from_urdf_str(text) {
        Err(UrdfError::Invalid { origin, problem }) => {
            assert_eq!(origin, "<string>");
            problem
        }
        other => panic!("expected an invalid description, got {other:?}"),
    }
}

#[test]
fn the_base_robot_loads() {
    let model = Model::from_urdf_str(&robot(HINGE)).unwrap();
    assert_eq!(model.dof(), 1);
    assert_eq!(model.links()[0].name, "base");
}

#[test]
fn not_xml() {
    assert!(matches!(
        problem("<robot name=\"r\"><link"),
        Problem::XmlAt { line: 1, .. }
    ));
}

#[test]
fn missing_child_link() {
    let text = robot(&HINGE.replace("child link=\"arm\"", "child link=\"hand\""));
    let p = problem(&text);
    assert_eq!(
        p,
        Problem::MissingLink {
            joint: "hinge".into(),
            role: "child",
            link: "hand".into(),
            line: 4
        }
    );
    assert_eq!(
        p.to_string(),
        "line 4: joint `hinge`: its child link `hand` does not exist"
    );
}

#[test]
fn missing_parent_link() {
    let text = robot(&HINGE.replace("parent link=\"base\"", "parent link=\"floor\""));
    assert!(matches!(
        problem(&text),
        Problem::MissingLink { role: "parent", .. }
    ));
}

#[test]
fn two_roots() {
    let text = robot(&format!("<link name=\"lost\"/>\n{HINGE}"));
    assert_eq!(
        problem(&text),
        Problem::SeveralRoots {
            roots: vec!["base".into(), "lost".into()],
            line: 4,
        }
    );
}

#[test]
fn a_cycle() {
    let text = robot(&format!(
        "{HINGE}\n<link name=\"c\"/>\n{}\n{}",
        r#"<joint name="a" type="fixed"><parent link="arm"/><child link="c"/></joint>"#,
        r#"<joint name="b" type="fixed"><parent link="c"/><child link="base"/></joint>"#
    ));
    assert!(matches!(problem(&text), Problem::Cycle { .. }));
}

#[test]
fn a_link_with_two_parents() {
    let text = robot(&format!(
        "{HINGE}\n{}",
        r#"<joint name="again" type="fixed"><parent link="base"/><child link="arm"/></joint>"#
    ));
    assert!(matches!(problem(&text), Problem::TwoParents { second, .. } if second == "again"));
}

#[test]
fn floating_and_planar_joints() {
    for kind in ["floating", "planar"] {
        let text = robot(&HINGE.replace("type=\"revolute\"", &format!("type=\"{kind}\"")));
        assert!(
            matches!(problem(&text), Problem::UnsupportedJoint { kind: k, line: 4, .. } if k == kind),
            "{kind}"
        );
    }
}

#[test]
fn unknown_joint_type() {
    let text = robot(&HINGE.replace("type=\"revolute\"", "type=\"telescopic\""));
    assert!(matches!(problem(&text), Problem::Xml { .. }));
}

#[test]
fn mimic_of_a_missing_joint() {
    let text = robot(&HINGE.replace("<axis", "<mimic joint=\"ghost\"/><axis"));
    assert!(
        matches!(problem(&text), Problem::MimicMissing { source_joint, .. } if source_joint == "ghost")
    );
}

#[test]
fn mimic_cycle() {
    let text = format!(
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/><link name=\"d\"/>{}{}{}</robot>",
        r#"<joint name="j0" type="continuous"><parent link="a"/><child link="b"/></joint>"#,
        r#"<joint name="j1" type="continuous"><parent link="b"/><child link="c"/><mimic joint="j2"/></joint>"#,
        r#"<joint name="j2" type="continuous"><parent link="c"/><child link="d"/><mimic joint="j1"/></joint>"#,
    );
    assert!(matches!(problem(&text), Problem::MimicCycle { joints } if joints.len() == 3));
}

#[test]
fn mimic_of_a_fixed_joint() {
    let text = format!(
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>{}{}</robot>",
        r#"<joint name="weld" type="fixed"><parent link="a"/><child link="b"/></joint>"#,
        r#"<joint name="j" type="continuous"><parent link="b"/><child link="c"/><mimic joint="weld"/></joint>"#,
    );
    assert!(matches!(problem(&text), Problem::MimicOfFixed { .. }));
}

#[test]
fn a_mimic_on_a_fixed_joint_is_ignored() {
    let text = format!(
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/><link name=\"c\"/>{}{}</robot>",
        r#"<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>"#,
        r#"<joint name="weld" type="fixed"><parent link="b"/><child link="c"/><mimic joint="j"/></joint>"#,
    );
    assert_eq!(Model::from_urdf_str(&text).unwrap().dof(), 1);
}

#[test]
fn non_finite_numbers() {
    for (from, to, field) in [
        (
            "<axis xyz=\"0 0 1\"/>",
            "<axis xyz=\"0 NaN 1\"/>",
            "<axis xyz>",
        ),
        ("<axis", "<origin xyz=\"inf 0 0\"/><axis", "<origin xyz>"),
        ("<axis", "<origin rpy=\"0 nan 0\"/><axis", "<origin rpy>"),
        ("upper=\"1\"", "upper=\"inf\"", "<limit upper>"),
    ] {
        let text = robot(&HINGE.replace(from, to));
        assert!(
            matches!(problem(&text), Problem::NotFinite { field: f, line: 4, .. } if f == field),
            "{field}"
        );
    }
    let text = robot(HINGE).replace(
        "<link name=\"arm\"/>",
        "<link name=\"arm\"><inertial><mass value=\"NaN\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>",
    );
    assert!(matches!(
        problem(&text),
        Problem::NotFinite {
            field: "<mass value>",
            line: 3,
            ..
        }
    ));
}

#[test]
fn lower_above_upper() {
    let text = robot(&HINGE.replace("lower=\"-1\"", "lower=\"2\""));
    assert!(matches!(
        problem(&text),
        Problem::LimitsReversed {
            lower: 2.0,
            upper: 1.0,
            ..
        }
    ));
}

#[test]
fn zero_axis() {
    let text = robot(&HINGE.replace("0 0 1", "0 0 0"));
    assert!(matches!(problem(&text), Problem::ZeroAxis { .. }));
}

#[test]
fn negative_mass() {
    let text = robot(HINGE).replace(
        "<link name=\"arm\"/>",
        "<link name=\"arm\"><inertial><mass value=\"-1\"/><inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>",
    );
    assert!(matches!(problem(&text), Problem::NegativeMass { .. }));
}

#[test]
fn duplicate_names() {
    let text = robot(HINGE).replace(
        "<link name=\"arm\"/>",
        "<link name=\"arm\"/>\n<link name=\"arm\"/>",
    );
    assert!(matches!(
        problem(&text),
        Problem::DuplicateLink { line: 4, .. }
    ));
    let text = robot(&format!("{HINGE}\n{HINGE}"));
    assert!(matches!(
        problem(&text),
        Problem::DuplicateJoint { line: 8, .. }
    ));
}

#[test]
fn no_actuated_joint() {
    let text = robot(
        r#"<joint name="weld" type="fixed"><parent link="base"/><child link="arm"/></joint>"#,
    );
    assert_eq!(problem(&text), Problem::NoActuatedJoint);
}

#[test]
fn wrong_configurations() {
    let model = Model::from_urdf_str(&robot(HINGE)).unwrap();
    let mut data = model.data();
    assert!(matches!(
        model.forward(&mut data, &[]),
        Err(UrdfError::WrongLength {
            expected: 1,
            got: 0,
            ..
        })
    ));
    assert!(matches!(
        model.forward(&mut data, &[f64::INFINITY]),
        Err(UrdfError::NotFiniteInput { index: 0, .. })
    ));
}

#[test]
fn files_missing_and_too_large() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("none.urdf");
    assert!(matches!(
        Model::from_urdf_file(&missing),
        Err(UrdfError::Read { .. })
    ));
    let big = dir.path().join("big.urdf");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(urdf_model::MAX_URDF_BYTES + 1).unwrap();
    assert!(matches!(
        Model::from_urdf_file(&big),
        Err(UrdfError::TooLarge { .. })
    ));
    let bad = dir.path().join("bad.urdf");
    std::fs::write(&bad, robot(&HINGE.replace("0 0 1", "0 0 0"))).unwrap();
    let err = Model::from_urdf_file(&bad).unwrap_err().to_string();
    assert!(
        err.starts_with(&format!("{}: line 4: joint `hinge`", bad.display())),
        "{err}"
    );
}

/// Issue 30, class 5: what real robots ship is read; what the specification forbids is
/// refused naming the line.
#[test]
fn a_texture_without_filename_is_no_obstacle() {
    let text = robot(&format!(
        "<material name=\"skin\"><color rgba=\"1 0 0 1\"/><texture/></material>\n{HINGE}"
    ));
    let model = Model::from_urdf_str(&text).unwrap();
    assert_eq!(model.dof(), 1);
}

#[test]
fn foreign_elements_are_ignored_wherever_they_are() {
    let text = robot(&format!(
        "<gazebo reference=\"arm\"><plugin name=\"p\"><link name=\"x\"/></plugin></gazebo>\n\
         <transmission name=\"t\"><joint name=\"hinge\"/></transmission>\n{}",
        HINGE.replace("<axis", "<calibration rising=\"0\"/><foo bar=\"1\"/><axis")
    ));
    assert_eq!(Model::from_urdf_str(&text).unwrap().dof(), 1);
}

#[test]
fn a_revolute_joint_without_limit_is_refused_with_its_line() {
    let text = robot(&HINGE.replace(
        "  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n",
        "",
    ));
    assert_eq!(
        problem(&text),
        Problem::NoLimit {
            joint: "hinge".into(),
            kind: "revolute",
            line: 4
        }
    );
    // A continuous joint needs none.
    let text = robot(&HINGE.replace("revolute", "continuous").replace(
        "  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n",
        "",
    ));
    assert_eq!(Model::from_urdf_str(&text).unwrap().dof(), 1);
}

#[test]
fn parse_errors_name_their_line() {
    let cases = [
        (
            HINGE.replace("velocity=\"1\"", ""),
            "line 6: <limit> needs the attribute `velocity`",
        ),
        (
            HINGE.replace("xyz=\"0 0 1\"", "xyz=\"0 0\""),
            "line 5: <axis xyz=\"0 0\">: expected 3 number(s)",
        ),
        (
            HINGE.replace("upper=\"1\"", "upper=\"1.0.0\""),
            "line 6: <limit upper=\"1.0.0\">",
        ),
        (
            HINGE.replace("<child link=\"arm\"/>", "<child/>"),
            "line 5: <child> needs the attribute `link`",
        ),
        (
            format!(
                "<link name=\"m\"><collision><geometry><mesh/></geometry></collision></link>\n{HINGE}"
            ),
            "line 4: <mesh> needs the attribute `filename`",
        ),
        (
            format!("{HINGE}\n<link name=\"open\">"),
            "line 9: not a readable URDF: ill-formed document: expected `</link>`",
        ),
        (format!("{HINGE}\n<link name=\"x\"></joint>"), "line 8"),
        (
            HINGE.replace("<axis", "<axis xyz=\"1 0 0\"/><axis"),
            "<joint> at line 4 has a second <axis>",
        ),
        (
            format!(
                "<link name=\"p\">\n<collision><geometry><plane normal=\"0 0 1\"/></geometry></collision></link>\n{HINGE}"
            ),
            "line 5: not a readable URDF: <geometry> holds <plane>, not a URDF shape",
        ),
        (
            format!("<link name=\"p\"><collision><geometry/></collision></link>\n{HINGE}"),
            "line 4: not a readable URDF: <geometry> holds no shape",
        ),
    ];
    for (body, expected) in cases {
        let text = robot(&body);
        let message = problem(&text).to_string();
        assert!(
            message.contains(expected),
            "{message} (expected {expected})"
        );
    }
}

#[test]
fn deep_nesting_and_too_many_elements_are_refused_in_bounded_time() {
    let deep = robot(&format!(
        "{}{}",
        "<a>".repeat(30_000),
        "</a>".repeat(30_000)
    ));
    let message = problem(&deep).to_string();
    assert!(
        message.contains("line 4") && message.contains("deeper than 256"),
        "{message}"
    );
    let many: String = (0..urdf_model::MAX_LINKS)
        .map(|i| format!("<link name=\"l{i}\"/>\n"))
        .collect();
    let message = problem(&robot(&many)).to_string();
    assert!(
        message.contains("more links than the limit of 10000"),
        "{message}"
    );
}

/// A visual without what it needs (a mesh without a file, a shape that is not a URDF
/// shape) is left out, as Pinocchio leaves it: visuals do not stop kinematics. A
/// collision without them is refused (leaving it out would make collision checks lie).
#[test]
fn incomplete_visuals_are_left_out() {
    let text = robot(&format!(
        "{}\n<link name=\"tool\">\n\
         <visual><geometry><mesh/></geometry></visual>\n\
         <visual><geometry><plane normal=\"0 0 1\"/></geometry><material name=\"x\"/></visual>\n\
         <visual><geometry><box size=\"1 2 3\"/></geometry></visual>\n\
         </link>\n<joint name=\"f\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tool\"/></joint>",
        HINGE
    ));
    let model = Model::from_urdf_str(&text).unwrap();
    let tool = model.link(model.link_id("tool").unwrap());
    assert_eq!(tool.visuals.len(), 1);
}
