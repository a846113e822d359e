//! Map files: a header (magic number, format version, payload length, CRC-32) and a
//! bincode 2 payload, written to a temporary file and renamed.
//!
//! ```text
//! offset  size  field
//! 0       8     magic "STRAGEN\x1a"
//! 8       4     format version, little endian
//! 12      8     payload length in bytes, little endian
//! 20      4     CRC-32 of the payload, little endian
//! 24      …     payload: bincode 2 (standard config) of the map's serde form
//! ```
//!
//! Version 2 added the layout's robot record (its JSON text, or none) after the rest;
//! version 1 files are read as maps that record no robot.

use crate::error::{Corruption, Inconsistency};
use crate::graph::Graph;
use crate::map::RngState;
use crate::{Map, MapError, MapFileError, MapParams, Params, PruneReport, Schedule, TrainStats};
use serde::{Deserialize, Serialize};
use std::io::Write;
use std::path::Path;
use stragen_groups::fsio::write_atomic;
use stragen_groups::{Layout, LayoutSpec, Normalization};

/// The first bytes of every map file.
pub const MAGIC: [u8; 8] = *b"STRAGEN\x1a";
/// The format version this build writes (and the newest it reads).
pub const FORMAT_VERSION: u32 = 2;
/// Largest payload a map file may announce (4 GiB): a corrupted or hostile header
/// cannot make the reader allocate more.
pub const MAX_PAYLOAD: u64 = 1 << 32;
const HEADER: usize = 24;

/// The parameters as stored: as given, with t_max and σ_f as resolved for the training
/// data (the encoding of format version 1). Checked again when a file is read.
#[derive(Serialize, Deserialize)]
struct StoredParams {
    given: MapParams,
    t_max: u64,
    sigma_f: f64,
}

/// The payload: format version 1's fields and, since version 2, the robot. bincode
/// writes a nested struct field by field, so a version 1 file is exactly a `Body`.
#[derive(Serialize, Deserialize)]
struct Payload {
    body: Body,
    /// The layout's robot record as JSON (format version 2).
    robot: Option<String>,
}

/// Everything a map file held in format version 1.
#[derive(Serialize, Deserialize)]
struct Body {
    layout: LayoutSpec,
    normalization: Normalization,
    params: StoredParams,
    dim: u32,
    weights: Vec<f64>,
    firings: Vec<u64>,
    edges: Vec<(u32, u32)>,
    rng: RngState,
    stats: TrainStats,
    prune: Option<PruneReport>,
}

/// Checks a map file's header (its first [`HEADER`] bytes, or fewer for a short file):
/// the magic, the version, the announced payload length (returned).
fn check_header(bytes: &[u8], path: &Path) -> Result<u64, MapFileError> {
    let p = || path.to_path_buf();
    if bytes.len() < MAGIC.len() || bytes[..MAGIC.len()] != MAGIC {
        return Err(MapFileError::NotAMapFile { path: p() });
    }
    if bytes.len() < HEADER {
        return Err(MapFileError::Truncated {
            path: p(),
            expected: HEADER as u64,
            found: bytes.len() as u64,
        });
    }
    let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
    if version > FORMAT_VERSION {
        return Err(MapFileError::NewerVersion {
            path: p(),
            found: version,
            supported: FORMAT_VERSION,
        });
    }
    if version == 0 {
        return Err(MapFileError::Corrupted {
            path: p(),
            reason: Corruption::VersionZero,
        });
    }
    let length = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
    if length > MAX_PAYLOAD {
        return Err(MapFileError::TooLarge {
            path: p(),
            size: length,
            limit: MAX_PAYLOAD,
        });
    }
    Ok(length)
}

/// The header (magic, version, length, CRC-32) followed by the payload.
fn framed(body: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(HEADER + body.len());
    out.extend_from_slice(&MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(body.len() as u64).to_le_bytes());
    out.extend_from_slice(&crc32fast::hash(body).to_le_bytes());
    out.extend_from_slice(body);
    out
}

fn config() -> impl bincode::config::Config {
    bincode::config::standard().with_limit::<{ MAX_PAYLOAD as usize }>()
}

