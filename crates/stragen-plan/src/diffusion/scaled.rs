//! The scaled engine: plain f64 energies per BFS layer, each layer with its own
//! power-of-two exponent (bit for bit the plain recurrence).

use super::layers::{Layers, UNSEEN, WINDOW};
use super::{Field, Overflow};
use multiversion::multiversion;
use std::marker::PhantomData;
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

/// Each layer's maximum is kept within 2^±64 of its exponent, and every exponent is a
/// multiple of 64: a rescaled layer moves by whole multiples (its maximum lands in
/// [1, 2^64) of its scale), so adjacent layers — whose energies differ by a few bits —
/// mostly share one scale and their steps need no factor at all.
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
    /// Scratch: per layer, the nodes the current step computes there (0 if skipped).
    pub(super) load: Vec<u32>,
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

/// Steps updating fewer nodes than this run on the calling thread. (16 384 before the
/// per-step bookkeeping between the parallel parts was made vector code; 2 048 measured
/// fastest since, on the 100 × 1000 strip and the 10⁴ and 10⁵ grids alike.)
pub(super) const PARALLEL_NODES: usize = 2_048;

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
            load: Vec::new(),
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

/// The smallest and largest of a layer's new energies, and whether any differs (in
/// its bits) from `old`: one pass, four lanes at a time.
#[inline(always)]
pub(super) fn finish(new: &[f64], old: &[f64]) -> (f64, f64, bool) {
    let (mut lo, mut hi, mut differs) = ([f64::INFINITY; 4], [0.0f64; 4], [0u64; 4]);
    let mut n4 = new.chunks_exact(4);
    let mut o4 = old.chunks_exact(4);
    for (c, o) in (&mut n4).zip(&mut o4) {
        for i in 0..4 {
            let v = c[i];
            lo[i] = if v < lo[i] { v } else { lo[i] };
            hi[i] = if v > hi[i] { v } else { hi[i] };
            differs[i] |= v.to_bits() ^ o[i].to_bits();
        }
    }
    for (&v, &o) in n4.remainder().iter().zip(o4.remainder()) {
        lo[0] = if v < lo[0] { v } else { lo[0] };
        hi[0] = if v > hi[0] { v } else { hi[0] };
        differs[0] |= v.to_bits() ^ o.to_bits();
    }
    let lo = lo.into_iter().fold(f64::INFINITY, f64::min);
    let hi = hi.into_iter().fold(0.0, f64::max);
    (lo, hi, differs != [0; 4])
}

/// Where a layer's terms come from: an entry (`Ix`) gives its neighbour's energy, and
/// whether that neighbour lies in the previous layer, this one or the next.
trait Gather: Copy {
    type Ix: Copy;
    fn energy(self, x: Self::Ix) -> f64;
    /// 0, 1 or 2: the entry's layer less this layer's, plus one.
    fn side(self, x: Self::Ix) -> usize;

    /// The term of one entry: its neighbour's energy at this layer's scale. With
    /// `SCALED` false the three adjacent layers share one scale (every factor is 1,
    /// and multiplying by 1 is exact): the factor is not applied.
    #[inline(always)]
    fn term<const SCALED: bool>(self, x: Self::Ix, fac: &[f64; 4]) -> f64 {
        let v = self.energy(x);
        if SCALED { v * fac[self.side(x) & 3] } else { v }
    }
}

/// A narrow layer's window: [`WINDOW`] energies from the window's start, read by `u16`
/// offsets — in bounds by their type, so the gather has no check. `a` and `b` are the
/// offsets of the layer's first node and of the next layer's.
#[derive(Clone, Copy)]
struct Window<'a> {
    w: &'a [f64; WINDOW],
    a: u32,
    b: u32,
}

impl Gather for Window<'_> {
    type Ix = u16;
    #[inline(always)]
    fn energy(self, x: u16) -> f64 {
        self.w[usize::from(x)]
    }
    #[inline(always)]
    fn side(self, x: u16) -> usize {
        usize::from(u32::from(x) >= self.a) + usize::from(u32::from(x) >= self.b)
    }
}

/// Energies read by local number: `g`, whose length is a power of two, and its length
/// less one. For wide layers, and for narrow ones while fewer than [`WINDOW`] energies
/// exist (the window then starts at 0, so offsets are local numbers).
///
/// Every entry's local number is below `g.len()` by construction (a layer's rows are
/// built once its neighbours are numbered, and `g` grows with the numbering), so
/// masking an index with `mask` never changes it; it only lets the compiler see that
/// the read is in bounds, which takes the bounds check out of the inner loop.
struct Masked<'a, L> {
    g: &'a [f64],
    mask: usize,
    a: usize,
    b: usize,
    entries: PhantomData<L>,
}

