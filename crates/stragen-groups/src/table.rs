//! Reading a data table (CSV with a header row) against a layout, with errors that
//! name the file, line and column.

use crate::Layout;
pub use crate::table_writer::{
    NonFiniteValue, PROGRESS_EVERY, RowSource, SourceRows, csv_header, csv_lines, layout_path_for,
    write_rows, write_rows_with,
};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Longest CSV line accepted, bytes: a longer one is refused before it is buffered.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Why a table could not be read. Every variant names the file; line numbers are
/// 1-based and count the header as line 1.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TableError {
    /// The file could not be opened or read.
    #[error("cannot read {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
    /// The file is not valid CSV (e.g. not UTF-8, an unterminated quote).
    #[error("{}, line {line}: malformed CSV: {message}", path.display())]
    Malformed {
        /// The file.
        path: PathBuf,
        /// Line of the problem.
        line: u64,
        /// What the CSV reader said.
        message: String,
    },
    /// A line of a JSON-lines stream is not an object of the layout's columns
    /// ([`crate::stream::RowStream`]).
    #[error("{}, line {line}: {message}", path.display())]
    JsonLine {
        /// The source.
        path: PathBuf,
        /// Line of the problem.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A line is longer than [`MAX_LINE_BYTES`].
    #[error("{}, line {line}: longer than {limit} bytes", path.display())]
    LineTooLong {
        /// The file.
        path: PathBuf,
        /// The line.
        line: u64,
        /// The limit.
        limit: usize,
    },
    /// The header does not have exactly the layout's columns.
    #[error("{}, line 1: the header does not match the layout: {problem}", path.display())]
    Header {
        /// The file.
        path: PathBuf,
        /// Missing, unknown or repeated column names.
        problem: String,
    },
    /// A row has the wrong number of fields.
    #[error("{}, line {line}: {got} fields, the header has {expected}", path.display())]
    FieldCount {
        /// The file.
        path: PathBuf,
        /// The line.
        line: u64,
        /// Fields expected.
        expected: usize,
        /// Fields found.
        got: usize,
    },
    /// A field is empty.
    #[error("{}, line {line}, column `{column}`: empty field", path.display())]
    EmptyField {
        /// The file.
        path: PathBuf,
        /// The line.
        line: u64,
        /// The column.
        column: String,
    },
    /// A field is not a number.
    #[error("{}, line {line}, column `{column}`: `{value}` is not a number", path.display())]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// The line.
        line: u64,
        /// The column.
        column: String,
        /// The text found (cut to 40 characters).
        value: String,
    },
    /// A field is NaN or infinite.
    #[error("{}, line {line}, column `{column}`: {value} is not finite", path.display())]
    NotFinite {
        /// The file.
        path: PathBuf,
        /// The line.
        line: u64,
        /// The column.
        column: String,
        /// The value.
        value: f64,
    },
    /// Fewer data rows than needed.
    #[error("{}: {rows} data rows, at least {min} needed", path.display())]
    TooFewRows {
        /// The file.
        path: PathBuf,
        /// Rows found.
        rows: usize,
        /// Rows needed.
        min: usize,
    },
}

/// Rows of a layout in physical units, columns in the layout's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    dim: usize,
    values: Vec<f64>,
    ignored: Vec<String>,
}

impl Table {
    /// The file's columns that the layout does not name and that were left out
    /// ([`ExtraColumns::Ignore`]), in the file's order; empty otherwise.
    pub fn ignored_columns(&self) -> &[String] {
        &self.ignored
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.values.len() / self.dim
    }

    /// `true` if there are no rows.
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.dim..(i + 1) * self.dim]
    }

    /// All values, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values, row-major, taken.
    pub fn into_values(self) -> Vec<f64> {
        self.values
    }
}

/// What a reader does with a file's columns that the layout does not name (a recording's
/// `timestamp`, `trial_id`, a text `gripper` column…).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ExtraColumns {
    /// Refuse the file, naming them ([`TableError::Header`]): the default, so a file
    /// meant for another layout is not read as this one's.
    #[default]
    Refuse,
    /// Leave them out, whatever they hold (their fields are not parsed), and list them in
    /// [`Table::ignored_columns`]. Every column the layout names must still be there and
    /// numeric.
    Ignore,
}

