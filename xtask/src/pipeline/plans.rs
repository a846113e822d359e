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
) -> Result<String> {
    let hand = Hand::kanguera();
    let drives = MotorDrives::flexors(&hand, &CamParams::default())?;
    let sims = simulations(options);
    let dir = options.out.join("trajectories");
    std::fs::create_dir_all(&dir)?;
    let mut detail = String::from(
        "| map | direction | planner | nodes (points) | hops | cost: positions | angles | torques | start match | target match |\n\
         |---|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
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
                        writeln!(
                            detail,
                            "| {label} | {direction} | {planner_name} | {} | {} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
                            t.path().hops + 1,
                            t.path().hops,
                            t.cost(POSITIONS).unwrap_or(f64::NAN),
                            t.cost(ANGLES).unwrap_or(f64::NAN),
                            t.cost(kanguera_data::TORQUES).unwrap_or(f64::NAN),
                            t.start_distance(),
                            t.target_distance()
                        )?;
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
                        writeln!(
                            detail,
                            "| {label} | {direction} | {planner_name} | – | – | – | – | – | – | – |"
                        )?;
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
    let mut table = String::from(
        "| | nodes (paper) | nodes (ours) | trajectory points, fist → open (paper) | ours (hops) | e (paper) | e (ours) | largest joint-angle error (paper) | ours | largest fingertip variation (paper) | ours |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for (b, row) in built.iter().zip(&closing) {
        let paper = &PAPER[b.sim];
        let map = Map::load(&b.path)?;
        let group = |name: &str| {
            b.validation
                .groups
                .iter()
                .find(|g| g.name == name)
                .map_or(f64::NAN, |g| g.max_column_percent)
        };
        let points = match row.hops {
            Some(h) => format!("{} ({h})", h + 1),
            None => format!("– ({})", row.note),
        };
        writeln!(
            table,
            "| {}{} | {} | {} | {} | {points} | {} | {:.6} | < 0.0002 % | {:.4} % | < 5.93178 % | {:.3} % |",
            b.name,
            if b.preserve {
                " (preserve_connectivity)"
            } else {
                ""
            },
            paper.nodes,
            map.node_count(),
            paper.points,
            paper.error,
            b.validation.error,
            group(ANGLES),
            group(POSITIONS),
        )?;
    }
    Ok(format!(
        "### The paper's table beside ours\n\n{table}\n\
         Trajectory points are the nodes on the path, both ends included. Errors are those of \
         validation (I = 3000 Motor Babbling draws of clean samples): e is the mean whole-vector \
         distance in normalized units; the largest per-column errors are in % of the column's range.\n\n\
         **Why our e and largest errors differ from the paper's.** Ours measure the map against \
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
         match distances are those of the start and target queries (full vectors) to their nodes. \
         Files: `trajectories/<map>-<direction>-<planner>.csv|json`, motor angles through the cams in \
         `…-motors.csv` (with `time_s`), and the same trajectory for ROS in `…-ros.yaml` \
         (`trajectory_msgs/JointTrajectory` on the URDF's 16 joints); times from the URDF's \
         velocity limit (6 rad/s) and 20 rad/s², resting at every corner (`stragen_plan::timing`).\n\n{detail}"
    ))
}
