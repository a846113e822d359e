//! Trajectories: node chains as rows in physical units, with costs and times.

use crate::smooth::{Smoothing, smooth_polyline};
use crate::{JointLimit, Path, PlanError, Timing, time_parameterize};
use serde::{Deserialize, Serialize};
use std::io::Write;

use crate::state::States;
use stragen_groups::GroupId;
use stragen_groups::fsio::write_atomic;
use stragen_map::{KnownCheck, Map, NodeId};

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

/// The columns a trajectory CSV has before the layout's: `step`, `node`, `time_s` when it
/// is timed, `row` and `values` ([`Trajectory::write_csv`]; [`crate::TRAJECTORY_COLUMNS`]
/// lists them all for the query reader).
pub fn trajectory_csv_prefix(timed: bool) -> Vec<&'static str> {
    crate::TRAJECTORY_COLUMNS
        .iter()
        .copied()
        .filter(|&c| timed || c != "time_s")
        .collect()
}

/// What a trajectory row is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RowKind {
    /// The start as the query gave it (an exact end).
    Start,
    /// A node of the path.
    Node,
    /// A point of a straight segment: between two nodes (a known hop), or between an
    /// exact end and its node.
    Segment,
    /// The target as the query gave it (an exact end).
    Target,
    /// A corner smoothing moved or made ([`crate::PlanOptions::smooth`]): no node, on
    /// known segments to the rows before and after it.
    Via,
}

impl RowKind {
    /// Its name in the CSV's `row` column.
    pub fn name(self) -> &'static str {
        match self {
            RowKind::Start => "start",
            RowKind::Node => "node",
            RowKind::Segment => "segment",
            RowKind::Target => "target",
            RowKind::Via => "via",
        }
    }
}

/// A node row's learned values, where the row is not them (the model's values at the
/// node's joints, or the node clamped into the limits).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnedRow {
    /// The row.
    pub row: usize,
    /// The node's learned vector, physical units.
    pub values: Vec<f64>,
}

/// The largest difference, on one group, between the path's nodes as learned and as
/// the trajectory's rows have them (physical units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroupDifference {
    /// The group.
    pub group: String,
    /// The column where it is largest.
    pub column: String,
    /// |learned − row| there.
    pub largest: f64,
}

/// One end of a trajectory: how its query matched, whether the map knows it, and
/// whether the trajectory begins (ends) exactly at it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct End {
    /// The node the query matched on the columns it gives (ties: the lower id).
    pub node: NodeId,
    /// Its distance there, normalized units.
    pub distance: f64,
    /// The threshold distance on those columns, P·√(columns given).
    pub threshold: f64,
    /// Nodes that match as well up to a tenth of that threshold ([`crate::Match::ties`]):
    /// more than [`TIES_WORTH_A_WARNING`] and the match is a choice among many.
    pub ties: usize,
    /// Whether the trajectory's first (last) row is the query's state itself: the
    /// query gave every joint column (with a robot) or every column of ζ (without).
    pub exact: bool,
    /// Whether the map knows the query's state (completed by its node where the query
    /// is partial): the test training would apply (spec section 13).
    pub known: KnownCheck,
    /// For an exact end, whether the straight segment joining it to its node is known
    /// to the map (every sample point known); `false`: a bridge.
    pub joined_known: Option<bool>,
    /// The target's columns that came from the start (keep-rest), by name.
    pub kept: Vec<String>,
}

/// More tied matches than this, and a plan says so.
pub const TIES_WORTH_A_WARNING: usize = 5;