impl Map {
    /// The map as the bytes of a map file.
    pub fn to_bytes(&self) -> Vec<u8> {
        let body = Body {
            layout: self.layout.spec(),
            normalization: self.normalization.clone(),
            params: StoredParams {
                given: self.params.given().clone(),
                t_max: self.schedule.t_max(),
                sigma_f: self.schedule.sigma_f(),
            },
            dim: self.store.graph().dim as u32,
            weights: self.store.graph().weights.clone(),
            firings: self.store.graph().firings.clone(),
            edges: self.store.graph().edges().collect(),
            rng: self.rng,
            stats: self.stats.clone(),
            prune: self.prune.clone(),
        };
        let payload = Payload {
            body,
            robot: self
                .layout
                .robot()
                .map(|r| serde_json::to_string(r).expect("a robot record always serializes")),
        };
        framed(&bincode::serde::encode_to_vec(&payload, config()).expect("a map always encodes"))
    }

    /// Writes the map file atomically: a failure leaves any previous file intact.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), MapError> {
        let path = path.as_ref();
        let bytes = self.to_bytes();
        write_atomic(path, |w| w.write_all(&bytes))?;
        Ok(())
    }

    /// Reads a map file: the header first (magic, version, announced length — so that
    /// `/dev/zero` or a foreign file fails after 24 bytes), then at most the announced
    /// payload ([`MAX_PAYLOAD`] at most) and one byte more.
    pub fn load(path: impl AsRef<Path>) -> Result<Map, MapError> {
        use std::io::Read;
        let path = path.as_ref();
        let io = |source| MapFileError::Io {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::with_capacity(HEADER);
        let mut head = file.take(HEADER as u64);
        head.read_to_end(&mut bytes).map_err(io)?;
        let length = check_header(&bytes, path)?;
        let mut file = head.into_inner();
        // A regular file is checked before its payload is held: its size against the
        // announced length, then its checksum in one streaming pass (bounded memory), so
        // that a forged header announcing gigabytes costs a read, not the memory.
        if let Ok(meta) = file.metadata()
            && meta.is_file()
        {
            use std::io::{Seek, SeekFrom};
            let found = meta.len().saturating_sub(HEADER as u64);
            if found < length {
                return Err(MapFileError::Truncated {
                    path: path.to_path_buf(),
                    expected: length,
                    found,
                }
                .into());
            }
            let crc = u32::from_le_bytes(bytes[20..24].try_into().expect("4 bytes"));
            let mut hasher = crc32fast::Hasher::new();
            let mut chunk = vec![0u8; 1 << 20];
            let mut left = length;
            while left > 0 {
                let n = (left as usize).min(chunk.len());
                file.read_exact(&mut chunk[..n]).map_err(io)?;
                hasher.update(&chunk[..n]);
                left -= n as u64;
            }
            if hasher.finalize() != crc {
                return Err(MapFileError::Corrupted {
                    path: path.to_path_buf(),
                    reason: Corruption::Checksum,
                }
                .into());
            }
            file.seek(SeekFrom::Start(HEADER as u64)).map_err(io)?;
        }
        file.take(length + 1).read_to_end(&mut bytes).map_err(io)?;
        Ok(Map::from_bytes(&bytes, path)?)
    }

    /// Decodes the bytes of a map file; `path` is only used in errors.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Map, MapFileError> {
        let p = || path.to_path_buf();
        let corrupted = |reason: Corruption| MapFileError::Corrupted { path: p(), reason };
        let length = check_header(bytes, path)?;
        let word = |at: usize, n: usize| &bytes[at..at + n];
        let body = &bytes[HEADER..];
        if (body.len() as u64) < length {
            return Err(MapFileError::Truncated {
                path: p(),
                expected: length,
                found: body.len() as u64,
            });
        }
        if body.len() as u64 > length {
            return Err(corrupted(Corruption::LengthMismatch {
                found: body.len() as u64,
                announced: length,
            }));
        }
        let crc = u32::from_le_bytes(word(20, 4).try_into().expect("4 bytes"));
        if crc32fast::hash(body) != crc {
            return Err(corrupted(Corruption::Checksum));
        }
        let version = u32::from_le_bytes(word(8, 4).try_into().expect("4 bytes"));
        let undecodable =
            |e: bincode::error::DecodeError| corrupted(Corruption::Undecodable(e.to_string()));
        let (payload, used): (Payload, usize) = if version == 1 {
            let (body, used): (Body, usize) =
                bincode::serde::decode_from_slice(body, config()).map_err(undecodable)?;
            (Payload { body, robot: None }, used)
        } else {
            bincode::serde::decode_from_slice(body, config()).map_err(undecodable)?
        };
        if used != body.len() {
            return Err(corrupted(Corruption::TrailingBytes));
        }
        payload.into_map().map_err(|e| corrupted(e.into()))
    }
}

