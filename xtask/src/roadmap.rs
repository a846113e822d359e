//! `cargo xtask roadmap`: roadmap planning and shortcutting (spec section 13) measured on
//! a babbled arm from its URDF (the Franka Emika Panda) — the map's size, the roadmap's
//! build time, query times, and each plan's joint travel (normalized, as the planners
//! measure it) against the data's own geodesic (Dijkstra on the samples' dense graph)
//! and its tip travel against the straight line.

use crate::shared::{PANDA_TIP as TIP, PANDA_URDF as URDF, peak_rss_mib, percentile, travel};
use anyhow::{Context, Result, bail};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Instant;
use stragen_plan::metrics::{
    SampleGraph, largest_normalized_step, normalized_rows, normalized_travel,
};
use stragen_plan::{
    Criterion, Method, PlanError, PlanOptions, Planner, Query, Roadmap, SmoothMode,
};
use urdf_data::ANGLES;

const HELP: &str = "\
cargo xtask roadmap [--samples L] [--p P] [--period T] [--k K,K,…] [--queries Q] [--geodesics G] [--seed S]

  --samples L     babbled Panda rows                      [40000]
  --p P           activity percentage (ζ = η = angles)    [0.03]
  --period T      mean rows of one swing of a joint       [300]
  --k K,…         roadmap neighbours, each measured       [4,8,12,16,24]
  --queries Q     random pairs of samples planned          [100]
  --geodesics G   of those, compared with the data's own geodesic [20]
  --seed S        seed of the data, the map and the pairs  [0]
";

