//! The paper's planner: energy diffusion from the target, then a greedy climb.
//!
//! Two engines compute the same recurrence. [`Scaled`] (the default) keeps plain
//! f64 energies in BFS layers around the target, each layer with its own power-of-two
//! exponent: a step is multiply-adds only, and the values are bit for bit those of the
//! plain recurrence rescaled (powers of two scale exactly), so no path length
//! underflows. Should one layer ever hold energies more than 2⁹⁰⁰ apart (a layer of
//! very unequal path counts, far beyond the paper's maps), the query is rerun with
//! [`LogDomain`], which keeps every energy as its own logarithm.

use crate::{PlanError, unknown_node};
use stragen_map::{Map, NodeId};

/// Limits of the diffusion planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DiffusionOptions {
    /// Most diffusion iterations before giving up; `None` = 2·N + 1000.
    pub max_iterations: Option<u64>,
}

/// A path found by diffusion.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionPath {
    /// The node chain, start and target included.
    pub nodes: Vec<NodeId>,
    /// Diffusion iterations run (the start's hop distance, plus any resumed steps).
    pub iterations: u64,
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
    fn neighbours(&self, local: u32, f: &mut dyn FnMut(u32));
    /// A key whose order is that of the energies (no energy = the least key).
    fn key(&self, local: u32) -> (i64, u64);
}

/// The scaled engine met a layer it cannot hold to full precision.
#[derive(Debug)]
struct Overflow;

/// BFS layers around the target, discovered lazily, in a local numbering where layer
/// d is the contiguous range `layer_start[d]..layer_start[d + 1]`, its nodes by
/// decreasing degree (ties in BFS order).
///
/// Every layer but the last has its adjacency stored as jagged diagonals: slot s of
/// layer d lists the s-th neighbour (in the map's order) of each of the layer's first
/// nodes that have more than s neighbours, so that a step adds one slot at a time over
/// a contiguous run of nodes. Each entry is `local << 2 | (layer difference + 1)`.
struct Layers<'m> {
    map: &'m Map,
    local_of: Vec<u32>,
    node_of: Vec<u32>,
    layer_start: Vec<u32>,
    layer_of: Vec<u32>,
    /// Layer d's slots are `entries[slot_start[s]..slot_start[s + 1]]` for s in
    /// `slot_base[d]..slot_base[d + 1]`.
    slot_base: Vec<u32>,
    slot_start: Vec<u32>,
    entries: Vec<u32>,
    /// Per layer with slots: has it an edge between two of its own nodes?
    intra: Vec<bool>,
    mu: Vec<f64>,
    /// Scratch: the layer being discovered, in map ids.
    fresh: Vec<u32>,
}

const UNSEEN: u32 = u32::MAX;
const PENDING: u32 = u32::MAX - 1;

impl<'m> Layers<'m> {
    fn new(map: &'m Map, target: NodeId) -> Layers<'m> {
        let mut local_of = vec![UNSEEN; map.node_count()];
        local_of[target.index()] = 0;
        Layers {
            map,
            local_of,
            node_of: vec![target.0],
            layer_start: vec![0, 1],
            layer_of: vec![0],
            slot_base: vec![0],
            slot_start: vec![0],
            entries: Vec::new(),
            intra: Vec::new(),
            mu: vec![mu(map, target.0)],
            fresh: Vec::new(),
        }
    }

    /// Layers discovered so far (the last may be empty: the component is exhausted).
    fn discovered(&self) -> usize {
        self.layer_start.len() - 1
    }

    fn range(&self, d: usize) -> std::ops::Range<usize> {
        self.layer_start[d] as usize..self.layer_start[d + 1] as usize
    }

    /// The slots of layer d (which has rows), each a run of entries.
    fn slots(&self, d: usize) -> impl Iterator<Item = &[u32]> + '_ {
        let slots = self.slot_base[d] as usize..self.slot_base[d + 1] as usize;
        slots.map(|s| &self.entries[self.slot_start[s] as usize..self.slot_start[s + 1] as usize])
    }

