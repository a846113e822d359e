//! Recorded robot logs in: the `sensor_msgs/msg/JointState` messages of one topic of a
//! rosbag2 recording — MCAP storage (the default since ROS 2 Iron) or SQLite3 storage,
//! CDR-encoded — or of a ROS 1 bag, as a data set's rows, with the layout written beside
//! them.
//!
//! [`Recording::read`] reads the topic's messages (a `.mcap`, `.db3` or `.bag` file, or a
//! folder of them); [`JointRows::new`] makes one row per message (or rows at a
//! fixed rate) of the joints' positions, and the measured efforts when every message has
//! them; [`JointRows::with_robot`] puts them on a URDF robot's columns, its tips and
//! static torques computed by the model exactly as `stragen generate --urdf` computes
//! them. Readers: Foxglove's `mcap`, `rusqlite` (SQLite bundled), `cdr-encoding`; ROS 1
//! bags by this crate (their bz2 chunks by `bzip2`, lz4 by `lz4`).
//!
//! # Example
//! ```no_run
//! use robot_logs::{JointRows, Recording, RowOptions};
//! let rec = Recording::read("run1.mcap".as_ref(), "/joint_states")?;
//! let rows = JointRows::new(&rec, &RowOptions::default())?;
//! rows.write_csv("run1.csv".as_ref(), "run1.layout.json".as_ref())?;
//! # Ok::<(), robot_logs::LogError>(())
//! ```

mod error;
mod rosbag1;
mod rows;
mod storage;

pub use error::LogError;
pub use rows::{JointRows, MAX_RESAMPLED_ROWS, RowOptions};

use std::path::{Path, PathBuf};

/// The largest recording file read, bytes (read whole: 2 GiB).
pub const MAX_RECORDING_BYTES: u64 = 2 << 30;

/// The message type read.
pub const JOINT_STATE: &str = "sensor_msgs/msg/JointState";

/// One `sensor_msgs/msg/JointState` as recorded.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct JointState {
    /// `header`.
    pub header: Header,
    /// `name`: the joints, in this message's order.
    pub name: Vec<String>,
    /// `position`, rad or m (empty, or as long as `name`).
    pub position: Vec<f64>,
    /// `velocity` (empty, or as long as `name`).
    pub velocity: Vec<f64>,
    /// `effort`, N·m or N (empty, or as long as `name`).
    pub effort: Vec<f64>,
}

/// `std_msgs/msg/Header`.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Header {
    /// `stamp`.
    pub stamp: Time,
    /// `frame_id`.
    pub frame_id: String,
}

/// `builtin_interfaces/msg/Time`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
pub struct Time {
    /// Seconds.
    pub sec: i32,
    /// Nanoseconds, < 10⁹.
    pub nanosec: u32,
}

/// One message of the topic: its time and contents.
#[derive(Debug, Clone, PartialEq)]
pub struct Stamped {
    /// The header's stamp, ns; the time it was logged when the stamp is zero.
    pub time_ns: i64,
    /// The message.
    pub state: JointState,
}

/// Which storage a recording is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum Storage {
    /// MCAP (`.mcap`).
    Mcap,
    /// SQLite3 (`.db3`).
    Sqlite3,
    /// A ROS 1 bag (`.bag`, format 2.0).
    Ros1,
}

/// A topic's `JointState` messages, read from a recording, in time order.
#[derive(Debug, Clone)]
pub struct Recording {
    /// The file read (or the folder).
    pub path: PathBuf,
    /// The topic.
    pub topic: String,
    /// The storage.
    pub storage: Storage,
    /// The messages, sorted by time (stable: equal times keep the file's order).
    pub messages: Vec<Stamped>,
}

impl Recording {
    /// The `JointState` messages of `topic` in the recording at `path`: an MCAP or
    /// SQLite3 file or a ROS 1 bag (told by its first bytes, not its name) or a folder
    /// (its `.mcap`, `.db3` or `.bag` files, in name order).
    ///
    /// # Errors
    /// [`LogError::Read`], [`LogError::TooLarge`] (over [`MAX_RECORDING_BYTES`]),
    /// [`LogError::Format`] for a file of another kind, [`LogError::Damaged`] for one cut
    /// short or damaged (naming the byte where it ends), [`LogError::Topic`] for a topic
    /// that is not there or not of [`JOINT_STATE`] (listing the topics there are),
    /// [`LogError::Message`] for a message that cannot be decoded.
    pub fn read(path: &Path, topic: &str) -> Result<Recording, LogError> {
        let read = |source| LogError::Read {
            path: path.to_path_buf(),
            source,
        };
        let files: Vec<PathBuf> = if path.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(read)?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| {
                    p.extension()
                        .is_some_and(|e| e == "mcap" || e == "db3" || e == "bag")
                })
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(LogError::Format {
                    path: path.to_path_buf(),
                    problem: "a folder without .mcap, .db3 or .bag files".to_owned(),
                });
            }
            files
        } else {
            vec![path.to_path_buf()]
        };
        let mut storage = Storage::Mcap;
        let mut messages = Vec::new();
        let mut topics = std::collections::BTreeMap::new();
        for file in &files {
            let (kind, mut found) = storage::read_topic(file, topic, &mut topics)?;
            storage = kind;
            messages.append(&mut found);
        }
        if messages.is_empty() {
            let there: Vec<String> = topics.iter().map(|(t, ty)| format!("{t} ({ty})")).collect();
            let problem = match topics.get(topic) {
                // A JointState topic without messages is still an empty recording.
                Some(ty) if ty == JOINT_STATE => format!("topic {topic} has no messages"),
                Some(ty) => format!("topic {topic} is of {ty}, not {JOINT_STATE}"),
                None if there.is_empty() => {
                    format!("no topic {topic}: the recording has no topics")
                }
                None => format!("no topic {topic}; the recording has: {}", there.join(", ")),
            };
            return Err(LogError::Topic {
                path: path.to_path_buf(),
                problem,
            });
        }
        messages.sort_by_key(|m: &Stamped| m.time_ns);
        Ok(Recording {
            path: path.to_path_buf(),
            topic: topic.to_owned(),
            storage,
            messages,
        })
    }
}