pub(crate) fn run(args: &[String]) -> Result<()> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{HELP}");
        return Ok(());
    }
    if let Some(done) = crate::release::rerun_in_release("roadmap", args) {
        return done;
    }
    let (mut samples, mut p, mut period, mut queries, mut geodesics, mut seed) =
        (40_000u64, 0.03, 300.0, 100usize, 20usize, 0u64);
    let mut ks = vec![4usize, 8, 12, 16, 24];
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = || it.next().with_context(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--samples" => samples = value()?.parse()?,
            "--p" => p = value()?.parse()?,
            "--period" => period = value()?.parse()?,
            "--k" => {
                ks = value()?
                    .split(',')
                    .map(|k| k.trim().parse().context("--k: numbers"))
                    .collect::<Result<_>>()?
            }
            "--queries" => queries = value()?.parse()?,
            "--geodesics" => geodesics = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            other => bail!("unknown option `{other}`\n\n{HELP}"),
        }
    }
    let t0 = Instant::now();
    let crate::shared::BabbledArm {
        layout,
        rows,
        angles,
        trained,
        map,
    } = crate::shared::babbled_arm(URDF, TIP, (samples, period), p, seed)?;
    println!(
        "Panda babble: {samples} rows (period {period}), P = {p}: trained {trained} nodes, pruned to {} nodes / {} edges; generated, trained and pruned in {:.1} s; threshold distance {:.4} (normalized)",
        map.node_count(),
        map.edge_count(),
        t0.elapsed().as_secs_f64(),
        map.threshold_distances()[0]
    );
    segment_tests(&map, ks.iter().copied().max().unwrap_or(8));
    let t0 = Instant::now();
    let normalized = normalized_rows(&map, &rows);
    let graph = SampleGraph::new(
        &normalized,
        layout.group(angles).range(),
        10,
        map.threshold_distances()[0],
    );
    println!(
        "the samples' graph (10 nearest and all within the threshold distance) on the normalized angles: {:.1} s",
        t0.elapsed().as_secs_f64()
    );

    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x20ad);
    let pairs: Vec<(usize, usize)> = (0..queries)
        .map(|_| {
            (
                rng.random_range(0..rows.len()),
                rng.random_range(0..rows.len()),
            )
        })
        .collect();
    let query = |i: usize| Query::full(&layout, &rows[i]);
    let references: Vec<Option<f64>> = pairs
        .iter()
        .take(geodesics)
        .map(|&(a, b)| {
            let (_, length) = graph.path(a, b)?;
            Some(length)
        })
        .collect();
    // The straight line between the two samples, on the normalized angles: a lower bound.
    let straight: Vec<f64> = pairs
        .iter()
        .take(geodesics)
        .map(|&(a, b)| normalized_travel(&map, &[rows[a].clone(), rows[b].clone()], angles))
        .collect();
    let mut lower: Vec<f64> = straight
        .iter()
        .zip(&references)
        .filter_map(|(s, g)| g.map(|g| s / g))
        .collect();
    lower.sort_by(f64::total_cmp);
    println!(
        "the data's geodesic against the straight line: straight / geodesic median {:.3}, least {:.3}",
        percentile(&lower, 0.5),
        lower.first().copied().unwrap_or(f64::NAN)
    );
    let criterion = Criterion::named(&layout, ANGLES)?;
    println!();
    println!(
        "| planner | build s | planned | no route | with map edges | median rows | median ms | p90 ms | median joint travel / geodesic | worst | median tip travel / straight | largest step / threshold | same, plans on known hops only | unknown length median / worst | points 16× finer beyond the threshold, worst ratio | median duration s, rest to rest (1 rad/s, 5 rad/s²) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    // (name, method, shortcut, smooth, build seconds)
    let mut runs: Vec<(String, Method, bool, Option<SmoothMode>, f64)> = vec![
        (
            "diffusion".to_owned(),
            Method::diffusion(),
            false,
            None,
            0.0,
        ),
        (
            "diffusion + shortcut".to_owned(),
            Method::diffusion(),
            true,
            None,
            0.0,
        ),
    ];
    for &k in &ks {
        let t0 = Instant::now();
        let r = Roadmap::build(&map, k)?;
        let build = t0.elapsed().as_secs_f64();
        println!(
            "roadmap k = {k}: {} candidate edges, {} kept, {} components, built in {build:.2} s",
            r.candidate_count(),
            r.edge_count(),
            r.component_count()
        );
        for (short, smooth) in [
            (false, None),
            (true, None),
            (true, Some(SmoothMode::Corners)),
            (true, Some(SmoothMode::Length)),
        ] {
            let name = format!(
                "roadmap k = {k}{}{}",
                if short { " + shortcut" } else { "" },
                smooth.map_or(String::new(), |m| format!(" + smooth {}", m.name()))
            );
            runs.push((
                name,
                Method::roadmap(criterion.clone(), k),
                short,
                smooth,
                build,
            ));
        }
    }
    let threshold = map.threshold_distances()[0];
    let joints: Vec<usize> = layout.group(angles).range().collect();
    let limits = vec![
        stragen_plan::JointLimit {
            velocity: 1.0,
            acceleration: 5.0,
        };
        joints.len()
    ];
    for (name, method, short, smooth, build) in &runs {
        let planner = match method {
            Method::Roadmap(o) => Planner::with_roadmap(map.clone(), Roadmap::build(&map, o.k)?)?,
            _ => Planner::new(map.clone())?,
        };
        let options = PlanOptions {
            shortcut: *short,
            smooth: *smooth,
            strict: false,
            ..PlanOptions::default()
        };
        let (mut times, mut lens, mut ratios, mut tips, mut steps) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), 0.0f64);
        let (mut no_route, mut with_map_edges, mut known_steps) = (0, 0, 0.0f64);
        let (mut unknown, mut beyond, mut points, mut worst_ratio) = (Vec::new(), 0, 0, 0.0f64);
        let mut durations = Vec::new();
        for (q, &(a, b)) in pairs.iter().enumerate() {
            let (from, to) = (query(a)?, query(b)?);
            let t0 = Instant::now();
            let mut t = match planner.plan_with(&from, &to, method, options) {
                Ok(t) => t,
                Err(PlanError::NoRoute { .. }) => {
                    no_route += 1;
                    continue;
                }
                Err(e) => return Err(e.into()),
            };
            times.push(t0.elapsed().as_secs_f64() * 1e3);
            lens.push(t.rows().len() as f64);
            // Timing sets the row times only: the rows measured below stay as planned.
            let profile = t.time_by_limits(&joints, &limits)?;
            durations.push(profile.timing.row_times.last().copied().unwrap_or(0.0));
            let f = travel(&map, t.rows());
            if let Some(&Some(g)) = references.get(q)
                && g > 0.0
            {
                ratios.push(normalized_travel(&map, t.rows(), angles) / g);
            }
            if f.tip_displacement > 1e-3 {
                tips.push(f.tip / f.tip_displacement);
            }
            let mut path = t.path().clone();
            path.measure_unknown(&map);
            unknown.push(path.unknown.as_ref().map_or(0.0, |u| u.length));
            let (b, n, w) = finer(&map, t.rows(), 16)?;
            (beyond, points, worst_ratio) = (beyond + b, points + n, worst_ratio.max(w));
            let largest = largest_normalized_step(&map, t.rows(), angles) / threshold;
            steps = steps.max(largest);
            if t.path().map_edges() > 0 {
                with_map_edges += 1;
            } else {
                known_steps = known_steps.max(largest);
            }
        }
        for v in [
            &mut times,
            &mut lens,
            &mut ratios,
            &mut tips,
            &mut unknown,
            &mut durations,
        ] {
            v.sort_by(f64::total_cmp);
        }
        println!(
            "| {name} | {} | {} | {no_route} | {with_map_edges} | {:.0} | {:.3} | {:.3} | {:.3} | {:.3} | {:.1} | {:.3} | {:.3} | {:.3} / {:.3} | {:.2} %, {:.3} | {:.2} |",
            if *build > 0.0 {
                format!("{build:.2}")
            } else {
                "–".to_owned()
            },
            times.len(),
            percentile(&lens, 0.5),
            percentile(&times, 0.5),
            percentile(&times, 0.9),
            percentile(&ratios, 0.5),
            ratios.last().copied().unwrap_or(f64::NAN),
            percentile(&tips, 0.5),
            steps,
            known_steps,
            percentile(&unknown, 0.5),
            unknown.last().copied().unwrap_or(f64::NAN),
            100.0 * beyond as f64 / points.max(1) as f64,
            worst_ratio,
            percentile(&durations, 0.5)
        );
    }
    println!("peak memory {}", peak_rss_mib());
    Ok(())
}

