//! Per-column min–max normalization to [0, 1].

use serde::{Deserialize, Serialize};

/// Why a normalization cannot be fitted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum NormalizationError {
    /// No rows, or zero columns.
    #[error("no data to normalize ({rows} rows of {dim} columns)")]
    Empty {
        /// Rows given.
        rows: usize,
        /// Columns per row.
        dim: usize,
    },
    /// The buffer is not a whole number of rows.
    #[error("{len} values are not a whole number of rows of {dim}")]
    Ragged {
        /// Values given.
        len: usize,
        /// Columns per row.
        dim: usize,
    },
    /// A value is NaN or infinite.
    #[error("row {row}, column {column}: value {value} is not finite")]
    NotFinite {
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        column: usize,
        /// The value.
        value: f64,
    },
    /// A column's range `max − min` is not a finite number (its values span more than
    /// f64 can hold).
    #[error("column {column}: the range of its values, {min:e} to {max:e}, overflows")]
    RangeOverflow {
        /// Column (0-based).
        column: usize,
        /// Its minimum.
        min: f64,
        /// Its maximum.
        max: f64,
    },
    /// Bounds of different lengths, or none.
    #[error("{min} minima and {max} maxima: one of each per column is needed")]
    BoundsLength {
        /// Minima given.
        min: usize,
        /// Maxima given.
        max: usize,
    },
    /// A column's bounds are not finite, or the minimum is above the maximum.
    #[error("column {column}: bounds [{min:e}, {max:e}] are not finite and ordered")]
    Bounds {
        /// Column (0-based).
        column: usize,
        /// Its minimum.
        min: f64,
        /// Its maximum.
        max: f64,
    },
}

/// Each column mapped to [0, 1] by its own minimum and maximum; a constant column
/// (max = min) maps to 0.5 and is reported by [`Normalization::constant_columns`]. With
/// the layout known ([`Normalization::with_layout`]), a near-constant column — range
/// below [`NEAR_CONSTANT`] of the largest range in its group — counts as constant
/// (spec section 1).
///
/// # Example
/// ```
/// use stragen_groups::Normalization;
/// let rows = [0.0, 5.0, 2.0, 5.0, 4.0, 5.0]; // 3 rows × 2 columns, column 1 constant
/// let n = Normalization::fit(&rows, 2).unwrap();
/// assert_eq!(n.normalize(0, 2.0), 0.5);
/// assert_eq!(n.normalize(1, 5.0), 0.5);
/// assert_eq!(n.constant_columns(), vec![1]);
/// assert_eq!(n.denormalize(0, 0.25), 1.0);
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalization {
    min: Vec<f64>,
    max: Vec<f64>,
    /// Columns held at 0.5: exactly constant, or near-constant in their group. Derived
    /// from the bounds and the layout, never stored (a map file holds the bounds).
    #[serde(skip)]
    constant: Vec<bool>,
}

/// A column whose range is below this fraction of the largest range in its group is
/// near-constant: numerical noise, treated as constant (spec section 1).
pub const NEAR_CONSTANT: f64 = 1e-9;

impl Normalization {
    /// Fits the per-column minima and maxima of row-major `rows` with `dim` columns.
    pub fn fit(rows: &[f64], dim: usize) -> Result<Normalization, NormalizationError> {
        if dim == 0 || rows.is_empty() {
            return Err(NormalizationError::Empty {
                rows: rows.len().checked_div(dim).unwrap_or(0),
                dim,
            });
        }
        if !rows.len().is_multiple_of(dim) {
            return Err(NormalizationError::Ragged {
                len: rows.len(),
                dim,
            });
        }
        let mut min = vec![f64::INFINITY; dim];
        let mut max = vec![f64::NEG_INFINITY; dim];
        for (r, row) in rows.chunks_exact(dim).enumerate() {
            for (j, &v) in row.iter().enumerate() {
                if !v.is_finite() {
                    return Err(NormalizationError::NotFinite {
                        row: r,
                        column: j,
                        value: v,
                    });
                }
                min[j] = min[j].min(v);
                max[j] = max[j].max(v);
            }
        }
        if let Some(column) = (0..dim).find(|&j| !(max[j] - min[j]).is_finite()) {
            return Err(NormalizationError::RangeOverflow {
                column,
                min: min[column],
                max: max[column],
            });
        }
        Ok(Normalization::exact(min, max))
    }

    /// Bounds with the exactly constant columns flagged.
    fn exact(min: Vec<f64>, max: Vec<f64>) -> Normalization {
        let constant = min.iter().zip(&max).map(|(a, b)| b - a == 0.0).collect();
        Normalization { min, max, constant }
    }

