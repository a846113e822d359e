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
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// `time_from_start` of `seconds`: whole seconds and nanoseconds (< 10⁹).
pub fn ros_duration(seconds: f64) -> (i64, u32) {
    let total = (seconds * 1e9).round() as i64;
    (
        total.div_euclid(1_000_000_000),
        total.rem_euclid(1_000_000_000) as u32,
    )
}

/// `builtin_interfaces/Duration`: `sec` is an int32 in ROS 2 (and ROS 1), so a
/// trajectory lasts at most 2³¹ − 1 s (about 68 years).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RosDuration {
    /// Nanoseconds, < 10⁹.
    pub nanosec: u32,
    /// Whole seconds.
    pub sec: i32,
}

/// `trajectory_msgs/JointTrajectoryPoint` (fields in the order the JSON writes them).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectoryPoint {
    /// Joint accelerations (units/s²).
    pub accelerations: Vec<f64>,
    /// Joint positions.
    pub positions: Vec<f64>,
    /// Time from the trajectory's start.
    pub time_from_start: RosDuration,
    /// Joint velocities (units/s).
    pub velocities: Vec<f64>,
}

/// `trajectory_msgs/JointTrajectory` (without its header, which the sender stamps).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTrajectoryMessage {
    /// One name per joint.
    pub joint_names: Vec<String>,
    /// The points, times strictly increasing.
    pub points: Vec<JointTrajectoryPoint>,
}

impl JointTrajectoryMessage {
    /// The message of `timing` for the joints `joint_names` (one per column of the
    /// timed rows).
    ///
    /// # Errors
    /// [`PlanError::WrongWidth`] if the names are not one per joint of the timing,
    /// [`PlanError::DurationOverflow`] beyond `Duration.sec`'s int32 range (about 68
    /// years), [`PlanError::TooFast`] if two points apart rounded to the same nanosecond.
    pub fn new(
        joint_names: &[String],
        timing: &Timing,
    ) -> Result<JointTrajectoryMessage, PlanError> {
        let width = timing.points.first().map_or(0, |p| p.positions.len());
        if joint_names.len() != width {
            return Err(PlanError::WrongWidth {
                what: "the joint names".into(),
                expected: width,
                got: joint_names.len(),
            });
        }
        let duration = timing.duration();
        if !(duration.is_finite() && duration.round() <= f64::from(i32::MAX)) {
            return Err(PlanError::DurationOverflow { seconds: duration });
        }
        let mut points: Vec<(i64, JointTrajectoryPoint)> = Vec::with_capacity(timing.points.len());
        for p in &timing.points {
            let (sec, nanosec) = ros_duration(p.time);
            let key = sec * 1_000_000_000 + i64::from(nanosec);
            let sec = i32::try_from(sec)
                .map_err(|_| PlanError::DurationOverflow { seconds: duration })?;
            let point = JointTrajectoryPoint {
                accelerations: p.accelerations.clone(),
                positions: p.positions.clone(),
                time_from_start: RosDuration { nanosec, sec },
                velocities: p.velocities.clone(),
            };
            match points.last_mut() {
                Some(last) if last.0 == key => {
                    // Only round-off may be merged: a point that moved is an error.
                    let moved = last
                        .1
                        .positions
                        .iter()
                        .zip(&p.positions)
                        .any(|(a, b)| (a - b).abs() > 1e-9 * (1.0 + b.abs()) || a.is_nan());
                    if moved {
                        return Err(PlanError::TooFast { time: p.time });
                    }
                    last.1 = point;
                }
                _ => points.push((key, point)),
            }
        }
        Ok(JointTrajectoryMessage {
            joint_names: joint_names.to_vec(),
            points: points.into_iter().map(|(_, p)| p).collect(),
        })
    }

    /// The message as JSON (pretty-printed).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a message serializes")
    }

    /// The message as YAML (block lists of points, flow lists of numbers written as JSON
    /// writes them; names quoted).
    pub fn to_yaml(&self) -> String {
        let number = |x: &f64| serde_json::to_string(x).expect("a number serializes");
        let list = |v: &[f64]| format!("[{}]", v.iter().map(number).collect::<Vec<_>>().join(", "));
        let mut s = String::from("joint_names:\n");
        for name in &self.joint_names {
            let _ = writeln!(
                s,
                "- {}",
                serde_json::to_string(name).expect("a string serializes")
            );
        }
        s.push_str("points:\n");
        for p in &self.points {
            let _ = writeln!(s, "- positions: {}", list(&p.positions));
            let _ = writeln!(s, "  velocities: {}", list(&p.velocities));
            let _ = writeln!(s, "  accelerations: {}", list(&p.accelerations));
            let t = p.time_from_start;
            let _ = writeln!(
                s,
                "  time_from_start: {{sec: {}, nanosec: {}}}",
                t.sec, t.nanosec
            );
        }
        s
    }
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
        let t = JointTrajectoryMessage::new(&names, &timing).unwrap();
        let yaml = t.to_yaml();
        assert!(
            yaml.starts_with("joint_names:\n- \"a\"\n- \"b \\\"quoted\\\"\"\npoints:\n"),
            "{yaml}"
        );
        assert_eq!(yaml.matches("- positions: ").count(), t.points.len());
        assert!(
            yaml.ends_with("time_from_start: {sec: 3, nanosec: 0}\n"),
            "{yaml}"
        );
        assert!(JointTrajectoryMessage::new(&names[..1], &timing).is_err());
        let back: JointTrajectoryMessage = serde_json::from_str(&t.to_json()).unwrap();
        assert_eq!(back, t);
        // ROS's Duration.sec is an int32: 2³¹ s is refused, 2³¹ − 1 accepted.
        let slow = |seconds: f64| {
            let one = [JointLimit::new("a", 1.0, 1.0).unwrap()];
            let mut timing = time_parameterize(&[vec![0.0], vec![1.0]], &one).unwrap();
            timing.points.last_mut().unwrap().time = seconds;
            JointTrajectoryMessage::new(&names[..1], &timing)
        };
        assert!(slow(2_147_483_647.0).is_ok());
        assert!(matches!(
            slow(2_147_483_648.0),
            Err(PlanError::DurationOverflow { .. })
        ));
        // Limits so high that the motion takes under a nanosecond.
        let fast = [
            JointLimit::new("a", 1e300, 1e300).unwrap(),
            JointLimit::new("b", 1e300, 1e300).unwrap(),
        ];
        let timing = time_parameterize(&[vec![0.0, 0.0], vec![2.0, 1.0]], &fast).unwrap();
        assert!(matches!(
            JointTrajectoryMessage::new(&names, &timing),
            Err(PlanError::TooFast { .. })
        ));
    }
}
