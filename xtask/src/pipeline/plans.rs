//! Stage 4: closed fist ↔ open hand on every map, with both planners, as trajectories
//! in physical units plus the motor angles through the cams; the paper's table.

use super::Options;
use super::data::simulations;
use super::maps::{Built, PAPER};
use crate::output::write_atomic;
use anyhow::Result;
use kanguera_data::{ANGLES, MotorDrives, POSITIONS};
use kanguera_model::{CamParams, Hand};
use std::fmt::Write as _;
use stragen_map::Map;
use stragen_plan::{Criterion, DiffusionOptions, Method, PlanError, Query};

/// One row of the summary table.
struct Row {
    hops: Option<usize>,
    note: String,
}

pub(crate) fn run(
    options: &Options,
    built: &[Built],
    planned: &mut Vec<super::plots::Planned>,
    viewed: &mut Vec<super::viewer::Viewed>,
    result: &mut String,
) -> Result<String> {
    let hand = Hand::kanguera();
    let drives = MotorDrives::flexors(&hand, &CamParams::default())?;
    let sims = simulations(options);
    let dir = options.out.join("trajectories");
    std::fs::create_dir_all(&dir)?;
    let mut entries: Vec<Entry> = Vec::new();
    let mut closing: Vec<Row> = Vec::new();
    for b in built {
        let map = Map::load(&b.path)?;
        let layout = map.layout().clone();
        let data = sims[b.sim].data.clone().check(&hand)?;
        let rows: Vec<_> = data.rows().collect();
        let closed = Query::full(&layout, &rows[0])?;
        let open = Query::full(&layout, rows.last().expect("rows"))?;
        // With the hand the map records: every row a state of the hand.
        let planner = stragen_robot::planner_for(map.clone(), None)?;
        let methods = [
            ("diffusion", Method::Diffusion(DiffusionOptions::default())),
            (
                "optimal",
                Method::Optimal(Criterion::named(&layout, POSITIONS)?),
            ),
        ];
        let label = format!("{}{}", b.name, if b.preserve { "-preserve" } else { "" });
        for (direction, from, to) in [
            ("fist-to-open", &closed, &open),
            ("open-to-fist", &open, &closed),
        ] {
            for (planner_name, method) in &methods {
                let stem = format!("{label}-{direction}-{planner_name}");
                match planner.plan(from, to, method) {
                    Ok(mut t) => {
                        // Timed on the URDF's joints (velocity and acceleration limits),
                        // written for ROS as well.
                        let ros = crate::mujoco::hand_joint_trajectory(&stem, &mut t)?;
                        write_atomic(
                            dir.join(format!("{stem}-ros.yaml")),
                            ros.to_yaml().as_bytes(),
                        )?;
                        t.write_csv(dir.join(format!("{stem}.csv")))?;
                        t.write_json(dir.join(format!("{stem}.json")))?;
                        drives.write_csv(
                            &dir.join(format!("{stem}-motors.csv")),
                            t.columns(),
                            t.rows(),
                            t.times(),
                        )?;
                        viewed.push(super::viewer::Viewed {
                            robot: super::viewer::Robot::Hand,
                            name: stem.clone(),
                            map: b.path.clone(),
                            trajectory: t.clone(),
                        });
                        entries.push(Entry {
                            map: label.clone(),
                            direction,
                            planner: planner_name,
                            nodes: Some(t.path().nodes.clone()),
                            cells: format!(
                                "{} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4}",
                                t.path().hops + 1,
                                t.path().hops,
                                t.cost(POSITIONS).unwrap_or(f64::NAN),
                                t.cost(ANGLES).unwrap_or(f64::NAN),
                                t.cost(kanguera_data::TORQUES).unwrap_or(f64::NAN),
                                t.start_distance(),
                                t.target_distance()
                            ),
                        });
                        if direction == "fist-to-open" && *planner_name == "diffusion" {
                            closing.push(Row {
                                hops: Some(t.path().hops),
                                note: String::new(),
                            });
                            planned.push(super::plots::Planned {
                                label: label.clone(),
                                map: b.path.clone(),
                                trajectory: t.clone(),
                            });
                        }
                    }
                    Err(e @ PlanError::NoRoute { .. }) => {
                        entries.push(Entry {
                            map: label.clone(),
                            direction,
                            planner: planner_name,
                            nodes: None,
                            cells: format!(
                                "{e} | no plan | no plan | no plan | no plan | no plan | no plan"
                            ),
                        });
                        if direction == "fist-to-open" && *planner_name == "diffusion" {
                            closing.push(Row {
                                hops: None,
                                note: e.to_string(),
                            });
                        }
                    }
                    Err(e) => return Err(e.into()),
                }
            }
        }
    }
    let (lead, table) = paper_table(&sims, built, &closing)?;
    *result = lead;
    let detail = every_trajectory(&entries);
    Ok(format!(
        "### Why our e and largest errors differ from the paper's\n\n\
         Errors are those of validation (I = 3000 Motor Babbling draws of clean samples): e is \
         the mean whole-vector distance in normalized units; the largest per-column errors are \
         in % of the column's range, four digits: {table}.\n\n\
         Ours measure the map against \
         fresh samples: each of I clean Motor Babbling draws is matched on η (the fingertip \
         positions) and compared, column by column, with its best-matching node. That error \
         cannot fall below the map's resolution: with P = 1 % a sample becomes a node only when it \
         lies more than P·√3 ≈ 0.017 (normalized) from its match, so a sample may sit about half \
         that far from its node, and on the angles, which η does not match, the node's angles \
         differ from the sample's by about as much as a node's share of a joint's travel — 1.10 % \
         and 0.38 % here. The paper's < 0.0002 % is far below any node spacing; it cannot be a \
         sample-to-node distance and would need another quantity — for example each node's angles \
         against the angles the hand model gives for that node's own fingertip positions (how \
         consistent a node is, not how close it is to the data), which the paper does not define. \
         Its e (0.046, 3.6× ours on simulation 1) is larger than a nearest-node distance at its \
         node count, which suggests a different normalization or distance (for example over the \
         unnormalized vector, or to the node found on another group); the text does not say, so \
         we report ours as the spec defines them (section 9).\n\n\
         ### Every trajectory\n\nCosts are sums of edge distances per group, normalized units; \
         match distances are those of the start and target queries (full vectors) to their nodes, \
         normalized units. \
         Files: `trajectories/<map>-<direction>-<planner>.csv|json`, motor angles through the cams in \
         `…-motors.csv` (with `time_s`), and the same trajectory for ROS in `…-ros.yaml` \
         (`trajectory_msgs/JointTrajectory` on the URDF's 16 joints); times from the URDF's \
         velocity limit (6 rad/s) and 20 rad/s², resting at every corner (`stragen_plan::timing`).\n\n{detail}"
    ))
}

