//! `cargo xtask ci`: everything CI checks, in the order a failure is cheapest to find.

use crate::shared::workspace_root;
use anyhow::{Context, Result, bail};
use std::process::Command;
use std::time::Instant;

fn cargo() -> Command {
    let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned()));
    cmd.current_dir(workspace_root());
    cmd
}

fn step(name: &str, mut cmd: Command) -> Result<()> {
    println!("==> {name}");
    let started = Instant::now();
    let status = cmd
        .status()
        .with_context(|| format!("could not start `{name}`"))?;
    println!("    {name}: {:.1} s", started.elapsed().as_secs_f64());
    if !status.success() {
        bail!("`{name}` failed ({status})");
    }
    Ok(())
}

pub(crate) fn run(args: &[String]) -> Result<()> {
    if let Some(extra) = args.first() {
        bail!("`cargo xtask ci` takes no arguments, got `{extra}`");
    }
    let started = Instant::now();

    let mut fmt = cargo();
    fmt.args(["fmt", "--all", "--check"]);
    step("cargo fmt --check", fmt)?;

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
            "cargo install cargo-machete (once, about 2 minutes)",
            install,
        )?;
    }
    let mut unused = machete();
    unused.arg(workspace_root());
    step("cargo-machete (unused dependencies)", unused)?;

    let mut clippy = cargo();
    clippy.args([
        "clippy",
        "--workspace",
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ]);
    step("cargo clippy", clippy)?;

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
    step("cargo test --release (PROPTEST_CASES=2048)", test)?;

    // The outside oracles: urdf-model against Pinocchio (a venv with pinned wheels).
    println!("==> cargo xtask oracles");
    let oracles = Instant::now();
    crate::oracles::run(&[])?;
    println!(
        "    cargo xtask oracles: {:.1} s",
        oracles.elapsed().as_secs_f64()
    );

    // The Python package, installed as a user installs it, and its tests.
    println!("==> cargo xtask python");
    let python = Instant::now();
    crate::python::run_python(&[])?;
    println!(
        "    cargo xtask python: {:.1} s",
        python.elapsed().as_secs_f64()
    );

    // The viewer in a real browser (headless Chromium, installed when missing).
    println!("==> cargo xtask browser");
    let browser = Instant::now();
    crate::browser::run(&[])?;
    println!(
        "    cargo xtask browser: {:.1} s",
        browser.elapsed().as_secs_f64()
    );

    let mut doc = cargo();
    doc.args(["doc", "--workspace", "--no-deps"])
        .env("RUSTDOCFLAGS", "-D warnings");
    step("cargo doc", doc)?;

    println!("ci passed in {:.1} s", started.elapsed().as_secs_f64());
    Ok(())
}
