//! Points of one group stored for nearest-neighbour scans.
//!
//! A scan is a filter and a check. The filter runs over a single-precision copy kept
//! in blocks of sixteen points, dimension-major, so one pass computes sixteen
//! distances with vector instructions (AVX2 + FMA on x86-64, NEON on aarch64, chosen
//! at run time) and reads half the memory of doubles. It computes each distance as
//! |y|² + |x|² − 2·x·y from the point's stored squared norm: one fused multiply-add
//! per coordinate. Its distances are off by at
//! most a bound E derived from the largest coordinate (see [`BlockedPoints::slack`]),
//! so every point that can be among the exact two nearest lies within 2E of the
//! filter's second best; those few candidates are then measured exactly with
//! [`squared_distance`] on the double-precision points. The answer is therefore
//! that of a plain scan with [`squared_distance`], bit for bit and ties included, on
//! every CPU.

use super::best::BestTwo;
use multiversion::multiversion;
use stragen_groups::squared_distance;

/// Points per single-precision block.
const LANES: usize = 16;

/// Scans over at least this many points are split over the rayon pool.
const PARALLEL_POINTS: usize = 4096;

/// Candidates held before the list is compacted.
const CANDIDATES: usize = 64;

/// The largest padded dimension the single-precision filter takes (its query is a
/// stack array of this many `f32`); points of more columns are scanned exactly.
pub(crate) const MAX_FILTER_DIM: usize = 64;

/// A growable set of points of dimension `dim`, ids 0, 1, 2, … in insertion order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BlockedPoints {
    dim: usize,
    len: usize,
    /// The points, contiguous, in double precision: the exact side.
    exact: Vec<f64>,
    /// Block b holds points b·LANES.. in `(1 + dim4)·LANES` values from `b·(1 + dim4)·
    /// LANES`: first the lanes' squared norms |y|² (taken in f64 from the exact point,
    /// then rounded), then value d of lane l at `(1 + d)·LANES + l`, rounded to f32, with
    /// the dimension padded with zeros to dim4, a multiple of four. Unused lanes hold
    /// zeros and a norm of +∞, whose distance is +∞.
    coarse: Vec<f32>,
    /// The largest |coordinate| ever stored (an upper bound after moves).
    max_abs: f64,
}

