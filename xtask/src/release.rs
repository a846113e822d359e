//! Numerical commands run from a release build: a debug `cargo xtask` re-runs them so.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};

/// In a debug build, runs `cargo run --release -p xtask -- <command> <args>` and
/// returns its outcome; in a release build returns `None` (go on here).
pub(crate) fn rerun_in_release(command: &str, args: &[String]) -> Option<Result<()>> {
    if !cfg!(debug_assertions) {
        return None;
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    println!(
        "==> `cargo xtask {command}` runs from a release build of xtask \
         (the first build compiles every dependency optimized: 5–10 minutes on 2 cores)"
    );
    let status = std::process::Command::new(cargo)
        .current_dir(workspace_root())
        .args(["run", "--release", "--package", "xtask", "--", command])
        .args(args)
        .status()
        .context("cannot start the release build of xtask");
    Some(status.and_then(|s| {
        if s.success() {
            Ok(())
        } else {
            bail!("`cargo xtask {command}` failed ({s})")
        }
    }))
}
