//! The states a map knows (spec section 13): a state is known when training on it
//! would insert no node — on every subgroup k of ζ its distance to its best-matching
//! node (found on η, as training finds it) is at most the threshold distance P·√D_ζk,
//! i.e. its activity is at least ā_k. A straight segment is known when every one of its
//! points is, decided exactly cell by cell of the η-Voronoi partition (`segment.rs`).
//!
//! Everything here is in normalized units and uses the map's own best-matching search
//! and the training's own insertion test, so "known" means exactly "training would not
//! grow here".

use crate::activity::ActivityThresholds;
use crate::store::Search;
use crate::{Map, MapError, NodeId};
use std::ops::Range;

/// The known-state test of one map, with its buffers: cheap to make, one per thread.
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#).unwrap();
/// // Samples on the segment y = 0 and on the segment x = 0 (an L).
/// let rows: Vec<f64> = (0..400)
///     .flat_map(|i| {
///         let s = f64::from(i % 200) / 199.0;
///         if i < 200 { [s, 0.0] } else { [0.0, s] }
///     })
///     .collect();
/// let data = TrainingSet::new(layout.clone(), rows).unwrap();
/// let map = train(&data, &MapParams::default().with_p(0.02).check(&layout).unwrap()).unwrap();
/// assert!(map.is_known(&[0.5, 0.0]).unwrap());
/// let mut known = map.known();
/// assert!(known.state(&[0.5, 0.0]).unwrap());
/// assert!(!known.state(&[0.5, 0.5]).unwrap());
/// // Along the L's arms, not across its corner.
/// assert!(known.segment(&[0.0, 0.0], &[1.0, 0.0]).unwrap());
/// assert!(!known.segment(&[1.0, 0.0], &[0.0, 1.0]).unwrap());
/// ```
#[derive(Clone, Debug)]
pub struct Known<'m> {
    map: &'m Map,
    activity: ActivityThresholds,
    eta: Range<usize>,
    /// ζ's subgroups' column ranges (to measure a segment's length on each).
    zeta_subgroups: Vec<Range<usize>>,
    /// The threshold distance of each subgroup of ζ, times the tolerance.
    thresholds: Vec<f64>,
    /// The tolerance: multiples of the map's threshold that count as known (1: training's).
    tolerance: f64,
    /// Half the smallest threshold distance: the sampling step along a segment.
    step: f64,
    point: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl Map {
    /// The known-state test of this map (see [`Known`]).
    ///
    /// # Panics
    /// Never for a map trained or loaded by this crate (its ζ and P were checked).
    pub fn known(&self) -> Known<'_> {
        let given = self.params.given();
        let activity = ActivityThresholds::new(&self.layout, given.zeta, given.p)
            .expect("ζ and P were checked against the layout");
        let zeta_subgroups: Vec<Range<usize>> = self
            .layout
            .group(given.zeta)
            .subgroups()
            .iter()
            .map(|s| s.range())
            .collect();
        let step = self
            .threshold_distances()
            .into_iter()
            .fold(f64::INFINITY, f64::min)
            / 2.0;
        let dim = self.layout.dim();
        Known {
            map: self,
            activity,
            eta: self.store.eta_range(),
            zeta_subgroups,
            thresholds: self.threshold_distances(),
            tolerance: 1.0,
            step,
            point: vec![0.0; dim],
            a: vec![0.0; dim],
            b: vec![0.0; dim],
        }
    }

    /// Whether a state in physical units (`D` values) is known to the map: training on
    /// it would insert no node. One call of [`Known::state`]; for many states keep a
    /// [`Map::known`].
    ///
    /// # Errors
    /// As [`Known::state`].
    pub fn is_known(&self, state: &[f64]) -> Result<bool, MapError> {
        self.known().state(state)
    }

    /// Whether the straight segment between two states in physical units is known
    /// ([`Known::segment`]).
    ///
    /// # Errors
    /// As [`Known::segment`].
    pub fn is_segment_known(&self, from: &[f64], to: &[f64]) -> Result<bool, MapError> {
        self.known().segment(from, to)
    }

    /// The threshold distance P·√D_ζk of each subgroup k of ζ, normalized units: a
    /// state farther than this from its best-matching node on some subgroup would get
    /// a node of its own in training.
    pub fn threshold_distances(&self) -> Vec<f64> {
        let given = self.params.given();
        self.layout
            .group(given.zeta)
            .subgroups()
            .iter()
            .map(|s| given.p * (s.dim() as f64).sqrt())
            .collect()
    }
}