    /// Discovers layer `discovered()` from the last one, then builds the last one's rows.
    /// Returns the number of nodes added.
    fn grow(&mut self) -> usize {
        let d = self.discovered() - 1;
        let before = self.node_of.len();
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        for k in self.range(d) {
            for &m in self.map.neighbor_indices(NodeId(self.node_of[k])) {
                if self.local_of[m as usize] == UNSEEN {
                    self.local_of[m as usize] = PENDING;
                    fresh.push(m);
                }
            }
        }
        fresh.sort_by_key(|&m| std::cmp::Reverse(self.map.degree(NodeId(m))));
        for &m in &fresh {
            self.local_of[m as usize] = self.node_of.len() as u32;
            self.node_of.push(m);
            self.layer_of.push(d as u32 + 1);
            self.mu.push(mu(self.map, m));
        }
        self.fresh = fresh;
        self.layer_start.push(self.node_of.len() as u32);
        // Layer d's jagged diagonals.
        let range = self.range(d);
        let width = range
            .clone()
            .next()
            .map_or(0, |k| self.map.degree(NodeId(self.node_of[k])));
        let mut intra = false;
        for s in 0..width {
            for k in range.clone() {
                let neighbours = self.map.neighbor_indices(NodeId(self.node_of[k]));
                let Some(&m) = neighbours.get(s) else { break };
                let j = self.local_of[m as usize];
                let rel = self.layer_of[j as usize] + 1 - d as u32;
                intra |= rel == 1;
                self.entries.push(j << 2 | rel);
            }
            self.slot_start.push(self.entries.len() as u32);
        }
        self.slot_base.push(self.slot_start.len() as u32 - 1);
        self.intra.push(intra);
        self.node_of.len() - before
    }
}

fn mu(map: &Map, n: u32) -> f64 {
    1.0 / (map.degree(NodeId(n)) + 1) as f64
}

/// 2^k as an f64 (0 or ∞ beyond the range).
fn pow2(k: i64) -> f64 {
    if k < -1022 {
        0.0
    } else if k > 1023 {
        f64::INFINITY
    } else {
        f64::from_bits(((k + 1023) as u64) << 52)
    }
}

/// The binary exponent of a positive normal f64.
fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023
}

/// Each layer's maximum is kept within 2^±64 of its exponent.
const RESCALE: i64 = 64;
/// Below 2^-900 of its layer's scale, a positive energy would lose precision.
const FLOOR: f64 = 1.0e-271;

/// Energies g·2^{e_d} in BFS layers (see the module comment).
struct Scaled<'m> {
    layers: Layers<'m>,
    /// Energies after the last step, and the buffer the next step writes; the two agree
    /// on every layer the last step did not change.
    g: Vec<f64>,
    next: Vec<f64>,
    /// Exponent of each discovered layer.
    e: Vec<i64>,
    /// Per layer: did the last step change any energy (rescaling aside)? A layer whose
    /// inputs — the adjacent layers, and itself if it has edges inside — did not change
    /// would compute the same values again: it is skipped, which leaves every value as
    /// the full recurrence computes it. (In a bipartite graph this skips every other
    /// layer each step; rescaling is exact, so it changes nothing.)
    changed: Vec<bool>,
    /// Per layer: do the two buffers differ?
    stale: Vec<bool>,
    /// Scratch: the layers the current step computes.
    need: Vec<bool>,
    /// Per-layer outcome of the current step.
    outcome: Vec<Outcome>,
    /// Steps run: nodes of layers `0..=t` have energy.
    t: usize,
    /// Steps updating fewer nodes run on the calling thread ([`PARALLEL_NODES`]).
    parallel_nodes: usize,
}

