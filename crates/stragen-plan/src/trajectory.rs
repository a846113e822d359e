//! Trajectories: node chains as rows in physical units, with costs and times.

use crate::{JointLimit, Path, PlanError, Timing, time_parameterize};
use serde::{Deserialize, Serialize};
use std::io::Write;

use stragen_groups::GroupId;
use stragen_groups::fsio::write_atomic;
use stragen_map::{Known, Map, NodeId};

/// A trajectory's profile under joint limits: which columns, their limits, the timing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ColumnTiming {
    /// The timed columns (the joints), by name.
    pub columns: Vec<String>,
    /// Their limits.
    pub limits: Vec<JointLimit>,
    /// The profile.
    #[serde(flatten)]
    pub timing: Timing,
}

/// Largest trajectory JSON [`Trajectory::read_json`] reads, bytes (256 MiB, about 13
/// million numbers).
pub const MAX_TRAJECTORY_JSON_BYTES: u64 = 256 << 20;

/// The columns a trajectory CSV has before the layout's: `step`, `node`, and `time_s`
/// when it is timed ([`Trajectory::write_csv`]; [`crate::TRAJECTORY_COLUMNS`] lists all
/// three for the query reader).
pub fn trajectory_csv_prefix(timed: bool) -> &'static [&'static str] {
    if timed {
        &crate::TRAJECTORY_COLUMNS
    } else {
        &crate::TRAJECTORY_COLUMNS[..2]
    }
}

/// A planned trajectory: a [`Path`] with its rows in physical units.
///
/// Its parts stay consistent: one node entry and one time (when timed) per row, every row
/// as wide as the columns; the timing profile, when there is one, gives the row times.
/// It is made by a [`Planner`](crate::Planner), read back from its JSON
/// ([`Trajectory::read_json`]), and timed by [`Trajectory::time_by_max_speed`] or
/// [`Trajectory::time_by_limits`] (or given times, [`Trajectory::set_times`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Trajectory {
    /// The path (planner, nodes, hops, costs, details); flattened into the JSON.
    #[serde(flatten)]
    path: Path,
    columns: Vec<String>,
    units: Vec<String>,
    rows: Vec<Vec<f64>>,
    row_nodes: Vec<Option<NodeId>>,
    pub(crate) start_distance: f64,
    pub(crate) target_distance: f64,
    times: Option<Vec<f64>>,
    timing: Option<ColumnTiming>,
    pub(crate) warnings: Vec<String>,
}

impl Trajectory {
    /// The rows of `path` on `map`.
    pub fn new(map: &Map, path: Path) -> Trajectory {
        let layout = map.layout();
        let node_row = |n: NodeId| {
            let mut row = vec![0.0; layout.dim()];
            map.weight_physical(n, &mut row);
            row
        };
        let mut rows = Vec::with_capacity(path.nodes.len());
        let mut row_nodes = Vec::with_capacity(path.nodes.len());
        let known = path.straight.contains(&true).then(|| map.known());
        let mut sample = vec![0.0; layout.dim()];
        for (h, &n) in path.nodes.iter().enumerate() {
            rows.push(node_row(n));
            row_nodes.push(Some(n));
            let (Some(known), Some(&next), Some(true)) =
                (&known, path.nodes.get(h + 1), path.straight.get(h).copied())
            else {
                continue;
            };
            let (a, b) = (map.weight(n), map.weight(next));
            let steps = known.steps(a, b);
            for i in 1..steps {
                Known::sample_into(a, b, i, steps, &mut sample);
                let mut row = vec![0.0; layout.dim()];
                map.normalization().denormalize_row(&sample, &mut row);
                rows.push(row);
                row_nodes.push(None);
            }
        }
        Trajectory {
            path,
            columns: layout.columns().iter().map(|c| c.name.clone()).collect(),
            units: layout.columns().iter().map(|c| c.unit.clone()).collect(),
            rows,
            row_nodes,
            start_distance: 0.0,
            target_distance: 0.0,
            times: None,
            timing: None,
            warnings: Vec::new(),
        }
    }

    /// The path (planner, nodes, hops, costs, details).
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Column names.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Column units.
    pub fn units(&self) -> &[String] {
        &self.units
    }

    /// The rows, physical units: one per node, and on a straight hop
    /// ([`Path::straight`]) its sample points between the nodes, at most half the map's
    /// smallest threshold distance apart on ζ.
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// The node of each row; `None` for a segment's sample point.
    pub fn row_nodes(&self) -> &[Option<NodeId>] {
        &self.row_nodes
    }

