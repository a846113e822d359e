//! `cargo xtask scale`: the thousand-fold scale run — 10⁶ `workspace` samples, training
//! with t_max = 3·10⁶, pruning, 100 random queries with both planners — printing a
//! table of sizes, times and peak memory.

use anyhow::{Context, Result, bail};
use kanguera_data::{DatasetParams, Mode, POSITIONS, layout};
use kanguera_model::Hand;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::Instant;
use stragen_map::{MapParams, PruneOptions, TrainingSet, prune_with_progress, train_with_progress};
use stragen_plan::{Criterion, DiffusionOptions, Method, PlanError, Planner, Query};

use crate::shared::{peak_rss_mib, percentile};

const HELP: &str = "\
cargo xtask scale [--samples L] [--p P] [--prune-draws I] [--queries Q] [--seed S]

  --samples L       workspace samples                      [1000000]
  --p P             activity percentage                    [0.22]
  --prune-draws I   Motor Babbling draws of pruning        [L]
  --queries Q       random start/target pairs planned      [100]
  --seed S          seed of the data and the map           [0]
";

pub(crate) fn run(args: &[String]) -> Result<()> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{HELP}");
        return Ok(());
    }
    if let Some(done) = crate::release::rerun_in_release("scale", args) {
        return done;
    }
    let (mut samples, mut p, mut draws, mut queries, mut seed) =
        (1_000_000u64, 0.22, None, 100usize, 0u64);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = || it.next().with_context(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--samples" => samples = value()?.parse()?,
            "--p" => p = value()?.parse()?,
            "--prune-draws" => draws = Some(value()?.parse()?),
            "--queries" => queries = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            other => bail!("unknown option `{other}`\n\n{HELP}"),
        }
    }
    let started = Instant::now();
    let hand = Hand::kanguera();
    let data = DatasetParams::new(Mode::Workspace, samples)
        .with_seed(seed)
        .check(&hand)?;
    // Every row is a pure function of the parameters and its index: made on all cores,
    // the same bytes as `data.rows()` in order.
    let mut rows = vec![0.0; samples as usize * kanguera_data::DIM];
    rows.par_chunks_mut(kanguera_data::DIM)
        .enumerate()
        .for_each(|(i, row)| data.row_into(i as u64, row));
    let generate_s = started.elapsed().as_secs_f64();
    let set = TrainingSet::new(layout(), rows)?;
    let params = MapParams::default()
        .with_p(p)
        .with_seed(seed)
        .with_iterations(draws.unwrap_or(samples))
        .check(set.layout())?;
    let t_max = params.fit(set.len())?.t_max();
    println!("training: L = {samples}, t_max = {t_max}, P = {p}");
    let t0 = Instant::now();
    let mut map = train_with_progress(&set, &params, |t| {
        if t % 500_000 == 0 {
            println!("    t = {t}");
        }
    })?;
    let train_s = t0.elapsed().as_secs_f64();
    let (trained_nodes, trained_edges) = (map.node_count(), map.edge_count());
    // Mean map size over training (the history samples t_max/500 iterations apart),
    // and so the cost of one iteration per node searched.
    let history = &map.stats().history;
    let mean_nodes =
        history.iter().map(|h| h.nodes as f64).sum::<f64>() / history.len().max(1) as f64;
    let ns_per_node = train_s * 1e9 / (t_max as f64 * mean_nodes);
    let t0 = Instant::now();
    let options = PruneOptions::default();
    let report = prune_with_progress(&mut map, &set, options, |_| {})?;
    let prune_s = t0.elapsed().as_secs_f64();

    let planner = Planner::new(map.clone())?;
    let l = set.layout().clone();
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5ca1e);
    let norm = map.normalization().clone();
    let mut physical = vec![0.0; l.dim()];
    let mut pick = |rng: &mut ChaCha8Rng| -> Result<Query> {
        let row = set.row(rng.random_range(0..set.len()));
        norm.denormalize_row(row, &mut physical);
        Ok(Query::full(&l, &physical)?)
    };
    let pairs: Vec<(Query, Query)> = (0..queries)
        .map(|_| Ok((pick(&mut rng)?, pick(&mut rng)?)))
        .collect::<Result<_>>()?;
    let methods = [
        ("diffusion", Method::Diffusion(DiffusionOptions::default())),
        (
            "optimal (positions)",
            Method::Optimal(Criterion::named(&l, POSITIONS)?),
        ),
    ];
    let mut table = Vec::new();
    for (name, method) in &methods {
        let mut times = Vec::new();
        let mut hops = Vec::new();
        let mut no_route = 0;
        for (a, b) in &pairs {
            let t0 = Instant::now();
            match planner.plan(a, b, method) {
                Ok(t) => {
                    times.push(t0.elapsed().as_secs_f64() * 1e3);
                    hops.push(t.path().hops as f64);
                }
                Err(PlanError::NoRoute { .. }) => no_route += 1,
                Err(e) => return Err(e.into()),
            }
        }
        times.sort_by(f64::total_cmp);
        hops.sort_by(f64::total_cmp);
        table.push(format!(
            "| {name} | {} | {no_route} | {:.0} | {:.2} | {:.2} |",
            times.len(),
            percentile(&hops, 0.5),
            percentile(&times, 0.5),
            percentile(&times, 0.99)
        ));
    }
    println!();
    println!(
        "| L | P | nodes trained | edges | mean nodes in training | nodes pruned | edges | components | generate s | train s | train ns per iteration and node | prune s | total s | peak memory |"
    );
    println!("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    println!(
        "| {samples} | {p} | {trained_nodes} | {trained_edges} | {mean_nodes:.0} | {} | {} | {} | {generate_s:.2} | {train_s:.2} | {ns_per_node:.2} | {prune_s:.2} | {:.2} | {} |",
        report.after_isolated.nodes,
        report.after_isolated.edges,
        report.after_isolated.components,
        started.elapsed().as_secs_f64(),
        peak_rss_mib()
    );
    println!();
    println!("| planner | planned | no route | median hops | median ms | p99 ms |");
    println!("|---|---:|---:|---:|---:|---:|");
    for row in table {
        println!("{row}");
    }
    Ok(())
}
