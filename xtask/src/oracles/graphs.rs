//! Cases for `xtask/oracles/test_networkx.py`: maps of the paper's two training sets
//! exported as JSON and GraphML, and plans on them (diffusion and criterion-optimal,
//! seeded node pairs), which networkx must reproduce from the exports alone.

use anyhow::Result;
use kanguera_data::{DatasetParams, Mode};
use kanguera_model::{Digit, Hand};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;
use std::path::Path;
use stragen_map::{Map, MapParams, NodeId, PruneOptions, TrainingSet, prune, train};
use stragen_plan::{Criterion, DiffusionOptions, Trajectory, diffusion_path, optimal_path};

/// Node pairs planned per map and criterion.
const PAIRS: usize = 25;

/// Writes `<name>.json`, `<name>.graphml` and `<name>-plans.json` for each map into `dir`.
pub(super) fn write(dir: &Path) -> Result<usize> {
    let hand = Hand::kanguera();
    let sets = [
        (
            "sim1-trained",
            Mode::Sequential { order: Digit::ALL },
            1000,
            0.01,
            None,
        ),
        (
            "sim2-preserve",
            Mode::Parallel {
                variation: Mode::DEFAULT_VARIATION,
            },
            2000,
            0.003,
            Some(true),
        ),
    ];
    let mut rng = ChaCha8Rng::seed_from_u64(0x6e78);
    let mut plans_written = 0;
    for (name, mode, rows, p, preserve) in sets {
        let data = DatasetParams::new(mode, rows).check(&hand)?;
        let data = TrainingSet::new(kanguera_data::layout(), data.values())?;
        let params = MapParams::default().with_p(p).check(data.layout())?;
        let mut map: Map = train(&data, &params)?;
        if let Some(preserve) = preserve {
            prune(
                &mut map,
                &data,
                PruneOptions::default().with_preserve_connectivity(preserve),
            )?;
        }
        crate::output::write_atomic(
            dir.join(format!("{name}.json")),
            serde_json::to_string(&stragen_map::export::to_json(&map))?,
        )?;
        crate::output::write_atomic(
            dir.join(format!("{name}.graphml")),
            stragen_map::export::to_graphml(&map),
        )?;
        let (labels, _) = map.components();
        let mut plans = Vec::new();
        for criterion in [
            kanguera_data::POSITIONS,
            kanguera_data::ANGLES,
            kanguera_data::TORQUES,
        ] {
            let criterion = Criterion::named(map.layout(), criterion)?;
            let mut found = 0;
            while found < PAIRS {
                let n = map.node_count() as u32;
                let (a, b) = (
                    NodeId(rng.random_range(0..n)),
                    NodeId(rng.random_range(0..n)),
                );
                if a == b || labels[a.index()] != labels[b.index()] {
                    continue;
                }
                found += 1;
                let optimal = Trajectory::new(&map, optimal_path(&map, a, b, &criterion)?);
                let diffusion = diffusion_path(&map, a, b, DiffusionOptions::default())?;
                plans.push(json!({
                    "start": a.0,
                    "target": b.0,
                    "criterion": criterion.name(),
                    "optimal": serde_json::to_value(&optimal)?,
                    "diffusion_nodes": diffusion.nodes.iter().map(|n| n.0).collect::<Vec<_>>(),
                }));
            }
        }
        plans_written += plans.len();
        crate::output::write_atomic(
            dir.join(format!("{name}-plans.json")),
            serde_json::to_string(&plans)?,
        )?;
    }
    Ok(plans_written)
}
