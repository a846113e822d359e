//! Roadmap planning (spec section 13): the map's nodes joined to their k nearest
//! neighbours on η wherever the straight segment between them is known to the map, then
//! the criterion-optimal path on that graph.

use crate::{Criterion, Details, Path, PlanError};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::{Read as _, Write as _};
use std::path::Path as FsPath;
use stragen_map::{Map, NodeId};

/// The default number of nearest neighbours a node is offered to. Measured on a babbled
/// Panda map of 10⁴ nodes (`cargo xtask roadmap`, `docs/BENCHMARKS.md`): the known
/// edges form 15, 12, 8 and 8 components at k = 8, 12, 24 and 32, while path lengths and
/// query times do not change beyond noise from k = 12 on; 24 is where the components stop
/// falling.
pub const DEFAULT_K: usize = 24;

/// The largest k accepted.
pub const MAX_K: usize = 256;

/// The k nearest of every node on η (itself left out, ties to the lower id) as edges
/// (i, j), i < j, sorted and once each: from the map's best-matching index
/// ([`Map::k_nearest`]), the same edges as a scan of every pair (tested below).
fn candidate_edges(map: &Map, k: usize) -> Vec<(u32, u32)> {
    let eta = map.eta_columns();
    let mut candidates: Vec<(u32, u32)> = (0..map.node_count() as u32)
        .into_par_iter()
        .map(|i| {
            let x = &map.weight(NodeId(i))[eta.clone()];
            map.k_nearest(x, k + 1)
                .into_iter()
                .filter(|&(j, _)| j.0 != i)
                .take(k)
                .map(|(j, _)| (i.min(j.0), i.max(j.0)))
                .collect::<Vec<_>>()
        })
        .flatten()
        .collect();
    candidates.sort_unstable();
    candidates.dedup();
    candidates
}

/// A compressed undirected adjacency with its components (derived: not stored in a
/// roadmap file).
#[derive(Clone, Debug, PartialEq, Serialize)]
struct Adjacency {
    offsets: Vec<u32>,
    targets: Vec<u32>,
    components: Vec<u32>,
}

/// The first bytes of a roadmap file.
pub const ROADMAP_MAGIC: [u8; 8] = *b"STRGNRM\x1a";

/// The roadmap file format's version.
const ROADMAP_VERSION: u32 = 2;

/// The smallest tolerance a roadmap takes (multiples of the map's threshold).
pub const MIN_TOLERANCE: f64 = 0.01;
/// The largest tolerance a roadmap takes.
pub const MAX_TOLERANCE: f64 = 100.0;

/// [`PlanError::InvalidTolerance`] unless `tolerance` is within
/// [`MIN_TOLERANCE`] ..= [`MAX_TOLERANCE`].
pub(crate) fn check_tolerance(tolerance: f64) -> Result<(), PlanError> {
    if (MIN_TOLERANCE..=MAX_TOLERANCE).contains(&tolerance) {
        Ok(())
    } else {
        Err(PlanError::InvalidTolerance { tolerance })
    }
}

/// What a roadmap file holds after its header (magic, version, body length, CRC-32).
#[derive(Serialize, Deserialize)]
struct StoredRoadmap {
    /// [`map_content_hash`] of the map it was built on.
    map_hash: u64,
    k: u64,
    tolerance: f64,
    candidates: u64,
    nodes: u64,
    known: (Vec<u32>, Vec<u32>),
    joined: (Vec<u32>, Vec<u32>),
}

/// A content hash of a map (its map-file bytes: length and CRC-32), to tell a roadmap
/// built on it from one built on another map.
pub fn map_content_hash(map: &Map) -> u64 {
    let bytes = map.to_bytes();
    ((bytes.len() as u64) << 32) | u64::from(crc32fast::hash(&bytes))
}

