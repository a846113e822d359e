//! `stragen plan | complete | export`.

use crate::common::{Files, parse_group};
use anyhow::{Context, Result, bail};
use clap::ValueEnum;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use stragen_groups::Layout;
use stragen_map::Map;
use stragen_plan::{JointLimit, Method, PlanOptions, Planner, PlannerKind, Query, QueryRow};

/// A query given as a CSV file (header + the row `row` chooses, any subset of the
/// columns) or as `name=value,…`.
fn parse_query(layout: &Layout, given: &str, row: Option<RowName>) -> Result<Query> {
    let path = Path::new(given);
    if path.is_file() {
        let row = match row {
            None => QueryRow::Only,
            Some(RowName::First) => QueryRow::First,
            Some(RowName::Last) => QueryRow::Last,
        };
        return Ok(Query::read_csv(layout, path, row)?);
    }
    if path.exists() {
        bail!("{given} is not a regular file: a query is a CSV file or `name=value,…`");
    }
    if row.is_some() {
        bail!("`{given}` is not a file: a row can only be chosen in a query file");
    }
    Query::parse_pairs(layout, given).with_context(|| format!("query `{given}`"))
}

/// Which row of a query file (a trajectory CSV written by `stragen plan`, say).
#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum RowName {
    /// The first row.
    First,
    /// The last row.
    Last,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum PlannerName {
    /// The paper's energy diffusion.
    Diffusion,
    /// The exact minimum-cost path under --criterion.
    Optimal,
    /// The minimum-cost path under --criterion on the roadmap of known segments between
    /// each node and its --k nearest neighbours (spec section 13).
    Roadmap,
}

/// Options of `stragen plan`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct PlanArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// Start: a CSV file (header + one row, possibly partial) or `name=value,…`.
    #[arg(long)]
    from: String,
    /// Target, as --from.
    #[arg(long)]
    to: String,
    /// Take this row of the --from file (which may then hold many, e.g. a trajectory).
    #[arg(long, value_enum)]
    from_row: Option<RowName>,
    /// Take this row of the --to file.
    #[arg(long, value_enum)]
    to_row: Option<RowName>,
    /// Which planner.
    #[arg(long, value_enum, default_value = "diffusion")]
    planner: PlannerName,
    /// Group whose distance an edge costs (optimal and roadmap planners): a name or
    /// 1-based number [default: 1].
    #[arg(long)]
    criterion: Option<String>,
    /// Nearest neighbours (on η) each node is offered to on the roadmap (roadmap
    /// planner) [default: 24].
    #[arg(long)]
    k: Option<usize>,
    /// A roadmap file `stragen roadmap` wrote for this map (the roadmap planner then reads
    /// it instead of building one; its k is the roadmap's).
    #[arg(long)]
    roadmap: Option<PathBuf>,
    /// Multiples of the map's threshold distance that count as known (roadmap planner):
    /// above 1 widens the known set a roadmap's segments and the unknown motion are
    /// measured against [default: 1, training's own test].
    #[arg(long, value_name = "R")]
    tolerance: Option<f64>,
    /// Replace sub-paths by straight segments the map knows, as far ahead as they reach,
    /// until no two consecutive hops can be merged; a straight hop's rows are samples
    /// known to the map.
    #[arg(long)]
    shortcut: bool,
    /// Move the trajectory's corners inside the known set (after --shortcut, if given),
    /// round after round, wherever the new segments are known (and, with --collisions,
    /// collision-free): a corner is dropped, slid along a side, or — `length`, the
    /// default — cut in two; `corners` never adds a corner (a plan timed rest to rest
    /// stops at each). The ends and every map edge the map does not know stay. The
    /// JSON's `smoothing` says how much it shortened; moved corners are `via` rows.
    #[arg(long, value_name = "MODE", num_args = 0..=1, default_missing_value = "length",
          value_parser = ["length", "corners"])]
    smooth: Option<String>,
    /// A start or target that is not a state the map knows (training on it would insert
    /// a node), or an exact one whose straight segment to its node leaves the known
    /// states, is an error (otherwise a warning on standard error and in the JSON).
    #[arg(long)]
    strict: bool,
    /// A partial --to takes the start's values for the columns it leaves unnamed only
    /// from its matched node, not from the start (by default, naming `B.theta2` moves
    /// that joint alone: the other columns of the groups it names keep the start's).
    #[arg(long)]
    no_keep_rest: bool,
    /// Time the rows so no column of --speed-group moves faster than this (units/s).
    #[arg(long)]
    max_speed: Option<f64>,
    /// Group the speed limit applies to [default: the group named `angles`].
    #[arg(long)]
    speed_group: Option<String>,
    /// Time the rows under joint limits: the largest acceleration of every column of
    /// --joint-group (units/s²). The rows are followed exactly, each straight run from
    /// rest to rest by the time-optimal trapezoid.
    #[arg(long)]
    max_acceleration: Option<f64>,
    /// The velocity limit (units/s) of every --joint-group column that --urdf gives none.
    #[arg(long)]
    max_velocity: Option<f64>,
    /// The robot's URDF, when it is not where the map records it (checked against the
    /// recorded SHA-256), or for a map that records none; also the velocity limits (the
    /// `<limit velocity>` of the joint named as each column). A map made from a URDF
    /// finds it without this option.
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// The joints' group, timed under the limits and written to --ros [default: the
    /// group named `angles`; on a Kanguera hand map without --joint-group or --urdf, the
    /// hand's 16 independent URDF joints (`A_theta1`, `A_theta2_proximal`, …) under
    /// --max-velocity or the URDF's velocity limit].
    #[arg(long)]
    joint_group: Option<String>,
    /// Write the timed trajectory as a ROS `trajectory_msgs/JointTrajectory` (.yaml,
    /// .yml or .json), the --joint-group columns as joints.
    #[arg(long)]
    ros: Option<PathBuf>,
    /// Trajectory CSV to write.
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
    /// Trajectory JSON to write.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Plan free of collisions: self-collisions of the robot the map records (or
    /// --urdf), and obstacles of --scene. Nodes and segments in collision are not used;
    /// every row and every segment between rows is checked (to --collision-margin).
    #[arg(long)]
    collisions: bool,
    #[command(flatten)]
    collision: crate::collidecmd::CollisionArgs,
    /// Kanguera hand maps: the motor angle of each of the 16 flexor cams at every row
    /// (CSV `step[,time_s],A.theta1.motor_rad,…`), the joint angles driven through the
    /// cams.
    #[arg(long)]
    motors: Option<PathBuf>,
}

