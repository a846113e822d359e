//! `cargo xtask collisions`: the figures of issue 33 on the Panda (its collision meshes'
//! hulls, the matrix computed as MoveIt's setup assistant does) — the matrix's time, a
//! map of about 10⁴ nodes prepared with collisions (every node and edge checked), its
//! roadmap with and without collisions, and plan times with collisions against without,
//! in one run. Per-configuration check times are the criterion bench
//! (`cargo bench -p robot-collision`).

use crate::shared::{percentile, workspace_root};
use anyhow::{Context, Result, bail};
use std::sync::Arc;
use std::time::Instant;
use stragen_map::{MapParams, TrainingSet, train};
use stragen_plan::{Criterion, Method, PlanError, PlanOptions, Planner, Query};
use stragen_robot::collision::{CollisionCheck, CollisionOptions};

/// Rows babbled (collision-free), and the map's P: about 10⁴ nodes.
const ROWS: u64 = 40_000;
const P: f64 = 0.02;
/// Query pairs planned per method.
const PAIRS: usize = 40;

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask collisions` takes no arguments, got `{extra}`");
    }
    if let Some(done) = crate::release::rerun_in_release("collisions", args) {
        return done;
    }
    let root = workspace_root();
    let urdf = root.join(crate::shared::PANDA_URDF);
    let (source, model) = urdf_data::UrdfSource::read(&urdf)?;
    let data = urdf_data::DatasetParams::new(urdf_data::Mode::Babble { period: 400.0 }, ROWS)
        .with_tips([crate::shared::PANDA_TIP])
        .check(&model)?
        .with_source(&source);
    let layout = data.layout().clone();
    let options = CollisionOptions {
        packages: robot_collision::PackagePaths::new([root.join("fixtures/robots/packages")]),
        ..CollisionOptions::default()
    };
    let started = Instant::now();
    let check = CollisionCheck::for_layout(&layout, None, &options)?;
    let matrix_s = started.elapsed().as_secs_f64();
    println!(
        "Panda: {} pairs checked, {} allowed (computed from 10 000 samples in {matrix_s:.2} s, with the meshes' hulls read)",
        check.checker().pair_count(),
        check.checker().allowed().len()
    );
    let started = Instant::now();
    let free = urdf_data::CollisionFree::new(data, check.checker())?;
    println!(
        "collision-free babbling: {ROWS} rows kept of {} drawn in {:.2} s",
        free.drawn(),
        started.elapsed().as_secs_f64()
    );
    let rows = stragen_groups::table::RowSource::values(&free);
    let set = TrainingSet::new(layout.clone(), rows.clone())?;
    let angles = layout.group_id(urdf_data::ANGLES).context("angles")?;
    let params = MapParams::default()
        .with_p(P)
        .with_zeta(angles)
        .with_eta(angles)
        .check(&layout)?;
    let map = Arc::new(train(&set, &params)?);
    println!(
        "map: {} nodes, {} edges (P = {P}, ζ = η = angles)",
        map.node_count(),
        map.edge_count()
    );
    let plain = stragen_robot::planner_for(Arc::clone(&map), None)?;
    let started = Instant::now();
    let valid = stragen_robot::planner_for(Arc::clone(&map), None)?
        .with_validity(Arc::new(check.clone()))?;
    println!(
        "prepared with collisions (every node and map edge checked, 2 threads): {:.2} s; {}",
        started.elapsed().as_secs_f64(),
        valid.blocked().map_or(String::new(), ToString::to_string)
    );
    let criterion = Criterion::group(&layout, angles)?;
    let k = stragen_plan::DEFAULT_K;
    let started = Instant::now();
    plain.roadmap(k)?;
    let roadmap_s = started.elapsed().as_secs_f64();
    let dim = layout.dim();
    let row = |i: usize| &rows[i * dim..(i + 1) * dim];
    let n = ROWS as usize;
    let pairs: Vec<(Query, Query)> = (0..PAIRS)
        .map(|p| {
            let a = (p * 7919) % n;
            let b = (p * 104_729 + n / 2) % n;
            Ok((Query::full(&layout, row(a))?, Query::full(&layout, row(b))?))
        })
        .collect::<Result<_>>()?;
    // The first roadmap query with collisions checks the roadmap's edges.
    let started = Instant::now();
    let _ = valid.plan_with(
        &pairs[0].0,
        &pairs[0].1,
        &Method::roadmap(criterion.clone(), k),
        PlanOptions::default(),
    );
    let roadmap_valid_s = started.elapsed().as_secs_f64();
    println!(
        "roadmap (k = {k}): built in {roadmap_s:.2} s; its edges checked for collisions in {:.2} s more (the first query)",
        roadmap_valid_s
    );
    println!(
        "\n| planner | plans without collisions | median ms | p90 ms | collision-free plans | median ms | p90 ms | ratio (medians) | no collision-free route |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    );
    for (name, method) in [
        ("diffusion", Method::diffusion()),
        ("optimal (angles)", Method::optimal(criterion.clone())),
        ("roadmap (angles)", Method::roadmap(criterion.clone(), k)),
    ] {
        let time = |planner: &Planner| -> Result<(usize, usize, Vec<f64>)> {
            let (mut ok, mut no_route, mut ms) = (0, 0, Vec::new());
            for (a, b) in &pairs {
                let started = Instant::now();
                match planner.plan_with(a, b, &method, PlanOptions::default()) {
                    Ok(_) => {
                        ok += 1;
                        ms.push(started.elapsed().as_secs_f64() * 1e3);
                    }
                    Err(
                        PlanError::NoValidRoute { .. }
                        | PlanError::Blocked { .. }
                        | PlanError::NoRoute { .. },
                    ) => no_route += 1,
                    Err(e) => return Err(e.into()),
                }
            }
            ms.sort_by(f64::total_cmp);
            Ok((ok, no_route, ms))
        };
        let (ok0, _, ms0) = time(&plain)?;
        let (ok1, none1, ms1) = time(&valid)?;
        let (m0, m1) = (percentile(&ms0, 0.5), percentile(&ms1, 0.5));
        println!(
            "| {name} | {ok0} | {m0:.2} | {:.2} | {ok1} | {m1:.2} | {:.2} | {:.1}× | {none1} |",
            percentile(&ms0, 0.9),
            percentile(&ms1, 0.9),
            m1 / m0
        );
    }
    Ok(())
}
