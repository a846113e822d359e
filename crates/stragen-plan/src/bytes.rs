//! A trajectory as bytes ([`Trajectory::to_bytes`], [`Trajectory::from_bytes`]): what
//! pickling (the Python package, a cluster's workers) sends, exact and compact.
//!
//! Layout: the magic `STRJ`, a format version (u32, 2: version 1 flattened the path
//! into the fields, which made reading them back buffer every field), then the
//! trajectory's other fields, borrowed, as CBOR (u64 length first), then the rows as raw f64 (u64
//! count, u64 width, the values), then the learned rows (u64 count; each its row index,
//! its length, its values). Integers and floats are little-endian: floats are copied,
//! never formatted, so the bytes are about 8 per value and read back bit for bit.

use crate::trajectory::Trajectory;

/// The first bytes of a trajectory's bytes.
pub const TRAJECTORY_MAGIC: [u8; 4] = *b"STRJ";

/// The format version [`Trajectory::to_bytes`] writes.
const VERSION: u32 = 2;

/// Why bytes are not a trajectory ([`Trajectory::from_bytes`]).
#[derive(Debug, thiserror::Error)]
pub enum TrajectoryBytesError {
    /// Not the magic number.
    #[error("not a trajectory's bytes (wrong magic number)")]
    Magic,
    /// A format version this build does not read.
    #[error("trajectory bytes of format version {0}; this build reads version {VERSION}")]
    Version(u32),
    /// The bytes end before what their counts announce.
    #[error("trajectory bytes truncated: {what} needs {needed} bytes, {left} are left")]
    Truncated {
        /// The part being read.
        what: &'static str,
        /// Bytes it needs.
        needed: u64,
        /// Bytes left.
        left: usize,
    },
    /// The CBOR part does not decode.
    #[error("trajectory bytes: undecodable fields: {0}")]
    Fields(String),
    /// Rows of another width than the columns, learned values beyond the rows, or bytes
    /// after the end.
    #[error("trajectory bytes are inconsistent: {0}")]
    Inconsistent(String),
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: u64, what: &'static str) -> Result<&'a [u8], TrajectoryBytesError> {
        let left = self.bytes.len();
        match usize::try_from(n) {
            Ok(n) if n <= left => {
                let (head, rest) = self.bytes.split_at(n);
                self.bytes = rest;
                Ok(head)
            }
            _ => Err(TrajectoryBytesError::Truncated {
                what,
                needed: n,
                left,
            }),
        }
    }

    fn u64(&mut self, what: &'static str) -> Result<u64, TrajectoryBytesError> {
        let b = self.take(8, what)?;
        Ok(u64::from_le_bytes(b.try_into().expect("8 bytes")))
    }

    /// `count` f64 values (the count checked against the bytes left before anything
    /// is allocated).
    fn floats(&mut self, count: u64, what: &'static str) -> Result<Vec<f64>, TrajectoryBytesError> {
        let bytes = self.take(count.saturating_mul(8), what)?;
        Ok(bytes
            .chunks_exact(8)
            .map(|b| f64::from_le_bytes(b.try_into().expect("8 bytes")))
            .collect())
    }
}

