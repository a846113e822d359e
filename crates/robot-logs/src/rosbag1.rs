//! ROS 1 bags (format 2.0, what `rosbag record` writes): records read with every length
//! checked against the file or the chunk that holds them, chunks (`none`, `bz2`, `lz4`)
//! decompressed within the size their header declares, and `sensor_msgs/JointState` in
//! ROS 1's serialization (little-endian, unpadded, `uint32` lengths).
//!
//! Read by hand rather than through the `rosbag` crate (0.6.3): it slices the mapped file
//! at header offsets it does not check (a cut-off bag panics) and builds field names with
//! `from_utf8_unchecked`; the format is frozen (ROS 1 ended with Noetic) and small.
//!
//! A bag is read front to back, so a bag whose recording never closed (no index
//! section: `index_pos` 0) reads as well as a closed one; a closed bag must hold the
//! index its header promises, so one cut even at a record's end is called cut. Connections are taken wherever
//! they are (in a chunk before their messages, as `rosbag` and `rosbags` write them, or
//! only in the index section at the end); a message read before its connection waits for
//! it. Message types are reported in ROS 2's spelling (`sensor_msgs/msg/JointState`), as
//! `rosbags` converts them.

use crate::storage::{Codec, message_error, unpack};
use crate::{Header, JOINT_STATE, JointState, LogError, MAX_RECORDING_BYTES, Stamped, Time};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// A ROS 1 bag's first bytes.
pub(crate) const MAGIC: &[u8] = b"#ROSBAG V2.0\n";

/// `sensor_msgs/JointState`'s MD5 sum in ROS 1 (of its definition, Header included).
const JOINT_STATE_MD5: &str = "3066dcd76a6cfaef579bd0f34173e9fd";

const OP_MESSAGE: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_INDEX: u8 = 0x04;
const OP_CHUNK: u8 = 0x05;
const OP_CHUNK_INFO: u8 = 0x06;
const OP_CONNECTION: u8 = 0x07;

/// A header's fields: (name, value).
type Fields<'a> = Vec<(&'a [u8], &'a [u8])>;

/// One record: its header's fields and its data, with where it starts.
struct Record<'a> {
    /// Byte offset of the record in what holds it (the file, or a chunk's records).
    at: usize,
    fields: Fields<'a>,
    data: &'a [u8],
}

impl<'a> Record<'a> {
    fn field(&self, name: &str) -> Option<&'a [u8]> {
        self.fields
            .iter()
            .find(|(n, _)| *n == name.as_bytes())
            .map(|(_, v)| *v)
    }

    fn op(&self) -> Result<u8, String> {
        match self.field("op") {
            Some([op]) => Ok(*op),
            Some(v) => Err(format!(
                "the record at byte {} has an `op` of {} bytes, not 1",
                self.at,
                v.len()
            )),
            None => Err(format!("the record at byte {} has no `op` field", self.at)),
        }
    }

    fn u32(&self, name: &str) -> Result<u32, String> {
        match self.field(name) {
            Some(&[a, b, c, d]) => Ok(u32::from_le_bytes([a, b, c, d])),
            Some(v) => Err(format!(
                "the record at byte {} has a `{name}` of {} bytes, not 4",
                self.at,
                v.len()
            )),
            None => Err(format!(
                "the record at byte {} has no `{name}` field",
                self.at
            )),
        }
    }

    fn text(&self, name: &str) -> Result<&'a str, String> {
        let v = self
            .field(name)
            .ok_or_else(|| format!("the record at byte {} has no `{name}` field", self.at))?;
        std::str::from_utf8(v)
            .map_err(|_| format!("the record at byte {}: `{name}` is not UTF-8", self.at))
    }
}

/// Reads `n` bytes at `pos` of `buf`, or says where `buf` ends.
fn take<'a>(buf: &'a [u8], pos: usize, n: usize, what: &str) -> Result<&'a [u8], String> {
    pos.checked_add(n)
        .and_then(|end| buf.get(pos..end))
        .ok_or_else(|| {
            format!(
                "{what} at byte {pos} declares {n} bytes, and only {} follow",
                buf.len().saturating_sub(pos)
            )
        })
}

fn le_u32(bytes: &[u8]) -> u32 {
    u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])
}

/// `name=value` fields of a record header or a connection header.
fn fields(bytes: &[u8], at: usize) -> Result<Fields<'_>, String> {
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < bytes.len() {
        let len = le_u32(take(bytes, pos, 4, "a header field's length")?) as usize;
        let field = take(bytes, pos + 4, len, "a header field")?;
        let eq = field.iter().position(|&b| b == b'=').ok_or_else(|| {
            format!(
                "a header field at byte {} has no `=`",
                at.saturating_add(pos)
            )
        })?;
        out.push((&field[..eq], &field[eq + 1..]));
        pos += 4 + len;
    }
    Ok(out)
}

