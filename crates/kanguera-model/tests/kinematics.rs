//! Forward kinematics, rolling-contact geometry and Jacobians.

mod common;

use kanguera_model::{Digit, Hand, Joint, JointId, Link, PalmOrientation};
use nalgebra::{Point3, Vector3};

#[test]
fn straight_digit_reaches_the_sum_of_its_lengths() {
    let hand = Hand::kanguera();
    let q = hand.expand(&[0.0; 16]).unwrap();
    let frames = hand.forward(&q);
    for digit in Digit::ALL {
        let p = hand.params().digit(digit);
        let base = Point3::from(p.base_position);
        let tip = frames.get(digit, Link::Tip).translation.vector;
        let expected = p.rolling[0].r1 + p.phalanges.iter().map(|l| l.length).sum::<f64>();
        assert!(
            ((Point3::from(tip) - base).norm() - expected).abs() < 1e-15,
            "{digit}"
        );
    }
}

/// The rolling constraint in 3-D: the contact point of a flexion joint, computed on
/// the proximal profile and on the distal one, is the same point, for any angle.
#[test]
fn profiles_touch_at_one_point_for_any_angle() {
    let hand = Hand::kanguera();
    let mut rng = common::rng(11);
    for _ in 0..200 {
        let q = common::random_angles(&hand, &mut rng);
        let frames = hand.forward(&q);
        for digit in Digit::ALL {
            let p = hand.params().digit(digit);
            let rolls = [Link::Roll2, Link::Roll3, Link::Roll4];
            let children = [Link::Phalanx1, Link::Phalanx2, Link::Phalanx3];
            for k in 0..3 {
                let (r1, r2) = (p.rolling[k].r1, p.rolling[k].r2);
                // The line of centres is the roll link's x axis; the contact is r1 along it.
                let on_proximal = frames.get(digit, rolls[k]) * Point3::new(r1, 0.0, 0.0);
                let centre2 = frames.get(digit, children[k]) * Point3::origin();
                let distance = (on_proximal - centre2).norm();
                assert!((distance - r2).abs() < 1e-15, "{digit} joint {k}");
                // The contact lies on the distal profile at angle −θ·r1/(r1+r2) from
                // the distal link's −x axis.
                let theta = q.digit(digit)[k + 1];
                let back = theta * r1 / (r1 + r2);
                let local = Point3::new(-r2 * back.cos(), 0.0, -r2 * back.sin());
                let on_distal = frames.get(digit, children[k]) * local;
                assert!((on_distal - on_proximal).norm() < 1e-15);
            }
        }
    }
}

#[test]
fn rolling_joint_differs_from_a_plain_hinge() {
    // A hinge at the contact point would keep the link length; rolling moves the
    // distal centre along the proximal profile.
    let hand = Hand::kanguera();
    let b3 = JointId::new(Digit::B, Joint::Theta3);
    let mut actuated = [0.0; 16];
    actuated[b3.actuated_index().unwrap()] = 1.2;
    let q = hand.expand(&actuated).unwrap();
    let frames = hand.forward(&q);
    let p = hand.params().digit(Digit::B);
    let (r1, r2) = (p.rolling[1].r1, p.rolling[1].r2);
    let centre1 = frames.get(Digit::B, Link::Roll3) * Point3::origin();
    let centre2 = frames.get(Digit::B, Link::Phalanx2) * Point3::origin();
    assert!(((centre2 - centre1).norm() - (r1 + r2)).abs() < 1e-15);
    let proximal = frames.get(Digit::B, Link::Phalanx1).rotation;
    let line = frames.get(Digit::B, Link::Roll3).rotation;
    let distal = frames.get(Digit::B, Link::Phalanx2).rotation;
    // The line of centres turns θ·r2/(r1+r2), the distal link θ in all.
    assert!(((proximal.inverse() * line).angle() - 1.2 * r2 / (r1 + r2)).abs() < 1e-12);
    assert!(((proximal.inverse() * distal).angle() - 1.2).abs() < 1e-12);
    // A plain hinge at the straight-pose contact point would put the distal centre
    // r2 from it along the bent link; rolling puts it elsewhere.
    let contact0 = frames.get(Digit::B, Link::Phalanx1)
        * Point3::new(p.phalanges[0].length - p.rolling[0].r2, 0.0, 0.0);
    let hinge_centre = contact0 + distal * Vector3::new(r2, 0.0, 0.0);
    assert!((hinge_centre - centre2).norm() > 1e-4);
}

