//! A recording's messages as rows: latest values kept, resampling, and every refusal
//! naming the file and the message. (Bags written by outside software are read in
//! `cargo xtask oracles`: xtask/oracles/test_ros_bags.py.)

use robot_logs::{
    Header, JointRows, JointState, LogError, Recording, RowOptions, Stamped, Storage, Time,
};
use std::path::PathBuf;

fn state(names: &[&str], position: &[f64], effort: &[f64]) -> JointState {
    JointState {
        header: Header {
            stamp: Time { sec: 0, nanosec: 0 },
            frame_id: String::new(),
        },
        name: names.iter().map(|n| n.to_string()).collect(),
        position: position.to_vec(),
        velocity: Vec::new(),
        effort: effort.to_vec(),
    }
}

fn recording(messages: Vec<(i64, JointState)>) -> Recording {
    Recording {
        path: PathBuf::from("run.mcap"),
        topic: "/joint_states".into(),
        storage: Storage::Mcap,
        messages: messages
            .into_iter()
            .map(|(time_ns, state)| Stamped { time_ns, state })
            .collect(),
    }
}

#[test]
fn joints_keep_their_latest_value_and_rows_start_once_every_joint_has_one() {
    let rec = recording(vec![
        (0, state(&["a"], &[1.0], &[])),
        (10, state(&["b", "a"], &[2.0, 1.5], &[])),
        (20, state(&["b"], &[3.0], &[])),
        (30, state(&["a", "b"], &[4.0, 5.0], &[])),
    ]);
    let rows = JointRows::new(&rec, &RowOptions::default()).unwrap();
    assert_eq!(rows.joints(), ["a", "b"]);
    assert_eq!(rows.values(), [1.5, 2.0, 1.5, 3.0, 4.0, 5.0]);
    assert_eq!(rows.times_ns(), [10, 20, 30]);
    assert!(!rows.has_efforts(), "no message has efforts");
    assert_eq!(
        rows.notes()[0],
        "the first 1 messages left out: not every joint had had a position yet"
    );
    // Chosen columns, in the order given.
    let only = JointRows::new(
        &rec,
        &RowOptions {
            joints: Some(vec!["b".into()]),
            rate: None,
        },
    )
    .unwrap();
    assert_eq!(only.values(), [2.0, 3.0, 5.0]);
}

#[test]
fn a_rate_gives_rows_between_the_messages_on_straight_lines() {
    let rec = recording(vec![
        (0, state(&["a"], &[0.0], &[1.0])),
        (1_000_000, state(&["a"], &[1.0], &[3.0])),
    ]);
    let rows = JointRows::new(
        &rec,
        &RowOptions {
            joints: None,
            rate: Some(4000.0),
        },
    )
    .unwrap();
    // 1 ms at 4 kHz: 5 rows, positions then efforts.
    assert_eq!(rows.times_ns(), [0, 250_000, 500_000, 750_000, 1_000_000]);
    assert_eq!(
        rows.values(),
        [0.0, 1.0, 0.25, 1.5, 0.5, 2.0, 0.75, 2.5, 1.0, 3.0]
    );
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e300] {
        let e = JointRows::new(
            &rec,
            &RowOptions {
                joints: None,
                rate: Some(rate),
            },
        )
        .unwrap_err();
        assert!(
            matches!(e, LogError::InvalidParameter { what: "rate", .. }),
            "{rate}: {e}"
        );
    }
}

#[test]
fn a_message_that_contradicts_itself_is_named() {
    let cases = [
        (
            state(&["a", "b"], &[1.0], &[]),
            "2 names but 1 values of position",
        ),
        (
            state(&["a", "a"], &[1.0, 2.0], &[]),
            "joint `a` named twice",
        ),
        (state(&["a"], &[f64::NAN], &[]), "joint `a`: position NaN"),
        (
            state(&["a"], &[1.0], &[1.0, 2.0]),
            "1 names but 2 values of effort",
        ),
    ];
    for (bad, says) in cases {
        let rec = recording(vec![(0, state(&["a"], &[0.0], &[])), (7, bad)]);
        let e = JointRows::new(&rec, &RowOptions::default()).unwrap_err();
        let text = e.to_string();
        assert!(
            text.starts_with("run.mcap: message 1 of /joint_states (t = 7 ns): "),
            "{text}"
        );
        assert!(text.contains(says), "`{text}` should say `{says}`");
    }
    let rec = recording(vec![(0, state(&["a"], &[0.0], &[]))]);
    let e = JointRows::new(
        &rec,
        &RowOptions {
            joints: Some(vec!["a".into(), "z".into()]),
            rate: None,
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("never a position for z"), "{e}");
}

#[test]
fn files_that_are_not_recordings_are_refused_naming_them() {
    let dir = tempfile::tempdir().unwrap();
    let text = dir.path().join("notes.mcap");
    std::fs::write(&text, "hello").unwrap();
    let e = Recording::read(&text, "/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Format { .. }), "{e}");
    assert!(
        e.to_string().contains(
            "notes.mcap: not a recording (rosbag2 in MCAP or SQLite3 storage, or a ROS 1 bag)"
        ),
        "{e}"
    );
    let ros1 = dir.path().join("old.bag");
    std::fs::write(&ros1, "#ROSBAG V2.0\n....").unwrap();
    let e = Recording::read(&ros1, "/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Damaged { .. }), "{e}");
    assert!(
        e.to_string().contains("old.bag: damaged or cut short"),
        "{e}"
    );
    let empty = dir.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let e = Recording::read(&empty, "/joint_states").unwrap_err();
    assert!(
        e.to_string()
            .contains("a folder without .mcap, .db3 or .bag files"),
        "{e}"
    );
    let e = Recording::read(&dir.path().join("nope.mcap"), "/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Read { .. }), "{e}");
}