/// The records of `buf` from `pos`, in order.
fn records<'a>(buf: &'a [u8], mut pos: usize) -> impl Iterator<Item = Result<Record<'a>, String>> {
    std::iter::from_fn(move || {
        if pos >= buf.len() {
            return None;
        }
        let at = pos;
        let record = (|| {
            let header_len = le_u32(take(buf, at, 4, "a record's header length")?) as usize;
            let header = take(buf, at + 4, header_len, "a record's header")?;
            let data_at = at + 4 + header_len;
            let data_len = le_u32(take(buf, data_at, 4, "a record's data length")?) as usize;
            let data = take(buf, data_at + 4, data_len, "a record's data")?;
            let fields = fields(header, at + 4)?;
            Ok((Record { at, fields, data }, data_at + 4 + data_len))
        })();
        match record {
            Ok((record, next)) => {
                pos = next;
                Some(Ok(record))
            }
            Err(e) => {
                pos = buf.len();
                Some(Err(e))
            }
        }
    })
}

/// A connection as its record declares it.
struct Connection {
    topic: String,
    /// ROS 2's spelling.
    kind: String,
    md5: String,
}

/// A message of a connection not yet declared, kept until it is.
struct Waiting {
    order: usize,
    conn: u32,
    logged: i64,
    data: Vec<u8>,
}

struct Bag<'p, 't> {
    path: &'p Path,
    bytes: u64,
    topic: &'t str,
    connections: HashMap<u32, Connection>,
    /// Messages of the topic: (file order, message).
    out: Vec<(usize, Stamped)>,
    waiting: Vec<Waiting>,
    waiting_bytes: u64,
    order: usize,
}

/// The `JointState` messages of `topic` in the ROS 1 bag `data` (the whole file).
pub(crate) fn read_ros1(
    path: &Path,
    data: &[u8],
    topic: &str,
    topics: &mut BTreeMap<String, String>,
) -> Result<Vec<Stamped>, LogError> {
    let mut bag = Bag {
        path,
        bytes: data.len() as u64,
        topic,
        connections: HashMap::new(),
        out: Vec::new(),
        waiting: Vec::new(),
        waiting_bytes: 0,
        order: 0,
    };
    let mut first = true;
    let mut index: Option<Index> = None;
    for record in records(data, MAGIC.len()) {
        let record = record.map_err(|p| bag.damaged(p))?;
        let op = record.op().map_err(|p| bag.damaged(p))?;
        if first && op != OP_BAG_HEADER {
            return Err(bag.damaged(format!(
                "the first record (byte {}) is not the bag header (op {op:#04x})",
                record.at
            )));
        }
        first = false;
        match op {
            OP_BAG_HEADER => {
                // A closed bag's header says where its index begins (0 while recording):
                // a file ending before it was cut, even at a record's end.
                let index_pos = match record.field("index_pos") {
                    Some(&[a, b, c, d, e, f, g, h]) => u64::from_le_bytes([a, b, c, d, e, f, g, h]),
                    _ => {
                        return Err(bag.damaged(format!(
                            "the bag header (byte {}) has no 8-byte `index_pos`",
                            record.at
                        )));
                    }
                };
                if index_pos > bag.bytes {
                    return Err(bag.damaged(format!(
                        "the bag header says its index begins at byte {index_pos}; the file ends at byte {}",
                        bag.bytes
                    )));
                }
                let count = |name| record.u32(name).map_err(|p| bag.damaged(p));
                index = (index_pos > 0).then_some(Index {
                    at: index_pos,
                    connections: count("conn_count")?,
                    chunks: count("chunk_count")?,
                    seen: (0, 0),
                });
            }
            OP_CHUNK_INFO => {
                if let Some(index) = &mut index {
                    index.seen.1 += 1;
                }
            }
            OP_INDEX => {}
            OP_CHUNK => {
                let codec = match record.text("compression").map_err(|p| bag.damaged(p))? {
                    "none" => Codec::None,
                    "bz2" => Codec::Bz2,
                    "lz4" => Codec::Lz4,
                    other => {
                        return Err(bag.damaged(format!(
                            "the chunk at byte {}: compression `{other}` (ROS 1's are none, bz2 and lz4)",
                            record.at
                        )));
                    }
                };
                let size = record.u32("size").map_err(|p| bag.damaged(p))?;
                let inner = unpack(codec, record.data, u64::from(size))
                    .map_err(|p| bag.damaged(format!("the chunk at byte {}: {p}", record.at)))?;
                for r in records(&inner, 0) {
                    let parsed = r.and_then(|r| parse(&r)).map_err(|p| {
                        bag.damaged(format!("in the chunk at byte {}: {p}", record.at))
                    })?;
                    bag.take(parsed, topics)?;
                }
            }
            OP_CONNECTION | OP_MESSAGE => {
                if let Some(index) = &mut index
                    && op == OP_CONNECTION
                    && record.at as u64 >= index.at
                {
                    index.seen.0 += 1;
                }
                let parsed = parse(&record).map_err(|p| bag.damaged(p))?;
                bag.take(parsed, topics)?;
            }
            other => {
                return Err(bag.damaged(format!(
                    "the record at byte {} has op {other:#04x}, which ROS bag 2.0 does not have",
                    record.at
                )));
            }
        }
    }
    if first {
        return Err(bag.damaged(format!(
            "no bag header after the magic: the file ends at byte {}",
            data.len()
        )));
    }
    if let Some(index) = index
        && (index.seen.0 < index.connections || index.seen.1 < index.chunks)
    {
        return Err(bag.damaged(format!(
            "the bag header promises {} connection and {} chunk-info records in the index at byte {}; the file ends at byte {} after {} and {}",
            index.connections, index.chunks, index.at, bag.bytes, index.seen.0, index.seen.1
        )));
    }
    bag.finish()
}