// Copy whatever L is (derive would ask L: Copy).
impl<L> Clone for Masked<'_, L> {
    fn clone(&self) -> Self {
        *self
    }
}

impl<L> Copy for Masked<'_, L> {}

impl<'a, L> Masked<'a, L> {
    fn new(g: &'a [f64], range: std::ops::Range<usize>) -> Masked<'a, L> {
        assert!(
            g.len().is_power_of_two(),
            "energy buffers grow by powers of two"
        );
        Masked {
            g,
            mask: g.len() - 1,
            a: range.start,
            b: range.end,
            entries: PhantomData,
        }
    }
}

/// A local number (`u16` or `u32` entries).
trait Local: Copy {
    fn at(self) -> usize;
}

impl Local for u16 {
    #[inline(always)]
    fn at(self) -> usize {
        usize::from(self)
    }
}

impl Local for u32 {
    #[inline(always)]
    fn at(self) -> usize {
        self as usize
    }
}

impl<L: Local> Gather for Masked<'_, L> {
    type Ix = L;
    #[inline(always)]
    fn energy(self, x: L) -> f64 {
        debug_assert!(x.at() < self.g.len());
        self.g[x.at() & self.mask]
    }
    #[inline(always)]
    fn side(self, x: L) -> usize {
        usize::from(x.at() >= self.a) + usize::from(x.at() >= self.b)
    }
}

/// `dst[p] = (t0 + t1 + t2 + t3) · m` over a run of nodes with four terms each.
#[inline(always)]
fn four_terms<const SCALED: bool, G: Gather>(
    [s0, s1, s2, s3]: [&[G::Ix]; 4],
    g: G,
    fac: &[f64; 4],
    dst: &mut [f64],
    m: f64,
) {
    let t = |x: G::Ix| g.term::<SCALED>(x, fac);
    for (((v, &x0), &x1), (&x2, &x3)) in dst.iter_mut().zip(s0).zip(s1).zip(s2.iter().zip(s3)) {
        *v = (t(x0) + t(x1) + t(x2) + t(x3)) * m;
    }
}

/// μ of a node of `degree` neighbours, as the spec writes it: 1 / (|N_n| + 1).
#[inline(always)]
fn mu(degree: usize) -> f64 {
    1.0 / (degree + 1) as f64
}

/// Layer d's new energies into `dst` (the layer's nodes): per node, the sum of its
/// terms slot by slot in the map's neighbour order, times its μ.
///
/// The first four slots are added node by node in a register (`((t0 + t1) + t2) + t3`,
/// the order of a running sum from 0, which adds 0 exactly), further slots onto the
/// stored sums. A layer's nodes are sorted by decreasing degree, so node p has more
/// than j neighbours exactly when p < `len(j)` (slot j's length): the nodes of one
/// degree are a run, and μ is one constant per run (no per-node array to read).
#[inline(always)]
fn sums<const SCALED: bool, G: Gather>(slots: &[&[G::Ix]], g: G, fac: &[f64; 4], dst: &mut [f64]) {
    let len = |j: usize| slots.get(j).map_or(0, |s| s.len());
    // Nodes with no neighbour (none in a connected layer past the target) have 0.
    dst[len(0)..].fill(0.0);
    let t = |x: G::Ix| g.term::<SCALED>(x, fac);
    let (a, b, c, d, e) = (len(0), len(1), len(2), len(3), len(4));
    let slot = |j: usize| slots.get(j).copied().unwrap_or_default();
    let (s0, s1, s2, s3) = (slot(0), slot(1), slot(2), slot(3));
    // More than four neighbours: μ once the last is added, below (× 1 is exact).
    let four = [s0, s1, s2, s3];
    four_terms::<SCALED, G>(four.map(|s| &s[..e]), g, fac, &mut dst[..e], 1.0);
    four_terms::<SCALED, G>(four.map(|s| &s[e..d]), g, fac, &mut dst[e..d], mu(4));
    let m = mu(3);
    for (((v, &x0), &x1), &x2) in dst[d..c]
        .iter_mut()
        .zip(&s0[d..c])
        .zip(&s1[d..c])
        .zip(&s2[d..c])
    {
        *v = (t(x0) + t(x1) + t(x2)) * m;
    }
    let m = mu(2);
    for ((v, &x0), &x1) in dst[c..b].iter_mut().zip(&s0[c..b]).zip(&s1[c..b]) {
        *v = (t(x0) + t(x1)) * m;
    }
    let m = mu(1);
    for (v, &x0) in dst[b..a].iter_mut().zip(&s0[b..a]) {
        *v = t(x0) * m;
    }
    for (j, slot) in slots.iter().enumerate().skip(4) {
        for (v, &x) in dst.iter_mut().zip(*slot) {
            *v += t(x);
        }
        // The nodes whose last neighbour this was.
        let m = mu(j + 1);
        for v in &mut dst[len(j + 1)..slot.len()] {
            *v *= m;
        }
    }
}

