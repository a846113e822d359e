//! The exported URDF: committed fixture, structure, and fingertips evaluated by an
//! independent implementation (the `k` crate).

mod common;

use kanguera_model::urdf::{ROOT_LINK, independent_joint_name, link_name};
use kanguera_model::{Digit, Hand, Joint, JointId, Link, RollingContact};
use std::path::PathBuf;

fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/kanguera.urdf")
}

/// The committed `fixtures/kanguera.urdf` is the fresh export of the default hand.
/// Regenerate with `UPDATE_FIXTURES=1 cargo test -p kanguera-model --test urdf`.
#[test]
fn committed_fixture_matches_fresh_export() {
    let fresh = Hand::kanguera().urdf_string().unwrap();
    let path = fixture();
    if std::env::var_os("UPDATE_FIXTURES").is_some() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let committed = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    assert!(
        committed == fresh,
        "{} is out of date; regenerate with UPDATE_FIXTURES=1 cargo test -p kanguera-model --test urdf",
        path.display()
    );
}

#[test]
fn structure_has_inertials_mimics_tips_and_limits() {
    let hand = Hand::kanguera();
    let text = hand.urdf_string().unwrap();
    let robot = urdf_rs::read_from_string(&text).unwrap();
    assert_eq!(robot.links.len(), 1 + 5 * 8);
    assert_eq!(robot.joints.len(), 5 * 8);
    assert!(
        text.matches("<inertial>").count() == robot.links.len(),
        "every link has <inertial>"
    );
    let link = |name: &str| robot.links.iter().find(|l| l.name == name).unwrap();
    assert_eq!(link(ROOT_LINK).name, "palm");
    for digit in Digit::ALL {
        // Bodies have their mass, the rest is massless.
        for l in Link::ALL {
            let mass = link(&link_name(digit, l)).inertial.mass.value;
            match l {
                Link::Phalanx1 | Link::Phalanx2 | Link::Phalanx3 => assert!(mass > 0.0),
                _ => assert_eq!(mass, 0.0),
            }
        }
        let tip = robot
            .joints
            .iter()
            .find(|j| j.child.link == link_name(digit, Link::Tip))
            .unwrap();
        assert_eq!(tip.joint_type, urdf_rs::JointType::Fixed);
        let mimics: Vec<_> = robot
            .joints
            .iter()
            .filter(|j| j.name.starts_with(digit.letter()) && j.mimic.is_some())
            .collect();
        // One mimic per rolling joint's distal centre, plus the coupled distal joint's
        // proximal centre in the fingers.
        assert_eq!(
            mimics.len(),
            if digit.is_thumb() { 3 } else { 4 },
            "{digit}"
        );
        if !digit.is_thumb() {
            let primary = independent_joint_name(JointId::new(digit, Joint::Theta3)).unwrap();
            let coupled: Vec<_> = mimics
                .iter()
                .filter(|j| j.name.contains("theta4"))
                .collect();
            assert_eq!(coupled.len(), 2);
            assert!(
                coupled
                    .iter()
                    .all(|j| j.mimic.as_ref().unwrap().joint == primary)
            );
        }
    }
    for joint in robot
        .joints
        .iter()
        .filter(|j| j.joint_type == urdf_rs::JointType::Revolute)
    {
        assert!(joint.limit.lower < joint.limit.upper, "{}", joint.name);
        assert!(joint.limit.effort > 0.0 && joint.limit.velocity > 0.0);
    }
}

/// Point 1 of the model issue: 1000 seeded configurations, fingertips from the model
/// and from the URDF (parsed by urdf-rs inside `k`, evaluated by `k`) agree within 1e-9 m.
#[test]
fn fingertips_agree_with_k_on_random_configurations() {
    let hand = Hand::kanguera();
    let path = std::env::temp_dir().join(format!("kanguera-k-check-{}.urdf", std::process::id()));
    std::fs::write(&path, hand.urdf_string().unwrap()).unwrap();
    let chain = k::Chain::<f64>::from_urdf_file(&path).unwrap();
    std::fs::remove_file(&path).unwrap();
    let mut rng = common::rng(2026);
    let mut worst: f64 = 0.0;
    for _ in 0..1000 {
        let q = common::random_angles(&hand, &mut rng);
        for joint in JointId::actuated() {
            let name = independent_joint_name(joint).unwrap();
            let weight = if joint.joint == Joint::Theta1 {
                1.0
            } else {
                let r = hand.params().digit(joint.digit).rolling[joint.joint.index() - 1];
                RollingContact::new(r.r1, r.r2).unwrap().proximal_share()
            };
            chain
                .find(&name)
                .unwrap_or_else(|| panic!("no joint {name}"))
                .set_joint_position(weight * q.get(joint))
                .unwrap();
        }
        chain.update_transforms();
        let tips = hand.fingertips(&q);
        for digit in Digit::ALL {
            let node = chain.find_link(&link_name(digit, Link::Tip)).unwrap();
            let t = node.world_transform().unwrap().translation.vector;
            let ours = tips[digit.index()];
            let d =
                ((t.x - ours.x).powi(2) + (t.y - ours.y).powi(2) + (t.z - ours.z).powi(2)).sqrt();
            worst = worst.max(d);
        }
    }
    println!("largest fingertip difference model vs k over 1000 configurations: {worst:.3e} m");
    assert!(worst < 1e-9, "largest difference {worst:e} m");
}
