//! Writing a data set: a CSV with a header row and the layout JSON beside it.

use crate::{DataError, Dataset, layout};
use rayon::prelude::*;
use std::io::Write;
use std::path::{Path, PathBuf};
use stragen_groups::fsio::write_atomic;

/// How often (in rows) the progress callback is called.
pub const PROGRESS_EVERY: u64 = 1 << 14;

/// The layout file that goes with `csv`: `samples.csv` → `samples.layout.json`.
pub fn layout_path_for(csv: &Path) -> PathBuf {
    csv.with_extension("layout.json")
}

/// Rows formatted by one task.
const CHUNK_ROWS: u64 = 4096;

fn to_io(e: csv::Error) -> std::io::Error {
    std::io::Error::other(e)
}

impl Dataset {
    /// Rows `start..end` as CSV lines.
    fn format_rows(&self, start: u64, end: u64) -> std::io::Result<Vec<u8>> {
        let mut out = csv::Writer::from_writer(Vec::with_capacity(((end - start) * 1100) as usize));
        let mut row = [0.0; layout::DIM];
        for i in start..end {
            self.row_into(i, &mut row);
            out.serialize(&row[..]).map_err(to_io)?;
        }
        out.into_inner().map_err(|e| e.into_error())
    }

    /// Streams the rows to `csv` (header row of column names, then one row per
    /// sample; floats printed in the shortest form that reads back exactly) and writes
    /// the layout to `layout_json`. Both are written to temporary files and renamed,
    /// so a failure leaves no partial file. `progress` gets the number of rows written
    /// about every [`PROGRESS_EVERY`] rows and at the end. Rows are formatted on all
    /// cores (rayon); the bytes do not depend on the number of threads.
    pub fn write_csv(
        &self,
        csv: &Path,
        layout_json: &Path,
        mut progress: impl FnMut(u64),
    ) -> Result<(), DataError> {
        write_atomic(csv, |w| {
            let mut header = csv::Writer::from_writer(Vec::new());
            header.write_record(layout::column_names()).map_err(to_io)?;
            w.write_all(&header.into_inner().map_err(|e| e.into_error())?)?;
            // Rows are formatted in parallel, a batch of chunks at a time, and written in
            // order: memory stays at one batch whatever the number of rows.
            let batch = CHUNK_ROWS * 2 * rayon::current_num_threads() as u64;
            let mut done = 0;
            while done < self.len() {
                let end = (done + batch).min(self.len());
                let chunks: Vec<std::io::Result<Vec<u8>>> = (done..end)
                    .step_by(CHUNK_ROWS as usize)
                    .collect::<Vec<_>>()
                    .into_par_iter()
                    .map(|start| self.format_rows(start, (start + CHUNK_ROWS).min(end)))
                    .collect();
                for chunk in chunks {
                    w.write_all(&chunk?)?;
                }
                let before = done;
                done = end;
                if done / PROGRESS_EVERY != before / PROGRESS_EVERY || done == self.len() {
                    progress(done);
                }
            }
            Ok(())
        })?;
        let json = layout::layout().to_json();
        write_atomic(layout_json, |w| w.write_all(json.as_bytes()))?;
        Ok(())
    }
}
