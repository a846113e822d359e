//! The open-hand and closed-fist poses, and a digit's closure between them.

use kanguera_model::{Digit, Hand, Joint, JointId, NUM_ACTUATED};
use std::f64::consts::PI;

const DEG: f64 = PI / 180.0;

/// Open hand (degrees), per digit θ1..θ4 (a finger's θ4 is coupled and not listed
/// here: it follows c·θ3). All straight; the thumb abducted 20° away from the palm.
pub const OPEN_DEG: [[f64; 4]; 5] = [
    [-20.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 0.0, 0.0, 0.0],
];

/// Closed fist (degrees), per digit θ1..θ4: fingers flexed 85° at the base and 95° in
/// the middle joint (so 63.3° distal with c = 2/3); the thumb adducted 20° and folded
/// over the fingers.
pub const CLOSED_DEG: [[f64; 4]; 5] = [
    [20.0, 50.0, 45.0, 60.0],
    [0.0, 85.0, 95.0, 0.0],
    [0.0, 85.0, 95.0, 0.0],
    [0.0, 85.0, 95.0, 0.0],
    [0.0, 85.0, 95.0, 0.0],
];

/// The two poses as 16 actuated angles (rad, [`JointId::actuated`] order).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Poses {
    /// The open hand.
    pub open: [f64; NUM_ACTUATED],
    /// The closed fist.
    pub closed: [f64; NUM_ACTUATED],
}

impl Default for Poses {
    fn default() -> Self {
        let pick = |table: &[[f64; 4]; 5]| {
            let mut out = [0.0; NUM_ACTUATED];
            for (k, j) in JointId::actuated().enumerate() {
                out[k] = table[j.digit.index()][j.joint.index()] * DEG;
            }
            out
        };
        Poses {
            open: pick(&OPEN_DEG),
            closed: pick(&CLOSED_DEG),
        }
    }
}

impl Poses {
    /// Writes into `actuated` the angles of `digit` at closure `c` ∈ [0, 1]
    /// (0 = open, 1 = closed), interpolated linearly; a finger's coupled θ4 follows,
    /// since c·θ3 is linear in θ3.
    pub fn set_closure(&self, digit: Digit, c: f64, actuated: &mut [f64; NUM_ACTUATED]) {
        for joint in Joint::ALL {
            if let Some(k) = JointId::new(digit, joint).actuated_index() {
                actuated[k] = self.open[k] + c * (self.closed[k] - self.open[k]);
            }
        }
    }

    /// The actuated angles with every digit at its closure.
    pub fn at(&self, closures: &[f64; 5]) -> [f64; NUM_ACTUATED] {
        let mut out = [0.0; NUM_ACTUATED];
        for digit in Digit::ALL {
            self.set_closure(digit, closures[digit.index()], &mut out);
        }
        out
    }

    /// Checks that both poses are inside the hand's limits.
    pub fn check(&self, hand: &Hand) -> Result<(), crate::DataError> {
        for (name, pose) in [
            ("open-hand pose", &self.open),
            ("closed-fist pose", &self.closed),
        ] {
            hand.expand(pose)
                .map_err(|source| crate::DataError::Model {
                    context: format!("the {name}"),
                    source,
                })?;
        }
        Ok(())
    }
}