impl BlockedPoints {
    /// An empty set of points of dimension `dim`.
    pub fn new(dim: usize) -> BlockedPoints {
        BlockedPoints {
            dim,
            ..BlockedPoints::default()
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Dimension of the points.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// The dimension padded to a multiple of four.
    fn dim4(&self) -> usize {
        self.dim.div_ceil(4) * 4
    }

    /// Values per single-precision block: a row of norms and dim4 rows of coordinates.
    fn block_len(&self) -> usize {
        (1 + self.dim4()) * LANES
    }

    /// Every point, one after another, in double precision (`len() × dim()` values).
    pub fn values(&self) -> &[f64] {
        &self.exact
    }

    /// Point `id`.
    pub fn point(&self, id: usize) -> &[f64] {
        &self.exact[id * self.dim..(id + 1) * self.dim]
    }

    /// Removes every point.
    pub fn clear(&mut self) {
        self.len = 0;
        self.exact.clear();
        self.coarse.clear();
        self.max_abs = 0.0;
    }

    /// Appends a point; its id is the previous [`len`](Self::len).
    ///
    /// # Panics
    /// If `p` is not `dim` long.
    pub fn push(&mut self, p: &[f64]) {
        assert_eq!(p.len(), self.dim, "a point of dimension {}", self.dim);
        if self.len.is_multiple_of(LANES) {
            // Padding dimensions and unused lanes are zero, so they add nothing; an
            // unused lane's norm is +∞.
            let start = self.coarse.len();
            self.coarse.resize(start + self.block_len(), 0.0);
            self.coarse[start..start + LANES].fill(f32::INFINITY);
        }
        self.exact.extend_from_slice(p);
        self.len += 1;
        self.set(self.len - 1, p);
    }

    /// Overwrites point `id`.
    ///
    /// # Panics
    /// If `id` is out of range or `p` is not `dim` long.
    pub fn set(&mut self, id: usize, p: &[f64]) {
        assert!(id < self.len, "point {id} of {}", self.len);
        assert_eq!(p.len(), self.dim, "a point of dimension {}", self.dim);
        self.exact[id * self.dim..(id + 1) * self.dim].copy_from_slice(p);
        let base = id / LANES * self.block_len() + id % LANES;
        self.coarse[base] = squared_norm(p) as f32;
        for (d, &v) in p.iter().enumerate() {
            self.coarse[base + (1 + d) * LANES] = v as f32;
            self.max_abs = self.max_abs.max(v.abs());
        }
    }

    /// E, the bound on |single-precision filter distance − exact kernel distance|
    /// for a query whose largest |coordinate| is `query_abs`; `None` when single
    /// precision could overflow or underflow (then scans are exact scans of the
    /// doubles).
    ///
    /// The filter computes s = n̂ + ĉ + Σ_d (−2·x̂_d)·ŷ_d in f32: x̂, ŷ the coordinates
    /// rounded to f32, n̂ and ĉ the squared norms |y|² and |x|² taken in f64 and
    /// rounded. With M the largest |coordinate|, D the dimension and u = 2⁻²⁴:
    /// * the exact value of that expression differs from |x − y|² by at most
    ///   u·D·M² for each norm's rounding, 2·D·u·M²·(2 + u) for the product's rounded
    ///   coordinates, and 2·D²·2⁻⁵³·M² for the norms' f64 sums: 6.0001·u·D·M² in all,
    ///   plus that last term;
    /// * its terms' magnitudes add up to at most 4.0001·D·M², and it takes at most
    ///   D + 3 roundings (D fused multiply-adds, then adding up the accumulators)
    ///   and D more where the target has no fused multiply-add (the products, at most
    ///   2.0001·D·M² together): (4·D² + 14·D)·1.0001·u·M²;
    ///
    /// so (4·D² + 20·D)·1.0002·u·M² + 2·D²·2⁻⁵³·M² bounds the filter's error, below
    /// (4.04·D² + 20.3·D)·u·M². The double-precision kernel's own error (a difference
    /// and a square per coordinate, then D sums) is at most the same expression with
    /// u = 2⁻⁵³. One percent is added on top, which also covers f32's gradual underflow
    /// (at most 2⁻¹⁵⁰ an operation) once M ≥ 2⁻⁴⁰; below that the scan is exact.
    pub fn slack(&self, query_abs: f64) -> Option<f64> {
        let m = self.max_abs.max(query_abs);
        let d = self.dim as f64;
        let per_distance = |u: f64| (20.3 * d + 4.04 * d * d) * u * m * m;
        let e = 1.01 * (per_distance(f32::EPSILON as f64 / 2.0) + per_distance(f64::EPSILON / 2.0));
        // Squared norms and distances up to 4·D·M² must stay far inside f32's range,
        // and rounding errors far above its subnormal spacing.
        (e.is_finite() && 4.0 * d * m * m < 1e30 && m >= MIN_FILTER_ABS).then_some(e)
    }

    /// The two points nearest `x` by squared Euclidean distance (ties: lower id), on
    /// the calling thread; distances as [`squared_distance`] gives them.
    ///
    /// # Complexity
    /// O(N·dim) single-precision work plus O(dim) per candidate; no allocation.
    ///
    /// # Panics
    /// If `x` is not `dim` long.
    ///
    /// # Example
    /// ```
    /// use stragen_map::BlockedPoints;
    /// let mut points = BlockedPoints::new(2);
    /// for p in [[0.0, 0.0], [1.0, 0.0], [0.0, 2.0]] {
    ///     points.push(&p);
    /// }
    /// let near = points.two_nearest(&[0.9, 0.1]);
    /// assert_eq!((near.first, near.second), (1, 0));
    /// assert_eq!(near.first_sq, stragen_groups::squared_distance(&[1.0, 0.0], &[0.9, 0.1]));
    /// ```
    pub fn two_nearest(&self, x: &[f64]) -> BestTwo {
        self.two_nearest_near(x, &[])
    }

    /// [`two_nearest`](Self::two_nearest), split over the rayon pool when the set is
    /// large; the same answer.
    pub fn two_nearest_parallel(&self, x: &[f64]) -> BestTwo {
        self.two_nearest_parallel_near(x, &[])
    }

    /// [`two_nearest`](Self::two_nearest) given `hints`: ids of points likely to be
    /// near `x` (ids out of range are ignored). The same answer whatever the hints;
    /// good ones make it faster: the second nearest hint bounds the second nearest
    /// point from the start, so the filter takes the lanes of few blocks apart.
    ///
    /// # Example
    /// ```
    /// use stragen_map::BlockedPoints;
    /// let mut points = BlockedPoints::new(1);
    /// for v in 0..100 {
    ///     points.push(&[f64::from(v)]);
    /// }
    /// let near = points.two_nearest_near(&[41.2], &[40, 42, 7_000]);
    /// assert_eq!((near.first, near.second), (41, 42));
    /// assert_eq!(near, points.two_nearest(&[41.2]));
    /// ```
    pub fn two_nearest_near(&self, x: &[f64], hints: &[u32]) -> BestTwo {
        assert_eq!(x.len(), self.dim, "a query of dimension {}", self.dim);
        self.scan_range(x, hints, 0, self.len.div_ceil(LANES))
    }

    /// [`two_nearest_near`](Self::two_nearest_near), split over the rayon pool when
    /// the set is large; the same answer.
    pub fn two_nearest_parallel_near(&self, x: &[f64], hints: &[u32]) -> BestTwo {
        assert_eq!(x.len(), self.dim, "a query of dimension {}", self.dim);
        let blocks = self.len.div_ceil(LANES);
        if self.len < PARALLEL_POINTS || rayon::current_num_threads() < 2 {
            return self.scan_range(x, hints, 0, blocks);
        }
        let mid = blocks / 2;
        let (a, b) = rayon::join(
            || self.scan_range(x, hints, 0, mid),
            || self.scan_range(x, hints, mid, blocks),
        );
        a.merge(b)
    }

    /// The exact two nearest among blocks `lo..hi`. With two hints (of any blocks),
    /// the farther one's exact distance plus E is a ceiling on the filter's final
    /// second best: both hints' filter distances are at most that. So a lane above
    /// the ceiling plus 2E cannot be one of the exact two nearest of the whole set,
    /// the only points this range's answer must hold (the halves of a parallel scan
    /// are merged).
    fn scan_range(&self, x: &[f64], hints: &[u32], lo: usize, hi: usize) -> BestTwo {
        let (first, end) = (lo * LANES, (hi * LANES).min(self.len));
        let mut q = Query::default();
        let Some(slack) = self.coarse_query(x, &mut q) else {
            return self.exact(x, &mut (first..end));
        };
        let (dim4, block) = (self.dim4(), self.block_len());
        let known = self.exact(
            x,
            &mut hints.iter().map(|&h| h as usize).filter(|&h| h < self.len),
        );
        // `slack` is 2E; the ceiling is rounded up.
        let ceiling = (known.second_sq + slack / 2.0).next_up();
        let mut found = Candidates::new(2, end - first, slack, ceiling);
        filter(
            &self.coarse[lo * block..hi * block],
            first,
            &q.minus_2x[..dim4],
            q.norm,
            &mut found,
        );
        self.refine(x, &found, slack, first..end)
    }

    /// [`two_nearest`](Self::two_nearest) of every query, the same answers; the
    /// filter reads each block once for four queries, which makes it compute-bound
    /// rather than memory-bound on large sets. Runs on the calling thread.
    ///
    /// # Panics
    /// If a query is not `dim` long.
    pub fn two_nearest_batch(&self, xs: &[&[f64]]) -> Vec<BestTwo> {
        let blocks = self.len.div_ceil(LANES);
        let mut out = Vec::with_capacity(xs.len());
        for group in xs.chunks(GROUP) {
            for x in group {
                assert_eq!(x.len(), self.dim, "a query of dimension {}", self.dim);
            }
            out.extend(
                self.k_nearest_range(group, 2, 0, blocks)
                    .into_iter()
                    .map(|near| {
                        let mut best = BestTwo::NONE;
                        // Sorted by distance then id: offering in that order keeps it.
                        for (id, sq) in near {
                            best.offer(id, sq);
                        }
                        best
                    }),
            );
        }
        out
    }

    /// The `k` nearest points of each query (k ≤ 8), as (id, squared distance) sorted
    /// by distance then id: exactly what sorting every [`squared_distance`] would give.
    /// Four queries share each pass over the blocks; a large set is split over the
    /// rayon pool.
    ///
    /// # Panics
    /// If a query is not `dim` long, or k is 0 or above 8.
    ///
    /// # Example
    /// ```
    /// use stragen_map::BlockedPoints;
    /// let mut points = BlockedPoints::new(1);
    /// for v in [0.0, 1.0, 2.0, 3.0] {
    ///     points.push(&[v]);
    /// }
    /// let near = points.k_nearest_batch(&[&[2.2], &[-1.0]], 3);
    /// assert_eq!(near[0].iter().map(|n| n.0).collect::<Vec<_>>(), [2, 3, 1]);
    /// assert_eq!(near[1].iter().map(|n| n.0).collect::<Vec<_>>(), [0, 1, 2]);
    /// ```
    pub fn k_nearest_batch(&self, xs: &[&[f64]], k: usize) -> Vec<Vec<(u32, f64)>> {
        assert!(
            (1..=MAX_K).contains(&k),
            "between 1 and {MAX_K} nearest points"
        );
        let blocks = self.len.div_ceil(LANES);
        let mut out = Vec::with_capacity(xs.len());
        for group in xs.chunks(GROUP) {
            for x in group {
                assert_eq!(x.len(), self.dim, "a query of dimension {}", self.dim);
            }
            let found = if self.len >= PARALLEL_POINTS && rayon::current_num_threads() >= 2 {
                let mid = blocks / 2;
                let (a, b) = rayon::join(
                    || self.k_nearest_range(group, k, 0, mid),
                    || self.k_nearest_range(group, k, mid, blocks),
                );
                a.into_iter()
                    .zip(b)
                    .map(|(mut a, b)| {
                        a.extend(b);
                        sort_nearest(&mut a, k);
                        a
                    })
                    .collect()
            } else {
                self.k_nearest_range(group, k, 0, blocks)
            };
            out.extend(found);
        }
        out
    }

    /// The k nearest of up to [`GROUP`] queries among blocks `lo..hi`.
    fn k_nearest_range(
        &self,
        group: &[&[f64]],
        k: usize,
        lo: usize,
        hi: usize,
    ) -> Vec<Vec<(u32, f64)>> {
        let (first, end) = (lo * LANES, (hi * LANES).min(self.len));
        let exact_all = |x: &[f64]| {
            let mut all: Vec<(u32, f64)> = (first..end)
                .map(|i| (i as u32, squared_distance(self.point(i), x)))
                .collect();
            sort_nearest(&mut all, k);
            all
        };
        // Short groups repeat their last query; its extra answers are dropped.
        let mut queries = [Query::default(); GROUP];
        let mut slack = 0.0f64;
        for (g, q) in queries.iter_mut().enumerate() {
            match self.coarse_query(group[g.min(group.len() - 1)], q) {
                Some(e) => slack = slack.max(e),
                None => return group.iter().map(|x| exact_all(x)).collect(),
            }
        }
        let block = self.block_len();
        let mut found: [Candidates; GROUP] =
            std::array::from_fn(|_| Candidates::new(k, end - first, slack, f64::INFINITY));
        filter_group(
            &self.coarse[lo * block..hi * block],
            first,
            self.dim4(),
            &queries,
            &mut found,
        );
        group
            .iter()
            .zip(&found)
            .map(|(x, f)| {
                if f.overflowed {
                    return exact_all(x);
                }
                let bound = f.limit() + slack;
                let mut near: Vec<(u32, f64)> = f
                    .iter()
                    .filter(|&(i, a)| f64::from(a) <= bound && (i as usize) < end)
                    .map(|(i, _)| (i, squared_distance(self.point(i as usize), x)))
                    .collect();
                sort_nearest(&mut near, k);
                near
            })
            .collect()
    }

    /// Writes the query as the filter takes it into `q`, a [`Query::default`] (whose
    /// padding stays zero), and returns 2E; `None` where the filter cannot be trusted
    /// (then the scan is exact).
    fn coarse_query(&self, x: &[f64], q: &mut Query) -> Option<f64> {
        if self.dim4() > MAX_FILTER_DIM {
            return None;
        }
        let mut query_abs = 0.0f64;
        for (f, &v) in q.minus_2x[..self.dim].iter_mut().zip(x) {
            // A plain maximum (NaN is never above it), not f64::max's NaN handling.
            let a = v.abs();
            query_abs = if a > query_abs { a } else { query_abs };
            // Doubling is exact.
            *f = -2.0 * (v as f32);
        }
        q.norm = squared_norm(x) as f32;
        Some(2.0 * self.slack(query_abs)?)
    }

    /// Exact two nearest among `ids`.
    fn exact(&self, x: &[f64], ids: &mut dyn Iterator<Item = usize>) -> BestTwo {
        let mut best = BestTwo::NONE;
        for i in ids {
            best.offer(i as u32, squared_distance(self.point(i), x));
        }
        best
    }

    /// The filter's candidates among ids `range` measured exactly (every point of a
    /// small range whose candidates overflowed).
    fn refine(
        &self,
        x: &[f64],
        found: &Candidates,
        slack: f64,
        range: std::ops::Range<usize>,
    ) -> BestTwo {
        if found.overflowed {
            return self.exact(x, &mut range.clone());
        }
        let bound = found.limit() + slack;
        self.exact(
            x,
            &mut found
                .iter()
                .filter(|&(i, a)| f64::from(a) <= bound && (i as usize) < range.end)
                .map(|(i, _)| i as usize),
        )
    }
}

/// The smallest largest |coordinate| the filter takes (2⁻⁴⁰): above it, f32's
/// subnormal rounding is far inside the slack's margin.
const MIN_FILTER_ABS: f64 = 1.0 / (1u64 << 40) as f64;

/// A query as the filter takes it: −2·x rounded to f32 (padded with zeros) and |x|²
/// taken in f64 then rounded.
#[derive(Clone, Copy, Debug)]
struct Query {
    minus_2x: [f32; MAX_FILTER_DIM],
    norm: f32,
}

impl Default for Query {
    fn default() -> Query {
        Query {
            minus_2x: [0.0; MAX_FILTER_DIM],
            norm: 0.0,
        }
    }
}

/// Σ v², in f64, in order: the points' and the queries' squared norms.
fn squared_norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum()
}

/// Sorts by squared distance then id and keeps the first k.
fn sort_nearest(near: &mut Vec<(u32, f64)>, k: usize) {
    near.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    near.truncate(k);
}

/// The smallest of a block's filter distances (none is NaN), as a tree of lane-wise
/// minima, which the compiler vectorizes (a running minimum would be one long chain).
#[inline(always)]
fn lowest(sq: &[f32; LANES]) -> f32 {
    let min = |a: f32, b: f32| if a < b { a } else { b };
    let m8: [f32; 8] = std::array::from_fn(|l| min(sq[l], sq[l + 8]));
    let m4: [f32; 4] = std::array::from_fn(|l| min(m8[l], m8[l + 4]));
    min(min(m4[0], m4[2]), min(m4[1], m4[3]))
}

/// The filter's candidates: points whose single-precision distance was within the
/// slack of the running second best when they were seen, in increasing id order.
struct Candidates {
    ids: [u32; CANDIDATES],
    approx: [f32; CANDIDATES],
    len: usize,
    /// How many nearest points are wanted (1..=MAX_K).
    k: usize,
    /// The running k smallest filter distances, ascending (∞ where fewer seen).
    best: [f64; MAX_K],
    /// A bound known beforehand on the final k-th best (∞ if none).
    ceiling: f64,
    /// The scan's slack (see [`BlockedPoints::slack`]).
    slack: f64,
    /// The least of the k-th best and the ceiling, plus the slack, rounded up to f32:
    /// no lane at or below the f64 bound is above it. Kept with `best`.
    bound32: f32,
    /// Where candidates go once the inline list is full of live ones (rare: many
    /// points within the slack of the k-th best); allocated only then.
    spill: Vec<(u32, f32)>,
    /// On a range of at most `SPILL_MIN` points a full list gives up instead: measuring
    /// them all exactly costs less than a spill.
    small: bool,
    overflowed: bool,
}

/// Ranges from this many points spill candidates rather than rescan.
const SPILL_MIN: usize = 2048;

/// The most nearest points one scan can return.
pub(crate) const MAX_K: usize = 8;

impl Candidates {
    fn new(k: usize, points: usize, slack: f64, ceiling: f64) -> Candidates {
        assert!(
            (1..=MAX_K).contains(&k),
            "between 1 and {MAX_K} nearest points"
        );
        Candidates {
            ids: [0; CANDIDATES],
            approx: [0.0; CANDIDATES],
            len: 0,
            k,
            best: [f64::INFINITY; MAX_K],
            ceiling,
            slack,
            bound32: Candidates::bound32(ceiling, slack),
            spill: Vec::new(),
            small: points < SPILL_MIN,
            overflowed: false,
        }
    }

