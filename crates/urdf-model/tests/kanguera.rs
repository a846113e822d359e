//! The generic model loading `fixtures/kanguera.urdf` reproduces the hand model:
//! fingertips and the gravity torques of the 16 actuated angles, to 1e-12.

use kanguera_model::urdf::{independent_joint_name, link_name};
use kanguera_model::{Digit, Hand, Joint, JointId, Link, PalmOrientation, RollingContact};
use nalgebra::Vector3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use urdf_model::{Model, TipForce};

fn fixture() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/kanguera.urdf")
}

/// The URDF's coordinate of an actuated angle is θ times this share: the proximal
/// centre of a rolling contact turns θ·r2/(r1 + r2); abduction turns θ.
fn share(hand: &Hand, joint: JointId) -> f64 {
    if joint.joint == Joint::Theta1 {
        1.0
    } else {
        let r = hand.params().digit(joint.digit).rolling[joint.joint.index() - 1];
        RollingContact::new(r.r1, r.r2).unwrap().proximal_share()
    }
}

/// The URDF coordinate of each of the hand's 16 actuated angles, and the tip links.
fn slots_and_tips(model: &Model) -> (Vec<usize>, Vec<urdf_model::LinkId>) {
    let slots = JointId::actuated()
        .map(|j| {
            let id = model.joint_id(&independent_joint_name(j).unwrap()).unwrap();
            model.joint(id).coordinate.unwrap().actuated
        })
        .collect();
    let tips = Digit::ALL
        .iter()
        .map(|&d| model.link_id(&link_name(d, Link::Tip)).unwrap())
        .collect();
    (slots, tips)
}

#[test]
fn fingertips_and_gravity_torques_match_the_hand_model() {
    let hand = Hand::kanguera();
    let model = Model::from_urdf_file(fixture()).unwrap();
    assert_eq!(model.dof(), 16);
    let mut data = model.data();
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let palms = [
        PalmOrientation::palm_down(),
        PalmOrientation::palm_up(),
        PalmOrientation::from_rpy(0.3, -0.7, 1.1).unwrap(),
    ];
    let (mut worst_tip, mut worst_tau) = (0.0f64, 0.0f64);
    let (slots, tips) = slots_and_tips(&model);
    for trial in 0..1000 {
        let theta: Vec<f64> = JointId::actuated()
            .map(|j| hand.limits(j).lerp(rng.random::<f64>()))
            .collect();
        let angles = hand.expand(&theta).unwrap();
        let mut q = vec![0.0; 16];
        for (k, joint) in JointId::actuated().enumerate() {
            q[slots[k]] = share(&hand, joint) * theta[k];
        }
        // The hand's own map to URDF coordinates agrees.
        for (name, value) in hand.urdf_coordinates(&theta.clone().try_into().unwrap()) {
            let id = model.joint_id(&name).unwrap();
            assert_eq!(
                q[model.joint(id).coordinate.unwrap().actuated],
                value,
                "{name}"
            );
        }
        model.forward(&mut data, &q).unwrap();
        let ours = hand.fingertips(&angles);
        for (d, &tip) in tips.iter().enumerate() {
            let p = model.link_pose(&data, tip).translation.vector;
            worst_tip = worst_tip.max((p - ours[d].coords).norm());
        }
        let palm = &palms[trial % palms.len()];
        let g = palm.gravity_in_palm(hand.params().gravity);
        let hand_tau = hand.actuated_torques(&hand.gravity_torques(&angles, palm));
        let mut tau = vec![0.0; 16];
        model
            .gravity_torques(&mut data, &Vector3::from(g), &mut tau)
            .unwrap();
        for (k, joint) in JointId::actuated().enumerate() {
            // τ_θ = ∂V/∂θ = share · ∂V/∂q.
            let d = (share(&hand, joint) * tau[slots[k]] - hand_tau[k]).abs();
            worst_tau = worst_tau.max(d);
        }
    }
    println!(
        "1000 configurations: fingertips within {worst_tip:.2e} m, torques within {worst_tau:.2e} N·m"
    );
    assert!(worst_tip < 1e-12, "fingertips differ by {worst_tip:e} m");
    assert!(worst_tau < 1e-12, "torques differ by {worst_tau:e} N·m");
}

/// Tip forces: τ += Jᵀ·F through the URDF equals the hand model's fingertip torques
/// (forces the fingertips exert, palm frame = the URDF's root frame).
#[test]
fn tip_force_torques_match_the_hand_model() {
    let hand = Hand::kanguera();
    let model = Model::from_urdf_file(fixture()).unwrap();
    let mut data = model.data();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let (slots, tips) = slots_and_tips(&model);
    let mut worst = 0.0f64;
    for _ in 0..300 {
        let theta: Vec<f64> = JointId::actuated()
            .map(|j| hand.limits(j).lerp(rng.random::<f64>()))
            .collect();
        let angles = hand.expand(&theta).unwrap();
        let mut q = vec![0.0; 16];
        for (k, joint) in JointId::actuated().enumerate() {
            q[slots[k]] = share(&hand, joint) * theta[k];
        }
        let forces: [[f64; 3]; 5] =
            std::array::from_fn(|_| std::array::from_fn(|_| rng.random::<f64>() - 0.5));
        let hand_tau = hand.actuated_torques(&hand.fingertip_torques(&angles, &forces).unwrap());
        model.forward(&mut data, &q).unwrap();
        let tip_forces: Vec<TipForce> = tips
            .iter()
            .zip(&forces)
            .map(|(&link, f)| TipForce {
                link,
                point: nalgebra::Point3::origin(),
                force: Vector3::from(*f),
            })
            .collect();
        let mut tau = vec![0.0; 16];
        model
            .add_force_torques(&data, &tip_forces, &mut tau)
            .unwrap();
        for (k, joint) in JointId::actuated().enumerate() {
            worst = worst.max((share(&hand, joint) * tau[slots[k]] - hand_tau[k]).abs());
        }
    }
    println!("300 configurations with random tip forces: torques within {worst:.2e} N·m");
    assert!(worst < 1e-12, "tip-force torques differ by {worst:e} N·m");
}
