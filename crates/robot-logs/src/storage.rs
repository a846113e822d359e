//! The two rosbag2 storages, and the CDR decoding of their messages; which format a
//! file is (ROS 1 bags are read in `rosbag1`).

use crate::{JOINT_STATE, JointState, LogError, MAX_RECORDING_BYTES, Stamped, Storage};
use std::collections::BTreeMap;
use std::path::Path;

const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";
const SQLITE_MAGIC: &[u8] = b"SQLite format 3\0";

/// The `JointState` messages of `topic` in one file; every topic seen goes into
/// `topics` (name → type).
pub(crate) fn read_topic(
    path: &Path,
    topic: &str,
    topics: &mut BTreeMap<String, String>,
) -> Result<(Storage, Vec<Stamped>), LogError> {
    let read = |source| LogError::Read {
        path: path.to_path_buf(),
        source,
    };
    let bytes = std::fs::metadata(path).map_err(read)?.len();
    if bytes > MAX_RECORDING_BYTES {
        return Err(LogError::TooLarge {
            path: path.to_path_buf(),
            bytes,
            limit: MAX_RECORDING_BYTES,
        });
    }
    let mut head = [0u8; 16];
    let n = {
        use std::io::Read;
        let mut f = std::fs::File::open(path).map_err(read)?;
        let mut n = 0;
        while n < head.len() {
            match f.read(&mut head[n..]).map_err(read)? {
                0 => break,
                k => n += k,
            }
        }
        n
    };
    if head[..n].starts_with(MCAP_MAGIC) {
        let data = std::fs::read(path).map_err(read)?;
        Ok((Storage::Mcap, read_mcap(path, &data, topic, topics)?))
    } else if head[..n].starts_with(SQLITE_MAGIC) {
        Ok((Storage::Sqlite3, read_sqlite(path, bytes, topic, topics)?))
    } else if head[..n].starts_with(crate::rosbag1::MAGIC) {
        let data = std::fs::read(path).map_err(read)?;
        Ok((
            Storage::Ros1,
            crate::rosbag1::read_ros1(path, &data, topic, topics)?,
        ))
    } else {
        Err(LogError::Format {
            path: path.to_path_buf(),
            problem: format!(
                "its first bytes are {:?}: not MCAP's magic, SQLite's, or a ROS 1 bag's",
                String::from_utf8_lossy(&head[..n.min(8)])
            ),
        })
    }
}

/// Decodes one CDR-encoded `JointState` (4 bytes of encapsulation, then the message).
fn decode(data: &[u8]) -> Result<JointState, String> {
    use cdr_encoding::from_bytes;
    let (Some(header), Some(body)) = (data.get(..4), data.get(4..)) else {
        return Err(format!(
            "{} bytes: shorter than CDR's 4-byte header",
            data.len()
        ));
    };
    let decoded = match header[..2] {
        [0, 1] | [0, 3] => from_bytes::<JointState, byteorder::LittleEndian>(body),
        [0, 0] | [0, 2] => from_bytes::<JointState, byteorder::BigEndian>(body),
        _ => {
            return Err(format!(
                "encapsulation {:02x}{:02x}: not plain CDR",
                header[0], header[1]
            ));
        }
    };
    let (state, _) = decoded.map_err(|e| format!("not a {JOINT_STATE} in CDR: {e}"))?;
    Ok(state)
}

/// A message's time: the header's stamp, else (a zero stamp) the time it was logged.
fn time_of(state: &JointState, logged_ns: i64) -> i64 {
    let stamp =
        i64::from(state.header.stamp.sec) * 1_000_000_000 + i64::from(state.header.stamp.nanosec);
    if stamp == 0 { logged_ns } else { stamp }
}

pub(crate) fn message_error(
    path: &Path,
    topic: &str,
    index: usize,
    time_ns: i64,
    problem: String,
) -> LogError {
    LogError::Message {
        path: path.to_path_buf(),
        topic: topic.to_owned(),
        index,
        time_ns,
        problem,
    }
}

/// Topics, schemas and channels as an MCAP file declares them, and the topic's messages.
struct McapState<'t> {
    topic: &'t str,
    schemas: std::collections::HashMap<u16, String>,
    /// id → (topic, schema name, message encoding).
    channels: std::collections::HashMap<u16, (String, String, String)>,
    out: Vec<Stamped>,
}

