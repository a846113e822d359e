//! The paper's planner: energy diffusion from the target, then a greedy climb.
//!
//! Two engines compute the same recurrence. [`Scaled`] (the default) keeps plain
//! f64 energies in BFS layers around the target, each layer with its own power-of-two
//! exponent: a step is additions and multiplications only, and the values are bit for
//! bit those of the plain recurrence rescaled (powers of two scale exactly), so no path
//! length underflows. Should one layer ever hold energies more than 2⁹⁰⁰ apart (a layer of
//! very unequal path counts, far beyond the paper's maps), the query is rerun with
//! [`LogDomain`], which keeps every energy as its own logarithm.

mod layers;
mod log_domain;
mod scaled;

use crate::{Details, Path, PlanError, unknown_node};
use log_domain::LogDomain;
use scaled::{PARALLEL_NODES, Scaled};
use stragen_map::{Map, NodeId};

/// Limits of the diffusion planner, and its engine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DiffusionOptions {
    /// Most diffusion iterations before giving up; `None` = 2·N + 1000.
    pub max_iterations: Option<u64>,
    /// How the energies are held (the default is right for every use but comparison).
    pub engine: DiffusionEngine,
}

/// How the diffusion planner holds its energies.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum DiffusionEngine {
    /// Plain f64 in BFS layers, each with its own power-of-two scale: the spec's
    /// recurrence bit for bit; a query whose layer spreads over more than 2⁹⁰⁰ is rerun
    /// in the log domain.
    #[default]
    Scaled,
    /// Every energy as its own logarithm (log-sum-exp per node): holds any spread but
    /// rounds differently, so ties between near-equal energies may break otherwise, and
    /// is 10–130× slower (an exponential per term, a logarithm per node). The reference
    /// the scaled engine is measured against (`docs/BENCHMARKS.md`).
    LogDomain,
}

/// The walk an engine found: the node chain and the diffusion steps it took.
#[derive(Clone, Debug, PartialEq)]
struct Walk {
    nodes: Vec<NodeId>,
    iterations: u64,
}

/// Why an engine stopped without a walk.
#[derive(Debug)]
enum Stop {
    /// No walk exists or the iteration bound was reached: the query's answer.
    Plan(PlanError),
    /// The scaled engine cannot hold a layer: rerun in the log domain.
    Overflow,
}

impl From<Overflow> for Stop {
    fn from(_: Overflow) -> Stop {
        Stop::Overflow
    }
}

/// An energy field being diffused from the target, in its own node numbering.
trait Field {
    /// The field's number for a map node, once diffusion has reached it.
    fn local(&self, n: NodeId) -> Option<u32>;
    /// The map node of a local number.
    fn node(&self, local: u32) -> NodeId;
    /// One diffusion step; `Err(Overflow)` if the engine cannot represent the result.
    fn step(&mut self) -> Result<(), Overflow>;
    /// `true` if diffusion from the target will reach `n` (same component).
    fn reaches(&mut self, n: NodeId) -> bool;
    /// Calls `f(local neighbour)` in the map's neighbour order.
    fn neighbors(&self, local: u32, f: &mut dyn FnMut(u32));
    /// A key whose order is that of the energies (no energy = the least key).
    fn key(&self, local: u32) -> (i64, u64);
}

/// The scaled engine met a layer it cannot hold to full precision.
#[derive(Debug)]
struct Overflow;

