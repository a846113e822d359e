//! The scaled engine: plain f64 energies per BFS layer, each layer with its own
//! power-of-two exponent (bit for bit the plain recurrence).

use super::layers::{Layers, UNSEEN};
use super::{Field, Overflow};
use stragen_map::{Map, NodeId};

/// 2^k as an f64 (0 or ∞ beyond the range).
pub(super) fn pow2(k: i64) -> f64 {
    if k < -1022 {
        0.0
    } else if k > 1023 {
        f64::INFINITY
    } else {
        f64::from_bits(((k + 1023) as u64) << 52)
    }
}

/// The binary exponent of a positive normal f64.
pub(super) fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023
}

/// Each layer's maximum is kept within 2^±64 of its exponent.
pub(super) const RESCALE: i64 = 64;
/// Below 2^-900 of its layer's scale, a positive energy would lose precision.
pub(super) const FLOOR: f64 = 1.0e-271;

/// Energies g·2^{e_d} in BFS layers (see the module comment).
pub(super) struct Scaled<'m> {
    pub(super) layers: Layers<'m>,
    /// Energies after the last step, and the buffer the next step writes; the two agree
    /// on every layer the last step did not change.
    pub(super) g: Vec<f64>,
    pub(super) next: Vec<f64>,
    /// Exponent of each discovered layer.
    pub(super) e: Vec<i64>,
    /// Per layer: did the last step change any energy (rescaling aside)? A layer whose
    /// inputs — the adjacent layers, and itself if it has edges inside — did not change
    /// would compute the same values again: it is skipped, which leaves every value as
    /// the full recurrence computes it. (In a bipartite graph this skips every other
    /// layer each step; rescaling is exact, so it changes nothing.)
    pub(super) changed: Vec<bool>,
    /// Per layer: do the two buffers differ?
    pub(super) stale: Vec<bool>,
    /// Scratch: the layers the current step computes.
    pub(super) need: Vec<bool>,
    /// Per-layer outcome of the current step.
    pub(super) outcome: Vec<Outcome>,
    /// Steps run: nodes of layers `0..=t` have energy.
    pub(super) t: usize,
    /// Steps updating fewer nodes run on the calling thread ([`PARALLEL_NODES`]).
    pub(super) parallel_nodes: usize,
}

/// What one step did to one layer.
#[derive(Clone, Copy, Default)]
pub(super) struct Outcome {
    /// Some value differs from the last step's (rescaling aside).
    pub(super) changed: bool,
    /// The two buffers differ on this layer after the step.
    pub(super) stale: bool,
    /// Exponent added to the layer's scale (its values were divided by 2^shift).
    pub(super) shift: i64,
}

/// Steps updating fewer nodes than this run on the calling thread.
pub(super) const PARALLEL_NODES: usize = 16_384;

impl<'m> Scaled<'m> {
    pub(super) fn new(map: &'m Map, target: NodeId) -> Scaled<'m> {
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
    pub(super) fn discover(&mut self) {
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
pub(super) fn min_max(xs: &[f64]) -> (f64, f64) {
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
pub(super) struct Previous<'a> {
    pub(super) g: &'a [f64],
    pub(super) e: &'a [i64],
    pub(super) stale: &'a [bool],
    /// Layers to compute (their inputs changed).
    pub(super) need: &'a [bool],
}

/// Updates the layers `first..first + out.len()`: `next` holds exactly their nodes.
///
/// Reads the previous energies and scales; writes new energies into `next` and one
/// [`Outcome`] per layer into `out`.
pub(super) fn update_layers(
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
