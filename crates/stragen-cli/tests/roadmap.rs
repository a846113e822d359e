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
        assert_eq!(table[0][..4], ["step", "node", "row", "values"]);
        // The partial start is its node; the target (B.θ2 = 0, the start's other joints
        // kept) gives every joint, so it is the last row itself; rows between are nodes
        // or segment samples. Every row is the hand's model at its joints.
        let last = &table[table.len() - 1];
        assert!(!table[1][1].is_empty() && table[1][2] == "node", "{file}");
        assert!(
            last[1].is_empty() && last[2] == "target",
            "{file}: {last:?}"
        );
        assert!(table[1..].iter().all(|r| r[3] == "model"), "{file}");
        assert!(table.len() >= 3, "{file}: {} rows", table.len());
    }
    let json = std::fs::read_to_string(dir.join("s.json")).unwrap();
    assert!(json.contains("\"shortcut\": true") && json.contains("\"row_nodes\""));
    // --smooth [length|corners]: the same plan's corners moved inside the known set, said
    // in the JSON; moved corners are `via` rows, computed by the model like every other.
    for (mode, file) in [(None, "sm"), (Some("corners"), "smc")] {
        let (csv, json) = (format!("{file}.csv"), format!("{file}.json"));
        let mut args = vec![
            "--planner",
            "roadmap",
            "--criterion",
            "angles",
            "--shortcut",
        ];
        args.push("--smooth");
        args.extend(mode);
        args.extend(["-o", &csv, "--json", &json]);
        ok(dir, &plan_args(&args));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join(&json)).unwrap()).unwrap();
        let smoothing = &json["smoothing"];
        assert_eq!(smoothing["mode"], mode.unwrap_or("length"));
        let (before, after) = (
            smoothing["before"].as_f64().unwrap(),
            smoothing["after"].as_f64().unwrap(),
        );
        assert!(after <= before, "{smoothing}");
        let table = rows(&dir.join(&csv));
        let vias = table[1..].iter().filter(|r| r[2] == "via").count();
        assert_eq!(vias as u64, smoothing["vias"].as_u64().unwrap());
        assert!(table[1..].iter().all(|r| r[3] == "model"));
        assert_eq!(table.last().unwrap()[2], "target");
    }
    // A mode it does not know is a usage error (exit 2) naming the ones it does.
    let (code, stderr) = run(dir, &plan_args(&["--shortcut", "--smooth", "round"]));
    assert_eq!(code, Some(2), "{stderr}");
    assert!(
        stderr.contains("[possible values: length, corners]"),
        "{stderr}"
    );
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
    // θ2 of finger B far beyond its limit (the hand's joints stop at 1.57 rad): no state
    // of the hand, refused with or without --strict.
    let plan = |from: &'static str| {
        [
            "plan",
            "--map",
            "m.stragen",
            "--from",
            from,
            "--to",
            "B.theta2=0",
        ]
    };
    fails(
        dir,
        &plan("B.theta2=40"),
        "the start's `B.theta2` = 40 is outside the joint's limits",
    );
    // Fingers B and C half closed together: the data (one digit at a time) never had
    // it, so training on it would insert a node — a warning, or with --strict an error.
    let unknown = plan("B.theta2=0.7,C.theta2=0.7");
    let (code, stderr) = run(dir, &unknown);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: the start is not a state the map knows: on subgroup")
            && stderr.contains("beyond the map's threshold"),
        "{stderr}"
    );
    let mut strict = unknown.to_vec();
    strict.push("--strict");
    fails(
        dir,
        &strict,
        "the start is not a state the map knows: on subgroup",
    );
    // One column of 55 matches many nodes as well: the plan says which it took.
    let (_, stderr) = run(dir, &plan("B.theta2=1.48"));
    assert!(
        stderr.contains("warning: the start matches") && stderr.contains("give more columns"),
        "{stderr}"
    );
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

