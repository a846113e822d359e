//! Python venvs, each from a file of pinned requirements and made again when that file
//! changes: the outside oracles' (Pinocchio, MuJoCo, …) in `target/oracle-venv` from
//! `xtask/oracles/requirements.txt`, the Python package's tests' in `target/py-venv` from
//! `crates/stragen-py/requirements-test.txt`. Needs only `python3` with `venv` and the
//! package index.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use std::path::PathBuf;
use std::process::Command;

/// The oracle venv's Python, made or brought up to date first.
pub(crate) fn python() -> Result<PathBuf> {
    python_for("target/oracle-venv", "xtask/oracles/requirements.txt")
}

/// The Python of the venv in `dir` (relative to the workspace root) made from the pinned
/// `requirements` file, made or brought up to date first.
pub(crate) fn python_for(dir: &str, requirements: &str) -> Result<PathBuf> {
    let root = workspace_root();
    let venv = root.join(dir);
    let requirements = root.join(requirements);
    let wanted = std::fs::read_to_string(&requirements)
        .with_context(|| format!("cannot read {}", requirements.display()))?;
    let stamp = venv.join("requirements.installed");
    let python = venv.join("bin/python");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == wanted) {
        return Ok(python);
    }
    println!(
        "==> making the venv {} from {} (pinned wheels from the package index: 1–2 minutes)",
        venv.display(),
        requirements.display()
    );
    if venv.exists() {
        std::fs::remove_dir_all(&venv)?;
    }
    let host = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_owned());
    run(
        Command::new(&host).args(["-m", "venv"]).arg(&venv),
        "python3 -m venv",
    )?;
    run(
        Command::new(&python)
            .args([
                "-m",
                "pip",
                "install",
                "--disable-pip-version-check",
                "--progress-bar",
                "off",
                "-r",
            ])
            .arg(&requirements),
        "pip install -r <requirements>",
    )?;
    crate::output::write_atomic(&stamp, wanted)?;
    Ok(python)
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
