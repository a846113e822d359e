//! Trajectories: node chains as rows in physical units, with costs and times.

use crate::{JointLimit, Path, PlanError, Timing, time_parameterize};
use serde::Serialize;
use std::io::Write;

use stragen_groups::GroupId;
use stragen_groups::fsio::write_atomic;
use stragen_map::{Known, Map, NodeId};

/// A trajectory's profile under joint limits: which columns, their limits, the timing.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ColumnTiming {
    /// The timed columns (the joints), by name.
    pub columns: Vec<String>,
    /// Their limits.
    pub limits: Vec<JointLimit>,
    /// The profile.
    #[serde(flatten)]
    pub timing: Timing,
}

/// A planned trajectory: a [`Path`] with its rows in physical units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Trajectory {
    /// The path (planner, nodes, hops, costs, details); flattened into the JSON.
    #[serde(flatten)]
    pub path: Path,
    /// Column names.
    pub columns: Vec<String>,
    /// Column units.
    pub units: Vec<String>,
    /// The rows, physical units: one per node, and on a straight hop
    /// ([`Path::straight`]) its sample points between the nodes, at most half the map's
    /// smallest threshold distance apart on ζ.
    pub rows: Vec<Vec<f64>>,
    /// The node of each row; `None` for a segment's sample point.
    pub row_nodes: Vec<Option<NodeId>>,
    /// Distance of the start query to its node, normalized units, on its columns.
    pub start_distance: f64,
    /// Distance of the target query to its node.
    pub target_distance: f64,
    /// Time of each row (s), after [`Trajectory::time_by_max_speed`] or
    /// [`Trajectory::time_by_limits`].
    pub times: Option<Vec<f64>>,
    /// The velocity- and acceleration-limited profile, after
    /// [`Trajectory::time_by_limits`].
    pub timing: Option<ColumnTiming>,
    /// What a user should know about the plan: a query that matched far from every
    /// node (see [`Match::is_far`](crate::Match::is_far)).
    pub warnings: Vec<String>,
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
    /// [`PlanError::UnknownColumn`] for a column index beyond the rows,
    /// [`PlanError::WrongWidth`] if `limits` is not one per column.
    pub fn time_by_limits(
        &mut self,
        columns: &[usize],
        limits: &[JointLimit],
    ) -> Result<&ColumnTiming, PlanError> {
        if let Some(&c) = columns.iter().find(|&&c| c >= self.columns.len()) {
            return Err(PlanError::UnknownColumn {
                name: format!("column {c}"),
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
            let mut header = vec!["step".to_owned(), "node".to_owned()];
            if self.times.is_some() {
                header.push("time_s".to_owned());
            }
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
