//! Time parameterization under per-joint velocity and acceleration limits.
//!
//! # The profile
//! A plan is a chain of straight segments in joint space (the map's hops, or known
//! straight hops sampled into several rows). The robot follows that chain *exactly* —
//! it stays on the segments the map knows — so where the direction changes it must come
//! to rest: a velocity that changes direction at a corner in no time would need an
//! infinite acceleration, and a blended corner would leave the known segments. The
//! chain is therefore split into *runs*: maximal sequences of collinear segments
//! (consecutive directions within [`COLLINEAR`] of each other; zero-length hops are
//! skipped). Each run of length L along its unit direction u is traversed from rest to
//! rest by the time-optimal trapezoidal profile of its path parameter s ∈ [0, L]:
//!
//! * speed limit ṡ ≤ V = min_j v_j / |u_j|, acceleration limit |s̈| ≤ A = min_j a_j / |u_j|
//!   (joint j moves u_j·s, so these are exactly the per-joint limits);
//! * if L ≥ V²/A: accelerate at A for V/A, cruise at V, decelerate at A; total
//!   T = L/V + V/A; otherwise a triangle: peak speed √(L·A), T = 2·√(L/A).
//!
//! For one straight segment this is the minimum time under the limits (bang-bang with a
//! speed cap). Velocities are continuous everywhere — zero at the run ends, piecewise
//! linear in between — and accelerations piecewise constant (A, 0, −A).
//!
//! # Points
//! [`Timing::points`] holds every row of the chain at its time plus each run's phase
//! changes (end of acceleration, start of deceleration), with positions, velocities
//! and accelerations. Between two consecutive points every joint moves at constant
//! acceleration, so a cubic through the points' positions and velocities reproduces the
//! profile exactly. An acceleration is the value from its point on (at a phase change
//! the new phase's; 0 at a run's end). A row equal to the one before (within [`REPEAT`])
//! shares its time and its point, so point times increase strictly.

use crate::PlanError;
use serde::{Deserialize, Serialize};

/// Two unit directions closer than this (Euclidean) are one straight run.
pub const COLLINEAR: f64 = 1e-9;

/// Limits of one joint (column), in its unit per second and per second squared.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// Largest |velocity|.
    pub velocity: f64,
    /// Largest |acceleration|.
    pub acceleration: f64,
}

impl JointLimit {
    /// The limits, checked: both positive and finite.
    ///
    /// # Errors
    /// [`PlanError::InvalidLimit`] naming `column` and the limit.
    pub fn new(column: &str, velocity: f64, acceleration: f64) -> Result<JointLimit, PlanError> {
        for (what, value) in [("velocity", velocity), ("acceleration", acceleration)] {
            if !(value.is_finite() && value > 0.0) {
                return Err(PlanError::InvalidLimit {
                    column: column.to_owned(),
                    what,
                    value,
                });
            }
        }
        Ok(JointLimit {
            velocity,
            acceleration,
        })
    }
}

/// One point of a timed trajectory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimedPoint {
    /// Time from the start, s.
    pub time: f64,
    /// Joint positions.
    pub positions: Vec<f64>,
    /// Joint velocities.
    pub velocities: Vec<f64>,
    /// Joint accelerations, from this point on.
    pub accelerations: Vec<f64>,
}

/// A time parameterization: the time of every row and the points of the profile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Time of each row of the chain, s.
    pub row_times: Vec<f64>,
    /// The rows and the phase changes, in time order (see the module documentation).
    pub points: Vec<TimedPoint>,
    /// Straight runs the chain was split into (the robot rests between two).
    pub runs: usize,
}

impl Timing {
    /// Total duration, s.
    pub fn duration(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.time)
    }
}

/// The trapezoidal profile of one run.
#[derive(Clone, Copy, Debug)]
struct Profile {
    length: f64,
    speed: f64,
    accel: f64,
    /// Duration of the acceleration phase (= of the deceleration phase).
    t_acc: f64,
    /// Total duration.
    total: f64,
}

impl Profile {
    fn new(length: f64, speed: f64, accel: f64) -> Profile {
        if length * accel >= speed * speed {
            let t_acc = speed / accel;
            Profile {
                length,
                speed,
                accel,
                t_acc,
                total: length / speed + t_acc,
            }
        } else {
            let t_acc = (length / accel).sqrt();
            Profile {
                length,
                speed: accel * t_acc,
                accel,
                t_acc,
                total: 2.0 * t_acc,
            }
        }
    }