/// The paper's trajectory generation (spec section 7): energy diffuses from `target`
/// (clamped at 1, f(t+1, n) = Σ_{j∈N(n)} f(t, j) / (|N_n| + 1)) until `start` has some;
/// then the walk goes from `start` to the neighbour of greatest energy (ties: the first
/// in the map's neighbour order, the lower id) until the target. The walk never
/// revisits a node and only climbs; should rounding ever leave no higher unvisited
/// neighbour, diffusion runs on and the walk resumes.
///
/// Energies are plain f64 in BFS layers around the target, each layer with its own
/// power-of-two scale, so paths of any length work and a step costs one addition per
/// edge end (and a multiplication where adjacent layers' scales differ); layers whose
/// energies spread over more than 2⁹⁰⁰ fall back to log-domain energies (see the module
/// documentation).
///
/// # Arguments
/// * `map` — the map, read only.
/// * `start`, `target` — nodes of the map.
/// * `options` — the iteration bound and the engine.
///
/// # Returns
/// The [`Path`] (its [`Details::Diffusion`] gives the steps run), or
/// [`PlanError::NoRoute`] (different components) or [`PlanError::DiffusionLimit`].
///
/// # Complexity
/// O(h·(B + E_B)) time for a start h hops from the target and B nodes (E_B edges)
/// within h + 2 hops; O(B + E_B) memory besides one O(N) array.
///
/// # Example
/// ```
/// # use stragen_groups::{Layout, Normalization};
/// # use stragen_map::{Map, MapParams, NodeId};
/// # use stragen_plan::{DiffusionOptions, diffusion_path};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#).unwrap();
/// # let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
/// # let params = MapParams::default().check(&layout).unwrap();
/// // A chain of 2000 nodes: far beyond what plain f64 energies survive.
/// let weights: Vec<f64> = (0..2000).map(|i| i as f64 / 2000.0).collect();
/// let edges: Vec<(u32, u32)> = (0..1999).map(|i| (i, i + 1)).collect();
/// let map = Map::from_parts(layout, norm, params, weights, &edges).unwrap();
/// let path = diffusion_path(&map, NodeId(0), NodeId(1999), DiffusionOptions::default()).unwrap();
/// assert_eq!(path.nodes.len(), 2000);
/// ```
pub fn diffusion_path(
    map: &Map,
    start: NodeId,
    target: NodeId,
    options: DiffusionOptions,
) -> Result<Path, PlanError> {
    if let Some(e) = unknown_node(map, &[start, target]) {
        return Err(e);
    }
    let plan = || {
        let log_domain = || run(LogDomain::new(map, target), map, start, target, options);
        let walk = match options.engine {
            DiffusionEngine::Scaled => {
                match run(Scaled::new(map, target), map, start, target, options) {
                    Err(Stop::Overflow) => log_domain(),
                    done => done,
                }
            }
            DiffusionEngine::LogDomain => log_domain(),
        };
        match walk {
            Ok(w) => Ok(Path::new(
                map,
                w.nodes,
                Details::Diffusion {
                    iterations: w.iterations,
                },
            )),
            Err(Stop::Plan(e)) => Err(e),
            Err(Stop::Overflow) => unreachable!("the log-domain engine holds every energy"),
        }
    };
    if map.node_count() >= PARALLEL_NODES && rayon::current_thread_index().is_none() {
        // Steps of large balls split over the pool, cheaply only from inside it: run
        // the whole query on a worker.
        rayon::scope(|_| plan())
    } else {
        plan()
    }
}

/// Diffusion and walk with one engine, on nodes known to be in the map.
fn run<F: Field>(
    mut field: F,
    map: &Map,
    start: NodeId,
    target: NodeId,
    options: DiffusionOptions,
) -> Result<Walk, Stop> {
    let max = options
        .max_iterations
        .unwrap_or(2 * map.node_count() as u64 + 1000);
    if !field.reaches(start) {
        return Err(Stop::Plan(crate::no_route(
            start,
            target,
            &map.components().0,
        )));
    }
    let mut iterations = 0;
    let from = loop {
        if let Some(l) = field.local(start) {
            break l;
        }
        if iterations >= max {
            return Err(Stop::Plan(PlanError::DiffusionLimit { iterations: max }));
        }
        field.step()?;
        iterations += 1;
    };
    let to = field.local(target).expect("the target has energy");
    let mut visited = vec![false; map.node_count()];
    let mut path = vec![start];
    visited[start.index()] = true;
    let mut at = from;
    while at != to {
        let next = loop {
            let here = field.key(at);
            let mut best: Option<((i64, u64), u32)> = None;
            field.neighbors(at, &mut |m| {
                let k = field.key(m);
                if !visited[field.node(m).index()] && k > here && best.is_none_or(|(b, _)| k > b) {
                    best = Some((k, m));
                }
            });
            if let Some((_, m)) = best {
                break m;
            }
            // Rounding left no higher neighbour: diffuse on, then look again.
            if iterations >= max {
                return Err(Stop::Plan(PlanError::DiffusionLimit { iterations: max }));
            }
            let stop = (iterations + iterations.max(16)).min(max);
            while iterations < stop {
                field.step()?;
                iterations += 1;
            }
        };
        let node = field.node(next);
        visited[node.index()] = true;
        path.push(node);
        at = next;
    }
    Ok(Walk {
        nodes: path,
        iterations,
    })
}

