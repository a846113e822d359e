//! Writing a data set: a CSV with a header row and the layout JSON beside it.

use crate::{DataError, Dataset};
use std::path::Path;
pub use stragen_groups::table::{PROGRESS_EVERY, RowSource, layout_path_for};

impl Dataset {
    /// Streams the rows to `csv` (header row of column names, then one row per
    /// sample; floats printed in the shortest form that reads back exactly) and writes
    /// the layout to `layout_json`. Both are written to temporary files and renamed,
    /// so a failure leaves no partial file. `progress` gets the number of rows written
    /// about every [`PROGRESS_EVERY`] rows and at the end. Rows are formatted on all
    /// cores ([`RowSource::write_csv`], every data set's writer); the bytes do not depend on
    /// the number of threads.
    pub fn write_csv(
        &self,
        csv: &Path,
        layout_json: &Path,
        progress: impl FnMut(u64),
    ) -> Result<(), DataError> {
        Ok(RowSource::write_csv(self, csv, layout_json, progress)?)
    }
}
