//! Straight segments against the known set, decided exactly (spec section 13): the
//! segment is cut into the cells of the η-Voronoi partition it crosses (where the
//! best-matching node stays the same), and in each cell the points known are those within
//! the threshold of that node on every subgroup of ζ — one closed interval of the
//! segment's parameter per subgroup, in closed form. No sampling: a point between two
//! samples cannot escape.
//!
//! The cells are found with the map's own best-matching search. A Voronoi cell is convex,
//! so the segment meets it in one interval; its end is where another node becomes as near
//! as the cell's, found by following the node nearest at the end of the remaining segment
//! and at each crossing point until the crossing is the cell's own boundary.
//!
//! Round-off: the thresholds are taken a relative [`SAFETY`] smaller when deciding what
//! is known, so a segment called known never has a point beyond the threshold as the
//! state test computes it (a hair of the known set is given up at its boundary).

use crate::known::Known;
use crate::{NodeId, store::Search};

/// The relative margin taken off each threshold when a segment is decided.
pub const SAFETY: f64 = 1e-9;

/// More crossings than this in one segment is round-off going in circles (a segment
/// through a point where many cells meet): the rest of the segment counts as unknown.
const MAX_CROSSINGS: usize = 1 << 16;

/// How a straight segment lies against the known set ([`Known::cover_normalized`]).
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentCover {
    /// The fraction of the segment outside the known set (of its parameter, so of its
    /// length on any group): 0 for a known segment.
    pub unknown: f64,
    /// Where the segment first leaves the known set (fraction from its first end).
    pub first_unknown: Option<f64>,
    /// The largest distance-to-threshold ratio along the segment, over ζ's subgroups,
    /// to the best-matching node (at most 1 on a known segment).
    pub worst: f64,
    /// Where that is (fraction from the first end).
    pub worst_at: f64,
    /// The Voronoi cells crossed.
    pub cells: usize,
    /// The segment's length on ζ, normalized units.
    pub zeta_length: f64,
}

impl SegmentCover {
    /// Whether every point of the segment is known.
    pub fn is_known(&self) -> bool {
        self.first_unknown.is_none()
    }

    /// The length of the segment outside the known set, normalized units on ζ.
    pub fn unknown_length(&self) -> f64 {
        self.unknown * self.zeta_length
    }
}

