//! `stragen train | prune | validate | inspect`.

use crate::common::{
    ExtraArgs, Files, load_data_for, load_layout, load_more_data, load_training_set, outside_line,
    parse_group,
};
use crate::progress::bar;
use anyhow::Result;
use std::path::PathBuf;
use std::time::Instant;
use stragen_map::{
    Map, MapParams, PruneOptions, PruneReport, prune_with_progress, train_with_progress, validate,
};

/// Options of `stragen train`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct TrainArgs {
    /// Training data: CSV with a header row naming the layout's columns.
    #[arg(long)]
    data: PathBuf,
    #[command(flatten)]
    extra: ExtraArgs,
    /// Layout JSON (groups → subgroups → columns); with --map, the map's.
    #[arg(long, required_unless_present = "map")]
    layout: Option<PathBuf>,
    /// Continue this map's training on --data instead of starting a new map: its own
    /// layout, normalization, parameters and random generator; --t-max iterations
    /// [default: the map's t_max if one was given, else 3·L of --data]. Rows outside the
    /// range the map was trained on are clamped to it, with a note (--strict refuses them).
    #[arg(
        long,
        conflicts_with_all = ["layout", "zeta", "eta", "p", "epsilon_b", "alpha_f", "sigma_f", "q", "noise", "iterations", "seed", "preserve_connectivity"]
    )]
    map: Option<PathBuf>,
    /// With --map: refuse data outside the range the map was trained on instead of
    /// clamping it.
    #[arg(long, requires = "map")]
    strict: bool,
    /// Map file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// ζ, the activity group: a name or 1-based number.
    #[arg(long, default_value = "1")]
    zeta: String,
    /// η, the neighbourhood group: a name or 1-based number.
    #[arg(long, default_value = "1")]
    eta: String,
    /// P, activity percentage (0 < P < 1).
    #[arg(long, default_value_t = 0.01)]
    p: f64,
    /// ε_b, learning rate.
    #[arg(long, default_value_t = 0.2)]
    epsilon_b: f64,
    /// α_f, final learning-rate factor.
    #[arg(long, default_value_t = 0.1)]
    alpha_f: f64,
    /// σ_f, firings after which the rate stops decaying [default: 2·t_max/L].
    #[arg(long)]
    sigma_f: Option<f64>,
    /// Q, Motor Babbling candidates.
    #[arg(long, default_value_t = 10)]
    q: usize,
    /// t_max, training iterations [default: 3·L].
    #[arg(long)]
    t_max: Option<u64>,
    /// Noise added to each presented sample, normalized units.
    #[arg(long, default_value_t = 0.001)]
    noise: f64,
    /// I, pruning and validation iterations (stored for `prune` and `validate`).
    #[arg(long, default_value_t = 3000)]
    iterations: u64,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Let `prune` keep unused nodes that bridge used ones.
    #[arg(long)]
    preserve_connectivity: bool,
}

impl TrainArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--data", self.data.as_path())
            .input("--layout", self.layout.as_deref())
            .input("--map", self.map.as_deref())
            .output("-o", self.out.as_path())
    }
}