/// What one step did to one layer.
#[derive(Clone, Copy, Default)]
struct Outcome {
    /// Some value differs from the last step's (rescaling aside).
    changed: bool,
    /// The two buffers differ on this layer after the step.
    stale: bool,
    /// Exponent added to the layer's scale (its values were divided by 2^shift).
    shift: i64,
}

/// Steps updating fewer nodes than this run on the calling thread.
const PARALLEL_NODES: usize = 16_384;

impl<'m> Scaled<'m> {
    fn new(map: &'m Map, target: NodeId) -> Scaled<'m> {
        let mut s = Scaled {
            layers: Layers::new(map, target),
            g: vec![1.0],
            next: vec![1.0],
            e: vec![0],
            changed: vec![false],
            stale: vec![false],
            need: Vec::new(),
            outcome: vec![Outcome::default()],
            t: 0,
            parallel_nodes: PARALLEL_NODES,
        };
        s.discover();
        s
    }

    /// Discovers one more layer, with zero energy (its scale is set when energy
    /// reaches it).
    fn discover(&mut self) {
        self.layers.grow();
        let len = self.layers.node_of.len();
        if len > self.g.len() {
            // Grow geometrically: layers come one at a time.
            let len = len.next_power_of_two();
            self.g.resize(len, 0.0);
            self.next.resize(len, 0.0);
        }
        self.e.push(0);
        self.changed.push(true);
        self.stale.push(false);
        self.outcome.push(Outcome::default());
    }
}

/// Smallest and largest of a non-empty run of energies, four lanes at a time.
fn min_max(xs: &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 4], [0.0f64; 4]);
    let mut chunks = xs.chunks_exact(4);
    for c in &mut chunks {
        for i in 0..4 {
            lo[i] = if c[i] < lo[i] { c[i] } else { lo[i] };
            hi[i] = if c[i] > hi[i] { c[i] } else { hi[i] };
        }
    }
    for &v in chunks.remainder() {
        lo[0] = if v < lo[0] { v } else { lo[0] };
        hi[0] = if v > hi[0] { v } else { hi[0] };
    }
    let lo = lo.into_iter().fold(f64::INFINITY, f64::min);
    let hi = hi.into_iter().fold(0.0, f64::max);
    (lo, hi)
}

/// Read-only per-layer state of the step being computed.
#[derive(Clone, Copy)]
struct Previous<'a> {
    g: &'a [f64],
    e: &'a [i64],
    stale: &'a [bool],
    /// Layers to compute (their inputs changed).
    need: &'a [bool],
}

/// Updates the layers `first..first + out.len()`: `next` holds exactly their nodes.
///
/// Reads the previous energies and scales; writes new energies into `next` and one
/// [`Outcome`] per layer into `out`.
fn update_layers(
    l: &Layers<'_>,
    prev: Previous<'_>,
    first: usize,
    next: &mut [f64],
    out: &mut [Outcome],
) -> Result<(), Overflow> {
    let Previous { g, e, stale, need } = prev;
    let base = l.layer_start[first] as usize;
    for (i, outcome) in out.iter_mut().enumerate() {
        let d = first + i;
        let range = l.range(d);
        let dst = &mut next[range.start - base..range.end - base];
        let old = &g[range.clone()];
        if !need[d] {
            if stale[d] {
                dst.copy_from_slice(old);
            }
            *outcome = Outcome::default();
            continue;
        }
        let fac = [pow2(e[d - 1] - e[d]), 1.0, pow2(e[d + 1] - e[d]), 0.0];
        if fac.iter().any(|f| f.is_infinite()) {
            return Err(Overflow);
        }
        dst.fill(0.0);
        for slot in l.slots(d) {
            for (v, &x) in dst.iter_mut().zip(slot) {
                *v += g[(x >> 2) as usize] * fac[(x & 3) as usize];
            }
        }
        for (v, &mu) in dst.iter_mut().zip(&l.mu[range.clone()]) {
            *v *= mu;
        }
        let (mut lo, hi) = min_max(dst);
        // Finite factors and energies give finite or infinite sums, never NaN.
        if !(hi > 0.0 && hi < f64::INFINITY) {
            return Err(Overflow);
        }
        let differs = dst
            .iter()
            .zip(old)
            .fold(false, |acc, (a, b)| acc | (a.to_bits() != b.to_bits()));
        let mut shift = exponent(hi);
        if shift.abs() > RESCALE {
            let f = pow2(-shift);
            for v in dst.iter_mut() {
                *v *= f;
            }
            lo *= f;
        } else {
            shift = 0;
        }
        if lo < FLOOR {
            return Err(Overflow);
        }
        *outcome = Outcome {
            changed: differs,
            stale: differs || shift != 0,
            shift,
        };
    }
    Ok(())
}