/// How [`read_csv_with`] reads a table.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReadOptions {
    /// The fewest data rows accepted.
    pub min_rows: usize,
    /// Columns the layout does not name.
    pub extra: ExtraColumns,
}

impl ReadOptions {
    /// At least `min_rows` rows, extra columns refused.
    pub fn new(min_rows: usize) -> ReadOptions {
        ReadOptions {
            min_rows,
            extra: ExtraColumns::Refuse,
        }
    }

    /// The same with `extra` columns handled so.
    pub fn extra(self, extra: ExtraColumns) -> ReadOptions {
        ReadOptions { extra, ..self }
    }
}

/// Reads `path` (CSV, header row of column names in any order) into the layout's
/// column order, requiring at least `min_rows` data rows; a column the layout does not
/// name is refused (see [`read_csv_with`] to leave such columns out).
pub fn read_csv(
    path: impl AsRef<Path>,
    layout: &Layout,
    min_rows: usize,
) -> Result<Table, TableError> {
    read_csv_with(path, layout, ReadOptions::new(min_rows))
}

/// [`read_csv`] with [`ReadOptions`]:
///
/// ```
/// use stragen_groups::{Layout, table::{ExtraColumns, ReadOptions, read_csv_from_with}};
/// let layout = Layout::builder()
///     .group("angles")
///     .subgroup("arm", ["q1", "q2"], "rad")
///     .build()?;
/// let log = "timestamp,q2,gripper,q1\n0.0,0.2,open,0.1\n0.1,0.3,closed,0.2\n";
/// let options = ReadOptions::new(1).extra(ExtraColumns::Ignore);
/// let table = read_csv_from_with(log.as_bytes(), "log.csv".as_ref(), &layout, options)?;
/// assert_eq!(table.row(1), [0.2, 0.3]);
/// assert_eq!(table.ignored_columns(), ["timestamp", "gripper"]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn read_csv_with(
    path: impl AsRef<Path>,
    layout: &Layout,
    options: ReadOptions,
) -> Result<Table, TableError> {
    let path = path.as_ref();
    let file = std::fs::File::open(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_csv_from_with(file, path, layout, options)
}

/// Records read and parsed one at a time on the calling thread before any other thread
/// is asked to help: a table this short is read fastest so (measured: a 10³-row,
/// 55-column file 1–2 ms slower through the batches below, which start the pool).
const FIRST_ROWS: usize = 2048;

/// [`read_csv`] from any reader; `path` names the source in errors.
///
/// The records are split by the CSV reader in order, a batch at a time, and each
/// batch's fields are parsed on every core while the next batch is read; errors are
/// those of reading line by line (the first bad line's, whatever the thread that met
/// it), and memory is the values plus two batches.
pub fn read_csv_from(
    reader: impl Read + Send,
    path: &Path,
    layout: &Layout,
    min_rows: usize,
) -> Result<Table, TableError> {
    read_csv_from_with(reader, path, layout, ReadOptions::new(min_rows))
}

/// [`read_csv_from`] with [`ReadOptions`].
pub fn read_csv_from_with(
    reader: impl Read + Send,
    path: &Path,
    layout: &Layout,
    options: ReadOptions,
) -> Result<Table, TableError> {
    let min_rows = options.min_rows;
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(LineLimit::new(reader));
    let header = csv.headers().map_err(|e| malformed(path, e, 1))?.clone();
    let (position, ignored) = header_positions(&header, layout, path, options.extra)?;
    let dim = layout.dim();
    // The first rows one at a time, here: a short table is read fastest so.
    let mut values = Vec::new();
    let mut record = csv::StringRecord::new();
    let mut row = vec![0.0; dim];
    let mut line = 1;
    let mut more = true;
    for _ in 0..FIRST_ROWS {
        match csv.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => {
                more = false;
                break;
            }
            Err(e) => return Err(malformed(path, e, line + 1)),
        }
        line = record.position().map_or(line + 1, |pos| pos.line());
        parse_record(&record, &position, layout, path, line, &mut row)?;
        values.extend_from_slice(&row);
    }
    if more {
        // The rest a batch at a time, on a pool thread from here: each batch's `join`
        // is then a cheap hand-off inside the pool, not a wake-up from outside it.
        rayon::scope(|_| -> Result<(), TableError> {
            let mut current = Batch::default();
            let mut next = Batch::default();
            current.read(&mut csv, path, line);
            loop {
                let last_line = current.lines.last().copied().unwrap_or(current.after_line);
                let more = current.error.is_none() && current.len == BATCH_ROWS;
                let start = values.len();
                values.resize(start + current.len * dim, 0.0);
                let out = &mut values[start..];
                let (parsed, ()) = rayon::join(
                    || current.parse_into(out, dim, &position, layout, path),
                    || {
                        if more {
                            next.read(&mut csv, path, last_line);
                        }
                    },
                );
                parsed?;
                if let Some(e) = current.error.take() {
                    return Err(e);
                }
                if !more {
                    return Ok(());
                }
                std::mem::swap(&mut current, &mut next);
            }
        })?;
    }
    let rows = values.len() / dim;
    if rows < min_rows {
        return Err(TableError::TooFewRows {
            path: path.to_path_buf(),
            rows,
            min: min_rows,
        });
    }
    Ok(Table {
        dim,
        values,
        ignored,
    })
}