    /// Distance of the start query to its node, normalized units, on its columns.
    pub fn start_distance(&self) -> f64 {
        self.start_distance
    }

    /// Distance of the target query to its node.
    pub fn target_distance(&self) -> f64 {
        self.target_distance
    }

    /// Time of each row (s), once timed.
    pub fn times(&self) -> Option<&[f64]> {
        self.times.as_deref()
    }

    /// The velocity- and acceleration-limited profile, after
    /// [`Trajectory::time_by_limits`].
    pub fn timing(&self) -> Option<&ColumnTiming> {
        self.timing.as_ref()
    }

    /// What a user should know about the plan: a query that matched far from every
    /// node (see [`Match::is_far`](crate::Match::is_far)), map edges a roadmap plan took.
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Gives the rows times computed elsewhere (a profile on other joints than the
    /// trajectory's columns, say): one per row, finite, non-decreasing. The profile on
    /// the trajectory's own columns ([`Trajectory::timing`]) is cleared.
    ///
    /// # Errors
    /// [`PlanError::WrongWidth`] for another count than the rows',
    /// [`PlanError::InvalidTimes`] for a time that is not finite or goes back.
    pub fn set_times(&mut self, times: Vec<f64>) -> Result<(), PlanError> {
        check_times(&times, self.rows.len())?;
        self.times = Some(times);
        self.timing = None;
        Ok(())
    }

    /// Reads a trajectory that [`Trajectory::write_json`] (or `stragen plan --json`)
    /// wrote, at most [`MAX_TRAJECTORY_JSON_BYTES`]: parsed straight into the typed
    /// trajectory (no intermediate document), then checked for consistency.
    ///
    /// # Errors
    /// [`PlanError::Read`] for an unreadable or over-long file,
    /// [`PlanError::TrajectoryFile`] naming the file, the line and the field.
    pub fn read_json(path: impl AsRef<std::path::Path>) -> Result<Trajectory, PlanError> {
        let path = path.as_ref();
        let text = stragen_groups::fsio::read_to_string_bounded(path, MAX_TRAJECTORY_JSON_BYTES)?;
        Trajectory::from_json(&text, path)
    }

    /// [`Trajectory::read_json`] of a text; `path` names it in errors.
    pub fn from_json(text: &str, path: &std::path::Path) -> Result<Trajectory, PlanError> {
        let bad = |line: u64, problem: String| PlanError::TrajectoryFile {
            path: path.to_path_buf(),
            line,
            problem,
        };
        let mut reader = serde_json::Deserializer::from_str(text);
        let t: Trajectory = serde_path_to_error::deserialize(&mut reader).map_err(|e| {
            let field = e.path().to_string();
            let inner = e.into_inner();
            let (line, column) = (inner.line() as u64, inner.column());
            let message = strip_position(&inner.to_string());
            let at = if field == "." || field.is_empty() {
                String::new()
            } else {
                format!("field `{field}`: ")
            };
            bad(line, format!("{at}{message} (column {column})"))
        })?;
        t.check().map_err(|problem| bad(0, problem))?;
        Ok(t)
    }

    /// Whether the parts agree (see the type's documentation): the problem if not.
    fn check(&self) -> Result<(), String> {
        let d = self.columns.len();
        if self.units.len() != d {
            return Err(format!(
                "field `units`: {} units for {d} columns",
                self.units.len()
            ));
        }
        if let Some((r, row)) = self.rows.iter().enumerate().find(|(_, r)| r.len() != d) {
            return Err(format!(
                "field `rows[{r}]`: {} values for the {d} columns",
                row.len()
            ));
        }
        if self.row_nodes.len() != self.rows.len() {
            return Err(format!(
                "field `row_nodes`: {} entries for {} rows",
                self.row_nodes.len(),
                self.rows.len()
            ));
        }
        if self.path.nodes.is_empty() || self.path.hops + 1 != self.path.nodes.len() {
            return Err(format!(
                "fields `nodes`, `hops`: {} nodes for {} hops",
                self.path.nodes.len(),
                self.path.hops
            ));
        }
        if let Some(times) = &self.times {
            check_times(times, self.rows.len()).map_err(|e| format!("field `times`: {e}"))?;
        }
        if let Some(timing) = &self.timing
            && self.times.as_deref() != Some(&timing.timing.row_times[..])
        {
            return Err("field `row_times`: not the trajectory's `times`".into());
        }
        Ok(())
    }

    /// The cost under the group called `name`, normalized units.
    pub fn cost(&self, name: &str) -> Option<f64> {
        self.path.cost(name)
    }

    /// Gives each row a time: each step lasts as long as the fastest-moving column of
    /// `group` needs at `max_speed` (units of the group per second), so no column of
    /// the group exceeds it.
    pub fn time_by_max_speed(
        &mut self,
        map: &Map,
        group: GroupId,
        max_speed: f64,
    ) -> Result<(), PlanError> {
        if !(max_speed.is_finite() && max_speed > 0.0) {
            return Err(PlanError::InvalidSpeed(max_speed));
        }
        if map.layout().check_group(group).is_none() {
            return Err(stragen_groups::UnknownGroup::new(map.layout(), group.to_string()).into());
        }
        let r = map.layout().group(group).range();
        let mut t = 0.0;
        let mut times = vec![0.0];
        for w in self.rows.windows(2) {
            let step = w[0][r.clone()]
                .iter()
                .zip(&w[1][r.clone()])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0_f64, f64::max);
            t += step / max_speed;
            times.push(t);
        }
        self.times = Some(times);
        self.timing = None;
        Ok(())
    }

