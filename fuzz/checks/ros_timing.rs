//! Time parameterization under joint limits and the ROS message made of it never panic,
//! whatever rows and limits: an accepted timing has one finite, non-decreasing time per
//! row, and its `trajectory_msgs/JointTrajectory` has `Duration.sec` within ROS's int32
//! and strictly increasing times (or the message is refused with a typed error).
//!
//! Input: byte 0 the number of joints (1–4), byte 1 the number of rows (1–16); then
//! little-endian f64s: each joint's velocity and acceleration limit, then the rows.
//!
//! Shared by the fuzz target `fuzz/fuzz_targets/ros_timing.rs` and the corpus replay
//! `crates/stragen-plan/tests/fuzz_corpus.rs`, through `fuzz/checks/mod.rs`.

use stragen_plan::ros::JointTrajectoryMessage;
use stragen_plan::{JointLimit, time_parameterize};

pub(crate) fn check(data: &[u8]) -> bool {
    let [joints, rows, rest @ ..] = data else {
        return false;
    };
    let joints = usize::from(*joints % 4) + 1;
    let rows = usize::from(*rows % 16) + 1;
    let mut numbers = rest
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().expect("8 bytes")));
    let names: Vec<String> = (0..joints).map(|j| format!("j{j}")).collect();
    let mut limits = Vec::with_capacity(joints);
    for name in &names {
        let (Some(v), Some(a)) = (numbers.next(), numbers.next()) else {
            return false;
        };
        let Ok(limit) = JointLimit::new(name, v, a) else {
            return false;
        };
        limits.push(limit);
    }
    let table: Vec<Vec<f64>> = (0..rows)
        .map(|_| (0..joints).map(|_| numbers.next().unwrap_or(0.0)).collect())
        .collect();
    let Ok(timing) = time_parameterize(&table, &limits) else {
        return false;
    };
    assert_eq!(timing.row_times.len(), rows);
    assert!(timing.row_times.iter().all(|t| t.is_finite()));
    assert!(timing.row_times.windows(2).all(|w| w[0] <= w[1]));
    let Ok(message) = JointTrajectoryMessage::new(&names, &timing) else {
        return true;
    };
    let mut last = None;
    for p in &message.points {
        let t = (p.time_from_start.sec, p.time_from_start.nanosec);
        assert!(t.0 >= 0 && t.1 < 1_000_000_000);
        assert!(last.is_none_or(|l| l < t), "times strictly increase");
        last = Some(t);
    }
    let _ = message.to_yaml();
    true
}
