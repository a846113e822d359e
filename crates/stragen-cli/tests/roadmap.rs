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
    // --k belongs to the roadmap planner, --criterion to the two with an edge cost: the
    // library's one check (stragen_plan::Method::resolve), as Python's.
    for (planner, option, value) in [
        ("diffusion", "--k", "5"),
        ("optimal", "--k", "24"),
        ("diffusion", "--criterion", "angles"),
    ] {
        let name = option.trim_start_matches('-');
        fails(
            dir,
            &plan_args(&["--planner", planner, option, value]),
            &format!("--planner {planner}: {name} does not apply to the {planner} planner"),
        );
    }
    fails(
        dir,
        &plan_args(&["--planner", "roadmap", "--k", "0"]),
        "k = 0: a roadmap offers each node to between 1 and 256 neighbours",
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

#[test]
fn a_roadmap_built_once_is_reused_by_plan_and_refused_for_another_map() {
    let tmp = trained();
    let dir = tmp.path();
    ok(
        dir,
        &[
            "roadmap",
            "--map",
            "m.stragen",
            "--k",
            "6",
            "-o",
            "m.roadmap",
        ],
    );
    assert!(dir.join("m.roadmap").is_file());
    ok(
        dir,
        &plan_args(&["--planner", "roadmap", "--k", "6", "-o", "built.csv"]),
    );
    ok(
        dir,
        &plan_args(&[
            "--planner",
            "roadmap",
            "--roadmap",
            "m.roadmap",
            "-o",
            "read.csv",
        ]),
    );
    assert_eq!(rows(&dir.join("built.csv")), rows(&dir.join("read.csv")));
    fails(
        dir,
        &plan_args(&["--planner", "roadmap", "--k", "5", "--roadmap", "m.roadmap"]),
        "was built with k = 6",
    );
    fails(
        dir,
        &plan_args(&["--roadmap", "m.roadmap"]),
        "--roadmap applies to --planner roadmap only",
    );
    // The map retrained (another seed): the roadmap is stale, and refused.
    common::train(dir, &["--seed", "9"]);
    fails(
        dir,
        &plan_args(&["--planner", "roadmap", "--roadmap", "m.roadmap"]),
        "the roadmap was built on a map of",
    );
    // Its output is never one of its inputs.
    fails(
        dir,
        &["roadmap", "--map", "m.stragen", "-o", "m.stragen"],
        "refusing to overwrite it",
    );
}

#[test]
fn the_summary_counts_the_rows_written() {
    let tmp = trained();
    let dir = tmp.path();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args(plan_args(&["--shortcut", "-o", "s.csv"]))
        .output()
        .unwrap();
    assert!(out.status.success());
    let said = String::from_utf8_lossy(&out.stdout);
    let written = rows(&dir.join("s.csv")).len() - 1;
    assert!(
        said.contains(&format!(": {written} rows (")),
        "{said} for {written} rows"
    );
}
