//! `cargo xtask fuzz --seconds N [--target NAME]`: runs each fuzz target (cargo-fuzz on
//! the nightly toolchain) for N seconds. New interesting inputs land in
//! `fuzz/corpus/<target>/`, which `crates/stragen-plan/tests/fuzz_corpus.rs` replays with the same checks
//! (`fuzz/checks/`).

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use std::process::Command;

/// The fuzz targets: the files of `fuzz/fuzz_targets/`, sorted (the replay test checks
/// each has its `[[bin]]` and its corpus).
fn targets() -> Result<Vec<String>> {
    let dir = workspace_root().join("fuzz").join("fuzz_targets");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .with_context(|| format!("cannot list {}", dir.display()))?
        .filter_map(|e| {
            let path = e.ok()?.path();
            (path.extension()? == "rs").then(|| path.file_stem()?.to_str().map(str::to_owned))?
        })
        .collect();
    names.sort();
    Ok(names)
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    let mut seconds = 60u64;
    let all = targets()?;
    let mut targets = all.clone();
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
                if !all.contains(t) {
                    bail!("unknown fuzz target `{t}`; targets: {}", all.join(", "));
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
