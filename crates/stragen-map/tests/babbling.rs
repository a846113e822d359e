//! Motor Babbling: epochs, candidates, carry-over.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use stragen_groups::Layout;
use stragen_map::{MotorBabbling, TrainingSet};

fn line(n: usize) -> TrainingSet {
    let layout = Layout::from_json(
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#,
    )
    .unwrap();
    TrainingSet::new(layout, (0..n).map(|i| i as f64).collect()).unwrap()
}

#[test]
fn every_epoch_presents_every_sample_once() {
    let data = line(37);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut b = MotorBabbling::new(37, 10);
    for epoch in 1..=4 {
        let mut seen: Vec<usize> = (0..37).map(|_| b.next(&mut rng, &data, 0..1)).collect();
        assert_eq!(b.epochs(), epoch);
        seen.sort();
        assert_eq!(seen, (0..37).collect::<Vec<_>>());
    }
}

#[test]
fn q_one_is_a_random_permutation_and_large_q_walks() {
    let data = line(200);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut random = MotorBabbling::new(200, 1);
    let order: Vec<usize> = (0..200)
        .map(|_| random.next(&mut rng, &data, 0..1))
        .collect();
    let jumps =
        |o: &[usize]| o.windows(2).map(|w| w[0].abs_diff(w[1])).sum::<usize>() as f64 / 199.0;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut walking = MotorBabbling::new(200, 10);
    let walk: Vec<usize> = (0..200)
        .map(|_| walking.next(&mut rng, &data, 0..1))
        .collect();
    // A uniform permutation jumps ≈ L/3 on average; nearest-of-10 much less.
    assert!(jumps(&order) > 40.0, "{}", jumps(&order));
    assert!(
        jumps(&walk) < 0.5 * jumps(&order),
        "{} vs {}",
        jumps(&walk),
        jumps(&order)
    );
}

#[test]
fn last_sample_carries_over_into_the_next_epoch() {
    // With Q ≥ L the first draw of epoch 2 is the sample nearest to the last of epoch 1.
    let data = line(10);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut b = MotorBabbling::new(10, 100);
    let first: Vec<usize> = (0..10).map(|_| b.next(&mut rng, &data, 0..1)).collect();
    let next = b.next(&mut rng, &data, 0..1);
    let last = *first.last().unwrap();
    assert_eq!(next, last, "the nearest to the last presented is itself");
}

#[test]
fn same_seed_same_order() {
    let data = line(50);
    let run = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut b = MotorBabbling::new(50, 10);
        (0..150)
            .map(|_| b.next(&mut rng, &data, 0..1))
            .collect::<Vec<_>>()
    };
    assert_eq!(run(9), run(9));
    assert_ne!(run(9), run(10));
}