/// A roadmap over a map's nodes: undirected edges between near nodes whose straight
/// segment is known, as a compressed adjacency, with its connected components; and the
/// same joined with the map's own edges, the fallback where the known edges alone do not
/// join a start to its target.
///
/// Build it once per map ([`Roadmap::build`], or lazily through
/// [`Planner`](crate::Planner)); plans on it only read it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Roadmap {
    k: usize,
    /// Multiples of the map's threshold that count as known.
    tolerance: f64,
    known: Adjacency,
    joined: Adjacency,
    /// Per entry of `joined`'s targets: the length of that segment outside the known set
    /// (normalized, on ζ; 0 for a known edge), decided exactly. Not stored in the file:
    /// computed again when it is read.
    unknown: Vec<f64>,
    candidates: usize,
}

impl Roadmap {
    /// Joins every node of `map` to each of its `k` nearest nodes on η (ties to the
    /// lower id) where the segment between them is known ([`stragen_map::Known`]).
    ///
    /// # Arguments
    /// * `map` — a map with at least two nodes.
    /// * `k` — neighbours offered per node, 1 ..= [`MAX_K`].
    ///
    /// # Returns
    /// The roadmap, or [`PlanError::InvalidK`] for a k out of range,
    /// [`PlanError::EmptyMap`] / [`PlanError::TooFewNodes`] for a map that cannot plan.
    ///
    /// # Complexity
    /// N k-nearest searches of the map's index for the neighbours (O(N·k·log N) where the
    /// index prunes well, O(N²·D_η) by the scan where it does not), plus one segment test
    /// per candidate edge (at most N·k, each a few best-matching searches); O(N·k) memory.
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::Layout;
    /// # use stragen_map::{MapParams, TrainingSet, train};
    /// use stragen_plan::Roadmap;
    /// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
    /// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
    /// let data = TrainingSet::new(layout.clone(), (0..200).map(f64::from).collect()).unwrap();
    /// let map = train(&data, &MapParams::default().with_p(0.02).check(&layout).unwrap()).unwrap();
    /// let roadmap = Roadmap::build(&map, 4).unwrap();
    /// assert_eq!(roadmap.component_count(), 1);
    /// assert!(roadmap.edge_count() >= map.node_count() - 1);
    /// ```
    pub fn build(map: &Map, k: usize) -> Result<Roadmap, PlanError> {
        Roadmap::build_with_tolerance(map, k, 1.0)
    }

    /// [`Roadmap::build`] with the known set widened (or narrowed) to `tolerance` times the
    /// map's threshold ([`stragen_map::Known::with_tolerance`]): for its known edges and
    /// for the map edges' lengths outside it. 1 is training's own test.
    ///
    /// # Errors
    /// As [`Roadmap::build`], and [`PlanError::InvalidTolerance`] outside
    /// [`MIN_TOLERANCE`] ..= [`MAX_TOLERANCE`].
    pub fn build_with_tolerance(map: &Map, k: usize, tolerance: f64) -> Result<Roadmap, PlanError> {
        crate::usable(map)?;
        check_k(k)?;
        check_tolerance(tolerance)?;
        let n = map.node_count();
        let k = k.min(n - 1);
        let candidates = candidate_edges(map, k);
        let kept: Vec<(u32, u32)> = candidates
            .par_iter()
            .map_init(
                || map.known().with_tolerance(tolerance),
                |known, &(a, b)| {
                    known
                        .segment_normalized(map.weight(NodeId(a)), map.weight(NodeId(b)))
                        .then_some((a, b))
                },
            )
            .flatten()
            .collect();
        let mut joined: Vec<(u32, u32)> = kept.clone();
        joined.extend(map.edges().map(|(a, b)| (a.0.min(b.0), a.0.max(b.0))));
        joined.sort_unstable();
        joined.dedup();
        let known = Adjacency::from_edges(n, &kept);
        let joined = Adjacency::from_edges(n, &joined);
        Ok(Roadmap {
            k,
            tolerance,
            unknown: unknown_lengths(map, &known, &joined, tolerance),
            known,
            joined,
            candidates: candidates.len(),
        })
    }

    /// The length of the edge `a`–`b` of the joined roadmap outside the known set
    /// (normalized, on ζ); `None` if it is not an edge.
    pub fn unknown_length(&self, a: NodeId, b: NodeId) -> Option<f64> {
        let at = self.joined.neighbors(a).binary_search(&b.0).ok()?;
        Some(self.unknown[self.joined.offsets[a.index()] as usize + at])
    }

