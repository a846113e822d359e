//! Queries: full or partial vectors in physical units, matched to a node.

use crate::PlanError;
use std::path::Path;
use stragen_groups::table::MAX_LINE_BYTES;
use stragen_groups::{GroupId, Layout, Normalization};
use stragen_map::{Map, NodeId};

/// The largest query file read: a header and one row of [`MAX_LINE_BYTES`] each. A
/// trajectory file read for its first or last row ([`QueryRow`]) may hold many rows
/// and is bounded by [`MAX_TRAJECTORY_QUERY_BYTES`] instead.
pub const MAX_QUERY_BYTES: u64 = 2 * MAX_LINE_BYTES as u64 + 2;

/// The largest trajectory CSV read for its first or last row, bytes (256 MiB).
pub const MAX_TRAJECTORY_QUERY_BYTES: u64 = 256 << 20;

/// Which row of a query CSV file is the query.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub enum QueryRow {
    /// The file holds exactly one row (a second row is an error, never ignored).
    #[default]
    Only,
    /// The first row: for example the start of a trajectory written by `stragen plan`.
    First,
    /// The last row: for example the end of a trajectory written by `stragen plan`.
    Last,
}

/// The bookkeeping columns of a trajectory CSV, skipped by [`QueryRow::First`] and
/// [`QueryRow::Last`] when the layout has no column of that name.
pub const TRAJECTORY_COLUMNS: [&str; 5] = ["step", "node", "time_s", "row", "values"];

/// A start or target state: values for some columns, in physical units.
///
/// A query may give every column (a full vector), whole groups (for example only the
/// fingertip positions) or any set of columns; its best-matching node is found on the
/// columns given, and the node supplies the rest (pattern completion).
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    columns: Vec<usize>,
    values: Vec<f64>,
}

impl Query {
    /// A full vector of `layout.dim()` values.
    pub fn full(layout: &Layout, values: &[f64]) -> Result<Query, PlanError> {
        if values.len() != layout.dim() {
            return Err(PlanError::WrongWidth {
                what: "a full query".to_owned(),
                expected: layout.dim(),
                got: values.len(),
            });
        }
        Query::from_indexed(layout, (0..layout.dim()).zip(values.iter().copied()))
    }

    /// The values of one group, in the group's column order.
    pub fn group(layout: &Layout, group: &str, values: &[f64]) -> Result<Query, PlanError> {
        let id = layout
            .group_id(group)
            .ok_or_else(|| stragen_groups::UnknownGroup::new(layout, group))?;
        Query::groups(layout, &[id], values)
    }

    /// The values of several groups, concatenated in the order given.
    pub fn groups(layout: &Layout, groups: &[GroupId], values: &[f64]) -> Result<Query, PlanError> {
        let mut columns = Vec::new();
        for &g in groups {
            if layout.check_group(g).is_none() {
                return Err(stragen_groups::UnknownGroup::new(layout, g.to_string()).into());
            }
            columns.extend(layout.group(g).range());
        }
        if values.len() != columns.len() {
            let names: Vec<&str> = groups.iter().map(|&g| layout.group(g).name()).collect();
            return Err(PlanError::WrongWidth {
                what: format!("a query of group(s) {}", names.join(", ")),
                expected: columns.len(),
                got: values.len(),
            });
        }
        Query::from_indexed(layout, columns.into_iter().zip(values.iter().copied()))
    }

    /// `name = value` pairs, any subset of the columns.
    pub fn pairs<'a>(
        layout: &Layout,
        pairs: impl IntoIterator<Item = (&'a str, f64)>,
    ) -> Result<Query, PlanError> {
        let mut indexed = Vec::new();
        for (name, value) in pairs {
            let j = layout
                .column_index(name)
                .ok_or_else(|| PlanError::UnknownColumn {
                    name: name.to_owned(),
                })?;
            indexed.push((j, value));
        }
        Query::from_indexed(layout, indexed)
    }

