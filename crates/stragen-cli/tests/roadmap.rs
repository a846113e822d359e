//! `stragen plan --planner roadmap`, `--shortcut` and `--strict` through the binary.

mod common;
use common::{fails, ok, plan_args, run, trained};

fn rows(path: &std::path::Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn roadmap_and_shortcut_plans_write_known_rows() {
    let tmp = trained();
    let dir = tmp.path();
    ok(
        dir,
        &plan_args(&[
            "--planner",
            "roadmap",
            "--criterion",
            "angles",
            "-o",
            "r.csv",
        ]),
    );
    ok(
        dir,
        &plan_args(&["--shortcut", "-o", "s.csv", "--json", "s.json"]),
    );
    ok(
        dir,
        &plan_args(&[
            "--planner",
            "roadmap",
            "--k",
            "4",
            "--shortcut",
            "-o",
            "rs.csv",
        ]),
    );
    for file in ["r.csv", "s.csv", "rs.csv"] {
        let table = rows(&dir.join(file));
        assert_eq!(table[0][..2], ["step".to_owned(), "node".to_owned()]);
        // Both ends are nodes; rows between may be segment samples (no node).
        assert!(!table[1][1].is_empty() && !table[table.len() - 1][1].is_empty());
        assert!(table.len() >= 3, "{file}: {} rows", table.len());
    }
    let json = std::fs::read_to_string(dir.join("s.json")).unwrap();
    assert!(json.contains("\"shortcut\": true") && json.contains("\"row_nodes\""));
    // --k belongs to the roadmap planner.
    fails(
        dir,
        &plan_args(&["--k", "5"]),
        "--k applies to --planner roadmap only",
    );
    fails(
        dir,
        &plan_args(&["--planner", "roadmap", "--k", "0"]),
        "roadmap: k = 0",
    );
}

#[test]
fn a_far_query_warns_and_strict_refuses_it() {
    let tmp = trained();
    let dir = tmp.path();
    // θ2 of finger B far beyond anything trained (the data set sweeps 0 … 1.57 rad).
    let far = [
        "plan",
        "--map",
        "m.stragen",
        "--from",
        "B.theta2=40",
        "--to",
        "B.theta2=0",
    ];
    let (code, stderr) = run(dir, &far);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: the start query is") && stderr.contains("threshold"),
        "{stderr}"
    );
    let mut strict = far.to_vec();
    strict.push("--strict");
    fails(dir, &strict, "the start query is");
}