    /// Every edge of the roadmap joined with the map's, once (`a < b`).
    pub(crate) fn joined_edges(&self) -> Vec<(u32, u32)> {
        self.joined.edges()
    }

    /// This roadmap without the edges `keep` refuses (known and joined alike).
    pub(crate) fn retain(&self, keep: impl Fn(u32, u32) -> bool) -> Roadmap {
        let n = self.known.components.len();
        let known: Vec<(u32, u32)> = self
            .known
            .edges()
            .into_iter()
            .filter(|&(a, b)| keep(a, b))
            .collect();
        let joined: Vec<(u32, u32)> = self
            .joined
            .edges()
            .into_iter()
            .filter(|&(a, b)| keep(a, b))
            .collect();
        let known = Adjacency::from_edges(n, &known);
        let joined = Adjacency::from_edges(n, &joined);
        let unknown = (0..n)
            .flat_map(|a| {
                joined
                    .neighbors(NodeId(a as u32))
                    .iter()
                    .map(move |&b| (a, b))
            })
            .map(|(a, b)| {
                self.unknown_length(NodeId(a as u32), NodeId(b))
                    .expect("a kept edge was an edge")
            })
            .collect();
        Roadmap {
            k: self.k,
            tolerance: self.tolerance,
            known,
            joined,
            unknown,
            candidates: self.candidates,
        }
    }

    /// The neighbours of a node on the roadmap, increasing.
    pub fn neighbors(&self, n: NodeId) -> &[u32] {
        self.known.neighbors(n)
    }

    /// The k it was built with (at most N − 1).
    pub fn k(&self) -> usize {
        self.k
    }

    /// The tolerance it was built with: multiples of the map's threshold that count as
    /// known (1: training's own test).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Edges kept (known segments).
    pub fn edge_count(&self) -> usize {
        self.known.targets.len() / 2
    }

    /// Candidate edges tested (distinct k-nearest pairs).
    pub fn candidate_count(&self) -> usize {
        self.candidates
    }

    /// Connected components of the known edges.
    pub fn component_count(&self) -> usize {
        self.known.component_count()
    }

    /// Every node's component label on the known edges.
    pub fn components(&self) -> &[u32] {
        &self.known.components
    }

    /// Connected components of the known edges joined with the map's edges.
    pub fn joined_component_count(&self) -> usize {
        self.joined.component_count()
    }

    /// Writes the roadmap to `path` (atomically), with the content hash of `map`, the map
    /// it was built on, so that [`Roadmap::read`] refuses it for any other map. This is
    /// how the CLI keeps a roadmap between runs (`stragen roadmap`, `stragen plan
    /// --roadmap`), as OMPL's `PlannerDataStorage` keeps a PRM's.
    ///
    /// # Errors
    /// [`PlanError::RoadmapMismatch`] for a roadmap of another map's size,
    /// [`PlanError::Write`].
    pub fn write(&self, path: impl AsRef<FsPath>, map: &Map) -> Result<(), PlanError> {
        self.check_map(map)?;
        let stored = StoredRoadmap {
            map_hash: map_content_hash(map),
            k: self.k as u64,
            tolerance: self.tolerance,
            candidates: self.candidates as u64,
            nodes: map.node_count() as u64,
            known: (self.known.offsets.clone(), self.known.targets.clone()),
            joined: (self.joined.offsets.clone(), self.joined.targets.clone()),
        };
        let body = bincode::serde::encode_to_vec(&stored, bincode::config::standard())
            .expect("a roadmap encodes");
        let mut bytes = Vec::with_capacity(24 + body.len());
        bytes.extend_from_slice(&ROADMAP_MAGIC);
        bytes.extend_from_slice(&ROADMAP_VERSION.to_le_bytes());
        bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
        bytes.extend_from_slice(&body);
        stragen_groups::fsio::write_atomic(path.as_ref(), |w| w.write_all(&bytes))?;
        Ok(())
    }