#[cfg(test)]
mod tests {
    use super::scaled::{exponent, pow2};
    use super::*;
    use proptest::prelude::*;
    use stragen_groups::{Layout, Normalization};
    use stragen_map::MapParams;

    fn map(n: u32, edges: &[(u32, u32)]) -> Map {
        let layout = Layout::from_json(
            r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#,
        )
        .unwrap();
        let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
        let params = MapParams::default().check(&layout).unwrap();
        let weights = (0..n).map(|i| f64::from(i) / f64::from(n)).collect();
        Map::from_parts(layout, norm, params, weights, edges).unwrap()
    }

    /// The spec's recurrence word for word in plain f64 over every node, and the walk.
    /// Valid while no energy underflows (asserted).
    fn plain(map: &Map, start: NodeId, target: NodeId) -> (Vec<NodeId>, u64) {
        let (f, t) = plain_field(map, start, target);
        let mut path = vec![start];
        let mut visited = vec![false; map.node_count()];
        visited[start.index()] = true;
        let mut at = start;
        while at != target {
            let mut best: Option<(f64, u32)> = None;
            for &m in map.neighbor_indices(at) {
                let e = f[m as usize];
                if !visited[m as usize] && e > f[at.index()] && best.is_none_or(|(b, _)| e > b) {
                    best = Some((e, m));
                }
            }
            let (_, m) = best.expect("the plain walk never stalls on these graphs");
            visited[m as usize] = true;
            path.push(NodeId(m));
            at = NodeId(m);
        }
        (path, t)
    }

    /// The spec's recurrence in plain f64 until `start` has energy: the energies and
    /// the steps taken.
    fn plain_field(map: &Map, start: NodeId, target: NodeId) -> (Vec<f64>, u64) {
        let n = map.node_count();
        let mut f = vec![0.0f64; n];
        f[target.index()] = 1.0;
        let mut t = 0;
        let step = |f: &mut Vec<f64>| {
            let mut next = f.clone();
            for m in map.node_ids() {
                if m != target {
                    let s: f64 = map.neighbor_indices(m).iter().map(|&j| f[j as usize]).sum();
                    next[m.index()] = 1.0 / (map.degree(m) + 1) as f64 * s;
                }
            }
            *f = next;
        };
        while f[start.index()] == 0.0 {
            step(&mut f);
            t += 1;
        }
        assert!(
            f.iter().all(|&v| v == 0.0 || v > 1e-290),
            "plain energies underflow"
        );
        (f, t)
    }

    /// The log-domain engine's walk against the plain one: a simple path from `start`
    /// to `target` along the map's edges, the same as the plain walk up to where the two
    /// first differ, and there a choice between energies equal up to rounding (the
    /// engine rounds otherwise, so an exact tie may break the other way: two neighbours
    /// of 1/60 each in a 112-node graph found by CI). Returns a message on failure.
    fn check_log_walk(map: &Map, start: NodeId, target: NodeId, slow: &Walk) -> Result<(), String> {
        let (nodes, _) = plain(map, start, target);
        let (f, _) = plain_field(map, start, target);
        let walk = &slow.nodes;
        if walk.first() != Some(&start) || walk.last() != Some(&target) {
            return Err(format!(
                "the walk {walk:?} does not go from {start:?} to {target:?}"
            ));
        }
        let mut seen = std::collections::HashSet::new();
        if !walk.iter().all(|n| seen.insert(*n)) {
            return Err(format!("the walk {walk:?} revisits a node"));
        }
        if let Some(w) = walk
            .windows(2)
            .find(|w| !map.neighbor_indices(w[0]).contains(&w[1].0))
        {
            return Err(format!(
                "the walk steps from {:?} to {:?}, not an edge",
                w[0], w[1]
            ));
        }
        if let Some(i) = (0..walk.len().min(nodes.len())).find(|&i| walk[i] != nodes[i]) {
            let (a, b) = (f[nodes[i].index()], f[walk[i].index()]);
            if (a - b).abs() > 1e-12 * a.max(b) {
                return Err(format!(
                    "after {:?} the plain walk takes {:?} ({a:e}), the log-domain one {:?} ({b:e})",
                    nodes[i - 1],
                    nodes[i],
                    walk[i]
                ));
            }
        } else if walk.len() != nodes.len() {
            return Err(format!("the walk {walk:?} stops otherwise than {nodes:?}"));
        }
        Ok(())
    }

