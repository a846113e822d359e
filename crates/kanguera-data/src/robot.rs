//! [`HandRobot`]: the Kanguera hand as a data set records it in its layout (and so every
//! map trained on it), and [`HandRowModel`], the one place a hand row is computed from
//! its 16 actuated angles — for the data sets' rows and for any row a planner makes.

use crate::DataError;
use crate::layout::DIM;
use kanguera_model::{Digit, FingertipForces, Hand, JointId, Link, NUM_ACTUATED, PalmOrientation};
use nalgebra::Vector3;
use stragen_groups::RobotRecord;

/// The hand as a data set records it: the hand's own model ([`Hand::kanguera`]) with the
/// palm orientation and grip force its torques were computed under.
///
/// In the layout's JSON: `"robot": {"kind": "kanguera", "settings": {"palm_rpy": [0, 0, 0],
/// "grip_force": 0}}`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HandRobot {
    /// Palm orientation, roll-pitch-yaw (rad).
    pub palm_rpy: [f64; 3],
    /// Grip force each fingertip exerts (N).
    pub grip_force: f64,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Settings {
    palm_rpy: [f64; 3],
    grip_force: f64,
}

impl HandRobot {
    /// The record's `kind`.
    pub const KIND: &'static str = "kanguera";

    /// As a layout records it.
    pub fn record(&self) -> RobotRecord {
        let serde_json::Value::Object(settings) = serde_json::to_value(Settings {
            palm_rpy: self.palm_rpy,
            grip_force: self.grip_force,
        })
        .expect("settings serialize") else {
            unreachable!("a struct serializes to an object")
        };
        RobotRecord {
            settings,
            ..RobotRecord::new(HandRobot::KIND)
        }
    }

    /// Reads a record back.
    ///
    /// # Errors
    /// [`DataError::RobotRecord`] for a record of another kind or without settings.
    pub fn from_record(record: &RobotRecord) -> Result<HandRobot, DataError> {
        let s: Settings = record
            .settings_of(HandRobot::KIND)
            .map_err(|problem| DataError::RobotRecord { problem })?;
        Ok(HandRobot {
            palm_rpy: s.palm_rpy,
            grip_force: s.grip_force,
        })
    }

    /// The rows' model on `hand`.
    ///
    /// # Errors
    /// As [`HandRowModel::new`].
    pub fn rows(&self, hand: &Hand) -> Result<HandRowModel, DataError> {
        HandRowModel::new(hand, self.palm_rpy, self.grip_force)
    }
}

/// A hand row from its 16 actuated angles: the coupled θ4 = c·θ3, the fingertips by the
/// forward kinematics, the static torques under gravity (palm orientation) and the grip
/// force — exactly as every row of a [`crate::Dataset`] is made.
#[derive(Debug, Clone)]
pub struct HandRowModel {
    hand: Hand,
    palm: PalmOrientation,
    grip_force: f64,
}

impl HandRowModel {
    /// The rows of `hand` with the palm at `palm_rpy` and fingertips pressing with
    /// `grip_force` N.
    ///
    /// # Errors
    /// [`DataError::NotFinite`], [`DataError::InvalidParameter`] for a negative grip
    /// force, [`DataError::Model`] for a palm orientation the model refuses.
    pub fn new(
        hand: &Hand,
        palm_rpy: [f64; 3],
        grip_force: f64,
    ) -> Result<HandRowModel, DataError> {
        crate::dataset::check_non_negative("grip force", grip_force)?;
        if let Some(&bad) = palm_rpy.iter().find(|v| !v.is_finite()) {
            return Err(DataError::NotFinite {
                what: "palm orientation",
                value: bad,
            });
        }
        let [roll, pitch, yaw] = palm_rpy;
        let palm =
            PalmOrientation::from_rpy(roll, pitch, yaw).map_err(|source| DataError::Model {
                context: "palm orientation".to_owned(),
                source,
            })?;
        Ok(HandRowModel {
            hand: hand.clone(),
            palm,
            grip_force,
        })
    }

    /// The hand.
    pub fn hand(&self) -> &Hand {
        &self.hand
    }

    /// The layout columns of the 16 actuated angles ([`JointId::actuated`] order): what
    /// every other column follows from.
    pub fn joint_columns(&self) -> Vec<usize> {
        JointId::actuated().map(|j| 15 + j.index()).collect()
    }

    /// Their limits `(lower, upper)`, rad.
    pub fn joint_limits(&self) -> Vec<(f64, f64)> {
        JointId::actuated()
            .map(|j| {
                let l = self.hand.limits(j);
                (l.lower, l.upper)
            })
            .collect()
    }

    /// The columns the model computes: positions, the coupled θ4 of the fingers, torques.
    pub fn computed_columns(&self) -> Vec<usize> {
        let joints = self.joint_columns();
        (0..DIM).filter(|c| !joints.contains(c)).collect()
    }

    /// Writes the whole row of the 16 actuated angles into `out` ([`DIM`] values).
    ///
    /// # Errors
    /// [`DataError::Model`] for an angle that is not finite or outside its limits.
    pub fn row_from_actuated(
        &self,
        actuated: &[f64; NUM_ACTUATED],
        out: &mut [f64],
    ) -> Result<(), DataError> {
        assert_eq!(out.len(), DIM, "a Kanguera row has {DIM} values");
        let q = self
            .hand
            .expand(actuated)
            .map_err(|source| DataError::Model {
                context: "the actuated angles".to_owned(),
                source,
            })?;
        let frames = self.hand.forward(&q);
        for (d, tip) in frames.fingertips().iter().enumerate() {
            out[3 * d..3 * d + 3].copy_from_slice(tip.coords.as_slice());
        }
        out[15..35].copy_from_slice(q.as_array());
        let forces: Option<FingertipForces> = (self.grip_force > 0.0).then(|| {
            Digit::ALL.map(|d| {
                let normal = frames.get(d, Link::Phalanx3).rotation * Vector3::new(0.0, 0.0, -1.0);
                (self.grip_force * normal).into()
            })
        });
        let torques = self
            .hand
            .static_torques_at(&frames, &self.palm, forces.as_ref())
            .expect("forces are finite (checked)");
        out[35..55].copy_from_slice(&torques);
        Ok(())
    }

    /// Computes `row`'s other columns from its 16 actuated angle columns.
    ///
    /// # Errors
    /// As [`HandRowModel::row_from_actuated`].
    pub fn complete_row(&self, row: &mut [f64]) -> Result<(), DataError> {
        let mut actuated = [0.0; NUM_ACTUATED];
        for (slot, c) in actuated.iter_mut().zip(self.joint_columns()) {
            *slot = row[c];
        }
        self.row_from_actuated(&actuated, row)
    }
}
