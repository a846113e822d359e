//! Digits, joints and their indices in angle vectors.

use serde::{Deserialize, Serialize};
use std::fmt;

/// Number of digits of the hand.
pub const NUM_DIGITS: usize = 5;
/// Number of joint angles (θ1..θ4 for each digit, coupled ones included).
pub const NUM_JOINTS: usize = 20;
/// Number of actuated degrees of freedom: 4 for the thumb, 3 for each finger.
pub const NUM_ACTUATED: usize = 16;

/// One of the five digits.
///
/// `A` is the **thumb**; `B`, `C`, `D`, `E` are the index, middle, ring and little
/// fingers. This is the order of the paper's weight vector (`X_A Y_A Z_A X_B …`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Digit {
    /// The thumb.
    A,
    /// The index finger.
    B,
    /// The middle finger.
    C,
    /// The ring finger.
    D,
    /// The little finger.
    E,
}

impl Digit {
    /// All digits in order A..E.
    pub const ALL: [Digit; NUM_DIGITS] = [Digit::A, Digit::B, Digit::C, Digit::D, Digit::E];

    /// Position of the digit in A..E (0..5).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The digit at position `i` of A..E.
    pub const fn from_index(i: usize) -> Option<Digit> {
        match i {
            0 => Some(Digit::A),
            1 => Some(Digit::B),
            2 => Some(Digit::C),
            3 => Some(Digit::D),
            4 => Some(Digit::E),
            _ => None,
        }
    }

    /// `true` for the thumb, whose distal joint is not coupled.
    pub const fn is_thumb(self) -> bool {
        matches!(self, Digit::A)
    }

    /// The letter used in column and link names (`"A"`..`"E"`).
    pub const fn letter(self) -> &'static str {
        match self {
            Digit::A => "A",
            Digit::B => "B",
            Digit::C => "C",
            Digit::D => "D",
            Digit::E => "E",
        }
    }

    /// The anatomical name (`"thumb"`, `"index"`, …).
    pub const fn anatomical_name(self) -> &'static str {
        match self {
            Digit::A => "thumb",
            Digit::B => "index",
            Digit::C => "middle",
            Digit::D => "ring",
            Digit::E => "little",
        }
    }
}

impl fmt::Display for Digit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.letter())
    }
}

/// One of the four joint angles of a digit.
///
/// `Theta1` is abduction/adduction and `Theta2` flexion of the 2-DOF base joint;
/// `Theta3` and `Theta4` are the two 1-DOF flexion joints. All three flexion joints
/// are rolling-contact joints (see [`crate::RollingContact`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Joint {
    /// Abduction (+) / adduction (−) of the base joint, about the base frame's z axis.
    Theta1,
    /// Flexion of the base joint.
    Theta2,
    /// Flexion of the middle joint (finger PIP, thumb MCP).
    Theta3,
    /// Flexion of the distal joint (finger DIP, thumb IP); coupled in the fingers.
    Theta4,
}

impl Joint {
    /// All joints of a digit in order θ1..θ4.
    pub const ALL: [Joint; 4] = [Joint::Theta1, Joint::Theta2, Joint::Theta3, Joint::Theta4];

    /// Position of the joint in θ1..θ4 (0..4).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// `"theta1"`..`"theta4"`.
    pub const fn name(self) -> &'static str {
        match self {
            Joint::Theta1 => "theta1",
            Joint::Theta2 => "theta2",
            Joint::Theta3 => "theta3",
            Joint::Theta4 => "theta4",
        }
    }

    /// The flexion joints θ2..θ4 are rolling-contact joints; θ1 is a plain revolute.
    pub const fn is_flexion(self) -> bool {
        !matches!(self, Joint::Theta1)
    }
}

/// A joint of the hand: a digit and one of its four angles.
///
/// Displayed as `A.theta1`. Its [`index`](JointId::index) in a 20-vector of angles
/// is `4·digit + joint`, the order of the paper's group V2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct JointId {
    /// The digit.
    pub digit: Digit,
    /// The joint of the digit.
    pub joint: Joint,
}

impl JointId {
    /// The joint `joint` of `digit`.
    pub const fn new(digit: Digit, joint: Joint) -> JointId {
        JointId { digit, joint }
    }

    /// Index in a 20-vector of joint angles.
    pub const fn index(self) -> usize {
        self.digit.index() * 4 + self.joint.index()
    }

    /// The joint at index `i` of a 20-vector.
    pub const fn from_index(i: usize) -> Option<JointId> {
        match Digit::from_index(i / 4) {
            Some(digit) => Some(JointId::new(digit, Joint::ALL[i % 4])),
            None => None,
        }
    }

    /// All 20 joints in vector order.
    pub fn all() -> impl Iterator<Item = JointId> {
        (0..NUM_JOINTS).filter_map(JointId::from_index)
    }

    /// `true` for a finger's distal joint, whose angle is `c·θ3`.
    pub const fn is_coupled(self) -> bool {
        !self.digit.is_thumb() && matches!(self.joint, Joint::Theta4)
    }

    /// The 16 actuated joints, in the order of an actuated-angle vector:
    /// A.θ1..A.θ4, then θ1..θ3 of B, C, D, E.
    pub fn actuated() -> impl Iterator<Item = JointId> {
        JointId::all().filter(|j| !j.is_coupled())
    }

    /// Index of this joint in a 16-vector of actuated angles, `None` if coupled.
    pub const fn actuated_index(self) -> Option<usize> {
        if self.is_coupled() {
            return None;
        }
        Some(match self.digit {
            Digit::A => self.joint.index(),
            d => 4 + (d.index() - 1) * 3 + self.joint.index(),
        })
    }
}

impl fmt::Display for JointId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.digit, self.joint.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_round_trip_and_order() {
        for i in 0..NUM_JOINTS {
            assert_eq!(JointId::from_index(i).map(JointId::index), Some(i));
        }
        assert_eq!(JointId::from_index(NUM_JOINTS), None);
        let actuated: Vec<_> = JointId::actuated().collect();
        assert_eq!(actuated.len(), NUM_ACTUATED);
        for (k, j) in actuated.iter().enumerate() {
            assert_eq!(j.actuated_index(), Some(k), "{j}");
        }
        assert_eq!(JointId::new(Digit::B, Joint::Theta4).actuated_index(), None);
        assert_eq!(
            JointId::new(Digit::A, Joint::Theta4).to_string(),
            "A.theta4"
        );
        assert_eq!(JointId::all().filter(|j| j.is_coupled()).count(), 4);
    }
}
