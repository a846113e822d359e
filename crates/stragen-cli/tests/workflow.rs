//! The whole workflow through the binary: generate → train → prune → validate →
//! inspect → plan → complete → export, and the exit codes.

mod common;

use std::path::Path;
use std::process::{Command, Output};

fn stragen(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .arg("--quiet")
        .args(args)
        .output()
        .unwrap()
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let out = stragen(dir, args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn generate_train_prune_plan_complete_export() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    ok(
        dir,
        &[
            "generate",
            "--mode",
            "sequential",
            "-n",
            "300",
            "-o",
            "d.csv",
        ],
    );
    let trained = ok(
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
            "--zeta",
            "positions",
            "--eta",
            "1",
        ],
    );
    assert!(trained.contains("nodes"), "{trained}");
    let pruned = ok(
        dir,
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "-o",
            "p.stragen",
        ],
    );
    assert!(pruned.contains("isolated deleted"), "{pruned}");
    let validated = ok(dir, &["validate", "--map", "p.stragen", "--data", "d.csv"]);
    assert!(
        validated.starts_with("validation error e = "),
        "{validated}"
    );
    let inspected = ok(dir, &["inspect", "--map", "p.stragen", "--json"]);
    let json: serde_json::Value = serde_json::from_str(&inspected).unwrap();
    assert!(json["nodes"].as_u64().unwrap() > 10);
    assert_eq!(json["components"], 1);
    // The pruning report, as the map file keeps it: the paper's rule, and the counts
    // `stragen prune` printed.
    let pruning = &json["pruned"];
    assert_eq!(pruning["mode"], "paper", "{pruning}");
    assert_eq!(pruning["after"]["nodes"], json["nodes"]);
    assert_eq!(pruning["after"]["edges"], json["edges"]);
    let before = pruning["before"]["nodes"].as_u64().unwrap();
    assert_eq!(
        pruning["nodes_removed"].as_u64().unwrap(),
        before - json["nodes"].as_u64().unwrap()
    );
    assert!(
        pruned.contains(&format!("before:               {before} nodes")),
        "{pruned}"
    );
    let text = ok(dir, &["inspect", "--map", "p.stragen"]);
    assert!(text.contains("pruned: yes, the paper's rule"), "{text}");
    assert!(text.contains("  isolated deleted:"), "{text}");
    let unpruned = ok(dir, &["inspect", "--map", "m.stragen", "--json"]);
    let unpruned: serde_json::Value = serde_json::from_str(&unpruned).unwrap();
    assert!(unpruned["pruned"].is_null(), "{unpruned}");

    // Start from a CSV row file of only two columns, target as name=value pairs.
    std::fs::write(dir.join("from.csv"), "B.theta2,C.theta2\n1.48,1.48\n").unwrap();
    let planned = ok(
        dir,
        &[
            "plan",
            "--map",
            "p.stragen",
            "--from",
            "from.csv",
            "--to",
            "B.theta2=0,C.theta2=0",
            "--planner",
            "optimal",
            "--criterion",
            "angles",
            "--max-speed",
            "2",
            "-o",
            "t.csv",
            "--json",
            "t.json",
        ],
    );
    assert!(planned.starts_with("optimal (angles)"), "{planned}");
    let csv = std::fs::read_to_string(dir.join("t.csv")).unwrap();
    assert!(
        csv.starts_with("step,node,time_s,row,values,A.x"),
        "{}",
        &csv[..60]
    );
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("t.json")).unwrap()).unwrap();
    assert_eq!(t["rows"].as_array().unwrap().len(), csv.lines().count() - 1);

    let completed = ok(
        dir,
        &[
            "complete",
            "--map",
            "p.stragen",
            "--query",
            "B.x=0.05,B.z=-0.05",
            "--csv",
        ],
    );
    let lines: Vec<&str> = completed.lines().collect();
    assert_eq!(lines.len(), 2);
    assert_eq!(lines[1].split(',').count(), 55);
    // Without --csv: a table by group, a line per column with its unit, the query's
    // values beside the columns it gave.
    let table = ok(
        dir,
        &[
            "complete",
            "--map",
            "p.stragen",
            "--query",
            "B.x=0.05,B.z=-0.05",
        ],
    );
    let lines: Vec<&str> = table.lines().collect();
    assert!(lines[0].starts_with("matched node n"), "{table}");
    assert_eq!(lines.len(), 1 + 3 + 55, "{table}");
    assert_eq!(lines[1], "positions");
    let bx = lines
        .iter()
        .find(|l| l.trim_start().starts_with("B.x "))
        .unwrap();
    assert!(
        bx.contains(" m ") && bx.ends_with("(query: 0.050000)"),
        "{bx}"
    );
    let tau = lines
        .iter()
        .find(|l| l.trim_start().starts_with("A.tau1 "))
        .unwrap();
    assert!(tau.ends_with("N·m") || tau.contains("N·m "), "{tau}");

    ok(
        dir,
        &[
            "export",
            "--map",
            "p.stragen",
            "--format",
            "graphml",
            "-o",
            "m.graphml",
        ],
    );
    let graphml = std::fs::read_to_string(dir.join("m.graphml")).unwrap();
    assert_eq!(
        graphml.matches("<node ").count() as u64,
        json["nodes"].as_u64().unwrap()
    );
    ok(dir, &["export", "--map", "p.stragen", "-o", "m.json"]);
    let exported: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("m.json")).unwrap()).unwrap();
    assert_eq!(
        exported["edges"].as_array().unwrap().len() as u64,
        json["edges"].as_u64().unwrap()
    );
}

