//! [`JointRows`]: a recording's messages as a data set's rows.

use crate::{LogError, Recording};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use stragen_groups::Layout;
use stragen_groups::table::RowSource;
use urdf_data::{ANGLES, EFFORTS, RowModel};

/// The most rows `--rate` may make (10⁸).
pub const MAX_RESAMPLED_ROWS: u64 = 100_000_000;

/// How a recording becomes rows.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RowOptions {
    /// The joints to take, in column order; `None`: every joint the recording names, in
    /// the order they first appear. (With a robot, its varying joints are the columns.)
    pub joints: Option<Vec<String>>,
    /// Rows at this rate, Hz, from the first row's time, each column interpolated
    /// linearly between the rows around it; `None`: one row per message.
    pub rate: Option<f64>,
}

/// A recording's joint states as rows: the joints' positions (and measured efforts),
/// one row per message — each joint at its latest value, as `robot_state_publisher`
/// keeps it, so messages that name only some joints still make whole rows; the
/// messages before every joint has had a value are left out (noted) — or resampled at
/// a fixed rate.
#[derive(Debug, Clone)]
pub struct JointRows {
    path: PathBuf,
    names: Vec<String>,
    times_ns: Vec<i64>,
    /// Row-major, one row of `names.len()` positions per time.
    positions: Vec<f64>,
    /// As `positions`, when every message has them.
    efforts: Option<Vec<f64>>,
    notes: Vec<String>,
    /// The final rows, row-major.
    values: Vec<f64>,
    layout: Layout,
}

impl JointRows {
    /// The rows of `recording` by `options`: group `angles` (a column per joint, named as
    /// it), and group `efforts` (`<joint>.effort`) when every message has efforts.
    ///
    /// # Errors
    /// [`LogError::Message`] for a message whose arrays are not as long as its names, that
    /// names a joint twice, or has a position that is not finite; [`LogError::Joints`]
    /// for a joint asked for that no message has, or no row with every joint;
    /// [`LogError::InvalidParameter`] for a rate not finite and positive or making more
    /// than [`MAX_RESAMPLED_ROWS`] rows.
    pub fn new(recording: &Recording, options: &RowOptions) -> Result<JointRows, LogError> {
        let path = recording.path.clone();
        let bad = |index: usize, time_ns: i64, problem: String| LogError::Message {
            path: path.clone(),
            topic: recording.topic.clone(),
            index,
            time_ns,
            problem,
        };
        // The columns.
        let names: Vec<String> = match &options.joints {
            Some(j) => j.clone(),
            None => {
                let mut seen = std::collections::HashSet::new();
                let mut names = Vec::new();
                for m in &recording.messages {
                    for n in &m.state.name {
                        if seen.insert(n.as_str()) {
                            names.push(n.clone());
                        }
                    }
                }
                names
            }
        };
        let column: HashMap<&str, usize> = names
            .iter()
            .enumerate()
            .map(|(k, n)| (n.as_str(), k))
            .collect();
        let j = names.len();
        let mut position: Vec<Option<f64>> = vec![None; j];
        let mut effort: Vec<Option<f64>> = vec![None; j];
        let mut every_effort = true;
        let mut any_effort = false;
        let mut first_without_effort = None;
        let (mut times_ns, mut positions, mut efforts) = (Vec::new(), Vec::new(), Vec::new());
        let mut before_whole = 0usize;
        let mut without_positions = 0usize;
        // One set for every message's duplicate check (no allocation per message).
        let mut named = std::collections::HashSet::new();
        for (index, m) in recording.messages.iter().enumerate() {
            let s = &m.state;
            let n = s.name.len();
            for (what, len) in [
                ("position", s.position.len()),
                ("velocity", s.velocity.len()),
                ("effort", s.effort.len()),
            ] {
                if len != 0 && len != n {
                    return Err(bad(
                        index,
                        m.time_ns,
                        format!("{n} names but {len} values of {what}"),
                    ));
                }
            }
            named.clear();
            for name in &s.name {
                if !named.insert(name.as_str()) {
                    return Err(bad(index, m.time_ns, format!("joint `{name}` named twice")));
                }
            }
            if s.position.is_empty() {
                without_positions += 1;
                continue;
            }
            any_effort |= !s.effort.is_empty();
            if s.effort.is_empty() && every_effort {
                every_effort = false;
                first_without_effort = Some(index);
            }
            for (k, name) in s.name.iter().enumerate() {
                let Some(&c) = column.get(name.as_str()) else {
                    continue;
                };
                let p = s.position[k];
                if !p.is_finite() {
                    return Err(bad(
                        index,
                        m.time_ns,
                        format!("joint `{name}`: position {p}"),
                    ));
                }
                position[c] = Some(p);
                if let Some(&e) = s.effort.get(k) {
                    effort[c] = Some(e);
                }
            }
            if position.iter().any(Option::is_none) {
                before_whole += 1;
                continue;
            }
            times_ns.push(m.time_ns);
            positions.extend(position.iter().map(|p| p.unwrap_or(f64::NAN)));
            efforts.extend(effort.iter().map(|e| e.unwrap_or(f64::NAN)));
        }
        if times_ns.is_empty() {
            let missing: Vec<&str> = names
                .iter()
                .zip(&position)
                .filter(|(_, p)| p.is_none())
                .map(|(n, _)| n.as_str())
                .collect();
            return Err(LogError::Joints {
                path,
                problem: if names.is_empty() {
                    format!(
                        "topic {}: no message names a joint with a position",
                        recording.topic
                    )
                } else {
                    format!(
                        "topic {}: no message (with the latest value of each joint kept) gives every joint: never a position for {}",
                        recording.topic,
                        missing.join(", ")
                    )
                },
            });
        }
        let mut notes = Vec::new();
        if before_whole > 0 {
            notes.push(format!(
                "the first {before_whole} messages left out: not every joint had had a position yet"
            ));
        }
        if without_positions > 0 {
            notes.push(format!(
                "{without_positions} messages without positions left out"
            ));
        }
        let efforts = if every_effort && efforts.iter().all(|e| e.is_finite()) {
            Some(efforts)
        } else {
            if !any_effort {
                // No message has efforts: nothing to say.
            } else if let Some(k) = first_without_effort {
                notes.push(format!(
                    "measured efforts left out: message {k} (and maybe others) has none"
                ));
            } else {
                notes.push("measured efforts left out: some are not finite".to_owned());
            }
            None
        };
        let layout = joint_layout(&names, efforts.is_some()).map_err(|e| LogError::Joints {
            path: path.clone(),
            problem: format!(
                "topic {}: the recorded joint names make no columns: {e}",
                recording.topic
            ),
        })?;
        let mut rows = JointRows {
            path,
            names,
            times_ns,
            positions,
            efforts,
            notes,
            values: Vec::new(),
            layout,
        };
        if let Some(rate) = options.rate {
            rows.resample(rate)?;
        }
        rows.values = rows.joint_values();
        Ok(rows)
    }