/// A planned trajectory: a [`Path`] with its rows in physical units.
///
/// Its parts stay consistent: one node entry, one kind and one time (when timed) per
/// row, every row as wide as the columns; the timing profile, when there is one, gives
/// the row times. It is made by a [`Planner`](crate::Planner), read back from its JSON
/// ([`Trajectory::read_json`]), and timed by [`Trajectory::time_by_max_speed`] or
/// [`Trajectory::time_by_limits`] (or given times, [`Trajectory::set_times`]).
///
/// When the map knows its robot ([`Trajectory::robot`]), every row is a state of it:
/// the joint columns inside their limits and every other column
/// ([`Trajectory::computed_columns`]) the model's value at the row's joints; the nodes'
/// learned values stay in [`Trajectory::learned`]. Without a robot, rows stay inside
/// the data's range and `segment` rows are interpolations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(from = "TrajectoryJson")]
pub struct Trajectory {
    /// The path (planner, nodes, hops, costs, details); flattened into the JSON.
    #[serde(flatten)]
    path: Path,
    columns: Vec<String>,
    units: Vec<String>,
    rows: Vec<Vec<f64>>,
    row_nodes: Vec<Option<NodeId>>,
    #[serde(default)]
    row_kinds: Vec<RowKind>,
    #[serde(default)]
    robot: Option<String>,
    #[serde(default)]
    computed_columns: Vec<String>,
    #[serde(default)]
    learned: Vec<LearnedRow>,
    #[serde(default)]
    learned_differences: Vec<GroupDifference>,
    pub(crate) start_distance: f64,
    pub(crate) target_distance: f64,
    #[serde(default)]
    start: Option<End>,
    #[serde(default)]
    target: Option<End>,
    times: Option<Vec<f64>>,
    timing: Option<ColumnTiming>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    smoothing: Option<Smoothing>,
    pub(crate) warnings: Vec<String>,
}

/// Most rows (and entries of every per-row or per-hop list) a trajectory JSON may hold:
/// a million. With the file limit, this bounds the memory reading one takes to a few
/// times the file.
pub const MAX_TRAJECTORY_ROWS: usize = 1_000_000;

/// A trajectory as its JSON holds it, read field by field: the path's fields at the top
/// level as [`Trajectory`] writes them, but listed here rather than flattened (a
/// flattened struct makes serde buffer every field of the document first, which took
/// 20 times the file), and every list bounded by [`MAX_TRAJECTORY_ROWS`] as it is read.
#[derive(Deserialize)]
struct TrajectoryJson {
    planner: String,
    #[serde(deserialize_with = "bounded")]
    nodes: Vec<NodeId>,
    hops: usize,
    #[serde(deserialize_with = "bounded")]
    straight: Vec<bool>,
    shortcut: bool,
    #[serde(deserialize_with = "bounded")]
    costs: Vec<crate::path::GroupCost>,
    #[serde(deserialize_with = "bounded")]
    hop_costs: Vec<Vec<f64>>,
    details: crate::path::Details,
    #[serde(default)]
    unknown: Option<crate::path::UnknownMotion>,
    #[serde(deserialize_with = "bounded")]
    columns: Vec<String>,
    #[serde(deserialize_with = "bounded")]
    units: Vec<String>,
    #[serde(deserialize_with = "bounded_rows")]
    rows: Vec<Vec<f64>>,
    #[serde(deserialize_with = "bounded")]
    row_nodes: Vec<Option<NodeId>>,
    #[serde(default, deserialize_with = "bounded")]
    row_kinds: Vec<RowKind>,
    #[serde(default)]
    robot: Option<String>,
    #[serde(default, deserialize_with = "bounded")]
    computed_columns: Vec<String>,
    #[serde(default, deserialize_with = "bounded")]
    learned: Vec<LearnedRow>,
    #[serde(default, deserialize_with = "bounded")]
    learned_differences: Vec<GroupDifference>,
    start_distance: f64,
    target_distance: f64,
    #[serde(default)]
    start: Option<End>,
    #[serde(default)]
    target: Option<End>,
    #[serde(default, deserialize_with = "bounded_option")]
    times: Option<Vec<f64>>,
    timing: Option<ColumnTiming>,
    #[serde(default)]
    smoothing: Option<Smoothing>,
    #[serde(deserialize_with = "bounded")]
    warnings: Vec<String>,
}

