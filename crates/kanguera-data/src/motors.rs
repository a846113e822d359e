//! The last step of the bird's-eye view: joint angles → motor angles through the cams.
//!
//! A planned trajectory (or any rows of the hand's layout) gives the 16 actuated joint
//! angles; each drives its flexor cable through its designed cam
//! ([`kanguera_model::Cam`]), and [`MotorDrives::motor_angles`] inverts that
//! transmission row by row: the motor angle that puts the joint at the planned angle.

use crate::error::DataError;
use kanguera_model::{Cable, Cam, CamParams, Hand, JointId, Transmission};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;
use stragen_groups::fsio::write_atomic;

/// The flexor cam drive of each of the hand's 16 actuated joints, in
/// [`JointId::actuated`] order.
#[derive(Debug, Clone)]
pub struct MotorDrives {
    drives: Vec<(JointId, Transmission<Cam>)>,
}

impl MotorDrives {
    /// The flexor cams of `hand`, each designed with `cam` ([`Hand::drives`]).
    ///
    /// # Errors
    /// [`DataError::Model`] when a cam cannot be designed for a joint.
    pub fn flexors(hand: &Hand, cam: &CamParams) -> Result<MotorDrives, DataError> {
        let drives = JointId::actuated()
            .map(|joint| {
                hand.drives(joint, Cable::Flexor, cam)
                    .map(|d| (joint, d.cam))
                    .map_err(|source| DataError::Model {
                        context: format!("the flexor cam of {joint}"),
                        source,
                    })
            })
            .collect::<Result<_, _>>()?;
        Ok(MotorDrives { drives })
    }

    /// The drives, in [`JointId::actuated`] order.
    pub fn drives(&self) -> &[(JointId, Transmission<Cam>)] {
        &self.drives
    }

    /// The motor columns' names: `A.theta1.motor_rad` … (rad).
    pub fn column_names(&self) -> Vec<String> {
        self.drives
            .iter()
            .map(|(joint, _)| format!("{joint}.motor_rad"))
            .collect()
    }

    /// The motor angle (rad) of every drive at every row; the rows hold the hand's joint
    /// angle columns among `columns` (found by name, `A.theta1` …). An angle outside its
    /// joint's range (a node is an average of noisy samples) is clamped to it first.
    ///
    /// # Errors
    /// [`DataError::MissingColumn`], [`DataError::RowWidth`], [`DataError::Model`] if
    /// a transmission cannot be inverted.
    pub fn motor_angles(
        &self,
        columns: &[String],
        rows: &[Vec<f64>],
    ) -> Result<Vec<Vec<f64>>, DataError> {
        let index: Vec<usize> = self
            .drives
            .iter()
            .map(|(joint, _)| {
                let name = joint.to_string();
                columns
                    .iter()
                    .position(|c| *c == name)
                    .ok_or(DataError::MissingColumn { name })
            })
            .collect::<Result<_, _>>()?;
        rows.iter()
            .enumerate()
            .map(|(r, row)| {
                if row.len() != columns.len() {
                    return Err(DataError::RowWidth {
                        row: r,
                        expected: columns.len(),
                        got: row.len(),
                    });
                }
                self.drives
                    .iter()
                    .zip(&index)
                    .map(|((joint, drive), &c)| {
                        let limits = drive.limits();
                        let theta = row[c].clamp(limits.lower, limits.upper);
                        drive.motor_angle(theta).map_err(|source| DataError::Model {
                            context: format!("row {r}: the motor angle of {joint}"),
                            source,
                        })
                    })
                    .collect()
            })
            .collect()
    }

    /// Writes [`MotorDrives::motor_angles`] as CSV (atomically): `step[,time_s],
    /// A.theta1.motor_rad,…`, with the rows' times when given (one per row).
    ///
    /// # Errors
    /// As [`MotorDrives::motor_angles`]; [`DataError::RowWidth`] for times of another
    /// length than the rows; [`DataError::Write`].
    pub fn write_csv(
        &self,
        path: &Path,
        columns: &[String],
        rows: &[Vec<f64>],
        times: Option<&[f64]>,
    ) -> Result<(), DataError> {
        let out = self.csv_text(columns, rows, times)?;
        write_atomic(path, |w| w.write_all(out.as_bytes()))?;
        Ok(())
    }

    /// The CSV text [`MotorDrives::write_csv`] writes.
    ///
    /// # Errors
    /// As [`MotorDrives::write_csv`], but for the write.
    pub fn csv_text(
        &self,
        columns: &[String],
        rows: &[Vec<f64>],
        times: Option<&[f64]>,
    ) -> Result<String, DataError> {
        if let Some(times) = times
            && times.len() != rows.len()
        {
            return Err(DataError::RowWidth {
                row: 0,
                expected: rows.len(),
                got: times.len(),
            });
        }
        let motors = self.motor_angles(columns, rows)?;
        let mut out = String::from("step");
        if times.is_some() {
            out.push_str(",time_s");
        }
        for name in self.column_names() {
            write!(out, ",{name}").expect("a String grows");
        }
        out.push('\n');
        for (k, row) in motors.iter().enumerate() {
            write!(out, "{k}").expect("a String grows");
            if let Some(times) = times {
                write!(out, ",{}", times[k]).expect("a String grows");
            }
            for m in row {
                write!(out, ",{m}").expect("a String grows");
            }
            out.push('\n');
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::column_names;

    #[test]
    fn motor_angles_drive_the_joints_to_the_rows_angles() {
        let hand = Hand::kanguera();
        let drives = MotorDrives::flexors(&hand, &CamParams::default()).unwrap();
        let columns: Vec<String> = column_names();
        let data = crate::DatasetParams::new("sequential".parse().unwrap(), 20)
            .check(&hand)
            .unwrap();
        let rows: Vec<Vec<f64>> = data.rows().collect();
        let motors = drives.motor_angles(&columns, &rows).unwrap();
        assert_eq!(motors.len(), rows.len());
        for (row, m) in rows.iter().zip(&motors) {
            for ((joint, drive), &phi) in drives.drives().iter().zip(m) {
                let c = columns
                    .iter()
                    .position(|c| *c == joint.to_string())
                    .unwrap();
                let limits = drive.limits();
                let want = row[c].clamp(limits.lower, limits.upper);
                let got = drive.joint_angle(phi).unwrap();
                assert!((got - want).abs() < 1e-9, "{joint}: {got} for {want}");
            }
        }
        // Columns by name, in any order; a missing one named.
        let reversed: Vec<String> = columns.iter().rev().cloned().collect();
        let rev_rows: Vec<Vec<f64>> = rows
            .iter()
            .map(|r| r.iter().rev().copied().collect())
            .collect();
        assert_eq!(drives.motor_angles(&reversed, &rev_rows).unwrap(), motors);
        let err = drives.motor_angles(&columns[..20], &rows).unwrap_err();
        assert!(matches!(err, DataError::MissingColumn { .. }), "{err}");
        assert!(matches!(
            drives.motor_angles(&columns, &[vec![0.0; 3]]),
            Err(DataError::RowWidth { .. })
        ));
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("m.csv");
        let times: Vec<f64> = (0..rows.len()).map(|k| k as f64 * 0.1).collect();
        drives
            .write_csv(&file, &columns, &rows, Some(&times))
            .unwrap();
        let text = std::fs::read_to_string(&file).unwrap();
        assert!(text.starts_with("step,time_s,A.theta1.motor_rad,"));
        assert_eq!(text.lines().count(), rows.len() + 1);
        assert!(
            drives
                .write_csv(&file, &columns, &rows, Some(&times[1..]))
                .is_err()
        );
    }
}