    /// Parses `name=value,name=value,…`.
    pub fn parse_pairs(layout: &Layout, text: &str) -> Result<Query, PlanError> {
        let mut pairs = Vec::new();
        for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let (name, value) = item.split_once('=').ok_or_else(|| PlanError::NotAPair {
                item: item.chars().take(80).collect(),
            })?;
            let value: f64 = value.trim().parse().map_err(|_| PlanError::NotANumber {
                column: name.trim().to_owned(),
                value: value.trim().chars().take(40).collect(),
            })?;
            pairs.push((name.trim(), value));
        }
        Query::pairs(layout, pairs)
    }

    /// Reads a query CSV file: a header naming any subset of the layout's columns,
    /// then the row chosen by `row`. Bounded: [`MAX_QUERY_BYTES`] for
    /// [`QueryRow::Only`], [`MAX_TRAJECTORY_QUERY_BYTES`] otherwise, and no line longer
    /// than [`MAX_LINE_BYTES`].
    ///
    /// # Errors
    /// [`PlanError::QueryFile`] naming the file, the line and what is wrong, or the
    /// errors of [`Query::pairs`].
    pub fn read_csv(layout: &Layout, path: &Path, row: QueryRow) -> Result<Query, PlanError> {
        let limit = match row {
            QueryRow::Only => MAX_QUERY_BYTES,
            QueryRow::First | QueryRow::Last => MAX_TRAJECTORY_QUERY_BYTES,
        };
        let text = stragen_groups::fsio::read_to_string_bounded(path, limit)?;
        Query::from_csv(layout, &text, path, row)
    }

    /// Parses the text of a query CSV file (see [`Query::read_csv`]); `path` only
    /// names the file in errors.
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::Layout;
    /// use stragen_plan::{Query, QueryRow};
    /// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
    /// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#).unwrap();
    /// let path = std::path::Path::new("plan.csv");
    /// let trajectory = "step,node,x,y\n0,4,0.5,1\n1,7,0.25,2\n";
    /// let last = Query::from_csv(&layout, trajectory, path, QueryRow::Last).unwrap();
    /// assert_eq!(last.values(), &[0.25, 2.0]);
    /// let err = Query::from_csv(&layout, trajectory, path, QueryRow::Only).unwrap_err();
    /// assert!(err.to_string().contains("line 3"), "{err}");
    /// ```
    pub fn from_csv(
        layout: &Layout,
        text: &str,
        path: &Path,
        row: QueryRow,
    ) -> Result<Query, PlanError> {
        let fail = |line: u64, problem: String| PlanError::QueryFile {
            path: path.to_path_buf(),
            line,
            problem,
        };
        // Lines end at \n, \r\n or \r, as the CSV reader reads them.
        let mut line_no = 0u64;
        for line in text.split('\n').flat_map(|l| l.split('\r')) {
            line_no += 1;
            if line.len() > MAX_LINE_BYTES {
                return Err(fail(line_no, format!("longer than {MAX_LINE_BYTES} bytes")));
            }
        }
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(text.as_bytes());
        let mut records = reader.records();
        let line_of =
            |r: &csv::StringRecord, fallback: u64| r.position().map_or(fallback, |p| p.line());
        let header = match records.next() {
            None => return Err(fail(1, "empty: no header".to_owned())),
            Some(Err(e)) => return Err(fail(1, format!("malformed CSV: {e}"))),
            Some(Ok(h)) => h,
        };
        let names: Vec<&str> = header.iter().map(str::trim).collect();
        let skip: Vec<bool> = names
            .iter()
            .map(|n| {
                row != QueryRow::Only
                    && TRAJECTORY_COLUMNS.contains(n)
                    && layout.column_index(n).is_none()
            })
            .collect();
        let mut chosen: Option<csv::StringRecord> = None;
        let mut rows = 0u64;
        for record in records {
            let record = record.map_err(|e| {
                let line = e.position().map_or(rows + 2, |p| p.line());
                fail(line, format!("malformed CSV: {e}"))
            })?;
            rows += 1;
            let line = line_of(&record, rows + 1);
            if record.len() != names.len() {
                return Err(fail(
                    line,
                    format!("{} fields, the header has {}", record.len(), names.len()),
                ));
            }
            match row {
                QueryRow::Only if rows > 1 => {
                    return Err(fail(
                        line,
                        "a query is one row and this is another (give a row to choose \
                         the first or the last)"
                            .to_owned(),
                    ));
                }
                QueryRow::First if chosen.is_some() => {}
                _ => chosen = Some(record),
            }
        }
        let Some(record) = chosen else {
            return Err(fail(2, "no data row after the header".to_owned()));
        };
        let line = line_of(&record, 2);
        let mut pairs = Vec::with_capacity(names.len());
        for ((name, field), skipped) in names.iter().zip(record.iter()).zip(&skip) {
            if *skipped {
                continue;
            }
            let field = field.trim();
            let value: f64 = field.parse().map_err(|_| {
                fail(
                    line,
                    format!(
                        "column `{name}`: `{}` is not a number",
                        field.chars().take(40).collect::<String>()
                    ),
                )
            })?;
            pairs.push((*name, value));
        }
        Query::pairs(layout, pairs).map_err(|e| {
            // A column the layout lacks, or named twice, is the header's fault (line 1);
            // a value's, its row's.
            let at = match e {
                PlanError::UnknownColumn { .. } | PlanError::DuplicateColumn { .. } => 1,
                _ => line,
            };
            fail(at, e.to_string())
        })
    }

    pub(crate) fn from_indexed(
        layout: &Layout,
        items: impl IntoIterator<Item = (usize, f64)>,
    ) -> Result<Query, PlanError> {
        let mut items: Vec<(usize, f64)> = items.into_iter().collect();
        if items.is_empty() {
            return Err(PlanError::EmptyQuery);
        }
        items.sort_by_key(|&(j, _)| j);
        for w in items.windows(2) {
            if w[0].0 == w[1].0 {
                return Err(PlanError::DuplicateColumn {
                    name: layout.columns()[w[0].0].name.clone(),
                });
            }
        }
        for &(j, v) in &items {
            if !v.is_finite() {
                return Err(PlanError::NotFinite {
                    column: layout.columns()[j].name.clone(),
                    value: v,
                });
            }
        }
        Ok(Query {
            columns: items.iter().map(|&(j, _)| j).collect(),
            values: items.iter().map(|&(_, v)| v).collect(),
        })
    }

    /// The columns given, increasing.
    pub fn columns(&self) -> &[usize] {
        &self.columns
    }

    /// The values given (physical units), in column order.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The values normalized by `normalization`.
    pub fn normalized(&self, normalization: &Normalization) -> Vec<f64> {
        self.columns
            .iter()
            .zip(&self.values)
            .map(|(&j, &v)| normalization.normalize(j, v))
            .collect()
    }
}