    /// The k-th smallest filter distance so far.
    #[inline(always)]
    fn kth(&self) -> f64 {
        self.best[self.k - 1]
    }

    /// The least of the k-th best so far and the ceiling: a lane more than the slack
    /// above it is no candidate.
    #[inline(always)]
    fn limit(&self) -> f64 {
        self.kth().min(self.ceiling)
    }

    /// `kth + slack` rounded up to f32.
    fn bound32(kth: f64, slack: f64) -> f32 {
        let bound = kth + slack;
        let b32 = bound as f32;
        if f64::from(b32) < bound {
            b32.next_up()
        } else {
            b32
        }
    }

    /// Offers one block's filter distances, lanes from id `id0` on.
    #[inline(always)]
    fn consider(&mut self, sq: &[f32; LANES], id0: usize) {
        // Most blocks hold no candidate: their minimum against the bound, rounded up to
        // f32 so that no lane within the f64 bound is missed, settles them.
        if lowest(sq) > self.bound32 {
            return;
        }
        self.consider_lanes(*sq, id0);
    }

    /// The lanes of a block with some lane within the bound. Apart (and given the
    /// distances by value) so that the filter keeps them in registers and stores them
    /// only for the blocks that come here.
    #[inline(never)]
    fn consider_lanes(&mut self, sq: [f32; LANES], id0: usize) {
        let (b32, slack) = (self.bound32, self.slack);
        // One bit a lane, by the same operation in every lane (vector compares).
        let bits: [u32; LANES] = std::array::from_fn(|l| if sq[l] <= b32 { 1 << l } else { 0 });
        let mut mask = bits.iter().fold(0, |m, b| m | b);
        while mask != 0 {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if f64::from(sq[l]) <= self.limit() + slack {
                self.push((id0 + l) as u32, sq[l]);
            }
        }
    }

