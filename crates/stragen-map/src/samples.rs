//! A training set: rows of a layout, normalized once.

use crate::MapError;
use stragen_groups::{Layout, Normalization};

/// Largest normalized magnitude accepted (the map's range is 0..1): beyond it squared
/// distances could overflow, and the row is far outside anything the map represents.
pub const MAX_NORMALIZED: f64 = 1e100;

/// Rows of a layout in normalized units, with the normalization that maps them back.
#[derive(Clone, Debug)]
pub struct TrainingSet {
    layout: Layout,
    normalization: Normalization,
    data: Vec<f64>,
}

impl TrainingSet {
    /// Normalizes `rows` (row-major, physical units, `layout.dim()` per row) by their
    /// own per-column minima and maxima; constant and near-constant columns (range below
    /// [`stragen_groups::NEAR_CONSTANT`] of their group's largest) are held at 0.5.
    pub fn new(layout: Layout, rows: Vec<f64>) -> Result<TrainingSet, MapError> {
        let normalization = Normalization::fit(&rows, layout.dim())?.with_layout(&layout);
        TrainingSet::with_normalization(layout, normalization, rows)
    }

    /// Normalizes `rows` with a given normalization (for example a map's, to validate
    /// it on new data).
    pub fn with_normalization(
        layout: Layout,
        normalization: Normalization,
        mut rows: Vec<f64>,
    ) -> Result<TrainingSet, MapError> {
        if normalization.dim() != layout.dim() {
            return Err(MapError::DimensionMismatch {
                what: "normalization",
                expected: layout.dim(),
                got: normalization.dim(),
            });
        }
        // Checks shape and finiteness.
        Normalization::fit(&rows, layout.dim())?;
        let normalization = normalization.with_layout(&layout);
        normalization.normalize_in_place(&mut rows);
        // Spec section 1: a normalized value that is not finite is an error, never a
        // silent infinity; nor one so large that a distance would overflow.
        if let Some(k) = rows
            .iter()
            .position(|v| v.is_nan() || v.abs() > MAX_NORMALIZED)
        {
            let d = layout.dim();
            return Err(MapError::OutOfRange {
                row: k / d,
                column: layout.columns()[k % d].name.clone(),
                value: rows[k],
            });
        }
        Ok(TrainingSet {
            layout,
            normalization,
            data: rows,
        })
    }

    /// The layout.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The normalization.
    pub fn normalization(&self) -> &Normalization {
        &self.normalization
    }

    /// Number of rows L.
    pub fn len(&self) -> usize {
        self.data.len() / self.layout.dim()
    }

    /// `true` if there are no rows (never, once built).
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Normalized row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let d = self.layout.dim();
        &self.data[i * d..(i + 1) * d]
    }

    /// All normalized rows, row-major.
    pub fn data(&self) -> &[f64] {
        &self.data
    }
}