#[test]
fn point_jacobian_matches_finite_differences() {
    let hand = Hand::kanguera();
    let mut rng = common::rng(5);
    let h = 1e-7;
    for _ in 0..50 {
        let q = common::random_angles(&hand, &mut rng);
        let actuated = hand.actuated(&q);
        for digit in Digit::ALL {
            let point = Point3::new(0.004, 0.001, -0.002);
            let j20 = hand.point_jacobian(&q, digit, Link::Phalanx3, &point);
            // Through the coupling: dp/dθ_act = J·G.
            let j16 = j20 * hand.coupling_matrix();
            for (k, joint) in JointId::actuated().enumerate() {
                let limits = hand.limits(joint);
                let mut plus = actuated;
                let mut minus = actuated;
                plus[k] = (plus[k] + h).min(limits.upper);
                minus[k] = (minus[k] - h).max(limits.lower);
                let at = |a: &[f64; 16]| {
                    let q = hand.expand(a).unwrap();
                    hand.forward(&q).get(digit, Link::Phalanx3) * point
                };
                let numeric: Vector3<f64> = (at(&plus) - at(&minus)) / (plus[k] - minus[k]);
                let analytic = j16.column(k);
                assert!(
                    (numeric - analytic).norm() < 1e-7,
                    "{digit} {joint}: {numeric} vs {analytic}"
                );
            }
        }
    }
}

#[test]
fn actuated_torques_are_the_gradient_through_the_coupling() {
    // G^T τ is the derivative of the potential along each actuated angle.
    let hand = Hand::kanguera();
    let mut rng = common::rng(9);
    let palm = PalmOrientation::from_rpy(0.3, 0.2, -0.4).unwrap();
    let h = 1e-6;
    for _ in 0..50 {
        let q = common::random_angles(&hand, &mut rng);
        let a = hand.actuated(&q);
        let tau = hand.actuated_torques(&hand.gravity_torques(&q, &palm));
        for (k, joint) in JointId::actuated().enumerate() {
            let limits = hand.limits(joint);
            let (mut plus, mut minus) = (a, a);
            plus[k] = (plus[k] + h).min(limits.upper);
            minus[k] = (minus[k] - h).max(limits.lower);
            let v = |a: &[f64; 16]| hand.potential_energy(&hand.expand(a).unwrap(), &palm);
            let numeric = (v(&plus) - v(&minus)) / (plus[k] - minus[k]);
            assert!(
                (numeric - tau[k]).abs() < 1e-7,
                "{joint}: {numeric} vs {}",
                tau[k]
            );
        }
    }
}

#[test]
fn fingertip_force_torques_are_jacobian_transpose() {
    let hand = Hand::kanguera();
    let mut rng = common::rng(3);
    let q = common::random_angles(&hand, &mut rng);
    let mut forces = [[0.0; 3]; 5];
    forces[Digit::C.index()] = [0.5, -1.0, 2.0];
    let tau = hand.fingertip_torques(&q, &forces).unwrap();
    let jac = hand.point_jacobian(&q, Digit::C, Link::Tip, &Point3::origin());
    let expected = jac.transpose() * Vector3::new(0.5, -1.0, 2.0);
    for i in 0..20 {
        assert!((tau[i] - expected[i]).abs() < 1e-15);
    }
    // A straight finger pushed straight along its axis needs no flexion torque.
    let straight = hand.expand(&[0.0; 16]).unwrap();
    let frames = hand.forward(&straight);
    let axis = frames.get(Digit::C, Link::Tip).rotation * Vector3::x();
    let mut along = [[0.0; 3]; 5];
    along[Digit::C.index()] = axis.into();
    let tau = hand.fingertip_torques(&straight, &along).unwrap();
    assert!(tau.iter().all(|t| t.abs() < 1e-15));
}
