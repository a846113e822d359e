//! Stage 6: a second robot, written by others — the Franka Emika Panda
//! (`fixtures/robots/panda/panda.urdf`): babbled from its URDF, trained, pruned,
//! validated, planned on, plotted. The same code serves any URDF.

use super::Options;
use crate::ci::workspace_root;
use anyhow::Result;
use std::fmt::Write;
use stragen_groups::table::layout_path_for;
use stragen_map::{Map, MapParams, TrainingSet};
use stragen_plan::{Criterion, DiffusionOptions, Method, Planner, Query, Trajectory};
use urdf_model::{ANGLES, DatasetParams, Mode, Model, POSITIONS};

/// The robot's URDF, inside the workspace.
pub(crate) const URDF: &str = "fixtures/robots/panda/panda.urdf";
/// The link whose origin is the positions group.
pub(crate) const TIP: &str = "panda_hand_tcp";
/// P for the angles group (8 columns).
const P: f64 = 0.05;
/// Mean rows of one swing of a joint.
const PERIOD: f64 = 300.0;

/// Figures of one planned trajectory, in physical units.
pub(crate) struct Travel {
    /// Σ‖Δq‖ over the rows, rad (the arm's seven joints and the finger's metres
    /// together, as the angles group measures them).
    pub(crate) angles: f64,
    /// Σ‖Δp‖ of the tip, m.
    pub(crate) tip: f64,
    /// ‖p_last − p_first‖, m.
    pub(crate) tip_displacement: f64,
    /// The largest ‖Δq‖ of one step.
    pub(crate) largest_step: f64,
}

/// Travel figures of `t` (positions in the first three columns, angles next).
pub(crate) fn travel(map: &Map, t: &Trajectory) -> Travel {
    let layout = map.layout();
    let angles = layout
        .group(layout.group_id(ANGLES).expect("angles"))
        .range();
    let tip = layout
        .group(layout.group_id(POSITIONS).expect("positions"))
        .range();
    let norm = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt()
    };
    let steps: Vec<f64> = t
        .rows
        .windows(2)
        .map(|w| norm(&w[0][angles.clone()], &w[1][angles.clone()]))
        .collect();
    let first = &t.rows[0];
    let last = t.rows.last().expect("a trajectory has rows");
    Travel {
        angles: steps.iter().sum(),
        tip: t
            .rows
            .windows(2)
            .map(|w| norm(&w[0][tip.clone()], &w[1][tip.clone()]))
            .sum(),
        tip_displacement: norm(&first[tip.clone()], &last[tip.clone()]),
        largest_step: steps.iter().cloned().fold(0.0, f64::max),
    }
}

