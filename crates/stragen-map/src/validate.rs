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
    let layout = map.layout();
    let mut rng = map.rng.rng();
    let groups = layout.groups();
    let mut total = 0.0;
    let mut group_sums = vec![0.0; groups.len()];
    let mut column_max = vec![0.0_f64; layout.dim()];
    let mut column_sum = vec![0.0_f64; layout.dim()];
    crate::babbling::clean_winners(map, data, &mut rng, iterations, |_, i, best, _| {
        let x = data.row(i);
        let w = map.store.graph().weight(best);
        total += distance(x, w);
        for (sum, g) in group_sums.iter_mut().zip(groups) {
            *sum += distance(&x[g.range()], &w[g.range()]);
        }
        for ((m, sum), (a, b)) in column_max
            .iter_mut()
            .zip(&mut column_sum)
            .zip(x.iter().zip(w))
        {
            *m = m.max((a - b).abs());
            *sum += (a - b).abs();
        }
    });
    let n = iterations as f64;
    let (max_at, &max) = column_max
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .expect("at least one column");
    Ok(Validation {
        iterations,
        error: total / n,
        groups: groups
            .iter()
            .zip(&group_sums)
            .map(|(g, s)| GroupValidation {
                name: g.name().to_owned(),
                mean_error: s / n,
                max_column_percent: 100.0
                    * column_max[g.range()].iter().fold(0.0_f64, |a, &b| a.max(b)),
            })
            .collect(),
        max_column_percent: 100.0 * max,
        max_column: layout.columns()[max_at].name.clone(),
        columns: layout
            .columns()
            .iter()
            .zip(column_sum.iter().zip(&column_max))
            .map(|(c, (sum, max))| ColumnValidation {
                name: c.name.clone(),
                mean_percent: 100.0 * sum / n,
                max_percent: 100.0 * max,
            })
            .collect(),
    })
}
