//! Rows of the hand's layout in the terms of its exported URDF (`Hand::urdf_string`):
//! what a URDF tool (a viewer, MuJoCo, a ROS controller) plays.

use crate::error::DataError;
use kanguera_model::{Hand, JointId, NUM_ACTUATED};

/// Hand rows in URDF terms.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRows {
    /// The 16 independent URDF joints, in [`JointId::actuated`] order.
    pub joints: Vec<String>,
    /// Per row, those joints' positions (the mimic joints follow from the URDF).
    pub q: Vec<Vec<f64>>,
    /// Per row, the 16 actuated angles as played (clamped to the hand's limits).
    pub theta: Vec<[f64; NUM_ACTUATED]>,
}

/// The URDF joint positions of rows with the hand's joint-angle columns among
/// `columns` (`A.theta1` …; a map's trajectory, a data set). Each row's actuated
/// angles are clamped to their limits first (a node is an average of noisy samples, so
/// it can lie a little outside them); a finger's θ4 follows θ3 through the URDF's
/// `<mimic>`, as in the hand, so the rows' θ4 columns are not read.
///
/// # Errors
/// [`DataError::MissingColumn`] for an actuated angle's column not among `columns`,
/// [`DataError::RowWidth`] for a row of another width.
pub fn urdf_rows(
    hand: &Hand,
    columns: &[String],
    rows: &[Vec<f64>],
) -> Result<UrdfRows, DataError> {
    let index: Vec<usize> = JointId::actuated()
        .map(|joint| {
            let name = format!("{}.{}", joint.digit, joint.joint.name());
            columns
                .iter()
                .position(|c| *c == name)
                .ok_or(DataError::MissingColumn { name })
        })
        .collect::<Result<_, _>>()?;
    let mut out = UrdfRows {
        joints: Vec::new(),
        q: Vec::with_capacity(rows.len()),
        theta: Vec::with_capacity(rows.len()),
    };
    for (r, row) in rows.iter().enumerate() {
        if row.len() != columns.len() {
            return Err(DataError::RowWidth {
                row: r,
                expected: columns.len(),
                got: row.len(),
            });
        }
        let mut theta = [0.0; NUM_ACTUATED];
        for ((k, joint), &c) in JointId::actuated().enumerate().zip(&index) {
            let limits = hand.limits(joint);
            theta[k] = row[c].clamp(limits.lower, limits.upper);
        }
        let coordinates = hand.urdf_coordinates(&theta);
        if out.joints.is_empty() {
            out.joints = coordinates.iter().map(|(n, _)| n.clone()).collect();
        }
        out.q.push(coordinates.iter().map(|(_, v)| *v).collect());
        out.theta.push(theta);
    }
    if out.joints.is_empty() {
        out.joints = hand
            .urdf_coordinates(&[0.0; NUM_ACTUATED])
            .into_iter()
            .map(|(n, _)| n)
            .collect();
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::column_names;

    #[test]
    fn a_missing_angle_column_is_named() {
        let hand = Hand::kanguera();
        let columns: Vec<String> = column_names()
            .into_iter()
            .filter(|c| c != "C.theta2")
            .collect();
        let err = urdf_rows(&hand, &columns, &[]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "no column `C.theta2` (the hand's joint angles are `A.theta1` … `E.theta4`)"
        );
    }

    #[test]
    fn angles_are_clamped_and_a_short_row_is_refused() {
        let hand = Hand::kanguera();
        let columns = column_names();
        let b2 = columns.iter().position(|c| c == "B.theta2").unwrap();
        let mut row = vec![0.0; columns.len()];
        row[b2] = 100.0;
        let rows = urdf_rows(&hand, &columns, &[row.clone()]).unwrap();
        assert_eq!(rows.joints.len(), NUM_ACTUATED);
        let k = JointId::actuated()
            .position(|j| format!("{}.{}", j.digit, j.joint.name()) == "B.theta2")
            .unwrap();
        let upper = hand.limits(JointId::actuated().nth(k).unwrap()).upper;
        assert_eq!(rows.theta[0][k], upper);
        row.pop();
        assert!(matches!(
            urdf_rows(&hand, &columns, &[row]),
            Err(DataError::RowWidth { row: 0, .. })
        ));
    }
}
