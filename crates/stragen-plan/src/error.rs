//! The crate's error type.

use stragen_map::NodeId;

/// Everything that can go wrong with a query or a plan.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlanError {
    /// The map has no node.
    #[error("the map is empty: no node")]
    EmptyMap,
    /// The map has one node: nothing to plan or match between.
    #[error("the map has {nodes} node; planning and matching need at least 2")]
    TooFewNodes {
        /// Nodes in the map.
        nodes: usize,
    },
    /// Start and target lie in different components of the map.
    #[error(
        "no route: start {start} is in component {start_component}, target {target} in component {target_component}"
    )]
    NoRoute {
        /// The start node.
        start: NodeId,
        /// The target node.
        target: NodeId,
        /// Component of the start.
        start_component: u32,
        /// Component of the target.
        target_component: u32,
    },
    /// A node id that is not in the map.
    #[error("node {node} is not in the map ({nodes} nodes)")]
    UnknownNode {
        /// The id given.
        node: NodeId,
        /// Nodes in the map.
        nodes: usize,
    },
    /// A query names a column the layout does not have.
    #[error("unknown column `{name}`")]
    UnknownColumn {
        /// The name given.
        name: String,
    },
    /// A column index beyond a trajectory's columns.
    #[error("column index {index}: the trajectory has {columns} columns")]
    ColumnIndex {
        /// The index given.
        index: usize,
        /// Columns of the trajectory.
        columns: usize,
    },
    /// Row times that are not finite or go back.
    #[error("the time of row {row}, {time}, is not finite or earlier than the row before")]
    InvalidTimes {
        /// The row (0-based).
        row: usize,
        /// Its time, s.
        time: f64,
    },
    /// A trajectory file that cannot be read as one.
    #[error("{}{}: {problem}", path.display(), if *line > 0 { format!(", line {line}") } else { String::new() })]
    TrajectoryFile {
        /// The file.
        path: std::path::PathBuf,
        /// The line (1-based; 0 when the problem is the file's content as a whole).
        line: u64,
        /// What is wrong: the field and why.
        problem: String,
    },
    /// A group (a query's, a criterion's, a timing's) the layout does not have.
    #[error(transparent)]
    UnknownGroup(#[from] stragen_groups::UnknownGroup),
    /// A planner name that is none of `diffusion`, `optimal`, `roadmap`.
    #[error("unknown planner `{name}`: expected diffusion, optimal or roadmap")]
    UnknownPlanner {
        /// The name given.
        name: String,
    },
    /// A smoothing mode that is none of `length`, `corners`.
    #[error("unknown smoothing mode `{name}`: expected length or corners")]
    UnknownSmoothMode {
        /// The name given.
        name: String,
    },
    /// An option given to a planner that does not take it.
    #[error("{option} does not apply to the {planner} planner{}", match *option {
        "k" => " (the roadmap planner's neighbours)",
        "tolerance" => " (the roadmap planner's known set)",
        _ => " (an edge cost: the optimal and roadmap planners)",
    })]
    OptionNotApplicable {
        /// `k`, `criterion` or `tolerance`.
        option: &'static str,
        /// The planner it was given to.
        planner: crate::PlannerKind,
    },
    /// A query gives one column twice.
    #[error("column `{name}` is given twice")]
    DuplicateColumn {
        /// The column.
        name: String,
    },
    /// A vector of the wrong length.
    #[error("{what} has {got} values, expected {expected}")]
    WrongWidth {
        /// What was given.
        what: String,
        /// Values expected.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A query value is NaN or infinite.
    #[error("column `{column}`: value {value} is not finite")]
    NotFinite {
        /// The column.
        column: String,
        /// The value.
        value: f64,
    },
    /// A query item that is not `name=value`.
    #[error("`{item}` is not of the form name=value")]
    NotAPair {
        /// The item as given.
        item: String,
    },
    /// A query value that is not a number.
    #[error("column `{column}`: `{value}` is not a number")]
    NotANumber {
        /// The column.
        column: String,
        /// The text given (at most 40 characters).
        value: String,
    },
    /// A query so far outside the map's range that its distance to every node
    /// overflows.
    #[error("the query is so far outside the map's range that no node is at a finite distance")]
    QueryOutOfRange,
    /// A query file that cannot be read as a query.
    #[error("{}, line {line}: {problem}", path.display())]
    QueryFile {
        /// The file.
        path: std::path::PathBuf,
        /// The line (1-based, the header is line 1).
        line: u64,
        /// What is wrong.
        problem: String,
    },
    /// A query file that cannot be read within its limit.
    #[error(transparent)]
    Read(#[from] stragen_groups::fsio::ReadError),
    /// With strict planning, a start or target that is not a state the map knows
    /// (training on it would insert a node).
    #[error("the {which} is not a state the map knows: {check}")]
    UnknownQuery {
        /// `start` or `target`.
        which: &'static str,
        /// Where it is farthest: the subgroup of ζ, the distance and the threshold.
        check: Box<stragen_map::KnownCheck>,
    },
    /// With strict planning, an exact start or target whose straight segment to its
    /// node leaves the states the map knows.
    #[error(
        "the {which} is joined to its node {node} by a straight segment that leaves the states the map knows (it would be a bridge: plan without --strict to take it with a warning)"
    )]
    UnknownJoin {
        /// `start` or `target`.
        which: &'static str,
        /// The node it is joined to.
        node: NodeId,
    },
    /// Under `strict`, a roadmap plan that would leave the known set: no path of known
    /// segments joins the two, and the least unknown motion is this.
    #[error(
        "no path of known segments joins the start to the target: the least motion outside the states the map knows is {length:.6} (normalized, on ζ) on {hops} of the map's edges, at worst {worst:.3} thresholds from its node (hop {hop}, {:.0} % along); plan without --strict to take it with a warning",
        100.0 * at
    )]
    UnknownMotion {
        /// The length outside the known set.
        length: f64,
        /// Hops that leave it.
        hops: usize,
        /// The worst distance-to-threshold ratio.
        worst: f64,
        /// The hop where it is.
        hop: usize,
        /// The fraction along that hop.
        at: f64,
    },
    /// A start, target or row that the planner's validity refuses (in collision).
    #[error("the {which} is refused by the {validity} check: {blocked}")]
    Blocked {
        /// `start`, `target`, or the trajectory's row.
        which: String,
        /// The check ([`crate::Validity::name`]).
        validity: String,
        /// Why.
        blocked: Box<crate::Blocked>,
    },
    /// The nodes are connected on the map, but not by valid (collision-free) nodes and
    /// segments.
    #[error(
        "no route free of {validity} from node {start} to node {target}: the map joins them, but {summary}{}",
        on_path.as_ref().map_or(String::new(), |w| format!("; the map's shortest path is blocked at {w}"))
    )]
    NoValidRoute {
        /// The start node.
        start: NodeId,
        /// The target node.
        target: NodeId,
        /// The check.
        validity: String,
        /// What blocked the map.
        summary: Box<crate::BlockedSummary>,
        /// Where the map's own shortest path (by hops) is blocked first.
        on_path: Option<String>,
    },
    /// An exact start or target outside a joint's limit (or, without a robot, outside
    /// the data's range): no state of the robot.
    #[error("the {which}'s `{column}` = {value} is outside {what} [{lower}, {upper}]")]
    OutsideLimits {
        /// `start` or `target`.
        which: &'static str,
        /// The column.
        column: String,
        /// Its value.
        value: f64,
        /// The lower limit.
        lower: f64,
        /// The upper limit.
        upper: f64,
        /// `the joint's limits` or `the data's range`.
        what: &'static str,
    },
    /// The map refused a state (a non-finite value, a map of fewer than two nodes).
    #[error(transparent)]
    Map(#[from] stragen_map::MapError),
    /// The map's robot model refused, or does not fit the map.
    #[error("the robot model {robot}: {problem}")]
    Model {
        /// The robot.
        robot: String,
        /// What is wrong.
        problem: String,
    },
    /// A roadmap's k out of 1 ..= [`MAX_K`](crate::MAX_K).
    #[error("k = {k}: a roadmap offers each node to between 1 and {max} neighbours")]
    InvalidK {
        /// The k given.
        k: usize,
        /// The largest accepted.
        max: usize,
    },
    /// A known set's tolerance out of range.
    #[error(
        "tolerance = {tolerance}: a multiple of the map's threshold between {} and {}",
        crate::MIN_TOLERANCE,
        crate::MAX_TOLERANCE
    )]
    InvalidTolerance {
        /// The tolerance given.
        tolerance: f64,
    },
    /// A roadmap used with a map it was not built on.
    #[error("the roadmap was built on a map of {roadmap_nodes} nodes{}, used with one of {map_nodes}{}",
        if *roadmap_map != 0 { format!(" (content {roadmap_map:016x})") } else { String::new() },
        if *used_map != 0 { format!(" (content {used_map:016x})") } else { String::new() })]
    RoadmapMismatch {
        /// Nodes of the map the roadmap was built on.
        roadmap_nodes: usize,
        /// Nodes of the map it was used with.
        map_nodes: usize,
        /// The content hash of the map it was built on (0 when not compared).
        roadmap_map: u64,
        /// The content hash of the map it was used with (0 when not compared).
        used_map: u64,
    },
    /// A roadmap file that cannot be read as one.
    #[error("{}: {problem}", path.display())]
    RoadmapFile {
        /// The file.
        path: std::path::PathBuf,
        /// What is wrong.
        problem: String,
    },
    /// A query gives no value at all.
    #[error("the query gives no column")]
    EmptyQuery,
    /// A criterion weight that is negative or not finite.
    #[error("invalid criterion: weight {weight} of group `{group}` (weights are finite and ≥ 0)")]
    InvalidWeight {
        /// The group weighted.
        group: String,
        /// The weight given.
        weight: f64,
    },
    /// A criterion with no positive weight.
    #[error("invalid criterion: no positive weight")]
    NoPositiveWeight,
    /// A joint limit that is not positive and finite.
    #[error("column `{column}`: the {what} limit must be positive and finite, got {value}")]
    InvalidLimit {
        /// The column (joint).
        column: String,
        /// `velocity` or `acceleration`.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// The limits make a trajectory last longer than can be represented (a duration
    /// beyond f64, or beyond ROS's `time_from_start`, whose `sec` is an int32: about 68
    /// years).
    #[error("the limits make the trajectory last {seconds:e} s, longer than can be represented")]
    DurationOverflow {
        /// The duration, s (possibly infinite).
        seconds: f64,
    },
    /// The limits make two different points less than a nanosecond apart, below
    /// `time_from_start`'s resolution.
    #[error(
        "the limits make the motion around t = {time:e} s take under a nanosecond (ROS's time resolution); lower them"
    )]
    TooFast {
        /// Time of the point, s.
        time: f64,
    },
    /// A maximum speed that is not positive.
    #[error("the maximum speed must be positive and finite, got {0}")]
    InvalidSpeed(f64),
    /// Diffusion did not reach the start within the iteration bound.
    #[error("diffusion did not reach the walk's end within {iterations} iterations")]
    DiffusionLimit {
        /// The bound.
        iterations: u64,
    },
    /// A file could not be written (nothing partial is left).
    #[error(transparent)]
    Write(#[from] stragen_groups::fsio::WriteError),
}