    #[inline]
    fn push(&mut self, id: u32, a: f32) {
        let slack = self.slack;
        let a64 = f64::from(a);
        if a64 < self.kth() {
            // Insert into the k smallest, keeping them sorted.
            let mut i = self.k - 1;
            while i > 0 && self.best[i - 1] > a64 {
                self.best[i] = self.best[i - 1];
                i -= 1;
            }
            self.best[i] = a64;
            self.bound32 = Candidates::bound32(self.limit(), slack);
        }
        if self.overflowed {
            return;
        }
        if !self.spill.is_empty() {
            // Once spilling, keep to the spill so that ids stay in increasing order.
            if self.spill.len().is_power_of_two() {
                let bound = self.limit() + slack;
                self.spill.retain(|&(_, a)| f64::from(a) <= bound);
            }
            self.spill.push((id, a));
            return;
        }
        if self.len == CANDIDATES {
            // Drop those the k-th best has since left behind.
            let bound = self.limit() + slack;
            let mut kept = 0;
            for k in 0..self.len {
                if f64::from(self.approx[k]) <= bound {
                    (self.ids[kept], self.approx[kept]) = (self.ids[k], self.approx[k]);
                    kept += 1;
                }
            }
            self.len = kept;
            if kept == CANDIDATES {
                if self.small {
                    self.overflowed = true;
                } else {
                    self.spill.push((id, a));
                }
                return;
            }
        }
        self.ids[self.len] = id;
        self.approx[self.len] = a;
        self.len += 1;
    }