    /// Reads a roadmap that [`Roadmap::write`] wrote for `map`: every field checked
    /// (header, checksum, the adjacency's shape and symmetry, node ids), the components
    /// labelled anew, and the map's content hash compared, so a stale roadmap (the map
    /// pruned or retrained since) is refused. Reads at most the size an adjacency of
    /// `map`'s nodes and [`MAX_K`] neighbours can take.
    ///
    /// # Errors
    /// [`PlanError::RoadmapFile`] naming the file and what is wrong,
    /// [`PlanError::RoadmapMismatch`] for a roadmap of another map.
    pub fn read(path: impl AsRef<FsPath>, map: &Map) -> Result<Roadmap, PlanError> {
        let path = path.as_ref();
        let bad = |problem: String| PlanError::RoadmapFile {
            path: path.to_path_buf(),
            problem,
        };
        let n = map.node_count() as u64;
        // Two adjacencies of at most n·MAX_K·2 targets each (the joined one adds the
        // map's edges, at most n·(n−1)/2 but in a map far fewer: bounded by its own).
        let edges = map.edge_count() as u64;
        let limit = 64 + 2 * 10 * (n + 1) + 2 * 10 * (2 * n * MAX_K as u64 + 2 * edges);
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
            .map_err(|e| bad(format!("cannot read it: {e}")))?;
        if bytes.len() as u64 > limit {
            return Err(bad(format!(
                "larger than a roadmap of this map's {n} nodes can be ({limit} bytes)"
            )));
        }
        if bytes.len() < 24 || bytes[..8] != ROADMAP_MAGIC {
            return Err(bad(
                "not a roadmap file (`stragen roadmap` writes them)".into()
            ));
        }
        let version = u32::from_le_bytes(bytes[8..12].try_into().expect("4 bytes"));
        if version != ROADMAP_VERSION {
            return Err(bad(format!(
                "format version {version}; this build reads version {ROADMAP_VERSION}"
            )));
        }
        let length = u64::from_le_bytes(bytes[12..20].try_into().expect("8 bytes"));
        let body = &bytes[24..];
        if body.len() as u64 != length {
            return Err(bad(format!(
                "the header announces {length} bytes, the file holds {}",
                body.len()
            )));
        }
        let crc = u32::from_le_bytes(bytes[20..24].try_into().expect("4 bytes"));
        if crc32fast::hash(body) != crc {
            return Err(bad("checksum mismatch: the file is damaged".into()));
        }
        let (stored, used): (StoredRoadmap, usize) =
            bincode::serde::decode_from_slice(body, bincode::config::standard())
                .map_err(|e| bad(format!("undecodable: {e}")))?;
        if used != body.len() {
            return Err(bad("trailing bytes after the roadmap".into()));
        }
        let used_map = map_content_hash(map);
        if stored.nodes != n || stored.map_hash != used_map {
            return Err(PlanError::RoadmapMismatch {
                roadmap_nodes: usize::try_from(stored.nodes).unwrap_or(usize::MAX),
                map_nodes: map.node_count(),
                roadmap_map: stored.map_hash,
                used_map,
            });
        }
        let adjacency = |(offsets, targets): (Vec<u32>, Vec<u32>), which: &str| {
            Adjacency::checked(map.node_count(), offsets, targets)
                .map_err(|problem| bad(format!("{which} edges: {problem}")))
        };
        let known = adjacency(stored.known, "known")?;
        let joined = adjacency(stored.joined, "joined")?;
        // The joined edges are the known ones and the map's, as `build` makes them (so the
        // exact tests of their unknown parts cost what building does).
        for (a, b) in joined.edges() {
            let (na, nb) = (NodeId(a), NodeId(b));
            if known.neighbors(na).binary_search(&b).is_err() && !map.has_edge(na, nb) {
                return Err(bad(format!(
                    "joined edge {a}–{b} is neither a known edge nor one of the map's"
                )));
            }
        }
        for (a, b) in known.edges() {
            if joined.neighbors(NodeId(a)).binary_search(&b).is_err() {
                return Err(bad(format!("known edge {a}–{b} is not among the joined")));
            }
        }
        let k = usize::try_from(stored.k).unwrap_or(usize::MAX);
        if !(1..=MAX_K).contains(&k) || k > map.node_count() - 1 {
            return Err(bad(format!("k = {}: not a roadmap's", stored.k)));
        }
        if check_tolerance(stored.tolerance).is_err() {
            return Err(bad(format!(
                "tolerance = {}: not a roadmap's",
                stored.tolerance
            )));
        }
        Ok(Roadmap {
            k,
            tolerance: stored.tolerance,
            unknown: unknown_lengths(map, &known, &joined, stored.tolerance),
            known,
            joined,
            candidates: usize::try_from(stored.candidates).unwrap_or(usize::MAX),
        })
    }

