//! A sub-chain of a big robot: some joints vary, the rest are held (`Joints`), on the
//! PR2's full URDF (20 actuated joints) and small robots written here.

use std::path::PathBuf;
use urdf_data::{DataError, DatasetParams, Joints, Mode, RowModel, UrdfRobot, UrdfSource};
use urdf_model::{Model, STANDARD_GRAVITY};

fn pr2_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/pr2/pr2.urdf")
}

fn pr2() -> Model {
    Model::from_urdf_file(pr2_path()).unwrap()
}

const RIGHT_ARM: [&str; 7] = [
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_forearm_roll_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
];

/// The angle columns' names of a data set.
fn joint_columns(rows: &RowModel) -> Vec<String> {
    rows.layout().columns()[rows.joint_columns()]
        .iter()
        .map(|c| c.name.clone())
        .collect()
}

#[test]
fn the_pr2_right_arm_from_its_full_urdf_has_seven_varying_joints() {
    let model = pr2();
    assert_eq!(
        model.dof(),
        20,
        "the PR2 of example-robot-data: 20 actuated joints"
    );
    let chain = Joints::chain("torso_lift_link", "r_gripper_tool_frame");
    let data = DatasetParams::new(Mode::Babble { period: 50.0 }, 300)
        .with_joints(chain)
        .check(&model)
        .unwrap();
    let rows = data.row_model();
    assert_eq!(joint_columns(rows), RIGHT_ARM);
    // The chain's last link is the one tip; 3 + 7 + 7 columns.
    assert_eq!(rows.tip_names(), ["r_gripper_tool_frame"]);
    assert_eq!(rows.layout().dim(), 17);
    assert_eq!(rows.held().len(), model.dof() - 7);
    // The same data set by naming the joints, and the tip.
    let named = DatasetParams::new(Mode::Babble { period: 50.0 }, 300)
        .with_joints(Joints::only(RIGHT_ARM))
        .with_tips(["r_gripper_tool_frame"])
        .check(&model)
        .unwrap();
    assert_eq!(named.values(), data.values());
}

/// Every row of a sub-chain's data set is the whole robot's row at the held values.
#[test]
fn a_held_robots_rows_are_the_whole_robots_rows_at_the_held_values() {
    let model = pr2();
    let torso = model.joint_id("torso_lift_joint").unwrap();
    let torso_limits = model.joint(torso).limits.unwrap();
    let joints = Joints::only(RIGHT_ARM)
        .holding("torso_lift_joint", 0.2)
        .holding("l_shoulder_pan_joint", -0.5);
    let tips = ["r_gripper_tool_frame", "l_gripper_tool_frame"];
    let data = DatasetParams::new(Mode::Workspace, 50)
        .with_seed(7)
        .with_tips(tips)
        .with_joints(joints)
        .check(&model)
        .unwrap();
    assert!(torso_limits.lower <= 0.2 && 0.2 <= torso_limits.upper);
    let held = data.row_model().held();
    assert!(held.contains(&("torso_lift_joint".to_owned(), 0.2)));
    assert!(held.contains(&("l_shoulder_pan_joint".to_owned(), -0.5)));
    let whole = RowModel::new(&model, &tips.map(String::from), STANDARD_GRAVITY).unwrap();
    let mut ws = whole.workspace();
    let held_value = |name: &str| held.iter().find(|h| h.0 == name).map(|h| h.1);
    let names: Vec<String> = joint_columns(data.row_model());
    for row in data.rows() {
        let mut full = vec![0.0; whole.layout().dim()];
        for (c, column) in whole.layout().columns()[whole.joint_columns()]
            .iter()
            .enumerate()
        {
            let value = match names.iter().position(|n| *n == column.name) {
                Some(k) => row[data.row_model().joint_columns().start + k],
                None => held_value(&column.name).expect("a joint varies or is held"),
            };
            full[whole.joint_columns().start + c] = value;
        }
        whole.complete_row(&mut ws, &mut full);
        // Tips: the same six columns, bit for bit.
        assert_eq!(row[..6], full[..6]);
        // Torques of the varying joints, bit for bit.
        for (k, name) in names.iter().enumerate() {
            let c = whole
                .layout()
                .columns()
                .iter()
                .position(|col| col.name == format!("{name}.tau"))
                .unwrap();
            assert_eq!(row[6 + names.len() + k], full[c], "{name}.tau");
        }
    }
    // The left arm's pan joint held at −0.5 moves the left tip away from its place at 0.
    let at_zero = DatasetParams::new(Mode::Workspace, 1)
        .with_seed(7)
        .with_tips(tips)
        .with_joints(Joints::only(RIGHT_ARM).holding("torso_lift_joint", 0.2))
        .check(&model)
        .unwrap();
    assert_ne!(at_zero.values()[3..6], data.values()[3..6]);
}

