//! A training set: rows of a layout, normalized once.

use crate::MapError;
use stragen_groups::{Layout, Normalization};

/// Rows of a layout in normalized units, with the normalization that maps them back.
#[derive(Clone, Debug)]
pub struct TrainingSet {
    layout: Layout,
    normalization: Normalization,
    data: Vec<f64>,
}

impl TrainingSet {
    /// Normalizes `rows` (row-major, physical units, `layout.dim()` per row) by their
    /// own per-column minima and maxima.
    pub fn new(layout: Layout, rows: Vec<f64>) -> Result<TrainingSet, MapError> {
        let normalization = Normalization::fit(&rows, layout.dim())?;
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
        normalization.normalize_in_place(&mut rows);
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