impl From<TrajectoryJson> for Trajectory {
    fn from(j: TrajectoryJson) -> Trajectory {
        Trajectory {
            path: Path {
                planner: j.planner,
                nodes: j.nodes,
                hops: j.hops,
                straight: j.straight,
                shortcut: j.shortcut,
                costs: j.costs,
                hop_costs: j.hop_costs,
                details: j.details,
                unknown: j.unknown,
            },
            columns: j.columns,
            units: j.units,
            rows: j.rows,
            row_nodes: j.row_nodes,
            row_kinds: j.row_kinds,
            robot: j.robot,
            computed_columns: j.computed_columns,
            learned: j.learned,
            learned_differences: j.learned_differences,
            start_distance: j.start_distance,
            target_distance: j.target_distance,
            start: j.start,
            target: j.target,
            times: j.times,
            timing: j.timing,
            smoothing: j.smoothing,
            warnings: j.warnings,
        }
    }
}

/// A list of at most [`MAX_TRAJECTORY_ROWS`] entries, refused as soon as it holds more.
fn bounded<'de, D, T>(deserializer: D) -> Result<Vec<T>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct Bounded<T>(std::marker::PhantomData<T>);
    impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Bounded<T> {
        type Value = Vec<T>;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "a list of at most {MAX_TRAJECTORY_ROWS} entries")
        }
        fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<T>, A::Error> {
            let mut out = Vec::new();
            while let Some(x) = seq.next_element()? {
                if out.len() == MAX_TRAJECTORY_ROWS {
                    return Err(serde::de::Error::custom(format!(
                        "more than {MAX_TRAJECTORY_ROWS} entries (the limit of a trajectory's lists)"
                    )));
                }
                out.push(x);
            }
            Ok(out)
        }
    }
    deserializer.deserialize_seq(Bounded(std::marker::PhantomData))
}

/// [`bounded`] rows, each kept at its length (a row read grows by doubling: up to twice
/// the memory its values need, otherwise).
fn bounded_rows<'de, D>(deserializer: D) -> Result<Vec<Vec<f64>>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    struct Row(Vec<f64>);
    impl<'de> Deserialize<'de> for Row {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let mut row = Vec::<f64>::deserialize(d)?;
            row.shrink_to_fit();
            Ok(Row(row))
        }
    }
    Ok(bounded::<D, Row>(deserializer)?
        .into_iter()
        .map(|r| r.0)
        .collect())
}

/// [`bounded`] for a list that may be `null`.
fn bounded_option<'de, D, T>(deserializer: D) -> Result<Option<Vec<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    struct Wrap<T>(Vec<T>);
    impl<'de, T: Deserialize<'de>> Deserialize<'de> for Wrap<T> {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            bounded(d).map(Wrap)
        }
    }
    Ok(Option::<Wrap<T>>::deserialize(deserializer)?.map(|w| w.0))
}

/// A trajectory's fields but its rows and learned values, borrowed, for
/// [`Trajectory::to_bytes`]: the path not flattened (so that reading it back needs no
/// buffering of every field), nothing cloned.
#[derive(Serialize)]
pub(crate) struct FieldsRef<'a> {
    path: &'a Path,
    columns: &'a [String],
    units: &'a [String],
    row_nodes: &'a [Option<NodeId>],
    row_kinds: &'a [RowKind],
    robot: &'a Option<String>,
    computed_columns: &'a [String],
    learned_differences: &'a [GroupDifference],
    start_distance: f64,
    target_distance: f64,
    start: &'a Option<End>,
    target: &'a Option<End>,
    times: &'a Option<Vec<f64>>,
    timing: &'a Option<ColumnTiming>,
    smoothing: &'a Option<Smoothing>,
    warnings: &'a [String],
}