/// Reads the records itself (chunks decompressed here, within the chunk's declared
/// size, their records read with lengths checked against the chunk), rather than through
/// `mcap::MessageStream`: its chunk reader reserves a record's declared length before
/// checking it, so one changed byte could ask for petabytes.
fn read_mcap(
    path: &Path,
    data: &[u8],
    topic: &str,
    topics: &mut BTreeMap<String, String>,
) -> Result<Vec<Stamped>, LogError> {
    use mcap::records::Record;
    let damaged = |messages: usize, problem: String| LogError::Damaged {
        path: path.to_path_buf(),
        bytes: data.len() as u64,
        messages,
        problem,
    };
    let mut state = McapState {
        topic,
        schemas: std::collections::HashMap::new(),
        channels: std::collections::HashMap::new(),
        out: Vec::new(),
    };
    let reader = mcap::read::LinearReader::new(data).map_err(|e| damaged(0, e.to_string()))?;
    for record in reader {
        let record = record.map_err(|e| {
            damaged(
                state.out.len(),
                format!(
                    "{e} (the MCAP reader's word; the file ends at byte {})",
                    data.len()
                ),
            )
        })?;
        match record {
            Record::Chunk {
                header,
                data: packed,
            } => {
                let codec = match header.compression.as_str() {
                    "" => Codec::None,
                    "zstd" => Codec::Zstd,
                    "lz4" => Codec::Lz4,
                    other => {
                        let p = format!("a chunk: compression `{other}` (MCAP's are zstd and lz4)");
                        return Err(damaged(state.out.len(), p));
                    }
                };
                let bytes = unpack(codec, &packed, header.uncompressed_size)
                    .map_err(|p| damaged(state.out.len(), format!("a chunk: {p}")))?;
                for inner in mcap::read::LinearReader::sans_magic(&bytes) {
                    let inner = inner
                        .map_err(|e| damaged(state.out.len(), format!("a chunk's records: {e}")))?;
                    state.take(path, data.len(), inner, topics)?;
                }
            }
            other => state.take(path, data.len(), other, topics)?,
        }
    }
    Ok(state.out)
}

impl McapState<'_> {
    /// One record: a schema or channel remembered, a message of the topic decoded.
    fn take(
        &mut self,
        path: &Path,
        bytes: usize,
        record: mcap::records::Record<'_>,
        topics: &mut BTreeMap<String, String>,
    ) -> Result<(), LogError> {
        use mcap::records::Record;
        match record {
            Record::Schema { header, .. } => {
                self.schemas.insert(header.id, header.name);
            }
            Record::Channel(c) => {
                let kind = self
                    .schemas
                    .get(&c.schema_id)
                    .cloned()
                    .unwrap_or_else(|| "no schema".to_owned());
                topics
                    .entry(c.topic.clone())
                    .or_insert_with(|| kind.clone());
                self.channels
                    .insert(c.id, (c.topic, kind, c.message_encoding));
            }
            Record::Message { header, data } => {
                let Some((topic, kind, encoding)) = self.channels.get(&header.channel_id) else {
                    return Err(LogError::Damaged {
                        path: path.to_path_buf(),
                        bytes: bytes as u64,
                        messages: self.out.len(),
                        problem: format!(
                            "a message of channel {} before any channel record of that id",
                            header.channel_id
                        ),
                    });
                };
                if topic != self.topic || kind != JOINT_STATE {
                    return Ok(());
                }
                let logged = i64::try_from(header.log_time).unwrap_or(i64::MAX);
                let index = self.out.len();
                if encoding != "cdr" {
                    let problem = format!("encoded as `{encoding}`, not `cdr`");
                    return Err(message_error(path, topic, index, logged, problem));
                }
                let state =
                    decode(&data).map_err(|p| message_error(path, topic, index, logged, p))?;
                self.out.push(Stamped {
                    time_ns: time_of(&state, logged),
                    state,
                });
            }
            _ => {}
        }
        Ok(())
    }
}

/// How a chunk is compressed (MCAP's and ROS 1's).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Codec {
    None,
    Zstd,
    /// The LZ4 frame format (MCAP's, and ROS 1's `roslz4`).
    Lz4,
    Bz2,
}

impl Codec {
    fn name(self) -> &'static str {
        match self {
            Codec::None => "uncompressed",
            Codec::Zstd => "zstd",
            Codec::Lz4 => "lz4",
            Codec::Bz2 => "bz2",
        }
    }
}