    /// Rows at `rate` Hz from the first row's time to the last, each column linear
    /// between the rows around its time.
    fn resample(&mut self, rate: f64) -> Result<(), LogError> {
        let invalid = |reason| LogError::InvalidParameter {
            what: "rate",
            value: rate.to_string(),
            reason,
        };
        if !(rate.is_finite() && rate > 0.0) {
            return Err(invalid("must be a finite number of rows per second > 0"));
        }
        let (t0, t1) = (self.times_ns[0], *self.times_ns.last().unwrap_or(&0));
        let span_s = (t1 - t0) as f64 * 1e-9;
        let count = (span_s * rate).floor() + 1.0;
        if count > MAX_RESAMPLED_ROWS as f64 {
            return Err(invalid("makes more than 10^8 rows"));
        }
        let count = count as usize;
        let j = self.names.len();
        let mut times = Vec::with_capacity(count);
        let mut positions = Vec::with_capacity(count * j);
        let mut efforts = self.efforts.as_ref().map(|_| Vec::with_capacity(count * j));
        let mut at = 0usize;
        for k in 0..count {
            let t = t0 as f64 + k as f64 * 1e9 / rate;
            while at + 1 < self.times_ns.len() && (self.times_ns[at + 1] as f64) <= t {
                at += 1;
            }
            let next = (at + 1).min(self.times_ns.len() - 1);
            let (ta, tb) = (self.times_ns[at] as f64, self.times_ns[next] as f64);
            let w = if tb > ta {
                ((t - ta) / (tb - ta)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let lerp = |v: &[f64], c: usize| {
                let (a, b) = (v[at * j + c], v[next * j + c]);
                if w == 0.0 { a } else { a + w * (b - a) }
            };
            times.push(t.round() as i64);
            for c in 0..j {
                positions.push(lerp(&self.positions, c));
            }
            if let (Some(out), Some(e)) = (&mut efforts, &self.efforts) {
                for c in 0..j {
                    out.push(lerp(e, c));
                }
            }
        }
        self.notes.push(format!(
            "resampled at {rate} Hz: {count} rows from {} messages over {span_s:.3} s",
            self.times_ns.len()
        ));
        self.times_ns = times;
        self.positions = positions;
        self.efforts = efforts;
        Ok(())
    }

    fn joint_values(&self) -> Vec<f64> {
        let j = self.names.len();
        let mut out = Vec::with_capacity(self.times_ns.len() * self.layout.dim());
        for r in 0..self.times_ns.len() {
            out.extend_from_slice(&self.positions[r * j..(r + 1) * j]);
            if let Some(e) = &self.efforts {
                out.extend_from_slice(&e[r * j..(r + 1) * j]);
            }
        }
        out
    }

    /// These rows on a URDF robot's columns ([`RowModel`], with its held joints): its
    /// varying joints from the recording's, the tips and static torques computed by the
    /// model at every row exactly as `stragen generate --urdf` computes them, and the
    /// measured efforts, when there are, as group `efforts` after the torques. The
    /// recording's other joints are left out (noted).
    ///
    /// # Errors
    /// [`LogError::Joints`] naming the robot's varying joints the recording lacks (with
    /// the options that pick or hold joints); the model's layout errors.
    pub fn with_robot(mut self, robot: RowModel) -> Result<JointRows, LogError> {
        let robot = if self.efforts.is_some() {
            robot.with_measured_efforts()?
        } else {
            robot
        };
        let layout = robot.layout();
        let wanted: Vec<&str> = layout.columns()[robot.joint_columns()]
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let at: HashMap<&str, usize> = self
            .names
            .iter()
            .enumerate()
            .map(|(k, n)| (n.as_str(), k))
            .collect();
        let missing: Vec<&str> = wanted
            .iter()
            .copied()
            .filter(|w| !at.contains_key(w))
            .collect();
        if !missing.is_empty() {
            return Err(LogError::Joints {
                path: self.path.clone(),
                problem: format!(
                    "the robot's joints {} are not in the recording (it has {}): pick the recorded ones with --joints or --chain, hold the rest with --hold",
                    missing.join(", "),
                    self.names.join(", ")
                ),
            });
        }
        let unused: Vec<&str> = self
            .names
            .iter()
            .map(String::as_str)
            .filter(|n| !wanted.contains(n))
            .collect();
        if !unused.is_empty() {
            self.notes.push(format!(
                "recorded joints not among the robot's varying ones left out: {}",
                unused.join(", ")
            ));
        }
        let from: Vec<usize> = wanted.iter().map(|w| at[w]).collect();
        let (dim, joints, effort_cols) =
            (layout.dim(), robot.joint_columns(), robot.effort_columns());
        let j = self.names.len();
        let mut ws = robot.workspace();
        let mut values = vec![0.0; self.times_ns.len() * dim];
        for (r, row) in values.chunks_exact_mut(dim).enumerate() {
            for (c, &k) in joints.clone().zip(&from) {
                row[c] = self.positions[r * j + k];
            }
            robot.complete_row(&mut ws, row);
            if let Some(e) = &self.efforts {
                for (c, &k) in effort_cols.clone().zip(&from) {
                    row[c] = e[r * j + k];
                }
            }
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(LogError::Joints {
                path: self.path.clone(),
                problem: "the model gives a value that is not finite at some recorded state"
                    .to_owned(),
            });
        }
        self.layout = robot.layout().clone();
        self.values = values;
        Ok(self)
    }

    /// The columns (and, with a robot, its record).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The rows' times, ns (the messages' stamps; with a rate, the sample times).
    pub fn times_ns(&self) -> &[i64] {
        &self.times_ns
    }

    /// The recorded joints taken, in column order.
    pub fn joints(&self) -> &[String] {
        &self.names
    }

    /// Whether the rows have the measured efforts.
    pub fn has_efforts(&self) -> bool {
        self.efforts.is_some()
    }

    /// What was left out or changed, a sentence each.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Every row, row-major.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// Writes the rows to `csv` and the layout to `layout_json`, both atomically (on
    /// failure neither file is touched).
    ///
    /// # Errors
    /// [`LogError::Write`].
    pub fn write_csv(&self, csv: &Path, layout_json: &Path) -> Result<(), LogError> {
        Ok(RowSource::write_csv(self, csv, layout_json, |_| {})?)
    }
}

/// The columns of recorded joints without a robot: `angles` (and `efforts`).
fn joint_layout(names: &[String], efforts: bool) -> Result<Layout, LogError> {
    let mut b =
        Layout::builder()
            .group(ANGLES)
            .subgroup("joints", names.iter().cloned(), "rad or m");
    if efforts {
        b = b.group(EFFORTS).subgroup(
            "joints",
            names.iter().map(|n| format!("{n}.effort")),
            "N·m or N",
        );
    }
    let layout = b.build()?;
    layout.check_file_limits()?;
    Ok(layout)
}

impl RowSource for JointRows {
    type Workspace = ();

    fn layout(&self) -> &Layout {
        &self.layout
    }

    fn len(&self) -> u64 {
        self.times_ns.len() as u64
    }

    fn workspace(&self) {}

    fn row_into(&self, _: &mut (), i: u64, out: &mut [f64]) {
        let d = self.layout.dim();
        let i = i as usize;
        out.copy_from_slice(&self.values[i * d..(i + 1) * d]);
    }
}