/// Records read after the first [`FIRST_ROWS`], a batch at a time, their fields parsed
/// on every core while the next batch is read.
const BATCH_ROWS: usize = 128;

/// Records parsed by one task of a batch.
const PARSE_ROWS: usize = 64;

/// Up to [`BATCH_ROWS`] records read in order, their lines, and the reader's error that
/// ended the batch early, if any (reported after the batch's own fields, which come
/// first in the file).
#[derive(Default)]
struct Batch {
    records: Vec<csv::StringRecord>,
    lines: Vec<u64>,
    len: usize,
    /// The line before the batch's first record.
    after_line: u64,
    error: Option<TableError>,
}

impl Batch {
    fn read<R: Read>(&mut self, csv: &mut csv::Reader<R>, path: &Path, after_line: u64) {
        self.len = 0;
        self.lines.clear();
        self.after_line = after_line;
        self.error = None;
        let mut line = after_line;
        while self.len < BATCH_ROWS {
            if self.records.len() == self.len {
                self.records.push(csv::StringRecord::new());
            }
            match csv.read_record(&mut self.records[self.len]) {
                Ok(true) => {}
                Ok(false) => break,
                Err(e) => {
                    self.error = Some(malformed(path, e, line + 1));
                    break;
                }
            }
            line = self.records[self.len]
                .position()
                .map_or(line + 1, |pos| pos.line());
            self.lines.push(line);
            self.len += 1;
        }
    }

    /// Parses the batch's fields into `out` (its rows, row-major) on every core; the
    /// first bad field's error.
    fn parse_into(
        &self,
        out: &mut [f64],
        dim: usize,
        position: &[Option<usize>],
        layout: &Layout,
        path: &Path,
    ) -> Result<(), TableError> {
        use rayon::prelude::*;
        let parsed: Vec<Result<(), TableError>> = out
            .par_chunks_mut(PARSE_ROWS * dim)
            .zip(self.records[..self.len].par_chunks(PARSE_ROWS))
            .zip(self.lines.par_chunks(PARSE_ROWS))
            .map(|((out, records), lines)| {
                for ((record, &line), row) in
                    records.iter().zip(lines).zip(out.chunks_exact_mut(dim))
                {
                    parse_record(record, position, layout, path, line, row)?;
                }
                Ok(())
            })
            .collect();
        parsed.into_iter().collect()
    }
}