/// What a closed bag's header promises of its index section, and what was read of it.
struct Index {
    at: u64,
    connections: u32,
    chunks: u32,
    /// (connection records, chunk-info records) read at or after `at`.
    seen: (u32, u32),
}

/// A connection or message record (the only ones a chunk holds), read.
enum Parsed<'a> {
    Connection(u32, Connection),
    Message {
        conn: u32,
        time: i64,
        data: &'a [u8],
    },
}

/// Reads a connection or message record's fields; what is missing or malformed is the
/// problem, naming the record's byte.
fn parse<'a>(record: &Record<'a>) -> Result<Parsed<'a>, String> {
    match record.op()? {
        OP_CONNECTION => {
            let id = record.u32("conn")?;
            let header = fields(record.data, record.at)?;
            let get = |name: &str| {
                header
                    .iter()
                    .find(|(n, _)| *n == name.as_bytes())
                    .map(|(_, v)| String::from_utf8_lossy(v).into_owned())
            };
            let topic = match get("topic") {
                Some(t) => t,
                None => record.text("topic")?.to_owned(),
            };
            let kind = get("type")
                .ok_or_else(|| format!("the connection at byte {} has no `type`", record.at))?;
            let kind = match kind.split_once('/') {
                Some((pkg, name)) if !name.contains('/') => format!("{pkg}/msg/{name}"),
                _ => kind,
            };
            let md5 = get("md5sum").unwrap_or_default();
            Ok(Parsed::Connection(id, Connection { topic, kind, md5 }))
        }
        OP_MESSAGE => {
            let conn = record.u32("conn")?;
            let time = match record.field("time") {
                Some(&[a, b, c, d, e, f, g, h]) => {
                    i64::from(u32::from_le_bytes([a, b, c, d])) * 1_000_000_000
                        + i64::from(u32::from_le_bytes([e, f, g, h]))
                }
                _ => {
                    return Err(format!(
                        "the message at byte {} has no 8-byte `time`",
                        record.at
                    ));
                }
            };
            Ok(Parsed::Message {
                conn,
                time,
                data: record.data,
            })
        }
        other => Err(format!(
            "the record at byte {} has op {other:#04x}, which a chunk does not hold",
            record.at
        )),
    }
}

impl Bag<'_, '_> {
    fn damaged(&self, problem: String) -> LogError {
        LogError::Damaged {
            path: self.path.to_path_buf(),
            bytes: self.bytes,
            messages: self.out.len(),
            problem,
        }
    }

    /// A connection (remembered, its topic listed) or a message (decoded if it is the
    /// topic's; kept until its connection comes if that has not come yet).
    fn take(
        &mut self,
        record: Parsed<'_>,
        topics: &mut BTreeMap<String, String>,
    ) -> Result<(), LogError> {
        match record {
            Parsed::Connection(id, connection) => {
                topics
                    .entry(connection.topic.clone())
                    .or_insert_with(|| connection.kind.clone());
                self.connections.insert(id, connection);
                Ok(())
            }
            Parsed::Message { conn, time, data } => {
                let order = self.order;
                self.order += 1;
                if self.connections.contains_key(&conn) {
                    return self.message(order, conn, time, data);
                }
                self.waiting_bytes += data.len() as u64;
                if self.waiting_bytes > MAX_RECORDING_BYTES {
                    return Err(self.damaged(format!(
                        "more than {MAX_RECORDING_BYTES} bytes of messages before their connection records"
                    )));
                }
                self.waiting.push(Waiting {
                    order,
                    conn,
                    logged: time,
                    data: data.to_vec(),
                });
                Ok(())
            }
        }
    }

