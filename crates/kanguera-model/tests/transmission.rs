//! Cables across rolling-contact joints, cams and pulleys.

use kanguera_model::{
    Cable, CableRoute, Cam, CamParams, Hand, JointId, ModelError, Pulley, RollingContact, Spool,
    Transmission,
};

/// Point 3 of the model issue: for equal radii the flexor shortens by 2·d·sin(θ/2)
/// and the extensor lengthens by the same amount.
#[test]
fn equal_radii_cable_change_is_the_closed_form() {
    for (r, d) in [(0.005, 0.004), (0.0042, 0.0011), (0.01, 0.0099)] {
        let joint = RollingContact::new(r, r).unwrap();
        let flexor = CableRoute::flexor(joint, d);
        let extensor = CableRoute::extensor(joint, d);
        for i in 0..=200 {
            let theta = -0.5 + 2.3 * i as f64 / 200.0;
            let closed = 2.0 * d * (theta / 2.0).sin();
            let shortening = flexor.length(0.0) - flexor.length(theta);
            let lengthening = extensor.length(theta) - extensor.length(0.0);
            assert!(
                (shortening - closed).abs() < 1e-12,
                "θ={theta}: {shortening} vs {closed}"
            );
            assert!((lengthening - closed).abs() < 1e-12, "θ={theta}");
        }
    }
}

#[test]
fn unequal_radii_are_not_the_equal_radii_formula() {
    let joint = RollingContact::new(0.003, 0.006).unwrap();
    let flexor = CableRoute::flexor(joint, 0.002);
    let theta = 1.2;
    let closed = 2.0 * 0.002 * (theta / 2.0_f64).sin();
    assert!((flexor.length(0.0) - flexor.length(theta) - closed).abs() > 1e-6);
}

fn transmissions(
    hand: &Hand,
    cable: Cable,
) -> impl Iterator<Item = (JointId, Transmission<Cam>, Transmission<Pulley>)> + '_ {
    JointId::actuated().map(move |joint| {
        let d = hand.drives(joint, cable, &CamParams::default()).unwrap();
        (joint, d.cam, d.pulley)
    })
}

/// Point 4 of the model issue: with the cam, θ(φ) deviates from θ_min + k·φ by less
/// than 0.1 % of the range over every joint's full range; a pulley does worse on
/// every rolling joint (abduction drums are linear either way).
#[test]
fn cams_are_linear_and_pulleys_are_not() {
    let hand = Hand::kanguera();
    for cable in [Cable::Flexor, Cable::Extensor] {
        for (joint, cam, pulley) in transmissions(&hand, cable) {
            let c = cam.linearity(2000);
            let p = pulley.linearity(2000);
            assert!(c.percent_of_range < 0.1, "{joint} {cable:?}: cam {c:?}");
            if joint.joint.is_flexion() {
                assert!(
                    p.percent_of_range > 10.0 * c.percent_of_range,
                    "{joint}: pulley {p:?} cam {c:?}"
                );
                assert!(p.percent_of_range > 0.5, "{joint}: pulley {p:?}");
            } else {
                assert!(
                    p.percent_of_range < 1e-9,
                    "{joint}: a drum is linear, {p:?}"
                );
            }
        }
    }
}

#[test]
fn motor_and_joint_angles_round_trip_through_the_cam() {
    let hand = Hand::kanguera();
    for (joint, cam, pulley) in transmissions(&hand, Cable::Flexor) {
        let limits = hand.limits(joint);
        for i in 0..=20 {
            let theta = limits.lerp(i as f64 / 20.0);
            for drive in [&cam as &dyn Drive, &pulley] {
                let phi = drive.motor(theta);
                let back = drive.joint(phi);
                assert!(
                    (back - theta).abs() < 1e-9,
                    "{joint}: {theta} → {phi} → {back}"
                );
            }
        }
        assert!(matches!(
            cam.joint_angle(-0.1),
            Err(ModelError::OutOfRange {
                what: "motor angle",
                ..
            })
        ));
        assert!(matches!(
            cam.motor_angle(limits.upper + 0.1),
            Err(ModelError::OutOfLimits { joint: j, .. }) if j == joint
        ));
    }
}

trait Drive {
    fn motor(&self, theta: f64) -> f64;
    fn joint(&self, phi: f64) -> f64;
}