#[test]
fn held_joints_default_to_zero_or_the_middle_of_their_limits() {
    let model = pr2();
    let rows =
        RowModel::with_joints(&model, &[], STANDARD_GRAVITY, &Joints::only(RIGHT_ARM)).unwrap();
    for (name, value) in rows.held() {
        let joint = model.joint(model.joint_id(&name).unwrap());
        let expected = match joint.limits {
            Some(l) if !(l.lower <= 0.0 && 0.0 <= l.upper) => 0.5 * (l.lower + l.upper),
            _ => 0.0,
        };
        assert_eq!(value, expected, "{name}");
    }
    // The PR2's torso (0 ≤ z ≤ 0.33) at 0; a joint whose limits exclude 0 at their middle.
    let urdf = r#"<robot name="arm"><link name="base"/><link name="l1"/><link name="tip"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
      <joint name="j2" type="prismatic"><parent link="l1"/><child link="tip"/>
        <axis xyz="1 0 0"/><limit lower="0.1" upper="0.3" effort="5" velocity="1"/></joint></robot>"#;
    let small = Model::from_urdf_str(urdf).unwrap();
    let rows = RowModel::with_joints(&small, &[], STANDARD_GRAVITY, &Joints::only(["j1"])).unwrap();
    assert_eq!(rows.held(), vec![("j2".to_owned(), 0.2)]);
    // The tip follows j2 at 0.2: at j1 = 0 it is 0.2 m along x.
    let mut row = vec![0.0; rows.layout().dim()];
    rows.complete_row(&mut rows.workspace(), &mut row);
    assert!((row[0] - 0.2).abs() < 1e-15, "{row:?}");
}

#[test]
fn holding_alone_holds_the_joints_named() {
    let model = pr2();
    let rows = RowModel::with_joints(
        &model,
        &["r_gripper_tool_frame".to_owned()],
        STANDARD_GRAVITY,
        &Joints::all().holding("torso_lift_joint", 0.1),
    )
    .unwrap();
    assert_eq!(rows.held(), vec![("torso_lift_joint".to_owned(), 0.1)]);
    assert_eq!(rows.varying().len(), model.dof() - 1);
    assert!(!joint_columns(&rows).contains(&"torso_lift_joint".to_owned()));
}

#[test]
fn a_sub_chains_record_opens_the_same_rows() {
    let (source, model) = UrdfSource::read(&pr2_path()).unwrap();
    let data = DatasetParams::new(Mode::Workspace, 20)
        .with_joints(
            Joints::chain("torso_lift_link", "r_gripper_tool_frame").holding("head_pan_joint", 0.3),
        )
        .check(&model)
        .unwrap()
        .with_source(&source);
    let record = data.layout().robot().unwrap();
    let json = serde_json::to_value(record).unwrap();
    assert_eq!(json["settings"]["held"]["head_pan_joint"], 0.3);
    assert_eq!(
        json["settings"]["held"].as_object().unwrap().len(),
        model.dof() - 7
    );
    let robot = UrdfRobot::from_record(record).unwrap();
    let opened = robot.open(None).unwrap();
    assert!(opened.layout().same_columns(data.layout()));
    assert_eq!(opened.held(), data.row_model().held());
    let mut ws = opened.workspace();
    for row in data.rows() {
        let mut again = row.clone();
        again[..3].fill(0.0);
        again[10..].fill(0.0);
        opened.complete_row(&mut ws, &mut again);
        assert_eq!(again, row);
    }
    // A record of every joint varying writes no `held`.
    let all = DatasetParams::new(Mode::Workspace, 2)
        .check(&model)
        .unwrap()
        .with_source(&source);
    let json = serde_json::to_value(all.layout().robot().unwrap()).unwrap();
    assert!(json["settings"].get("held").is_none());
}

