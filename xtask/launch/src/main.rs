//! `cargo xtask <command>`: builds xtask in release with [`xtask_launch::run`] (cargo's own
//! lines, and a heartbeat every 10 s of silence naming the crates compiling), then runs
//! `<target>/release/xtask <command>` and exits with its status. For the commands that
//! need the oracle venv ([`NEEDS_ORACLE_VENV`]) it makes the venv while cargo builds, when
//! it is missing or out of date: on a fresh clone the minute of pip overlaps the build.
//!
//! The alias in `.cargo/config.toml` runs this std-only program in the dev profile (a
//! second to build) instead of `cargo run --release -p xtask`, whose cold build compiles
//! every dependency optimized for minutes with nothing said between crates when its output
//! is a log.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// The xtask commands that run the outside oracles' Python (`xtask/src/venv.rs`' `python`).
const NEEDS_ORACLE_VENV: [&str; 4] = ["pipeline", "ci", "oracles", "browser"];

fn main() -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let root = std::fs::canonicalize(&root).unwrap_or(root);
    let command = args.first().and_then(|a| a.to_str()).unwrap_or_default();
    let venv = (NEEDS_ORACLE_VENV.contains(&command)
        && !xtask_launch::venv::is_ready(&root, xtask_launch::venv::ORACLE))
    .then(|| {
        let root = root.clone();
        std::thread::spawn(move || {
            xtask_launch::venv::python_for(&root, xtask_launch::venv::ORACLE)
        })
    });
    let built = xtask_launch::run(
        Command::new(&cargo).current_dir(&root).args([
            "build",
            "--release",
            "--package",
            "xtask",
            "--bin",
            "xtask",
        ]),
        "cargo build --release -p xtask",
    );
    if let Some(venv) = venv {
        // A failure is xtask's to report when it needs the venv (it tries again, saying why).
        if let Ok(Err(e)) = venv.join() {
            eprintln!("note: the oracle venv could not be made while building: {e}");
        }
    }
    match built {
        Ok(status) if status.success() => {}
        Ok(status) => return exit_code(status),
        Err(e) => {
            eprintln!("error: cannot start `cargo build --release -p xtask`: {e}");
            return ExitCode::FAILURE;
        }
    }
    // This program is <target>/debug/xtask-launch: its target directory holds the release
    // build too (whatever CARGO_TARGET_DIR says).
    let xtask = std::env::current_exe()
        .ok()
        .and_then(|exe| Some(exe.parent()?.parent()?.join("release/xtask")))
        .unwrap_or_else(|| root.join("target/release/xtask"));
    match Command::new(&xtask).args(&args).status() {
        Ok(status) => exit_code(status),
        Err(e) => {
            eprintln!("error: cannot run {}: {e}", xtask.display());
            ExitCode::FAILURE
        }
    }
}

/// The child's exit code as ours; 128 + the signal when a signal ended it (as a shell says).
fn exit_code(status: std::process::ExitStatus) -> ExitCode {
    if let Some(code) = status.code() {
        return ExitCode::from(u8::try_from(code).unwrap_or(1));
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            return ExitCode::from(u8::try_from(128 + signal).unwrap_or(1));
        }
    }
    ExitCode::FAILURE
}
