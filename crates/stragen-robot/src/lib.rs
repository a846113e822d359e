//! STRAGEN plans on a robot: where the map crates (`stragen-*`, which know no robot) meet
//! the robot crates (`kanguera-*`, which know no map).
//!
//! * [`is_hand_layout`] — whether a map's layout is the Kanguera hand's.
//! * [`time_hand_trajectory`] — a hand trajectory timed on the hand's 16 independent URDF
//!   joints (`A_theta1`, `A_theta2_proximal`, …, as its exported URDF names them) under
//!   velocity and acceleration limits, with the ROS `JointTrajectory` on those joints:
//!   what `stragen plan --ros` writes for a hand map and what the pipeline replays in
//!   MuJoCo.
//! * [`hand_motor_angles`] — the joint angles of a trajectory → the motor angles through
//!   the cams ([`kanguera_data::MotorDrives`]).
//! * [`robot_model`] — the robot a map records, as its planner's model
//!   ([`stragen_plan::StateModel`]): every planned row a state of the robot.
//! * [`collision`] — a URDF robot's collision checks as a planner's
//!   [`stragen_plan::Validity`]: plans free of self-collisions and obstacles.
//! * [`view`] — the viewer's bridge: a map as a graph, a trajectory as a playback.
//!
//! # Example
//! ```
//! use kanguera_model::Hand;
//! use stragen_map::{MapParams, TrainingSet, train};
//! use stragen_plan::{Method, Planner, Query};
//! let hand = Hand::kanguera();
//! let data = kanguera_data::DatasetParams::new("sequential".parse()?, 200).check(&hand)?;
//! let layout = kanguera_data::layout();
//! let rows: Vec<f64> = data.values();
//! let set = TrainingSet::new(layout.clone(), rows)?;
//! let map = train(&set, &MapParams::default().with_p(0.02).check(&layout)?)?;
//! assert!(stragen_robot::is_hand_layout(map.layout()));
//! let planner = Planner::new(map)?;
//! let from = Query::parse_pairs(&layout, "B.theta2=1.4")?;
//! let to = Query::parse_pairs(&layout, "B.theta2=0")?;
//! let mut t = planner.plan(&from, &to, &Method::default())?;
//! let ros = stragen_robot::time_hand_trajectory(&mut t, None, 20.0)?;
//! assert_eq!(ros.joint_names[0], "A_theta1");
//! assert_eq!(t.times().unwrap().len(), t.rows().len());
//! let motors = stragen_robot::hand_motor_angles(&t)?;
//! assert_eq!(motors.len(), t.rows().len());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod collision;
mod model;
pub mod view;

pub use model::{
    HandStates, RobotStates, RowFunction, UrdfStates, planner_for, robot_model, urdf_of, with_robot,
};

use kanguera_data::{DataError, MotorDrives};
use kanguera_model::{CamParams, Hand};
use stragen_groups::Layout;
use stragen_plan::{ColumnTiming, JointLimit, PlanError, Trajectory, time_parameterize};

/// Everything that can go wrong joining a plan to its robot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    /// The hand's data code refused the rows (a missing joint column, a cam).
    #[error(transparent)]
    Hand(#[from] DataError),
    /// Timing or the ROS message failed.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// The robot's URDF model refused the rows (an actuated joint without a column).
    #[error(transparent)]
    Urdf(#[from] urdf_model::UrdfError),
    /// The map's URDF robot could not be opened (missing, changed, an unreadable record).
    #[error(transparent)]
    UrdfData(#[from] urdf_data::DataError),
    /// The robot's columns are not the map's.
    #[error("the robot {robot} does not fit the map: {problem}")]
    Columns {
        /// The robot.
        robot: String,
        /// How its columns differ.
        problem: String,
    },
    /// A robot record of a kind no model here reads.
    #[error(
        "the map records a robot of kind `{kind}`, which this build cannot model (known: urdf, kanguera)"
    )]
    UnknownRobot {
        /// The record's kind.
        kind: String,
    },
    /// Collision geometry, an SRDF or a scene that cannot be read.
    #[error(transparent)]
    Collision(#[from] robot_collision::CollisionError),
    /// Collision checking asked of a map whose robot has no collision model here.
    #[error(
        "collision checking needs the URDF robot a map records (or --urdf): this map records {robot}"
    )]
    NoCollisionModel {
        /// What the map records.
        robot: String,
    },
    /// A group chosen to draw a map's nodes has no subgroup of three columns.
    #[error("group `{group}`: no subgroup of three columns (x, y, z) to draw the nodes at")]
    NoPointGroup {
        /// The group.
        group: String,
    },
}