impl PlanArgs {
    pub(crate) fn files(&self) -> Files {
        self.collision
            .files(Files::default())
            .input("--map", self.map.as_path())
            .query("--from", &self.from)
            .query("--to", &self.to)
            .input("--urdf", self.urdf.as_deref())
            .input("--roadmap", self.roadmap.as_deref())
            .output("-o", self.out.as_deref())
            .output("--json", self.json.as_deref())
            .output("--ros", self.ros.as_deref())
            .output("--motors", self.motors.as_deref())
    }
}

/// The format of a --ros file, from its extension.
#[derive(Clone, Copy)]
enum RosFormat {
    Yaml,
    Json,
}

fn ros_format(path: &Path) -> Result<RosFormat> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("yaml" | "yml") => Ok(RosFormat::Yaml),
        Some("json") => Ok(RosFormat::Json),
        _ => bail!(
            "--ros {}: the file name must end in .yaml, .yml or .json",
            path.display()
        ),
    }
}

/// The per-column limits of --joint-group: velocity from --urdf where it has the joint
/// with a velocity limit, else --max-velocity; acceleration --max-acceleration.
fn joint_limits(
    args: &PlanArgs,
    map: &Map,
    acceleration: f64,
) -> Result<(Vec<usize>, Vec<JointLimit>)> {
    let layout = map.layout();
    let group = match &args.joint_group {
        Some(g) => parse_group(layout, g)?,
        None => layout
            .group_id(stragen_groups::names::ANGLES)
            .with_context(|| {
                "--max-acceleration: the layout has no group named `angles`; name the joints' \
             group with --joint-group"
            })?,
    };
    let urdf =
        stragen_robot::urdf_of(layout, args.urdf.as_deref()).with_context(|| match &args.urdf {
            Some(_) => "--urdf".to_owned(),
            None => "the URDF the map records".to_owned(),
        })?;
    let columns: Vec<usize> = layout.group(group).range().collect();
    let mut limits = Vec::with_capacity(columns.len());
    for &c in &columns {
        let name = &layout.columns()[c].name;
        let from_urdf = urdf.as_ref().and_then(|m| {
            let joint = m.joint(m.joint_id(name).ok()?);
            joint.limits.map(|l| l.velocity).filter(|v| *v > 0.0)
        });
        let velocity = from_urdf.or(args.max_velocity).with_context(|| {
            format!(
                "column `{name}`: no velocity limit ({}); give --max-velocity",
                match (&args.urdf, &urdf) {
                    (_, Some(m)) if m.joint_id(name).is_ok() => {
                        format!("joint `{name}` of the robot's URDF has no <limit velocity>")
                    }
                    (_, Some(_)) => format!("the robot's URDF has no joint `{name}`"),
                    _ => "the map records no URDF and no --urdf is given".to_owned(),
                }
            )
        })?;
        limits.push(JointLimit::new(name, velocity, acceleration)?);
    }
    Ok((columns, limits))
}