impl Payload {
    #[cfg(test)]
    fn of(map: &Map) -> Payload {
        let bytes = map.to_bytes();
        bincode::serde::decode_from_slice(&bytes[HEADER..], config())
            .expect("own bytes")
            .0
    }

    #[cfg(test)]
    fn signed(&self) -> Vec<u8> {
        framed(&bincode::serde::encode_to_vec(self, config()).expect("encodes"))
    }

    /// Rebuilds the map, checking every invariant a decoded file could break.
    fn into_map(self) -> Result<Map, Inconsistency> {
        let Payload { body, robot } = self;
        let robot = robot
            .map(|json| serde_json::from_str(&json))
            .transpose()
            .map_err(|e| Inconsistency::RobotRecord(e.to_string()))?;
        let layout = Layout::new(body.layout)?.with_robot(robot);
        let dim = layout.dim();
        if body.dim as usize != dim {
            return Err(Inconsistency::Dimension {
                dim: body.dim as usize,
                columns: dim,
            });
        }
        Normalization::from_bounds(
            body.normalization.min().to_vec(),
            body.normalization.max().to_vec(),
        )?;
        let params = body.params.given.check(&layout)?;
        let schedule = Schedule::new(body.params.t_max, body.params.sigma_f)?;
        let mut map = Map::assemble(
            layout,
            body.normalization,
            params,
            schedule,
            body.weights,
            &body.edges,
        )?;
        let nodes = map.node_count();
        if body.firings.len() != nodes {
            return Err(Inconsistency::FiringCounts {
                got: body.firings.len(),
                nodes,
            });
        }
        if let Some(report) = body.prune.as_ref().filter(|r| r.old_ids.len() != nodes) {
            return Err(Inconsistency::PruneReportNodes {
                got: report.old_ids.len(),
                nodes,
            });
        }
        map.store.set_firings(body.firings);
        map.rng = body.rng;
        map.stats = body.stats;
        map.prune = body.prune;
        Ok(map)
    }
}

impl Map {
    /// Builds a map from explicit nodes (row-major normalized weights, `layout.dim()`
    /// per node) and edges — for maps made elsewhere, tests and benchmarks. Firing
    /// counts start at 0; the schedule ([`Map::learn`]'s rate) is that of a training
    /// on one row per node (at least two).
    pub fn from_parts(
        layout: Layout,
        normalization: Normalization,
        params: Params,
        weights: Vec<f64>,
        edges: &[(u32, u32)],
    ) -> Result<Map, MapError> {
        let normalized = |(a, b): &(u32, u32)| (*a.min(b), *a.max(b));
        let edges: Vec<(u32, u32)> = edges.iter().map(normalized).collect();
        let nodes = weights.len() / layout.dim().max(1);
        let schedule = params.fit(nodes.max(2))?;
        Ok(Map::assemble(
            layout,
            normalization,
            params,
            schedule,
            weights,
            &edges,
        )?)
    }