    /// Distance covered by the end of the acceleration phase.
    fn s_acc(&self) -> f64 {
        0.5 * self.accel * self.t_acc * self.t_acc
    }

    /// (s, ṡ, s̈ from here on) at time `t` ∈ [0, total].
    fn at(&self, t: f64) -> (f64, f64, f64) {
        let cruise_end = self.total - self.t_acc;
        if t < self.t_acc {
            (0.5 * self.accel * t * t, self.accel * t, self.accel)
        } else if t < cruise_end {
            let s = self.s_acc() + self.speed * (t - self.t_acc);
            (s, self.speed, 0.0)
        } else if t < self.total {
            let r = self.total - t;
            (
                self.length - 0.5 * self.accel * r * r,
                self.accel * r,
                -self.accel,
            )
        } else {
            (self.length, 0.0, 0.0)
        }
    }

    /// The time at which the path parameter is `s` ∈ [0, length].
    fn time_of(&self, s: f64) -> f64 {
        let s_acc = self.s_acc();
        if s <= s_acc {
            (2.0 * s / self.accel).sqrt()
        } else if s <= self.length - s_acc {
            self.t_acc + (s - s_acc) / self.speed
        } else {
            let r = (2.0 * (self.length - s).max(0.0) / self.accel).sqrt();
            self.total - r
        }
    }

    /// The phase changes strictly inside the run.
    fn breaks(&self) -> Vec<f64> {
        let cruise_end = self.total - self.t_acc;
        if cruise_end > self.t_acc {
            vec![self.t_acc, cruise_end]
        } else {
            vec![self.t_acc]
        }
    }
}

