//! Stage 3: the two maps, trained with the paper's parameters, pruned (the paper's
//! rule and `preserve_connectivity`), validated and saved.

use super::Options;
use super::data::{Simulation, simulations};
use anyhow::Result;
use kanguera_model::Hand;
use std::fmt::Write;
use std::time::Instant;
use stragen_map::{Map, MapParams, PruneOptions, TrainingSet, Validation, prune, train, validate};

/// The paper's figures for one simulation.
pub(crate) struct Paper {
    pub(crate) p: f64,
    pub(crate) nodes: usize,
    pub(crate) points: usize,
    pub(crate) error: f64,
}

/// Paper figures of simulations 1 and 2 (spec section 10).
pub(crate) const PAPER: [Paper; 2] = [
    Paper {
        p: 0.01,
        nodes: 425,
        points: 360,
        error: 0.046118,
    },
    Paper {
        p: 0.003,
        nodes: 600,
        points: 597,
        error: 0.008248,
    },
];

/// A map the pipeline built, for the later stages.
pub(crate) struct Built {
    /// Index of the simulation (0, 1).
    pub(crate) sim: usize,
    /// `sim1`, `sim2`.
    pub(crate) name: &'static str,
    /// Pruned with `preserve_connectivity`.
    pub(crate) preserve: bool,
    /// The map file.
    pub(crate) path: std::path::PathBuf,
    /// Its validation.
    pub(crate) validation: Validation,
    /// The map as trained, before pruning (`maps/<sim>-trained.stragen`).
    pub(crate) trained: std::path::PathBuf,
}

/// A trained, pruned and validated map.
pub(crate) struct Trained {
    pub(crate) map: Map,
    /// The map before pruning.
    pub(crate) trained: Map,
    pub(crate) trained_nodes: usize,
    pub(crate) trained_edges: usize,
    pub(crate) validation: Validation,
    pub(crate) train_ms: f64,
}

/// The training set of a simulation, in memory.
pub(crate) fn training_set(sim: &Simulation) -> Result<TrainingSet> {
    let data = sim.data.clone().check(&Hand::kanguera())?;
    let rows: Vec<f64> = data.values();
    // The data set's layout records the hand, so the maps know their robot.
    Ok(TrainingSet::new(data.layout().clone(), rows)?)
}

/// Trains, prunes and validates one map.
pub(crate) fn build(
    data: &TrainingSet,
    p: f64,
    preserve: bool,
    iterations: u64,
) -> Result<Trained> {
    let params = MapParams::default()
        .with_p(p)
        .with_iterations(iterations)
        .with_preserve_connectivity(preserve)
        .check(data.layout())?;
    let started = Instant::now();
    let mut map = train(data, &params)?;
    let train_ms = started.elapsed().as_secs_f64() * 1e3;
    let (trained_nodes, trained_edges) = (map.node_count(), map.edge_count());
    let trained = map.clone();
    let options = PruneOptions::default();
    prune(&mut map, data, options)?;
    let validation = validate(&map, data, params.given().iterations)?;
    Ok(Trained {
        map,
        trained,
        trained_nodes,
        trained_edges,
        validation,
        train_ms,
    })
}

/// I: the paper's 3000, or 500 with `--small`.
fn iterations(options: &Options) -> u64 {
    if options.small {
        500
    } else {
        MapParams::default().iterations
    }
}