    /// A message of a declared connection: decoded if it is the topic's.
    fn message(
        &mut self,
        order: usize,
        conn: u32,
        logged: i64,
        data: &[u8],
    ) -> Result<(), LogError> {
        let c = &self.connections[&conn];
        if c.topic != self.topic || c.kind != JOINT_STATE {
            return Ok(());
        }
        let index = self.out.len();
        let error = |problem| message_error(self.path, self.topic, index, logged, problem);
        if !c.md5.is_empty() && c.md5 != "*" && c.md5 != JOINT_STATE_MD5 {
            return Err(error(format!(
                "its connection's MD5 sum {} is not sensor_msgs/JointState's ({JOINT_STATE_MD5}): another definition of the type",
                c.md5
            )));
        }
        let (state, stamp) = decode(data).map_err(error)?;
        let time_ns = if stamp == 0 { logged } else { stamp };
        self.out.push((order, Stamped { time_ns, state }));
        Ok(())
    }

    fn finish(mut self) -> Result<Vec<Stamped>, LogError> {
        for w in std::mem::take(&mut self.waiting) {
            if !self.connections.contains_key(&w.conn) {
                return Err(self.damaged(format!(
                    "messages of connection {} and no connection record of that id",
                    w.conn
                )));
            }
            self.message(w.order, w.conn, w.logged, &w.data)?;
        }
        self.out.sort_by_key(|(order, _)| *order);
        Ok(self.out.into_iter().map(|(_, m)| m).collect())
    }
}

/// A cursor over one serialized message.
struct Cursor<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Cursor<'a> {
    fn bytes(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let out = self
            .pos
            .checked_add(n)
            .and_then(|end| self.data.get(self.pos..end))
            .ok_or_else(|| {
                format!(
                    "{} bytes: {what} at byte {} needs {n}",
                    self.data.len(),
                    self.pos
                )
            })?;
        self.pos += n;
        Ok(out)
    }

    fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(le_u32(self.bytes(4, what)?))
    }

    fn string(&mut self, what: &str) -> Result<String, String> {
        let n = self.u32(what)? as usize;
        let bytes = self.bytes(n, what)?;
        String::from_utf8(bytes.to_vec()).map_err(|_| format!("{what} is not UTF-8"))
    }

    fn floats(&mut self, what: &str) -> Result<Vec<f64>, String> {
        let n = self.u32(what)? as usize;
        let bytes = self.bytes(n.saturating_mul(8), what)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes([b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]]))
            .collect())
    }
}

/// One ROS 1 `sensor_msgs/JointState`, and its stamp in ns.
fn decode(data: &[u8]) -> Result<(JointState, i64), String> {
    let mut c = Cursor { data, pos: 0 };
    let _seq = c.u32("header.seq")?;
    let sec = c.u32("header.stamp.secs")?;
    let nanosec = c.u32("header.stamp.nsecs")?;
    let frame_id = c.string("header.frame_id")?;
    let count = c.u32("name")? as usize;
    // Every name takes at least its 4-byte length: a count beyond that is a damaged one.
    if count > (data.len() - c.pos) / 4 {
        return Err(format!("{} bytes: {count} names cannot fit", data.len()));
    }
    let name = (0..count)
        .map(|k| c.string(&format!("name[{k}]")))
        .collect::<Result<Vec<_>, _>>()?;
    let position = c.floats("position")?;
    let velocity = c.floats("velocity")?;
    let effort = c.floats("effort")?;
    if c.pos != data.len() {
        return Err(format!(
            "{} bytes left over after a sensor_msgs/JointState of {}",
            data.len() - c.pos,
            c.pos
        ));
    }
    let sec_i32 = i32::try_from(sec).map_err(|_| {
        format!("its stamp, {sec} s, is past builtin_interfaces/Time's int32 seconds (2038)")
    })?;
    let stamp = i64::from(sec) * 1_000_000_000 + i64::from(nanosec);
    let state = JointState {
        header: Header {
            stamp: Time {
                sec: sec_i32,
                nanosec,
            },
            frame_id,
        },
        name,
        position,
        velocity,
        effort,
    };
    Ok((state, stamp))
}
