//! `cargo xtask <command>`: builds xtask in release with [`xtask_launch::run`] (cargo's own
//! lines, and a heartbeat every 10 s of silence naming the crates compiling), then runs
//! `<target>/release/xtask <command>` and exits with its status.
//!
//! The alias in `.cargo/config.toml` runs this std-only program in the dev profile (a
//! second to build) instead of `cargo run --release -p xtask`, whose cold build compiles
//! every dependency optimized for minutes with nothing said between crates when its output
//! is a log.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<std::ffi::OsString> = std::env::args_os().skip(1).collect();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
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
