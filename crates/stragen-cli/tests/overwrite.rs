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
        // Issue 30, class 1: inputs no command listed (`check --json` over its map or
        // layout); every command's options now go through one check in `main`.
        &[
            "check",
            "d.csv",
            "--map",
            "m.stragen",
            "--json",
            "m.stragen",
        ],
        &[
            "check",
            "d.csv",
            "--layout",
            "d.layout.json",
            "--json",
            "d.layout.json",
        ],
        &["view", "--trajectory", "d.csv", "-o", "d.csv"],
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

/// A command with several outputs writes all or none (issue 30, class 2): `plan` whose
/// last output cannot be written leaves the others as they were (absent, or their old
/// content), and no temporary behind.
#[test]
fn several_outputs_are_written_all_or_none() {
    let tmp = trained();
    let dir = tmp.path();
    std::fs::write(dir.join("old.yaml"), "old").unwrap();
    std::fs::write(dir.join("old.csv"), "old").unwrap();
    let listing = || {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    };
    let before = listing();
    let plan = |outputs: &[&str]| {
        let mut args = common::plan_args(&["--max-acceleration", "10", "--max-velocity", "1"]);
        args.extend_from_slice(outputs);
        run(dir, &args)
    };
    for outputs in [
        &["--ros", "old.yaml", "-o", "missing-dir/p.csv"][..],
        &["-o", "old.csv", "--json", "missing-dir/p.json"],
        &[
            "--ros",
            "new.yaml",
            "-o",
            "new.csv",
            "--json",
            "missing-dir/p.json",
        ],
        &[
            "-o",
            "old.csv",
            "--motors",
            "missing-dir/m.csv",
            "--ros",
            "old.yaml",
        ],
    ] {
        let (code, stderr) = plan(outputs);
        assert_eq!(code, Some(1), "{outputs:?}: {stderr}");
        assert!(stderr.contains("missing-dir"), "{outputs:?}: {stderr}");
        assert_eq!(
            listing(),
            before,
            "{outputs:?}: files were added or removed"
        );
        assert_eq!(
            std::fs::read_to_string(dir.join("old.yaml")).unwrap(),
            "old"
        );
        assert_eq!(std::fs::read_to_string(dir.join("old.csv")).unwrap(), "old");
    }
    // All can be written: all are.
    let (code, stderr) = plan(&["--ros", "old.yaml", "-o", "old.csv", "--json", "p.json"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        std::fs::read_to_string(dir.join("old.yaml"))
            .unwrap()
            .contains("joint_names")
    );
    assert!(
        std::fs::read_to_string(dir.join("old.csv"))
            .unwrap()
            .starts_with("step,")
    );
    assert!(dir.join("p.json").is_file());
}