/// One layer's sums, with or without factors.
#[inline(always)]
fn layer_sums<G: Gather>(scaled: bool, slots: &[&[G::Ix]], g: G, fac: &[f64; 4], dst: &mut [f64]) {
    if scaled {
        sums::<true, G>(slots, g, fac, dst);
    } else {
        sums::<false, G>(slots, g, fac, dst);
    }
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
#[multiversion(targets("x86_64+avx2+fma", "aarch64+neon"))]
pub(super) fn update_layers(
    l: &Layers<'_>,
    prev: Previous<'_>,
    first: usize,
    next: &mut [f64],
    out: &mut [Outcome],
) -> Result<(), Overflow> {
    let Previous { g, e, stale, need } = prev;
    let base = l.layer_start[first] as usize;
    // The current layer's slots (a few; reused across layers).
    let mut narrow: Vec<&[u16]> = Vec::with_capacity(16);
    let mut wide: Vec<&[u32]> = Vec::with_capacity(16);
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
        let scaled = fac[0] != 1.0 || fac[2] != 1.0;
        if l.is_wide[d] {
            wide.clear();
            wide.extend(l.wide_slots(d));
            layer_sums(scaled, &wide, Masked::new(g, range.clone()), &fac, dst);
        } else {
            narrow.clear();
            narrow.extend(l.narrow_slots(d));
            let start = l.window[d] as usize;
            match g.get(start..).and_then(|w| w.first_chunk::<WINDOW>()) {
                Some(w) => {
                    let (a, b) = ((range.start - start) as u32, (range.end - start) as u32);
                    layer_sums(scaled, &narrow, Window { w, a, b }, &fac, dst);
                }
                None => {
                    // Fewer than WINDOW energies: the window starts at 0.
                    assert_eq!(start, 0, "a window past 0 ends at a numbered node");
                    layer_sums(scaled, &narrow, Masked::new(g, range.clone()), &fac, dst);
                }
            }
        }
        let (mut lo, hi, differs) = finish(dst, old);
        // Finite factors and energies give finite or infinite sums, never NaN.
        if !(hi > 0.0 && hi < f64::INFINITY) {
            return Err(Overflow);
        }
        let mut shift = exponent(hi);
        if shift.abs() > RESCALE {
            shift = shift.div_euclid(RESCALE) * RESCALE;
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
        // (Slices zipped, no short circuit: these run over every layer at every step,
        // serially between the parallel parts, so they are kept to vector code.)
        self.need.resize(last + 1, false);
        let c = &self.changed;
        for (((n, &below), &above), (&here, &inner)) in self.need[1..=last]
            .iter_mut()
            .zip(&c[..last])
            .zip(&c[2..last + 2])
            .zip(c[1..=last].iter().zip(&l.intra[1..=last]))
        {
            *n = below | above | (here & inner);
        }
        self.load.resize(last + 1, 0);
        let starts = l.layer_start[1..=last]
            .iter()
            .zip(&l.layer_start[2..=last + 1]);
        for ((w, &n), (&a, &b)) in self.load[1..=last]
            .iter_mut()
            .zip(&self.need[1..])
            .zip(starts)
        {
            *w = if n { b - a } else { 0 };
        }
        let work: usize = self.load[1..=last].iter().map(|&w| w as usize).sum();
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
                for &w in &self.load[first..first + out.len()] {
                    if share >= per_task {
                        break;
                    }
                    share += w as usize;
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
        for (((o, e), changed), stale) in self.outcome[1..=last]
            .iter_mut()
            .zip(&mut self.e[1..=last])
            .zip(&mut self.changed[1..=last])
            .zip(&mut self.stale[1..=last])
        {
            let o = std::mem::take(o);
            *e += o.shift;
            *changed = o.changed;
            *stale = o.stale;
        }
        std::mem::swap(&mut self.g, &mut self.next);
        self.t += 1;
        Ok(())
    }

    fn neighbors(&self, local: u32, f: &mut dyn FnMut(u32)) {
        let l = &self.layers;
        let d = l.layer_of[local as usize] as usize;
        let p = local as usize - l.layer_start[d] as usize;
        l.neighbors(d, p, f);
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