fn put_floats(out: &mut Vec<u8>, values: &[f64]) {
    out.reserve(values.len() * 8);
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

impl Trajectory {
    /// The trajectory as bytes ([the format](crate::bytes)): exact, about 8 bytes a
    /// value, read back by [`Trajectory::from_bytes`].
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::Layout;
    /// # use stragen_map::{MapParams, TrainingSet, train};
    /// # use stragen_plan::{Method, Planner, Query, Trajectory};
    /// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
    /// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#)?;
    /// # let data = TrainingSet::new(layout.clone(), (0..200).map(f64::from).collect())?;
    /// # let map = train(&data, &MapParams::default().with_p(0.05).check(&layout)?)?;
    /// let planner = Planner::new(map)?;
    /// let from = Query::parse_pairs(&layout, "x=3")?;
    /// let to = Query::parse_pairs(&layout, "x=180")?;
    /// let t = planner.plan(&from, &to, &Method::default())?;
    /// let bytes = t.to_bytes();
    /// assert_eq!(Trajectory::from_bytes(&bytes)?, t);
    /// assert!(Trajectory::from_bytes(&bytes[..bytes.len() - 1]).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn to_bytes(&self) -> Vec<u8> {
        let (rows, learned) = (self.rows(), self.learned());
        let mut cbor = Vec::new();
        ciborium::into_writer(&self.fields(), &mut cbor).expect("a trajectory's fields serialize");
        let width = self.columns().len();
        let mut out =
            Vec::with_capacity(32 + cbor.len() + 8 * width * (rows.len() + learned.len()));
        out.extend_from_slice(&TRAJECTORY_MAGIC);
        out.extend_from_slice(&VERSION.to_le_bytes());
        out.extend_from_slice(&(cbor.len() as u64).to_le_bytes());
        out.extend_from_slice(&cbor);
        out.extend_from_slice(&(rows.len() as u64).to_le_bytes());
        out.extend_from_slice(&(width as u64).to_le_bytes());
        for row in rows {
            put_floats(&mut out, row);
        }
        out.extend_from_slice(&(learned.len() as u64).to_le_bytes());
        for l in learned {
            out.extend_from_slice(&(l.row as u64).to_le_bytes());
            out.extend_from_slice(&(l.values.len() as u64).to_le_bytes());
            put_floats(&mut out, &l.values);
        }
        out
    }

    /// The trajectory of [`Trajectory::to_bytes`]'s bytes. Every count is checked
    /// against the bytes left before anything is allocated, so no input makes it
    /// allocate more than a small multiple of its length.
    ///
    /// # Errors
    /// [`TrajectoryBytesError`] naming what is wrong: the magic number, the version, a
    /// truncation, undecodable fields, rows of another width than the columns, learned
    /// values beyond the rows, bytes after the end.
    pub fn from_bytes(bytes: &[u8]) -> Result<Trajectory, TrajectoryBytesError> {
        let mut r = Reader { bytes };
        if r.take(4, "the magic number").ok() != Some(&TRAJECTORY_MAGIC[..]) {
            return Err(TrajectoryBytesError::Magic);
        }
        let version = u32::from_le_bytes(r.take(4, "the version")?.try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(TrajectoryBytesError::Version(version));
        }
        let len = r.u64("the fields' length")?;
        let cbor = r.take(len, "the fields")?;
        let fields: crate::trajectory::Fields =
            ciborium::from_reader(cbor).map_err(|e| TrajectoryBytesError::Fields(e.to_string()))?;
        let mut t = Trajectory::from_fields(fields);
        let count = r.u64("the row count")?;
        let width = r.u64("the row width")?;
        if width != t.columns().len() as u64 {
            return Err(TrajectoryBytesError::Inconsistent(format!(
                "rows of {width} values for {} columns",
                t.columns().len()
            )));
        }
        let values = r.floats(count.saturating_mul(width), "the rows")?;
        let rows: Vec<Vec<f64>> = if width == 0 {
            vec![Vec::new(); usize::try_from(count).unwrap_or(0).min(bytes.len())]
        } else {
            values
                .chunks_exact(width as usize)
                .map(<[f64]>::to_vec)
                .collect()
        };
        let learned = r.u64("the learned rows' count")?;
        let n_rows = rows.len();
        // Each learned row takes at least 16 bytes: a count beyond that is a truncation.
        if learned.saturating_mul(16) > r.bytes.len() as u64 {
            return Err(TrajectoryBytesError::Truncated {
                what: "the learned rows",
                needed: learned.saturating_mul(16),
                left: r.bytes.len(),
            });
        }
        let mut learned_rows = Vec::with_capacity(learned as usize);
        for _ in 0..learned {
            let row = r.u64("a learned row's index")?;
            let n = r.u64("a learned row's length")?;
            let values = r.floats(n, "a learned row's values")?;
            if row >= n_rows as u64 {
                return Err(TrajectoryBytesError::Inconsistent(format!(
                    "learned values for row {row} of {n_rows}"
                )));
            }
            learned_rows.push(crate::trajectory::LearnedRow {
                row: row as usize,
                values,
            });
        }
        if !r.bytes.is_empty() {
            return Err(TrajectoryBytesError::Inconsistent(format!(
                "{} bytes after the end",
                r.bytes.len()
            )));
        }
        t.set_rows(rows, learned_rows);
        // The invariants a trajectory read from JSON is held to (one node entry, kind
        // and time per row, …).
        t.check().map_err(TrajectoryBytesError::Inconsistent)?;
        Ok(t)
    }
}