impl<'m> Known<'m> {
    /// The map.
    pub fn map(&self) -> &'m Map {
        self.map
    }

    /// This test with the known set widened (or narrowed) to `tolerance` times the map's
    /// threshold distance on every subgroup of ζ: a state is known when it lies within
    /// that of its best-matching node. 1 (the default) is training's own test, to the bit.
    ///
    /// # Panics
    /// If `tolerance` is not finite and positive.
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        assert!(
            tolerance.is_finite() && tolerance > 0.0,
            "a tolerance is finite and positive"
        );
        self.thresholds = self
            .map
            .threshold_distances()
            .into_iter()
            .map(|t| t * tolerance)
            .collect();
        self.tolerance = tolerance;
        self
    }

    /// The tolerance ([`Known::with_tolerance`]).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The threshold distance of each subgroup of ζ (normalized), times the tolerance.
    pub fn thresholds(&self) -> &[f64] {
        &self.thresholds
    }

    pub(crate) fn eta_range(&self) -> Range<usize> {
        self.eta.clone()
    }

    pub(crate) fn zeta_ranges(&self) -> &[Range<usize>] {
        &self.zeta_subgroups
    }

    /// The sampling step along a segment: half the smallest threshold distance on ζ,
    /// normalized units.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Whether a whole normalized vector (`D` values) is known to the map.
    ///
    /// # Complexity
    /// One best-matching search on η (the map's index or scan) and one activity test.
    ///
    /// # Panics
    /// If `x` is not `D` long or the map has fewer than two nodes.
    pub fn normalized(&self, x: &[f64]) -> bool {
        assert_eq!(x.len(), self.map.layout.dim(), "a whole normalized vector");
        let best = self.map.store.best_two(&x[self.eta.clone()], Search::Auto);
        if !best.first_sq.is_finite() {
            return false;
        }
        let w = self.map.weight(NodeId(best.first));
        self.within(x, w)
    }

    /// Whether `x` is within the thresholds of the node `w` on every subgroup of ζ:
    /// training's own activity test at tolerance 1, the distances against the widened
    /// thresholds otherwise.
    fn within(&self, x: &[f64], w: &[f64]) -> bool {
        if self.tolerance == 1.0 {
            return !self.activity.needs_new_node(x, w);
        }
        self.zeta_subgroups
            .iter()
            .zip(&self.thresholds)
            .all(|(r, &t)| stragen_groups::distance(&x[r.clone()], &w[r.clone()]) <= t)
    }

    /// Why a whole normalized vector (`D` values) is known or not: its best-matching
    /// node on η and, on the subgroup of ζ farthest from that node relative to its
    /// threshold, the distance and the threshold. `known` is exactly
    /// [`Known::normalized`]'s answer. A vector with a non-finite value (a state far
    /// outside the map's range) is unknown, at an infinite distance from the node nearest
    /// to it clamped into the unit box.
    ///
    /// # Panics
    /// As [`Known::normalized`].
    pub fn check_normalized(&self, x: &[f64]) -> KnownCheck {
        assert_eq!(x.len(), self.map.layout.dim(), "a whole normalized vector");
        if !x.iter().all(|v| v.is_finite()) {
            let inside: Vec<f64> = x
                .iter()
                .map(|v| if v.is_nan() { 0.5 } else { v.clamp(0.0, 1.0) })
                .collect();
            return KnownCheck {
                known: false,
                distance: f64::INFINITY,
                ..self.check_normalized(&inside)
            };
        }
        let best = self.map.store.best_two(&x[self.eta.clone()], Search::Auto);
        let zeta = self.map.params.given().zeta;
        let group = self.map.layout.group(zeta);
        let thresholds = &self.thresholds;
        let mut check = KnownCheck {
            known: false,
            node: NodeId(best.first),
            group: group.name().to_owned(),
            subgroup: group.subgroups()[0].name().to_owned(),
            distance: f64::INFINITY,
            threshold: thresholds[0],
        };
        if !best.first_sq.is_finite() {
            return check;
        }
        let w = self.map.weight(NodeId(best.first));
        let mut worst = f64::NEG_INFINITY;
        for ((s, r), &t) in group
            .subgroups()
            .iter()
            .zip(&self.zeta_subgroups)
            .zip(thresholds)
        {
            let d = stragen_groups::distance(&x[r.clone()], &w[r.clone()]);
            if d / t > worst {
                worst = d / t;
                check.subgroup = s.name().to_owned();
                check.distance = d;
                check.threshold = t;
            }
        }
        check.known = self.within(x, w);
        check
    }

    /// [`Known::check_normalized`] of a state in physical units.
    ///
    /// # Errors
    /// As [`Known::state`].
    pub fn check(&mut self, state: &[f64]) -> Result<KnownCheck, MapError> {
        self.check_input(state)?;
        let mut point = std::mem::take(&mut self.point);
        self.map.normalization.normalize_row(state, &mut point);
        let check = self.check_normalized(&point);
        self.point = point;
        Ok(check)
    }

    /// Whether a state in physical units (`D` values) is known to the map.
    ///
    /// # Errors
    /// [`MapError::DimensionMismatch`] for a vector of the wrong length,
    /// [`MapError::SampleNotFinite`] for a NaN or an infinity, [`MapError::TooFewNodes`]
    /// below two nodes.
    pub fn state(&mut self, state: &[f64]) -> Result<bool, MapError> {
        self.check_input(state)?;
        let mut point = std::mem::take(&mut self.point);
        self.map.normalization.normalize_row(state, &mut point);
        let known = point.iter().all(|v| v.is_finite()) && self.normalized(&point);
        self.point = point;
        Ok(known)
    }

    /// Whether the straight segment between two states in physical units is known.
    ///
    /// # Errors
    /// As [`Known::state`], for either end.
    pub fn segment(&mut self, from: &[f64], to: &[f64]) -> Result<bool, MapError> {
        self.check_input(from)?;
        self.check_input(to)?;
        let (mut a, mut b) = (std::mem::take(&mut self.a), std::mem::take(&mut self.b));
        self.map.normalization.normalize_row(from, &mut a);
        self.map.normalization.normalize_row(to, &mut b);
        let known = a.iter().chain(&b).all(|v| v.is_finite()) && self.segment_normalized(&a, &b);
        (self.a, self.b) = (a, b);
        Ok(known)
    }

    /// How many equal steps the segment `a`–`b` (normalized) is cut into so that no
    /// step is longer than [`Known::step`] on any subgroup of ζ (at least 1).
    pub fn steps(&self, a: &[f64], b: &[f64]) -> usize {
        let longest = self
            .zeta_subgroups
            .iter()
            .map(|r| stragen_groups::distance(&a[r.clone()], &b[r.clone()]))
            .fold(0.0, f64::max);
        // Bounded: a segment across the unit hypercube needs about 2·√D/step steps.
        ((longest / self.step).ceil() as usize).clamp(1, 1 << 24)
    }

    /// The point `i/steps` of the way from `a` to `b` (normalized), into `out`; `i = 0`
    /// and `i = steps` give `a` and `b` exactly.
    pub fn sample_into(a: &[f64], b: &[f64], i: usize, steps: usize, out: &mut [f64]) {
        if i == steps {
            out.copy_from_slice(b);
            return;
        }
        let t = i as f64 / steps as f64;
        for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
            *o = x + t * (y - x);
        }
    }

    /// Whether the straight segment between two normalized vectors is known: every point
    /// of it, decided exactly ([`Known::cover_normalized`], which also says how much of it
    /// is not and where).
    ///
    /// # Complexity
    /// About two best-matching searches per η-Voronoi cell the segment crosses.
    pub fn segment_normalized(&mut self, a: &[f64], b: &[f64]) -> bool {
        self.cover_normalized(a, b, true).is_known()
    }

    /// Whether the straight segment between two normalized vectors is known at its
    /// [`Known::steps`] + 1 sample points (middle first, the ends last): what
    /// [`Known::segment_normalized`] decided before it was exact, kept to measure what
    /// sampling misses.
    pub fn segment_sampled(&mut self, a: &[f64], b: &[f64]) -> bool {
        let steps = self.steps(a, b);
        let mut point = std::mem::take(&mut self.point);
        let known = bisection_order(steps).all(|i| {
            Known::sample_into(a, b, i, steps, &mut point);
            self.normalized(&point)
        });
        self.point = point;
        known
    }

    fn check_input(&self, state: &[f64]) -> Result<(), MapError> {
        self.map.require_nodes(2)?;
        if state.len() != self.map.layout.dim() {
            return Err(MapError::DimensionMismatch {
                what: "a state",
                expected: self.map.layout.dim(),
                got: state.len(),
            });
        }
        if let Some(column) = state.iter().position(|v| !v.is_finite()) {
            return Err(MapError::SampleNotFinite { column });
        }
        Ok(())
    }
}

