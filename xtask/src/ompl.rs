//! `cargo xtask ompl`: STRAGEN's roadmap planner against OMPL (its Python wheel, pinned in
//! the oracle venv) on the same problem (issue 29, part 5): two babbled arms from their
//! URDFs (the Panda, the UR5), ζ = η = the joint angles, maps pruned with
//! `preserve_connectivity`, seeded pairs of data rows. OMPL's validity test is the spec's
//! known-state test (within the threshold of the nearest node, normalized angles) and its
//! metric the same normalized distance; `xtask/oracles/ompl_bench.py` runs PRM* (sampling
//! from the map's nodes) and RRTConnect, and every path, ours and OMPL's, is measured here
//! with the exact segment test: its length on the normalized angles and its length outside
//! the known set.

use crate::shared::{percentile, workspace_root};
use anyhow::{Context, Result, bail};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};
use std::time::Instant;
use stragen_map::Map;
use stragen_plan::metrics::{SampleGraph, normalized_rows};
use stragen_plan::{Criterion, Method, PlanOptions, Planner, Query, SmoothMode};
use urdf_data::ANGLES;

const HELP: &str = "\
cargo xtask ompl [--pairs N] [--budget S] [--samples L] [--seed S] [--tolerance R]

  --pairs N     seeded pairs of data rows per arm (half far, half near) [30]
  --budget S    OMPL's time per pair and planner, seconds    [1]
  --samples L   babbled rows per arm                          [4000]
  --seed S      seed of the data, the maps and the pairs      [0]
  --tolerance R multiples of the threshold that count as known, for both [1]
";

/// The arms: (name, URDF, tip, P).
const ARMS: [(&str, &str, &str, f64); 2] = [
    (
        "UR5 (6 joints)",
        "fixtures/robots/ur5/ur5_robot.urdf",
        "tool0",
        0.01,
    ),
    (
        "Panda (7 joints + finger)",
        crate::shared::PANDA_URDF,
        crate::shared::PANDA_TIP,
        0.03,
    ),
];

pub(crate) fn run(args: &[String]) -> Result<()> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{HELP}");
        return Ok(());
    }
    if let Some(done) = crate::release::rerun_in_release("ompl", args) {
        return done;
    }
    let (mut pairs, mut budget, mut samples, mut seed) = (30usize, 1.0f64, 4000u64, 0u64);
    let mut tolerance = 1.0f64;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let mut value = || it.next().with_context(|| format!("{arg} needs a value"));
        match arg.as_str() {
            "--pairs" => pairs = value()?.parse()?,
            "--budget" => budget = value()?.parse()?,
            "--samples" => samples = value()?.parse()?,
            "--seed" => seed = value()?.parse()?,
            "--tolerance" => tolerance = value()?.parse()?,
            other => bail!("unknown option `{other}`\n\n{HELP}"),
        }
    }
    let python = crate::venv::python()?;
    for (name, urdf, tip, p) in ARMS {
        arm(
            &python,
            name,
            urdf,
            tip,
            p,
            (samples, pairs, budget, seed, tolerance),
        )?;
    }
    Ok(())
}