impl<S: Spool> Drive for Transmission<S> {
    fn motor(&self, theta: f64) -> f64 {
        self.motor_angle(theta).unwrap()
    }
    fn joint(&self, phi: f64) -> f64 {
        self.joint_angle(phi).unwrap()
    }
}

/// Virtual work: with the cam, the motor torque is k·|τ| whenever the cable is taut,
/// and the taut cable is the one that pulls the way the torque points.
#[test]
fn tension_and_motor_torque_follow_virtual_work() {
    let hand = Hand::kanguera();
    let flexors: Vec<_> = transmissions(&hand, Cable::Flexor).collect();
    let extensors: Vec<_> = transmissions(&hand, Cable::Extensor).collect();
    for ((joint, flexor, _), (_, extensor, _)) in flexors.iter().zip(&extensors) {
        let limits = hand.limits(*joint);
        let k = flexor.ideal_ratio();
        for torque in [-0.3, 0.05, 0.4] {
            for t in [0.1, 0.5, 0.9] {
                let theta = limits.lerp(t);
                let (pulling, slack) = if torque > 0.0 {
                    (flexor, extensor)
                } else {
                    (extensor, flexor)
                };
                assert_eq!(slack.cable_tension(torque, theta), 0.0);
                let tension = pulling.cable_tension(torque, theta);
                let lever = pulling.tendon().length_derivative(theta).abs();
                assert!((tension * lever - torque.abs()).abs() < 1e-12);
                let motor = pulling.motor_torque(torque, theta).unwrap();
                assert!(
                    (motor - k * torque.abs()).abs() < 1e-4 * torque.abs(),
                    "{joint}: motor {motor} vs k·|τ| {}",
                    k * torque.abs()
                );
            }
        }
    }
}

/// The pitch curve's support function in the direction at angle −φᵢ is ρ(φᵢ), and
/// point i is the support point: no other point of the curve sticks out further.
#[test]
fn pitch_curve_support_function_is_the_effective_radius() {
    let hand = Hand::kanguera();
    for (joint, cam, _) in transmissions(&hand, Cable::Flexor) {
        let cam = cam.spool();
        let curve = cam.pitch_curve();
        assert_eq!(curve.len(), cam.radii().len());
        for (i, rho) in cam.radii().iter().enumerate() {
            let psi = -cam.sample_angle(i);
            let support = |p: &[f64; 2]| p[0] * psi.cos() + p[1] * psi.sin();
            assert!((support(&curve[i]) - rho).abs() < 1e-12);
            let furthest = curve.iter().map(support).fold(f64::MIN, f64::max);
            assert!(
                furthest - rho < 1e-6 * rho,
                "{joint}: point {i} is not the support point"
            );
        }
        // Winding the whole range takes in the tendon's whole change of length.
        let total = cam.displacement(cam.motor_range());
        let tendon = hand.tendon(joint, Cable::Flexor).unwrap();
        let limits = hand.limits(joint);
        let change = tendon.length(limits.lower) - tendon.length(limits.upper);
        assert!((total - change).abs() < 1e-5 * change, "{joint}");
    }
}

#[test]
fn cam_design_rejects_bad_parameters_and_coupled_joints() {
    let hand = Hand::kanguera();
    let joint = JointId::new(kanguera_model::Digit::B, kanguera_model::Joint::Theta3);
    let tendon = hand.tendon(joint, Cable::Flexor).unwrap();
    let limits = hand.limits(joint);
    let bad = CamParams {
        motor_range: 0.0,
        ..CamParams::default()
    };
    assert!(matches!(
        Cam::design(&tendon, limits, &bad),
        Err(ModelError::NonPositive { ref name, .. }) if name == "cam.motor_range"
    ));
    let coupled = JointId::new(kanguera_model::Digit::B, kanguera_model::Joint::Theta4);
    assert_eq!(
        hand.tendon(coupled, Cable::Flexor).unwrap_err(),
        ModelError::NotActuated { joint: coupled }
    );
    // A flexor across a joint bent past π/2·2 folds back on itself: not monotone.
    let wide = kanguera_model::JointLimits::new(0.0, 7.0);
    assert!(matches!(
        Cam::design(&tendon, wide, &CamParams::default()),
        Err(ModelError::TendonNotMonotone { .. })
    ));
}