/// [`FieldsRef`] read back.
#[derive(Deserialize)]
pub(crate) struct Fields {
    path: Path,
    columns: Vec<String>,
    units: Vec<String>,
    row_nodes: Vec<Option<NodeId>>,
    row_kinds: Vec<RowKind>,
    robot: Option<String>,
    computed_columns: Vec<String>,
    learned_differences: Vec<GroupDifference>,
    start_distance: f64,
    target_distance: f64,
    start: Option<End>,
    target: Option<End>,
    times: Option<Vec<f64>>,
    timing: Option<ColumnTiming>,
    #[serde(default)]
    smoothing: Option<Smoothing>,
    warnings: Vec<String>,
}

impl Trajectory {
    /// Every field but the rows and the learned values, borrowed.
    pub(crate) fn fields(&self) -> FieldsRef<'_> {
        FieldsRef {
            path: &self.path,
            columns: &self.columns,
            units: &self.units,
            row_nodes: &self.row_nodes,
            row_kinds: &self.row_kinds,
            robot: &self.robot,
            computed_columns: &self.computed_columns,
            learned_differences: &self.learned_differences,
            start_distance: self.start_distance,
            target_distance: self.target_distance,
            start: &self.start,
            target: &self.target,
            times: &self.times,
            timing: &self.timing,
            smoothing: &self.smoothing,
            warnings: &self.warnings,
        }
    }

    /// Sets the rows and the learned values (not checked: see [`Trajectory::check`]).
    pub(crate) fn set_rows(&mut self, rows: Vec<Vec<f64>>, learned: Vec<LearnedRow>) {
        self.rows = rows;
        self.learned = learned;
    }

    /// The trajectory of `fields`, without rows or learned values yet
    /// ([`Trajectory::set_rows`]; not checked: see [`Trajectory::check`]).
    pub(crate) fn from_fields(f: Fields) -> Trajectory {
        Trajectory {
            path: f.path,
            columns: f.columns,
            units: f.units,
            rows: Vec::new(),
            row_nodes: f.row_nodes,
            row_kinds: f.row_kinds,
            robot: f.robot,
            computed_columns: f.computed_columns,
            learned: Vec::new(),
            learned_differences: f.learned_differences,
            start_distance: f.start_distance,
            target_distance: f.target_distance,
            start: f.start,
            target: f.target,
            times: f.times,
            timing: f.timing,
            smoothing: f.smoothing,
            warnings: f.warnings,
        }
    }
}

/// A trajectory's exact end: its report and its state (physical units, complete).
pub(crate) type ExactEnd = (End, Option<Vec<f64>>);

/// A planner's test of the straight segment between two rows (physical units): whether
/// it is valid.
pub(crate) type SegmentTest<'a> = dyn Fn(&[f64], &[f64]) -> Result<bool, PlanError> + 'a;

/// How a trajectory is smoothed ([`crate::PlanOptions::smooth`]): the known set's
/// tolerance, and the planner's validity test of a segment between two rows, if it has one
/// (every new segment must pass both).
#[derive(Clone, Copy)]
pub(crate) struct Smooth<'a> {
    pub(crate) mode: crate::SmoothMode,
    pub(crate) tolerance: f64,
    pub(crate) valid: Option<&'a SegmentTest<'a>>,
}

/// A vertex of a trajectory's polyline: a row that is an end, a node (its id and place
/// in the path) or a corner smoothing moved.
#[derive(Clone, Debug)]
struct Vertex {
    row: Vec<f64>,
    kind: RowKind,
    node: Option<(NodeId, usize)>,
}

impl Vertex {
    fn new(row: Vec<f64>, kind: RowKind, node: Option<(NodeId, usize)>) -> Vertex {
        Vertex { row, kind, node }
    }
}

