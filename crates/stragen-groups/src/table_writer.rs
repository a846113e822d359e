//! Writing a data table: a CSV with a header row whose rows are made on demand, in
//! parallel, in bounded memory, atomically.

use crate::Layout;
use crate::fsio::{Outputs, WriteError, write_atomic};
use rayon::prelude::*;
use std::io::Write;
use std::path::Path;

/// How often (in rows) [`write_rows`] calls its progress callback.
pub const PROGRESS_EVERY: u64 = 1 << 14;

/// Rows formatted by one task.
const CHUNK_ROWS: u64 = 4096;

fn to_io(e: csv::Error) -> std::io::Error {
    std::io::Error::other(e)
}

/// A row made for a data table holds a value that is not a finite number: the table is
/// not written (no reader of data tables would take it).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "row {row} (0-based), column {}: {value} is not a finite number (a data table holds finite numbers only)",
    name.as_ref().map_or_else(|| column.to_string(), |n| format!("`{n}`"))
)]
pub struct NonFiniteValue {
    /// The row, 0-based.
    pub row: u64,
    /// The column, 0-based.
    pub column: usize,
    /// The column's name, where known.
    pub name: Option<String>,
    /// The value.
    pub value: f64,
}

/// Rows `start..end` as CSV lines (`names`, when given, name a non-finite value's
/// column).
fn format_rows<S>(
    dim: usize,
    names: Option<&[String]>,
    start: u64,
    end: u64,
    init: &(impl Fn() -> S + Sync),
    fill: &(impl Fn(&mut S, u64, &mut [f64]) + Sync),
) -> std::io::Result<Vec<u8>> {
    let mut out = csv::Writer::from_writer(Vec::with_capacity(((end - start) as usize) * dim * 20));
    let mut row = vec![0.0; dim];
    let mut state = init();
    for i in start..end {
        fill(&mut state, i, &mut row);
        if let Some(column) = row.iter().position(|v| !v.is_finite()) {
            return Err(std::io::Error::other(NonFiniteValue {
                row: i,
                column,
                name: names.and_then(|n| n.get(column)).cloned(),
                value: row[column],
            }));
        }
        out.serialize(&row[..]).map_err(to_io)?;
    }
    out.into_inner().map_err(|e| e.into_error())
}

/// The CSV header line of `names`, exactly as [`write_rows`] writes it.
pub fn csv_header(names: &[String]) -> Vec<u8> {
    let mut head = csv::Writer::from_writer(Vec::new());
    head.write_record(names)
        .expect("writing to memory does not fail");
    head.into_inner().expect("writing to memory does not fail")
}

/// Row-major `values` of `dim` columns as CSV lines, byte for byte as [`write_rows`]
/// writes the same rows: a file cut into parts (say, rows made on several machines) is
/// the concatenation of [`csv_header`] and each part's lines, in order.
///
/// # Errors
/// [`NonFiniteValue`] for the first value that is not a finite number.
///
/// # Panics
/// If `dim` is 0 or does not divide `values.len()`.
///
/// # Example
/// ```
/// use stragen_groups::table::{csv_header, csv_lines};
/// let mut file = csv_header(&["a".to_string(), "b".to_string()]);
/// file.extend(csv_lines(&[0.5, 1e-7], 2)?);
/// file.extend(csv_lines(&[2.0, -3.25], 2)?);
/// assert_eq!(String::from_utf8(file).unwrap(), "a,b\n0.5,1e-7\n2.0,-3.25\n");
/// assert!(csv_lines(&[1.0, f64::NAN], 2).is_err());
/// # Ok::<(), stragen_groups::table::NonFiniteValue>(())
/// ```
pub fn csv_lines(values: &[f64], dim: usize) -> Result<Vec<u8>, NonFiniteValue> {
    assert!(
        dim > 0 && values.len().is_multiple_of(dim),
        "{} values are not rows of {dim}",
        values.len()
    );
    let rows = (values.len() / dim) as u64;
    format_rows(dim, None, 0, rows, &|| (), &|(), i, row: &mut [f64]| {
        let at = i as usize * dim;
        row.copy_from_slice(&values[at..at + dim]);
    })
    .map_err(|e| {
        e.into_inner()
            .and_then(|e| e.downcast::<NonFiniteValue>().ok())
            .map(|e| *e)
            .expect("writing to memory fails only on a non-finite value")
    })
}

