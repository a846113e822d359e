//! The validation error (spec section 9).

use crate::{Map, MapError, TrainingSet};
use serde::{Deserialize, Serialize};
use stragen_groups::distance;

/// Validation errors of a map on a data set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Validation {
    /// I: draws averaged over.
    pub iterations: u64,
    /// e: mean Euclidean distance, whole vector, normalized units, between a sample and
    /// its best-matching node (found on η).
    pub error: f64,
    /// Per group (in layout order): its name, the mean distance on the group, and its
    /// largest per-column error in % of the column's range.
    pub groups: Vec<GroupValidation>,
    /// Largest per-column error over all columns, % of that column's range.
    pub max_column_percent: f64,
    /// The column where it occurs.
    pub max_column: String,
    /// Per column (in layout order): its name, its mean and its largest error, % of the
    /// column's range.
    pub columns: Vec<ColumnValidation>,
}

/// Validation figures of one column.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnValidation {
    /// The column's name.
    pub name: String,
    /// Mean of |sample − node| over the draws, % of the column's range.
    pub mean_percent: f64,
    /// Largest |sample − node| over the draws, % of the column's range.
    pub max_percent: f64,
}

/// Validation figures of one group.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupValidation {
    /// The group's name.
    pub name: String,
    /// Mean distance on the group (normalized units).
    pub mean_error: f64,
    /// Largest per-column error of the group, % of the column's range.
    pub max_column_percent: f64,
}

/// Validates `map` on `data` (spec section 9): I Motor Babbling draws of clean samples
/// (a fresh run on a copy of the map's generator, so validating does not change the
/// map), each matched to its best node on η.
///
/// # Arguments
/// * `map` — a map (trained, pruned or not), with at least one node.
/// * `data` — samples of the map's layout, normalized by the map's normalization.
/// * `iterations` — I.
///
/// # Returns
/// e, per-group errors, each column's mean and largest error, and the largest of all.
///
/// # Complexity
/// O(I·(N·D_η + D)).
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train, validate};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout, (0..100).map(f64::from).collect()).unwrap();
/// let params = MapParams::default().with_p(0.01).check(data.layout()).unwrap();
/// let map = train(&data, &params).unwrap();
/// let v = validate(&map, &data, 500).unwrap();
/// assert!(v.error < 0.02); // nodes every ≈ 0.01
/// ```
pub fn validate(map: &Map, data: &TrainingSet, iterations: u64) -> Result<Validation, MapError> {
    if !data.layout().same_columns(map.layout()) {
        return Err(MapError::LayoutMismatch);
    }
    if iterations == 0 {
        return Err(crate::ParamError::PruneIterations(0).into());
    }
    map.require_nodes(2)?;
    let mut rng = map.rng.rng();
    let mut sums = ValidationSums::new(map.layout());
    crate::babbling::clean_winners(map, data, &mut rng, iterations, |_, i, best, _| {
        sums.add(map, data.row(i), best);
    });
    sums.finish(map.layout())
}

