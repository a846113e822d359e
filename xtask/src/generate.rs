//! `cargo xtask generate`: one Kanguera data set to CSV + layout JSON, with a progress
//! bar, and the figures: rows per second and peak memory.

use crate::measure::{mib, peak_rss_bytes};
use anyhow::{Context, Result, bail};
use indicatif::{ProgressBar, ProgressStyle};
use kanguera_data::{DatasetParams, Mode, layout_path_for, parse_order};
use kanguera_model::Hand;
use std::path::PathBuf;
use std::time::Instant;

const HELP: &str = "\
cargo xtask generate [options]

  --mode M        sequential | parallel | independent | workspace   [workspace]
  --samples L     number of rows                                     [1000000]
  --seed S        seed of every random draw                          [0]
  --order ABCDE   digit order of the sequential mode                 [ABCDE]
  --variation V   per-digit spread of the parallel mode              [0.3]
  --palm R,P,Y    palm roll,pitch,yaw in rad                         [0,0,0]
  --grip F        fingertip grip force in N                          [0]
  --out FILE      CSV to write; the layout goes to FILE.layout.json  [target/data/<mode>.csv]
  --quiet         no progress bar
";

fn value<'a>(it: &mut impl Iterator<Item = &'a String>, flag: &str) -> Result<&'a String> {
    it.next().with_context(|| format!("{flag} needs a value"))
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    if args.iter().any(|a| a == "--help" || a == "-h") {
        print!("{HELP}");
        return Ok(());
    }
    if let Some(done) = crate::release::rerun_in_release("generate", args) {
        return done;
    }
    let mut mode: Mode = Mode::Workspace;
    let (mut samples, mut seed, mut grip) = (1_000_000_u64, 0_u64, 0.0_f64);
    let (mut order, mut variation, mut palm) = (None, None, [0.0; 3]);
    let (mut out, mut quiet) = (None, false);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--mode" => mode = value(&mut it, arg)?.parse()?,
            "--samples" => samples = value(&mut it, arg)?.parse().context("--samples")?,
            "--seed" => seed = value(&mut it, arg)?.parse().context("--seed")?,
            "--order" => order = Some(parse_order(value(&mut it, arg)?)?),
            "--variation" => {
                variation = Some(value(&mut it, arg)?.parse::<f64>().context("--variation")?)
            }
            "--grip" => grip = value(&mut it, arg)?.parse().context("--grip")?,
            "--palm" => {
                let parts: Vec<f64> = value(&mut it, arg)?
                    .split(',')
                    .map(str::parse)
                    .collect::<Result<_, _>>()
                    .context("--palm takes roll,pitch,yaw")?;
                palm = parts
                    .try_into()
                    .map_err(|_| anyhow::anyhow!("--palm takes three numbers"))?;
            }
            "--out" => out = Some(PathBuf::from(value(&mut it, arg)?)),
            "--quiet" => quiet = true,
            other => bail!("unknown option `{other}`\n\n{HELP}"),
        }
    }
    match (&mut mode, order, variation) {
        (Mode::Sequential { order: o }, Some(given), _) => *o = given,
        (Mode::Parallel { variation: v }, _, Some(given)) => *v = given,
        (_, None, None) => {}
        _ => bail!("--order applies to the sequential mode, --variation to the parallel mode"),
    }
    let out = out.unwrap_or_else(|| {
        crate::ci::workspace_root().join(format!("target/data/{}.csv", mode.name()))
    });
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let data = DatasetParams::new(mode, samples)
        .with_seed(seed)
        .with_palm_rpy(palm)
        .with_grip_force(grip)
        .check(&Hand::kanguera())?;
    let bar = if quiet {
        ProgressBar::hidden()
    } else {
        ProgressBar::new(samples)
    };
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} rows, {per_sec}, eta {eta}")
            .expect("valid template"),
    );
    let started = Instant::now();
    data.write_csv(&out, &layout_path_for(&out), |n| bar.set_position(n))?;
    bar.finish_and_clear();
    let seconds = started.elapsed().as_secs_f64();
    let size = std::fs::metadata(&out).map(|m| m.len()).ok();
    println!(
        "{} rows of {} to {} ({}) in {seconds:.2} s: {:.0} rows/s, peak memory {}",
        samples,
        mode.name(),
        out.display(),
        mib(size),
        samples as f64 / seconds,
        mib(peak_rss_bytes())
    );
    Ok(())
}