/// Whether `layout` is the Kanguera hand's ([`kanguera_data::layout`]): the same groups,
/// subgroups, columns and units (whatever robot record it carries).
pub fn is_hand_layout(layout: &Layout) -> bool {
    layout.same_columns(&kanguera_data::layout())
}

/// A ROS `trajectory_msgs/JointTrajectory` ([`stragen_plan::ros::JointTrajectoryMessage`])
/// builds it, with its joint names.
#[derive(Debug, Clone, PartialEq)]
pub struct HandJointTrajectory {
    /// The hand's 16 independent URDF joints.
    pub joint_names: Vec<String>,
    /// The message.
    pub message: stragen_plan::ros::JointTrajectoryMessage,
    /// The profile on those joints (not the trajectory's own columns, so it is not
    /// stored in the trajectory: its row times are).
    pub timing: ColumnTiming,
}

/// Times a hand trajectory on the hand's URDF joints: each row's actuated angles
/// (clamped to the hand's limits, [`kanguera_data::urdf_rows`]) as the positions of the
/// 16 independent URDF joints, every joint limited to `velocity` rad/s (default: the
/// exported URDF's [`kanguera_model::urdf::JOINT_VELOCITY_LIMIT`]) and `acceleration`
/// rad/s². Sets the trajectory's row times (`Trajectory::times`; `Trajectory::timing`,
/// which profiles the trajectory's own columns, is cleared) and returns the profile on
/// the URDF joints with the ROS message.
///
/// # Errors
/// [`RobotError::Hand`] for rows without the hand's angle columns,
/// [`RobotError::Plan`] for invalid limits or a duration ROS cannot carry.
pub fn time_hand_trajectory(
    t: &mut Trajectory,
    velocity: Option<f64>,
    acceleration: f64,
) -> Result<HandJointTrajectory, RobotError> {
    let rows = kanguera_data::urdf_rows(&Hand::kanguera(), t.columns(), t.rows())?;
    let velocity = velocity.unwrap_or(kanguera_model::urdf::JOINT_VELOCITY_LIMIT);
    let limits = rows
        .joints
        .iter()
        .map(|j| JointLimit::new(j, velocity, acceleration))
        .collect::<Result<Vec<_>, _>>()?;
    let timing = time_parameterize(&rows.q, &limits)?;
    let message = stragen_plan::ros::JointTrajectoryMessage::new(&rows.joints, &timing)?;
    t.set_times(timing.row_times.clone())?;
    Ok(HandJointTrajectory {
        message,
        timing: ColumnTiming {
            columns: rows.joints.clone(),
            limits,
            timing,
        },
        joint_names: rows.joints,
    })
}

/// The motor angle (rad) of each of the 16 flexor cams at every row of a hand
/// trajectory ([`MotorDrives::motor_angles`] with the default cams).
///
/// # Errors
/// [`RobotError::Hand`].
pub fn hand_motor_angles(t: &Trajectory) -> Result<Vec<Vec<f64>>, RobotError> {
    let drives = MotorDrives::flexors(&Hand::kanguera(), &CamParams::default())?;
    Ok(drives.motor_angles(t.columns(), t.rows())?)
}

/// Writes [`hand_motor_angles`] as CSV (`step[,time_s],A.theta1.motor_rad,…`),
/// atomically, with the trajectory's row times when it is timed.
///
/// # Errors
/// [`RobotError::Hand`] (including the write).
pub fn write_hand_motor_csv(
    t: &Trajectory,
    path: impl AsRef<std::path::Path>,
) -> Result<(), RobotError> {
    let text = hand_motor_csv(t)?;
    stragen_groups::fsio::write_atomic(path.as_ref(), |w| {
        std::io::Write::write_all(w, text.as_bytes())
    })
    .map_err(|e| RobotError::Hand(e.into()))
}

/// The CSV text [`write_hand_motor_csv`] writes.
///
/// # Errors
/// [`RobotError::Hand`].
pub fn hand_motor_csv(t: &Trajectory) -> Result<String, RobotError> {
    let drives = MotorDrives::flexors(&Hand::kanguera(), &CamParams::default())?;
    Ok(drives.csv_text(t.columns(), t.rows(), t.times())?)
}