/// Why a state is or is not known to a map ([`Known::check`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KnownCheck {
    /// Whether it is: training on it would insert no node.
    pub known: bool,
    /// Its best-matching node on η (as training finds it).
    pub node: NodeId,
    /// The group ζ.
    pub group: String,
    /// The subgroup of ζ where the state is farthest from the node relative to the
    /// threshold (the one that decides).
    pub subgroup: String,
    /// Its distance there, normalized units.
    pub distance: f64,
    /// The threshold distance P·√D_ζk there.
    pub threshold: f64,
}

impl std::fmt::Display for KnownCheck {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "on subgroup `{}` of group `{}` it lies {:.6} from node {} ({} the map's threshold {:.6})",
            self.subgroup,
            self.group,
            self.distance,
            self.node.0,
            if self.known { "within" } else { "beyond" },
            self.threshold
        )
    }
}

/// How many rows of a data set a map knows ([`Map::known_rows`]).
#[derive(Clone, Debug, PartialEq)]
pub struct KnownRows {
    /// Rows known.
    pub known: usize,
    /// Rows tested.
    pub rows: usize,
    /// The unknown row that lies farthest beyond its threshold (relative), if any: its
    /// index and its check.
    pub worst: Option<(usize, KnownCheck)>,
}

impl KnownRows {
    /// Known rows / rows (1 for no rows).
    pub fn fraction(&self) -> f64 {
        if self.rows == 0 {
            1.0
        } else {
            self.known as f64 / self.rows as f64
        }
    }
}