    /// [`PlanError::RoadmapMismatch`] unless this roadmap was built on a map of
    /// `map`'s size.
    pub fn check_map(&self, map: &Map) -> Result<(), PlanError> {
        if self.known.components.len() == map.node_count() {
            return Ok(());
        }
        Err(PlanError::RoadmapMismatch {
            roadmap_nodes: self.known.components.len(),
            map_nodes: map.node_count(),
            roadmap_map: 0,
            used_map: 0,
        })
    }

    /// Whether `a`–`b` is an edge of the roadmap (a known segment).
    pub fn has_edge(&self, a: NodeId, b: NodeId) -> bool {
        self.neighbors(a).binary_search(&b.0).is_ok()
    }
}

/// [`PlanError::InvalidK`] unless 1 ≤ k ≤ [`MAX_K`].
/// Per entry of `joined`'s targets, the length of its segment outside the known set:
/// 0 for the known edges, decided exactly for the others (the map's own edges), on every
/// core.
fn unknown_lengths(map: &Map, known: &Adjacency, joined: &Adjacency, tolerance: f64) -> Vec<f64> {
    let edges: Vec<(u32, u32)> = joined
        .edges()
        .into_iter()
        .filter(|&(a, b)| known.neighbors(NodeId(a)).binary_search(&b).is_err())
        .collect();
    let lengths: Vec<f64> = edges
        .par_iter()
        .map_init(
            || map.known().with_tolerance(tolerance),
            |known, &(a, b)| {
                known
                    .cover_normalized(map.weight(NodeId(a)), map.weight(NodeId(b)), false)
                    .unknown_length()
            },
        )
        .collect();
    let mut unknown = vec![0.0; joined.targets.len()];
    for (&(a, b), &length) in edges.iter().zip(&lengths) {
        for (from, to) in [(a, b), (b, a)] {
            let at = joined
                .neighbors(NodeId(from))
                .binary_search(&to)
                .expect("an edge of the adjacency");
            unknown[joined.offsets[from as usize] as usize + at] = length;
        }
    }
    unknown
}

pub(crate) fn check_k(k: usize) -> Result<(), PlanError> {
    if (1..=MAX_K).contains(&k) {
        Ok(())
    } else {
        Err(PlanError::InvalidK { k, max: MAX_K })
    }
}

impl Adjacency {
    /// Every edge once, `a < b`.
    fn edges(&self) -> Vec<(u32, u32)> {
        let n = self.offsets.len() - 1;
        (0..n)
            .flat_map(|a| {
                self.targets[self.offsets[a] as usize..self.offsets[a + 1] as usize]
                    .iter()
                    .filter(move |&&b| b as usize > a)
                    .map(move |&b| (a as u32, b))
            })
            .collect()
    }

    fn from_edges(n: usize, edges: &[(u32, u32)]) -> Adjacency {
        let mut degree = vec![0u32; n + 1];
        for &(a, b) in edges {
            degree[a as usize] += 1;
            degree[b as usize] += 1;
        }
        let mut offsets = vec![0u32; n + 1];
        for i in 0..n {
            offsets[i + 1] = offsets[i] + degree[i];
        }
        let mut fill = offsets.clone();
        let mut targets = vec![0u32; offsets[n] as usize];
        for &(a, b) in edges {
            targets[fill[a as usize] as usize] = b;
            fill[a as usize] += 1;
            targets[fill[b as usize] as usize] = a;
            fill[b as usize] += 1;
        }
        for i in 0..n {
            targets[offsets[i] as usize..offsets[i + 1] as usize].sort_unstable();
        }
        let mut adjacency = Adjacency {
            offsets,
            targets,
            components: Vec::new(),
        };
        adjacency.components = adjacency.label_components();
        adjacency
    }

