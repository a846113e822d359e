//! A sub-chain of a big robot end to end (issue 31, item 6): `generate --urdf` with
//! `--chain`/`--joints`/`--hold` on the PR2's full URDF, then `train`, `plan` and `view`
//! with the held joints where the data set held them.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn pr2() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/pr2/pr2.urdf")
}

fn run(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// Runs a command that must succeed; its standard output, then its standard error.
fn ok(dir: &Path, args: &[&str]) -> String {
    let out = run(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{args:?}: {stderr}");
    String::from_utf8_lossy(&out.stdout).into_owned() + &stderr
}

fn fails(dir: &Path, args: &[&str], code: i32, says: &str) {
    let out = run(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "{args:?}: {stderr}");
    assert!(
        stderr.contains(says),
        "{args:?}: `{stderr}` should say `{says}`"
    );
}

const ARM: [&str; 7] = [
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_forearm_roll_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
];

#[test]
fn the_pr2_right_arm_is_babbled_trained_planned_and_viewed_with_the_rest_held() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let urdf = pr2().display().to_string();
    let said = ok(
        dir,
        &[
            "generate",
            "--urdf",
            &urdf,
            "--chain",
            "torso_lift_link:r_gripper_tool_frame",
            "--hold",
            "torso_lift_joint=0.2",
            "--mode",
            "babble",
            "--period",
            "60",
            "-n",
            "1500",
            "-o",
            "arm.csv",
        ],
    );
    assert!(said.contains("7 of 20 joints vary; 13 held: "), "{said}");
    assert!(said.contains("torso_lift_joint = 0.2"), "{said}");
    let csv = std::fs::read_to_string(dir.join("arm.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let mut expected = vec![
        "r_gripper_tool_frame.x",
        "r_gripper_tool_frame.y",
        "r_gripper_tool_frame.z",
    ];
    expected.extend(ARM);
    let torques: Vec<String> = ARM.iter().map(|j| format!("{j}.tau")).collect();
    expected.extend(torques.iter().map(String::as_str));
    assert_eq!(header, expected);
    let layout: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("arm.layout.json")).unwrap())
            .unwrap();
    let held = layout["robot"]["settings"]["held"].as_object().unwrap();
    assert_eq!(held.len(), 13);
    assert_eq!(held["torso_lift_joint"], 0.2);
    assert_eq!(held["head_pan_joint"], 0.0);
    ok(
        dir,
        &[
            "train",
            "--data",
            "arm.csv",
            "--layout",
            "arm.layout.json",
            "-o",
            "arm.stragen",
            "--p",
            "0.05",
            "--zeta",
            "angles",
            "--eta",
            "angles",
        ],
    );
    // From the first row's joints to the last's: the plan's rows are the robot's, its
    // held joints where the data set held them (the map's record).
    let rows: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let state = |row: &[&str]| {
        ARM.iter()
            .zip(&row[3..10])
            .map(|(j, v)| format!("{j}={v}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let (from, to) = (state(&rows[0]), state(&rows[rows.len() - 1]));
    ok(
        dir,
        &[
            "plan",
            "--map",
            "arm.stragen",
            "--from",
            &from,
            "--to",
            &to,
            "--json",
            "t.json",
            "-o",
            "t.csv",
        ],
    );
    let plan = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    // After step, node, row and values: the layout's columns.
    let plan_header: Vec<&str> = plan.lines().next().unwrap().split(',').collect();
    assert_eq!(plan_header[4..], expected[..]);
    let first: Vec<f64> = plan
        .lines()
        .nth(1)
        .unwrap()
        .split(',')
        .skip(4)
        .map(|v| v.parse().unwrap())
        .collect();
    let data: Vec<f64> = rows[0].iter().map(|v| v.parse().unwrap()).collect();
    // The plan's first row is the start: its tip and torques those the data set's row
    // has, computed with the same held joints (to round-off).
    for (c, (a, b)) in first.iter().zip(&data).enumerate() {
        assert!(
            (a - b).abs() <= 1e-9 * (1.0 + b.abs()),
            "column {}: {a} vs {b}",
            header[c]
        );
    }
    let said = ok(
        dir,
        &[
            "view",
            "--map",
            "arm.stragen",
            "--trajectory",
            "t.json",
            "-o",
            "v.html",
        ],
    );
    assert!(
        said.contains("wrote v.html: viewer of 1 trajectory"),
        "{said}"
    );
    // The page plays every row, and draws the tip the map learned.
    let html = std::fs::read_to_string(dir.join("v.html")).unwrap();
    let start = html.find(r#"class="sv-data">"#).unwrap() + r#"class="sv-data">"#.len();
    let end = start + html[start..].find("</script>").unwrap();
    let page: serde_json::Value = serde_json::from_str(&html[start..end]).unwrap();
    assert_eq!(page["trajectories"][0]["frames"], plan.lines().count() - 1);
    let tip = page["tips"][0].as_u64().unwrap() as usize;
    assert_eq!(page["links"][tip]["name"], "r_gripper_tool_frame");
}

#[test]
fn sub_chain_options_are_checked_naming_the_joint_and_writing_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let urdf = pr2().display().to_string();
    for (extra, code, says) in [
        (
            vec!["--joints", "r_elbow"],
            1,
            "joint `r_elbow` (to vary) is not a joint of robot `pr2`",
        ),
        (
            vec![
                "--joints",
                "r_elbow_flex_joint",
                "--hold",
                "r_elbow_flex_joint=0",
            ],
            1,
            "is held (--hold) and also varies",
        ),
        (
            vec!["--hold", "torso_lift_joint=2"],
            1,
            "outside its limits [0, 0.31]",
        ),
        (
            vec!["--hold", "torso_lift_joint"],
            2,
            "expected JOINT=VALUE",
        ),
        (vec!["--hold", "torso_lift_joint=up"], 2, "the value `up`"),
        (
            vec!["--chain", "torso_lift_link"],
            2,
            "expected ROOT_LINK:TIP_LINK",
        ),
        (
            vec!["--chain", "a:b", "--joints", "r_elbow_flex_joint"],
            2,
            "cannot be used with",
        ),
        (
            vec!["--chain", "r_gripper_tool_frame:torso_lift_link"],
            1,
            "is not on the way from the root",
        ),
    ] {
        let mut args = vec!["generate", "--urdf", &urdf, "-n", "50", "-o", "x.csv"];
        args.extend_from_slice(&extra);
        fails(dir, &args, code, says);
        assert!(!dir.join("x.csv").exists(), "{extra:?}");
    }
    // The options are a URDF's only.
    fails(
        dir,
        &["generate", "--joints", "A.theta1", "-o", "x.csv"],
        1,
        "--joints applies to a robot given by --urdf",
    );
}
