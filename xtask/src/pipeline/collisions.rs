//! Stage: the fist and the open hand with collisions on — the paper's plans with their
//! contacts (the hand's own links inside each other), and the collision-free plans, or
//! the honest statement that the map has none, with the blocking pair.

use super::Options;
use super::data::simulations;
use super::maps::Built;
use anyhow::Result;
use kanguera_data::POSITIONS;
use kanguera_model::Hand;
use std::fmt::Write as _;
use std::sync::Arc;
use stragen_map::Map;
use stragen_plan::{Criterion, DiffusionOptions, Method, Query};
use stragen_robot::collision::{CollisionCheck, CollisionOptions};

/// Rows in contact, segments in contact, and the deepest contact of a trajectory's rows.
fn contacts(check: &CollisionCheck, rows: &[Vec<f64>]) -> Result<String> {
    let mut hit = 0;
    let mut deepest: Option<robot_collision::Contact> = None;
    for row in rows {
        let c = check.contacts(row)?;
        if let Some(first) = c.into_iter().next() {
            hit += 1;
            if deepest.as_ref().is_none_or(|d| first.depth > d.depth) {
                deepest = Some(first);
            }
        }
    }
    let segments = rows
        .windows(2)
        .map(|w| check.segment(&w[0], &w[1]).map(|s| !s.is_free()))
        .collect::<Result<Vec<bool>, _>>()?
        .into_iter()
        .filter(|b| *b)
        .count();
    Ok(match deepest {
        None => format!(
            "no contact in its {} rows and {} segments",
            rows.len(),
            rows.len().saturating_sub(1)
        ),
        Some(d) => format!(
            "{hit} of {} rows, {segments} of {} segments; deepest {} × {} {:.1} mm",
            rows.len(),
            rows.len() - 1,
            d.a,
            d.b,
            d.depth * 1e3
        ),
    })
}

/// Per pair of bodies (names in order), the rows in contact and the deepest contact.
fn pairs(
    check: &CollisionCheck,
    rows: &[Vec<f64>],
) -> Result<std::collections::BTreeMap<(String, String), (usize, f64)>> {
    let mut out = std::collections::BTreeMap::new();
    for row in rows {
        for c in check.contacts(row)? {
            let key = if c.a <= c.b { (c.a, c.b) } else { (c.b, c.a) };
            let e = out.entry(key).or_insert((0, 0.0_f64));
            e.0 += 1;
            e.1 = e.1.max(c.depth);
        }
    }
    Ok(out)
}

/// Our contacts on the trajectories MuJoCo replayed (`hand/mujoco-replay.json`, the
/// fist → open diffusion plans), pair by pair against MuJoCo's.
fn against_mujoco(
    options: &Options,
    check: &CollisionCheck,
    planned: &[(String, Vec<Vec<f64>>)],
) -> Result<String> {
    let path = options.out.join("hand/mujoco-replay.json");
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path)?)?;
    let mut out = String::from(
        "\nThe same contacts as MuJoCo's replay (*The hand in MuJoCo*), pair by pair, on the \
         trajectories it played:\n\n\
         | trajectory | pairs: both | ours only | MuJoCo's only | rows per pair: largest difference | deepest per pair within 0.01 mm | largest difference (mm) |\n\
         |---|---:|---:|---:|---:|---:|---:|\n",
    );
    for case in report["cases"].as_array().into_iter().flatten() {
        let name = case["name"].as_str().unwrap_or("?");
        let Some((_, rows)) = planned.iter().find(|(n, _)| n == name) else {
            continue;
        };
        let ours = pairs(check, rows)?;
        let theirs: std::collections::BTreeMap<(String, String), (usize, f64)> = case["collisions"]
            .as_array()
            .into_iter()
            .flatten()
            .map(|c| {
                let a = c["bodies"][0].as_str().unwrap_or("?").to_owned();
                let b = c["bodies"][1].as_str().unwrap_or("?").to_owned();
                let key = if a <= b { (a, b) } else { (b, a) };
                (
                    key,
                    (
                        c["rows"].as_u64().unwrap_or(0) as usize,
                        c["depth"].as_f64().unwrap_or(f64::NAN),
                    ),
                )
            })
            .collect();
        let both: Vec<_> = ours.keys().filter(|k| theirs.contains_key(*k)).collect();
        let rows_diff = both
            .iter()
            .map(|k| ours[*k].0.abs_diff(theirs[*k].0))
            .max()
            .unwrap_or(0);
        let depth_diff = both
            .iter()
            .map(|k| (ours[*k].1 - theirs[*k].1).abs())
            .fold(0.0, f64::max);
        let close = both
            .iter()
            .filter(|k| (ours[**k].1 - theirs[**k].1).abs() <= 1e-5)
            .count();
        writeln!(
            out,
            "| {name} | {} | {} | {} | {rows_diff} | {close} | {:.3} |",
            both.len(),
            ours.len() - both.len(),
            theirs.len() - both.len(),
            depth_diff * 1e3
        )?;
    }
    out.push_str(
        "\nA pair's rows are the rows in which it overlaps, in both engines. Where the deepest \
         overlaps differ, MuJoCo's depth is measured along its own contact normal; ours is \
         parry's smallest translation that separates the two cylinders.\n",
    );
    Ok(out)
}

