//! Stage 6: a second robot, written by others — the Franka Emika Panda
//! (`fixtures/robots/panda/panda.urdf`): babbled from its URDF, trained, pruned,
//! validated, planned on, plotted. The same code serves any URDF.

use super::Options;
use crate::shared::{PANDA_TIP as TIP, PANDA_URDF as URDF, travel, workspace_root};
use anyhow::Result;
use std::fmt::Write;
use stragen_groups::table::layout_path_for;
use stragen_map::{MapParams, TrainingSet};
use stragen_plan::metrics::{self, largest_normalized_step, normalized_rows, normalized_travel};
use stragen_plan::{
    Criterion, DEFAULT_K, DiffusionOptions, Method, PlanOptions, Query, SmoothMode,
};
use urdf_data::{ANGLES, DatasetParams, Mode};

/// P for the angles group (8 columns).
const P: f64 = 0.05;
/// Mean rows of one swing of a joint.
const PERIOD: f64 = 300.0;

pub(crate) fn run(options: &Options, viewed: &mut Vec<super::viewer::Viewed>) -> Result<String> {
    let urdf = workspace_root().join(URDF);
    let (source, model) = urdf_data::UrdfSource::read(&urdf)?;
    let samples = if options.small { 600 } else { 4000 };
    let data = DatasetParams::new(Mode::Babble { period: PERIOD }, samples)
        .with_tips([TIP])
        .check(&model)?
        .with_source(&source);
    let dir = options.out.join("panda");
    std::fs::create_dir_all(&dir)?;
    let csv = dir.join("panda.csv");
    data.write_csv(&csv, &layout_path_for(&csv), |_| {})?;
    let layout = data.layout().clone();
    let rows: Vec<Vec<f64>> = data.rows().collect();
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
    // With the Panda the map records: every row a state of the arm.
    let planner = stragen_robot::planner_for(map.clone(), None)?;
    let mut planned = Vec::new();
    let criterion = Criterion::named(&layout, ANGLES)?;
    let plans = [
        (
            "diffusion",
            Method::Diffusion(DiffusionOptions::default()),
            false,
            None,
        ),
        (
            "diffusion-shortcut",
            Method::Diffusion(DiffusionOptions::default()),
            true,
            None,
        ),
        ("optimal", Method::Optimal(criterion.clone()), false, None),
        (
            "roadmap",
            Method::roadmap(criterion.clone(), DEFAULT_K),
            false,
            None,
        ),
        (
            "roadmap-shortcut",
            Method::roadmap(criterion.clone(), DEFAULT_K),
            true,
            None,
        ),
        (
            "roadmap-shortcut-smooth",
            Method::roadmap(criterion, DEFAULT_K),
            true,
            Some(SmoothMode::Corners),
        ),
    ];
    // Every line of the table: (what, its rows, its hops); written once the references
    // (the straight line, the data's geodesic) are known, each plan beside them.
    let mut lines: Vec<(String, Vec<Vec<f64>>, String)> = Vec::new();
    for (name, method, shortcut, smooth) in plans {
        let options = PlanOptions {
            shortcut,
            smooth,
            ..PlanOptions::default()
        };
        let mut t = planner.plan_with(&from, &to, &method, options)?;
        t.time_by_max_speed(&map, angles, 1.0)?;
        t.write_csv(dir.join(format!("panda-{name}.csv")))?;
        t.write_json(dir.join(format!("panda-{name}.json")))?;
        lines.push((
            match t.smoothing() {
                Some(sm) => format!("{} + smooth {}", t.path().planner, sm.mode.name()),
                None => t.path().planner.clone(),
            },
            t.rows().to_vec(),
            t.path().hops.to_string(),
        ));
        viewed.push(super::viewer::Viewed {
            robot: super::viewer::Robot::Urdf(urdf.clone()),
            name: format!("panda-{name}"),
            map: map_path.clone(),
            trajectory: t.clone(),
        });
        planned.push(t);
    }
    // The references: the straight line between the plan's ends, and the data's own
    // geodesic between the two babbled states the queries give.
    let ends = [
        planned[0].rows()[0].clone(),
        planned[0].rows().last().expect("rows").clone(),
    ];
    lines.push((
        "straight line (not known to the map)".to_owned(),
        ends.to_vec(),
        "–".to_owned(),
    ));
    let angle_columns = layout.group(angles).range();
    let (path, _) = metrics::SampleGraph::new(
        &normalized_rows(&map, &rows),
        angle_columns,
        10,
        map.threshold_distances()[0],
    )
    .path(0, rows.len() / 2)
    .ok_or_else(|| anyhow::anyhow!("the samples' graph does not join the queries"))?;
    let through: Vec<Vec<f64>> = path.iter().map(|&i| rows[i].clone()).collect();
    lines.push((
        "the data's geodesic (Dijkstra on the samples' graph: 10 nearest and all within the threshold distance)".to_owned(),
        through,
        "–".to_owned(),
    ));
    let straight = normalized_travel(&map, &lines[lines.len() - 2].1, angles);
    let geodesic = normalized_travel(&map, &lines[lines.len() - 1].1, angles);
    let mut table = String::from(
        "| planner | rows | hops | joint travel (normalized) | ÷ straight line | ÷ the data's geodesic | joint travel (rad, m) | tip travel (m) | tip displacement (m) | largest joint step (normalized) |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (name, rows, hops) in &lines {
        let f = travel(&map, rows);
        let normalized = normalized_travel(&map, rows, angles);
        writeln!(
            table,
            "| {name} | {} | {hops} | {normalized:.3} | {:.2}× | {:.2}× | {:.3} | {:.3} | {:.3} | {:.4} |",
            rows.len(),
            normalized / straight,
            normalized / geodesic,
            f.angles,
            f.tip,
            f.tip_displacement,
            largest_normalized_step(&map, rows, angles)
        )?;
    }
    let ratios: Vec<f64> = lines[..lines.len() - 2]
        .iter()
        .map(|(_, rows, _)| normalized_travel(&map, rows, angles) / straight)
        .collect();
    let why = format!(
        "**Why every plan is {:.1}–{:.1}× the straight line.** The straight line between the two \
         states ({straight:.3} normalized, {:.2} rad and m) passes through states the data never \
         visited: the map does not know them, so no planner on it may take that way. The \
         data's geodesic — the shortest way through the babbled states themselves — is \
         {:.0}× the straight line: babbling reached the second state only after a long walk \
         through the others, and that walk is the only motion the map knows between them. \
         A plan cannot be much shorter than the geodesic without leaving the known states; \
         ours are {:.2}–{:.2}× it.\n\n",
        ratios.iter().copied().fold(f64::INFINITY, f64::min),
        ratios.iter().copied().fold(0.0, f64::max),
        travel(&map, &lines[lines.len() - 2].1).angles,
        geodesic / straight,
        ratios
            .iter()
            .map(|r| r * straight / geodesic)
            .fold(f64::INFINITY, f64::min),
        ratios
            .iter()
            .map(|r| r * straight / geodesic)
            .fold(0.0, f64::max),
    );
    let threshold = map.threshold_distances()[0];
    let shown = [planned[0].clone(), planned[1].clone(), planned[4].clone()];
    let plots = super::plots::robot(options, &map, &shown, &dir)?;
    let same = if planned[0].path().nodes == planned[2].path().nodes {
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
         {why}{same}The paper's planners follow the pruned graph, which keeps the edges babbling \
         used: the plan retraces the babbled motion ({:.1} m of tip travel for a {:.2} m \
         displacement). The roadmap (spec section 13: each node joined to its {DEFAULT_K} \
         nearest on the angles where the straight segment is known to the map) with \
         shortcutting travels {:.3} in the normalized joint angles the planners measure, {:.2}× \
         the data's own geodesic ({:.3}), every row known to the map. Rows on its known \
         segments are sampled at most half the map's threshold distance ({:.4}) apart; its \
         {} data hops (the map's own edges, where no known segment joins) are single steps, \
         {:.3} of its travel outside the known set (the largest step between rows: {:.4}). \
         Smoothed as well (`--smooth corners`: its corners dropped or slid inside the known \
         set, never more of them; `panda/panda-roadmap-shortcut-smooth.csv`), it travels \
         {:.3}, {:.1} % less, through {} via rows, with the same motion outside the known set \
         ({:.3}).\n\n{plots}\n",
        P * 100.0,
        report.after_isolated.nodes,
        report.after_isolated.edges,
        report.after_isolated.components,
        validation.error,
        validation_angles,
        travel(&map, planned[0].rows()).tip,
        travel(&map, planned[0].rows()).tip_displacement,
        normalized_travel(&map, planned[4].rows(), angles),
        normalized_travel(&map, planned[4].rows(), angles) / geodesic,
        geodesic,
        threshold / 2.0,
        planned[4].path().map_edges(),
        planned[4].path().unknown.as_ref().map_or(0.0, |u| u.length),
        largest_normalized_step(&map, planned[4].rows(), angles),
        normalized_travel(&map, planned[5].rows(), angles),
        100.0
            * (1.0
                - normalized_travel(&map, planned[5].rows(), angles)
                    / normalized_travel(&map, planned[4].rows(), angles)),
        planned[5].smoothing().map_or(0, |s| s.vias),
        planned[5].path().unknown.as_ref().map_or(0.0, |u| u.length),
    ))
}