pub(crate) fn plan(args: PlanArgs, quiet: bool) -> Result<()> {
    let ros = args.ros.as_deref().map(ros_format).transpose()?;
    if args.max_acceleration.is_none() {
        for (flag, given) in [
            ("--ros", args.ros.is_some()),
            ("--max-velocity", args.max_velocity.is_some()),
            ("--joint-group", args.joint_group.is_some()),
        ] {
            if given {
                bail!("{flag} needs --max-acceleration (the joints' acceleration limit)");
            }
        }
    } else if args.max_speed.is_some() {
        bail!("--max-speed and --max-acceleration time the trajectory two ways: give one");
    }
    if let (false, Some(flag)) = (args.collisions, args.collision.given()) {
        bail!("{flag} needs --collisions");
    }
    let map = Map::load(&args.map)?;
    args.files().refuse_recorded_urdf(map.layout())?;
    let layout = map.layout();
    // A hand map's model is the hand's own: there --urdf gives velocity limits only.
    if args.urdf.is_some()
        && args.max_acceleration.is_none()
        && stragen_robot::is_hand_layout(layout)
    {
        bail!(
            "--urdf needs --max-acceleration on a Kanguera hand map (it gives the joints' velocity limits)"
        );
    }
    let from = parse_query(layout, &args.from, args.from_row)?;
    let to = parse_query(layout, &args.to, args.to_row)?;
    let kind = match args.planner {
        PlannerName::Diffusion => PlannerKind::Diffusion,
        PlannerName::Optimal => PlannerKind::Optimal,
        PlannerName::Roadmap => PlannerKind::Roadmap,
    };
    let mut method = Method::resolve(layout, kind, args.criterion.as_deref(), args.k)
        .map_err(|e| anyhow::anyhow!("--planner {kind}: {e}"))?;
    if let Some(tolerance) = args.tolerance {
        method = method
            .with_tolerance(tolerance)
            .map_err(|e| anyhow::anyhow!("--tolerance: {e}"))?;
    }
    let planner = match &args.roadmap {
        None => Planner::new(map)?,
        Some(path) => {
            let Method::Roadmap(options) = &mut method else {
                bail!("--roadmap applies to --planner roadmap only");
            };
            let roadmap = stragen_plan::Roadmap::read(path, &map)?;
            if args
                .k
                .is_some_and(|k| k.min(map.node_count() - 1) != roadmap.k())
            {
                bail!(
                    "--k {}: {} was built with k = {}",
                    options.k,
                    path.display(),
                    roadmap.k()
                );
            }
            if args.tolerance.is_some_and(|t| t != roadmap.tolerance()) {
                bail!(
                    "--tolerance {}: {} was built with --tolerance {}",
                    options.tolerance,
                    path.display(),
                    roadmap.tolerance()
                );
            }
            options.k = roadmap.k();
            options.tolerance = roadmap.tolerance();
            Planner::with_roadmap(map, roadmap)?
        }
    };
    let mut planner = stragen_robot::with_robot(planner, args.urdf.as_deref())?;
    if args.collisions {
        let check = args
            .collision
            .check(planner.map().layout(), args.urdf.as_deref())?;
        planner = planner.with_validity(std::sync::Arc::new(check))?;
        if let Some(blocked) = planner.blocked() {
            errln!("collisions: {blocked}");
        }
    }
    let map = planner.map();
    let layout = map.layout();
    let options = PlanOptions {
        shortcut: args.shortcut,
        smooth: args
            .smooth
            .as_deref()
            .map(str::parse::<stragen_plan::SmoothMode>)
            .transpose()?,
        strict: args.strict,
        keep_rest: !args.no_keep_rest,
    };
    let mut t = planner.plan_with(&from, &to, &method, options)?;
    for w in t.warnings() {
        errln!("warning: {w}");
    }
    if let Some(speed) = args.max_speed {
        let group = match &args.speed_group {
            Some(g) => parse_group(layout, g)?,
            None => layout
                .group_id(stragen_groups::names::ANGLES)
                .with_context(|| {
                    "--max-speed: the layout has no group named `angles`; name the group the \
                 speed applies to with --speed-group"
                })?,
        };
        t.time_by_max_speed(map, group, speed)?;
    } else if args.speed_group.is_some() {
        bail!("--speed-group applies to --max-speed only");
    }
    let hand = stragen_robot::is_hand_layout(layout);
    if args.motors.is_some() && !hand {
        bail!(
            "--motors: the map's layout is not the Kanguera hand's (motor angles are the hand's cams)"
        );
    }
    // Every output or none: each is written to a temporary beside it, and all are
    // renamed into place together once every one is written.
    let mut files = stragen_groups::fsio::Outputs::new();
    let mut written: Vec<(&PathBuf, String)> = Vec::new();
    if let Some(acceleration) = args.max_acceleration {
        // A hand map is timed on the hand's own URDF joints (A_theta1, A_theta2_proximal,
        // …, the mimic joints following), unless the joints are named otherwise.
        let msg = if hand && args.joint_group.is_none() && args.urdf.is_none() {
            stragen_robot::time_hand_trajectory(&mut t, args.max_velocity, acceleration)?.message
        } else {
            let (columns, limits) = joint_limits(&args, map, acceleration)?;
            let timed = t.time_by_limits(&columns, &limits)?;
            stragen_plan::ros::JointTrajectoryMessage::new(&timed.columns, &timed.timing)?
        };
        if let (Some(path), Some(format)) = (&args.ros, ros) {
            let text = match format {
                RosFormat::Yaml => msg.to_yaml(),
                RosFormat::Json => msg.to_json(),
            };
            files.write(path, |w| w.write_all(text.as_bytes()))?;
            written.push((
                path,
                format!(
                    "ROS trajectory_msgs/JointTrajectory ({}), {} points",
                    match format {
                        RosFormat::Yaml => "YAML",
                        RosFormat::Json => "JSON",
                    },
                    t.rows().len()
                ),
            ));
        }
    }
    if let Some(path) = &args.motors {
        let text = stragen_robot::hand_motor_csv(&t)?;
        files.write(path, |w| w.write_all(text.as_bytes()))?;
        written.push((path, format!("motor angles, {} rows", t.rows().len())));
    }
    if let Some(out) = &args.out {
        files.write(out, |w| t.write_csv_into(w))?;
        written.push((out, format!("trajectory CSV, {} rows", t.rows().len())));
    }
    if let Some(json) = &args.json {
        let text = t.to_json();
        files.write(json, |w| w.write_all(text.as_bytes()))?;
        written.push((json, format!("trajectory JSON, {} rows", t.rows().len())));
    }
    files.commit()?;
    let costs: Vec<String> = t
        .path()
        .costs
        .iter()
        .map(|c| format!("{} {:.6}", c.group, c.normalized))
        .collect();
    let end = |e: Option<&stragen_plan::End>| match e {
        Some(e) if e.exact => format!("exact (node {})", e.node),
        Some(e) => format!("node {} at {:.6}", e.node, e.distance),
        None => "–".to_owned(),
    };
    outln!(
        "{}: {} rows ({} hops), nodes {} → {}; costs (normalized): {}; start {}, target {}{}{}{}{}",
        t.path().planner,
        t.rows().len(),
        t.path().hops,
        t.path().nodes[0],
        t.path().nodes[t.path().hops],
        costs.join(", "),
        end(t.start()),
        end(t.target()),
        t.smoothing().map_or(String::new(), |s| format!(
            "; smoothed ({}): {:.6} → {:.6} on ζ ({:.2} % shorter), {} via rows, {} nodes cut",
            s.mode.name(),
            s.before,
            s.after,
            100.0 * (1.0 - s.after / s.before.max(f64::MIN_POSITIVE)),
            s.vias,
            s.nodes_cut
        )),
        t.robot().map_or(String::new(), |r| format!(
            "; {} column(s) computed at every row by the model of {r}",
            t.computed_columns().len()
        )),
        if args.collisions {
            format!(
                "; every row and segment collision-free (margin {} mm)",
                args.collision.margin() * 1e3
            )
        } else {
            String::new()
        },
        t.times().map_or(String::new(), |ts| format!(
            "; duration {:.3} s{}",
            ts[ts.len() - 1],
            t.timing().map_or(String::new(), |c| format!(
                " ({} straight runs, at rest between)",
                c.timing.runs
            ))
        ))
    )?;
    for (path, what) in written {
        crate::common::wrote(quiet, path, what)?;
    }
    Ok(())
}

