//! Trajectories in the shape of ROS's `trajectory_msgs/JointTrajectory`, as JSON and
//! YAML (what `ros2 topic pub` and `rosbag` tools read, and what a
//! `FollowJointTrajectory` action goal carries).
//!
//! ```yaml
//! joint_names: ["shoulder", "elbow"]
//! points:
//! - positions: [0, 0]
//!   velocities: [0, 0]
//!   accelerations: [2, 1]
//!   time_from_start: {sec: 0, nanosec: 0}
//! ```
//!
//! The points are [`Timing::points`]: between two of them every joint moves at constant
//! acceleration, which the cubic interpolation of ROS controllers (positions and
//! velocities) reproduces exactly. Times are rounded to the nanosecond; a point that
//! rounds to the time of the one before replaces it (when it is at the same place to
//! round-off: limits so high that the robot would move within a nanosecond are an error),
//! so times increase strictly.

use crate::{PlanError, Timing};
use serde_json::{Value, json};
use std::fmt::Write as _;

/// `time_from_start` of `seconds`: whole seconds and nanoseconds (< 10⁹).
pub fn ros_duration(seconds: f64) -> (i64, u32) {
    let total = (seconds * 1e9).round() as i64;
    (
        total.div_euclid(1_000_000_000),
        total.rem_euclid(1_000_000_000) as u32,
    )
}

/// The `JointTrajectory` of `timing` for the joints `joint_names` (one per column of
/// the timed rows), as JSON.
///
/// # Errors
/// [`PlanError::WrongWidth`] if the names are not one per joint of the timing,
/// [`PlanError::DurationOverflow`] beyond `time_from_start`'s range (about 292 years),
/// [`PlanError::TooFast`] if two points apart rounded to the same nanosecond.
pub fn joint_trajectory(joint_names: &[String], timing: &Timing) -> Result<Value, PlanError> {
    let width = timing.points.first().map_or(0, |p| p.positions.len());
    if joint_names.len() != width {
        return Err(PlanError::WrongWidth {
            what: "the joint names".into(),
            expected: width,
            got: joint_names.len(),
        });
    }
    let duration = timing.duration();
    if !(duration * 1e9).is_finite() || duration * 1e9 >= 9.2e18 {
        return Err(PlanError::DurationOverflow { seconds: duration });
    }
    let mut points: Vec<(i64, Value)> = Vec::with_capacity(timing.points.len());
    for p in &timing.points {
        let (sec, nanosec) = ros_duration(p.time);
        let key = sec * 1_000_000_000 + i64::from(nanosec);
        let point = json!({
            "positions": p.positions,
            "velocities": p.velocities,
            "accelerations": p.accelerations,
            "time_from_start": {"sec": sec, "nanosec": nanosec},
        });
        match points.last_mut() {
            Some(last) if last.0 == key => {
                // Only round-off may be merged: a point that moved is an error.
                let moved = last.1["positions"]
                    .as_array()
                    .into_iter()
                    .flatten()
                    .zip(&p.positions)
                    .any(|(a, b)| {
                        let a = a.as_f64().unwrap_or(f64::NAN);
                        (a - b).abs() > 1e-9 * (1.0 + b.abs()) || a.is_nan()
                    });
                if moved {
                    return Err(PlanError::TooFast { time: p.time });
                }
                last.1 = point;
            }
            _ => points.push((key, point)),
        }
    }
    Ok(json!({
        "joint_names": joint_names,
        "points": points.into_iter().map(|(_, p)| p).collect::<Vec<_>>(),
    }))
}

/// A `JointTrajectory` made by [`joint_trajectory`], as YAML (block lists of points,
/// flow lists of numbers; names quoted).
pub fn to_yaml(trajectory: &Value) -> String {
    let list = |v: &Value| {
        let items: Vec<String> = v
            .as_array()
            .map(|a| a.iter().map(Value::to_string).collect())
            .unwrap_or_default();
        format!("[{}]", items.join(", "))
    };
    let mut s = String::from("joint_names:\n");
    for name in trajectory["joint_names"].as_array().into_iter().flatten() {
        let _ = writeln!(s, "- {name}");
    }
    s.push_str("points:\n");
    for p in trajectory["points"].as_array().into_iter().flatten() {
        let _ = writeln!(s, "- positions: {}", list(&p["positions"]));
        let _ = writeln!(s, "  velocities: {}", list(&p["velocities"]));
        let _ = writeln!(s, "  accelerations: {}", list(&p["accelerations"]));
        let t = &p["time_from_start"];
        let _ = writeln!(
            s,
            "  time_from_start: {{sec: {}, nanosec: {}}}",
            t["sec"], t["nanosec"]
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{JointLimit, time_parameterize};

    #[test]
    fn durations_split_into_seconds_and_nanoseconds() {
        assert_eq!(ros_duration(0.0), (0, 0));
        assert_eq!(ros_duration(1.5), (1, 500_000_000));
        assert_eq!(ros_duration(2.999_999_999_9), (3, 0));
    }

    #[test]
    fn yaml_lists_every_point() {
        let limits = [
            JointLimit::new("a", 1.0, 1.0).unwrap(),
            JointLimit::new("b", 1.0, 1.0).unwrap(),
        ];
        let timing = time_parameterize(&[vec![0.0, 0.0], vec![2.0, 1.0]], &limits).unwrap();
        let names = vec!["a".to_owned(), "b \"quoted\"".to_owned()];
        let t = joint_trajectory(&names, &timing).unwrap();
        let yaml = to_yaml(&t);
        assert!(
            yaml.starts_with("joint_names:\n- \"a\"\n- \"b \\\"quoted\\\"\"\npoints:\n"),
            "{yaml}"
        );
        assert_eq!(
            yaml.matches("- positions: ").count(),
            t["points"].as_array().unwrap().len()
        );
        assert!(
            yaml.ends_with("time_from_start: {sec: 3, nanosec: 0}\n"),
            "{yaml}"
        );
        assert!(joint_trajectory(&names[..1], &timing).is_err());
        // Limits so high that the motion takes under a nanosecond.
        let fast = [
            JointLimit::new("a", 1e300, 1e300).unwrap(),
            JointLimit::new("b", 1e300, 1e300).unwrap(),
        ];
        let timing = time_parameterize(&[vec![0.0, 0.0], vec![2.0, 1.0]], &fast).unwrap();
        assert!(matches!(
            joint_trajectory(&names, &timing),
            Err(PlanError::TooFast { .. })
        ));
    }
}