impl Known<'_> {
    /// How the straight segment between two normalized vectors lies against the known
    /// set, decided exactly cell by cell ([`SegmentCover`]). With `stop_at_unknown`, the
    /// walk ends at the first unknown point (then `unknown`, `worst` cover only the part
    /// walked): what a yes-or-no test needs.
    ///
    /// # Complexity
    /// About two best-matching searches per cell crossed.
    ///
    /// # Panics
    /// If `a` or `b` is not `D` long or the map has fewer than two nodes.
    pub fn cover_normalized(
        &mut self,
        a: &[f64],
        b: &[f64],
        stop_at_unknown: bool,
    ) -> SegmentCover {
        let dim = self.map().layout().dim();
        assert!(a.len() == dim && b.len() == dim, "whole normalized vectors");
        let mut cover = SegmentCover {
            unknown: 0.0,
            first_unknown: None,
            worst: 0.0,
            worst_at: 0.0,
            cells: 0,
            zeta_length: self
                .zeta_ranges()
                .iter()
                .map(|r| stragen_groups::squared_distance(&a[r.clone()], &b[r.clone()]))
                .sum::<f64>()
                .sqrt(),
        };
        if !a.iter().chain(b).all(|v| v.is_finite()) {
            cover.unknown = 1.0;
            cover.first_unknown = Some(0.0);
            cover.worst = f64::INFINITY;
            return cover;
        }
        let eta = self.eta_range();
        let map = self.map();
        let mut x = vec![0.0; eta.len()];
        let point = |t: f64, x: &mut [f64]| {
            for ((o, &p), &q) in x.iter_mut().zip(&a[eta.clone()]).zip(&b[eta.clone()]) {
                *o = p + t * (q - p);
            }
        };
        let nearest = |x: &[f64]| map.store.best_two(x, Search::Auto);
        let sq_eta = |t: f64, n: u32| {
            let w = &map.weight(NodeId(n))[eta.clone()];
            a[eta.clone()]
                .iter()
                .zip(&b[eta.clone()])
                .zip(w)
                .map(|((&p, &q), &w)| {
                    let d = p + t * (q - p) - w;
                    d * d
                })
                .sum::<f64>()
        };
        point(0.0, &mut x);
        let mut n = nearest(&x).first;
        let mut s = 0.0;
        let mut crossings = 0;
        loop {
            // The end e of n's cell along [s, 1], and the node m beyond it.
            point(1.0, &mut x);
            let mut m = nearest(&x).first;
            let mut u = 1.0;
            let e = if m == n {
                1.0
            } else {
                loop {
                    crossings += 1;
                    if crossings > MAX_CROSSINGS {
                        cover.unknown += 1.0 - s;
                        cover.first_unknown.get_or_insert(s);
                        return cover;
                    }
                    // |x(t) − w_m|² − |x(t) − w_n|² is affine in t: zero at the crossing.
                    let (g0, g1) = (
                        sq_eta(0.0, m) - sq_eta(0.0, n),
                        sq_eta(1.0, m) - sq_eta(1.0, n),
                    );
                    let slope = g1 - g0;
                    // m nearer at u and not gaining along the segment: it was as near at
                    // s already (a tie, or round-off), so n's cell ends where it begins.
                    let t = if slope < 0.0 {
                        (-g0 / slope).clamp(s, u)
                    } else {
                        s
                    };
                    point(t, &mut x);
                    let p = nearest(&x).first;
                    if p == n
                        || p == m
                        || sq_eta(t, p) >= sq_eta(t, n).min(sq_eta(t, m)) * (1.0 - 1e-12)
                    {
                        break t;
                    }
                    (m, u) = (p, t);
                }
            };
            cover.cells += 1;
            self.cell(a, b, n, s, e, &mut cover);
            if e >= 1.0 || (stop_at_unknown && cover.first_unknown.is_some()) {
                return cover;
            }
            (n, s) = (m, e);
        }
    }

    /// The known part of the cell `[s, e]` of node `n` on the segment `a`–`b`: the
    /// intersection of one interval per subgroup of ζ (where the squared distance, a
    /// quadratic in the parameter, is within the threshold's square).
    fn cell(&self, a: &[f64], b: &[f64], n: u32, s: f64, e: f64, cover: &mut SegmentCover) {
        if e <= s {
            // A point where cells meet: judged in the cell before.
            return;
        }
        let w = self.map().weight(NodeId(n));
        let (mut lo, mut hi) = (s, e);
        for (range, &t) in self.zeta_ranges().iter().zip(self.thresholds()) {
            let r = t * (1.0 - SAFETY);
            // |p + τq|² = A τ² + 2B τ + C with p = a − w, q = b − a.
            let (mut qa, mut qb, mut qc) = (0.0, 0.0, 0.0);
            for i in range.clone() {
                let (p, q) = (a[i] - w[i], b[i] - a[i]);
                qa += q * q;
                qb += p * q;
                qc += p * p;
            }
            let ratio = |tau: f64| (qa * tau * tau + 2.0 * qb * tau + qc).max(0.0).sqrt() / t;
            // The largest ratio on [s, e] is at an end (a convex function).
            for tau in [s, e] {
                let v = ratio(tau);
                if v > cover.worst {
                    (cover.worst, cover.worst_at) = (v, tau);
                }
            }
            let c = qc - r * r;
            if qa <= 0.0 {
                if c > 0.0 {
                    (lo, hi) = (e, s);
                }
                continue;
            }
            let disc = qb * qb - qa * c;
            if disc < 0.0 {
                (lo, hi) = (e, s);
                continue;
            }
            let root = disc.sqrt();
            lo = lo.max((-qb - root) / qa);
            hi = hi.min((-qb + root) / qa);
        }
        let known = (hi - lo).max(0.0);
        let unknown = (e - s) - known;
        if unknown > 0.0 || (lo > hi) {
            cover.unknown += unknown.max(0.0);
            if cover.first_unknown.is_none() {
                cover.first_unknown = Some(if lo > s || lo > hi { s } else { hi });
            }
        }
    }
}