    /// Times the trajectory under per-column velocity and acceleration limits
    /// ([`time_parameterize`] on the columns `columns`, following the rows exactly,
    /// resting at every corner): sets [`Trajectory::times`] and [`Trajectory::timing`].
    ///
    /// # Errors
    /// [`PlanError::ColumnIndex`] for a column index beyond the rows,
    /// [`PlanError::WrongWidth`] if `limits` is not one per column.
    pub fn time_by_limits(
        &mut self,
        columns: &[usize],
        limits: &[JointLimit],
    ) -> Result<&ColumnTiming, PlanError> {
        if let Some(&c) = columns.iter().find(|&&c| c >= self.columns.len()) {
            return Err(PlanError::ColumnIndex {
                index: c,
                columns: self.columns.len(),
            });
        }
        if limits.len() != columns.len() {
            return Err(PlanError::WrongWidth {
                what: "the joint limits".into(),
                expected: columns.len(),
                got: limits.len(),
            });
        }
        let rows: Vec<Vec<f64>> = self
            .rows
            .iter()
            .map(|row| columns.iter().map(|&c| row[c]).collect())
            .collect();
        let timing = time_parameterize(&rows, limits)?;
        self.times = Some(timing.row_times.clone());
        Ok(self.timing.insert(ColumnTiming {
            columns: columns.iter().map(|&c| self.columns[c].clone()).collect(),
            limits: limits.to_vec(),
            timing,
        }))
    }

    /// Writes the rows as CSV: `step,node[,time_s],<columns>` (`node` empty for a
    /// segment's sample point).
    pub fn write_csv(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlanError> {
        let path = path.as_ref();
        write_atomic(path, |w| {
            let mut out = csv::Writer::from_writer(w);
            let io = std::io::Error::other;
            let mut header: Vec<String> = trajectory_csv_prefix(self.times.is_some())
                .iter()
                .map(|&c| c.to_owned())
                .collect();
            header.extend(self.columns.iter().cloned());
            out.write_record(&header).map_err(io)?;
            for (k, (node, row)) in self.row_nodes.iter().zip(&self.rows).enumerate() {
                let node = node.map_or(String::new(), |n| n.0.to_string());
                let mut record = vec![k.to_string(), node];
                if let Some(times) = &self.times {
                    record.push(times[k].to_string());
                }
                record.extend(row.iter().map(|v| v.to_string()));
                out.write_record(&record).map_err(io)?;
            }
            out.flush()
        })?;
        Ok(())
    }

    /// Writes the trajectory as JSON (every field).
    pub fn write_json(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlanError> {
        let path = path.as_ref();
        let text = serde_json::to_string_pretty(self).expect("a trajectory serializes");
        write_atomic(path, |w| w.write_all(text.as_bytes()))?;
        Ok(())
    }
}

/// One time per row, finite and non-decreasing.
fn check_times(times: &[f64], rows: usize) -> Result<(), PlanError> {
    if times.len() != rows {
        return Err(PlanError::WrongWidth {
            what: "the row times".into(),
            expected: rows,
            got: times.len(),
        });
    }
    if let Some(k) =
        (0..times.len()).find(|&k| !times[k].is_finite() || (k > 0 && times[k] < times[k - 1]))
    {
        return Err(PlanError::InvalidTimes {
            row: k,
            time: times[k],
        });
    }
    Ok(())
}

/// serde_json's message without its " at line L column C" (the error names the line).
fn strip_position(message: &str) -> String {
    match message.rfind(" at line ") {
        Some(at) => message[..at].to_owned(),
        None => message.to_owned(),
    }
}
