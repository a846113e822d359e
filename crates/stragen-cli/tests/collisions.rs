//! `stragen generate --collision-free`, `plan --collisions`, `check` and `srdf` end to
//! end on the Panda: files, figures, exit codes, error lines.

mod common;
use common::{fails, ok, run};
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots")
}

fn panda() -> String {
    fixtures().join("panda/panda.urdf").display().to_string()
}

fn packages() -> String {
    fixtures().join("packages").display().to_string()
}

/// Babbled Panda data (with or without `--collision-free`) and a map of it.
fn panda_map(dir: &Path, free: bool) {
    let mut args = vec![
        "generate",
        "--urdf",
        &*Box::leak(panda().into_boxed_str()),
        "--tip",
        "panda_hand_tcp",
        "--mode",
        "babble",
        "--period",
        "300",
        "-n",
        "1500",
        "-o",
        "d.csv",
    ];
    let pp = Box::leak(packages().into_boxed_str());
    if free {
        args.extend(["--collision-free", "--package-path", pp]);
    }
    ok(dir, &args);
    ok(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "--zeta",
            "angles",
            "--eta",
            "angles",
            "--p",
            "0.05",
            "-o",
            "m.stragen",
        ],
    );
}

/// Header + data row `i` of `d.csv` into `name`.
fn row_file(dir: &Path, i: usize, name: &str) {
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap();
    let row = lines.nth(i).unwrap();
    std::fs::write(dir.join(name), format!("{header}\n{row}\n")).unwrap();
}

#[test]
fn collision_free_data_checks_clean_and_plans_with_collisions_check_clean() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    panda_map(dir, true);
    let pp = packages();
    ok(
        dir,
        &[
            "check",
            "d.csv",
            "--layout",
            "d.layout.json",
            "--rows-only",
            "--package-path",
            &pp,
        ],
    );
    row_file(dir, 10, "a.csv");
    row_file(dir, 1400, "b.csv");
    for planner in ["diffusion", "optimal", "roadmap"] {
        let out = format!("{planner}.csv");
        let json = format!("{planner}.json");
        ok(
            dir,
            &[
                "plan",
                "--map",
                "m.stragen",
                "--from",
                "a.csv",
                "--to",
                "b.csv",
                "--planner",
                planner,
                "--collisions",
                "--package-path",
                &pp,
                "-o",
                &out,
                "--json",
                &json,
            ],
        );
        // The CSV and the JSON, checked: every row and segment free.
        ok(
            dir,
            &["check", &out, "--map", "m.stragen", "--package-path", &pp],
        );
        ok(
            dir,
            &["check", &json, "--map", "m.stragen", "--package-path", &pp],
        );
    }
}

#[test]
fn check_finds_the_babbled_collisions_and_writes_them() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    panda_map(dir, false);
    let pp = packages();
    let (code, stderr) = run(
        dir,
        &[
            "check",
            "d.csv",
            "--layout",
            "d.layout.json",
            "--rows-only",
            "--package-path",
            &pp,
            "--json",
            "c.json",
        ],
    );
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("rows collide"), "{stderr}");
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("c.json")).unwrap()).unwrap();
    let hits = report["rows_in_collision"].as_u64().unwrap();
    assert!(hits > 0 && hits < 1500, "{report}");
    assert_eq!(report["collisions"].as_array().unwrap().len() as u64, hits);
    let first = &report["collisions"][0]["contacts"][0];
    assert!(first["depth"].as_f64().unwrap() > 0.0, "{first}");
}

#[test]
fn srdf_writes_the_matrix_moveit_computes() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let pp = packages();
    ok(
        dir,
        &[
            "srdf",
            "--urdf",
            &panda(),
            "--package-path",
            &pp,
            "-o",
            "panda.srdf",
        ],
    );
    let text = std::fs::read_to_string(dir.join("panda.srdf")).unwrap();
    assert_eq!(text.matches("<disable_collisions").count(), 35, "{text}");
    assert!(text.contains(
        r#"<disable_collisions link1="panda_link0" link2="panda_link1" reason="Adjacent"/>"#
    ));
    // It is read back by plan --srdf (and an SRDF naming a link the robot lacks is not).
    std::fs::write(
        dir.join("bad.srdf"),
        "<robot name=\"panda\">\n  <disable_collisions link1=\"panda_link0\" link2=\"wing\"/>\n</robot>\n",
    )
    .unwrap();
    panda_map(dir, false);
    row_file(dir, 0, "a.csv");
    row_file(dir, 700, "b.csv");
    fails(
        dir,
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "a.csv",
            "--to",
            "b.csv",
            "--collisions",
            "--package-path",
            &pp,
            "--srdf",
            "bad.srdf",
        ],
        "bad.srdf:2: link2=\"wing\": the robot `panda` has no such link",
    );
}

#[test]
fn bad_collision_input_is_a_clear_error() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    panda_map(dir, false);
    row_file(dir, 0, "a.csv");
    row_file(dir, 700, "b.csv");
    let plan = [
        "plan",
        "--map",
        "m.stragen",
        "--from",
        "a.csv",
        "--to",
        "b.csv",
    ];
    // Options of --collisions without it.
    let pp: &'static str = Box::leak(packages().into_boxed_str());
    let with = |extra: &[&'static str]| [&plan[..], extra].concat();
    fails(
        dir,
        &with(&["--scene", "s.json"]),
        "--scene needs --collisions",
    );
    // No package path: the mesh, its link and the URDF's line.
    fails(
        dir,
        &with(&["--collisions"]),
        "link `panda_link0`: collision mesh `package://example-robot-data/robots/panda_description/meshes/collision/link0.stl` not found",
    );
    let (_, stderr) = run(dir, &with(&["--collisions"]));
    assert!(stderr.contains("panda.urdf:"), "{stderr}");
    // A scene with a bad field: file, line, field.
    std::fs::write(
        dir.join("s.json"),
        "{\"obstacles\": [\n {\"name\": \"t\", \"box\": [1, 2]}]}",
    )
    .unwrap();
    fails(
        dir,
        &with(&["--collisions", "--package-path", pp, "--scene", "s.json"]),
        "s.json:2: at `obstacles[0].box`",
    );
    // A table through the whole workspace: the start is in collision with it.
    std::fs::write(
        dir.join("wall.json"),
        r#"{"obstacles": [{"name": "wall", "box": [4, 4, 4], "xyz": [0, 0, 0]}]}"#,
    )
    .unwrap();
    fails(
        dir,
        &with(&["--collisions", "--package-path", pp, "--scene", "wall.json"]),
        "the start is refused by the collisions check",
    );
    // Nothing was written by the failures.
    assert!(!dir.join("out.csv").exists());
}
