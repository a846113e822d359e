//! Smoothing (spec section 13, issue 29 part 3): a polyline's corners moved inside the
//! known set. Where [`crate::shortcut`] joins nodes, smoothing moves between them, round
//! after round, each move decided exactly ([`stragen_map::Known::segment_normalized`];
//! unlike OMPL's `simplifySolution`, which checks motions at a resolution), so the path
//! tightens towards the shortest one through the known set around it and never leaves it:
//!
//! * a corner is **dropped** where its neighbours' segment is known;
//! * else it **slides** along one of its sides, as far as the straight segment from there
//!   to the other neighbour stays known;
//! * and, in [`SmoothMode::Length`] only, where it cannot slide it is **cut**: replaced by
//!   two points, one on each side, as far from it as the cut between them stays known.
//!
//! Dropping and sliding never add a corner; cutting adds one each time. A trajectory timed
//! rest to rest ([`crate::Trajectory::time_by_limits`]) stops at every corner, so
//! [`SmoothMode::Corners`] is the mode for executing, [`SmoothMode::Length`] for the
//! shortest path (`docs/BENCHMARKS.md` measures both).
//!
//! By the triangle inequality every move shortens the path on every group at once (each
//! group's distance is a norm), so what is smoothed on ζ is shorter on the criterion too.
//! The ends and every side that is not known (a map edge the data joined, a bridge) stay
//! where they are.

use serde::{Deserialize, Serialize};

/// Rounds of smoothing at most: each visits every corner once.
pub const SMOOTH_ROUNDS: usize = 8;

/// Bisections of a slide's or a cut's reach (found to 2⁻⁶ of the side).
pub const SMOOTH_BISECTIONS: usize = 6;

/// Rounds stop when one gains less than this fraction of the length.
const LEAST_ROUND_GAIN: f64 = 1e-5;

/// A move that gains less than this fraction of its corner's two sides is not made
/// (a corner that is all but straight stays one point).
const LEAST_GAIN: f64 = 1e-6;

/// What smoothing may do ([`smooth_polyline`], [`crate::PlanOptions::smooth`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SmoothMode {
    /// Drop, slide and cut corners: the shortest path smoothing finds, with more corners
    /// than it began with.
    #[default]
    Length,
    /// Drop and slide corners only: never more corners than the path had (for a
    /// trajectory timed rest to rest, which stops at each).
    Corners,
}

impl SmoothMode {
    /// Its name: `length`, `corners`.
    pub fn name(self) -> &'static str {
        match self {
            SmoothMode::Length => "length",
            SmoothMode::Corners => "corners",
        }
    }
}

impl std::str::FromStr for SmoothMode {
    type Err = crate::PlanError;

    fn from_str(s: &str) -> Result<SmoothMode, crate::PlanError> {
        [SmoothMode::Length, SmoothMode::Corners]
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| crate::PlanError::UnknownSmoothMode { name: s.to_owned() })
    }
}

/// What [`smooth_polyline`] made.
#[derive(Clone, Debug, PartialEq)]
pub struct Smoothed<P> {
    /// The smoothed polyline's points: the first and last given ones, given points kept
    /// and moved or new corners between.
    pub points: Vec<P>,
    /// Per point, the given point it is (`Some(i)`), or `None` for a corner moved or made.
    pub origin: Vec<Option<usize>>,
    /// Rounds run.
    pub rounds: usize,
    /// The polyline's length before and after (by the given length).
    pub before: f64,
    /// See `before`.
    pub after: f64,
}

impl<P> Smoothed<P> {
    /// Whether segment `j` (from point `j` to `j + 1`) is a given segment kept as it was:
    /// its index among the given ones. Every other segment is new, and the test called it
    /// known.
    pub fn kept_segment(&self, j: usize) -> Option<usize> {
        match (self.origin[j], self.origin[j + 1]) {
            (Some(a), Some(b)) if b == a + 1 => Some(a),
            _ => None,
        }
    }
}