    /// Checks and assembles; `Err` says what is inconsistent.
    pub(crate) fn assemble(
        layout: Layout,
        normalization: Normalization,
        params: Params,
        schedule: Schedule,
        weights: Vec<f64>,
        edges: &[(u32, u32)],
    ) -> Result<Map, Inconsistency> {
        let dim = layout.dim();
        if normalization.dim() != dim {
            return Err(Inconsistency::NormalizationColumns {
                got: normalization.dim(),
                dim,
            });
        }
        // The near-constant columns follow from the bounds and the layout (spec section 1).
        let normalization = normalization.with_layout(&layout);
        params.given().check(&layout)?;
        if !weights.len().is_multiple_of(dim) {
            return Err(Inconsistency::RaggedWeights {
                len: weights.len(),
                dim,
            });
        }
        if let Some(k) = weights.iter().position(|w| !w.is_finite()) {
            return Err(Inconsistency::WeightNotFinite {
                node: k / dim,
                column: k % dim,
            });
        }
        let nodes = weights.len() / dim;
        let mut graph = Graph::new(dim);
        graph.weights = weights;
        graph.firings = vec![0; nodes];
        graph.adjacency = vec![Vec::new(); nodes];
        for &(a, b) in edges {
            if a as usize >= nodes || b as usize >= nodes || a >= b {
                return Err(Inconsistency::EdgeOutOfRange { a, b, nodes });
            }
            if !graph.add_edge(a, b) {
                return Err(Inconsistency::DuplicateEdge { a, b });
            }
        }
        let mut map = Map::empty(layout, normalization, params, schedule);
        map.store.restructure(|g, _| *g = graph);
        Ok(map)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{MapParams, TrainingSet, train};

    fn map() -> Map {
        let layout = Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#,
        )
        .unwrap();
        let data = TrainingSet::new(layout, (0..50).map(f64::from).collect()).unwrap();
        let params = MapParams::default()
            .with_p(0.05)
            .check(data.layout())
            .unwrap();
        train(&data, &params).unwrap()
    }

    /// A version 1 file (before robot records) loads as the same map, recording none;
    /// a map recording its robot keeps it through a file.
    #[test]
    fn version_1_files_load_and_robot_records_round_trip() {
        let m = map();
        let v1 = Payload::of(&m).body;
        let mut bytes = framed(&bincode::serde::encode_to_vec(&v1, config()).unwrap());
        bytes[8..12].copy_from_slice(&1u32.to_le_bytes());
        let old = Map::from_bytes(&bytes, Path::new("v1.stragen")).unwrap();
        assert_eq!(old.to_bytes(), m.to_bytes());
        assert!(old.layout().robot().is_none());

        let mut record = stragen_groups::RobotRecord::new("urdf");
        record.file = Some("/robots/arm.urdf".into());
        record
            .settings
            .insert("tips".into(), serde_json::json!(["tip"]));
        let mut with = m.clone();
        with.layout = with.layout.clone().with_robot(Some(record.clone()));
        let back = Map::from_bytes(&with.to_bytes(), Path::new("r.stragen")).unwrap();
        assert_eq!(back.layout().robot(), Some(&record));
    }

    fn rejects(payload: &Payload, what: &str) {
        match Map::from_bytes(&payload.signed(), Path::new("forged.stragen")) {
            Err(MapFileError::Corrupted { reason, .. }) => {
                assert!(reason.to_string().contains(what), "{reason}")
            }
            Err(other) => panic!("{other}"),
            Ok(_) => panic!("a forged map with a valid checksum loaded ({what})"),
        }
    }

    /// A file whose checksum is right but whose content breaks the map's invariants.
    #[test]
    fn signed_but_inconsistent_payloads_are_rejected() {
        let map = map();
        assert!(Map::from_bytes(&Payload::of(&map).signed(), Path::new("ok")).is_ok());
        let n = map.node_count() as u32;
        let mut p = Payload::of(&map);
        p.body.edges.push((0, n));
        rejects(&p, "edge");
        let mut p = Payload::of(&map);
        let e = p.body.edges[0];
        p.body.edges.push(e);
        rejects(&p, "twice");
        let mut p = Payload::of(&map);
        p.body.firings.pop();
        rejects(&p, "firing counts");
        let mut p = Payload::of(&map);
        p.body.weights[0] = f64::NAN;
        rejects(&p, "not finite");
        let mut p = Payload::of(&map);
        p.body.dim += 1;
        rejects(&p, "dimension");
        let mut p = Payload::of(&map);
        p.body.layout.groups.clear();
        rejects(&p, "layout");
    }
}