/// Times a chain of rows (each of `limits.len()` joint positions) under per-joint
/// limits, following the chain exactly (see the module documentation).
///
/// # Arguments
/// * `rows` — the chain's joint positions, finite.
/// * `limits` — one per joint.
///
/// # Returns
/// The [`Timing`]: every row's time and the profile's points.
///
/// # Errors
/// [`PlanError::WrongWidth`] for a row of another width than `limits`,
/// [`PlanError::NotFinite`] for a value that is not finite,
/// [`PlanError::DurationOverflow`] if the limits make the duration infinite.
///
/// # Complexity
/// O(K·J) for K rows of J joints.
///
/// # Example
/// ```
/// use stragen_plan::{JointLimit, time_parameterize};
/// // One joint, 1 rad at 1 rad/s and 2 rad/s²: 0.5 s up to speed, 0.5 s cruising,
/// // 0.5 s down: 1.5 s, the least time the limits allow.
/// let limits = [JointLimit::new("q", 1.0, 2.0)?];
/// let timing = time_parameterize(&[vec![0.0], vec![1.0]], &limits)?;
/// assert!((timing.duration() - 1.5).abs() < 1e-12);
/// # Ok::<(), stragen_plan::PlanError>(())
/// ```
pub fn time_parameterize(rows: &[Vec<f64>], limits: &[JointLimit]) -> Result<Timing, PlanError> {
    let joints = limits.len();
    for (k, row) in rows.iter().enumerate() {
        if row.len() != joints {
            return Err(PlanError::WrongWidth {
                what: format!("row {k} of the trajectory"),
                expected: joints,
                got: row.len(),
            });
        }
        if let Some(j) = row.iter().position(|v| !v.is_finite()) {
            return Err(PlanError::NotFinite {
                column: format!("joint {j} of row {k}"),
                value: row[j],
            });
        }
    }
    let mut row_times = vec![0.0; rows.len()];
    let mut points = Vec::new();
    let point = |time: f64, positions: Vec<f64>, v: Vec<f64>, a: Vec<f64>| TimedPoint {
        time,
        positions,
        velocities: v,
        accelerations: a,
    };
    if let Some(first) = rows.first() {
        points.push(point(
            0.0,
            first.clone(),
            vec![0.0; joints],
            vec![0.0; joints],
        ));
    }
    let mut runs = 0;
    let mut start = 0;
    let mut t0 = 0.0;
    while start + 1 < rows.len() {
        // The run: from `start`, every following segment along the same direction.
        let Some(u) = direction(&rows[start], &rows[start + 1]) else {
            row_times[start + 1] = t0;
            start += 1;
            continue;
        };
        let mut end = start + 1;
        while end + 1 < rows.len() {
            match direction(&rows[end], &rows[end + 1]) {
                None => end += 1,
                Some(next) if distance(&u, &next) <= COLLINEAR => end += 1,
                Some(_) => break,
            }
        }
        let along = |row: &[f64]| -> f64 {
            row.iter()
                .zip(&rows[start])
                .zip(&u)
                .map(|((x, x0), d)| (x - x0) * d)
                .sum()
        };
        let length = along(&rows[end]);
        let (mut speed, mut accel) = (f64::INFINITY, f64::INFINITY);
        for (d, l) in u.iter().zip(limits) {
            if *d != 0.0 {
                speed = speed.min(l.velocity / d.abs());
                accel = accel.min(l.acceleration / d.abs());
            }
        }
        let profile = Profile::new(length, speed, accel);
        if !(t0 + profile.total).is_finite() {
            return Err(PlanError::DurationOverflow {
                seconds: t0 + profile.total,
            });
        }
        let state = |s: f64, sd: f64, sdd: f64| {
            (
                rows[start]
                    .iter()
                    .zip(&u)
                    .map(|(x0, d)| x0 + d * s)
                    .collect::<Vec<f64>>(),
                u.iter().map(|d| d * sd).collect::<Vec<f64>>(),
                u.iter().map(|d| d * sdd).collect::<Vec<f64>>(),
            )
        };
        // Rows inside the run and the phase changes, in time order.
        // (A repeated row may lie a rounding behind the one before: never back in time.)
        // A row at a phase change (to round-off) is put exactly there, so that its
        // acceleration is the new phase's.
        let breaks = profile.breaks();
        let mut reached = 0.0f64;
        let mut times: Vec<(f64, Option<usize>)> = ((start + 1)..=end)
            .map(|k| {
                reached = reached.max(along(&rows[k]).clamp(0.0, length));
                let t = profile.time_of(reached);
                let snapped = breaks
                    .iter()
                    .copied()
                    .find(|b| (b - t).abs() <= 1e-12 * profile.total)
                    .unwrap_or(t);
                (snapped, Some(k))
            })
            .collect();
        times.extend(breaks.into_iter().map(|t| (t, None)));
        times.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        // The run starts at rest: the first point's acceleration is the run's.
        if let Some(p) = points.last_mut() {
            p.accelerations = u.iter().map(|d| d * profile.accel).collect();
        }
        for (t, row) in times {
            let (s, sd, sdd) = profile.at(t);
            let (mut positions, velocities, accelerations) = state(s, sd, sdd);
            if let Some(k) = row {
                row_times[k] = t0 + t;
                // A row is where the chain says, not a rounding of it.
                positions.clone_from(&rows[k]);
            }
            let time = t0 + t;
            let new = point(time, positions, velocities, accelerations);
            match points.last_mut() {
                // One point per instant: a row wins over a phase change.
                Some(last) if last.time == time => {
                    if row.is_some() {
                        *last = new;
                    }
                }
                _ => points.push(new),
            }
        }
        runs += 1;
        t0 += profile.total;
        if let Some(last) = points.last_mut() {
            last.time = t0;
            row_times[end] = t0;
            last.velocities = vec![0.0; joints];
            last.accelerations = vec![0.0; joints];
        }
        start = end;
    }
    // Limits so extreme (a subnormal acceleration, rows 1e59 apart) that a time inside a
    // run overflows although the run's total does not: refused, never returned.
    let times = row_times.iter().chain(points.iter().map(|p| &p.time));
    if let Some(&bad) = times.clone().find(|t| !t.is_finite()) {
        return Err(PlanError::DurationOverflow { seconds: bad });
    }
    if let Some(w) = row_times.windows(2).find(|w| w[1] < w[0]) {
        return Err(PlanError::DurationOverflow { seconds: w[0] });
    }
    Ok(Timing {
        row_times,
        points,
        runs,
    })
}

/// Hops shorter than this, relative to the rows' largest |value| (at least 1), are
/// repeats: round-off of the same row, which has no direction.
pub const REPEAT: f64 = 1e-12;