    /// An adjacency read from a file: `n + 1` non-decreasing offsets from 0 to the
    /// number of targets, each node's targets increasing, in range, never itself, and
    /// every edge present both ways.
    fn checked(n: usize, offsets: Vec<u32>, targets: Vec<u32>) -> Result<Adjacency, String> {
        if offsets.len() != n + 1 || offsets[0] != 0 || offsets[n] as usize != targets.len() {
            return Err(format!(
                "{} offsets ending at {:?} for {n} nodes and {} targets",
                offsets.len(),
                offsets.last(),
                targets.len()
            ));
        }
        if offsets.windows(2).any(|w| w[0] > w[1]) {
            return Err("offsets decrease".into());
        }
        let mut adjacency = Adjacency {
            offsets,
            targets,
            components: Vec::new(),
        };
        for a in 0..n {
            let list = adjacency.neighbors(NodeId(a as u32));
            if list.windows(2).any(|w| w[0] >= w[1]) {
                return Err(format!("node {a}'s neighbours are not increasing"));
            }
            for &b in list {
                if b as usize >= n || b as usize == a {
                    return Err(format!("node {a} joined to {b}"));
                }
                if adjacency
                    .neighbors(NodeId(b))
                    .binary_search(&(a as u32))
                    .is_err()
                {
                    return Err(format!("edge {a}–{b} is not in node {b}'s list"));
                }
            }
        }
        adjacency.components = adjacency.label_components();
        Ok(adjacency)
    }

    /// Component labels 0, 1, … in order of each component's lowest node.
    fn label_components(&self) -> Vec<u32> {
        let n = self.offsets.len() - 1;
        let mut label = vec![u32::MAX; n];
        let mut next = 0;
        let mut stack = Vec::new();
        for s in 0..n {
            if label[s] != u32::MAX {
                continue;
            }
            label[s] = next;
            stack.push(s as u32);
            while let Some(v) = stack.pop() {
                for &w in self.neighbors(NodeId(v)) {
                    if label[w as usize] == u32::MAX {
                        label[w as usize] = next;
                        stack.push(w);
                    }
                }
            }
            next += 1;
        }
        label
    }

    fn neighbors(&self, n: NodeId) -> &[u32] {
        &self.targets[self.offsets[n.index()] as usize..self.offsets[n.index() + 1] as usize]
    }

    fn component_count(&self) -> usize {
        self.components.iter().max().map_or(0, |&c| c as usize + 1)
    }
}