pub(crate) fn run(options: &Options) -> Result<String> {
    let urdf = workspace_root().join(URDF);
    let model = Model::from_urdf_file(&urdf)?;
    let samples = if options.small { 600 } else { 4000 };
    let data = DatasetParams::new(Mode::Babble { period: PERIOD }, samples)
        .with_tips([TIP])
        .check(&model)?;
    let dir = options.out.join("panda");
    std::fs::create_dir_all(&dir)?;
    let csv = dir.join("panda.csv");
    data.write_csv(&csv, &layout_path_for(&csv), |_| {})?;
    let layout = data.layout().clone();
    let rows = data.rows();
    let set = TrainingSet::new(layout.clone(), rows.concat())?;
    let angles = layout.group_id(ANGLES).expect("angles group");
    let mut params = MapParams::default()
        .with_p(P)
        .with_preserve_connectivity(true)
        .with_zeta(angles)
        .with_eta(angles);
    if options.small {
        params = params.with_iterations(500);
    }
    let checked = params.check(&layout)?;
    let mut map = stragen_map::train(&set, &checked)?;
    let (trained_nodes, trained_edges) = (map.node_count(), map.edge_count());
    let prune_options = stragen_map::PruneOptions::default();
    stragen_map::prune(&mut map, &set, prune_options)?;
    let validation = stragen_map::validate(&map, &set, checked.given().iterations)?;
    let report = map.prune_report().expect("pruned").clone();
    let map_path = dir.join("panda.stragen");
    map.save(&map_path)?;
    println!(
        "    panda: {} rows, trained {trained_nodes} nodes, pruned to {}, e = {:.6}",
        samples,
        map.node_count(),
        validation.error
    );

    // From the first babbled state to the one half-way through the data.
    let from = Query::full(&layout, &rows[0])?;
    let to = Query::full(&layout, &rows[rows.len() / 2])?;
    let planner = Planner::new(&map)?;
    let mut table = String::from(
        "| planner | rows | hops | joint travel (rad) | tip travel (m) | tip displacement (m) | largest joint step (rad) |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    let mut planned = Vec::new();
    for (name, method) in [
        ("diffusion", Method::Diffusion(DiffusionOptions::default())),
        (
            "optimal",
            Method::Optimal(Criterion::named(&layout, ANGLES)?),
        ),
    ] {
        let mut t = planner.plan(&from, &to, &method)?;
        t.time_by_max_speed(&map, angles, 1.0)?;
        t.write_csv(dir.join(format!("panda-{name}.csv")))?;
        t.write_json(dir.join(format!("panda-{name}.json")))?;
        let f = travel(&map, &t);
        writeln!(
            table,
            "| {} | {} | {} | {:.3} | {:.3} | {:.3} | {:.3} |",
            t.path.planner,
            t.rows.len(),
            t.path.hops,
            f.angles,
            f.tip,
            f.tip_displacement,
            f.largest_step
        )?;
        planned.push(t);
    }
    let plots = super::plots::robot(options, &map, &planned, &dir)?;
    let same = if planned[0].path.nodes == planned[1].path.nodes {
        format!(
            "The two planners return the same path: the pruned map is {} ({} edges on {} nodes), \
             so one path joins any two nodes. ",
            if map.edge_count() + 1 == map.node_count() {
                "a tree"
            } else {
                "nearly a tree"
            },
            map.edge_count(),
            map.node_count()
        )
    } else {
        String::new()
    };
    let validation_angles = validation
        .groups
        .iter()
        .find(|g| g.name == ANGLES)
        .map_or(f64::NAN, |g| g.max_column_percent);
    Ok(format!(
        "The Franka Emika Panda (`{URDF}`, Apache-2.0, from the `example-robot-data` package): \
         7 arm joints and a prismatic finger pair (one finger a `<mimic>`), 8 actuated \
         coordinates. The data set is `stragen generate --urdf {URDF} --tip {TIP} --mode babble \
         -n {samples} --period {PERIOD}`: every joint swings smoothly inside its limits, the \
         joints drifting in and out of step. A redundant arm's tip position does not determine \
         its joint angles, so ζ = η = angles here; P = {} %, preserve_connectivity, every \
         other parameter the paper's.\n\n\
         | rows | nodes after training | edges | nodes after pruning | edges | components | e | largest joint error |\n\
         |---:|---:|---:|---:|---:|---:|---:|---:|\n\
         | {samples} | {trained_nodes} | {trained_edges} | {} | {} | {} | {:.6} | {:.3} % |\n\n\
         From the first babbled state to the one half-way through the data \
         (`panda/panda-<planner>.csv|json`, timed at 1 rad/s):\n\n{table}\n\
         {same}Both follow the pruned graph, which keeps the edges babbling used: the plan \
         retraces the babbled motion ({:.1} m of tip travel for a {:.2} m displacement) instead of \
         taking a short way. Roadmap planning and shortcutting (spec section 13) are what \
         shorten it.\n\n{plots}\n",
        P * 100.0,
        report.after_isolated.nodes,
        report.after_isolated.edges,
        report.after_isolated.components,
        validation.error,
        validation_angles,
        travel(&map, &planned[0]).tip,
        travel(&map, &planned[0]).tip_displacement,
    ))
}