impl Field for Scaled<'_> {
    fn local(&self, n: NodeId) -> Option<u32> {
        let l = self.layers.local_of[n.index()];
        (l != UNSEEN && self.layers.layer_of[l as usize] as usize <= self.t).then_some(l)
    }

    fn node(&self, local: u32) -> NodeId {
        NodeId(self.layers.node_of[local as usize])
    }

    fn reaches(&mut self, n: NodeId) -> bool {
        // BFS on until n is numbered or a layer comes out empty.
        while self.layers.local_of[n.index()] == UNSEEN {
            let last = self.layers.discovered() - 1;
            if self.layers.range(last).is_empty() {
                return false;
            }
            self.discover();
        }
        true
    }

    fn step(&mut self) -> Result<(), Overflow> {
        // Rows of layer t + 1 need layer t + 2 numbered.
        while self.layers.discovered() < self.t + 3 {
            self.discover();
        }
        let last = self.t + 1;
        // Layers t + 1 and t + 2 have no energy yet: put them at layer t's scale.
        self.e[last] = self.e[last - 1];
        self.e[last + 1] = self.e[last];
        let l = &self.layers;
        // A layer is computed only if its inputs changed: the adjacent layers, and
        // itself when it has inner edges.
        let mut work = 0;
        self.need.resize(last + 1, false);
        for d in 1..=last {
            let c = &self.changed;
            self.need[d] = c[d - 1] || c[d + 1] || (c[d] && l.intra[d]);
            if self.need[d] {
                work += l.range(d).len();
            }
        }
        let prev = Previous {
            g: &self.g,
            e: &self.e,
            stale: &self.stale,
            need: &self.need,
        };
        let end = l.layer_start[last + 1] as usize;
        let next = &mut self.next[1..end];
        let out = &mut self.outcome[1..=last];
        let threads = rayon::current_num_threads();
        if work < self.parallel_nodes || threads < 2 {
            update_layers(l, prev, 1, next, out)?;
        } else {
            // Consecutive runs of layers of about equal work, a few per thread.
            let per_task = work.div_ceil(2 * threads);
            let mut tasks = Vec::with_capacity(2 * threads + 1);
            let (mut next, mut out, mut first) = (next, out, 1);
            while !out.is_empty() {
                let (mut layers, mut share) = (0, 0);
                while layers < out.len() && share < per_task {
                    if self.need[first + layers] {
                        share += l.range(first + layers).len();
                    }
                    layers += 1;
                }
                let nodes = (l.layer_start[first + layers] - l.layer_start[first]) as usize;
                let (n_here, n_rest) = next.split_at_mut(nodes);
                let (o_here, o_rest) = out.split_at_mut(layers);
                tasks.push((first, n_here, o_here));
                (next, out, first) = (n_rest, o_rest, first + layers);
            }
            use rayon::prelude::*;
            tasks
                .into_par_iter()
                .try_for_each(|(first, next, out)| update_layers(l, prev, first, next, out))?;
        }
        for d in 1..=last {
            let o = std::mem::take(&mut self.outcome[d]);
            self.e[d] += o.shift;
            self.changed[d] = o.changed;
            self.stale[d] = o.stale;
        }
        std::mem::swap(&mut self.g, &mut self.next);
        self.t += 1;
        Ok(())
    }

    fn neighbours(&self, local: u32, f: &mut dyn FnMut(u32)) {
        let l = &self.layers;
        let d = l.layer_of[local as usize] as usize;
        let p = local as usize - l.layer_start[d] as usize;
        for slot in l.slots(d) {
            let Some(&x) = slot.get(p) else { break };
            f(x >> 2);
        }
    }

    fn key(&self, local: u32) -> (i64, u64) {
        let v = self.g[local as usize];
        if v == 0.0 {
            return (i64::MIN, 0);
        }
        let d = self.layers.layer_of[local as usize] as usize;
        // Energies are kept normal (≥ FLOOR), so exponent and mantissa order them.
        (self.e[d] + exponent(v), v.to_bits() & ((1 << 52) - 1))
    }
}