    /// Flags the near-constant columns of each group of `layout` (range below
    /// [`NEAR_CONSTANT`] of the largest range in the group) as constant, beside the
    /// exactly constant ones. A layout of another dimension leaves the flags as they are.
    ///
    /// # Example
    /// ```
    /// use stragen_groups::{Layout, Normalization};
    /// let layout = Layout::from_json(r#"{"groups": [{"name": "tau", "subgroups": [
    ///   {"name": "a", "columns": [{"name": "t1", "unit": "N·m"}, {"name": "t2", "unit": "N·m"}]}]}]}"#).unwrap();
    /// // t2 is zero up to round-off.
    /// let rows = [0.0, 0.0, 2.0, 1e-17, 1.0, -1e-17];
    /// let n = Normalization::fit(&rows, 2).unwrap();
    /// assert_eq!(n.constant_columns(), Vec::<usize>::new());
    /// let n = n.with_layout(&layout);
    /// assert_eq!(n.constant_columns(), vec![1]);
    /// assert_eq!(n.normalize(1, 1e-17), 0.5);
    /// ```
    pub fn with_layout(mut self, layout: &crate::Layout) -> Normalization {
        if layout.dim() != self.dim() {
            return self;
        }
        self.constant = (0..self.dim()).map(|j| self.range(j) == 0.0).collect();
        for group in layout.groups() {
            let r = group.range();
            let largest = r.clone().map(|j| self.range(j)).fold(0.0, f64::max);
            for j in r {
                if self.range(j) < NEAR_CONSTANT * largest {
                    self.constant[j] = true;
                }
            }
        }
        self
    }

    /// Whether column `j` is held at 0.5 (constant, or near-constant in its group).
    pub fn is_constant(&self, j: usize) -> bool {
        self.constant
            .get(j)
            .copied()
            .unwrap_or(self.range(j) == 0.0)
    }

    /// Builds from known minima and maxima (e.g. a stored map).
    ///
    /// # Errors
    /// [`NormalizationError::BoundsLength`] for lengths that differ or are zero,
    /// [`NormalizationError::Bounds`] naming the first column whose bounds are not
    /// finite and ordered.
    pub fn from_bounds(min: Vec<f64>, max: Vec<f64>) -> Result<Normalization, NormalizationError> {
        if min.len() != max.len() || min.is_empty() {
            return Err(NormalizationError::BoundsLength {
                min: min.len(),
                max: max.len(),
            });
        }
        if let Some(column) = (0..min.len()).find(|&j| {
            !(min[j].is_finite()
                && max[j].is_finite()
                && min[j] <= max[j]
                && (max[j] - min[j]).is_finite())
        }) {
            return Err(NormalizationError::Bounds {
                column,
                min: min[column],
                max: max[column],
            });
        }
        Ok(Normalization::exact(min, max))
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.min.len()
    }

    /// Per-column minima.
    pub fn min(&self) -> &[f64] {
        &self.min
    }

    /// Per-column maxima.
    pub fn max(&self) -> &[f64] {
        &self.max
    }

    /// `max − min` of column `j` (0 for a constant column).
    pub fn range(&self, j: usize) -> f64 {
        self.max[j] - self.min[j]
    }

    /// Columns held at 0.5: those whose minimum equals their maximum, and with
    /// [`Normalization::with_layout`] the near-constant ones.
    pub fn constant_columns(&self) -> Vec<usize> {
        (0..self.dim()).filter(|&j| self.is_constant(j)).collect()
    }

    /// Clamps the row-major `rows` into the range, column by column (the columns held at
    /// 0.5 left as they are: their values enter no distance). After it,
    /// [`Normalization::out_of_range`] finds nothing.
    pub fn clamp_rows(&self, rows: &mut [f64]) {
        let dim = self.dim();
        for row in rows.chunks_exact_mut(dim) {
            for (j, v) in row.iter_mut().enumerate() {
                if !self.is_constant(j) {
                    *v = v.clamp(self.min[j], self.max[j]);
                }
            }
        }
    }

    /// How far the row-major `rows` (this normalization's columns) leave its range: a
    /// map's own training data never does; another recording may. A value counts as
    /// outside when it lies beyond `[min, max]` by more than 10⁻¹² of the range (round-off
    /// of a value written and read back); the columns held at 0.5
    /// ([`Normalization::is_constant`]) are not looked at, as their values enter no
    /// distance.
    ///
    /// ```
    /// use stragen_groups::Normalization;
    /// let n = Normalization::fit(&[0.0, 10.0, 1.0, 20.0], 2).unwrap();
    /// let o = n.out_of_range(&[0.5, 15.0, 1.5, 25.0, -0.25, 5.0]);
    /// assert_eq!((o.rows, o.of), (2, 3));
    /// assert_eq!(o.columns[0].column, 0);
    /// assert_eq!((o.columns[0].rows, o.columns[0].below, o.columns[0].above), (2, 0.25, 0.5));
    /// assert_eq!((o.columns[1].rows, o.columns[1].below, o.columns[1].above), (2, 5.0, 5.0));
    /// let mut rows = [0.5, 15.0, 1.5, 25.0, -0.25, 5.0];
    /// n.clamp_rows(&mut rows);
    /// assert_eq!(rows, [0.5, 15.0, 1.0, 20.0, 0.0, 10.0]);
    /// assert!(n.out_of_range(&rows).is_empty());
    /// ```
    pub fn out_of_range(&self, rows: &[f64]) -> OutOfRange {
        let dim = self.dim();
        let mut columns: Vec<ColumnOutside> = (0..dim)
            .map(|column| ColumnOutside {
                column,
                rows: 0,
                below: 0.0,
                above: 0.0,
            })
            .collect();
        let mut outside_rows = 0;
        for row in rows.chunks_exact(dim) {
            let mut outside = false;
            for (j, (&v, c)) in row.iter().zip(&mut columns).enumerate() {
                if self.is_constant(j) {
                    continue;
                }
                let tolerance = 1e-12 * self.range(j);
                let below = self.min[j] - v;
                let above = v - self.max[j];
                if below > tolerance || above > tolerance {
                    c.rows += 1;
                    c.below = c.below.max(below);
                    c.above = c.above.max(above);
                    outside = true;
                }
            }
            outside_rows += usize::from(outside);
        }
        columns.retain(|c| c.rows > 0);
        OutOfRange {
            rows: outside_rows,
            of: rows.len() / dim.max(1),
            columns,
        }
    }

