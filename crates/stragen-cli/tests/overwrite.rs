//! An output that is an input (issue 13, class 3): refused before any work, whatever
//! names the same file — the same path, a symbolic link, a hard link — and the input is
//! untouched; `prune` over its own `--map` stays allowed.

use std::path::Path;
use std::process::Command;

fn stragen(dir: &Path, args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .arg("--quiet")
        .args(args)
        .output()
        .unwrap()
}

fn ok(dir: &Path, args: &[&str]) {
    let out = stragen(dir, args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn outputs_that_are_inputs_are_refused() {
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
    ok(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "m.stragen",
            "--p",
            "0.02",
        ],
    );
    std::os::unix::fs::symlink(dir.join("d.csv"), dir.join("link.csv")).unwrap();
    std::fs::hard_link(dir.join("m.stragen"), dir.join("hard.stragen")).unwrap();
    let cases: &[&[&str]] = &[
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "d.csv",
        ],
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "d.layout.json",
        ],
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "link.csv",
        ],
        &[
            "train",
            "--data",
            "link.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "./d.csv",
        ],
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "-o",
            "d.csv",
        ],
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "B.theta2=1.4",
            "--to",
            "B.theta2=0",
            "-o",
            "m.stragen",
        ],
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "B.theta2=1.4",
            "--to",
            "B.theta2=0",
            "--json",
            "hard.stragen",
        ],
        &[
            "complete",
            "--map",
            "m.stragen",
            "--query",
            "B.theta2=0.5",
            "-o",
            "m.stragen",
        ],
        &["export", "--map", "m.stragen", "-o", "m.stragen"],
        &["export", "--map", "hard.stragen", "-o", "m.stragen"],
        &["generate", "-n", "10", "-o", "x.csv", "--layout", "x.csv"],
    ];
    let before: Vec<Vec<u8>> = ["d.csv", "d.layout.json", "m.stragen"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    for args in cases {
        let out = stragen(dir, args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains("is the same file as the"),
            "{args:?}: {stderr}"
        );
    }
    for (f, bytes) in ["d.csv", "d.layout.json", "m.stragen"].iter().zip(&before) {
        assert_eq!(
            &std::fs::read(dir.join(f)).unwrap(),
            bytes,
            "{f} was changed"
        );
    }
    assert!(!dir.join("x.csv").exists());
    // Pruning in place is the one overwrite that is allowed.
    ok(dir, &["prune", "--map", "m.stragen", "--data", "d.csv"]);
}
