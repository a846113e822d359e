//! Motor Babbling, the input order p(ξ) (spec section 4).

use crate::TrainingSet;
use crate::search::BestTwo;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use std::ops::Range;
use stragen_groups::squared_distance;

/// Draws samples in Motor Babbling order.
///
/// An epoch presents every sample once. Each draw picks Q random candidates among the
/// samples not yet presented in the epoch (all that remain, if fewer; without
/// replacement) and returns the one nearest on group η to the last presented sample
/// (clean, not noisy); ties go to the candidate drawn first. The first draw of a run
/// is uniform. The last presented sample carries over from one epoch to the next.
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MotorBabbling, TrainingSet};
/// # use rand::SeedableRng;
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout, (0..10).map(f64::from).collect()).unwrap();
/// let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
/// let mut babbling = MotorBabbling::new(data.len(), 10);
/// let order: Vec<usize> = (0..10).map(|_| babbling.next(&mut rng, &data, 0..1)).collect();
/// // With Q ≥ L every draw is the nearest remaining sample: a walk along the line.
/// let mut sorted = order.clone();
/// sorted.sort();
/// assert_eq!(sorted, (0..10).collect::<Vec<_>>());
/// assert!(order.windows(2).all(|w| w[0].abs_diff(w[1]) <= 9));
/// ```
#[derive(Clone, Debug)]
pub struct MotorBabbling {
    samples: usize,
    q: usize,
    pool: Vec<u32>,
    last: Option<u32>,
    epochs: u64,
}

impl MotorBabbling {
    /// A run over `samples` samples with `q` candidates per draw.
    pub fn new(samples: usize, q: usize) -> MotorBabbling {
        MotorBabbling {
            samples,
            q: q.max(1),
            pool: Vec::new(),
            last: None,
            epochs: 0,
        }
    }

    /// Epochs begun so far.
    pub fn epochs(&self) -> u64 {
        self.epochs
    }

    /// Draws the next sample's index.
    pub fn next(&mut self, rng: &mut ChaCha8Rng, data: &TrainingSet, eta: Range<usize>) -> usize {
        self.next_by(rng, |i| &data.row(i)[eta.clone()])
    }

    /// [`MotorBabbling::next`] on any rows: `eta_of(i)` is sample `i`'s group η
    /// (normalized), so the draws can be made from the η columns alone (say, where the
    /// rest of a large data set lies elsewhere). The same rows give the same draws.
    pub fn next_by<'a>(
        &mut self,
        rng: &mut ChaCha8Rng,
        eta_of: impl Fn(usize) -> &'a [f64],
    ) -> usize {
        if self.pool.is_empty() {
            self.pool.extend(0..self.samples as u32);
            self.epochs += 1;
        }
        let chosen = match self.last {
            None => rng.random_range(0..self.pool.len()),
            Some(last) => {
                let target = eta_of(last as usize);
                let k = self.q.min(self.pool.len());
                let mut best = (f64::INFINITY, 0);
                for c in 0..k {
                    let j = rng.random_range(c..self.pool.len());
                    self.pool.swap(c, j);
                    let d = squared_distance(eta_of(self.pool[c] as usize), target);
                    if d < best.0 {
                        best = (d, c);
                    }
                }
                best.1
            }
        };
        let sample = self.pool.swap_remove(chosen);
        self.last = Some(sample);
        sample as usize
    }
}

/// Draws per batch of [`clean_winners`].
const BATCH: u64 = 1024;

/// Runs `iterations` Motor Babbling draws of clean samples (a fresh run on `rng`) and
/// finds each draw's best and second-best nodes on η. The draws are made in order, a
/// batch ahead: while the rayon pool searches one [`BATCH`] of draws (sixteen to a
/// task, four to a pass over the map's blocks), the calling thread draws the next.
/// `visit(draw, row, s1, s2)` is called in draw order (draws numbered from 1), so
/// results do not depend on the number of threads. A one-node map gives (0, 0).
pub(crate) fn clean_winners(
    map: &crate::Map,
    data: &TrainingSet,
    rng: &mut ChaCha8Rng,
    iterations: u64,
    mut visit: impl FnMut(u64, usize, u32, u32),
) {
    use rayon::prelude::*;
    let eta = map.store.eta_range();
    let mut babbling = MotorBabbling::new(data.len(), map.params().given().q);
    let mut draw = |n: u64, rows: &mut Vec<usize>| {
        rows.clear();
        rows.extend((0..n).map(|_| babbling.next(rng, data, eta.clone())));
    };
    let search = |rows: &[usize]| -> Vec<(u32, u32)> {
        if map.node_count() < 2 {
            return vec![(0, 0); rows.len()];
        }
        let found: Vec<Vec<(u32, u32)>> = rows
            .par_chunks(16)
            .map(|chunk| {
                let xs: Vec<&[f64]> = chunk.iter().map(|&i| &data.row(i)[eta.clone()]).collect();
                map.store
                    .best_two_batch(&xs)
                    .iter()
                    .map(BestTwo::ids)
                    .collect::<Vec<_>>()
            })
            .collect();
        found.into_iter().flatten().collect()
    };
    let mut rows = Vec::with_capacity(BATCH as usize);
    let mut ahead = Vec::with_capacity(BATCH as usize);
    draw(BATCH.min(iterations), &mut rows);
    let mut done = 0;
    while done < iterations {
        let batch = rows.len() as u64;
        let following = BATCH.min(iterations - done - batch);
        let ((), winners) = rayon::join(|| draw(following, &mut ahead), || search(&rows));
        for (k, (&row, &(s1, s2))) in rows.iter().zip(&winners).enumerate() {
            visit(done + k as u64 + 1, row, s1, s2);
        }
        done += batch;
        std::mem::swap(&mut rows, &mut ahead);
    }
}
