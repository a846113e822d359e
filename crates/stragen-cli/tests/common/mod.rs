//! Helpers shared by the binary's integration tests.

#![allow(dead_code, unreachable_pub)]

use std::path::Path;
use std::process::Command;

/// `stragen --quiet <args>` in `dir`: the exit code and standard error.
pub fn run(dir: &Path, args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .arg("--quiet")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs and asserts success.
pub fn ok(dir: &Path, args: &[&str]) {
    let (code, stderr) = run(dir, args);
    assert_eq!(code, Some(0), "{args:?}: {stderr}");
}

/// Runs and asserts exit 1 with `message` on stderr and no panic.
pub fn fails(dir: &Path, args: &[&str], message: &str) {
    let (code, stderr) = run(dir, args);
    assert_eq!(code, Some(1), "{args:?}: {stderr}");
    assert!(
        stderr.contains(message) && !stderr.contains("panicked"),
        "{args:?}: {stderr}"
    );
}

/// A folder with `d.csv` (200 sequential Kanguera rows), its layout, and `m.stragen`
/// trained on it.
pub fn trained() -> tempfile::TempDir {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(
        dir,
        &[
            "generate",
            "--mode",
            "sequential",
            "-n",
            "200",
            "-o",
            "d.csv",
        ],
    );
    train(dir, &[]);
    tmp
}

/// Trains `m.stragen` on the `trained()` folder's data (P = 2 %), with `extra` options.
pub fn train(dir: &Path, extra: &[&str]) {
    let base = [
        "train",
        "--data",
        "d.csv",
        "--layout",
        "d.layout.json",
        "-o",
        "m.stragen",
        "--p",
        "0.02",
    ];
    ok(dir, &[&base[..], extra].concat());
}

/// `stragen plan` on the `trained()` map, from B.θ2 = 1.4 to 0, followed by `extra`.
pub fn plan_args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let base = [
        "plan",
        "--map",
        "m.stragen",
        "--from",
        "B.theta2=1.4",
        "--to",
        "B.theta2=0",
    ];
    [&base[..], extra].concat()
}