/// The segments a roadmap tests (every node to its `k` nearest on η), decided exactly and
/// at samples half a threshold apart, in one run: how many each calls known, and time.
fn segment_tests(map: &stragen_map::Map, k: usize) {
    use stragen_map::NodeId;
    let eta = map.eta_columns();
    let mut pairs = Vec::new();
    for n in map.node_ids() {
        for (m, _) in map.k_nearest(&map.weight(n)[eta.clone()], k + 1) {
            if n != m {
                pairs.push((n.min(m), n.max(m)));
            }
        }
    }
    pairs.sort_unstable();
    pairs.dedup();
    let mut known = map.known();
    let seg = |n: NodeId| map.weight(n);
    let t0 = Instant::now();
    let sampled: Vec<bool> = pairs
        .iter()
        .map(|&(a, b)| known.segment_sampled(seg(a), seg(b)))
        .collect();
    let t_sampled = t0.elapsed().as_secs_f64();
    let t0 = Instant::now();
    let covers: Vec<stragen_map::SegmentCover> = pairs
        .iter()
        .map(|&(a, b)| known.cover_normalized(seg(a), seg(b), true))
        .collect();
    let t_exact = t0.elapsed().as_secs_f64();
    let exact = covers.iter().filter(|c| c.is_known()).count();
    let missed = covers
        .iter()
        .zip(&sampled)
        .filter(|(c, s)| **s && !c.is_known())
        .count();
    let mut worst: Vec<f64> = pairs
        .iter()
        .zip(covers.iter().zip(&sampled))
        .filter(|(_, (c, s))| **s && !c.is_known())
        .map(|(&(a, b), _)| known.cover_normalized(seg(a), seg(b), false).worst)
        .collect();
    worst.sort_by(f64::total_cmp);
    println!(
        "segments to the {k} nearest ({} pairs, one thread): known at samples {} in {:.3} s; known exactly {} in {:.3} s ({:.2}x the time); {} known at samples leave the known set between them (worst {:.3} thresholds)",
        pairs.len(),
        sampled.iter().filter(|s| **s).count(),
        t_sampled,
        exact,
        t_exact,
        t_exact / t_sampled,
        missed,
        worst.last().copied().unwrap_or(0.0)
    );
}

/// Points `per` times finer than `rows` (each segment between consecutive rows cut into
/// `per` steps, its inner points) tested against the map's known set: (beyond the
/// threshold, tested, the worst distance-to-threshold ratio).
fn finer(map: &stragen_map::Map, rows: &[Vec<f64>], per: usize) -> Result<(usize, usize, f64)> {
    let mut known = map.known();
    let (mut beyond, mut tested, mut worst) = (0, 0, 0.0f64);
    let mut x = vec![0.0; map.layout().dim()];
    for w in rows.windows(2) {
        for i in 1..per {
            let t = i as f64 / per as f64;
            for ((o, a), b) in x.iter_mut().zip(&w[0]).zip(&w[1]) {
                *o = a + t * (b - a);
            }
            let check = known.check(&x)?;
            tested += 1;
            if !check.known {
                beyond += 1;
            }
            worst = worst.max(check.distance / check.threshold);
        }
    }
    Ok((beyond, tested, worst))
}