pub(crate) fn train(args: TrainArgs, quiet: bool) -> Result<()> {
    if let Some(map) = &args.map {
        return train_more(map, &args, quiet);
    }
    let layout = load_layout(args.layout.as_deref().expect("clap: --layout or --map"))?;
    let data = load_training_set(&args.data, &layout, args.extra)?;
    let constant = data.normalization().constant_columns();
    if !constant.is_empty() {
        // At most 20 names: a robot of thousands of joints has thousands of them.
        let names: Vec<&str> = constant
            .iter()
            .take(20)
            .map(|&j| layout.columns()[j].name.as_str())
            .collect();
        let more = constant.len().saturating_sub(names.len());
        errln!(
            "note: {} constant column(s) (or with a range below 1e-9 of their group's largest) are held at 0.5, without training noise: {}{}",
            constant.len(),
            names.join(", "),
            if more > 0 {
                format!(" and {more} more")
            } else {
                String::new()
            }
        );
    }
    let params = MapParams {
        zeta: parse_group(&layout, &args.zeta)?,
        eta: parse_group(&layout, &args.eta)?,
        p: args.p,
        epsilon_b: args.epsilon_b,
        alpha_f: args.alpha_f,
        sigma_f: args.sigma_f,
        q: args.q,
        t_max: args.t_max,
        noise: args.noise,
        iterations: args.iterations,
        seed: args.seed,
        preserve_connectivity: args.preserve_connectivity,
    }
    .check(&layout)?;
    let progress = bar(params.fit(data.len())?.t_max(), "iterations", quiet);
    let started = Instant::now();
    let map = train_with_progress(&data, &params, |t| progress.set_position(t))?;
    progress.finish_and_clear();
    map.save(&args.out)?;
    outln!(
        "trained on {} samples: {} nodes, {} edges, {} insertions in {:.3} s",
        data.len(),
        map.node_count(),
        map.edge_count(),
        map.stats().insertions,
        started.elapsed().as_secs_f64(),
    )?;
    crate::common::wrote(quiet, &args.out, format_args!("map, {}", map_summary(&map)))?;
    Ok(())
}

/// `train --map`: the map's training continued on `--data`.
fn train_more(path: &std::path::Path, args: &TrainArgs, quiet: bool) -> Result<()> {
    let map = Map::load(path)?;
    let data = load_more_data(&args.data, &map, args.extra, args.strict)?;
    let iterations = args
        .t_max
        .or(map.params().given().t_max)
        .unwrap_or(3 * data.len() as u64);
    let progress = bar(iterations, "iterations", quiet);
    let started = Instant::now();
    let more = stragen_map::continue_training_with_control(&map, &data, Some(iterations), |t| {
        progress.set_position(t);
        std::ops::ControlFlow::Continue(())
    })?;
    progress.finish_and_clear();
    more.save(&args.out)?;
    outln!(
        "continued on {} samples: {} → {} nodes, {} → {} edges, {} insertions in {:.3} s",
        data.len(),
        map.node_count(),
        more.node_count(),
        map.edge_count(),
        more.edge_count(),
        more.stats().insertions,
        started.elapsed().as_secs_f64(),
    )?;
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!("map, {}", map_summary(&more)),
    )?;
    Ok(())
}

/// Options of `stragen prune`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct PruneArgs {
    /// Map file to prune.
    #[arg(long)]
    map: PathBuf,
    /// The training data (CSV of the map's layout).
    #[arg(long)]
    data: PathBuf,
    #[command(flatten)]
    extra: ExtraArgs,
    /// Where to write the pruned map [default: over --map].
    #[arg(long, short = 'o')]
    out: Option<PathBuf>,
    /// Prune with data that leaves the range the map was trained on, and over --map
    /// even when more than half the nodes go.
    #[arg(long)]
    force: bool,
    /// I, Motor Babbling draws [default: the map's I, or the data's row count if larger].
    #[arg(long)]
    iterations: Option<u64>,
    /// Keep unused nodes that bridge used ones [default: the map's setting, from
    /// `train --preserve-connectivity`].
    #[arg(long, overrides_with = "no_preserve_connectivity")]
    preserve_connectivity: bool,
    /// Delete unused nodes even where they bridge used ones (the paper's rule), whatever
    /// the map's setting.
    #[arg(long, overrides_with = "preserve_connectivity")]
    no_preserve_connectivity: bool,
}

impl PruneArgs {
    /// Pruning over its own --map stays allowed (the file is replaced atomically).
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--data", self.data.as_path())
            .in_place("--map", &self.map)
            .output("-o", self.out.as_deref())
    }
}