    /// One engine's walk; `Err` if the engine gave up (overflow).
    fn with<F: Field>(
        field: F,
        map: &Map,
        start: NodeId,
        target: NodeId,
    ) -> Result<Walk, Overflow> {
        match run(field, map, start, target, DiffusionOptions::default()) {
            Ok(walk) => Ok(walk),
            Err(Stop::Overflow) => Err(Overflow),
            Err(Stop::Plan(e)) => panic!("the test's query has a walk: {e}"),
        }
    }

    fn scaled(map: &Map, start: NodeId, target: NodeId) -> Walk {
        with(Scaled::new(map, target), map, start, target).expect("no fallback")
    }

    fn log_domain(map: &Map, start: NodeId, target: NodeId) -> Walk {
        with(LogDomain::new(map, target), map, start, target).expect("the log domain holds all")
    }

    /// Random connected graphs: a random spanning tree plus extra edges.
    fn arb_graph() -> impl Strategy<Value = (u32, Vec<(u32, u32)>)> {
        (2u32..120).prop_flat_map(|n| {
            let parents = proptest::collection::vec(any::<u32>(), n as usize - 1);
            let extra = proptest::collection::vec((0..n, 0..n), 0..2 * n as usize);
            (parents, extra).prop_map(move |(parents, extra)| {
                let mut edges: Vec<(u32, u32)> = parents
                    .iter()
                    .enumerate()
                    .map(|(i, p)| (p % (i as u32 + 1), i as u32 + 1))
                    .chain(extra.into_iter().filter(|(a, b)| a != b))
                    .map(|(a, b)| (a.min(b), a.max(b)))
                    .collect();
                edges.sort();
                edges.dedup();
                (n, edges)
            })
        })
    }

    proptest! {
        /// The scaled engine computes the plain recurrence bit for bit (powers of two
        /// scale exactly), so it walks the same path after the same number of steps; the
        /// log-domain engine walks it too but for ties it may break otherwise.
        #[test]
        fn scaled_engine_is_the_plain_recurrence((n, edges) in arb_graph(), s in any::<u32>(), t in any::<u32>()) {
            let map = map(n, &edges);
            let (start, target) = (NodeId(s % n), NodeId(t % n));
            let (nodes, iterations) = plain(&map, start, target);
            let fast = scaled(&map, start, target);
            prop_assert_eq!(&fast.nodes, &nodes);
            prop_assert_eq!(fast.iterations, iterations);
            let slow = log_domain(&map, start, target);
            if let Err(e) = check_log_walk(&map, start, target, &slow) {
                prop_assert!(false, "{}", e);
            }
        }
    }

    /// Steps split into parallel tasks (threshold lowered so that nearly every step
    /// splits): still the plain recurrence, bit for bit.
    #[test]
    fn parallel_steps_are_the_plain_recurrence() {
        let side = 150u32;
        let id = |r: u32, c: u32| r * side + c;
        let mut edges = Vec::new();
        for r in 0..side {
            for c in 0..side {
                if c + 1 < side {
                    edges.push((id(r, c), id(r, c + 1)));
                }
                if r + 1 < side {
                    edges.push((id(r, c), id(r + 1, c)));
                }
            }
        }
        // A few diagonals, so that some layers have inner edges.
        edges.extend((0..side - 1).map(|i| (id(i, 0), id(i + 1, 1))));
        let map = map(side * side, &edges);
        let (start, target) = (NodeId(id(side - 1, side - 1)), NodeId(id(3, 5)));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap();
        let mut field = Scaled::new(&map, target);
        field.parallel_nodes = 64;
        let fast = pool
            .install(|| with(field, &map, start, target))
            .expect("no fallback");
        let (nodes, iterations) = plain(&map, start, target);
        assert_eq!(fast.nodes, nodes);
        assert_eq!(fast.iterations, iterations);
    }