impl Map {
    /// Which rows of `rows` (row-major, physical units, D per row) the map knows: the
    /// test of [`Known::check`] on each, on every core.
    ///
    /// # Errors
    /// [`MapError::DimensionMismatch`] for a length that is not a whole number of
    /// rows, and the errors of [`Known::check`].
    pub fn known_rows(&self, rows: &[f64]) -> Result<KnownRows, MapError> {
        let dim = self.layout.dim();
        if !rows.len().is_multiple_of(dim) {
            return Err(MapError::DimensionMismatch {
                what: "rows",
                expected: dim,
                got: rows.len() % dim,
            });
        }
        if let Some(k) = rows.iter().position(|v| !v.is_finite()) {
            return Err(MapError::SampleNotFinite { column: k % dim });
        }
        let mut normalized = vec![0.0; rows.len()];
        for (row, out) in rows.chunks(dim).zip(normalized.chunks_mut(dim)) {
            self.normalization.normalize_row(row, out);
        }
        self.require_nodes(2)?;
        Ok(self.known_rows_normalized(&normalized))
    }

    /// [`Map::known_rows`] of rows already normalized by the map's normalization (a
    /// [`crate::TrainingSet`]'s `data()` made with it).
    ///
    /// # Panics
    /// If the length is not a whole number of rows or the map has fewer than two nodes.
    pub fn known_rows_normalized(&self, rows: &[f64]) -> KnownRows {
        use rayon::prelude::*;
        let dim = self.layout.dim();
        assert!(rows.len().is_multiple_of(dim), "whole rows");
        let checks: Vec<KnownCheck> = rows
            .par_chunks(dim)
            .map_init(|| self.known(), |known, row| known.check_normalized(row))
            .collect();
        let worst = checks
            .iter()
            .enumerate()
            .filter(|(_, c)| !c.known)
            .max_by(|(_, a), (_, b)| {
                (a.distance / a.threshold).total_cmp(&(b.distance / b.threshold))
            })
            .map(|(i, c)| (i, c.clone()));
        KnownRows {
            known: checks.iter().filter(|c| c.known).count(),
            rows: checks.len(),
            worst,
        }
    }
}

