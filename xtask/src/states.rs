//! `cargo xtask states`: the figures of issue 28, "plans a robot can execute", measured on
//! two URDF arms (the Panda, the UR5: the README's "On your own robot" flow, 20 000 babbled
//! rows, ζ = η = angles, P = 5 %, pruned with connectivity kept) and on the Kanguera hand
//! (the paper's simulation 1): the fraction of the training rows the pruned map knows,
//! then plans between pairs of training rows (roadmap on the angles with shortcutting for
//! the arms, the paper's diffusion for the hand), with the map's robot and without it,
//! in one run: every row's tips and torques against the model at the row's joints, rows
//! outside the joint limits, the ends' residuals, how many plans `--strict` refuses, and
//! the plan time. Pinocchio's check of the same kind of plans is `cargo xtask oracles`.

use crate::shared::{percentile, workspace_root};
use anyhow::{Context, Result, bail};
use std::sync::Arc;
use std::time::Instant;
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet, prune, train};
use stragen_plan::{Criterion, Method, PlanError, PlanOptions, Planner, Query, StateModel};

/// Plans per robot.
const PAIRS: usize = 40;

struct Robot {
    name: &'static str,
    map: Map,
    rows: Vec<f64>,
    model: Arc<dyn StateModel>,
    method: Method,
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask states` takes no arguments, got `{extra}`");
    }
    if let Some(done) = crate::release::rerun_in_release("states", args) {
        return done;
    }
    let root = workspace_root();
    let mut robots = Vec::new();
    for (name, urdf) in [
        ("Panda (7 + 2 joints)", crate::shared::PANDA_URDF),
        ("UR5 (6 joints)", "fixtures/robots/ur5/ur5_robot.urdf"),
    ] {
        let (source, model) = urdf_data::UrdfSource::read(&root.join(urdf))?;
        let data = urdf_data::DatasetParams::new(urdf_data::Mode::Babble { period: 400.0 }, 20_000)
            .check(&model)?
            .with_source(&source);
        let layout = data.layout().clone();
        let angles = layout.group_id(urdf_data::ANGLES).context("angles")?;
        let params = MapParams::default()
            .with_p(0.05)
            .with_zeta(angles)
            .with_eta(angles)
            .check(&layout)?;
        robots.push(build(
            name,
            layout.clone(),
            data.values(),
            &params,
            Method::roadmap(Criterion::group(&layout, angles)?, stragen_plan::DEFAULT_K),
        )?);
    }
    let hand = kanguera_data::DatasetParams::new(
        kanguera_data::Mode::Sequential {
            order: kanguera_model::Digit::ALL,
        },
        1000,
    )
    .check(&kanguera_model::Hand::kanguera())?;
    let layout = hand.layout().clone();
    robots.push(build(
        "Kanguera hand (simulation 1)",
        layout.clone(),
        hand.values(),
        &MapParams::default().with_p(0.01).check(&layout)?,
        Method::diffusion(),
    )?);

    println!(
        "| robot | nodes | training rows known | plans (`--strict` refuses) | rows | largest tip difference from the model (m): now / before | largest torque difference (relative): now / before | rows outside the joint limits: now / before | end residual (joints): now / before | plan time median (ms): with the robot / without |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|");
    for r in &robots {
        measure(r)?;
    }
    Ok(())
}

fn build(
    name: &'static str,
    layout: stragen_groups::Layout,
    rows: Vec<f64>,
    params: &stragen_map::Params,
    method: Method,
) -> Result<Robot> {
    let set = TrainingSet::new(layout, rows.clone())?;
    let mut map = train(&set, params)?;
    prune(
        &mut map,
        &set,
        PruneOptions::default().with_preserve_connectivity(true),
    )?;
    let model =
        stragen_robot::robot_model(map.layout(), None)?.context("the map records its robot")?;
    Ok(Robot {
        name,
        map,
        rows,
        model,
        method,
    })
}

/// What one set of plans measured.
#[derive(Default)]
struct Figures {
    rows: usize,
    tip: f64,
    torque: f64,
    outside: usize,
    residual: f64,
    millis: Vec<f64>,
}

fn measure(r: &Robot) -> Result<()> {
    let layout = r.map.layout();
    let dim = layout.dim();
    let n = r.rows.len() / dim;
    let known = r.map.known_rows(&r.rows)?;
    let with = stragen_robot::planner_for(r.map.clone(), None)?;
    let without = Planner::new(r.map.clone())?;
    // Warm the roadmaps (built once per planner, not per plan).
    if let Method::Roadmap(o) = &r.method {
        with.roadmap(o.k)?;
        without.roadmap(o.k)?;
    }
    let joints = r.model.joint_columns();
    let limits = r.model.joint_limits();
    let positions: Vec<usize> = layout
        .group_id(stragen_groups::names::POSITIONS)
        .map(|g| layout.group(g).range().collect())
        .unwrap_or_default();
    let torques: Vec<usize> = layout
        .group_id(stragen_groups::names::TORQUES)
        .map(|g| layout.group(g).range().collect())
        .unwrap_or_default();
    let shortcut = matches!(r.method, Method::Roadmap(_));
    let (mut refused, mut planned) = (0, 0);
    let mut figures = [Figures::default(), Figures::default()];
    for k in 0..PAIRS {
        let (a, b) = ((k * 7919) % n, (k * 104_729 + n / 2) % n);
        let from = Query::full(layout, &r.rows[a * dim..(a + 1) * dim])?;
        let to = Query::full(layout, &r.rows[b * dim..(b + 1) * dim])?;
        let strict = PlanOptions {
            shortcut,
            strict: true,
            ..PlanOptions::default()
        };
        match with.plan_with(&from, &to, &r.method, strict) {
            Err(PlanError::UnknownQuery { .. } | PlanError::UnknownJoin { .. }) => refused += 1,
            Err(PlanError::NoRoute { .. }) => continue,
            Err(e) => return Err(e.into()),
            Ok(_) => {}
        }
        let options = PlanOptions {
            shortcut,
            ..PlanOptions::default()
        };
        planned += 1;
        for (v, f) in figures.iter_mut().enumerate() {
            let planner = if v == 0 { &with } else { &without };
            let started = Instant::now();
            let t = planner.plan_with(&from, &to, &r.method, options)?;
            f.millis.push(started.elapsed().as_secs_f64() * 1e3);
            // Variant 1: the rows as planners made them before issue 28, from the same
            // path: the nodes' learned values, every column interpolated on a segment,
            // the ends at the nodes.
            let rows = if v == 0 {
                t.rows().to_vec()
            } else {
                before(&r.map, t.path())
            };
            let mut model_rows: Vec<Vec<f64>> = rows.clone();
            // The model's values at the rows' joints, clamped where a row is past a
            // limit (the model takes no state beyond one).
            for row in &mut model_rows {
                for (&c, &(lo, hi)) in joints.iter().zip(limits) {
                    row[c] = row[c].clamp(lo, hi);
                }
            }
            r.model
                .compute(&mut model_rows)
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            for (row, truth) in rows.iter().zip(&model_rows) {
                f.rows += 1;
                for &c in &positions {
                    f.tip = f.tip.max((row[c] - truth[c]).abs());
                }
                let scale = torques
                    .iter()
                    .map(|&c| truth[c].abs())
                    .fold(1e-12, f64::max);
                for &c in &torques {
                    f.torque = f.torque.max((row[c] - truth[c]).abs() / scale);
                }
                if joints
                    .iter()
                    .zip(limits)
                    .any(|(&c, &(lo, hi))| !(row[c] >= lo && row[c] <= hi))
                {
                    f.outside += 1;
                }
            }
            let (first, last) = (&rows[0], &rows[rows.len() - 1]);
            for &c in joints {
                f.residual = f
                    .residual
                    .max((first[c] - from.values()[c]).abs())
                    .max((last[c] - to.values()[c]).abs());
            }
        }
    }
    let mut without_ms: Vec<f64> = Vec::new();
    for k in 0..PAIRS.min(planned) {
        let (a, b) = ((k * 7919) % n, (k * 104_729 + n / 2) % n);
        let from = Query::full(layout, &r.rows[a * dim..(a + 1) * dim])?;
        let to = Query::full(layout, &r.rows[b * dim..(b + 1) * dim])?;
        let options = PlanOptions {
            shortcut,
            ..PlanOptions::default()
        };
        let started = Instant::now();
        match without.plan_with(&from, &to, &r.method, options) {
            Ok(_) | Err(PlanError::NoRoute { .. }) => {}
            Err(e) => return Err(e.into()),
        }
        without_ms.push(started.elapsed().as_secs_f64() * 1e3);
    }
    without_ms.sort_by(f64::total_cmp);
    let median = |f: &Figures| {
        let mut m = f.millis.clone();
        m.sort_by(f64::total_cmp);
        percentile(&m, 0.5)
    };
    let [w, o] = &figures;
    println!(
        "| {} | {} | {} of {n} ({:.2} %) | {planned} ({refused}) | {} | {:.1e} / {:.2e} | {:.1e} / {:.2e} | {} / {} | {:.1e} / {:.3} | {:.2} / {:.2} |",
        r.name,
        r.map.node_count(),
        known.known,
        100.0 * known.fraction(),
        w.rows,
        w.tip,
        o.tip,
        w.torque,
        o.torque,
        w.outside,
        o.outside,
        w.residual,
        o.residual,
        median(w),
        percentile(&without_ms, 0.5)
    );
    let _ = median(o);
    Ok(())
}

/// The rows of `path` as `Trajectory::new` made them before issue 28: each node's learned
/// vector, and on a straight hop every column interpolated between the nodes at the
/// known-segment spacing.
fn before(map: &Map, path: &stragen_plan::Path) -> Vec<Vec<f64>> {
    let dim = map.layout().dim();
    let known = map.known();
    let mut rows = Vec::new();
    let mut sample = vec![0.0; dim];
    for (h, &n) in path.nodes.iter().enumerate() {
        let mut row = vec![0.0; dim];
        map.weight_physical(n, &mut row);
        rows.push(row);
        if path.straight.get(h).copied() == Some(true) {
            let (a, b) = (map.weight(n), map.weight(path.nodes[h + 1]));
            let steps = known.steps(a, b);
            for i in 1..steps {
                stragen_map::Known::sample_into(a, b, i, steps, &mut sample);
                let mut row = vec![0.0; dim];
                map.normalization().denormalize_row(&sample, &mut row);
                rows.push(row);
            }
        }
    }
    rows
}