pub(crate) fn run(options: &Options, built: &mut Vec<Built>) -> Result<String> {
    let defaults = MapParams::default();
    let mut body = format!(
        "Parameters (spec section 2): ζ = η = positions, ε_b = {}, α_f = {}, σ_f = 2·t_max/L, \
         Q = {}, t_max = 3·L, noise = {} (normalized), I = {}, seed = {}; P as below.\n\n",
        defaults.epsilon_b,
        defaults.alpha_f,
        defaults.q,
        defaults.noise,
        iterations(options),
        defaults.seed
    );
    body.push_str(
        "| | P | L | nodes after training | edges after training | pruning | nodes after pruning | edges after pruning | components | structure after pruning | e (normalized) | paper: nodes | paper: e |\n\
         |---|---:|---:|---:|---:|---|---:|---:|---:|---|---:|---:|---:|\n",
    );
    // A set's two prunings on one row when they give the same map.
    let mut previous: Option<(String, String)> = None;
    let mut chains = 0;
    for (index, (sim, paper)) in simulations(options).iter().zip(&PAPER).enumerate() {
        let data = training_set(sim)?;
        for preserve in [false, true] {
            let t = build(&data, paper.p, preserve, iterations(options))?;
            let report = t.map.prune_report().expect("pruned");
            let suffix = if preserve { "-preserve" } else { "" };
            let path = options
                .out
                .join("maps")
                .join(format!("{}{suffix}.stragen", sim.name));
            std::fs::create_dir_all(path.parent().expect("has a parent"))?;
            t.map.save(&path)?;
            // Training does not depend on the pruning rule: one trained map per set.
            let trained = options
                .out
                .join("maps")
                .join(format!("{}-trained.stragen", sim.name));
            if !preserve {
                t.trained.save(&trained)?;
            }
            built.push(Built {
                sim: index,
                name: sim.name,
                preserve,
                path: path.clone(),
                validation: t.validation.clone(),
                trained,
            });
            let hist = t.map.degree_histogram();
            let ends = hist.get(1).copied().unwrap_or(0);
            let chain = report.after_isolated.components == 1
                && ends == 2
                && hist.len() == 3
                && t.map.edge_count() + 1 == t.map.node_count();
            chains += usize::from(chain);
            let structure = if chain {
                format!("a chain: 2 ends, {} nodes of degree 2", hist[2])
            } else {
                let degrees: Vec<String> = hist
                    .iter()
                    .enumerate()
                    .filter(|(_, n)| **n > 0)
                    .map(|(d, n)| format!("{n} of degree {d}"))
                    .collect();
                degrees.join(", ")
            };
            let rule = if preserve {
                "preserve_connectivity"
            } else {
                "paper"
            };
            let result = format!(
                "{} | {} | {} | {structure} | {:.6}",
                report.after_isolated.nodes,
                report.after_isolated.edges,
                report.after_isolated.components,
                t.validation.error,
            );
            let row = format!(
                "{} | {} % | {} | {} | {}",
                sim.name,
                paper.p * 100.0,
                data.len(),
                t.trained_nodes,
                t.trained_edges
            );
            match previous.take() {
                Some((prev_row, prev_result)) if prev_row == row && prev_result == result => {
                    writeln!(
                        body,
                        "| {row} | either (the same map: no unused node bridges used ones) | {result} | {} | {} |",
                        paper.nodes, paper.error
                    )?;
                }
                Some((prev_row, prev_result)) => {
                    writeln!(
                        body,
                        "| {prev_row} | paper | {prev_result} | {} | {} |",
                        paper.nodes, paper.error
                    )?;
                    writeln!(
                        body,
                        "| {row} | {rule} | {result} | {} | {} |",
                        paper.nodes, paper.error
                    )?;
                }
                None if !preserve => previous = Some((row, result)),
                None => writeln!(
                    body,
                    "| {row} | {rule} | {result} | {} | {} |",
                    paper.nodes, paper.error
                )?,
            }
            println!(
                "    {}{suffix}: trained {} nodes in {:.1} ms, pruned to {} nodes, {} components, e = {:.6}",
                sim.name,
                t.trained_nodes,
                t.train_ms,
                report.after_isolated.nodes,
                report.after_isolated.components,
                t.validation.error
            );
        }
    }
    if chains > 0 {
        body.push_str(
            "\nPruned, every connected map here is a simple chain: two nodes of degree 1, every \
             other of degree 2, no branch. The sequential and parallel sets each move along one \
             path from the closed fist to the open hand, babbling draws them in that order, and \
             pruning keeps only the edges the draws used. For planning this means one route \
             joins any two nodes: diffusion and the optimal planner return the same path, and \
             a plan from the fist (one end) to the open hand (the other) visits every node.\n",
        );
    }
    Ok(body)
}
