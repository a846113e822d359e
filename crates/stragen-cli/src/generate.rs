//! `stragen generate`: a Kanguera hand data set.

use crate::progress::{bar, mib, peak_rss_bytes};
use anyhow::Result;
use clap::ValueEnum;
use kanguera_data::{DatasetParams, Mode, layout_path_for, parse_order};
use kanguera_model::Hand;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(crate) enum ModeName {
    /// Digits open one after another (the paper's simulation 1).
    Sequential,
    /// Digits open together with seeded per-digit variation (simulation 2).
    Parallel,
    /// Each digit's closure drawn independently per row.
    Independent,
    /// Every actuated angle drawn uniformly inside its limits.
    Workspace,
}

/// Options of `stragen generate`.
#[derive(clap::Args, Debug)]
pub(crate) struct Args {
    /// How the hand moves from row to row.
    #[arg(long, value_enum, default_value = "workspace")]
    mode: ModeName,
    /// Number of rows L.
    #[arg(long, short = 'n', default_value_t = 1000)]
    samples: u64,
    /// Seed of every random draw.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Order in which the digits open (sequential mode), e.g. BCDEA.
    #[arg(long, default_value = "ABCDE")]
    order: String,
    /// Spread of the per-digit closing exponents (parallel mode).
    #[arg(long, default_value_t = Mode::DEFAULT_VARIATION)]
    variation: f64,
    /// Palm orientation as roll,pitch,yaw in rad (0,0,0 = palm down).
    #[arg(long, value_parser = parse_rpy, default_value = "0,0,0", allow_hyphen_values = true)]
    palm: [f64; 3],
    /// Grip force each fingertip exerts, N.
    #[arg(long, default_value_t = 0.0)]
    grip: f64,
    /// CSV file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
    /// Layout JSON to write [default: the CSV's name with `.layout.json`].
    #[arg(long)]
    layout: Option<PathBuf>,
    /// Print rows per second and peak memory when done.
    #[arg(long)]
    stats: bool,
}

/// Parses `roll,pitch,yaw`.
fn parse_rpy(s: &str) -> Result<[f64; 3], String> {
    let values: Vec<f64> = s
        .split(',')
        .map(|v| v.trim().parse::<f64>().map_err(|e| format!("`{v}`: {e}")))
        .collect::<Result<_, _>>()?;
    values
        .try_into()
        .map_err(|v: Vec<f64>| format!("expected roll,pitch,yaw (3 numbers), got {}", v.len()))
}

pub(crate) fn run(args: Args, quiet: bool) -> Result<()> {
    let mode = match args.mode {
        ModeName::Sequential => Mode::Sequential {
            order: parse_order(&args.order)?,
        },
        ModeName::Parallel => Mode::Parallel {
            variation: args.variation,
        },
        ModeName::Independent => Mode::Independent,
        ModeName::Workspace => Mode::Workspace,
    };
    let palm = args.palm;
    let data = DatasetParams::new(mode, args.samples)
        .with_seed(args.seed)
        .with_palm_rpy(palm)
        .with_grip_force(args.grip)
        .check(&Hand::kanguera())?;
    let layout = args.layout.unwrap_or_else(|| layout_path_for(&args.out));
    let progress = bar(args.samples, "rows", quiet);
    let started = Instant::now();
    data.write_csv(&args.out, &layout, |n| progress.set_position(n))?;
    progress.finish_and_clear();
    if args.stats {
        let seconds = started.elapsed().as_secs_f64();
        println!(
            "{} rows of {} to {} in {seconds:.2} s: {:.0} rows/s, peak memory {}",
            args.samples,
            mode.name(),
            args.out.display(),
            args.samples as f64 / seconds,
            mib(peak_rss_bytes())
        );
    }
    Ok(())
}