/// Writes `path`: the `header` row, then `rows` rows of `header.len()` values, row `i`
/// filled by `fill(i, row)`. Floats are printed in the shortest form that reads back
/// exactly.
///
/// Rows are made on every core (rayon), a batch of chunks at a time, and written in
/// order: memory stays at one batch whatever the number of rows, and the bytes do not
/// depend on the number of threads as long as `fill` is a pure function of `i`. The
/// file is written through [`write_atomic`], so a failure leaves the old file (or
/// none). `progress` gets the number of rows written about every [`PROGRESS_EVERY`]
/// rows and at the end.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("squares.csv");
/// let header = ["i".to_string(), "i2".to_string()];
/// stragen_groups::table::write_rows(&path, &header, 3, |i, row| {
///     row[0] = i as f64;
///     row[1] = (i * i) as f64;
/// }, |_| {}).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "i,i2\n0.0,0.0\n1.0,1.0\n2.0,4.0\n");
/// ```
pub fn write_rows(
    path: &Path,
    header: &[String],
    rows: u64,
    fill: impl Fn(u64, &mut [f64]) + Sync,
    progress: impl FnMut(u64),
) -> Result<(), WriteError> {
    write_rows_with(
        path,
        header,
        rows,
        || (),
        |_, i, row| fill(i, row),
        progress,
    )
}

/// [`write_rows`] with a workspace: each task makes one `S` by `init()` and passes it
/// to `fill(&mut state, i, row)` for each of its rows (say, a robot model's buffers),
/// so that filling a row need not allocate.
pub fn write_rows_with<S>(
    path: &Path,
    header: &[String],
    rows: u64,
    init: impl Fn() -> S + Sync,
    fill: impl Fn(&mut S, u64, &mut [f64]) + Sync,
    mut progress: impl FnMut(u64),
) -> Result<(), WriteError> {
    write_atomic(path, |w| {
        write_rows_into(w, header, rows, &init, &fill, &mut progress)
    })
}

/// The lines [`write_rows_with`] writes, into any writer.
fn write_rows_into<S>(
    w: &mut impl Write,
    header: &[String],
    rows: u64,
    init: &(impl Fn() -> S + Sync),
    fill: &(impl Fn(&mut S, u64, &mut [f64]) + Sync),
    progress: &mut impl FnMut(u64),
) -> std::io::Result<()> {
    let dim = header.len();
    w.write_all(&csv_header(header))?;
    let batch = CHUNK_ROWS * 2 * rayon::current_num_threads() as u64;
    let mut done = 0;
    while done < rows {
        let end = (done + batch).min(rows);
        let chunks: Vec<std::io::Result<Vec<u8>>> = (done..end)
            .step_by(CHUNK_ROWS as usize)
            .collect::<Vec<_>>()
            .into_par_iter()
            .map(|start| {
                format_rows(
                    dim,
                    Some(header),
                    start,
                    (start + CHUNK_ROWS).min(end),
                    init,
                    fill,
                )
            })
            .collect();
        for chunk in chunks {
            w.write_all(&chunk?)?;
        }
        let before = done;
        done = end;
        if done / PROGRESS_EVERY != before / PROGRESS_EVERY || done == rows {
            progress(done);
        }
    }
    Ok(())
}

/// The layout file that goes with a data table: `samples.csv` → `samples.layout.json`.
pub fn layout_path_for(csv: &Path) -> std::path::PathBuf {
    csv.with_extension("layout.json")
}