/// A chunk's records, decompressed: never more than the `size` its header declares (a
/// stream read up to it, so memory follows what the data really holds).
pub(crate) fn unpack(codec: Codec, packed: &[u8], size: u64) -> Result<Vec<u8>, String> {
    use std::io::Read;
    let limit = size.min(MAX_RECORDING_BYTES);
    let mut out = Vec::new();
    let read = match codec {
        Codec::None => packed.take(limit + 1).read_to_end(&mut out),
        Codec::Zstd => zstd::stream::read::Decoder::new(packed)
            .and_then(|d| d.take(limit + 1).read_to_end(&mut out)),
        Codec::Lz4 => {
            lz4::Decoder::new(packed).and_then(|d| d.take(limit + 1).read_to_end(&mut out))
        }
        Codec::Bz2 => bzip2::read::BzDecoder::new(packed)
            .take(limit + 1)
            .read_to_end(&mut out),
    };
    read.map_err(|e| format!("{} data: {e}", codec.name()))?;
    if out.len() as u64 != size {
        return Err(format!(
            "it holds {} bytes{}, its header says {size}",
            out.len(),
            if out.len() as u64 > limit {
                " or more"
            } else {
                ""
            }
        ));
    }
    Ok(out)
}

fn read_sqlite(
    path: &Path,
    bytes: u64,
    topic: &str,
    topics: &mut BTreeMap<String, String>,
) -> Result<Vec<Stamped>, LogError> {
    use rusqlite::{Connection, OpenFlags};
    let damaged = |messages: usize, problem: String| LogError::Damaged {
        path: path.to_path_buf(),
        bytes,
        messages,
        problem,
    };
    // SQLite's header gives the page size and count: a file shorter than that is cut.
    let header = {
        use std::io::Read;
        let mut h = [0u8; 100];
        std::fs::File::open(path)
            .and_then(|mut f| f.read_exact(&mut h))
            .map_err(|e| damaged(0, format!("its 100-byte SQLite header: {e}")))?;
        h
    };
    let page = match u16::from_be_bytes([header[16], header[17]]) {
        1 => 65_536,
        p => u64::from(p),
    };
    let pages = u64::from(u32::from_be_bytes([
        header[28], header[29], header[30], header[31],
    ]));
    if pages > 0 && page * pages > bytes {
        return Err(damaged(
            0,
            format!(
                "SQLite's header says {pages} pages of {page} bytes ({} bytes), the file ends at byte {bytes}",
                page * pages
            ),
        ));
    }
    let sql = |e: rusqlite::Error| damaged(0, format!("SQLite: {e}"));
    let db = Connection::open_with_flags(
        path,
        OpenFlags::SQLITE_OPEN_READ_ONLY | OpenFlags::SQLITE_OPEN_NO_MUTEX,
    )
    .map_err(sql)?;
    let mut ids = Vec::new();
    {
        let mut q = db
            .prepare("SELECT id, name, type, serialization_format FROM topics")
            .map_err(|e| LogError::Format {
                path: path.to_path_buf(),
                problem: format!("an SQLite database without rosbag2's `topics` table ({e})"),
            })?;
        let rows = q
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                    r.get::<_, String>(3)?,
                ))
            })
            .map_err(sql)?;
        for row in rows {
            let (id, name, kind, format) = row.map_err(sql)?;
            topics.entry(name.clone()).or_insert_with(|| kind.clone());
            if name == topic && kind == JOINT_STATE {
                if format != "cdr" {
                    return Err(LogError::Topic {
                        path: path.to_path_buf(),
                        problem: format!("topic {topic} is serialized as `{format}`, not `cdr`"),
                    });
                }
                ids.push(id);
            }
        }
    }
    let mut out = Vec::new();
    for id in ids {
        let mut q = db
            .prepare(
                "SELECT timestamp, data FROM messages WHERE topic_id = ?1 ORDER BY timestamp, id",
            )
            .map_err(sql)?;
        let mut rows = q.query([id]).map_err(sql)?;
        loop {
            let row = match rows.next() {
                Ok(Some(row)) => row,
                Ok(None) => break,
                Err(e) => return Err(damaged(out.len(), format!("SQLite: {e}"))),
            };
            let logged: i64 = row.get(0).map_err(sql)?;
            let data: Vec<u8> = row.get(1).map_err(sql)?;
            let state =
                decode(&data).map_err(|p| message_error(path, topic, out.len(), logged, p))?;
            out.push(Stamped {
                time_ns: time_of(&state, logged),
                state,
            });
        }
    }
    Ok(out)
}
