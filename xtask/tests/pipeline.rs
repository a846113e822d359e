//! `cargo xtask pipeline --small` into a temporary folder: every output exists and
//! parses, and the report has both simulations.

use std::path::Path;
use std::process::Command;

fn csv_rows(path: &Path) -> usize {
    let mut reader =
        csv::Reader::from_path(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut rows = 0;
    for record in reader.records() {
        record.unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        rows += 1;
    }
    rows
}

#[test]
fn small_pipeline_writes_every_file() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let status = Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(["pipeline", "--small", "--no-release", "--out"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());

    // 1. The hand.
    let urdf = std::fs::read_to_string(out.join("hand/kanguera.urdf")).unwrap();
    let robot = urdf_rs::read_from_string(&urdf).unwrap();
    assert_eq!(robot.links.len(), 41);
    assert!(csv_rows(&out.join("hand/cam_profiles.csv")) > 16 * 2 * 90);
    assert_eq!(csv_rows(&out.join("hand/cam_vs_pulley.csv")), 16 * 2 * 101);

    // 2. The data sets.
    assert_eq!(csv_rows(&out.join("data/sim1.csv")), 200);
    assert_eq!(csv_rows(&out.join("data/sim2.csv")), 300);
    for sim in ["sim1", "sim2"] {
        let layout: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(out.join(format!("data/{sim}.layout.json"))).unwrap(),
        )
        .unwrap();
        assert_eq!(layout["groups"].as_array().unwrap().len(), 3);
    }

    // 3. The maps.
    for name in ["sim1", "sim1-preserve", "sim2", "sim2-preserve"] {
        let bytes = std::fs::read(out.join(format!("maps/{name}.stragen"))).unwrap();
        assert_eq!(&bytes[..8], b"STRAGEN\x1a");
    }

    // 4. Trajectories: every JSON has its CSV with one row per row and its motor angles;
    // the ends are the data's fist and open hand themselves (every joint given), joined
    // to their nodes; every row the hand's model at its joints.
    let mut trajectories = 0;
    for entry in std::fs::read_dir(out.join("trajectories")).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let t: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
            let points = t["nodes"].as_array().unwrap().len();
            assert_eq!(t["hops"].as_u64().unwrap() as usize + 1, points);
            assert!(t["costs"].as_array().unwrap().len() == 3);
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let rows = t["rows"].as_array().unwrap().len();
            let kinds = t["row_kinds"].as_array().unwrap();
            assert_eq!(kinds.iter().filter(|k| *k == "node").count(), points);
            assert_eq!(
                (&kinds[0], &kinds[rows - 1]),
                (&"start".into(), &"target".into())
            );
            assert_eq!(t["robot"], "the Kanguera hand");
            assert_eq!(csv_rows(&path.with_extension("csv")), rows);
            assert_eq!(
                csv_rows(&path.with_file_name(format!("{stem}-motors.csv"))),
                rows
            );
            trajectories += 1;
        }
    }
    assert!(trajectories >= 8, "{trajectories} trajectories");

    // 5. The hand in MuJoCo: every fist → open trajectory replayed, its fingertips MuJoCo's.
    let replay: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("hand/mujoco-replay.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(replay["bodies"], 42, "the tips are kept");
    let cases = replay["cases"].as_array().unwrap();
    assert!(!cases.is_empty());
    for case in cases {
        assert!(case["tip_deviation"].as_f64().unwrap() < 1e-9, "{case}");
    }

    // 6. Plots: PNG and SVG of each.
    let plots: Vec<_> = std::fs::read_dir(out.join("plots"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    for name in [
        "training",
        "cam-profile",
        "cam-vs-pulley",
        "angles-sim1",
        "fingertips-sim1",
        "map-sim1",
        "pruning-sim1",
        "pruning-sim2",
        "validation-sim1",
    ] {
        let png = std::fs::read(out.join(format!("plots/{name}.png"))).unwrap();
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}.png");
        let svg = std::fs::read_to_string(out.join(format!("plots/{name}.svg"))).unwrap();
        assert!(svg.trim_start().starts_with("<svg"), "{name}.svg");
    }
    // No temporary of an atomic write is left anywhere in the output (their names start
    // with `fsio::TEMP_PREFIX`).
    fn temporaries(dir: &std::path::Path, found: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                temporaries(&path, found);
            } else if path
                .file_name()
                .unwrap()
                .to_string_lossy()
                .starts_with(stragen_groups::fsio::TEMP_PREFIX)
            {
                found.push(path);
            }
        }
    }
    let mut left = Vec::new();
    temporaries(&out, &mut left);
    assert!(left.is_empty(), "temporary files left: {left:?}");
    assert!(!plots.is_empty());

    // 7. The report.
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## The result: the paper's table beside ours"));
    for row in [
        "| simulation 1 (L = 200, P = 1 %), either pruning | 425 / ",
        "| simulation 2, `preserve_connectivity` | 600 / ",
    ] {
        assert!(report.contains(row), "report lacks `{row}`");
    }
    assert!(report.contains("## Run times"));
    assert!(report.contains("## The hand in MuJoCo"));
    assert!(
        report.contains("](plots/map-sim1.png)"),
        "the plots are images in the report"
    );

    // 8. The viewer pages and report.html: the report's text, and a viewer per robot
    // whose data is in place of its placeholder (the browser test opens them).
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("the paper&rsquo;s table beside ours")
            || html.contains("the paper's table beside ours")
    );
    // Each robot's viewer page in a frame (the pages beside it hold the frames' poses):
    // the report stays small.
    assert_eq!(html.matches(r#"<iframe class="report-viewer""#).count(), 2);
    assert!(html.contains(r#"src="view/hand.html""#) && html.contains(r#"src="view/panda.html""#));
    assert!(!html.contains("<!-- viewer:"), "every placeholder replaced");
    assert!(
        html.len() < 5_000_000,
        "report.html is {} bytes",
        html.len()
    );
    // It leads with the result: the paper's table is the first table.
    let first_table = html.find("<table").unwrap();
    assert!(
        html[..first_table].contains("The result: the paper"),
        "the paper's table comes first"
    );
    assert!(
        html[first_table..].starts_with("<table")
            && html[first_table..first_table + 2000].contains("425 / ")
    );
    for page in ["view/hand.html", "view/panda.html"] {
        let text = std::fs::read_to_string(out.join(page)).unwrap();
        assert_eq!(
            text.matches(r#"<script type="application/json" class="sv-data">"#)
                .count(),
            1,
            "{page}"
        );
    }
}