    /// Every candidate, in increasing id order.
    fn iter(&self) -> impl Iterator<Item = (u32, f32)> + '_ {
        self.ids[..self.len]
            .iter()
            .copied()
            .zip(self.approx[..self.len].iter().copied())
            .chain(self.spill.iter().copied())
    }
}

/// The single-precision pass over whole blocks; `first` is the id of the first lane.
/// Each lane's distance is its norm, plus `norm` (|x|²), plus Σ_d `minus_2x[d]`·y_d.
///
/// Written over fixed-width rows so that LLVM vectorizes across the sixteen lanes
/// (AVX-512 measured no faster than AVX2 here).
#[multiversion(targets("x86_64+avx2+fma", "aarch64+neon"))]
fn filter(data: &[f32], first: usize, minus_2x: &[f32], norm: f32, found: &mut Candidates) {
    // `minus_2x` and the blocks have the padded dimension, a multiple of four.
    // Fused multiply-adds where the clone has them (a software fma elsewhere would be
    // slow); the filter's error bound holds either way.
    let fma = multiversion::target::target_cfg_f!(target_feature = "fma");
    for (b, block) in data.chunks_exact((1 + minus_2x.len()) * LANES).enumerate() {
        let (norms, rows) = block.split_at(LANES);
        let norms: &[f32; LANES] = norms.try_into().expect("a row of LANES");
        // Two accumulators: enough independent chains (four vectors of eight lanes),
        // and a block end LLVM keeps in registers (with four it spilled them).
        let (mut a0, mut a1) = (*norms, [norm; LANES]);
        for (rows, q) in rows.chunks_exact(4 * LANES).zip(minus_2x.chunks_exact(4)) {
            let row = |k: usize| -> &[f32; LANES] {
                rows[k * LANES..(k + 1) * LANES]
                    .try_into()
                    .expect("a row of LANES")
            };
            let (r0, r1, r2, r3) = (row(0), row(1), row(2), row(3));
            let (q0, q1, q2, q3) = (q[0], q[1], q[2], q[3]);
            for l in 0..LANES {
                if fma {
                    a0[l] = q0.mul_add(r0[l], a0[l]);
                    a1[l] = q1.mul_add(r1[l], a1[l]);
                    a0[l] = q2.mul_add(r2[l], a0[l]);
                    a1[l] = q3.mul_add(r3[l], a1[l]);
                } else {
                    a0[l] += q0 * r0[l];
                    a1[l] += q1 * r1[l];
                    a0[l] += q2 * r2[l];
                    a1[l] += q3 * r3[l];
                }
            }
        }
        let sq: [f32; LANES] = std::array::from_fn(|l| a0[l] + a1[l]);
        found.consider(&sq, first + b * LANES);
    }
}

