//! `cargo xtask ci`: everything CI checks, in the order a failure is cheapest to find.

use crate::shared::workspace_root;
use anyhow::{Result, bail};
use std::process::Command;
use std::time::Instant;

fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()));
    cmd.current_dir(workspace_root());
    cmd
}

/// Each step's name and seconds, for the table `ci` prints at the end.
type Timings = Vec<(String, f64)>;

fn step(timings: &mut Timings, name: &str, mut cmd: Command) -> Result<()> {
    timed(timings, name, || crate::venv::run(&mut cmd, name))
}

/// Runs `work` as the step `name`: announced, timed, its time kept (also when it fails).
fn timed(timings: &mut Timings, name: &str, work: impl FnOnce() -> Result<()>) -> Result<()> {
    println!("==> {name}");
    let started = Instant::now();
    let result = work();
    let seconds = started.elapsed().as_secs_f64();
    println!("    {name}: {seconds:.1} s");
    timings.push((name.to_owned(), seconds));
    result
}

/// The steps' times as a Markdown table, the total last.
fn table(timings: &Timings, total: f64) -> String {
    let mut out = String::from("| step | s |\n|---|---:|\n");
    for (name, seconds) in timings {
        out.push_str(&format!("| {name} | {seconds:.1} |\n"));
    }
    out.push_str(&format!("| **cargo xtask ci** | **{total:.1}** |\n"));
    out
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask ci` takes no arguments, got `{extra}`");
    }
    let started = Instant::now();
    let mut timings = Timings::new();
    let result = steps(&mut timings);
    let total = started.elapsed().as_secs_f64();
    println!("\n{}", table(&timings, total));
    result?;
    println!("ci passed in {total:.1} s");
    Ok(())
}

fn steps(timings: &mut Timings) -> Result<()> {
    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--check"]);
    step(timings, "cargo fmt --check", fmt)?;

    // Unused dependencies (cargo-machete, installed once at a pinned version; 0.10
    // needs a newer toolchain than this workspace's). Run as its own binary with the
    // folder to scan: as `cargo machete` under `cargo run`, it took its subcommand name
    // for a folder.
    let machete = || {
        let mut cmd = Command::new("cargo-machete");
        cmd.current_dir(workspace_root());
        cmd
    };
    let have_machete = machete()
        .arg("--version")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success());
    if !have_machete {
        let mut install = cargo();
        install.args(["install", "--locked", "cargo-machete@0.9.1"]);
        step(
            timings,
            "cargo install cargo-machete (once, about 2 minutes)",
            install,
        )?;
    }
    let mut unused = machete();
    unused.arg(workspace_root());
    step(timings, "cargo-machete (unused dependencies)", unused)?;

    // In the release profile, as everything after it: the proc macros and build scripts
    // xtask's own release build compiled are reused (the dev profile's would be built
    // again, at the opt-level its dependencies get).
    let mut clippy = cargo();
    clippy.args([
        "clippy",
        "--release",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ]);
    step(timings, "cargo clippy", clippy)?;

    // Benchmarks are not run in CI; clippy's `--all-targets` above compiles them (a
    // release build of them only to link would cost minutes on 2 cores).
    //
    // One optimized build serves every step below: the tests, the
    // `stragen` binary the Python and browser steps drive, and xtask itself (crates/
    // workspace-hack gives them one feature set; a debug build of the tests would compile
    // every dependency a second time, minutes on 2 cores). The property tests run with
    // many more cases than their default (only stragen-groups, -map and -plan have any).
    let mut test = cargo();
    test.args(["test", "--release", "--workspace"])
        .env("PROPTEST_CASES", "2048");
    step(timings, "cargo test --release (PROPTEST_CASES=2048)", test)?;

    // The outside oracles: urdf-model against Pinocchio (a venv with pinned wheels).
    timed(timings, "cargo xtask oracles", || crate::oracles::run(&[]))?;
    // The Python package, installed as a user installs it, and its tests.
    timed(timings, "cargo xtask python", || {
        crate::python::run_python(&[])
    })?;
    // The viewer in a real browser (headless Chromium, installed when missing).
    timed(timings, "cargo xtask browser", || crate::browser::run(&[]))?;

    let mut doc = cargo();
    doc.args(["doc", "--release", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings");
    step(timings, "cargo doc", doc)
}
