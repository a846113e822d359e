//! Roadmap planning (spec section 13): the map's nodes joined to their k nearest
//! neighbours on η wherever the straight segment between them is known to the map, then
//! the criterion-optimal path on that graph.

use crate::{Criterion, Details, Path, PlanError};
use rayon::prelude::*;
use serde::Serialize;
use stragen_groups::squared_distance;
use stragen_map::{Map, NodeId};

/// The default number of nearest neighbours a node is offered to. Measured on a babbled
/// Panda map of 10⁴ nodes (`cargo xtask roadmap`, `docs/BENCHMARKS.md`): the known
/// edges form 15, 12, 8 and 8 components at k = 8, 12, 24 and 32, while path lengths and
/// query times do not change beyond noise from k = 12 on; 24 is where the components stop
/// falling.
pub const DEFAULT_K: usize = 24;

/// The largest k accepted.
pub const MAX_K: usize = 256;

/// A compressed undirected adjacency with its components.
#[derive(Clone, Debug, PartialEq, Serialize)]
struct Adjacency {
    offsets: Vec<u32>,
    targets: Vec<u32>,
    components: Vec<u32>,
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
    known: Adjacency,
    joined: Adjacency,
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
    /// The roadmap, or [`PlanError::InvalidRoadmap`] for a k out of range,
    /// [`PlanError::EmptyMap`] / [`PlanError::TooFewNodes`] for a map that cannot plan.
    ///
    /// # Complexity
    /// O(N²·D_η) for the neighbours (an exact scan, on all cores) plus one segment test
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
        crate::usable(map)?;
        if !(1..=MAX_K).contains(&k) {
            return Err(PlanError::InvalidRoadmap(format!(
                "k = {k}: between 1 and {MAX_K} neighbours"
            )));
        }
        let n = map.node_count();
        let eta = map.layout().group(map.params().given().eta).range();
        let k = k.min(n - 1);
        // The k nearest of every node, as candidate edges (i, j), i < j.
        let mut candidates: Vec<(u32, u32)> = (0..n)
            .into_par_iter()
            .map_init(Vec::new, |scratch: &mut Vec<(f64, u32)>, i| {
                let x = &map.weight(NodeId(i as u32))[eta.clone()];
                scratch.clear();
                scratch.extend((0..n).filter(|&j| j != i).map(|j| {
                    let y = &map.weight(NodeId(j as u32))[eta.clone()];
                    (squared_distance(x, y), j as u32)
                }));
                let order =
                    |a: &(f64, u32), b: &(f64, u32)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
                if scratch.len() > k {
                    scratch.select_nth_unstable_by(k - 1, order);
                    scratch.truncate(k);
                }
                let i = i as u32;
                scratch
                    .iter()
                    .map(|&(_, j)| (i.min(j), i.max(j)))
                    .collect::<Vec<_>>()
            })
            .flatten()
            .collect();
        candidates.sort_unstable();
        candidates.dedup();
        let kept: Vec<(u32, u32)> = candidates
            .par_iter()
            .map_init(
                || map.known(),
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
        Ok(Roadmap {
            k,
            known: Adjacency::from_edges(n, &kept),
            joined: Adjacency::from_edges(n, &joined),
            candidates: candidates.len(),
        })
    }

    /// The neighbours of a node on the roadmap, increasing.
    pub fn neighbors(&self, n: NodeId) -> &[u32] {
        self.known.neighbors(n)
    }

    /// The k it was built with (at most N − 1).
    pub fn k(&self) -> usize {
        self.k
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

    /// Whether `a`–`b` is an edge of the roadmap (a known segment).
    pub fn has_edge(&self, a: NodeId, b: NodeId) -> bool {
        self.neighbors(a).binary_search(&b.0).is_ok()
    }
}

impl Adjacency {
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

/// The criterion-optimal path from `start` to `target` on `roadmap` (built on `map`).
///
/// When the known edges alone do not join the two, the path is planned on the known edges
/// joined with the map's own (the motions babbling made), and the map edges it takes are
/// its hops with `straight` false — [`Path::map_edges`] counts them.
///
/// # Returns
/// The [`Path`] ([`Details::Roadmap`]), or [`PlanError::NoRoute`] naming the components
/// of the joined graph, [`PlanError::UnknownNode`].
///
/// # Complexity
/// O((N + E) log N) for E roadmap edges.
pub fn roadmap_path(
    map: &Map,
    roadmap: &Roadmap,
    start: NodeId,
    target: NodeId,
    criterion: &Criterion,
) -> Result<Path, PlanError> {
    if roadmap.known.components.len() != map.node_count() {
        return Err(PlanError::InvalidRoadmap(format!(
            "built on a map of {} nodes, used on one of {}",
            roadmap.known.components.len(),
            map.node_count()
        )));
    }
    let known = &roadmap.known;
    let graph = match crate::check_route(map, start, target, Some(&known.components)) {
        Ok(()) => known,
        Err(PlanError::NoRoute { .. }) => {
            crate::check_route(map, start, target, Some(&roadmap.joined.components))?;
            &roadmap.joined
        }
        Err(e) => return Err(e),
    };
    let (nodes, cost) =
        crate::optimal::dijkstra(map, start, target, criterion, |n| graph.neighbors(n))
            .expect("start and target share a component");
    let straight = nodes
        .windows(2)
        .map(|w| roadmap.has_edge(w[0], w[1]))
        .collect();
    Ok(Path::with_segments(
        map,
        nodes,
        straight,
        Details::Roadmap {
            criterion: criterion.name().to_owned(),
            cost,
            k: roadmap.k,
        },
    ))
}
