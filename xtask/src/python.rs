//! `cargo xtask python`: the Python package built and tested as a user installs it.
//!
//! Makes `target/py-venv` (pinned: `crates/stragen-py/requirements-test.txt`), runs
//! `pip install ./crates/stragen-py` there (maturin, pinned in the package's
//! `pyproject.toml`, comes from the package index into pip's isolated build), builds the
//! release `stragen` binary the tests compare with, and runs the package's pytest suite.
//! `--bench` runs `crates/stragen-py/bench.py` instead, which prints figures.

use crate::shared::workspace_root;
use anyhow::{Result, bail};
use std::process::Command;

/// Prints `what`, then runs it ([`crate::venv::run`]).
fn run(cmd: &mut Command, what: &str) -> Result<()> {
    println!("==> {what}");
    crate::venv::run(cmd, what)
}

pub(crate) fn run_python(args: &[String]) -> Result<()> {
    let bench = match args {
        [] => false,
        [flag] if flag == "--bench" => true,
        _ => bail!("`cargo xtask python` takes only --bench, got {args:?}"),
    };
    let root = workspace_root();
    let python =
        crate::venv::python_for("target/py-venv", "crates/stragen-py/requirements-test.txt")?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(
        Command::new(&python).current_dir(&root).args([
            "-m",
            "pip",
            "install",
            // The build backend's output (maturin, cargo's lines), which pip hides otherwise.
            "--verbose",
            "--disable-pip-version-check",
            "--progress-bar",
            "off",
            "--force-reinstall",
            "--no-deps",
            "./crates/stragen-py",
        ]),
        "pip install ./crates/stragen-py (maturin, a release build of the extension)",
    )?;
    // Release, as every other step of `cargo xtask ci`: the binary `cargo test --release`
    // already built (one feature set, see crates/workspace-hack), so this is a no-op there.
    run(
        Command::new(&cargo)
            .current_dir(&root)
            .args(["build", "--release", "-p", "stragen-cli"]),
        "cargo build --release -p stragen-cli",
    )?;
    let bin = root.join("target/release/stragen");
    let pkg = root.join("crates/stragen-py");
    if bench {
        return run(
            Command::new(&python)
                .current_dir(&pkg)
                .arg("bench.py")
                .env("STRAGEN_BIN", &bin),
            "python bench.py",
        );
    }
    run(
        Command::new(&python)
            .current_dir(&pkg)
            .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "tests"])
            .env("STRAGEN_BIN", &bin),
        "pytest crates/stragen-py/tests",
    )
}
