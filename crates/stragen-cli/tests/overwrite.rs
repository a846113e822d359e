//! An output that is an input (issue 13, class 3): refused before any work, whatever
//! names the same file — the same path, a symbolic link, a hard link — and the input is
//! untouched; `prune` over its own `--map` stays allowed.

mod common;

use common::{ok, run, trained};

#[test]
fn outputs_that_are_inputs_are_refused() {
    let tmp = trained();
    let dir = tmp.path();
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
        let (code, stderr) = run(dir, args);
        assert_eq!(code, Some(1), "{args:?}: {stderr}");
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