    /// Physical value → normalized value of column `j` (0.5 for a constant column).
    pub fn normalize(&self, j: usize, value: f64) -> f64 {
        if self.is_constant(j) {
            0.5
        } else {
            (value - self.min[j]) / self.range(j)
        }
    }

    /// Normalized value → physical value of column `j` (a constant column gives its value).
    pub fn denormalize(&self, j: usize, value: f64) -> f64 {
        self.min[j] + value * self.range(j)
    }

    /// Normalizes one row into `out` (same length as the row, = D).
    pub fn normalize_row(&self, row: &[f64], out: &mut [f64]) {
        for (j, (o, &v)) in out.iter_mut().zip(row).enumerate() {
            *o = self.normalize(j, v);
        }
    }

    /// Denormalizes one row into `out`.
    pub fn denormalize_row(&self, row: &[f64], out: &mut [f64]) {
        for (j, (o, &v)) in out.iter_mut().zip(row).enumerate() {
            *o = self.denormalize(j, v);
        }
    }

    /// Normalizes row-major rows in place.
    pub fn normalize_in_place(&self, rows: &mut [f64]) {
        let dim = self.dim();
        for row in rows.chunks_exact_mut(dim) {
            for (j, v) in row.iter_mut().enumerate() {
                *v = self.normalize(j, *v);
            }
        }
    }
}

/// Rows beyond a [`Normalization`]'s range ([`Normalization::out_of_range`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OutOfRange {
    /// Rows with at least one value outside.
    pub rows: usize,
    /// Rows looked at.
    pub of: usize,
    /// The columns with values outside, in column order.
    pub columns: Vec<ColumnOutside>,
}

/// One column's values beyond its range.
#[derive(Clone, Debug, PartialEq)]
pub struct ColumnOutside {
    /// The column's index.
    pub column: usize,
    /// Rows whose value lies outside.
    pub rows: usize,
    /// How far the lowest value lies below the minimum (physical units; 0 if none does).
    pub below: f64,
    /// How far the highest value lies above the maximum (0 if none does).
    pub above: f64,
}

impl OutOfRange {
    /// `true` when every row lies within the range.
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// One line for a person: `812 of 1500 rows lie outside the range: `q1` in 640 rows,
    /// up to 0.42 rad above its maximum 1.1; …` (at most `shown` columns named).
    pub fn describe(
        &self,
        layout: &crate::Layout,
        normalization: &Normalization,
        shown: usize,
    ) -> String {
        let mut parts = Vec::new();
        for c in self.columns.iter().take(shown) {
            let (name, unit) = layout
                .columns()
                .get(c.column)
                .map_or((format!("column {}", c.column), String::new()), |col| {
                    (format!("`{}`", col.name), col.unit.clone())
                });
            let unit = if unit.is_empty() {
                unit
            } else {
                format!(" {unit}")
            };
            let mut beyond = Vec::new();
            if c.below > 0.0 {
                beyond.push(format!(
                    "{}{unit} below its minimum {}",
                    significant(c.below),
                    significant(normalization.min()[c.column])
                ));
            }
            if c.above > 0.0 {
                beyond.push(format!(
                    "{}{unit} above its maximum {}",
                    significant(c.above),
                    significant(normalization.max()[c.column])
                ));
            }
            parts.push(format!(
                "{name} in {} rows, up to {}",
                c.rows,
                beyond.join(" and ")
            ));
        }
        let more = self.columns.len().saturating_sub(shown);
        if more > 0 {
            parts.push(format!("{more} more columns"));
        }
        format!(
            "{} of {} rows lie outside the range: {}",
            self.rows,
            self.of,
            parts.join("; ")
        )
    }
}

/// `x` to 3 significant digits, in scientific notation outside 10⁻³ ≤ |x| < 10⁴.
fn significant(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e4).contains(&a) {
        let decimals = (2 - a.log10().floor() as i32).max(0) as usize;
        format!("{x:.decimals$}")
    } else {
        format!("{x:.2e}")
    }
}