/// Energies as natural logarithms (−∞ = no energy), one `exp` per neighbour a step:
/// the fallback for layers the scaled engine cannot hold.
struct LogDomain<'m> {
    map: &'m Map,
    log: Vec<f64>,
    next: Vec<f64>,
    log_mu: Vec<f64>,
    active: Vec<u32>,
    is_active: Vec<bool>,
    target: u32,
}

impl<'m> LogDomain<'m> {
    fn new(map: &'m Map, target: NodeId) -> LogDomain<'m> {
        let n = map.node_count();
        let mut log = vec![f64::NEG_INFINITY; n];
        log[target.index()] = 0.0;
        let log_mu = map
            .node_ids()
            .map(|m| -((map.degree(m) + 1) as f64).ln())
            .collect();
        let mut e = LogDomain {
            map,
            next: log.clone(),
            log,
            log_mu,
            active: Vec::new(),
            is_active: vec![false; n],
            target: target.0,
        };
        e.activate_around(target.0);
        e
    }

    fn activate_around(&mut self, n: u32) {
        for &m in self.map.neighbor_indices(NodeId(n)) {
            if !self.is_active[m as usize] && m != self.target {
                self.is_active[m as usize] = true;
                self.active.push(m);
            }
        }
    }
}

impl Field for LogDomain<'_> {
    fn local(&self, n: NodeId) -> Option<u32> {
        (self.log[n.index()] > f64::NEG_INFINITY).then_some(n.0)
    }

    fn node(&self, local: u32) -> NodeId {
        NodeId(local)
    }

    fn reaches(&mut self, n: NodeId) -> bool {
        let labels = self.map.components().0;
        labels[n.index()] == labels[self.target as usize]
    }

    /// f(t+1, n) = μ_n·Σ_{j∈N(n)} f(t, j) for every node that can have energy; the
    /// target stays at 1.
    fn step(&mut self) -> Result<(), Overflow> {
        let count = self.active.len();
        for k in 0..count {
            let n = self.active[k];
            let neighbours = self.map.neighbor_indices(NodeId(n));
            let max = neighbours
                .iter()
                .map(|&j| self.log[j as usize])
                .fold(f64::NEG_INFINITY, f64::max);
            self.next[n as usize] = if max == f64::NEG_INFINITY {
                max
            } else {
                let sum: f64 = neighbours
                    .iter()
                    .map(|&j| (self.log[j as usize] - max).exp())
                    .sum();
                self.log_mu[n as usize] + max + sum.ln()
            };
        }
        for k in 0..count {
            let n = self.active[k];
            let had = self.log[n as usize] > f64::NEG_INFINITY;
            self.log[n as usize] = self.next[n as usize];
            if !had && self.log[n as usize] > f64::NEG_INFINITY {
                self.activate_around(n);
            }
        }
        Ok(())
    }

    fn neighbours(&self, local: u32, f: &mut dyn FnMut(u32)) {
        for &j in self.map.neighbor_indices(NodeId(local)) {
            f(j);
        }
    }