/// The rows [`validate`] draws, in order: its I Motor Babbling draws of clean samples,
/// made from the η columns alone. `eta_rows` holds every sample's group η, row-major and
/// normalized as [`validate`]'s data set is (the map's group η: `eta_rows.len()` is a
/// multiple of its width). With [`ValidationSums`], a data set held in parts validates
/// as a whole: the draws made once here, each part's draws summed where it lies.
///
/// # Errors
/// [`MapError::TooFewNodes`] below two nodes, [`MapError::DimensionMismatch`] for rows
/// not of η's width (or none), a [`crate::ParamError`] for I = 0.
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, ValidationSums, train, validate, validation_draws};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout, (0..100).map(f64::from).collect()).unwrap();
/// let params = MapParams::default().with_p(0.01).check(data.layout()).unwrap();
/// let map = train(&data, &params).unwrap();
/// // η is the one column here: the draws, then the first 50 rows' and the rest's sums.
/// let eta: Vec<f64> = (0..data.len()).flat_map(|i| data.row(i).to_vec()).collect();
/// let draws = validation_draws(&map, &eta, 500).unwrap();
/// let (low, high): (Vec<usize>, Vec<usize>) = draws.iter().partition(|&&i| i < 50);
/// let mut sums = ValidationSums::new(map.layout());
/// sums.add_draws(&map, &data, &low).unwrap();
/// let mut rest = ValidationSums::new(map.layout());
/// rest.add_draws(&map, &data, &high).unwrap();
/// sums.merge(&rest).unwrap();
/// let whole = validate(&map, &data, 500).unwrap();
/// let parts = sums.finish(map.layout()).unwrap();
/// assert!((parts.error - whole.error).abs() <= 1e-12 * whole.error);
/// assert_eq!(parts.max_column_percent, whole.max_column_percent);
/// ```
pub fn validation_draws(
    map: &Map,
    eta_rows: &[f64],
    iterations: u64,
) -> Result<Vec<usize>, MapError> {
    if iterations == 0 {
        return Err(crate::ParamError::PruneIterations(0).into());
    }
    map.require_nodes(2)?;
    let width = map.store.eta_range().len();
    if eta_rows.is_empty() || !eta_rows.len().is_multiple_of(width) {
        return Err(MapError::DimensionMismatch {
            what: "the η rows",
            expected: width,
            got: eta_rows.len(),
        });
    }
    let mut rng = map.rng.rng();
    let mut babbling = crate::MotorBabbling::new(eta_rows.len() / width, map.params().given().q);
    let eta_of = |i: usize| &eta_rows[i * width..(i + 1) * width];
    Ok((0..iterations)
        .map(|_| babbling.next_by(&mut rng, eta_of))
        .collect())
}

/// What [`validate`] averages, summed over some draws: partial sums over disjoint
/// draws of one run (say, the draws of [`validation_draws`] that fall in each part of a
/// data set held in parts) [`merge`](ValidationSums::merge) into the whole run's, and
/// [`finish`](ValidationSums::finish) gives [`validate`]'s figures — the largest errors
/// exactly, e and the means up to the order of summation (a relative 10⁻¹² is ample).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ValidationSums {
    /// Draws summed.
    pub draws: u64,
    /// Sum of the whole vector's distances (normalized units).
    pub total: f64,
    /// Per group, the sum of its distances.
    pub groups: Vec<f64>,
    /// Per column, the sum of |sample − node| (normalized units).
    pub column_sum: Vec<f64>,
    /// Per column, the largest |sample − node|.
    pub column_max: Vec<f64>,
}

impl ValidationSums {
    /// No draw yet, for `layout`'s groups and columns.
    pub fn new(layout: &stragen_groups::Layout) -> ValidationSums {
        ValidationSums {
            draws: 0,
            total: 0.0,
            groups: vec![0.0; layout.groups().len()],
            column_sum: vec![0.0; layout.dim()],
            column_max: vec![0.0; layout.dim()],
        }
    }

    /// Adds one draw: sample `x` (normalized) matched to node `best`.
    fn add(&mut self, map: &Map, x: &[f64], best: u32) {
        let w = map.store.graph().weight(best);
        self.draws += 1;
        self.total += distance(x, w);
        for (sum, g) in self.groups.iter_mut().zip(map.layout().groups()) {
            *sum += distance(&x[g.range()], &w[g.range()]);
        }
        for ((m, sum), (a, b)) in self
            .column_max
            .iter_mut()
            .zip(&mut self.column_sum)
            .zip(x.iter().zip(w))
        {
            *m = m.max((a - b).abs());
            *sum += (a - b).abs();
        }
    }