/// A trajectory's smoothing ([`crate::PlanOptions::smooth`]): what it did and how much it
/// shortened.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Smoothing {
    /// What it was allowed to do.
    pub mode: SmoothMode,
    /// Rows that are corners it moved or made, no node ([`crate::RowKind::Via`]).
    pub vias: usize,
    /// The path's nodes the trajectory no longer passes through.
    pub nodes_cut: usize,
    /// Rounds run.
    pub rounds: usize,
    /// The known set's tolerance its segments were decided at (multiples of the threshold).
    pub tolerance: f64,
    /// The length on ζ (normalized units) of the polyline through the trajectory's ends,
    /// nodes and moved corners, before smoothing.
    pub before: f64,
    /// The same after.
    pub after: f64,
}

/// Moves the corners of the polyline `points` wherever `known` says the new segments are
/// known (the module's drop, slide and cut).
///
/// A corner `c` between `p` and `n` moves only when both its sides are known (by `known`,
/// asked once per given segment at the start). It is dropped when `p`–`n` is known; else
/// it slides to `c + s (p − c)` joined to `n`, or to `c + s (n − c)` joined to `p`, for the
/// largest `s` in (0, 1) that bisection ([`SMOOTH_BISECTIONS`]) finds with that segment
/// known — the side that gains more; else, in [`SmoothMode::Length`], `c` becomes the two
/// points `c + s (p − c)` and `c + s (n − c)` for the largest `s` with the cut between them
/// known. Corners are visited from the first, each once per round, for [`SMOOTH_ROUNDS`]
/// rounds or until a round gains less than 10⁻⁵ of the length; a move gaining under 10⁻⁶
/// of its corner's sides is not made. The points grow to at most `4 · points + 64`
/// ([`SmoothMode::Length`]) and never grow in [`SmoothMode::Corners`].
///
/// So the first and last points stay, every given segment that is not known stays (with
/// its ends), every new segment was called known, and the length never grows.
///
/// # Arguments
/// * `points` — the polyline, any point type (`lerp` makes the new points).
/// * `mode` — whether corners may be cut ([`SmoothMode`]).
/// * `lerp(a, b, s)` — the point `s` of the way from `a` to `b`.
/// * `length(a, b)` — a segment's length (a norm's distance, for the guarantee).
/// * `known(a, b)` — whether the straight segment is known; its error is returned.
///
/// # Complexity
/// Up to 3 + 3 · [`SMOOTH_BISECTIONS`] calls of `known` per corner and round.
///
/// # Example
/// ```
/// use stragen_plan::{SmoothMode, smooth_polyline};
/// // An L inside the band |x| ≤ 1 or |y| ≤ 1 (the known set): its corner is cut.
/// let inside = |p: &[f64; 2]| p[0].abs() <= 1.0 || p[1].abs() <= 1.0;
/// let known = |a: &[f64; 2], b: &[f64; 2]| -> Result<bool, ()> {
///     Ok((0..=100).all(|i| {
///         let t = i as f64 / 100.0;
///         inside(&[a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])])
///     }))
/// };
/// let lerp = |a: &[f64; 2], b: &[f64; 2], s: f64| [a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1])];
/// let length = |a: &[f64; 2], b: &[f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
/// let s = smooth_polyline(&[[10.0, 0.0], [0.0, 0.0], [0.0, 10.0]], SmoothMode::Length, lerp, length, known).unwrap();
/// // The shortest way through the cross turns at its corner (1, 1): 2 · √82 ≈ 18.11.
/// assert_eq!(s.before, 20.0);
/// assert!(s.after < 18.5, "{}", s.after);
/// assert_eq!((s.points[0], *s.points.last().unwrap()), ([10.0, 0.0], [0.0, 10.0]));
/// ```
pub fn smooth_polyline<P: Clone, E>(
    points: &[P],
    mode: SmoothMode,
    lerp: impl Fn(&P, &P, f64) -> P,
    length: impl Fn(&P, &P) -> f64,
    mut known: impl FnMut(&P, &P) -> Result<bool, E>,
) -> Result<Smoothed<P>, E> {
    let mut pts: Vec<P> = points.to_vec();
    let mut origin: Vec<Option<usize>> = (0..pts.len()).map(Some).collect();
    let mut ok = Vec::with_capacity(pts.len().saturating_sub(1));
    for w in pts.windows(2) {
        ok.push(known(&w[0], &w[1])?);
    }
    let total = |pts: &[P]| pts.windows(2).map(|w| length(&w[0], &w[1])).sum::<f64>();
    let before = total(&pts);
    let cap = 4 * points.len() + 64;
    // The largest s in (0, 1) bisection finds with `test(s)` known, and what it made.
    let reach = |known: &mut dyn FnMut(&P, &P) -> Result<bool, E>,
                 make: &dyn Fn(f64) -> (P, P)|
     -> Result<Option<(f64, P, P)>, E> {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut found = None;
        for _ in 0..SMOOTH_BISECTIONS {
            let s = 0.5 * (lo + hi);
            let (a, b) = make(s);
            if known(&a, &b)? {
                lo = s;
                found = Some((a, b));
            } else {
                hi = s;
            }
        }
        Ok(found.map(|(a, b)| (lo, a, b)))
    };
    // A corner that stayed is not tried again until it or a neighbour changes (the same
    // three points give the same answers): `stamp` is when each point last changed (a
    // clock of changes), `seen` when each corner last stayed (0: never, or a neighbour
    // since replaced).
    let mut clock = 1u64;
    let mut stamp = vec![clock; pts.len()];
    let mut seen = vec![0u64; pts.len()];
    let mut rounds = 0;
    while rounds < SMOOTH_ROUNDS && pts.len() > 2 {
        rounds += 1;
        let mut gained = 0.0;
        let mut i = 1;
        while i + 1 < pts.len() {
            if !(ok[i - 1] && ok[i]) || stamp[i - 1].max(stamp[i]).max(stamp[i + 1]) <= seen[i] {
                i += 1;
                continue;
            }
            let (sides, direct) = (
                length(&pts[i - 1], &pts[i]) + length(&pts[i], &pts[i + 1]),
                length(&pts[i - 1], &pts[i + 1]),
            );
            if sides - direct <= LEAST_GAIN * sides {
                seen[i] = clock;
                i += 1;
                continue;
            }
            if known(&pts[i - 1], &pts[i + 1])? {
                // Dropped: its neighbours' known segment stands for both sides.
                pts.remove(i);
                origin.remove(i);
                ok.remove(i);
                stamp.remove(i);
                seen.remove(i);
                (seen[i - 1], seen[i]) = (0, 0);
                gained += sides - direct;
                continue;
            }
            // Slid along the side towards `along`, joined straight to `other`.
            let mut slid: Option<(f64, P)> = None;
            for (along, other) in [(i - 1, i + 1), (i + 1, i - 1)] {
                let make = |s: f64| (lerp(&pts[i], &pts[along], s), pts[other].clone());
                if let Some((_, a, _)) = reach(&mut known, &make)? {
                    let gain = sides - length(&pts[along], &a) - length(&a, &pts[other]);
                    if slid.as_ref().is_none_or(|(g, _)| gain > *g) {
                        slid = Some((gain, a));
                    }
                }
            }
            if let Some((gain, a)) = slid
                && gain > LEAST_GAIN * sides
            {
                pts[i] = a;
                origin[i] = None;
                clock += 1;
                (stamp[i], seen[i]) = (clock, 0);
                gained += gain;
                i += 1;
                continue;
            }
            if mode == SmoothMode::Corners {
                seen[i] = clock;
                i += 1;
                continue;
            }
            if pts.len() + 1 > cap {
                i += 1;
                continue;
            }
            // Cut: two points, one on each side.
            let make = |s: f64| (lerp(&pts[i], &pts[i - 1], s), lerp(&pts[i], &pts[i + 1], s));
            let cut = reach(&mut known, &make)?
                .map(|(s, a, b)| (s * sides - length(&a, &b), a, b))
                .filter(|(gain, ..)| *gain > LEAST_GAIN * sides);
            let Some((gain, a, b)) = cut else {
                seen[i] = clock;
                i += 1;
                continue;
            };
            pts[i] = a;
            pts.insert(i + 1, b);
            origin[i] = None;
            origin.insert(i + 1, None);
            ok.insert(i, true);
            clock += 1;
            (stamp[i], seen[i]) = (clock, 0);
            stamp.insert(i + 1, clock);
            seen.insert(i + 1, 0);
            gained += gain;
            i += 2;
        }
        if gained <= LEAST_ROUND_GAIN * total(&pts) {
            break;
        }
    }
    let after = total(&pts);
    Ok(Smoothed {
        points: pts,
        origin,
        rounds,
        before,
        after,
    })
}