#[test]
fn selections_that_do_not_fit_the_robot_are_refused_naming_the_joint() {
    let model = pr2();
    let refuse = |joints: Joints, says: &str| {
        // The option the problem came from, as the CLI's and Python's names give it.
        let expected = match (&joints.vary, says) {
            (_, s) if s.contains("held") || s.contains("outside") || s.contains("finite") => "hold",
            (urdf_data::Vary::Chain { .. }, _) => "chain",
            _ => "joints",
        };
        let e = RowModel::with_joints(&model, &[], STANDARD_GRAVITY, &joints).unwrap_err();
        let DataError::Joints { option, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(*option, expected, "{e}");
        assert!(e.to_string().contains(says), "`{e}` should say `{says}`");
    };
    refuse(
        Joints::only(["r_elbow"]),
        "joint `r_elbow` (to vary) is not a joint",
    );
    refuse(
        Joints::only(["r_gripper_r_finger_joint"]),
        "is a <mimic> of `r_gripper_l_finger_joint`",
    );
    refuse(Joints::only(["r_gripper_palm_joint"]), "is a fixed joint");
    refuse(
        Joints::only(["r_wrist_roll_joint", "r_wrist_roll_joint"]),
        "named twice",
    );
    refuse(
        Joints::only(RIGHT_ARM).holding("r_elbow_flex_joint", 0.0),
        "is held (--hold) and also varies",
    );
    refuse(
        Joints::only(RIGHT_ARM).holding("torso_lift_joint", 1.0),
        "outside its limits",
    );
    refuse(
        Joints::only(RIGHT_ARM).holding("torso_lift_joint", f64::NAN),
        "not a finite number",
    );
    refuse(
        Joints::only(RIGHT_ARM)
            .holding("torso_lift_joint", 0.1)
            .holding("torso_lift_joint", 0.2),
        "held twice",
    );
    refuse(
        Joints::chain("r_gripper_tool_frame", "torso_lift_link"),
        "is not on the way from the root to `torso_lift_link`",
    );
    refuse(
        Joints::chain("torso_lift_link", "nowhere"),
        "link `nowhere`",
    );
    refuse(
        Joints::chain("r_gripper_palm_link", "r_gripper_tool_frame"),
        "no joint of robot",
    );
}

#[test]
fn a_sweep_of_a_sub_chain_moves_only_its_joints() {
    let model = pr2();
    let data = DatasetParams::new(Mode::Sweep, 71)
        .with_joints(Joints::only(RIGHT_ARM))
        .with_tips(["r_gripper_tool_frame"])
        .check(&model)
        .unwrap();
    let rows: Vec<Vec<f64>> = data.rows().collect();
    // 70 steps, 10 per joint: each joint column changes in its own 10 rows only.
    for (k, _) in RIGHT_ARM.iter().enumerate() {
        let moved: Vec<usize> = (1..rows.len())
            .filter(|&i| rows[i][3 + k] != rows[i - 1][3 + k])
            .collect();
        assert_eq!(
            moved,
            (1 + 10 * k..=10 * (k + 1)).collect::<Vec<_>>(),
            "joint {k}"
        );
    }
    // Too few rows for the seven, but not for the whole robot's count.
    let e = DatasetParams::new(Mode::Sweep, 7)
        .with_joints(Joints::only(RIGHT_ARM))
        .check(&model)
        .unwrap_err();
    assert!(e.to_string().contains("varying joints"), "{e}");
}
