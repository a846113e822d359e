//! ROS 1 bags written by `rosbags` (fixtures/bags/make_ros1_bags.py says what each
//! message holds): every compression ROS 1 has, a recording that never closed, and the
//! refusals, each naming the file.

use robot_logs::{JointRows, LogError, Recording, RowOptions, Storage};
use std::path::{Path, PathBuf};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/bags")
        .join(name)
}

#[test]
fn every_compression_and_an_unclosed_bag_hold_the_messages_rosbags_wrote() {
    for name in ["none", "bz2", "lz4", "unclosed"] {
        let path = fixture(&format!("joint_states-{name}.bag"));
        let rec = Recording::read(&path, "/joint_states").unwrap();
        assert_eq!(rec.storage, Storage::Ros1);
        assert_eq!(rec.messages.len(), 40, "{name}");
        for (k, m) in rec.messages.iter().enumerate() {
            assert_eq!(m.time_ns, 1_000_000_000 + k as i64, "{name}");
            assert_eq!(m.state.header.frame_id, "base");
            let (names, position) = if k % 5 == 0 {
                (vec!["c", "a", "b"], vec![0.5, k as f64, -(k as f64)])
            } else {
                (vec!["a", "b", "c"], vec![k as f64, -(k as f64), 0.5])
            };
            assert_eq!(m.state.name, names, "{name} {k}");
            assert_eq!(m.state.position, position, "{name} {k}");
            assert!(m.state.velocity.is_empty());
            assert_eq!(m.state.effort.len(), 3);
        }
        let rows = JointRows::new(&rec, &RowOptions::default()).unwrap();
        assert_eq!(rows.times_ns().len(), 40);
    }
}

#[test]
fn a_folder_of_bags_and_the_topics_in_ros2_spelling() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(
        fixture("joint_states-lz4.bag"),
        dir.path().join("run_0.bag"),
    )
    .unwrap();
    let rec = Recording::read(dir.path(), "/joint_states").unwrap();
    assert_eq!(rec.messages.len(), 40);
    let e = Recording::read(dir.path(), "/arm/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Topic { .. }), "{e}");
    assert!(
        e.to_string().contains(
            "no topic /arm/joint_states; the recording has: /chatter (std_msgs/msg/String), /joint_states (sensor_msgs/msg/JointState)"
        ),
        "{e}"
    );
    let e = Recording::read(dir.path(), "/chatter").unwrap_err();
    assert!(
        e.to_string()
            .contains("topic /chatter is of std_msgs/msg/String, not sensor_msgs/msg/JointState"),
        "{e}"
    );
}

#[test]
fn a_closed_bag_cut_at_a_record_boundary_is_cut_not_complete() {
    // The unclosed fixture is the closed one's bytes before its index: with the closed
    // header (index_pos set) those bytes are a cut file.
    let closed = std::fs::read(fixture("joint_states-none.bag")).unwrap();
    let unclosed = std::fs::read(fixture("joint_states-unclosed.bag")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("cut.bag");
    std::fs::write(&path, &closed[..unclosed.len()]).unwrap();
    let e = Recording::read(&path, "/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Damaged { .. }), "{e}");
    assert!(
        e.to_string().contains(&format!(
            "the bag header promises 2 connection and 12 chunk-info records in the index at byte {0}; the file ends at byte {0} after 0 and 0",
            unclosed.len()
        )),
        "{e}"
    );
    // Cut inside a chunk: the chunk's declared length is past the end.
    let at = closed.len() / 2;
    std::fs::write(&path, &closed[..at]).unwrap();
    let e = Recording::read(&path, "/joint_states").unwrap_err();
    assert!(
        e.to_string().contains(&format!("the file has {at} bytes")),
        "{e}"
    );
}

#[test]
fn a_joint_state_of_another_definition_is_refused_naming_the_message() {
    // Change the MD5 sum the connection records declare: the type's name stays, its
    // definition is another.
    let mut bytes = std::fs::read(fixture("joint_states-none.bag")).unwrap();
    let md5 = b"3066dcd76a6cfaef579bd0f34173e9fd";
    let mut at = 0;
    while let Some(k) = bytes[at..].windows(md5.len()).position(|w| w == md5) {
        bytes[at + k] = b'4';
        at += k + 1;
    }
    assert!(at > 0);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("other.bag");
    std::fs::write(&path, &bytes).unwrap();
    let e = Recording::read(&path, "/joint_states").unwrap_err();
    assert!(matches!(e, LogError::Message { index: 0, .. }), "{e}");
    assert!(
        e.to_string()
            .contains("other.bag: message 0 of /joint_states"),
        "{e}"
    );
    assert!(
        e.to_string().contains("another definition of the type"),
        "{e}"
    );
}