/// Options of `stragen roadmap`.
#[derive(clap::Args, Debug)]
pub(crate) struct RoadmapArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// Nearest neighbours (on η) each node is offered to.
    #[arg(long, default_value_t = stragen_plan::DEFAULT_K)]
    k: usize,
    /// Multiples of the map's threshold distance that count as known (1: training's own
    /// test).
    #[arg(long, value_name = "R", default_value_t = 1.0)]
    tolerance: f64,
    /// The roadmap file to write (`plan --roadmap` reads it; it holds the map's content
    /// hash, so it is refused for any other map, or this one pruned or retrained).
    #[arg(long, short = 'o')]
    out: PathBuf,
}

impl RoadmapArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--map", self.map.as_path())
            .output("-o", self.out.as_path())
    }
}

pub(crate) fn roadmap_cmd(args: RoadmapArgs, quiet: bool) -> Result<()> {
    let map = Map::load(&args.map)?;
    let started = std::time::Instant::now();
    let roadmap = stragen_plan::Roadmap::build_with_tolerance(&map, args.k, args.tolerance)?;
    let seconds = started.elapsed().as_secs_f64();
    roadmap.write(&args.out, &map)?;
    outln!(
        "roadmap (k = {}, tolerance {}): {} known segments of {} candidates, {} components ({} joined with the map's edges), built in {seconds:.3} s",
        roadmap.k(),
        roadmap.tolerance(),
        roadmap.edge_count(),
        roadmap.candidate_count(),
        roadmap.component_count(),
        roadmap.joined_component_count(),
    )?;
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!(
            "roadmap of {} segments for {}",
            roadmap.edge_count(),
            args.map.display()
        ),
    )?;
    Ok(())
}