/// Two clusters on a line joined by five samples across the gap: the map's edges join
/// them, its known segments do not.
fn two_clusters(dir: &std::path::Path) {
    let mut csv = String::from("x\n");
    for i in 0..300 {
        csv += &format!("{}\n", 0.1 * f64::from(i) / 299.0);
    }
    for i in 1..6 {
        csv += &format!("{}\n", 0.1 + 0.8 * f64::from(i) / 6.0);
    }
    for i in 0..300 {
        csv += &format!("{}\n", 0.9 + 0.1 * f64::from(i) / 299.0);
    }
    std::fs::write(dir.join("g.csv"), csv).unwrap();
    std::fs::write(
        dir.join("g.layout.json"),
        r#"{"groups": [{"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    ok(
        dir,
        &[
            "train",
            "--data",
            "g.csv",
            "--layout",
            "g.layout.json",
            "--p",
            "0.02",
            "-o",
            "g.stragen",
        ],
    );
}

/// `stragen plan` on the two clusters' map, across the gap: the diffusion planner, or
/// with `roadmap` the roadmap planner (k = 4); then `extra`.
fn across_the_gap<'a>(roadmap: bool, extra: &[&'a str]) -> Vec<&'a str> {
    let base = [
        "plan",
        "--map",
        "g.stragen",
        "--from",
        "x=0.05",
        "--to",
        "x=0.95",
    ];
    let planner: &[&str] = if roadmap {
        &["--planner", "roadmap", "--k", "4"]
    } else {
        &[]
    };
    [&base[..], planner, extra].concat()
}

/// The `unknown.length` of a plan's JSON.
fn unknown_length(dir: &std::path::Path, json: &str) -> Option<f64> {
    let text = std::fs::read_to_string(dir.join(json)).unwrap();
    let value: serde_json::Value = serde_json::from_str(&text).unwrap();
    value["unknown"]["length"].as_f64()
}

#[test]
fn unknown_motion_is_said_refused_under_strict_and_a_tolerance_widens_the_known_set() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    two_clusters(dir);
    let (code, stderr) = run(
        dir,
        &across_the_gap(true, &["--json", "p.json", "-o", "p.csv"]),
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("outside the states the map knows"),
        "{stderr}"
    );
    let length = unknown_length(dir, "p.json").unwrap();
    assert!(length > 0.5 && length < 0.8, "{length}");
    fails(
        dir,
        &across_the_gap(true, &["--strict", "-o", "s.csv"]),
        "no path of known segments joins the start to the target",
    );
    assert!(!dir.join("s.csv").exists());
    // Ten thresholds (0.2) reach across the gap's samples (0.13 apart): all known.
    let wide = [
        "--tolerance",
        "10",
        "--strict",
        "--json",
        "t.json",
        "-o",
        "t.csv",
    ];
    let (code, stderr) = run(dir, &across_the_gap(true, &wide));
    assert_eq!(code, Some(0), "{stderr}");
    assert_eq!(unknown_length(dir, "t.json"), Some(0.0));
    fails(
        dir,
        &across_the_gap(true, &["--tolerance", "0"]),
        "--tolerance: tolerance = 0",
    );
    fails(
        dir,
        &across_the_gap(false, &["--tolerance", "2"]),
        "--tolerance: tolerance does not apply to the diffusion planner",
    );
    // A roadmap file keeps its tolerance.
    let build = [
        "roadmap",
        "--map",
        "g.stragen",
        "--k",
        "4",
        "--tolerance",
        "10",
        "-o",
        "g.roadmap",
    ];
    ok(dir, &build);
    ok(
        dir,
        &across_the_gap(true, &["--roadmap", "g.roadmap", "--strict", "-o", "r.csv"]),
    );
    fails(
        dir,
        &across_the_gap(true, &["--roadmap", "g.roadmap", "--tolerance", "1"]),
        "was built with --tolerance 10",
    );
}