/// 0..=steps, each once, in bisection order: the middle, then the middles of the
/// halves, and so on (a van der Corput sequence over the index range), the ends last
/// (they are usually nodes, which are known).
fn bisection_order(steps: usize) -> impl Iterator<Item = usize> {
    let mut levels = 1usize;
    while levels < steps {
        levels *= 2;
    }
    let ends = [0, steps].into_iter().take(if steps == 0 { 1 } else { 2 });
    // Index i of the level grid (0..levels) maps to round(i·steps/levels); each index of
    // 0..=steps is visited the first time it comes up.
    let mut seen = vec![false; steps + 1];
    seen[0] = true;
    seen[steps] = true;
    let mut stride = levels;
    let inner = std::iter::from_fn(move || {
        while stride > 1 {
            stride /= 2;
            let found: Vec<usize> = (stride..levels)
                .step_by(2 * stride)
                .map(|i| i * steps / levels)
                .filter(|&k| !std::mem::replace(&mut seen[k], true))
                .collect();
            if !found.is_empty() {
                return Some(found);
            }
        }
        None
    })
    .flatten();
    inner.chain(ends)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state beyond f64's range once normalized is unknown, infinitely far, and its
    /// node is the one nearest to it clamped into the unit box (here the last one).
    #[test]
    fn a_state_beyond_the_range_is_unknown_at_an_infinite_distance() {
        let layout = stragen_groups::Layout::builder()
            .group("p")
            .subgroup("a", ["x"], "m")
            .build()
            .unwrap();
        // A range of 0.099: f64::MAX normalizes to infinity.
        let rows = (0..100).map(|i| f64::from(i) * 1e-3).collect();
        let data = crate::TrainingSet::new(layout.clone(), rows).unwrap();
        let params = crate::MapParams::default()
            .with_p(0.05)
            .check(&layout)
            .unwrap();
        let map = crate::train(&data, &params).unwrap();
        let mut known = map.known();
        let inside = known.check(&[0.05]).unwrap();
        assert!(inside.known && inside.distance.is_finite(), "{inside}");
        let beyond = known.check(&[f64::MAX]).unwrap();
        assert!(
            !beyond.known && beyond.distance == f64::INFINITY,
            "{beyond}"
        );
        assert_eq!(beyond.node, known.check(&[0.099]).unwrap().node);
        let rows = map.known_rows(&[0.05, f64::MAX]).unwrap();
        assert_eq!((rows.known, rows.rows), (1, 2));
        assert_eq!(rows.worst.unwrap().0, 1);
    }

    #[test]
    fn bisection_order_visits_every_index_once() {
        for steps in 0..70 {
            let mut seen: Vec<usize> = bisection_order(steps).collect();
            if steps > 1 {
                assert_eq!(seen[0], steps / 2, "{steps}: the middle first");
                assert_eq!(seen[seen.len() - 2..], [0, steps], "{steps}: the ends last");
            }
            seen.sort_unstable();
            assert_eq!(seen, (0..=steps).collect::<Vec<_>>(), "{steps}");
        }
    }
}