pub(crate) fn prune(args: PruneArgs, quiet: bool) -> Result<()> {
    let mut map = Map::load(&args.map)?;
    let (data, outside) = load_data_for(&args.data, &map, args.extra)?;
    if !outside.is_empty() {
        let line = outside_line(&args.data, &map, &outside);
        if !args.force {
            anyhow::bail!(
                "{line}\nthis is not the data the map was trained on: pruning deletes the nodes it does not use; --force prunes with it anyway"
            );
        }
        errln!("warning: {line}; pruning with it (--force)");
    }
    let mut options = PruneOptions::default();
    if let Some(i) = args.iterations {
        options = options.with_iterations(i);
    }
    if args.preserve_connectivity {
        options = options.with_preserve_connectivity(true);
    } else if args.no_preserve_connectivity {
        options = options.with_preserve_connectivity(false);
    }
    let progress = bar(options.resolve(&map, data.len()).iterations, "draws", quiet);
    let report = prune_with_progress(&mut map, &data, options, |d| progress.set_position(d))?;
    progress.finish_and_clear();
    let (before, after) = (report.before.nodes, map.node_count());
    let removed = before - after;
    if args.out.is_none() && !args.force && 2 * removed > before {
        anyhow::bail!(
            "pruning would remove {removed} of the map's {before} nodes, more than half: {} is left as it was; write the pruned map elsewhere with -o, or over it with --force",
            args.map.display()
        );
    }
    let out = args.out.unwrap_or(args.map);
    map.save(&out)?;
    for line in prune_lines(&report) {
        outln!("{line}")?;
    }
    outln!(
        "removed {removed} of {before} nodes ({:.1} %) and {} of {} edges",
        100.0 * removed as f64 / before.max(1) as f64,
        report.before.edges - map.edge_count(),
        report.before.edges
    )?;
    crate::common::wrote(
        quiet,
        &out,
        format_args!("pruned map, {}", map_summary(&map)),
    )?;
    Ok(())
}

/// `n nodes, m edges`, as the `wrote` line of a map file says it.
pub(crate) fn map_summary(map: &Map) -> String {
    format!("{} nodes, {} edges", map.node_count(), map.edge_count())
}

/// `n nodes, m edges, c components`.
fn counts(g: &stragen_map::GraphCounts) -> String {
    format!(
        "{} nodes, {} edges, {} components",
        g.nodes, g.edges, g.components
    )
}

/// What a pruning did, line by line, as `stragen prune` and `stragen inspect` print it.
fn prune_lines(report: &PruneReport) -> Vec<String> {
    let options = report.options;
    vec![
        format!(
            "used: {} nodes, {} edges in {} draws",
            report.used_nodes, report.used_edges, options.iterations
        ),
        format!("before:               {}", counts(&report.before)),
        format!("unused edges deleted: {}", counts(&report.after_edges)),
        format!(
            "unused nodes deleted: {}{}",
            counts(&report.after_unused_nodes),
            if options.preserve_connectivity {
                format!(" ({} kept as bridges)", report.preserved_nodes)
            } else {
                String::new()
            }
        ),
        format!("isolated deleted:     {}", counts(&report.after_isolated)),
    ]
}

/// Options of `stragen validate`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct ValidateArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// Data to validate on (CSV of the map's layout).
    #[arg(long)]
    data: PathBuf,
    #[command(flatten)]
    extra: ExtraArgs,
    /// I, Motor Babbling draws [default: the map's].
    #[arg(long)]
    iterations: Option<u64>,
    /// Also each column's mean and largest error.
    #[arg(long)]
    columns: bool,
}

impl ValidateArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default()
            .input("--map", self.map.as_path())
            .input("--data", self.data.as_path())
    }
}

