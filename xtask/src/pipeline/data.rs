//! Stage 2: the paper's two training sets.

use super::Options;
use anyhow::Result;
use kanguera_data::{DatasetParams, Mode, column_names, layout_path_for};
use kanguera_model::{Digit, Hand};
use std::path::PathBuf;

/// One of the paper's simulations.
pub(crate) struct Simulation {
    /// `sim1` or `sim2`.
    pub(crate) name: &'static str,
    /// How its data set is made.
    pub(crate) data: DatasetParams,
}

/// The paper's two training sets: simulation 1, digits closing one after another
/// (L = 1000); simulation 2, closing in parallel (L = 2000). With `--small`, L = 200
/// and 300.
pub(crate) fn simulations(options: &Options) -> [Simulation; 2] {
    let (l1, l2) = if options.small {
        (200, 300)
    } else {
        (1000, 2000)
    };
    [
        Simulation {
            name: "sim1",
            data: DatasetParams::new(Mode::Sequential { order: Digit::ALL }, l1),
        },
        Simulation {
            name: "sim2",
            data: DatasetParams::new(
                Mode::Parallel {
                    variation: Mode::DEFAULT_VARIATION,
                },
                l2,
            ),
        },
    ]
}

/// Where a simulation's CSV goes.
pub(crate) fn csv_path(options: &Options, sim: &Simulation) -> PathBuf {
    options.out.join("data").join(format!("{}.csv", sim.name))
}

pub(crate) fn run(options: &Options) -> Result<String> {
    let hand = Hand::kanguera();
    let mut body = String::from("| set | mode | rows | seed | file |\n|---|---|---:|---:|---|\n");
    for sim in simulations(options) {
        let path = csv_path(options, &sim);
        std::fs::create_dir_all(path.parent().expect("inside the output folder"))?;
        let data = sim.data.clone().check(&hand)?;
        data.write_csv(&path, &layout_path_for(&path), |_| {})?;
        let exponents = match sim.data.mode {
            Mode::Parallel { variation } => format!(
                " (variation {variation}: per-digit exponents γ = {})",
                data.exponents().map(|g| format!("{g:.3}")).join(", ")
            ),
            _ => String::new(),
        };
        body.push_str(&format!(
            "| {} | {}{exponents} | {} | {} | [{}](data/{}.csv) |\n",
            sim.name, sim.data.mode, sim.data.samples, sim.data.seed, sim.name, sim.name,
        ));
    }
    let header = column_names();
    body.push_str(&format!(
        "\nColumns (D = {}): `{}`, …, `{}`, …, `{}`.\n",
        header.len(),
        header[..3].join(","),
        header[15],
        header[54]
    ));
    Ok(body)
}