    fn key(&self, local: u32) -> (i64, u64) {
        // Order-preserving map of an f64 (−∞ included) to integers.
        let bits = self.log[local as usize].to_bits() as i64;
        let ordered = if bits < 0 { !(bits & i64::MAX) } else { bits };
        (ordered, 0)
    }
}

/// The paper's trajectory generation (spec section 7): energy diffuses from `target`
/// (clamped at 1, f(t+1, n) = Σ_{j∈N(n)} f(t, j) / (|N_n| + 1)) until `start` has some;
/// then the walk goes from `start` to the neighbour of greatest energy (ties: the first
/// in the map's neighbour order, the lower id) until the target. The walk never
/// revisits a node and only climbs; should rounding ever leave no higher unvisited
/// neighbour, diffusion runs on and the walk resumes.
///
/// Energies are plain f64 in BFS layers around the target, each layer with its own
/// power-of-two scale, so paths of any length work and a step costs one multiply-add
/// per edge end; layers whose energies spread over more than 2⁹⁰⁰ fall back to
/// log-domain energies (see the module documentation).
///
/// # Arguments
/// * `map` — the map, read only.
/// * `start`, `target` — nodes of the map.
/// * `options` — the iteration bound.
///
/// # Returns
/// The path, or [`PlanError::NoRoute`] (different components) or
/// [`PlanError::DiffusionLimit`].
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
) -> Result<DiffusionPath, PlanError> {
    if let Some(e) = unknown_node(map, &[start, target]) {
        return Err(e);
    }
    let plan = || match run(Scaled::new(map, target), map, start, target, options) {
        Ok(path) => path,
        Err(Overflow) => run(LogDomain::new(map, target), map, start, target, options)
            .expect("the log-domain engine holds every energy"),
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
) -> Result<Result<DiffusionPath, PlanError>, Overflow> {
    let max = options
        .max_iterations
        .unwrap_or(2 * map.node_count() as u64 + 1000);
    if !field.reaches(start) {
        return Ok(Err(crate::no_route(start, target, &map.components().0)));
    }
    let mut iterations = 0;
    let from = loop {
        if let Some(l) = field.local(start) {
            break l;
        }
        if iterations >= max {
            return Ok(Err(PlanError::DiffusionLimit { iterations: max }));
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
            field.neighbours(at, &mut |m| {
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
                return Ok(Err(PlanError::DiffusionLimit { iterations: max }));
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
    Ok(Ok(DiffusionPath {
        nodes: path,
        iterations,
    }))
}

#[cfg(test)]
mod tests {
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
        let mut path = vec![start];
        let mut visited = vec![false; n];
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

    /// One engine's path; `Err` if the engine gave up.
    fn with<F: Field>(
        field: F,
        map: &Map,
        start: NodeId,
        target: NodeId,
    ) -> Result<DiffusionPath, Overflow> {
        run(field, map, start, target, DiffusionOptions::default()).map(Result::unwrap)
    }

    fn scaled(map: &Map, start: NodeId, target: NodeId) -> DiffusionPath {
        with(Scaled::new(map, target), map, start, target).expect("no fallback")
    }

    fn log_domain(map: &Map, start: NodeId, target: NodeId) -> DiffusionPath {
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
        /// scale exactly), so it walks the same path after the same number of steps.
        #[test]
        fn scaled_engine_is_the_plain_recurrence((n, edges) in arb_graph(), s in any::<u32>(), t in any::<u32>()) {
            let map = map(n, &edges);
            let (start, target) = (NodeId(s % n), NodeId(t % n));
            let (nodes, iterations) = plain(&map, start, target);
            let fast = scaled(&map, start, target);
            prop_assert_eq!(&fast.nodes, &nodes);
            prop_assert_eq!(fast.iterations, iterations);
            let slow = log_domain(&map, start, target);
            prop_assert_eq!(slow.nodes.len(), nodes.len());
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
        assert_eq!(path, log_domain(&map, start, NodeId(0)));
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
