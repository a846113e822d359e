//! Writing a data set: a CSV with a header row and the layout JSON beside it.

use crate::{DataError, Dataset, layout};
use std::io::Write;
use std::path::{Path, PathBuf};
use stragen_groups::fsio::write_atomic;

/// How often (in rows) the progress callback is called.
pub const PROGRESS_EVERY: u64 = 1 << 14;

/// The layout file that goes with `csv`: `samples.csv` → `samples.layout.json`.
pub fn layout_path_for(csv: &Path) -> PathBuf {
    csv.with_extension("layout.json")
}

impl Dataset {
    /// Streams the rows to `csv` (header row of column names, then one row per
    /// sample; floats printed in the shortest form that reads back exactly) and writes
    /// the layout to `layout_json`. Both are written to temporary files and renamed,
    /// so a failure leaves no partial file. `progress` gets the number of rows written
    /// every [`PROGRESS_EVERY`] rows and at the end.
    pub fn write_csv(
        &self,
        csv: &Path,
        layout_json: &Path,
        mut progress: impl FnMut(u64),
    ) -> Result<(), DataError> {
        write_atomic(csv, |w| {
            let mut out = csv::WriterBuilder::new().from_writer(w);
            let to_io = |e: csv::Error| std::io::Error::other(e);
            out.write_record(layout::column_names()).map_err(to_io)?;
            let mut rows = self.rows();
            let mut row = [0.0; layout::DIM];
            let mut done = 0;
            while rows.next_into(&mut row) {
                out.serialize(&row[..]).map_err(to_io)?;
                done += 1;
                if done % PROGRESS_EVERY == 0 {
                    progress(done);
                }
            }
            out.flush()?;
            progress(done);
            Ok(())
        })?;
        let json = layout::layout().to_json();
        write_atomic(layout_json, |w| w.write_all(json.as_bytes()))?;
        Ok(())
    }
}
