//! Helpers shared by the integration tests.

#![allow(dead_code, unreachable_pub)]

use kanguera_model::{Hand, JointAngles, JointId};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A seeded generator.
pub fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// A configuration drawn uniformly inside the limits of every actuated joint.
pub fn random_angles(hand: &Hand, rng: &mut ChaCha8Rng) -> JointAngles {
    let actuated: Vec<f64> = JointId::actuated()
        .map(|j| hand.limits(j).lerp(rng.random::<f64>()))
        .collect();
    hand.expand(&actuated).expect("drawn inside the limits")
}