/// Options of `stragen complete`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct CompleteArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// The partial state: a CSV file (header + one row) or `name=value,…`.
    #[arg(long)]
    query: String,
    /// Take this row of the --query file (which may then hold many, e.g. a trajectory).
    #[arg(long, value_enum)]
    query_row: Option<RowName>,
    /// Write the completed row (CSV with header) here instead of the table.
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
    /// Print the completed row as CSV (header + one row) instead of the table.
    #[arg(long, conflicts_with = "out")]
    csv: bool,
    /// The robot's URDF, when it is not where the map records it (checked against the
    /// recorded SHA-256). With the map's robot, the row is a state of it: the node's
    /// joints inside their limits, the other columns the model's at them.
    #[arg(long)]
    urdf: Option<PathBuf>,
}

impl CompleteArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--map", self.map.as_path())
            .query("--query", &self.query)
            .input("--urdf", self.urdf.as_deref())
            .output("-o", self.out.as_deref())
    }
}

pub(crate) fn complete_cmd(args: CompleteArgs, quiet: bool) -> Result<()> {
    let map = Map::load(&args.map)?;
    args.files().refuse_recorded_urdf(map.layout())?;
    let planner = stragen_robot::planner_for(map, args.urdf.as_deref())?;
    let map = planner.map();
    let layout = map.layout();
    let query = parse_query(layout, &args.query, args.query_row)?;
    let c = planner.complete(&query)?;
    for w in c.warnings() {
        errln!("warning: {w}");
    }
    let mut text = String::new();
    let names: Vec<&str> = layout.columns().iter().map(|c| c.name.as_str()).collect();
    writeln!(text, "{}", names.join(","))?;
    writeln!(
        text,
        "{}",
        c.values
            .iter()
            .map(f64::to_string)
            .collect::<Vec<_>>()
            .join(",")
    )?;
    let matched = format!(
        "matched node {} at distance {:.6} (normalized, on the columns given)",
        c.matched.node, c.matched.distance
    );
    match &args.out {
        Some(path) => {
            stragen_groups::fsio::write_atomic(path, |w| w.write_all(text.as_bytes()))?;
            errln!("{matched}");
            crate::common::wrote(
                quiet,
                path,
                format_args!("the completed row, {} columns", names.len()),
            )?;
        }
        None if args.csv => {
            out!("{text}")?;
            errln!("{matched}");
        }
        None => {
            outln!("{matched}")?;
            out!("{}", completion_table(layout, &query, &c.values))?;
        }
    }
    Ok(())
}

