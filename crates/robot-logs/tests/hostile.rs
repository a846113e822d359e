//! No recording makes the reader panic, hang or allocate without bound: valid MCAP and
//! SQLite3 files (written here with the crates' own writers) and ROS 1 bags (written by
//! `rosbags`: fixtures/bags) cut at any byte or with bytes changed are read to an answer
//! or to one error naming the file.

use proptest::prelude::*;
use robot_logs::{JointRows, Recording, RowOptions};
use std::collections::BTreeMap;

/// A `sensor_msgs/msg/JointState` as CDR writes it.
#[derive(serde::Serialize)]
struct State {
    sec: i32,
    nanosec: u32,
    frame_id: String,
    name: Vec<String>,
    position: Vec<f64>,
    velocity: Vec<f64>,
    effort: Vec<f64>,
}

fn cdr(k: usize) -> Vec<u8> {
    let state = State {
        sec: 1,
        nanosec: k as u32,
        frame_id: String::new(),
        name: vec!["a".into(), "b".into(), "c".into()],
        position: vec![k as f64, -(k as f64), 0.5],
        velocity: Vec::new(),
        effort: vec![0.1, 0.2, 0.3],
    };
    let mut out = vec![0, 1, 0, 0];
    out.extend(cdr_encoding::to_vec::<_, byteorder::LittleEndian>(&state).unwrap());
    out
}

fn mcap_bytes(compression: Option<mcap::Compression>) -> Vec<u8> {
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut w = mcap::WriteOptions::new()
            .compression(compression)
            .chunk_size(Some(512))
            .create(&mut buf)
            .unwrap();
        let schema = w
            .add_schema("sensor_msgs/msg/JointState", "ros2msg", b"")
            .unwrap();
        let channel = w
            .add_channel(schema, "/joint_states", "cdr", &BTreeMap::new())
            .unwrap();
        for k in 0..40 {
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: k,
                log_time: u64::from(k) * 1000,
                publish_time: u64::from(k) * 1000,
            };
            w.write_to_known_channel(&header, &cdr(k as usize)).unwrap();
        }
        w.finish().unwrap();
    }
    buf.into_inner()
}

fn sqlite_bytes() -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.db3");
    let db = rusqlite::Connection::open(&path).unwrap();
    db.execute_batch(
        "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, timestamp INTEGER NOT NULL, data BLOB NOT NULL);
         INSERT INTO topics VALUES (1, '/joint_states', 'sensor_msgs/msg/JointState', 'cdr', '');",
    )
    .unwrap();
    for k in 0..40 {
        db.execute(
            "INSERT INTO messages(topic_id, timestamp, data) VALUES (1, ?1, ?2)",
            rusqlite::params![k as i64 * 1000, cdr(k)],
        )
        .unwrap();
    }
    drop(db);
    std::fs::read(&path).unwrap()
}

fn ros1(compression: &str) -> Vec<u8> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/bags");
    std::fs::read(dir.join(format!("joint_states-{compression}.bag"))).unwrap()
}

fn originals() -> &'static [(&'static str, Vec<u8>)] {
    static FILES: std::sync::OnceLock<Vec<(&'static str, Vec<u8>)>> = std::sync::OnceLock::new();
    FILES.get_or_init(|| {
        vec![
            ("plain.mcap", mcap_bytes(None)),
            ("zstd.mcap", mcap_bytes(Some(mcap::Compression::Zstd))),
            ("lz4.mcap", mcap_bytes(Some(mcap::Compression::Lz4))),
            ("run.db3", sqlite_bytes()),
            ("none.bag", ros1("none")),
            ("bz2.bag", ros1("bz2")),
            ("lz4.bag", ros1("lz4")),
        ]
    })
}

/// Reads `bytes` as the file `name`: an answer (then rows) or an error naming it.
fn read(name: &str, bytes: &[u8]) -> Result<usize, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let rec = Recording::read(&path, "/joint_states").map_err(|e| e.to_string())?;
    let rows = JointRows::new(&rec, &RowOptions::default()).map_err(|e| e.to_string())?;
    Ok(rows.times_ns().len())
}

#[test]
fn the_files_as_written_are_read_whole() {
    for (name, bytes) in originals() {
        assert_eq!(read(name, bytes), Ok(40), "{name}");
    }
}

proptest! {
    #[test]
    fn cut_at_any_byte_is_an_error_naming_the_file_or_fewer_messages(which in 0usize..7, cut in 0.0f64..1.0) {
        let (name, bytes) = &originals()[which];
        let at = ((bytes.len() as f64) * cut) as usize;
        match read(name, &bytes[..at]) {
            Ok(rows) => prop_assert!(rows <= 40),
            Err(e) => prop_assert!(e.contains(name), "{}", e),
        }
    }

    #[test]
    fn changed_bytes_never_panic(which in 0usize..7, changes in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 1..8)) {
        let (name, bytes) = &originals()[which];
        let mut bytes = bytes.clone();
        let len = bytes.len();
        for (at, value) in changes {
            bytes[((len as f64) * at) as usize % len] = value;
        }
        match read(name, &bytes) {
            Ok(rows) => prop_assert!(rows <= 40),
            Err(e) => prop_assert!(e.contains(name), "{}", e),
        }
    }
}