/// The vertices smoothed ([`smooth_polyline`]) on the rows as planned: new corners are
/// interpolations of the rows on every column (the known test's, as for a segment's
/// points; the model recomputes its columns later), lengths on ζ normalized, each new segment
/// known at the tolerance (exactly) and valid. Returns the vertices, whether each side is
/// sampled (a given side as `sampled` said, every new one), and the report.
fn smooth_vertices(
    map: &Map,
    states: &States,
    vertices: &[Vertex],
    sampled: &[bool],
    how: Smooth<'_>,
    path_nodes: usize,
) -> Result<(Vec<Vertex>, Vec<bool>, Smoothing), PlanError> {
    let normalization = map.normalization();
    let dim = map.layout().dim();
    let zeta = map.layout().group(map.params().given().zeta).range();
    let scale: Vec<f64> = zeta
        .clone()
        .map(|c| {
            if normalization.is_constant(c) {
                0.0
            } else {
                1.0 / normalization.range(c)
            }
        })
        .collect();
    let length = |a: &Vec<f64>, b: &Vec<f64>| {
        zeta.clone()
            .zip(&scale)
            .map(|(c, s)| ((a[c] - b[c]) * s).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let lerp = |a: &Vec<f64>, b: &Vec<f64>, s: f64| -> Vec<f64> {
        let mut out: Vec<f64> = a.iter().zip(b).map(|(x, y)| x + s * (y - x)).collect();
        states.clamp(&mut out);
        out
    };
    let mut known = map.known().with_tolerance(how.tolerance);
    let (mut na, mut nb) = (vec![0.0; dim], vec![0.0; dim]);
    let test = |a: &Vec<f64>, b: &Vec<f64>| -> Result<bool, PlanError> {
        normalization.normalize_row(a, &mut na);
        normalization.normalize_row(b, &mut nb);
        if !na.iter().chain(&nb).all(|v| v.is_finite()) || !known.segment_normalized(&na, &nb) {
            return Ok(false);
        }
        match how.valid {
            None => Ok(true),
            Some(valid) => {
                let mut ends = [a.clone(), b.clone()];
                states.complete(&mut ends)?;
                valid(&ends[0], &ends[1])
            }
        }
    };
    let rows: Vec<Vec<f64>> = vertices.iter().map(|v| v.row.clone()).collect();
    let smoothed = smooth_polyline(&rows, how.mode, lerp, length, test)?;
    let out: Vec<Vertex> = smoothed
        .points
        .iter()
        .zip(&smoothed.origin)
        .map(|(row, &given)| match given {
            Some(i) => vertices[i].clone(),
            None => Vertex::new(row.clone(), RowKind::Via, None),
        })
        .collect();
    let sides = (0..out.len() - 1)
        .map(|j| smoothed.kept_segment(j).is_none_or(|i| sampled[i]))
        .collect();
    let nodes_kept = out.iter().filter(|v| v.node.is_some()).count();
    let report = Smoothing {
        mode: how.mode,
        vias: out.iter().filter(|v| v.kind == RowKind::Via).count(),
        nodes_cut: path_nodes - nodes_kept,
        rounds: smoothed.rounds,
        tolerance: how.tolerance,
        before: smoothed.before,
        after: smoothed.after,
    };
    Ok((out, sides, report))
}

impl Trajectory {
    /// The rows of `path` on `map`, without a robot model or exact ends: node rows
    /// clamped into the data's range, straight hops sampled between them.
    ///
    /// # Panics
    /// Never: without a model no row can be refused.
    pub fn new(map: &Map, path: Path) -> Trajectory {
        Trajectory::build(map, path, &States::of_data(map), None, None, None)
            .expect("without a model, rows are always made")
    }

    /// The rows of `path` under `states`, from `start`'s state and to `target`'s when
    /// they are exact; smoothed when `smooth` says how.
    pub(crate) fn build(
        map: &Map,
        path: Path,
        states: &States,
        start: Option<ExactEnd>,
        target: Option<ExactEnd>,
        smooth: Option<Smooth<'_>>,
    ) -> Result<Trajectory, PlanError> {
        let layout = map.layout();
        let dim = layout.dim();
        let normalization = map.normalization();
        let known = map.known();
        // The nodes as states: learned values clamped, computed columns the model's.
        let mut node_rows: Vec<Vec<f64>> = path
            .nodes
            .iter()
            .map(|&n| {
                let mut row = vec![0.0; dim];
                map.weight_physical(n, &mut row);
                row
            })
            .collect();
        let learned_nodes = node_rows.clone();
        for row in &mut node_rows {
            states.clamp(row);
        }
        states.complete(&mut node_rows)?;
        let normalized = |row: &[f64]| {
            let mut out = vec![0.0; dim];
            normalization.normalize_row(row, &mut out);
            out
        };
        // The polyline's vertices (ends, nodes) and whether each side is sampled: the
        // joins of exact ends and the straight hops are, a map edge's ends are its rows.
        let mut vertices: Vec<Vertex> = Vec::with_capacity(path.nodes.len() + 2);
        let mut sampled: Vec<bool> = Vec::with_capacity(path.nodes.len() + 1);
        if let Some((_, Some(state))) = &start {
            vertices.push(Vertex::new(state.clone(), RowKind::Start, None));
            sampled.push(true);
        }
        for (h, (&n, row)) in path.nodes.iter().zip(node_rows).enumerate() {
            vertices.push(Vertex::new(row, RowKind::Node, Some((n, h))));
            if h + 1 < path.nodes.len() {
                sampled.push(path.straight.get(h).copied() == Some(true));
            }
        }
        if let Some((_, Some(state))) = &target {
            sampled.push(true);
            vertices.push(Vertex::new(state.clone(), RowKind::Target, None));
        }
        let smoothing = match smooth {
            Some(how) => {
                let report;
                (vertices, sampled, report) =
                    smooth_vertices(map, states, &vertices, &sampled, how, path.nodes.len())?;
                Some(report)
            }
            None => None,
        };
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut kinds: Vec<RowKind> = Vec::new();
        let mut row_nodes: Vec<Option<NodeId>> = Vec::new();
        let mut learned = Vec::new();
        for (j, v) in vertices.iter().enumerate() {
            if let Some((_, h)) = v.node
                && learned_nodes[h] != v.row
            {
                learned.push(LearnedRow {
                    row: rows.len(),
                    values: learned_nodes[h].clone(),
                });
            }
            rows.push(v.row.clone());
            kinds.push(v.kind);
            row_nodes.push(v.node.map(|(n, _)| n));
            // Points strictly between two vertices, at most half the smallest threshold
            // apart on ζ (their computed columns come later).
            if sampled.get(j).copied() == Some(true) {
                let (a, b) = (&v.row, &vertices[j + 1].row);
                let steps = known.steps(&normalized(a), &normalized(b));
                for i in 1..steps {
                    let mut row = vec![0.0; dim];
                    states.lerp_into(a, b, i as f64 / steps as f64, &mut row);
                    rows.push(row);
                    kinds.push(RowKind::Segment);
                    row_nodes.push(None);
                }
            }
        }
        // Every row the model did not yet make: the segments' points and the moved corners.
        let pending: Vec<usize> = (0..rows.len())
            .filter(|&r| matches!(kinds[r], RowKind::Segment | RowKind::Via))
            .collect();
        if states.model().is_some() && !pending.is_empty() {
            let mut batch: Vec<Vec<f64>> = pending
                .iter()
                .map(|&r| std::mem::take(&mut rows[r]))
                .collect();
            states.complete(&mut batch)?;
            for (&r, row) in pending.iter().zip(batch) {
                rows[r] = row;
            }
        }
        let learned_differences = layout
            .groups()
            .iter()
            .filter_map(|g| {
                let mut best: Option<(usize, f64)> = None;
                for l in &learned {
                    for c in g.range() {
                        let d = (l.values[c] - rows[l.row][c]).abs();
                        if best.is_none_or(|(_, b)| d > b) {
                            best = Some((c, d));
                        }
                    }
                }
                best.map(|(c, d)| GroupDifference {
                    group: g.name().to_owned(),
                    column: layout.columns()[c].name.clone(),
                    largest: d,
                })
            })
            .collect();
        Ok(Trajectory {
            path,
            columns: layout.columns().iter().map(|c| c.name.clone()).collect(),
            units: layout.columns().iter().map(|c| c.unit.clone()).collect(),
            rows,
            row_nodes,
            row_kinds: kinds,
            robot: states.robot(),
            computed_columns: states
                .computed()
                .map(|c| layout.columns()[c].name.clone())
                .collect(),
            learned,
            learned_differences,
            start_distance: start.as_ref().map_or(0.0, |(e, _)| e.distance),
            target_distance: target.as_ref().map_or(0.0, |(e, _)| e.distance),
            start: start.map(|(e, _)| e),
            target: target.map(|(e, _)| e),
            times: None,
            timing: None,
            smoothing,
            warnings: Vec::new(),
        })
    }

    /// What smoothing did ([`crate::PlanOptions::smooth`]), when the trajectory was
    /// smoothed.
    pub fn smoothing(&self) -> Option<&Smoothing> {
        self.smoothing.as_ref()
    }

    /// What each row is (start, node, segment, target, via), one per row.
    pub fn row_kinds(&self) -> &[RowKind] {
        &self.row_kinds
    }

    /// The robot whose model made the rows, if the map knows it.
    pub fn robot(&self) -> Option<&str> {
        self.robot.as_deref()
    }

    /// The columns the robot's model computed at every row from the row's joints
    /// (empty without a robot).
    pub fn computed_columns(&self) -> &[String] {
        &self.computed_columns
    }

    /// The node rows' learned values, where a row is not them.
    pub fn learned(&self) -> &[LearnedRow] {
        &self.learned
    }

    /// Per group, the largest difference between a node's learned values and its row.
    pub fn learned_differences(&self) -> &[GroupDifference] {
        &self.learned_differences
    }

    /// The start: its match, whether the map knows it, whether the trajectory begins
    /// exactly at it.
    pub fn start(&self) -> Option<&End> {
        self.start.as_ref()
    }

    /// The target, as [`Trajectory::start`].
    pub fn target(&self) -> Option<&End> {
        self.target.as_ref()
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

    /// The rows, physical units: the start's state when the start is exact, one per
    /// node, on a straight hop ([`Path::straight`]) its sample points between the nodes
    /// (at most half the map's smallest threshold distance apart on ζ), and the target's
    /// state when it is exact, joined to their nodes by sampled segments too.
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
        // Parsed as it is read (the text is never held whole), at most the limit.
        let io = |source| {
            PlanError::Read(stragen_groups::fsio::ReadError::Io {
                path: path.to_path_buf(),
                source,
            })
        };
        let file = std::fs::File::open(path).map_err(io)?;
        if file.metadata().map_err(io)?.len() > MAX_TRAJECTORY_JSON_BYTES {
            return Err(PlanError::Read(stragen_groups::fsio::ReadError::TooLarge {
                path: path.to_path_buf(),
                limit: MAX_TRAJECTORY_JSON_BYTES,
            }));
        }
        let mut reader = std::io::BufReader::with_capacity(
            1 << 16,
            std::io::Read::take(file, MAX_TRAJECTORY_JSON_BYTES),
        );
        Trajectory::from_deserializer(serde_json::Deserializer::from_reader(&mut reader), path)
    }

    /// [`Trajectory::read_json`] of a text; `path` names it in errors.
    pub fn from_json(text: &str, path: &std::path::Path) -> Result<Trajectory, PlanError> {
        Trajectory::from_deserializer(serde_json::Deserializer::from_str(text), path)
    }

    /// A trajectory from a JSON deserializer (nothing but white space after it),
    /// checked; errors name `path`, the line and the field.
    fn from_deserializer<'de, R: serde_json::de::Read<'de>>(
        mut reader: serde_json::Deserializer<R>,
        path: &std::path::Path,
    ) -> Result<Trajectory, PlanError> {
        let bad = |line: u64, problem: String| PlanError::TrajectoryFile {
            path: path.to_path_buf(),
            line,
            problem,
        };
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
        reader
            .end()
            .map_err(|e| bad(e.line() as u64, strip_position(&e.to_string())))?;
        t.check().map_err(|problem| bad(0, problem))?;
        Ok(t)
    }

    /// Whether the parts agree (see the type's documentation): the problem if not.
    pub(crate) fn check(&self) -> Result<(), String> {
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
        if !self.row_kinds.is_empty() && self.row_kinds.len() != self.rows.len() {
            return Err(format!(
                "field `row_kinds`: {} entries for {} rows",
                self.row_kinds.len(),
                self.rows.len()
            ));
        }
        if let Some(l) = self
            .learned
            .iter()
            .find(|l| l.row >= self.rows.len() || l.values.len() != d)
        {
            return Err(format!(
                "field `learned`: row {} of {} with {} values for {d} columns",
                l.row,
                self.rows.len(),
                l.values.len()
            ));
        }
        if let Some(c) = self
            .computed_columns
            .iter()
            .find(|c| !self.columns.contains(c))
        {
            return Err(format!("field `computed_columns`: `{c}` is not a column"));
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

    /// Where row `r`'s values come from, as the CSV's `values` column says: `model` (the
    /// joint columns as planned, every other column the robot's model at them — the
    /// JSON's `computed_columns`), else `learned` (a node, clamped into the data's
    /// range), `interpolated` (a segment's point) or `given` (an exact end: the query's
    /// values, its node's for the columns it does not give).
    pub fn values_source(&self, r: usize) -> &'static str {
        if self.robot.is_some() {
            return "model";
        }
        match self.row_kinds.get(r) {
            Some(RowKind::Node) | None => "learned",
            Some(RowKind::Segment | RowKind::Via) => "interpolated",
            Some(RowKind::Start | RowKind::Target) => "given",
        }
    }

    /// Writes the rows as CSV: `step,node[,time_s],row,values,<columns>` (`node` empty
    /// for a row that is no node; `row` the [`RowKind`]; `values` where they come from,
    /// [`Trajectory::values_source`]).
    pub fn write_csv(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlanError> {
        write_atomic(path.as_ref(), |w| self.write_csv_into(w))?;
        Ok(())
    }

    /// The CSV [`Trajectory::write_csv`] writes, into any writer (for a caller that
    /// writes several files all or none, [`stragen_groups::fsio::Outputs`]).
    ///
    /// # Errors
    /// The writer's.
    pub fn write_csv_into(&self, w: &mut impl std::io::Write) -> std::io::Result<()> {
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
            let kind = self.row_kinds.get(k).copied().unwrap_or(RowKind::Node);
            record.push(kind.name().to_owned());
            record.push(self.values_source(k).to_owned());
            record.extend(row.iter().map(|v| v.to_string()));
            out.write_record(&record).map_err(io)?;
        }
        out.flush()
    }

    /// Writes the trajectory as JSON (every field: [`Trajectory::to_json`]).
    pub fn write_json(&self, path: impl AsRef<std::path::Path>) -> Result<(), PlanError> {
        let text = self.to_json();
        write_atomic(path.as_ref(), |w| w.write_all(text.as_bytes()))?;
        Ok(())
    }

    /// The trajectory as JSON, every field (what [`Trajectory::from_json`] reads).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a trajectory serializes")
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