/// One arm: its map, our plans, OMPL's, and the table.
fn arm(
    python: &std::path::Path,
    name: &str,
    urdf: &str,
    tip: &str,
    p: f64,
    (samples, pairs, budget, seed, tolerance): (u64, usize, f64, u64, f64),
) -> Result<()> {
    let crate::shared::BabbledArm {
        layout,
        rows,
        angles,
        map,
        ..
    } = crate::shared::babbled_arm(urdf, tip, (samples, 300.0), p, seed)?;
    let thresholds: Vec<f64> = map
        .threshold_distances()
        .into_iter()
        .map(|t| t * tolerance)
        .collect();
    let threshold = thresholds.iter().copied().fold(f64::INFINITY, f64::min);
    let range = layout.group(angles).range();
    // The subgroups of ζ, as column ranges within the angles.
    let subgroups: Vec<(usize, usize)> = layout
        .group(angles)
        .subgroups()
        .iter()
        .map(|s| (s.range().start - range.start, s.range().end - range.start))
        .collect();
    println!(
        "{name}: {samples} babbled rows, P = {p}: {} nodes, {} edges (pruned, preserve_connectivity); {} angles in {} subgroup(s), thresholds {:?} (normalized)",
        map.node_count(),
        map.edge_count(),
        range.len(),
        subgroups.len(),
        thresholds
            .iter()
            .map(|t| (t * 1e4).round() / 1e4)
            .collect::<Vec<_>>()
    );
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x0e1);
    // Half the pairs far (two rows drawn anywhere), half near (a row and one 10 to 200
    // rows later in the babbling: a short stretch of the motion the map learnt).
    let chosen: Vec<(usize, usize)> = (0..pairs)
        .map(|k| {
            let a = rng.random_range(0..rows.len());
            let b = if k % 2 == 0 {
                rng.random_range(0..rows.len())
            } else {
                (a + rng.random_range(10..=200)).min(rows.len() - 1)
            };
            (a, b)
        })
        .collect();
    // Ours: the roadmap (k = 24) with shortcutting, on the angles; then also smoothed.
    let planner = Planner::new(map.clone())?;
    let method = Method::roadmap(Criterion::named(&layout, ANGLES)?, stragen_plan::DEFAULT_K)
        .with_tolerance(tolerance)?;
    let t0 = Instant::now();
    planner.roadmap_with_tolerance(stragen_plan::DEFAULT_K, tolerance)?;
    let build = t0.elapsed().as_secs_f64();
    // Per variant (shortcut; + smooth corners; + smooth length, ours below), per pair:
    // ((length, outside), ms).
    let mut variants: Vec<Vec<((f64, f64), f64)>> = Vec::new();
    for smooth in [None, Some(SmoothMode::Corners), Some(SmoothMode::Length)] {
        let options = PlanOptions {
            shortcut: true,
            smooth,
            ..PlanOptions::default()
        };
        let mut ours = Vec::new();
        for &(a, b) in &chosen {
            let (from, to) = (
                Query::full(&layout, &rows[a])?,
                Query::full(&layout, &rows[b])?,
            );
            let t0 = Instant::now();
            let t = planner.plan_with(&from, &to, &method, options)?;
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            let angles_rows: Vec<Vec<f64>> = normalized_rows(&map, t.rows())
                .into_iter()
                .map(|r| r[range.clone()].to_vec())
                .collect();
            ours.push((measure(&map, &angles_rows, tolerance), ms));
        }
        variants.push(ours);
    }
    let shortcut_lengths: Vec<f64> = variants[0].iter().map(|o| o.0.0).collect();
    let ours = variants.pop().expect("the variant smoothed for length");
    // The samples' geodesic through the known set (part 6): each row joined to its 10
    // nearest and every row within the threshold where the straight segment is known.
    let normalized = normalized_rows(&map, &rows);
    let t0 = Instant::now();
    let samples_graph = SampleGraph::new(&normalized, range.clone(), 10, threshold).known_only(
        &map,
        &normalized,
        tolerance,
    );
    let geodesics: Vec<Option<f64>> = chosen
        .iter()
        .map(|&(a, b)| samples_graph.path(a, b).map(|(_, length)| length))
        .collect();
    let geodesic_s = t0.elapsed().as_secs_f64();
    // OMPL's, on the same problem.
    let nodes: Vec<Vec<f64>> = map
        .node_ids()
        .map(|n| map.weight(n)[range.clone()].to_vec())
        .collect();
    let problem = json!({
        "nodes": nodes,
        "subgroups": subgroups,
        "thresholds": thresholds,
        "resolution": threshold / 2.0 / (range.len() as f64).sqrt(),
        "budget": budget,
        "seed": seed,
        "pairs": chosen.iter().map(|&(a, b)| (normalized[a][range.clone()].to_vec(), normalized[b][range.clone()].to_vec())).collect::<Vec<_>>(),
    });
    let dir = workspace_root().join("target/ompl");
    std::fs::create_dir_all(&dir)?;
    let (problem_file, answer_file) = (dir.join("problem.json"), dir.join("answer.json"));
    crate::output::write_atomic(&problem_file, serde_json::to_vec(&problem)?)?;
    crate::venv::run(
        std::process::Command::new(python)
            .arg(workspace_root().join("xtask/oracles/ompl_bench.py"))
            .arg(&problem_file)
            .arg(&answer_file),
        "OMPL (PRM*, RRTConnect) on the map's known set",
    )?;
    let answer: Value = serde_json::from_slice(&std::fs::read(&answer_file)?)?;
    let answers = answer["pairs"].as_array().context("the answer's pairs")?;
    let path = |v: &Value| -> Vec<Vec<f64>> {
        v.as_array()
            .map(|states| {
                states
                    .iter()
                    .map(|s| {
                        s.as_array()
                            .map(|x| x.iter().filter_map(Value::as_f64).collect())
                            .unwrap_or_default()
                    })
                    .collect()
            })
            .unwrap_or_default()
    };
    println!(
        "ours: the roadmap (k = {}, built in {build:.2} s) + shortcut + smooth length (ours / it: smoothed, and in brackets shortcut alone); OMPL: {budget} s per pair and planner, simplified with simplifySolution; known: within {tolerance} × the threshold",
        stragen_plan::DEFAULT_K
    );
    println!();
    println!(
        "| planner | solved | median length | median ours / it (pairs both solve) | worst ours / it | worst ours / it, its path known everywhere | unknown length median / worst | pairs with unknown motion | median time |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let our_lengths: Vec<f64> = ours.iter().map(|o| o.0.0).collect();
    let unsolved: Vec<usize> = (0..answers.len())
        .filter(|&k| {
            ["PRMstar", "RRTConnect"]
                .iter()
                .all(|p| answers[k][*p]["solved"].as_bool() != Some(true))
        })
        .collect();
    let mut unsolved_unknown: Vec<f64> = unsolved.iter().map(|&k| ours[k].0.1).collect();
    unsolved_unknown.sort_by(f64::total_cmp);
    for (name, variant) in [
        ("", &variants[0]),
        (" + smooth corners", &variants[1]),
        (" + smooth length", &ours),
    ] {
        let mut lengths: Vec<f64> = variant.iter().map(|o| o.0.0).collect();
        lengths.sort_by(f64::total_cmp);
        let mut unknown: Vec<f64> = variant.iter().map(|o| o.0.1).collect();
        unknown.sort_by(f64::total_cmp);
        let mut times: Vec<f64> = variant.iter().map(|o| o.1).collect();
        times.sort_by(f64::total_cmp);
        println!(
            "| STRAGEN roadmap + shortcut{name} | {} | {:.3} | – | – | – | {:.4} / {:.4} | {} | {:.2} ms |",
            variant.len(),
            percentile(&lengths, 0.5),
            percentile(&unknown, 0.5),
            unknown.last().copied().unwrap_or(f64::NAN),
            unknown.iter().filter(|&&u| u > 0.0).count(),
            percentile(&times, 0.5)
        );
    }
    for planner in ["PRMstar", "RRTConnect"] {
        for simplified in [false, true] {
            let (mut lengths, mut ratios, mut unknowns, mut secs) =
                (Vec::new(), Vec::new(), Vec::new(), Vec::new());
            let (mut known_ratios, mut plain_ratios, mut plain_known) =
                (Vec::new(), Vec::new(), Vec::new());
            for (k, entry) in answers.iter().enumerate() {
                let r = &entry[planner];
                if r["solved"].as_bool() != Some(true) {
                    continue;
                }
                let states = path(&r[if simplified { "simplified" } else { "path" }]);
                let (length, outside) = measure(&map, &states, tolerance);
                lengths.push(length);
                unknowns.push(outside);
                ratios.push(our_lengths[k] / length);
                plain_ratios.push(shortcut_lengths[k] / length);
                if outside == 0.0 {
                    known_ratios.push(our_lengths[k] / length);
                    plain_known.push(shortcut_lengths[k] / length);
                }
                secs.push(
                    r["seconds"].as_f64().unwrap_or(f64::NAN)
                        + if simplified {
                            r["simplify_seconds"].as_f64().unwrap_or(0.0)
                        } else {
                            0.0
                        },
                );
            }
            for v in [
                &mut lengths,
                &mut ratios,
                &mut unknowns,
                &mut secs,
                &mut plain_ratios,
            ] {
                v.sort_by(f64::total_cmp);
            }
            if lengths.is_empty() {
                println!(
                    "| OMPL {planner}{} | 0 of {} | – | – | – | – | – | – | {budget} s (the budget) |",
                    if simplified {
                        " + simplifySolution"
                    } else {
                        ""
                    },
                    answers.len()
                );
                continue;
            }
            println!(
                "| OMPL {planner}{} | {} | {:.3} | {:.3} ({:.3}) | {:.4} ({:.4}) | {} | {:.4} / {:.4} | {} | {:.2} s |",
                if simplified {
                    " + simplifySolution"
                } else {
                    ""
                },
                lengths.len(),
                percentile(&lengths, 0.5),
                percentile(&ratios, 0.5),
                percentile(&plain_ratios, 0.5),
                ratios.last().copied().unwrap_or(f64::NAN),
                plain_ratios.last().copied().unwrap_or(f64::NAN),
                known_ratios.iter().copied().reduce(f64::max).map_or_else(
                    || "none known".to_owned(),
                    |r| format!(
                        "{r:.4} ({:.4}; {} paths)",
                        plain_known.iter().copied().fold(f64::NAN, f64::max),
                        known_ratios.len()
                    )
                ),
                percentile(&unknowns, 0.5),
                unknowns.last().copied().unwrap_or(f64::NAN),
                unknowns.iter().filter(|&&u| u > 0.0).count(),
                percentile(&secs, 0.5)
            );
        }
    }
    let mut gains: Vec<f64> = our_lengths
        .iter()
        .zip(&shortcut_lengths)
        .map(|(s, p)| 1.0 - s / p)
        .collect();
    gains.sort_by(f64::total_cmp);
    println!(
        "smoothing shortened our plans by median {:.2} %, at most {:.2} %, at least {:.2} %",
        100.0 * percentile(&gains, 0.5),
        100.0 * gains.last().copied().unwrap_or(f64::NAN),
        100.0 * gains.first().copied().unwrap_or(f64::NAN)
    );
    let mut to_geodesic: Vec<(f64, usize)> = geodesics
        .iter()
        .enumerate()
        .filter_map(|(k, g)| g.filter(|&g| g > 0.0).map(|g| (our_lengths[k] / g, k)))
        .collect();
    to_geodesic.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ratios: Vec<f64> = to_geodesic.iter().map(|r| r.0).collect();
    println!(
        "the samples' geodesic through the known set (10 nearest and all within the threshold, joined where the segment is known; {geodesic_s:.1} s): defined for {} of {} pairs; ours / it median {:.3}, worst {:.3} (pair {})",
        to_geodesic.len(),
        chosen.len(),
        percentile(&ratios, 0.5),
        ratios.last().copied().unwrap_or(f64::NAN),
        to_geodesic
            .last()
            .map_or_else(|| "none".to_owned(), |r| r.1.to_string()),
    );
    for planner in ["PRMstar", "RRTConnect"] {
        let mut checks: Vec<f64> = answers
            .iter()
            .filter_map(|e| e[planner]["checks"].as_f64())
            .collect();
        checks.sort_by(f64::total_cmp);
        println!(
            "OMPL {planner}: median {:.0} validity checks per pair in its {budget} s",
            percentile(&checks, 0.5)
        );
    }
    println!();
    println!(
        "{} of {} pairs neither OMPL planner solved: we planned {} of them with no unknown motion; the others with an unknown length of median {:.4}, worst {:.4} (normalized)",
        unsolved.len(),
        answers.len(),
        unsolved_unknown.iter().filter(|&&u| u == 0.0).count(),
        percentile(&unsolved_unknown, 0.5),
        unsolved_unknown.last().copied().unwrap_or(f64::NAN)
    );
    println!();
    Ok(())
}

/// A path of normalized angle vectors: its length and its length outside the map's known
/// set widened to `tolerance` thresholds (the exact test on each segment; the other columns, which the angles' test does
/// not read, at 0.5).
fn measure(map: &Map, states: &[Vec<f64>], tolerance: f64) -> (f64, f64) {
    let range = map.layout().group(map.params().given().zeta).range();
    let mut known = map.known().with_tolerance(tolerance);
    let full = |s: &[f64]| {
        let mut x = vec![0.5; map.layout().dim()];
        x[range.clone()].copy_from_slice(s);
        x
    };
    let (mut length, mut outside) = (0.0, 0.0);
    for w in states.windows(2) {
        let cover = known.cover_normalized(&full(&w[0]), &full(&w[1]), false);
        length += cover.zeta_length;
        outside += cover.unknown_length();
    }
    (length, outside)
}