/// The unit direction from `a` to `b`, `None` for a repeated row (see [`REPEAT`]).
fn direction(a: &[f64], b: &[f64]) -> Option<Vec<f64>> {
    let d: Vec<f64> = b.iter().zip(a).map(|(x, y)| x - y).collect();
    let norm = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    let scale = a.iter().chain(b).fold(1.0f64, |m, x| m.max(x.abs()));
    (norm > REPEAT * scale).then(|| d.iter().map(|x| x / norm).collect())
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits(v: &[(f64, f64)]) -> Vec<JointLimit> {
        v.iter()
            .map(|&(vel, acc)| JointLimit::new("j", vel, acc).unwrap())
            .collect()
    }

    /// Found by the `ros_timing` fuzz target: a subnormal acceleration and rows 1e59
    /// apart gave infinite row times inside a run whose total was finite.
    #[test]
    fn extreme_limits_are_refused_not_timed_to_infinity() {
        let rows = [
            vec![4.8347552101353e-310],
            vec![2.0005881264805794],
            vec![2.2203708883603082e58],
            vec![3.552594379186206e59],
            vec![3.552594319323099e59],
        ];
        let r = time_parameterize(
            &rows,
            &limits(&[(2.7663594384119115e-148, 1.390671161043746e-309)]),
        );
        assert!(
            matches!(r, Err(PlanError::DurationOverflow { .. })),
            "{r:?}"
        );
    }

    #[test]
    fn one_segment_takes_the_least_time_the_limits_allow() {
        // Trapezoid: 2 rad at 1 rad/s, 1 rad/s²: 1 s up, 1 s cruise, 1 s down.
        let t = time_parameterize(&[vec![0.0], vec![2.0]], &limits(&[(1.0, 1.0)])).unwrap();
        assert!((t.duration() - 3.0).abs() < 1e-12);
        // Triangle: 0.5 rad, 1 rad/s², peak √0.5 < 1: 2·√0.5 s.
        let t = time_parameterize(&[vec![0.0], vec![0.5]], &limits(&[(1.0, 1.0)])).unwrap();
        assert!((t.duration() - 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
        // Two joints: the slower one limits, the other follows in proportion.
        let t = time_parameterize(
            &[vec![0.0, 0.0], vec![1.0, -4.0]],
            &limits(&[(1.0, 10.0), (2.0, 10.0)]),
        )
        .unwrap();
        // Joint 2 moves 4 at ≤ 2 rad/s and ≤ 10 rad/s²: 4/2 + 2/10 = 2.2 s.
        assert!((t.duration() - 2.2).abs() < 1e-12, "{}", t.duration());
    }

    #[test]
    fn collinear_rows_are_one_run_and_corners_stop() {
        let l = limits(&[(1.0, 1.0), (1.0, 1.0)]);
        let straight: Vec<Vec<f64>> = (0..=10).map(|i| vec![0.2 * f64::from(i), 0.0]).collect();
        let whole = time_parameterize(&[vec![0.0, 0.0], vec![2.0, 0.0]], &l).unwrap();
        let sampled = time_parameterize(&straight, &l).unwrap();
        assert_eq!(sampled.runs, 1);
        assert!((sampled.duration() - whole.duration()).abs() < 1e-12);
        let corner =
            time_parameterize(&[vec![0.0, 0.0], vec![2.0, 0.0], vec![2.0, 2.0]], &l).unwrap();
        assert_eq!(corner.runs, 2);
        assert!((corner.duration() - 2.0 * whole.duration()).abs() < 1e-12);
        let at_corner = corner
            .points
            .iter()
            .find(|p| p.positions == [2.0, 0.0])
            .unwrap();
        assert_eq!(at_corner.velocities, [0.0, 0.0]);
    }

    #[test]
    fn a_duration_beyond_f64_is_an_error() {
        let l = [JointLimit::new("q", 1e-320, 1.0).unwrap()];
        assert!(matches!(
            time_parameterize(&[vec![0.0], vec![1.0]], &l),
            Err(PlanError::DurationOverflow { .. })
        ));
    }

    #[test]
    fn bad_limits_are_refused() {
        for (v, a) in [
            (0.0, 1.0),
            (1.0, -1.0),
            (f64::NAN, 1.0),
            (1.0, f64::INFINITY),
        ] {
            assert!(matches!(
                JointLimit::new("q", v, a),
                Err(PlanError::InvalidLimit { .. })
            ));
        }
    }
}
