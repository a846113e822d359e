//! Python venvs (made by `xtask_launch::venv`, which the launcher shares): the outside
//! oracles' in `target/oracle-venv`, the Python package's tests' in `target/py-venv` from
//! `crates/stragen-py/requirements-test.txt`; and the one way xtask runs a tool.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use std::process::Command;

/// The oracle venv's Python, made or brought up to date first (the launcher may have
/// made it while xtask compiled).
pub(crate) fn python() -> Result<PathBuf> {
    Ok(xtask_launch::venv::python_for(
        &workspace_root(),
        xtask_launch::venv::ORACLE,
    )?)
}

/// The Python of the venv in `dir` (relative to the workspace root) made from the pinned
/// `requirements` file, made or brought up to date first.
pub(crate) fn python_for(dir: &str, requirements: &str) -> Result<PathBuf> {
    Ok(xtask_launch::venv::python_for(
        &workspace_root(),
        (dir, requirements),
    )?)
}

/// Runs `cmd` (named `what` in errors and in the heartbeat) and fails unless it succeeds:
/// its output passes through, and a log hears what runs at least every 10 s
/// ([`xtask_launch::run`]).
pub(crate) fn run(cmd: &mut Command, what: &str) -> Result<()> {
    let status =
        xtask_launch::run(cmd, what).with_context(|| format!("could not start `{what}`"))?;
    if !status.success() {
        bail!("`{what}` failed ({status})");
    }
    Ok(())
}