/// A data set whose rows are made on demand: its layout, its number of rows, and row `i`
/// written into a buffer, a pure function of `i` (so rows can be made on every core, in
/// any order, and the same row comes out each time). Both generators (the Kanguera
/// hand's `kanguera_data::Dataset`, any URDF's `urdf_data::Dataset`) are row sources;
/// [`RowSource::write_csv`] is their one writer and [`RowSource::rows`] their one
/// iterator.
///
/// # Example
/// ```
/// use stragen_groups::Layout;
/// use stragen_groups::table::RowSource;
/// struct Line(Layout);
/// impl RowSource for Line {
///     type Workspace = ();
///     fn layout(&self) -> &Layout { &self.0 }
///     fn len(&self) -> u64 { 3 }
///     fn workspace(&self) {}
///     fn row_into(&self, _: &mut (), i: u64, out: &mut [f64]) { out[0] = i as f64 / 2.0; }
/// }
/// let line = Line(Layout::builder().group("p").subgroup("a", ["x"], "m").build()?);
/// assert_eq!(line.rows().collect::<Vec<_>>(), [vec![0.0], vec![0.5], vec![1.0]]);
/// assert_eq!(line.values(), [0.0, 0.5, 1.0]);
/// let dir = tempfile::tempdir()?;
/// let (csv, json) = (dir.path().join("d.csv"), dir.path().join("d.layout.json"));
/// line.write_csv(&csv, &json, |_| {})?;
/// assert_eq!(std::fs::read_to_string(&csv)?, "x\n0.0\n0.5\n1.0\n");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub trait RowSource: Sync {
    /// Buffers one row needs (a robot model's, say); `()` when none.
    type Workspace: Send;

    /// The rows' layout (D columns).
    fn layout(&self) -> &Layout;

    /// The number of rows.
    fn len(&self) -> u64;

    /// Whether there is no row.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A workspace for [`RowSource::row_into`].
    fn workspace(&self) -> Self::Workspace;

    /// Writes row `i` (< [`RowSource::len`]) into `out` (D values).
    fn row_into(&self, ws: &mut Self::Workspace, i: u64, out: &mut [f64]);

    /// Every row, in order, each a new vector (for small sets; large ones go to
    /// [`RowSource::write_csv`]).
    fn rows(&self) -> SourceRows<'_, Self>
    where
        Self: Sized,
    {
        SourceRows {
            source: self,
            ws: self.workspace(),
            next: 0,
        }
    }

    /// Every row, in order, row-major in one buffer of len × D values: what a
    /// `TrainingSet` or a numpy array takes, made with one workspace and no allocation
    /// per row.
    fn values(&self) -> Vec<f64>
    where
        Self: Sized,
    {
        let d = self.layout().dim();
        let rows = usize::try_from(self.len()).expect("a data set held in memory");
        let mut out = vec![0.0; rows * d];
        let mut ws = self.workspace();
        for (i, row) in out.chunks_exact_mut(d).enumerate() {
            self.row_into(&mut ws, i as u64, row);
        }
        out
    }

    /// Streams the rows to `csv` (a header of column names, then one line per row;
    /// floats in the shortest form that reads back exactly) on every core in bounded
    /// memory ([`write_rows_with`]), and writes the layout to `layout_json`; both
    /// atomically. `progress` gets the rows written about every [`PROGRESS_EVERY`] rows
    /// and at the end. The bytes do not depend on the number of threads.
    ///
    /// # Errors
    /// [`WriteError`] for either file (a failure leaves both files as they were).
    fn write_csv(
        &self,
        csv: &Path,
        layout_json: &Path,
        progress: impl FnMut(u64),
    ) -> Result<(), WriteError>
    where
        Self: Sized,
    {
        let header: Vec<String> = self
            .layout()
            .columns()
            .iter()
            .map(|c| c.name.clone())
            .collect();
        // Both files or neither: the CSV is renamed into place only once the layout is
        // written too.
        let mut outputs = Outputs::new();
        let mut progress = progress;
        outputs.write(csv, |w| {
            write_rows_into(
                w,
                &header,
                self.len(),
                &|| self.workspace(),
                &|ws: &mut Self::Workspace, i, row: &mut [f64]| self.row_into(ws, i, row),
                &mut progress,
            )
        })?;
        let json = self.layout().to_json();
        outputs.write(layout_json, |w| w.write_all(json.as_bytes()))?;
        outputs.commit()
    }
}

/// The rows of a [`RowSource`], in order ([`RowSource::rows`]).
pub struct SourceRows<'s, S: RowSource> {
    source: &'s S,
    ws: S::Workspace,
    next: u64,
}

impl<S: RowSource> Iterator for SourceRows<'_, S> {
    type Item = Vec<f64>;

    fn next(&mut self) -> Option<Vec<f64>> {
        if self.next >= self.source.len() {
            return None;
        }
        let mut row = vec![0.0; self.source.layout().dim()];
        self.source.row_into(&mut self.ws, self.next, &mut row);
        self.next += 1;
        Some(row)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = usize::try_from(self.source.len() - self.next).unwrap_or(usize::MAX);
        (left, Some(left))
    }
}

impl<S: RowSource> ExactSizeIterator for SourceRows<'_, S> {}