    /// Adds the draws of `rows` of `data` (indices into it, repeats counted each time),
    /// each matched to its best node on η, in order.
    ///
    /// # Errors
    /// [`MapError::LayoutMismatch`] for another layout, [`MapError::RowOutOfRange`] for
    /// an index beyond `data`, [`MapError::DimensionMismatch`] for sums of another
    /// layout, [`MapError::TooFewNodes`] below two nodes.
    pub fn add_draws(
        &mut self,
        map: &Map,
        data: &TrainingSet,
        rows: &[usize],
    ) -> Result<(), MapError> {
        use rayon::prelude::*;
        if !data.layout().same_columns(map.layout()) {
            return Err(MapError::LayoutMismatch);
        }
        self.check_shape(map.layout())?;
        map.require_nodes(2)?;
        if let Some(&row) = rows.iter().find(|&&i| i >= data.len()) {
            return Err(MapError::RowOutOfRange {
                row,
                rows: data.len(),
            });
        }
        let eta = map.store.eta_range();
        let winners: Vec<u32> = rows
            .par_chunks(16)
            .flat_map_iter(|chunk| {
                let xs: Vec<&[f64]> = chunk.iter().map(|&i| &data.row(i)[eta.clone()]).collect();
                map.store
                    .best_two_batch(&xs)
                    .into_iter()
                    .map(|b| b.ids().0)
                    .collect::<Vec<_>>()
            })
            .collect();
        for (&i, &best) in rows.iter().zip(&winners) {
            self.add(map, data.row(i), best);
        }
        Ok(())
    }

    fn check_shape(&self, layout: &stragen_groups::Layout) -> Result<(), MapError> {
        let dims = [
            ("the group sums", self.groups.len(), layout.groups().len()),
            ("the column sums", self.column_sum.len(), layout.dim()),
            ("the column maxima", self.column_max.len(), layout.dim()),
        ];
        match dims.into_iter().find(|(_, got, expected)| got != expected) {
            Some((what, got, expected)) => Err(MapError::DimensionMismatch {
                what,
                expected,
                got,
            }),
            None => Ok(()),
        }
    }

    /// Adds `other`'s draws (of the same layout).
    ///
    /// # Errors
    /// [`MapError::DimensionMismatch`] for sums of another shape.
    pub fn merge(&mut self, other: &ValidationSums) -> Result<(), MapError> {
        let shape = |s: &ValidationSums| (s.groups.len(), s.column_sum.len(), s.column_max.len());
        if shape(self) != shape(other) {
            return Err(MapError::DimensionMismatch {
                what: "the sums merged",
                expected: self.column_sum.len(),
                got: other.column_sum.len(),
            });
        }
        self.draws += other.draws;
        self.total += other.total;
        for (a, b) in self.groups.iter_mut().zip(&other.groups) {
            *a += b;
        }
        for (a, b) in self.column_sum.iter_mut().zip(&other.column_sum) {
            *a += b;
        }
        for (a, b) in self.column_max.iter_mut().zip(&other.column_max) {
            *a = a.max(*b);
        }
        Ok(())
    }

    /// The figures of [`validate`] from these sums (I = the draws summed), named by
    /// `layout`.
    ///
    /// # Errors
    /// [`MapError::DimensionMismatch`] for sums of another layout, a
    /// [`crate::ParamError`] for no draw.
    pub fn finish(&self, layout: &stragen_groups::Layout) -> Result<Validation, MapError> {
        self.check_shape(layout)?;
        if self.draws == 0 {
            return Err(crate::ParamError::PruneIterations(0).into());
        }
        let groups = layout.groups();
        let n = self.draws as f64;
        let (max_at, &max) = self
            .column_max
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("at least one column");
        Ok(Validation {
            iterations: self.draws,
            error: self.total / n,
            groups: groups
                .iter()
                .zip(&self.groups)
                .map(|(g, s)| GroupValidation {
                    name: g.name().to_owned(),
                    mean_error: s / n,
                    max_column_percent: 100.0
                        * self.column_max[g.range()]
                            .iter()
                            .fold(0.0_f64, |a, &b| a.max(b)),
                })
                .collect(),
            max_column_percent: 100.0 * max,
            max_column: layout.columns()[max_at].name.clone(),
            columns: layout
                .columns()
                .iter()
                .zip(self.column_sum.iter().zip(&self.column_max))
                .map(|(c, (sum, max))| ColumnValidation {
                    name: c.name.clone(),
                    mean_percent: 100.0 * sum / n,
                    max_percent: 100.0 * max,
                })
                .collect(),
        })
    }
}