pub(crate) fn validate_cmd(args: ValidateArgs) -> Result<()> {
    let map = Map::load(&args.map)?;
    let (data, outside) = load_data_for(&args.data, &map, args.extra)?;
    if !outside.is_empty() {
        errln!(
            "note: {}; the map knows nothing there, and the errors below include those rows",
            outside_line(&args.data, &map, &outside)
        );
    }
    let iterations = args.iterations.unwrap_or(map.params().given().iterations);
    let v = validate(&map, &data, iterations)?;
    outln!(
        "validation error e = {:.6} (mean of {} draws, normalized units)",
        v.error,
        v.iterations
    )?;
    for g in &v.groups {
        outln!(
            "  {:<12} mean {:.6}, largest column error {:.4} % of range",
            g.name,
            g.mean_error,
            g.max_column_percent
        )?;
    }
    outln!(
        "largest column error: {:.4} % (`{}`)",
        v.max_column_percent,
        v.max_column
    )?;
    if let Some(robot) = map.layout().robot() {
        match stragen_robot::robot_model(map.layout(), None) {
            Ok(Some(model)) => outln!("robot: {} (the map's record; found)", model.name())?,
            Ok(None) => {}
            Err(e) => errln!(
                "warning: the map records the robot {}, which cannot be opened: {e}",
                robot.describe()
            ),
        }
    }
    // Spec section 13's "known": training on the row would insert no node.
    let known = map.known_rows_normalized(data.data());
    outln!(
        "known to the map: {} of {} rows ({:.2} %){}",
        known.known,
        known.rows,
        100.0 * known.fraction(),
        known
            .worst
            .as_ref()
            .map_or(String::new(), |(row, check)| format!(
                "; the farthest unknown, data row {}: {check}",
                row + 1
            ))
    )?;
    if args.columns {
        outln!("  column        mean % of range   largest %")?;
        for c in &v.columns {
            outln!(
                "  {:<12}  {:>15.4}   {:>9.4}",
                c.name,
                c.mean_percent,
                c.max_percent
            )?;
        }
    }
    Ok(())
}

/// Options of `stragen inspect`.
#[derive(clap::Args, Debug)]
#[command(allow_negative_numbers = true)]
pub(crate) struct InspectArgs {
    /// Map file.
    #[arg(long)]
    map: PathBuf,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

impl InspectArgs {
    pub(crate) fn files(&self) -> Files {
        Files::default().input("--map", self.map.as_path())
    }
}

pub(crate) fn inspect(args: InspectArgs) -> Result<()> {
    let map = Map::load(&args.map)?;
    let (labels, count) = map.components();
    let mut sizes = vec![0usize; count];
    for l in labels {
        sizes[l as usize] += 1;
    }
    sizes.sort_unstable_by(|a, b| b.cmp(a));
    let hist = map.degree_histogram();
    let params = map.params();
    if args.json {
        let value = stragen_map::export::summary(&map);
        outln!("{}", serde_json::to_string_pretty(&value)?)?;
        return Ok(());
    }
    let g = params.given();
    let group = |id: stragen_groups::GroupId| map.layout().group(id).name().to_owned();
    outln!(
        "{} nodes, {} edges, {} components (largest: {:?})",
        map.node_count(),
        map.edge_count(),
        count,
        &sizes[..sizes.len().min(5)]
    )?;
    outln!(
        "degree histogram (degree: nodes): {}",
        hist.iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(d, n)| format!("{d}: {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    outln!(
        "params: ζ = {}, η = {}, P = {}, ε_b = {}, α_f = {}, σ_f = {}, Q = {}, t_max = {}, noise = {}, I = {}, seed = {}, prune by default with {}",
        group(g.zeta),
        group(g.eta),
        g.p,
        g.epsilon_b,
        g.alpha_f,
        map.schedule().sigma_f(),
        g.q,
        map.schedule().t_max(),
        g.noise,
        g.iterations,
        g.seed,
        if g.preserve_connectivity {
            "preserve_connectivity"
        } else {
            "the paper's rule"
        }
    )?;
    outln!(
        "layout: {} columns in {} groups ({})",
        map.layout().dim(),
        map.layout().groups().len(),
        map.layout()
            .groups()
            .iter()
            .map(|g| format!("{} {}", g.name(), g.dim()))
            .collect::<Vec<_>>()
            .join(", ")
    )?;
    outln!(
        "training: {} iterations, {} insertions",
        map.stats().iterations,
        map.stats().insertions,
    )?;
    match map.prune_report() {
        None => outln!("pruned: no")?,
        Some(report) => {
            let a = &report.after_isolated;
            outln!(
                "pruned: yes, {} ({} draws): {} nodes and {} edges removed, {} → {} components",
                if report.options.preserve_connectivity {
                    "preserve_connectivity"
                } else {
                    "the paper's rule"
                },
                report.options.iterations,
                report.before.nodes - a.nodes,
                report.before.edges - a.edges,
                report.before.components,
                a.components
            )?;
            for line in prune_lines(report) {
                outln!("  {line}")?;
            }
        }
    }
    Ok(())
}
