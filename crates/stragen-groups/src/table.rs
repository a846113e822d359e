//! Reading a data table (CSV with a header row) against a layout, with errors that
//! name the file, line and column.

use crate::Layout;
pub use crate::table_writer::{
    PROGRESS_EVERY, RowSource, SourceRows, csv_header, csv_lines, layout_path_for, write_rows,
    write_rows_with,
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
}

impl Table {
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

/// Reads `path` (CSV, header row of column names in any order) into the layout's
/// column order, requiring at least `min_rows` data rows.
pub fn read_csv(
    path: impl AsRef<Path>,
    layout: &Layout,
    min_rows: usize,
) -> Result<Table, TableError> {
    let path = path.as_ref();
    let file = std::fs::File::open(path).map_err(|source| TableError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    read_csv_from(file, path, layout, min_rows)
}

/// [`read_csv`] from any reader; `path` names the source in errors.
pub fn read_csv_from(
    reader: impl Read,
    path: &Path,
    layout: &Layout,
    min_rows: usize,
) -> Result<Table, TableError> {
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(LineLimit::new(reader));
    let header = csv.headers().map_err(|e| malformed(path, e, 1))?.clone();
    let position = header_positions(&header, layout, path)?;
    let dim = layout.dim();
    let mut values = Vec::new();
    let mut record = csv::StringRecord::new();
    let mut row = vec![0.0; dim];
    let mut line = 1;
    loop {
        match csv.read_record(&mut record) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => return Err(malformed(path, e, line + 1)),
        }
        line = record.position().map_or(line + 1, |pos| pos.line());
        parse_record(&record, &position, layout, path, line, &mut row)?;
        values.extend_from_slice(&row);
    }
    let rows = values.len() / dim;
    if rows < min_rows {
        return Err(TableError::TooFewRows {
            path: path.to_path_buf(),
            rows,
            min: min_rows,
        });
    }
    Ok(Table { dim, values })
}

/// The CSV reader's error as ours, at `fallback_line` when it names none.
fn malformed(path: &Path, e: csv::Error, fallback_line: u64) -> TableError {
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

/// The layout column of each header field, or the header's problems (missing,
/// unknown, repeated names). Linear in the number of columns.
fn header_positions(
    header: &csv::StringRecord,
    layout: &Layout,
    path: &Path,
) -> Result<Vec<usize>, TableError> {
    let mut position = Vec::with_capacity(header.len());
    let mut seen = vec![false; layout.dim()];
    let mut unknown = Vec::new();
    let mut repeated = Vec::new();
    for name in header.iter() {
        let name = name.trim();
        match layout.column_index(name) {
            Some(j) if seen[j] => repeated.push(name),
            Some(j) => {
                seen[j] = true;
                position.push(j);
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
        return Ok(position);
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
fn parse_record(
    record: &csv::StringRecord,
    position: &[usize],
    layout: &Layout,
    path: &Path,
    line: u64,
    row: &mut [f64],
) -> Result<(), TableError> {
    if record.len() != row.len() {
        return Err(TableError::FieldCount {
            path: path.to_path_buf(),
            line,
            expected: row.len(),
            got: record.len(),
        });
    }
    for (field, &j) in record.iter().zip(position) {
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
struct LineLimit<R> {
    inner: R,
    /// Bytes of the current line so far.
    current: usize,
    /// Lines ended so far.
    ended: u64,
    /// The last byte was `\r` (a `\n` next ends no other line).
    after_cr: bool,
}

impl<R> LineLimit<R> {
    fn new(inner: R) -> Self {
        LineLimit {
            inner,
            current: 0,
            ended: 0,
            after_cr: false,
        }
    }
}

impl<R: Read> Read for LineLimit<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        for &b in &buf[..n] {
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
                    if self.current > MAX_LINE_BYTES {
                        return Err(std::io::Error::new(
                            std::io::ErrorKind::InvalidData,
                            LineTooLong {
                                line: self.ended + 1,
                            },
                        ));
                    }
                }
            }
        }
        Ok(n)
    }
}
