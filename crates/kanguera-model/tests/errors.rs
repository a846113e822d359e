//! Point 5 of the model issue: bad input gives a typed error naming the joint or
//! parameter, never a panic.

use kanguera_model::{
    Digit, FingertipForces, Hand, HandParams, Joint, JointId, ModelError, PalmOrientation,
};

fn b3() -> JointId {
    JointId::new(Digit::B, Joint::Theta3)
}

#[test]
fn angle_outside_its_limit_names_the_joint() {
    let hand = Hand::kanguera();
    let mut actuated = [0.0; 16];
    actuated[b3().actuated_index().unwrap()] = 2.0; // 115°, limit 100°
    let err = hand.expand(&actuated).unwrap_err();
    assert!(matches!(err, ModelError::OutOfLimits { joint, value: 2.0, .. } if joint == b3()));
    assert!(err.to_string().contains("B.theta3"), "{err}");
}

#[test]
fn nan_angle_names_the_joint() {
    let hand = Hand::kanguera();
    let mut angles = [0.0; 20];
    let a1 = JointId::new(Digit::A, Joint::Theta1);
    angles[a1.index()] = f64::NAN;
    let err = hand.check_angles(&angles).unwrap_err();
    assert!(matches!(err, ModelError::AngleNotFinite { joint, .. } if joint == a1));
    assert!(err.to_string().contains("A.theta1"));
}

#[test]
fn wrong_number_of_angles() {
    let hand = Hand::kanguera();
    assert_eq!(
        hand.check_angles(&[0.0; 19]).unwrap_err(),
        ModelError::WrongAngleCount {
            expected: 20,
            got: 19
        }
    );
    assert_eq!(
        hand.expand(&[0.0; 20]).unwrap_err(),
        ModelError::WrongAngleCount {
            expected: 16,
            got: 20
        }
    );
}

#[test]
fn coupling_violation_names_the_distal_joint() {
    let hand = Hand::kanguera();
    let mut angles = [0.0; 20];
    angles[b3().index()] = 0.9;
    angles[JointId::new(Digit::B, Joint::Theta4).index()] = 0.3; // c·0.9 = 0.6
    let err = hand.check_angles(&angles).unwrap_err();
    assert!(matches!(err, ModelError::CouplingViolated { joint, .. } if joint.digit == Digit::B));
}

fn rejected(mutate: impl FnOnce(&mut HandParams)) -> ModelError {
    let mut params = HandParams::default();
    mutate(&mut params);
    params.check().unwrap_err()
}

fn name_of(err: &ModelError) -> &str {
    match err {
        ModelError::NonPositive { name, .. }
        | ModelError::NotFinite { name, .. }
        | ModelError::InvalidParameter { name, .. } => name,
        other => panic!("no parameter name in {other:?}"),
    }
}

#[test]
fn non_positive_phalanx_length() {
    let err = rejected(|p| p.digit_mut(Digit::C).phalanges[1].length = 0.0);
    assert!(matches!(err, ModelError::NonPositive { .. }));
    assert_eq!(name_of(&err), "C.phalanx2.length");
}

#[test]
fn negative_link_radius() {
    let err = rejected(|p| p.digit_mut(Digit::E).phalanges[2].radius = -0.001);
    assert_eq!(name_of(&err), "E.phalanx3.radius");
}

#[test]
fn non_positive_rolling_radius() {
    let err = rejected(|p| p.digit_mut(Digit::A).rolling[1].r2 = 0.0);
    assert_eq!(name_of(&err), "A.theta3.r2");
}

#[test]
fn nan_rolling_radius() {
    let err = rejected(|p| p.digit_mut(Digit::D).rolling[0].r1 = f64::NAN);
    assert!(matches!(err, ModelError::NotFinite { .. }));
    assert_eq!(name_of(&err), "D.theta2.r1");
}

#[test]
fn phalanx_shorter_than_its_profiles() {
    let err = rejected(|p| p.digit_mut(Digit::B).phalanges[2].length = 0.001);
    assert!(matches!(err, ModelError::InvalidParameter { .. }));
    assert_eq!(name_of(&err), "B.phalanx3.length");
}

#[test]
fn non_positive_hand_length_coupling_and_routing() {
    assert_eq!(name_of(&rejected(|p| p.hand_length = 0.0)), "hand_length");
    assert_eq!(name_of(&rejected(|p| p.coupling = -0.5)), "coupling");
    assert_eq!(
        name_of(&rejected(
            |p| p.digit_mut(Digit::B).routing[2].flexor_offset = 0.0
        )),
        "B.theta4.flexor_offset"
    );
    assert_eq!(
        name_of(&rejected(
            |p| p.digit_mut(Digit::A).abduction_drum_radius = -1.0
        )),
        "A.abduction_drum_radius"
    );
    assert_eq!(name_of(&rejected(|p| p.gravity = f64::INFINITY)), "gravity");
    assert_eq!(
        name_of(&rejected(
            |p| p.digit_mut(Digit::C).phalanges[0].com_fraction = 1.5
        )),
        "C.phalanx1.com_fraction"
    );
}

#[test]
fn inverted_limits_name_the_joint() {
    let err = rejected(|p| {
        let l = &mut p.digit_mut(Digit::D).limits[1];
        std::mem::swap(&mut l.lower, &mut l.upper);
    });
    assert!(matches!(err, ModelError::InvalidLimits { joint, .. }
        if joint == JointId::new(Digit::D, Joint::Theta2)));
}

#[test]
fn coupling_outside_the_distal_limits() {
    // c raised without widening θ4's limits: c·θ3 leaves them.
    let err = rejected(|p| p.coupling = 0.9);
    assert_eq!(name_of(&err), "B.theta4.upper");
    // with_coupling keeps them consistent.
    assert!(HandParams::default().with_coupling(0.9).check().is_ok());
}

#[test]
fn non_finite_palm_orientation_and_force() {
    assert!(matches!(
        PalmOrientation::from_rpy(0.0, f64::NAN, 0.0),
        Err(ModelError::InputNotFinite { .. })
    ));
    let hand = Hand::kanguera();
    let q = hand.expand(&[0.0; 16]).unwrap();
    let mut forces: FingertipForces = [[0.0; 3]; 5];
    forces[Digit::D.index()][1] = f64::NAN;
    let err = hand.fingertip_torques(&q, &forces).unwrap_err();
    assert!(err.to_string().contains("digit D"), "{err}");
}