/// The CSV reader's error as ours, at `fallback_line` when it names none.
pub(crate) fn malformed(path: &Path, e: csv::Error, fallback_line: u64) -> TableError {
    let line = e.position().map_or(fallback_line, |pos| pos.line());
    match e.into_kind() {
        csv::ErrorKind::Io(io) if io.get_ref().is_some_and(|inner| inner.is::<LineTooLong>()) => {
            let long = io
                .get_ref()
                .and_then(|inner| inner.downcast_ref::<LineTooLong>());
            TableError::LineTooLong {
                path: path.to_path_buf(),
                line: long.map_or(line, |l| l.line),
                limit: MAX_LINE_BYTES,
            }
        }
        csv::ErrorKind::Io(source) => TableError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => TableError::Malformed {
            path: path.to_path_buf(),
            line,
            message: format!("{other:?}"),
        },
    }
}

/// The layout column of each header field (`None`: an extra column left out) and the
/// names left out, or the header's problems (missing, unknown unless `extra` ignores
/// them, repeated names). Linear in the number of columns.
pub(crate) fn header_positions(
    header: &csv::StringRecord,
    layout: &Layout,
    path: &Path,
    extra: ExtraColumns,
) -> Result<(Vec<Option<usize>>, Vec<String>), TableError> {
    let mut position = Vec::with_capacity(header.len());
    let mut ignored = Vec::new();
    let mut seen = vec![false; layout.dim()];
    let mut unknown = Vec::new();
    let mut repeated = Vec::new();
    for name in header.iter() {
        let name = name.trim();
        match layout.column_index(name) {
            Some(j) if seen[j] => repeated.push(name),
            Some(j) => {
                seen[j] = true;
                position.push(Some(j));
            }
            None if extra == ExtraColumns::Ignore => {
                position.push(None);
                ignored.push(name.to_owned());
            }
            None => unknown.push(name),
        }
    }
    let missing: Vec<&str> = layout
        .columns()
        .iter()
        .zip(&seen)
        .filter(|(_, s)| !**s)
        .map(|(c, _)| c.name.as_str())
        .collect();
    if missing.is_empty() && unknown.is_empty() && repeated.is_empty() {
        return Ok((position, ignored));
    }
    let list = |v: &[&str]| {
        v.iter()
            .take(8)
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut problems = Vec::new();
    if !missing.is_empty() {
        problems.push(format!("{} missing ({})", missing.len(), list(&missing)));
    }
    if !unknown.is_empty() {
        problems.push(format!(
            "{} not in the layout ({})",
            unknown.len(),
            list(&unknown)
        ));
    }
    if !repeated.is_empty() {
        problems.push(format!("repeated ({})", list(&repeated)));
    }
    Err(TableError::Header {
        path: path.to_path_buf(),
        problem: problems.join("; "),
    })
}

/// One data row into `row` (layout order), or the first bad field's error.
pub(crate) fn parse_record(
    record: &csv::StringRecord,
    position: &[Option<usize>],
    layout: &Layout,
    path: &Path,
    line: u64,
    row: &mut [f64],
) -> Result<(), TableError> {
    if record.len() != position.len() {
        return Err(TableError::FieldCount {
            path: path.to_path_buf(),
            line,
            expected: position.len(),
            got: record.len(),
        });
    }
    for (field, &j) in record.iter().zip(position) {
        let Some(j) = j else {
            continue;
        };
        let column = || layout.columns()[j].name.clone();
        let text = field.trim();
        if text.is_empty() {
            return Err(TableError::EmptyField {
                path: path.to_path_buf(),
                line,
                column: column(),
            });
        }
        let value: f64 = text.parse().map_err(|_| TableError::NotANumber {
            path: path.to_path_buf(),
            line,
            column: column(),
            value: text.chars().take(40).collect(),
        })?;
        if !value.is_finite() {
            return Err(TableError::NotFinite {
                path: path.to_path_buf(),
                line,
                column: column(),
                value,
            });
        }
        row[j] = value;
    }
    Ok(())
}

/// The error [`LineLimit`] fails with, recognised by type (not by its message).
#[derive(Debug, thiserror::Error)]
#[error("line {line} is longer than {MAX_LINE_BYTES} bytes")]
struct LineTooLong {
    /// 1-based.
    line: u64,
}

/// A reader that fails once a line exceeds [`MAX_LINE_BYTES`]; a line ends at `\n` or
/// `\r` (every line ending the CSV reader accepts: `\n`, `\r\n`, `\r`).
pub(crate) struct LineLimit<R> {
    inner: R,
    /// The longest line accepted, bytes ([`MAX_LINE_BYTES`]; smaller in tests).
    limit: usize,
    /// Bytes of the current line so far.
    current: usize,
    /// Lines ended so far.
    ended: u64,
    /// The last byte was `\r` (a `\n` next ends no other line).
    after_cr: bool,
}

impl<R> LineLimit<R> {
    pub(crate) fn new(inner: R) -> Self {
        LineLimit::with_limit(inner, MAX_LINE_BYTES)
    }

    fn with_limit(inner: R, limit: usize) -> Self {
        LineLimit {
            inner,
            limit,
            current: 0,
            ended: 0,
            after_cr: false,
        }
    }

    fn too_long(&self) -> std::io::Error {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            LineTooLong {
                line: self.ended + 1,
            },
        )
    }

    /// Counts `data`'s lines byte by byte (any mix of `\n`, `\r` and `\r\n`).
    fn count_bytes(&mut self, data: &[u8]) -> std::io::Result<()> {
        for &b in data {
            match b {
                b'\n' if self.after_cr => self.after_cr = false,
                b'\n' | b'\r' => {
                    self.current = 0;
                    self.ended += 1;
                    self.after_cr = b == b'\r';
                }
                _ => {
                    self.after_cr = false;
                    self.current += 1;
                    if self.current > self.limit {
                        return Err(self.too_long());
                    }
                }
            }
        }
        Ok(())
    }

    /// [`LineLimit::count_bytes`] for `data` without `\r`: from one `\n` to the next
    /// (found by `memchr`, many bytes at a time), the same counts and the same error.
    fn count_lines(&mut self, data: &[u8]) -> std::io::Result<()> {
        let mut start = 0;
        for at in memchr::memchr_iter(b'\n', data) {
            if at == 0 && self.after_cr {
                // The `\n` of a `\r\n` split between two reads.
                self.after_cr = false;
                start = 1;
                continue;
            }
            self.current += at - start;
            if self.current > self.limit {
                return Err(self.too_long());
            }
            self.current = 0;
            self.ended += 1;
            start = at + 1;
        }
        // No `\r` here: whatever the last byte was, it was not one.
        if !data.is_empty() {
            self.after_cr = false;
        }
        if start < data.len() {
            self.current += data.len() - start;
            if self.current > self.limit {
                return Err(self.too_long());
            }
        }
        Ok(())
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        let data = &buf[..n];
        if memchr::memchr(b'\r', data).is_some() {
            self.count_bytes(data)?;
        } else {
            self.count_lines(data)?;
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::{LineLimit, LineTooLong};
    use proptest::collection::vec;
    use proptest::prelude::*;

    /// Lines ended, bytes of the open line, a `\r` last — or the line an error names.
    fn count(chunks: &[Vec<u8>], limit: usize, by_memchr: bool) -> Result<(u64, usize, bool), u64> {
        let mut l = LineLimit::with_limit(std::io::empty(), limit);
        for c in chunks {
            let counted = if by_memchr && !c.contains(&b'\r') {
                l.count_lines(c)
            } else {
                l.count_bytes(c)
            };
            if let Err(e) = counted {
                let too_long = e.get_ref().and_then(|i| i.downcast_ref::<LineTooLong>());
                return Err(too_long.expect("a line too long").line);
            }
        }
        Ok((l.ended, l.current, l.after_cr))
    }

    proptest! {
        #[test]
        fn line_ends_found_by_memchr_count_as_byte_by_byte(
            chunks in vec(vec(prop_oneof![Just(b'\n'), Just(b'\r'), Just(b'a')], 0..40), 0..8),
            limit in 1usize..12,
        ) {
            prop_assert_eq!(count(&chunks, limit, true), count(&chunks, limit, false));
        }
    }
}
