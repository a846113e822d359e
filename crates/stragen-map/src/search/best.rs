//! [`BestTwo`]: the one rule every search answers by — the two nearest nodes by squared
//! distance, ties to the lower id.

/// The two nodes nearest a point: ids and squared distances, nearest first. Ordered by
/// squared distance, then by id (ties go to the lower id), whatever order the
/// candidates come in; a NaN distance is never among the two.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BestTwo {
    /// Nearest node.
    pub first: u32,
    /// Its squared distance.
    pub first_sq: f64,
    /// Second-nearest node.
    pub second: u32,
    /// Its squared distance.
    pub second_sq: f64,
}

/// `(sq, id)` comes before `(than_sq, than_id)`.
#[inline]
fn before(sq: f64, id: u32, than_sq: f64, than_id: u32) -> bool {
    sq < than_sq || (sq == than_sq && id < than_id)
}

impl BestTwo {
    /// No candidate yet.
    pub const NONE: BestTwo = BestTwo {
        first: u32::MAX,
        first_sq: f64::INFINITY,
        second: u32::MAX,
        second_sq: f64::INFINITY,
    };

    /// Offers a candidate; one already held is not taken twice.
    #[inline]
    pub fn offer(&mut self, id: u32, sq: f64) {
        if before(sq, id, self.second_sq, self.second) && id != self.first {
            if before(sq, id, self.first_sq, self.first) {
                (self.second, self.second_sq) = (self.first, self.first_sq);
                (self.first, self.first_sq) = (id, sq);
            } else {
                (self.second, self.second_sq) = (id, sq);
            }
        }
    }

    /// The two best of both.
    pub fn merge(mut self, other: BestTwo) -> BestTwo {
        for (id, sq) in [
            (other.first, other.first_sq),
            (other.second, other.second_sq),
        ] {
            if id != u32::MAX {
                self.offer(id, sq);
            }
        }
        self
    }

    /// The two ids, nearest first.
    pub fn ids(&self) -> (u32, u32) {
        (self.first, self.second)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Any offering order gives the two least (distance, id) pairs, duplicates
        /// offered twice taken once.
        #[test]
        fn two_least_pairs_in_any_order(mut items in proptest::collection::vec((0u32..40, 0u8..6), 2..60)) {
            items.sort();
            items.dedup_by_key(|i| i.0);
            prop_assume!(items.len() >= 2);
            let mut sorted: Vec<(f64, u32)> = items.iter().map(|&(id, d)| (f64::from(d), id)).collect();
            sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for rotation in 0..items.len() {
                let mut best = BestTwo::NONE;
                for k in 0..items.len() {
                    let (id, d) = items[(k + rotation) % items.len()];
                    best.offer(id, f64::from(d));
                    best.offer(id, f64::from(d));
                }
                prop_assert_eq!(best.ids(), (sorted[0].1, sorted[1].1));
                let (lo, hi) = items.split_at(rotation.min(items.len()));
                let part = |xs: &[(u32, u8)]| xs.iter().fold(BestTwo::NONE, |mut b, &(id, d)| { b.offer(id, f64::from(d)); b });
                prop_assert_eq!(part(lo).merge(part(hi)).ids(), (sorted[0].1, sorted[1].1));
            }
        }
    }

    #[test]
    fn nan_is_never_best() {
        let mut best = BestTwo::NONE;
        best.offer(0, f64::NAN);
        best.offer(1, 2.0);
        best.offer(2, f64::NAN);
        best.offer(3, 1.0);
        assert_eq!(best.ids(), (3, 1));
    }
}
