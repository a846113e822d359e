//! The crate's error type: every variant names the file, and where in it.

use std::path::PathBuf;

/// What can go wrong reading a recording.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum LogError {
    /// The file (or folder) cannot be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is larger than a recording may be.
    #[error("{}: {bytes} bytes, more than the {limit} bytes a recording may have", path.display())]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Its size.
        bytes: u64,
        /// The limit.
        limit: u64,
    },
    /// Not a recording this crate reads (the first bytes say which formats are).
    #[error("{}: not a recording (rosbag2 in MCAP or SQLite3 storage, or a ROS 1 bag): {problem}", path.display())]
    Format {
        /// The file.
        path: PathBuf,
        /// What was found.
        problem: String,
    },
    /// The recording is cut short or damaged at a byte offset.
    #[error("{}: damaged or cut short (the file has {bytes} bytes; {messages} messages of the topic read before): {problem}; nothing written", path.display())]
    Damaged {
        /// The file.
        path: PathBuf,
        /// The file's size, bytes: where a cut-off file ends.
        bytes: u64,
        /// The topic's messages read before the damage.
        messages: usize,
        /// What the reader found (with the offset where it knows one).
        problem: String,
    },
    /// The topic is not in the recording, or not of `sensor_msgs/msg/JointState`.
    #[error("{}: {problem}", path.display())]
    Topic {
        /// The file.
        path: PathBuf,
        /// What is wrong, and the topics there are.
        problem: String,
    },
    /// One message cannot be decoded, or contradicts itself.
    #[error("{}: message {index} of {topic} (t = {time_ns} ns): {problem}", path.display())]
    Message {
        /// The file.
        path: PathBuf,
        /// The topic.
        topic: String,
        /// The message's index on the topic, from 0.
        index: usize,
        /// Its time, ns.
        time_ns: i64,
        /// What is wrong.
        problem: String,
    },
    /// The recording's joints do not make the columns asked for.
    #[error("{}: {problem}", path.display())]
    Joints {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the joints.
        problem: String,
    },
    /// An option is out of range.
    #[error("{what} = {value} is invalid: {reason}")]
    InvalidParameter {
        /// The option.
        what: &'static str,
        /// The value.
        value: String,
        /// Why.
        reason: &'static str,
    },
    /// The robot's model refused (a URDF data set's columns).
    #[error(transparent)]
    Robot(#[from] urdf_data::DataError),
    /// The layout of the columns.
    #[error("the recording's columns: {0}")]
    Layout(#[from] stragen_groups::LayoutError),
    /// An output could not be written (the old file, if any, is untouched).
    #[error(transparent)]
    Write(#[from] stragen_groups::fsio::WriteError),
}