/// Queries filtered together by [`BlockedPoints::two_nearest_batch`]: each block is read
/// once for all of them.
const GROUP: usize = 4;

/// [`filter`] for [`GROUP`] queries at once, in one accumulator a query (its norm and
/// the lane's added first: one rounding, then one a coordinate).
#[multiversion(targets("x86_64+avx2+fma", "aarch64+neon"))]
fn filter_group(
    data: &[f32],
    first: usize,
    dim4: usize,
    queries: &[Query; GROUP],
    found: &mut [Candidates; GROUP],
) {
    let fma = multiversion::target::target_cfg_f!(target_feature = "fma");
    for (b, block) in data.chunks_exact((1 + dim4) * LANES).enumerate() {
        let (norms, rows) = block.split_at(LANES);
        let norms: &[f32; LANES] = norms.try_into().expect("a row of LANES");
        let mut acc: [[f32; LANES]; GROUP] =
            std::array::from_fn(|g| std::array::from_fn(|l| norms[l] + queries[g].norm));
        for (d, row) in rows.chunks_exact(LANES).enumerate() {
            let row: &[f32; LANES] = row.try_into().expect("a row of LANES");
            for (a, query) in acc.iter_mut().zip(queries) {
                let qd = query.minus_2x[d % MAX_FILTER_DIM];
                for l in 0..LANES {
                    a[l] = if fma {
                        qd.mul_add(row[l], a[l])
                    } else {
                        a[l] + qd * row[l]
                    };
                }
            }
        }
        for (f, sq) in found.iter_mut().zip(&acc) {
            f.consider(sq, first + b * LANES);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use stragen_groups::squared_distance;

    /// Seeded values in [0, 1): multiples of 1/steps (ties galore), or any with 0.
    fn sampler(seed: u64, steps: u32) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = (s >> 11) as f64 / (1u64 << 53) as f64;
            if steps == 0 {
                v
            } else {
                (v * f64::from(steps)).floor() / f64::from(steps)
            }
        }
    }

    /// The points in a [`BlockedPoints`] of dimension `dim`.
    fn filled(dim: usize, points: &[Vec<f64>]) -> BlockedPoints {
        let mut blocked = BlockedPoints::new(dim);
        for p in points {
            blocked.push(p);
        }
        blocked
    }

    fn two_threads() -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
    }

    fn reference(points: &[Vec<f64>], x: &[f64]) -> BestTwo {
        let mut best = BestTwo::NONE;
        for (i, p) in points.iter().enumerate() {
            best.offer(i as u32, squared_distance(p, x));
        }
        best
    }

    proptest! {
        /// Same ids and bit-identical distances as the plain kernel, every dimension
        /// (whole quads and tails), every count (partial blocks), ties included.
        #[test]
        fn agrees_with_the_plain_kernel(
            dim in 1usize..20,
            n in 2usize..70,
            seed in any::<u64>(),
            coarse in any::<bool>(),
        ) {
            // Coarse values make ties common.
            let mut next = sampler(seed, if coarse { 4 } else { 0 });
            let points: Vec<Vec<f64>> = (0..n).map(|_| (0..dim).map(|_| next()).collect()).collect();
            let blocked = filled(dim, &points);
            for _ in 0..8 {
                let x: Vec<f64> = (0..dim).map(|_| next()).collect();
                let expected = reference(&points, &x);
                let got = blocked.two_nearest(&x);
                prop_assert_eq!(got, expected);
                prop_assert_eq!(got.first_sq.to_bits(), expected.first_sq.to_bits());
            }
        }
    }

    /// The filter's distance of every point to `x`, by the filter itself (a bound of +∞
    /// makes every lane a candidate); at most 48 points.
    fn filter_distances(points: &BlockedPoints, x: &[f64]) -> (Vec<f32>, [Vec<f32>; GROUP]) {
        assert!(points.len() <= 48);
        let mut q = Query::default();
        points.coarse_query(x, &mut q).expect("a filtered query");
        let mut found = Candidates::new(1, points.len(), f64::INFINITY, f64::INFINITY);
        filter(
            &points.coarse,
            0,
            &q.minus_2x[..points.dim4()],
            q.norm,
            &mut found,
        );
        let single = found.iter().take(points.len()).map(|(_, a)| a).collect();
        let mut group: [Candidates; GROUP] =
            std::array::from_fn(|_| Candidates::new(1, points.len(), f64::INFINITY, f64::INFINITY));
        filter_group(&points.coarse, 0, points.dim4(), &[q; GROUP], &mut group);
        let grouped = group.map(|f| f.iter().take(points.len()).map(|(_, a)| a).collect());
        (single, grouped)
    }

    proptest! {
        /// Every filter distance, single or grouped, is within E of the exact kernel's:
        /// coordinates of either sign and any scale from 2⁻⁴⁰ to 2⁴⁰ times the unit,
        /// points near the query (where the three-term form cancels most), and points
        /// at ±M.
        #[test]
        fn filter_distances_are_within_the_bound(
            dim in 1usize..24,
            n in 1usize..=48,
            scale in -40i32..=40,
            near in any::<bool>(),
            seed in any::<u64>(),
        ) {
            let mut next = sampler(seed, 0);
            let unit = 2f64.powi(scale);
            // The query's first coordinate is ±M, so that M is the scale.
            let x: Vec<f64> = (0..dim)
                .map(|d| if d == 0 { unit.copysign(next() - 0.5) } else { (2.0 * next() - 1.0) * unit })
                .collect();
            let points: Vec<Vec<f64>> = (0..n)
                .map(|i| {
                    (0..dim)
                        .map(|d| match (near, i % 3) {
                            (true, 0) => x[d] * (1.0 + 1e-7 * (next() - 0.5)),
                            (_, 1) => if next() < 0.5 { -unit } else { unit },
                            _ => (2.0 * next() - 1.0) * unit,
                        })
                        .collect()
                })
                .collect();
            let blocked = filled(dim, &points);
            let query_abs = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let e = blocked.slack(query_abs).expect("a filtered scale");
            let (single, grouped) = filter_distances(&blocked, &x);
            for dists in std::iter::once(&single).chain(&grouped) {
                prop_assert_eq!(dists.len(), n);
                for (p, &s) in points.iter().zip(dists) {
                    let k = squared_distance(p, &x);
                    prop_assert!((f64::from(s) - k).abs() <= e, "{} against {} (E = {})", s, k, e);
                }
            }
        }
    }

    /// Coordinates below 2⁻⁴⁰ (f32 would round them in its subnormal range) and the
    /// origin: exact scans, the plain kernel's answers.
    #[test]
    fn tiny_coordinates_are_scanned_exactly() {
        for unit in [0.0, 1e-13, 1e-20, 1e-40, 1e-300] {
            let points: Vec<Vec<f64>> = (0..40)
                .map(|i| vec![unit * f64::from(i % 7), -unit * f64::from(i % 5)])
                .collect();
            let blocked = filled(2, &points);
            assert!(blocked.slack(0.0).is_none(), "{unit}");
            let x = [unit * 2.6, unit];
            assert_eq!(blocked.two_nearest(&x), reference(&points, &x), "{unit}");
        }
    }

    proptest! {
        /// Hints change nothing but the speed: any ids (duplicates, out of range, far
        /// from the query, none), single and parallel scans, ties included.
        #[test]
        fn hints_do_not_change_the_answer(
            n in 2usize..400,
            hints in proptest::collection::vec(0u32..500, 0..4),
            seed in any::<u64>(),
            coarse in any::<bool>(),
        ) {
            let mut next = sampler(seed, if coarse { 4 } else { 0 });
            let points: Vec<Vec<f64>> = (0..n).map(|_| (0..7).map(|_| next()).collect()).collect();
            let blocked = filled(7, &points);
            for _ in 0..4 {
                let x: Vec<f64> = (0..7).map(|_| next()).collect();
                let expected = reference(&points, &x);
                prop_assert_eq!(blocked.two_nearest_near(&x, &hints), expected);
                prop_assert_eq!(blocked.two_nearest_parallel_near(&x, &hints), expected);
                // The nearest two as hints, the best case.
                let best = [expected.first, expected.second];
                prop_assert_eq!(blocked.two_nearest_near(&x, &best), expected);
            }
        }
    }

    /// A parallel scan whose hints both lie in one half: the other half's answer is
    /// cut short by them, and the merge is still exact.
    #[test]
    fn hints_in_one_half_of_a_parallel_scan() {
        let dim = 15;
        let n = 3 * PARALLEL_POINTS;
        let mut next = sampler(17, 8);
        let points: Vec<Vec<f64>> = (0..n).map(|_| (0..dim).map(|_| next()).collect()).collect();
        let blocked = filled(dim, &points);
        let pool = two_threads();
        for round in 0..20u32 {
            let x: Vec<f64> = (0..dim).map(|_| next()).collect();
            let expected = reference(&points, &x);
            for hints in [
                [0, 1],
                [n as u32 - 1, n as u32 - 2],
                [expected.first, round],
            ] {
                let got = pool.install(|| blocked.two_nearest_parallel_near(&x, &hints));
                assert_eq!(got, expected, "hints {hints:?}");
            }
        }
    }

    /// Around and above the filter's largest dimension (the scan is then exact all
    /// through): the plain kernel's answers, single and batched.
    #[test]
    fn dimensions_around_the_filter_limit() {
        for dim in [
            MAX_FILTER_DIM - 1,
            MAX_FILTER_DIM,
            MAX_FILTER_DIM + 1,
            MAX_FILTER_DIM + 6,
            2 * MAX_FILTER_DIM,
        ] {
            let mut next = sampler(dim as u64, 4);
            let points: Vec<Vec<f64>> = (0..150)
                .map(|_| (0..dim).map(|_| next()).collect())
                .collect();
            let blocked = filled(dim, &points);
            let xs: Vec<Vec<f64>> = (0..9).map(|_| (0..dim).map(|_| next()).collect()).collect();
            let refs: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let batch = blocked.two_nearest_batch(&refs);
            for (x, b) in xs.iter().zip(&batch) {
                let expected = reference(&points, x);
                assert_eq!(blocked.two_nearest(x), expected, "dim {dim}");
                assert_eq!(*b, expected, "dim {dim}, batched");
            }
        }
    }

    proptest! {
        /// The batched scan answers every query as the single one does.
        #[test]
        fn batches_agree_with_single_queries(n in 2usize..300, queries in 1usize..11, seed in any::<u64>()) {
            let mut next = sampler(seed, 16);
            let mut blocked = BlockedPoints::new(15);
            for _ in 0..n {
                let p: Vec<f64> = (0..15).map(|_| next()).collect();
                blocked.push(&p);
            }
            let xs: Vec<Vec<f64>> = (0..queries).map(|_| (0..15).map(|_| next()).collect()).collect();
            let refs: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let batch = blocked.two_nearest_batch(&refs);
            prop_assert_eq!(batch.len(), queries);
            for (x, got) in xs.iter().zip(&batch) {
                prop_assert_eq!(*got, blocked.two_nearest(x));
            }
        }
    }

    proptest! {
        /// k nearest, batched and split, against sorting every exact distance.
        #[test]
        fn k_nearest_agrees_with_sorting(n in 1usize..200, queries in 1usize..7, k in 1usize..=MAX_K, seed in any::<u64>()) {
            let mut next = sampler(seed, 8);
            let mut blocked = BlockedPoints::new(5);
            let mut points = Vec::new();
            for _ in 0..n {
                let p: Vec<f64> = (0..5).map(|_| next()).collect();
                blocked.push(&p);
                points.push(p);
            }
            let xs: Vec<Vec<f64>> = (0..queries).map(|_| (0..5).map(|_| next()).collect()).collect();
            let refs: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
            let got = blocked.k_nearest_batch(&refs, k);
            for (x, near) in xs.iter().zip(&got) {
                let mut all: Vec<(u32, f64)> = points.iter().enumerate().map(|(i, p)| (i as u32, squared_distance(p, x))).collect();
                sort_nearest(&mut all, k);
                prop_assert_eq!(near, &all);
            }
        }
    }

    #[test]
    fn large_k_nearest_batches_split_over_threads() {
        let mut next = sampler(5, 8);
        let mut blocked = BlockedPoints::new(15);
        let mut points = Vec::new();
        for _ in 0..2 * PARALLEL_POINTS + 3 {
            let p: Vec<f64> = (0..15).map(|_| next()).collect();
            blocked.push(&p);
            points.push(p);
        }
        let xs: Vec<Vec<f64>> = (0..6).map(|_| (0..15).map(|_| next()).collect()).collect();
        let refs: Vec<&[f64]> = xs.iter().map(Vec::as_slice).collect();
        let pool = two_threads();
        let got = pool.install(|| blocked.k_nearest_batch(&refs, 5));
        for (x, near) in xs.iter().zip(&got) {
            let mut all: Vec<(u32, f64)> = points
                .iter()
                .enumerate()
                .map(|(i, p)| (i as u32, squared_distance(p, x)))
                .collect();
            sort_nearest(&mut all, 5);
            assert_eq!(near, &all);
        }
    }

    #[test]
    fn many_equal_points_spill_the_candidates_and_stay_exact() {
        let mut blocked = BlockedPoints::new(3);
        let mut points = Vec::new();
        for i in 0..3 * CANDIDATES {
            // All at one distance from the query but the last two, which are nearer.
            let p = if i >= 3 * CANDIDATES - 2 {
                vec![0.1, 0.0, 0.0]
            } else {
                vec![1.0, 0.0, 0.0]
            };
            blocked.push(&p);
            points.push(p);
        }
        let x = [0.0, 0.0, 0.0];
        assert_eq!(blocked.two_nearest(&x), reference(&points, &x));
        // A large set spills instead of rescanning: same answers.
        let mut large = BlockedPoints::new(3);
        let mut large_points = Vec::new();
        for i in 0..2 * SPILL_MIN {
            let p = if i % 997 == 5 {
                vec![0.1, 0.0, 0.0]
            } else {
                vec![1.0, 0.0, 0.0]
            };
            large.push(&p);
            large_points.push(p);
        }
        assert_eq!(large.two_nearest(&x), reference(&large_points, &x));
        let got = large.k_nearest_batch(&[&x, &[0.9, 0.0, 0.0]], 3);
        assert_eq!(
            got[0].iter().map(|n| n.0).collect::<Vec<_>>(),
            [5, 1002, 1999]
        );
        assert_eq!(got[1].iter().map(|n| n.0).collect::<Vec<_>>(), [0, 1, 2]);
        // Only equal points: the two lowest ids.
        let mut same = BlockedPoints::new(3);
        for _ in 0..2 * CANDIDATES {
            same.push(&[0.5, 0.5, 0.5]);
        }
        let t = same.two_nearest(&x);
        assert_eq!((t.first, t.second), (0, 1));
    }

    #[test]
    fn huge_coordinates_fall_back_to_the_exact_scan() {
        let points: Vec<Vec<f64>> = (0..40).map(|i| vec![1e20 * f64::from(i), -3e19]).collect();
        let blocked = filled(2, &points);
        assert!(blocked.slack(0.0).is_none());
        let x = [2.6e21, 0.0];
        assert_eq!(blocked.two_nearest(&x), reference(&points, &x));
        // Ordinary coordinates give a small bound.
        let mut unit = BlockedPoints::new(15);
        unit.push(&[1.0; 15]);
        let e = unit.slack(1.0).unwrap();
        assert!(e > 0.0 && e < 1e-4, "{e}");
    }

    #[test]
    fn parallel_scan_and_moved_points_agree() {
        let dim = 15;
        let n = 3 * PARALLEL_POINTS + 5;
        let mut next = sampler(9, 8);
        let mut points: Vec<Vec<f64>> =
            (0..n).map(|_| (0..dim).map(|_| next()).collect()).collect();
        let mut blocked = filled(dim, &points);
        let pool = two_threads();
        for round in 0..20 {
            let x: Vec<f64> = (0..dim).map(|_| next()).collect();
            let expected = reference(&points, &x);
            assert_eq!(blocked.two_nearest(&x), expected);
            assert_eq!(pool.install(|| blocked.two_nearest_parallel(&x)), expected);
            // Move a point onto the query: it becomes the nearest.
            let id = (round * 977) % n;
            points[id] = x.clone();
            blocked.set(id, &x);
            assert_eq!(blocked.two_nearest(&x).first_sq, 0.0);
        }
        assert_eq!(blocked.len(), n);
    }
}