/// One plan of the *Every trajectory* table.
struct Entry {
    map: String,
    direction: &'static str,
    planner: &'static str,
    /// The path's nodes; `None` when there is no plan.
    nodes: Option<Vec<stragen_map::NodeId>>,
    /// The table cells after the planner's.
    cells: String,
}

/// The *Every trajectory* table with identical rows folded: diffusion and optimal on
/// one row when they return the same path, a map's rows on another's when they are the
/// same plans (sim 1 and sim 1 with preserve_connectivity: pruning removed no node).
fn every_trajectory(entries: &[Entry]) -> String {
    // Planners folded per map and direction.
    let mut rows: Vec<(String, &str, String, String)> = Vec::new();
    let mut k = 0;
    while k < entries.len() {
        let e = &entries[k];
        let next = entries.get(k + 1);
        match next {
            Some(n)
                if n.map == e.map
                    && n.direction == e.direction
                    && n.nodes == e.nodes
                    && n.cells == e.cells =>
            {
                let how = if e.nodes.is_some() {
                    "the same path"
                } else {
                    "neither has a plan"
                };
                rows.push((
                    e.map.clone(),
                    e.direction,
                    format!("{} = {} ({how})", e.planner, n.planner),
                    e.cells.clone(),
                ));
                k += 2;
            }
            _ => {
                rows.push((
                    e.map.clone(),
                    e.direction,
                    e.planner.to_owned(),
                    e.cells.clone(),
                ));
                k += 1;
            }
        }
    }
    // Maps folded when all their rows are another's.
    let mut maps: Vec<String> = Vec::new();
    for (m, ..) in &rows {
        if !maps.contains(m) {
            maps.push(m.clone());
        }
    }
    // A map's rows: (direction, planner, the other cells).
    type Rows<'a> = Vec<(&'a str, &'a str, &'a str)>;
    let of = |m: &str| -> Rows<'_> {
        rows.iter()
            .filter(|r| r.0 == m)
            .map(|r| (r.1, r.2.as_str(), r.3.as_str()))
            .collect()
    };
    let mut shown: Vec<(String, Rows<'_>)> = Vec::new();
    for m in &maps {
        let mine = of(m);
        match shown.iter_mut().find(|(_, r)| *r == mine) {
            Some((name, _)) => {
                name.push_str(&format!(" = {m}"));
            }
            None => shown.push((m.clone(), mine)),
        }
    }
    let mut out = String::from(
        "| map | direction | planner | nodes (points) | hops | cost: positions | cost: angles | cost: torques | start match | target match |\n\
         |---|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (name, list) in &shown {
        let label = if name.contains(" = ") {
            format!("{name} (the same plans)")
        } else {
            name.clone()
        };
        for (direction, planner, cells) in list {
            let _ = writeln!(out, "| {label} | {direction} | {planner} | {cells} |");
        }
    }
    out
}

