//! Writing a data table: a CSV with a header row whose rows are made on demand, in
//! parallel, in bounded memory, atomically.

use crate::fsio::{WriteError, write_atomic};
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

/// Rows `start..end` as CSV lines.
fn format_rows<S>(
    dim: usize,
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
        out.serialize(&row[..]).map_err(to_io)?;
    }
    out.into_inner().map_err(|e| e.into_error())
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
    let dim = header.len();
    write_atomic(path, |w| {
        let mut head = csv::Writer::from_writer(Vec::new());
        head.write_record(header).map_err(to_io)?;
        w.write_all(&head.into_inner().map_err(|e| e.into_error())?)?;
        let batch = CHUNK_ROWS * 2 * rayon::current_num_threads() as u64;
        let mut done = 0;
        while done < rows {
            let end = (done + batch).min(rows);
            let chunks: Vec<std::io::Result<Vec<u8>>> = (done..end)
                .step_by(CHUNK_ROWS as usize)
                .collect::<Vec<_>>()
                .into_par_iter()
                .map(|start| format_rows(dim, start, (start + CHUNK_ROWS).min(end), &init, &fill))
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
    })
}

/// The layout file that goes with a data table: `samples.csv` → `samples.layout.json`.
pub fn layout_path_for(csv: &Path) -> std::path::PathBuf {
    csv.with_extension("layout.json")
}