#[test]
fn usage_and_input_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    assert_eq!(
        stragen(dir, &["train", "--data", "x.csv"]).status.code(),
        Some(2),
        "missing flags"
    );
    assert_eq!(
        stragen(dir, &["fly"]).status.code(),
        Some(2),
        "unknown command"
    );
    let out = stragen(dir, &["inspect", "--map", "missing.stragen"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("missing.stragen") && err.lines().count() == 1,
        "{err}"
    );
    // A CSV that does not match the layout names the file, line and column.
    ok(dir, &["generate", "-n", "20", "-o", "d.csv"]);
    // The OS's cause, said once (the read error names it, and is its source too).
    let out = stragen(
        dir,
        &[
            "train",
            "--data",
            "nope.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "n.stragen",
        ],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.matches("No such file or directory").count(), 1, "{err}");
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let broken = text
        .replacen("\n", "\nnot-a-number,", 2)
        .replacen("not-a-number,", "", 1);
    std::fs::write(dir.join("bad.csv"), broken).unwrap();
    let out = stragen(
        dir,
        &[
            "train",
            "--data",
            "bad.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "m.stragen",
        ],
    );
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv, line 3"), "{err}");
    assert!(!dir.join("m.stragen").exists());
}

#[test]
fn validate_lists_every_column_on_request() {
    let tmp = common::trained();
    let dir = tmp.path();
    let plain = ok(dir, &["validate", "--map", "m.stragen", "--data", "d.csv"]);
    assert!(!plain.contains("B.theta2"), "{plain}");
    let out = ok(
        dir,
        &[
            "validate",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "--columns",
        ],
    );
    assert!(out.starts_with(&plain), "the same figures first");
    let rows: Vec<&str> = out[plain.len()..].lines().skip(1).collect();
    assert_eq!(rows.len(), 55, "{out}");
    assert!(rows[0].trim_start().starts_with("A.x "), "{}", rows[0]);
    for row in rows {
        let v: Vec<f64> = row
            .split_whitespace()
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(v[0] <= v[1] && v[0] >= 0.0, "mean ≤ largest: {row}");
    }
}

/// Every command that writes says so, one `wrote FILE: …` line per file (issue 34,
/// item 2), and `--quiet` leaves those lines out.
#[test]
fn every_file_written_is_said_once() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let steps: &[(&[&str], &[&str])] = &[
        (
            &[
                "generate",
                "--mode",
                "sequential",
                "-n",
                "300",
                "-o",
                "d.csv",
            ],
            &["d.csv", "d.layout.json"],
        ),
        (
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
            &["m.stragen"],
        ),
        (
            &[
                "prune",
                "--map",
                "m.stragen",
                "--data",
                "d.csv",
                "-o",
                "p.stragen",
            ],
            &["p.stragen"],
        ),
        (
            &[
                "plan",
                "--map",
                "p.stragen",
                "--from",
                "B.theta2=1.4",
                "--to",
                "B.theta2=0",
                "-o",
                "t.csv",
                "--json",
                "t.json",
                "--max-acceleration",
                "20",
                "--ros",
                "t.yaml",
                "--motors",
                "t-motors.csv",
            ],
            &["t.yaml", "t-motors.csv", "t.csv", "t.json"],
        ),
        (
            &["roadmap", "--map", "p.stragen", "-o", "p.roadmap"],
            &["p.roadmap"],
        ),
        (
            &[
                "complete",
                "--map",
                "p.stragen",
                "--query",
                "B.theta2=0.5",
                "-o",
                "c.csv",
            ],
            &["c.csv"],
        ),
        (
            &["export", "--map", "p.stragen", "-o", "m.json"],
            &["m.json"],
        ),
        (
            &["view", "--trajectory", "t.json", "-o", "v.html"],
            &["v.html"],
        ),
    ];
    for (args, files) in steps {
        let out = Command::new(env!("CARGO_BIN_EXE_stragen"))
            .current_dir(dir)
            .args(*args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let stdout = String::from_utf8(out.stdout).unwrap();
        let said: Vec<&str> = stdout
            .lines()
            .filter_map(|l| l.strip_prefix("wrote "))
            .map(|l| l.split(": ").next().unwrap())
            .collect();
        assert_eq!(said, *files, "{args:?}:\n{stdout}");
        // Each line gives the file's size as it is on disk.
        for file in *files {
            let line = stdout
                .lines()
                .find(|l| l.starts_with(&format!("wrote {file}:")))
                .unwrap();
            assert!(line.ends_with('B'), "{line}");
        }
        let quiet = ok(dir, args);
        assert!(!quiet.contains("wrote "), "{args:?} --quiet:\n{quiet}");
    }
}
