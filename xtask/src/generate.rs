//! `cargo xtask generate`: `stragen generate --stats` from a release build, so the
//! figures (rows per second, peak memory) are those of optimized code.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};

pub(crate) fn run(args: &[String]) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = std::process::Command::new(cargo);
    cmd.current_dir(workspace_root()).args([
        "run",
        "--quiet",
        "--release",
        "--package",
        "stragen-cli",
        "--",
        "generate",
    ]);
    if !args.iter().any(|a| a == "--help" || a == "-h") {
        cmd.arg("--stats");
        if !args.iter().any(|a| a == "--out" || a == "-o") {
            let out = workspace_root().join("target/data/generated.csv");
            std::fs::create_dir_all(out.parent().expect("has a parent"))?;
            cmd.arg("--out").arg(out);
        }
    }
    let status = cmd.args(args).status().context("cannot run stragen")?;
    if !status.success() {
        bail!("`stragen generate` failed ({status})");
    }
    Ok(())
}