    /// Layers whose window (the layer and its two neighbours) holds more than 2¹⁶ nodes
    /// store `u32` entries, the others `u16` offsets from a window that starts past 0
    /// once the map has more than 2¹⁶ nodes numbered: a fan of 40 000 leaves, 30 000 of
    /// them continued by one more node, then a chain, walked from the chain's end.
    #[test]
    fn wide_and_windowed_layers_are_the_plain_recurrence() {
        let (fan, second, chain) = (40_000u32, 30_000u32, 60u32);
        let mut edges = Vec::new();
        for i in 0..fan {
            edges.push((0, 1 + i));
        }
        let layer2 = 1 + fan;
        for i in 0..second {
            edges.push((1 + i, layer2 + i));
        }
        let chain0 = layer2 + second;
        // The chain hangs off the last node of layer 2 (its second-last few too, so
        // that layer 3 has more than one node).
        edges.push((chain0 - 1, chain0));
        edges.push((chain0 - 2, chain0));
        for i in 0..chain - 1 {
            edges.push((chain0 + i, chain0 + i + 1));
        }
        let n = chain0 + chain;
        let map = map(n, &edges);
        let (start, target) = (NodeId(n - 1), NodeId(0));
        let field = Scaled::new(&map, target);
        let fast = with(field, &map, start, target).expect("no fallback");
        let (nodes, iterations) = plain(&map, start, target);
        assert_eq!(fast.nodes, nodes);
        assert_eq!(fast.iterations, iterations);
        // Both kinds of layer were used.
        let mut field = Scaled::new(&map, target);
        while field.layers.discovered() < 8 {
            field.discover();
        }
        let l = &field.layers;
        assert!(l.is_wide[1] && l.is_wide[2], "layers 1 and 2 are wide");
        assert!(
            !l.is_wide[4] && l.window[4] > 0,
            "layer 4's window starts past 0"
        );
    }

    #[test]
    fn rescaling_keeps_ten_thousand_hop_chains_exact() {
        let n = 10_000;
        let edges: Vec<(u32, u32)> = (0..n - 1).map(|i| (i, i + 1)).collect();
        let map = map(n, &edges);
        let path = scaled(&map, NodeId(0), NodeId(n - 1));
        assert_eq!(path.nodes.len(), n as usize);
        assert_eq!(path.iterations, u64::from(n) - 1);
        assert_eq!(path, log_domain(&map, NodeId(0), NodeId(n - 1)));
    }

    /// A ladder of complete bipartite rungs (8 nodes each: 8^d paths, energy about
    /// (8/17)^d) beside a bare chain (one path, (1/3)^d): at d = 2000 the two parts of a
    /// layer are 2⁹⁹⁵ apart, the scaled engine gives up, and the log-domain engine
    /// answers.
    #[test]
    fn unequal_layers_fall_back_to_the_log_domain() {
        let (rungs, width) = (2000u32, 8u32);
        let mut edges = Vec::new();
        // Node 0 = target; rung r (1-based) holds 1 + (r-1)·width .. + width.
        let rung = |r: u32, k: u32| 1 + (r - 1) * width + k;
        for k in 0..width {
            edges.push((0, rung(1, k)));
        }
        for r in 1..rungs {
            for a in 0..width {
                for b in 0..width {
                    edges.push((rung(r, a), rung(r + 1, b)));
                }
            }
        }
        let chain0 = 1 + rungs * width;
        edges.push((0, chain0));
        for i in 0..rungs - 1 {
            edges.push((chain0 + i, chain0 + i + 1));
        }
        let n = chain0 + rungs;
        let map = map(n, &edges);
        let start = NodeId(n - 1); // the chain's far end
        let scaled_run = with(Scaled::new(&map, NodeId(0)), &map, start, NodeId(0));
        assert!(
            scaled_run.is_err(),
            "the scaled engine should overflow here"
        );
        let path = diffusion_path(&map, start, NodeId(0), DiffusionOptions::default()).unwrap();
        let walk = log_domain(&map, start, NodeId(0));
        assert_eq!(path.nodes, walk.nodes);
        assert_eq!(
            path.details,
            Details::Diffusion {
                iterations: walk.iterations
            }
        );
        assert_eq!(path.nodes.len(), rungs as usize + 1);
    }

    #[test]
    fn pow2_and_exponent_are_exact() {
        for k in [-1022i64, -900, -64, -1, 0, 1, 64, 1023] {
            assert_eq!(pow2(k), 2f64.powi(k as i32));
            assert_eq!(exponent(pow2(k)), k);
            assert_eq!(exponent(pow2(k) * 1.75), k);
        }
        assert_eq!(pow2(-1023), 0.0);
        assert_eq!(pow2(1024), f64::INFINITY);
    }
}