pub(crate) fn run(options: &Options, built: &[Built]) -> Result<String> {
    let hand = Hand::kanguera();
    let sims = simulations(options);
    let dir = options.out.join("trajectories/collision-free");
    std::fs::create_dir_all(&dir)?;
    let mut out = String::from(
        "The hand's collision geometry is its URDF's (`kanguera-model`'s export: a cylinder \
         per phalanx, the palm's box), its allowed pairs computed as MoveIt's setup assistant \
         does (the rolling contacts' links adjacent); `stragen plan --collisions` on a hand \
         map plans with it. In the training data:\n\n",
    );
    let check = {
        let first = Map::load(&built[0].path)?;
        CollisionCheck::for_layout(first.layout(), None, &CollisionOptions::default())?
    };
    for (k, sim) in sims.iter().enumerate() {
        let data = sim.data.clone().check(&hand)?;
        let rows: Vec<Vec<f64>> = data.rows().collect();
        let hit = rows
            .iter()
            .map(|r| check.contacts(r).map(|c| !c.is_empty()))
            .collect::<Result<Vec<bool>, _>>()?
            .into_iter()
            .filter(|b| *b)
            .count();
        writeln!(
            out,
            "* simulation {}: {hit} of {} rows put two links inside each other; the fist (row 0): {}.",
            k + 1,
            rows.len(),
            match check.contacts(&rows[0])?.first() {
                Some(c) => c.to_string(),
                None => "free".to_owned(),
            }
        )?;
    }
    out.push_str(
        "\nThe paper's plans (as in *Trajectories*) with their contacts, and with collisions \
         on: from the exact fist, and from the collision-free node nearest the fist's \
         fingertips (a query on the positions alone, which the planner matches to a \
         collision-free node):\n\n\
         The paper's fist is itself in collision (the thumb's second phalanx through the \
         fingers), so an exact fist is refused; the nearest collision-free node to its \
         fingertips is far from it: the map has no collision-free closed fist.\n\n\
         | map | direction | planner | the paper's plan: in contact | collisions on, exact ends | collisions on, the fist by its fingertips |\n\
         |---|---|---|---|---|---|\n",
    );
    let mut replayed = Vec::new();
    for b in built {
        let map = Arc::new(Map::load(&b.path)?);
        let layout = map.layout().clone();
        let data = sims[b.sim].data.clone().check(&hand)?;
        let rows: Vec<Vec<f64>> = data.rows().collect();
        let positions = layout
            .group(layout.group_id(POSITIONS).expect("positions"))
            .range();
        let fist = Query::full(&layout, &rows[0])?;
        let tips = &rows[0][positions];
        let open = Query::full(&layout, rows.last().expect("rows"))?;
        let fist_tips = Query::group(&layout, POSITIONS, tips)?;
        let plain = stragen_robot::planner_for(Arc::clone(&map), None)?;
        let free = stragen_robot::planner_for(map, None)?.with_validity(Arc::new(check.clone()))?;
        let label = format!("{}{}", b.name, if b.preserve { "-preserve" } else { "" });
        let methods = [
            ("diffusion", Method::Diffusion(DiffusionOptions::default())),
            (
                "optimal",
                Method::Optimal(Criterion::named(&layout, POSITIONS)?),
            ),
        ];
        for (direction, fist_first) in [("fist-to-open", true), ("open-to-fist", false)] {
            for (name, method) in &methods {
                let ends = |fist: &Query| {
                    if fist_first {
                        (fist.clone(), open.clone())
                    } else {
                        (open.clone(), fist.clone())
                    }
                };
                let (a, b2) = ends(&fist);
                let paper = match plain.plan(&a, &b2, method) {
                    Ok(t) => {
                        if fist_first && *name == "diffusion" {
                            replayed.push((label.clone(), t.rows().to_vec()));
                        }
                        contacts(&check, t.rows())?
                    }
                    Err(e) => format!("no plan: {e}"),
                };
                let exact = match free.plan(&a, &b2, method) {
                    Ok(t) => contacts(&check, t.rows())?,
                    Err(e) => e.to_string(),
                };
                let (a, b2) = ends(&fist_tips);
                let stem = format!("{label}-{direction}-{name}-collision-free");
                let by_tips = match free.plan(&a, &b2, method) {
                    Ok(t) => {
                        t.write_csv(dir.join(format!("{stem}.csv")))?;
                        t.write_json(dir.join(format!("{stem}.json")))?;
                        let fist_end = if fist_first { t.start() } else { t.target() };
                        format!(
                            "{} (the fist end at node {}, {:.3} from the fist's fingertips, normalized); `trajectories/collision-free/{stem}.csv`",
                            contacts(&check, t.rows())?,
                            fist_end.map_or(0, |e| e.node.0),
                            fist_end.map_or(f64::NAN, |e| e.distance)
                        )
                    }
                    Err(e) => e.to_string(),
                };
                writeln!(
                    out,
                    "| {label} | {direction} | {name} | {paper} | {exact} | {by_tips} |"
                )?;
            }
        }
    }
    out.push_str(&against_mujoco(options, &check, &replayed)?);
    Ok(out)
}