/// The completed state as people read it: by group, one line per column with its
/// value and unit, and the query's value beside the columns it gave.
fn completion_table(layout: &Layout, query: &Query, values: &[f64]) -> String {
    let given: std::collections::HashMap<usize, f64> = query
        .columns()
        .iter()
        .copied()
        .zip(query.values().iter().copied())
        .collect();
    let width = layout
        .columns()
        .iter()
        .map(|c| c.name.chars().count())
        .max()
        .unwrap_or(0)
        .max("column".len());
    let number = |v: f64| {
        if v == 0.0 || (1e-3..1e6).contains(&v.abs()) {
            format!("{v:.6}")
        } else {
            format!("{v:.6e}")
        }
    };
    let mut text = String::new();
    for group in layout.groups() {
        let _ = writeln!(text, "{}", group.name());
        for j in group.range() {
            let column = &layout.columns()[j];
            let mut line = format!(
                "  {:<width$}  {:>16}  {:<6}",
                column.name,
                number(values[j]),
                column.unit
            );
            if let Some(&q) = given.get(&j) {
                let _ = write!(line, "  (query: {})", number(q));
            }
            text.push_str(line.trim_end());
            text.push('\n');
        }
    }
    text
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum Format {
    /// Nodes with their vectors in physical units, and edges.
    Json,
    /// GraphML for Gephi, networkx, yEd: one data key per column.
    Graphml,
}

/// Options of `stragen export`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct ExportArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "json")]
    format: Format,
    /// File to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

impl ExportArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--map", self.map.as_path())
            .output("-o", self.out.as_path())
    }
}

pub(crate) fn export(args: ExportArgs, quiet: bool) -> Result<()> {
    let map = Map::load(&args.map)?;
    if map.node_count() < 2 {
        bail!(
            "{}: the map has {} node(s); a map has at least 2 (it is trained from two)",
            args.map.display(),
            map.node_count()
        );
    }
    let text = match args.format {
        Format::Json => serde_json::to_string_pretty(&stragen_map::export::to_json(&map))?,
        Format::Graphml => stragen_map::export::to_graphml(&map),
    };
    stragen_groups::fsio::write_atomic(&args.out, |w| w.write_all(text.as_bytes()))?;
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!(
            "the map in {}, {}",
            match args.format {
                Format::Json => "JSON",
                Format::Graphml => "GraphML",
            },
            crate::mapcmd::map_summary(&map)
        ),
    )?;
    Ok(())
}