/// The node a query matched and how far it is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Match {
    /// The best-matching node (ties: the lower id).
    pub node: NodeId,
    /// Euclidean distance on the query's columns, normalized units.
    pub distance: f64,
    /// The map's threshold distance on the query's columns: P·√(columns given), the
    /// training's insertion rule (spec section 3) applied to them. A query farther
    /// than this from its node [`is_far`](Match::is_far): no state the map learned
    /// is that close on those columns. (Whether the map knows the query's *state* is
    /// the training's own test, [`stragen_map::Known::check`], which plans use.)
    pub threshold: f64,
    /// How many nodes match as well as the node up to a tenth of `threshold` (their
    /// distance on the query's columns at most the best plus `threshold / 10`; the node
    /// included): more than one, and the match is a choice among equals — a query of one
    /// column of a large map can tie hundreds.
    pub ties: usize,
}

impl Match {
    /// Whether the query matched beyond the map's threshold distance.
    pub fn is_far(&self) -> bool {
        self.distance > self.threshold
    }
}

/// The best-matching node of a query, on the columns it gives.
///
/// # Complexity
/// O(N·k) for k columns given.
pub fn match_query(map: &Map, query: &Query) -> Result<Match, PlanError> {
    crate::usable(map)?;
    let target = query.normalized(map.normalization());
    // The map's one rule for "nearest": squared distance, then the lower id.
    let mut best = stragen_map::BestTwo::NONE;
    let squared: Vec<f64> = map
        .node_ids()
        .map(|n| {
            let w = map.weight(n);
            let d: f64 = query
                .columns
                .iter()
                .zip(&target)
                .map(|(&j, &t)| (w[j] - t) * (w[j] - t))
                .sum();
            best.offer(n.0, d);
            d
        })
        .collect();
    if !best.first_sq.is_finite() {
        return Err(PlanError::QueryOutOfRange);
    }
    let distance = best.first_sq.sqrt();
    let threshold = map.params().given().p * (query.columns.len() as f64).sqrt();
    let within = (distance + threshold / 10.0) * (distance + threshold / 10.0);
    Ok(Match {
        node: NodeId(best.first),
        distance,
        threshold,
        ties: squared.iter().filter(|&&d| d <= within).count(),
    })
}

/// Pattern completion: the matched node and its whole vector in physical units.
#[derive(Clone, Debug, PartialEq)]
pub struct Completion {
    /// The match.
    pub matched: Match,
    /// The node's whole vector, physical units.
    pub values: Vec<f64>,
    /// Whether the map knows the query completed by the node (its values, the node's
    /// elsewhere): training's test, as a plan's ends are tested.
    pub known: stragen_map::KnownCheck,
}

impl Completion {
    /// What a user should know, as a plan's warnings say it: a query the map does not
    /// know, a match among many.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        if !self.known.known {
            out.push(format!(
                "the query is not a state the map knows: {}",
                self.known
            ));
        }
        if self.matched.ties > crate::TIES_WORTH_A_WARNING {
            out.push(format!(
                "the query matches {} nodes about as well (within a tenth of the map's threshold {:.6} of the best): node {} was taken; give more columns to choose",
                self.matched.ties, self.matched.threshold, self.matched.node.0
            ));
        }
        out
    }
}

/// Completes a partial query with the whole vector of its best-matching node (for
/// example the angles and torques for given fingertip positions).
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train};
/// # use stragen_plan::{Query, complete};
/// # let layout = Layout::from_json(r#"{"groups": [
/// #   {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
/// #   {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "y", "unit": "m"}]}]}]}"#).unwrap();
/// let rows: Vec<f64> = (0..100).flat_map(|i| [f64::from(i), 2.0 * f64::from(i)]).collect();
/// let data = TrainingSet::new(layout.clone(), rows).unwrap();
/// let map = train(&data, &MapParams::default().with_p(0.01).check(&layout).unwrap()).unwrap();
/// let c = complete(&map, &Query::group(&layout, "p", &[40.0]).unwrap()).unwrap();
/// assert!((c.values[1] - 80.0).abs() < 3.0); // y ≈ 2·x
/// ```
pub fn complete(map: &Map, query: &Query) -> Result<Completion, PlanError> {
    let matched = match_query(map, query)?;
    let mut values = vec![0.0; map.layout().dim()];
    map.weight_physical(matched.node, &mut values);
    let mut state = values.clone();
    for (&c, &v) in query.columns.iter().zip(&query.values) {
        state[c] = v;
    }
    let known = map.known().check(&state)?;
    Ok(Completion {
        matched,
        values,
        known,
    })
}