/// The path from `start` to `target` on `roadmap` (built on `map`) that travels least
/// outside the known set, and of those the criterion-optimal one (spec section 13):
/// a lexicographic shortest path over the known edges and the map's own (the motions
/// babbling made), each map edge costing its exact length outside the known set first.
/// Where the known edges join the two, that length is 0 and the path the
/// criterion-optimal one on known segments.
///
/// Hops whose segment is known are `straight`; the others are map edges (*data*):
/// [`Path::unknown`] gives each hop's length outside the known set, the total, and the
/// worst point.
///
/// # Returns
/// The [`Path`] ([`Details::Roadmap`]), or [`PlanError::NoRoute`] naming the components
/// of the joined graph, [`PlanError::UnknownNode`].
///
/// # Complexity
/// O((N + E) log N) for E roadmap edges, plus an exact segment test per hop of the path
/// that leaves the known set (for its worst point).
pub fn roadmap_path(
    map: &Map,
    roadmap: &Roadmap,
    start: NodeId,
    target: NodeId,
    criterion: &Criterion,
) -> Result<Path, PlanError> {
    roadmap.check_map(map)?;
    crate::check_route(map, start, target, Some(&roadmap.joined.components))?;
    let joined = &roadmap.joined;
    let (nodes, (_, cost)) = crate::optimal::dijkstra_lexicographic(
        map,
        start,
        target,
        criterion,
        |n| joined.neighbors(n),
        |a, at| roadmap.unknown[joined.offsets[a.index()] as usize + at],
    )
    .expect("start and target share a component");
    let hops: Vec<f64> = nodes
        .windows(2)
        .map(|w| {
            roadmap
                .unknown_length(w[0], w[1])
                .expect("a hop is an edge")
        })
        .collect();
    let straight = hops.iter().map(|&u| u == 0.0).collect();
    let mut path = Path::with_segments(
        map,
        nodes,
        straight,
        Details::Roadmap {
            criterion: criterion.name().to_owned(),
            cost,
            k: roadmap.k,
        },
    );
    path.measure_data_hops(map, roadmap.tolerance);
    Ok(path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use stragen_groups::{Layout, squared_distance};
    use stragen_map::{MapParams, TrainingSet, train};

    /// One group `p` of one 2-D subgroup.
    fn plane() -> Layout {
        Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
        )
        .unwrap()
    }

    /// The candidate edges by a scan of every pair (how `Roadmap::build` found them
    /// before the index): each node's k nearest others, ties to the lower id.
    fn nearest_by_scan(map: &Map, k: usize) -> Vec<(u32, u32)> {
        let eta = map.eta_columns();
        let n = map.node_count();
        let mut edges = Vec::new();
        for i in 0..n {
            let x = &map.weight(NodeId(i as u32))[eta.clone()];
            let mut others: Vec<(f64, u32)> = (0..n)
                .filter(|&j| j != i)
                .map(|j| {
                    let y = &map.weight(NodeId(j as u32))[eta.clone()];
                    (squared_distance(x, y), j as u32)
                })
                .collect();
            others.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let i = i as u32;
            edges.extend(others.iter().take(k).map(|&(_, j)| (i.min(j), i.max(j))));
        }
        edges.sort_unstable();
        edges.dedup();
        edges
    }

    #[test]
    fn candidates_from_the_index_are_those_of_the_scan() {
        let layout = plane();
        // A spiral: ~1 000 nodes (the index), and a small map (the scan).
        for (rows, p) in [(6000, 0.004), (400, 0.03)] {
            let data: Vec<f64> = (0..rows)
                .flat_map(|i| {
                    let t = 12.0 * i as f64 / rows as f64;
                    [t.cos() * t, t.sin() * t]
                })
                .collect();
            let data = TrainingSet::new(layout.clone(), data).unwrap();
            let params = MapParams::default().with_p(p).check(&layout).unwrap();
            let map = train(&data, &params).unwrap();
            for k in [1, 5, 24, 100] {
                let k = k.min(map.node_count() - 1);
                assert_eq!(
                    candidate_edges(&map, k),
                    nearest_by_scan(&map, k),
                    "{} nodes, k = {k}",
                    map.node_count()
                );
            }
        }
    }

    /// The least (unknown length, criterion cost) from `start` to every node over the
    /// joined roadmap's edges, by Bellman-Ford: the reference for the lexicographic search.
    fn least_by_relaxation(
        map: &Map,
        roadmap: &Roadmap,
        start: u32,
        c: &Criterion,
    ) -> Vec<(f64, f64)> {
        let edges = roadmap.joined_edges();
        let mut best = vec![(f64::INFINITY, f64::INFINITY); map.node_count()];
        best[start as usize] = (0.0, 0.0);
        let less = |a: (f64, f64), b: (f64, f64)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
        for _ in 0..map.node_count() {
            let mut changed = false;
            for &(a, b) in &edges {
                let u = roadmap.unknown_length(NodeId(a), NodeId(b)).unwrap();
                let w = c.cost_between(map.weight(NodeId(a)), map.weight(NodeId(b)));
                for (x, y) in [(a, b), (b, a)] {
                    let from = best[x as usize];
                    let next = (from.0 + u, from.1 + w);
                    if from.0.is_finite() && less(next, best[y as usize]) {
                        best[y as usize] = next;
                        changed = true;
                    }
                }
            }
            if !changed {
                break;
            }
        }
        best
    }

    #[test]
    fn roadmap_paths_travel_least_outside_the_known_set_then_least_cost() {
        use rand::{RngExt, SeedableRng};
        let layout = plane();
        let criterion = Criterion::named(&layout, "p").unwrap();
        let mut checked = (0, 0);
        for seed in 0..6u64 {
            // Three clusters a random walk joins with few samples: known edges inside
            // each, map edges across the gaps.
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let mut data = Vec::new();
            for c in 0..3 {
                let (cx, cy) = (0.4 * c as f64, 0.3 * (c % 2) as f64);
                for _ in 0..300 {
                    data.extend([
                        cx + 0.1 * rng.random::<f64>(),
                        cy + 0.1 * rng.random::<f64>(),
                    ]);
                }
                for i in 0..4 {
                    let t = i as f64 / 4.0;
                    data.extend([
                        cx + 0.1 + 0.3 * t,
                        cy + 0.05 + 0.3 * t * if c % 2 == 0 { 1.0 } else { -1.0 },
                    ]);
                }
            }
            let data = TrainingSet::new(layout.clone(), data).unwrap();
            let params = MapParams::default()
                .with_p(0.03)
                .with_seed(seed)
                .check(&layout)
                .unwrap();
            let map = train(&data, &params).unwrap();
            let roadmap = Roadmap::build(&map, 6).unwrap();
            let n = map.node_count() as u32;
            for start in (0..n).step_by(5) {
                let least = least_by_relaxation(&map, &roadmap, start, &criterion);
                for target in (0..n).step_by(11) {
                    let (u, c) = least[target as usize];
                    let path =
                        roadmap_path(&map, &roadmap, NodeId(start), NodeId(target), &criterion);
                    let Ok(path) = path else {
                        assert!(!u.is_finite(), "{start} → {target}");
                        continue;
                    };
                    let unknown = path.unknown.as_ref().unwrap();
                    assert!(
                        (unknown.length - u).abs() <= 1e-12,
                        "{start} → {target}: {} against {u}",
                        unknown.length
                    );
                    let Details::Roadmap { cost, .. } = path.details else {
                        unreachable!()
                    };
                    if u == 0.0 {
                        assert!(
                            (cost - c).abs() <= 1e-9 * c.max(1.0),
                            "{start} → {target}: {cost} against {c}"
                        );
                        assert!(path.straight.iter().all(|&s| s));
                        checked.0 += 1;
                    } else {
                        assert!(unknown.worst > 1.0);
                        assert!(
                            path.straight
                                .iter()
                                .zip(&unknown.hops)
                                .all(|(&s, &h)| s == (h == 0.0))
                        );
                        checked.1 += 1;
                    }
                }
            }
        }
        assert!(checked.0 > 20 && checked.1 > 50, "{checked:?}");
    }

    #[test]
    fn a_roadmap_file_whose_joined_edges_are_not_known_or_the_maps_is_refused() {
        let layout = Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#,
        )
        .unwrap();
        let data = TrainingSet::new(layout.clone(), (0..300).map(f64::from).collect()).unwrap();
        let params = MapParams::default().with_p(0.02).check(&layout).unwrap();
        let map = train(&data, &params).unwrap();
        let good = Roadmap::build(&map, 2).unwrap();
        let n = map.node_count() as u32;
        // The two nodes farthest apart: neither known nor a map edge.
        let (lo, hi) = (0..n).map(|i| (map.weight(NodeId(i))[0], i)).fold(
            ((f64::INFINITY, 0), (f64::NEG_INFINITY, 0)),
            |(lo, hi), w| {
                (
                    if w.0 < lo.0 { w } else { lo },
                    if w.0 > hi.0 { w } else { hi },
                )
            },
        );
        let (a, b) = (lo.1.min(hi.1), lo.1.max(hi.1));
        assert!(!map.has_edge(NodeId(a), NodeId(b)) && !good.has_edge(NodeId(a), NodeId(b)));
        let mut edges = good.joined_edges();
        edges.push((a, b));
        edges.sort_unstable();
        let bad = Roadmap {
            joined: Adjacency::from_edges(map.node_count(), &edges),
            unknown: Vec::new(),
            ..good.clone()
        };
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("bad.roadmap");
        bad.write(&file, &map).unwrap();
        let e = Roadmap::read(&file, &map).unwrap_err().to_string();
        assert!(
            e.contains("bad.roadmap") && e.contains(&format!("joined edge {a}–{b} is neither")),
            "{e}"
        );
        good.write(&file, &map).unwrap();
        assert_eq!(Roadmap::read(&file, &map).unwrap(), good);
    }
}