/// The paper's table beside ours: the report's first section (`lead`: compact, one
/// cell per quantity, paper / ours) and the detailed table.
fn paper_table(
    sims: &[super::data::Simulation],
    built: &[Built],
    closing: &[Row],
) -> Result<(String, String)> {
    let mut table = Vec::new();
    let mut lead_rows: Vec<(String, String)> = Vec::new();
    let mut worst_nodes = 0.0_f64;
    let mut no_route: Vec<String> = Vec::new();
    for (b, row) in built.iter().zip(closing) {
        let paper = &PAPER[b.sim];
        let map = Map::load(&b.path)?;
        let group = |name: &str| {
            b.validation
                .groups
                .iter()
                .find(|g| g.name == name)
                .map_or(f64::NAN, |g| g.max_column_percent)
        };
        table.push(format!(
            "{}{}: joint angles {:.4} %, fingertips {:.4} %",
            b.name,
            if b.preserve { "-preserve" } else { "" },
            group(ANGLES),
            group(POSITIONS),
        ));
        worst_nodes = worst_nodes
            .max((map.node_count() as f64 - paper.nodes as f64).abs() / paper.nodes as f64);
        let ours_points = match row.hops {
            Some(h) if h + 1 == map.node_count() => format!("{} (every node)", h + 1),
            Some(h) => format!("{}", h + 1),
            None => {
                no_route.push(format!(
                    "{}: {}",
                    b.name,
                    row.note.trim_start_matches("no route: ")
                ));
                format!("no route ({} pieces)", map.components().1)
            }
        };
        let set = format!(
            "simulation {} (L = {}, P = {} %)",
            b.sim + 1,
            sims[b.sim].data.samples,
            paper.p * 100.0
        );
        let name = match (b.sim, b.preserve) {
            (0, _) => set,
            (_, false) => format!("{set}, the paper's pruning"),
            (_, true) => format!("simulation {}, `preserve_connectivity`", b.sim + 1),
        };
        let cells = format!(
            "{} / {} | {} / {ours_points} | {:.6} / {:.6} | < 0.0002 / {:.2} | < 5.93 / {:.2} |",
            paper.nodes,
            map.node_count(),
            paper.points,
            paper.error,
            b.validation.error,
            group(ANGLES),
            group(POSITIONS),
        );
        // Simulation 1's two prunings give the same map: one row.
        match lead_rows.iter_mut().find(|(_, c)| *c == cells) {
            Some((n, _)) => n.push_str(", either pruning"),
            None => lead_rows.push((name, cells)),
        }
    }
    let mut lead = String::from(
        "| | nodes (paper / ours) | trajectory points, fist → open (paper / ours) | e, normalized (paper / ours) | largest joint-angle error, % of range (paper / ours) | largest fingertip variation, % of range (paper / ours) |\n\
         |---|---:|---:|---:|---:|---:|\n",
    );
    for (name, cells) in &lead_rows {
        writeln!(lead, "| {name} | {cells}")?;
    }
    lead.push_str(&format!(
        "\n* **Nodes match** within {:.1} %: the same algorithm, parameters and kinds of data; the \
         rest is the random draws (ours are seeded and published, the paper's are not).\n\
         * **Trajectory points differ by design of the data.** Our pruned maps are simple \
         chains whose two ends are the closed fist and the open hand (see *Maps*), so a plan \
         from one to the other visits every node, with either planner. The paper's plans \
         visit fewer points than its maps have nodes (360 of 425, 597 of 600), so its pruned \
         maps were not chains end to end; the paper does not say how they branch.\n\
         * **e and the largest errors measure different things**: ours are distances of fresh \
         samples to their best-matching nodes, which cannot fall below the map's resolution; \
         the paper's < 0.0002 % cannot be such a distance (see *Why our e and largest errors differ from the paper's*, under *Trajectories*).\n\
         * **Simulation 2 with the paper's pruning has no route**: deleting nodes that never \
         win cuts the map into pieces ({}); `preserve_connectivity` (spec, section 6) keeps \
         the bridges and gives the paper's one route.\n",
        worst_nodes * 100.0,
        no_route.join("; ")
    ));
    Ok((lead, table.join("; ")))
}
