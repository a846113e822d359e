//! `stragen plan --max-acceleration … --ros FILE`: a trajectory timed under joint limits
//! (velocities from the URDF where it has them) and written as a ROS JointTrajectory.

mod common;
use common::{fails, ok, plan_args, trained};
use std::path::Path;

const ARM: &str = r#"<robot name="arm">
  <link name="base"/><link name="l1"/><link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1.5"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="tool"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="0.7"/></joint>
</robot>"#;

/// (joint names, points as (time s, positions, velocities, accelerations)).
type Points = (Vec<String>, Vec<(f64, Vec<f64>, Vec<f64>, Vec<f64>)>);

fn read_ros_json(path: &Path) -> Points {
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let names = doc["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_owned())
        .collect();
    let floats = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let points = doc["points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let t = &p["time_from_start"];
            let time = t["sec"].as_f64().unwrap() + 1e-9 * t["nanosec"].as_f64().unwrap();
            (
                time,
                floats(&p["positions"]),
                floats(&p["velocities"]),
                floats(&p["accelerations"]),
            )
        })
        .collect();
    (names, points)
}

#[test]
fn urdf_velocity_limits_and_the_acceleration_limit_hold() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("arm.urdf"), ARM).unwrap();
    ok(
        dir,
        &[
            "generate", "--urdf", "arm.urdf", "--mode", "babble", "-n", "3000", "-o", "a.csv",
        ],
    );
    ok(
        dir,
        &[
            "train",
            "--data",
            "a.csv",
            "--layout",
            "a.layout.json",
            "-o",
            "a.stragen",
            "--p",
            "0.05",
            "--zeta",
            "angles",
            "--eta",
            "angles",
        ],
    );
    let plan = |extra: &[&str]| {
        let mut args = vec![
            "plan",
            "--map",
            "a.stragen",
            "--from",
            "j1=-1.2,j2=-0.8",
            "--to",
            "j1=1.2,j2=0.7",
            "--planner",
            "roadmap",
            "--criterion",
            "angles",
            "--shortcut",
        ];
        args.extend_from_slice(extra);
        args.into_iter().map(str::to_owned).collect::<Vec<_>>()
    };
    let args = plan(&[
        "--urdf",
        "arm.urdf",
        "--max-acceleration",
        "3",
        "--ros",
        "t.json",
        "-o",
        "t.csv",
    ]);
    ok(dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
    let (names, points) = read_ros_json(&dir.join("t.json"));
    assert_eq!(names, ["j1", "j2"]);
    let vmax = [1.5, 0.7];
    let mut saturated = [false; 2];
    for (_, _, v, a) in &points {
        for j in 0..2 {
            assert!(v[j].abs() <= vmax[j] * (1.0 + 1e-9), "joint {j}: {v:?}");
            assert!(a[j].abs() <= 3.0 * (1.0 + 1e-9), "joint {j}: {a:?}");
            saturated[j] |=
                v[j].abs() >= vmax[j] * (1.0 - 1e-9) || a[j].abs() >= 3.0 * (1.0 - 1e-9);
        }
    }
    assert!(
        saturated.iter().any(|s| *s),
        "some limit is reached: the profile is tight"
    );
    assert!(
        points.windows(2).all(|w| w[1].0 > w[0].0),
        "times increase strictly"
    );
    assert_eq!(points.first().unwrap().2, [0.0, 0.0]);
    assert_eq!(points.last().unwrap().2, [0.0, 0.0]);
    // The CSV's times are the rows' times in the profile, its last the duration.
    let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    assert!(csv.starts_with("step,node,time_s,"));
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(2)
        .unwrap()
        .parse()
        .unwrap();
    assert!((last - points.last().unwrap().0).abs() < 1e-9, "{last}");

    // YAML of the same plan: the same points.
    let args = plan(&[
        "--urdf",
        "arm.urdf",
        "--max-acceleration",
        "3",
        "--ros",
        "t.yaml",
    ]);
    ok(dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
    let yaml = std::fs::read_to_string(dir.join("t.yaml")).unwrap();
    assert!(
        yaml.starts_with("joint_names:\n- \"j1\"\n- \"j2\"\npoints:\n"),
        "{yaml}"
    );
    assert_eq!(yaml.matches("- positions: ").count(), points.len());

    // The map records its URDF: without --urdf, the same limits and the same plan.
    let args = plan(&["--max-acceleration", "3", "--ros", "u.json"]);
    ok(dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        read_ros_json(&dir.join("u.json")),
        (names.clone(), points.clone()),
        "the map finds its URDF"
    );
    // --max-velocity fills in only where the URDF gives no limit.
    let args = plan(&[
        "--urdf",
        "arm.urdf",
        "--max-velocity",
        "100",
        "--max-acceleration",
        "3",
        "--ros",
        "u.json",
    ]);
    ok(dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(
        read_ros_json(&dir.join("u.json")),
        (names, points),
        "the URDF's limits win"
    );
}

#[test]
fn options_that_need_an_acceleration_limit_or_conflict_are_errors() {
    let tmp = trained();
    let dir = tmp.path();
    for (extra, message) in [
        (&["--ros", "t.yaml"][..], "--ros needs --max-acceleration"),
        (
            &["--max-velocity", "1"][..],
            "--max-velocity needs --max-acceleration",
        ),
        (&["--urdf", "x.urdf"][..], "--urdf needs --max-acceleration"),
        (
            &["--joint-group", "angles"][..],
            "--joint-group needs --max-acceleration",
        ),
        (
            &["--max-acceleration", "1", "--max-speed", "1"][..],
            "--max-speed and --max-acceleration time the trajectory two ways",
        ),
        (
            &[
                "--max-acceleration",
                "1",
                "--max-velocity",
                "1",
                "--ros",
                "t.txt",
            ][..],
            "the file name must end in .yaml, .yml or .json",
        ),
        (
            &["--max-acceleration", "0", "--max-velocity", "1"][..],
            "the acceleration limit must be positive and finite, got 0",
        ),
        (
            &["--max-acceleration", "1", "--max-velocity", "-2"][..],
            "the velocity limit must be positive and finite, got -2",
        ),
        (
            &[
                "--max-acceleration",
                "1",
                "--max-velocity",
                "1",
                "--urdf",
                "missing.urdf",
            ][..],
            "--urdf: cannot read missing.urdf: No such file or directory",
        ),
    ] {
        fails(dir, &plan_args(extra), message);
    }
    // A hand map is timed on the hand's own 16 independent URDF joints, as its exported
    // URDF names them; with --motors, the cams' motor angles beside it.
    ok(
        dir,
        &plan_args(&[
            "--max-acceleration",
            "10",
            "--max-velocity",
            "2",
            "--ros",
            "h.json",
            "--motors",
            "motors.csv",
            "-o",
            "h.csv",
        ]),
    );
    let (names, points) = read_ros_json(&dir.join("h.json"));
    let urdf = kanguera_model::Hand::kanguera().urdf_string().unwrap();
    assert_eq!(names.len(), 16);
    assert_eq!(names[0], "A_theta1");
    for name in &names {
        assert!(urdf.contains(&format!("<joint name=\"{name}\"")), "{name}");
    }
    for (_, _, v, _) in &points {
        assert!(v.iter().all(|v| v.abs() <= 2.0 + 1e-9));
    }
    let motors = std::fs::read_to_string(dir.join("motors.csv")).unwrap();
    let rows = std::fs::read_to_string(dir.join("h.csv")).unwrap();
    assert!(
        motors.starts_with("step,time_s,A.theta1.motor_rad,"),
        "{}",
        &motors[..80]
    );
    assert_eq!(motors.lines().count(), rows.lines().count());
    // Named by --joint-group, the layout's own 20 angle columns.
    ok(
        dir,
        &plan_args(&[
            "--max-acceleration",
            "10",
            "--max-velocity",
            "2",
            "--joint-group",
            "angles",
            "--ros",
            "h.yaml",
        ]),
    );
    let yaml = std::fs::read_to_string(dir.join("h.yaml")).unwrap();
    assert!(
        yaml.starts_with("joint_names:\n- \"A.theta1\"\n"),
        "{}",
        &yaml[..60]
    );
}
