//! `stragen view`: a self-contained HTML page of the robot playing trajectories.

use anyhow::{Context, Result, bail};
use robot_view::{Graph, GraphId, Layer, Playback, View};
use serde_json::Value;
use std::path::{Path, PathBuf};
use stragen_map::Map;

/// Largest trajectory JSON read, bytes (256 MiB, about 13 million numbers: parsed, about
/// 1 GiB; the view embeds at most [`robot_view::MAX_EMBEDDED_BYTES`] besides).
const MAX_TRAJECTORY_BYTES: u64 = 256 << 20;

#[derive(clap::Args, Debug)]
pub(crate) struct ViewArgs {
    /// The robot's URDF: its actuated joints are played from the trajectory columns of
    /// their names [default: the Kanguera hand, played from its joint-angle columns
    /// A.theta1 … E.theta4 through its exported URDF].
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// A trajectory JSON written by `stragen plan --json`; repeat for several (the
    /// page has a chooser).
    #[arg(long = "trajectory", required = true)]
    trajectories: Vec<PathBuf>,
    /// The map the trajectories were planned on: its nodes and edges drawn at each
    /// tip's learned position (the subgroups of --graph-group), the node each frame is
    /// at highlighted.
    #[arg(long)]
    map: Option<PathBuf>,
    /// The map's group of positions drawn, each subgroup of three columns one layer
    /// [default: positions].
    #[arg(long, requires = "map")]
    graph_group: Option<String>,
    /// The links whose traces are drawn, comma-separated [default: the leaf links].
    #[arg(long, value_delimiter = ',')]
    tips: Vec<String>,
    /// The page's title [default: the robot's name].
    #[arg(long)]
    title: Option<String>,
    /// The HTML file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// What `view` reads of a trajectory file.
struct TrajectoryFile {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
    row_nodes: Vec<Option<u32>>,
    times: Option<Vec<f64>>,
}

/// The JSON field `name` of `value`, as `T` by `get`.
fn field<'v, T>(
    value: &'v Value,
    name: &str,
    what: &str,
    get: impl Fn(&'v Value) -> Option<T>,
) -> Result<T> {
    let v = value
        .get(name)
        .with_context(|| format!("no field `{name}`"))?;
    get(v).with_context(|| format!("field `{name}`: not {what}"))
}

fn numbers(value: &Value, name: &str) -> Result<Vec<f64>> {
    value
        .as_array()
        .with_context(|| format!("field `{name}`: not an array"))?
        .iter()
        .enumerate()
        .map(|(k, v)| {
            v.as_f64()
                .with_context(|| format!("field `{name}[{k}]`: not a number"))
        })
        .collect()
}

fn read_trajectory(path: &Path) -> Result<TrajectoryFile> {
    let text = stragen_groups::fsio::read_to_string_bounded(path, MAX_TRAJECTORY_BYTES)?;
    let parse = || -> Result<TrajectoryFile> {
        let value: Value = serde_json::from_str(&text)?;
        let columns = field(&value, "columns", "an array of names", |v| {
            v.as_array()?
                .iter()
                .map(|c| c.as_str().map(str::to_owned))
                .collect::<Option<Vec<_>>>()
        })?;
        let rows = field(&value, "rows", "an array", Value::as_array)?
            .iter()
            .enumerate()
            .map(|(r, row)| numbers(row, &format!("rows[{r}]")))
            .collect::<Result<Vec<_>>>()?;
        let row_nodes = field(&value, "row_nodes", "an array", Value::as_array)?
            .iter()
            .enumerate()
            .map(|(k, n)| match n {
                Value::Null => Ok(None),
                n => n
                    .as_u64()
                    .and_then(|n| u32::try_from(n).ok())
                    .map(Some)
                    .with_context(|| format!("field `row_nodes[{k}]`: not a node id")),
            })
            .collect::<Result<Vec<_>>>()?;
        let times = match value.get("times") {
            None | Some(Value::Null) => None,
            Some(t) => Some(numbers(t, "times")?),
        };
        if let Some((r, row)) = rows
            .iter()
            .enumerate()
            .find(|(_, r)| r.len() != columns.len())
        {
            bail!(
                "field `rows[{r}]`: {} values for the {} columns",
                row.len(),
                columns.len()
            );
        }
        if row_nodes.len() != rows.len() {
            bail!(
                "field `row_nodes`: {} entries for {} rows",
                row_nodes.len(),
                rows.len()
            );
        }
        Ok(TrajectoryFile {
            columns,
            rows,
            row_nodes,
            times,
        })
    };
    parse().with_context(|| format!("trajectory {}", path.display()))
}

/// The name a file is shown by: its file name without its extension.
fn display_name(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

/// The actuated coordinates of each row: the hand's through its URDF, else the columns
/// named as the URDF's actuated joints.
fn coordinates(
    model: &urdf_model::Model,
    hand: bool,
    t: &TrajectoryFile,
    path: &Path,
) -> Result<Vec<Vec<f64>>> {
    let context = || format!("trajectory {}", path.display());
    let (names, rows) = if hand {
        let rows = kanguera_data::urdf_rows(&kanguera_model::Hand::kanguera(), &t.columns, &t.rows)
            .with_context(context)?;
        (rows.joints, rows.q)
    } else {
        (t.columns.clone(), t.rows.clone())
    };
    let index = model.actuated_columns(&names).with_context(context)?;
    Ok(rows
        .iter()
        .map(|row| index.iter().map(|&c| row[c]).collect())
        .collect())
}

/// The map's nodes at each 3-column subgroup of `group`, and its edges.
fn map_graph(map: &Map, path: &Path, group: &str) -> Result<Graph> {
    let gid = crate::common::parse_group(map.layout(), group)?;
    let layers: Vec<Layer> = stragen_map::export::subgroup_points(map, gid)
        .into_iter()
        .map(|(name, points)| Layer { name, points })
        .collect();
    if layers.is_empty() {
        bail!("--graph-group {group}: no subgroup of three columns (x, y, z) to draw the nodes at");
    }
    Ok(Graph {
        name: display_name(path),
        layers,
        edges: map.edges().map(|(a, b)| [a.0, b.0]).collect(),
    })
}

pub(crate) fn view(args: ViewArgs) -> Result<()> {
    let hand = args.urdf.is_none();
    let model = match &args.urdf {
        Some(path) => urdf_model::Model::from_urdf_file(path)
            .with_context(|| format!("--urdf {}", path.display()))?,
        None => {
            let text = kanguera_model::Hand::kanguera().urdf_string()?;
            urdf_model::Model::from_urdf_str(&text).context("the Kanguera hand's URDF")?
        }
    };
    let mut view = View::new(&model);
    if let Some(title) = &args.title {
        view = view.titled(title.clone());
    } else if hand {
        view = view.titled("The Kanguera hand");
    }
    if !args.tips.is_empty() {
        view = view.with_tips(&args.tips).context("--tips")?;
    }
    let map = args
        .map
        .as_ref()
        .map(|path| {
            Map::load(path)
                .with_context(|| format!("--map {}", path.display()))
                .map(|m| (m, path))
        })
        .transpose()?;
    let graph: Option<GraphId> = match &map {
        Some((map, path)) => {
            let group = args.graph_group.as_deref().unwrap_or("positions");
            Some(view.add_graph(map_graph(map, path, group)?)?)
        }
        None => None,
    };
    for path in &args.trajectories {
        let t = read_trajectory(path)?;
        let q = coordinates(&model, hand, &t, path)?;
        let mut playback = Playback::new(display_name(path), q);
        if let Some(times) = &t.times {
            playback = playback.timed(times.clone());
        }
        if let (Some(id), Some((map, map_path))) = (graph, &map) {
            let names: Vec<&str> = map
                .layout()
                .columns()
                .iter()
                .map(|c| c.name.as_str())
                .collect();
            if t.columns
                .iter()
                .map(String::as_str)
                .ne(names.iter().copied())
            {
                bail!(
                    "trajectory {}: its columns are not those of --map {} (was it planned on another map?)",
                    path.display(),
                    map_path.display()
                );
            }
            // Between nodes, the node last passed.
            let nodes = t
                .row_nodes
                .iter()
                .scan(None, |last, n| {
                    *last = n.or(*last);
                    Some(*last)
                })
                .collect();
            playback = playback.on_graph(id, nodes);
        }
        view.add_playback(playback)
            .with_context(|| format!("trajectory {}", path.display()))?;
    }
    let html = view.to_html();
    stragen_groups::fsio::write_atomic(&args.out, |w| {
        std::io::Write::write_all(w, html.as_bytes())
    })?;
    for note in view.notes() {
        errln!("note: {note}");
    }
    Ok(())
}
