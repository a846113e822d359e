//! `time_parameterize` on random chains: no limit exceeded anywhere, velocities
//! continuous, every row passed at its time, and between two points exactly the
//! constant-acceleration motion the points describe.

use proptest::prelude::*;
use stragen_plan::{JointLimit, time_parameterize};

/// A chain of J joints: random corners, some hops sampled into collinear rows, some
/// rows repeated.
fn chain() -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<JointLimit>)> {
    (1usize..5).prop_flat_map(|joints| {
        (
            prop::collection::vec(
                (
                    prop::collection::vec(-2.0f64..2.0, joints),
                    1usize..4,
                    any::<bool>(),
                ),
                2..12,
            ),
            prop::collection::vec((0.05f64..5.0, 0.05f64..20.0), joints),
        )
            .prop_map(|(corners, limits)| {
                let mut rows: Vec<Vec<f64>> = vec![corners[0].0.clone()];
                for (corner, samples, repeat) in &corners[1..] {
                    let from = rows.last().unwrap().clone();
                    for i in 1..=*samples {
                        let f = i as f64 / *samples as f64;
                        rows.push(
                            from.iter()
                                .zip(corner)
                                .map(|(a, b)| a + f * (b - a))
                                .collect(),
                        );
                    }
                    if *repeat {
                        rows.push(corner.clone());
                    }
                }
                let limits = limits
                    .into_iter()
                    .map(|(v, a)| JointLimit::new("j", v, a).unwrap())
                    .collect();
                (rows, limits)
            })
    })
}

proptest! {
    #[test]
    fn limits_hold_and_the_motion_is_continuous((rows, limits) in chain()) {
        let timing = time_parameterize(&rows, &limits).unwrap();
        let points = &timing.points;
        let scale = rows.iter().flatten().fold(1.0f64, |m, v| m.max(v.abs()));
        for p in points {
            for (j, l) in limits.iter().enumerate() {
                prop_assert!(p.velocities[j].abs() <= l.velocity * (1.0 + 1e-9));
                prop_assert!(p.accelerations[j].abs() <= l.acceleration * (1.0 + 1e-9));
            }
        }
        prop_assert_eq!(points.first().unwrap().velocities.iter().all(|v| *v == 0.0), true);
        prop_assert_eq!(points.last().unwrap().velocities.iter().all(|v| *v == 0.0), true);
        for w in points.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            let dt = b.time - a.time;
            prop_assert!(dt > 0.0, "point times increase strictly");
            for (j, limit) in limits.iter().enumerate() {
                // Constant acceleration from a to b: velocity linear (so its extremes are
                // at the points, within the limits), position quadratic, both continuous.
                let v = a.velocities[j] + a.accelerations[j] * dt;
                let x = a.positions[j] + a.velocities[j] * dt + 0.5 * a.accelerations[j] * dt * dt;
                prop_assert!((v - b.velocities[j]).abs() <= 1e-9 * limit.velocity.max(1.0), "velocity jumps: {} vs {}", v, b.velocities[j]);
                prop_assert!((x - b.positions[j]).abs() <= 1e-9 * scale, "position jumps: {} vs {}", x, b.positions[j]);
            }
        }
        // Every row is passed, at its time.
        for (k, row) in rows.iter().enumerate() {
            let t = timing.row_times[k];
            prop_assert!(k == 0 || t >= timing.row_times[k - 1]);
            let p = points.iter().find(|p| p.time == t).unwrap();
            for (x, y) in p.positions.iter().zip(row) {
                prop_assert!((x - y).abs() <= 1e-12 * scale, "row {} at {:?}, point at {:?}", k, row, p.positions);
            }
        }
    }
}
