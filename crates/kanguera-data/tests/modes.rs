//! The four modes against the data-set issue's points 1–3.

use kanguera_data::{DatasetParams, Mode, layout};
use kanguera_model::{Digit, Hand};

fn rows(mode: Mode, samples: u64, seed: u64) -> Vec<Vec<f64>> {
    DatasetParams::new(mode, samples)
        .with_seed(seed)
        .check(&Hand::kanguera())
        .unwrap()
        .rows()
        .collect()
}

/// Columns 15..35 hold the angles, four per digit.
fn digit_angles(row: &[f64], d: Digit) -> &[f64] {
    &row[15 + 4 * d.index()..19 + 4 * d.index()]
}

fn moved(a: &[f64], b: &[f64]) -> Vec<Digit> {
    Digit::ALL
        .into_iter()
        .filter(|&d| digit_angles(a, d) != digit_angles(b, d))
        .collect()
}

/// Point 1: exactly one digit moves between consecutive rows; first row closed fist,
/// last open hand; fingertips are the forward kinematics of the angles within 1e-9 m.
#[test]
fn sequential_moves_one_digit_at_a_time() {
    let hand = Hand::kanguera();
    let poses = kanguera_data::Poses::default();
    let data = rows("sequential".parse().unwrap(), 1000, 0);
    assert_eq!(data.len(), 1000);
    let closed = hand.expand(&poses.closed).unwrap();
    let open = hand.expand(&poses.open).unwrap();
    assert_eq!(&data[0][15..35], closed.as_array());
    assert_eq!(&data[999][15..35], open.as_array());
    let mut order = Vec::new();
    for w in data.windows(2) {
        let m = moved(&w[0], &w[1]);
        assert_eq!(m.len(), 1, "{m:?}");
        if order.last() != Some(&m[0]) {
            order.push(m[0]);
        }
    }
    assert_eq!(
        order,
        Digit::ALL.to_vec(),
        "digits open in the default order A..E"
    );
    let mut worst: f64 = 0.0;
    for row in &data {
        let q = hand.check_angles(&row[15..35]).unwrap();
        for (d, tip) in hand.fingertips(&q).iter().enumerate() {
            for a in 0..3 {
                worst = worst.max((row[3 * d + a] - tip[a]).abs());
            }
        }
    }
    assert!(worst <= 1e-9, "{worst:e}");
}

#[test]
fn sequential_follows_the_given_order() {
    let order = kanguera_data::parse_order("C,E,A,D,B").unwrap();
    let data = rows(Mode::Sequential { order }, 50, 0);
    let mut seen = Vec::new();
    for w in data.windows(2) {
        let m = moved(&w[0], &w[1]);
        assert_eq!(m.len(), 1);
        if seen.last() != Some(&m[0]) {
            seen.push(m[0]);
        }
    }
    assert_eq!(seen, order.to_vec());
}

/// Point 2: every digit moves between consecutive rows; the per-digit variation is
/// present and comes from the seed.
#[test]
fn parallel_moves_every_digit_with_seeded_variation() {
    let mode: Mode = "parallel".parse().unwrap();
    let data = rows(mode, 2000, 1);
    for w in data.windows(2) {
        assert_eq!(moved(&w[0], &w[1]).len(), 5);
    }
    let hand = Hand::kanguera();
    let exponents = |seed| {
        DatasetParams::new(mode, 2000)
            .with_seed(seed)
            .check(&hand)
            .unwrap()
            .exponents()
    };
    let e1 = exponents(1);
    assert!(e1.iter().any(|&g| (g - e1[0]).abs() > 0.05), "{e1:?}");
    assert_eq!(e1, exponents(1));
    assert_ne!(e1, exponents(2));
    // Halfway, the fingers are at different closures: compare B..E base flexion.
    let mid = &data[1000];
    let b2: Vec<f64> = [Digit::B, Digit::C, Digit::D, Digit::E]
        .iter()
        .map(|&d| digit_angles(mid, d)[1])
        .collect();
    assert!(b2.iter().any(|&v| (v - b2[0]).abs() > 0.02), "{b2:?}");
    assert_ne!(data, rows(mode, 2000, 2));
    // No variation: all fingers identical.
    let flat = rows(Mode::Parallel { variation: 0.0 }, 10, 1);
    assert_eq!(
        digit_angles(&flat[5], Digit::B),
        digit_angles(&flat[5], Digit::E)
    );
}

/// Point 3: in every mode every angle is inside its limit and θ4 = c·θ3.
#[test]
fn every_mode_stays_inside_the_limits() {
    let hand = Hand::kanguera();
    for mode in ["sequential", "parallel", "independent", "workspace"] {
        for row in rows(mode.parse().unwrap(), 3000, 9) {
            hand.check_angles(&row[15..35])
                .unwrap_or_else(|e| panic!("{mode}: {e}"));
            assert!(row.iter().all(|v| v.is_finite()));
        }
    }
}

#[test]
fn workspace_covers_the_abduction_range() {
    let hand = Hand::kanguera();
    let data = rows(Mode::Workspace, 2000, 3);
    let col = layout().column_index("C.theta1").unwrap();
    let (lo, hi) = data.iter().fold((f64::MAX, f64::MIN), |(lo, hi), r| {
        (lo.min(r[col]), hi.max(r[col]))
    });
    let limits = hand.limits(kanguera_model::JointId::new(
        Digit::C,
        kanguera_model::Joint::Theta1,
    ));
    assert!(lo < limits.lower + 0.05 * limits.range() && hi > limits.upper - 0.05 * limits.range());
}

#[test]
fn torques_follow_the_palm_and_the_grip() {
    let hand = Hand::kanguera();
    let base = DatasetParams::new(Mode::Independent, 20).with_seed(4);
    let plain: Vec<_> = base.clone().check(&hand).unwrap().rows().collect();
    let gripping: Vec<_> = base
        .clone()
        .with_grip_force(2.0)
        .check(&hand)
        .unwrap()
        .rows()
        .collect();
    let turned: Vec<_> = base
        .with_palm_rpy([0.0, -1.2, 0.0])
        .check(&hand)
        .unwrap()
        .rows()
        .collect();
    for i in 0..20 {
        assert_eq!(plain[i][..35], gripping[i][..35]);
        assert_ne!(plain[i][35..], gripping[i][35..]);
        assert_ne!(plain[i][35..], turned[i][35..]);
        let q = hand.check_angles(&plain[i][15..35]).unwrap();
        let g = hand.gravity_torques(&q, &kanguera_model::PalmOrientation::palm_down());
        assert_eq!(&plain[i][35..], &g[..]);
    }
}
