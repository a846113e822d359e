//! Rows of a layout as they arrive: a robot's states read from a pipe one at a time
//! (`stragen learn --stream -`), as CSV with a header row or as JSON lines.
//!
//! ```
//! use stragen_groups::{Layout, table::ExtraColumns, stream::RowStream};
//! let layout = Layout::builder()
//!     .group("angles")
//!     .subgroup("arm", ["q1", "q2"], "rad")
//!     .build()?;
//! let csv = "stamp,q2,q1\n0.0,0.2,0.1\n0.1,0.3,0.2\n";
//! let mut rows = RowStream::new(csv.as_bytes(), "-".as_ref(), &layout, ExtraColumns::Ignore)?;
//! let mut row = [0.0; 2];
//! assert!(rows.next_row(&mut row)?);
//! assert_eq!(row, [0.1, 0.2]);
//! let json = "{\"q1\": 0.5, \"q2\": -0.5}\n";
//! let mut rows = RowStream::new(json.as_bytes(), "-".as_ref(), &layout, ExtraColumns::Refuse)?;
//! assert!(rows.next_row(&mut row)? && row == [0.5, -0.5]);
//! assert!(!rows.next_row(&mut row)?);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::Layout;
use crate::table::{
    ExtraColumns, LineLimit, MAX_LINE_BYTES, TableError, header_positions, malformed, parse_record,
};
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

/// Rows of a layout read one at a time from a CSV stream (header row first, columns by
/// name, as [`crate::table::read_csv_with`] reads a file) or a JSON-lines stream (one
/// object per line, the layout's columns as keys), told apart by the first byte (`{`).
/// Every line is at most [`MAX_LINE_BYTES`]; errors name the source, the line and the
/// column, as the table reader's do. Memory is one line.
pub struct RowStream<R: BufRead> {
    source: Source<R>,
    layout: Layout,
    path: PathBuf,
    extra: ExtraColumns,
    ignored: Vec<String>,
    line: u64,
}

enum Source<R: Read> {
    Csv {
        reader: csv::Reader<LineLimit<R>>,
        position: Vec<Option<usize>>,
        record: csv::StringRecord,
    },
    Json {
        reader: R,
        buf: Vec<u8>,
    },
}

impl<R: BufRead> RowStream<R> {
    /// Reads the header (CSV) or recognises JSON lines; `path` names the source in
    /// errors (`-` for standard input). Blocks until the first bytes arrive.
    ///
    /// # Errors
    /// The header's problems ([`TableError::Header`]: missing columns, and those the
    /// layout does not name unless `extra` ignores them), a read error.
    pub fn new(
        mut reader: R,
        path: &Path,
        layout: &Layout,
        extra: ExtraColumns,
    ) -> Result<RowStream<R>, TableError> {
        let io = |source| TableError::Io {
            path: path.to_path_buf(),
            source,
        };
        let json = reader.fill_buf().map_err(io)?.first() == Some(&b'{');
        let mut ignored = Vec::new();
        let source = if json {
            Source::Json {
                reader,
                buf: Vec::new(),
            }
        } else {
            let mut csv = csv::ReaderBuilder::new()
                .has_headers(true)
                .flexible(true)
                .from_reader(LineLimit::new(reader));
            let header = csv.headers().map_err(|e| malformed(path, e, 1))?.clone();
            let (position, extras) = header_positions(&header, layout, path, extra)?;
            ignored = extras;
            Source::Csv {
                reader: csv,
                position,
                record: csv::StringRecord::new(),
            }
        };
        Ok(RowStream {
            source,
            layout: layout.clone(),
            path: path.to_path_buf(),
            extra,
            ignored,
            line: if json { 0 } else { 1 },
        })
    }

    /// The next row into `row` (the layout's order, physical units): `false` at the end
    /// of the stream. Blocks until a whole row has arrived.
    ///
    /// # Errors
    /// The first bad line's: malformed CSV or JSON, a field that is not a finite number,
    /// a missing column, a JSON key the layout does not name (unless ignored), a line
    /// too long, a read error.
    ///
    /// # Panics
    /// If `row` is not the layout's dimension long.
    pub fn next_row(&mut self, row: &mut [f64]) -> Result<bool, TableError> {
        assert_eq!(row.len(), self.layout.dim(), "a row of the layout");
        let path = &self.path;
        match &mut self.source {
            Source::Csv {
                reader,
                position,
                record,
            } => {
                match reader.read_record(record) {
                    Ok(true) => {}
                    Ok(false) => return Ok(false),
                    Err(e) => return Err(malformed(path, e, self.line + 1)),
                }
                self.line = record.position().map_or(self.line + 1, |p| p.line());
                parse_record(record, position, &self.layout, path, self.line, row)?;
                Ok(true)
            }
            Source::Json { reader, buf } => loop {
                buf.clear();
                let read = reader
                    .by_ref()
                    .take(MAX_LINE_BYTES as u64 + 1)
                    .read_until(b'\n', buf)
                    .map_err(|source| TableError::Io {
                        path: path.clone(),
                        source,
                    })?;
                if read == 0 {
                    return Ok(false);
                }
                self.line += 1;
                if buf.len() > MAX_LINE_BYTES {
                    return Err(TableError::LineTooLong {
                        path: path.clone(),
                        line: self.line,
                        limit: MAX_LINE_BYTES,
                    });
                }
                if buf.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                let malformed = |message: String| TableError::JsonLine {
                    path: path.clone(),
                    line: self.line,
                    message,
                };
                let object: serde_json::Map<String, serde_json::Value> =
                    serde_json::from_slice(buf).map_err(|e| {
                        malformed(format!("not a JSON object of the layout's columns: {e}"))
                    })?;
                let mut found = 0;
                for (key, value) in &object {
                    let Some(j) = self.layout.column_index(key) else {
                        if self.extra == ExtraColumns::Refuse {
                            return Err(malformed(format!(
                                "`{key}` is not a column of the layout (extra columns are refused)"
                            )));
                        }
                        if !self.ignored.iter().any(|k| k == key) && self.ignored.len() < 1000 {
                            self.ignored.push(key.clone());
                        }
                        continue;
                    };
                    let column = || self.layout.columns()[j].name.clone();
                    let v = value.as_f64().ok_or_else(|| TableError::NotANumber {
                        path: path.clone(),
                        line: self.line,
                        column: column(),
                        value: value.to_string().chars().take(40).collect(),
                    })?;
                    if !v.is_finite() {
                        return Err(TableError::NotFinite {
                            path: path.clone(),
                            line: self.line,
                            column: column(),
                            value: v,
                        });
                    }
                    row[j] = v;
                    found += 1;
                }
                if found != self.layout.dim() {
                    let missing: Vec<&str> = self
                        .layout
                        .columns()
                        .iter()
                        .filter(|c| !object.contains_key(&c.name))
                        .take(8)
                        .map(|c| c.name.as_str())
                        .collect();
                    return Err(malformed(format!(
                        "no value for column(s) {}",
                        missing.join(", ")
                    )));
                }
                return Ok(true);
            },
        }
    }

    /// The columns (CSV) or keys (JSON, so far; at most 1000 named) that the layout does
    /// not name and that were left out.
    pub fn ignored_columns(&self) -> &[String] {
        &self.ignored
    }

    /// The line of the last row read (1 is a CSV header).
    pub fn line(&self) -> u64 {
        self.line
    }
}
