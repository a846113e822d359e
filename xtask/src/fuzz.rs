//! `cargo xtask fuzz --seconds N [--target NAME]`: runs each fuzz target (cargo-fuzz on
//! the nightly toolchain) for N seconds. New interesting inputs land in
//! `fuzz/corpus/<target>/`, which `crates/stragen-plan/tests/fuzz_corpus.rs` replays with the same checks
//! (`fuzz/checks/`).

use crate::ci::workspace_root;
use anyhow::{Context, Result, bail};
use std::process::Command;

/// The fuzz targets, in `fuzz/fuzz_targets/`.
pub(crate) const TARGETS: [&str; 5] = [
    "csv_table",
    "layout_json",
    "map_file",
    "normalization",
    "query",
];

pub(crate) fn run(args: &[String]) -> Result<()> {
    let mut seconds = 60u64;
    let mut targets: Vec<String> = TARGETS.iter().map(|t| (*t).to_owned()).collect();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--seconds" => {
                seconds = it
                    .next()
                    .context("--seconds needs a number")?
                    .parse()
                    .context("--seconds")?
            }
            "--target" => {
                let t = it.next().context("--target needs a name")?;
                if !TARGETS.contains(&t.as_str()) {
                    bail!("unknown fuzz target `{t}`; targets: {}", TARGETS.join(", "));
                }
                targets = vec![t.clone()];
            }
            other => bail!(
                "unknown option `{other}`; usage: cargo xtask fuzz [--seconds N] [--target NAME]"
            ),
        }
    }
    let probe = Command::new("cargo")
        .args(["+nightly", "fuzz", "--version"])
        .output();
    if !probe.is_ok_and(|o| o.status.success()) {
        bail!("cargo-fuzz on the nightly toolchain is needed: `cargo install cargo-fuzz`");
    }
    let fuzz = workspace_root().join("fuzz");
    for target in &targets {
        println!("==> fuzz {target} for {seconds} s");
        let corpus = fuzz.join("corpus").join(target);
        let status = Command::new("cargo")
            .current_dir(&fuzz)
            .args(["+nightly", "fuzz", "run", target])
            .arg(&corpus)
            .arg("--")
            .arg(format!("-max_total_time={seconds}"))
            .arg("-max_len=65536")
            .status()
            .with_context(|| format!("cannot run the fuzz target {target}"))?;
        if !status.success() {
            bail!("fuzz target {target} failed ({status}): see fuzz/artifacts/{target}/");
        }
    }
    Ok(())
}
