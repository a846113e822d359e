//! `stragen generate` end to end: files, exit codes, error lines.

use std::process::Command;

fn stragen() -> Command {
    Command::new(env!("CARGO_BIN_EXE_stragen"))
}

#[test]
fn generates_csv_and_layout() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("sim1.csv");
    let out = stragen()
        .args([
            "generate",
            "--mode",
            "sequential",
            "-n",
            "100",
            "--order",
            "BCDEA",
            "-o",
        ])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut reader = csv::Reader::from_path(&csv).unwrap();
    assert_eq!(reader.headers().unwrap().len(), 55);
    assert_eq!(reader.records().count(), 100);
    assert!(dir.path().join("sim1.layout.json").exists());
}

#[test]
fn bad_usage_exits_2() {
    let out = stragen()
        .args(["generate", "--mode", "spiral", "-o", "x.csv"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = stragen().args(["generate"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "--out is required");
}

#[test]
fn bad_input_exits_1_with_one_line_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("never.csv");
    for args in [
        vec!["-n", "0"],
        vec!["--grip", "NaN"],
        vec!["--palm", "0,NaN,0"],
        vec!["--mode", "sequential", "--order", "ABCDA"],
    ] {
        let out = stragen()
            .arg("generate")
            .args(&args)
            .arg("-o")
            .arg(&csv)
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.starts_with("stragen: error: "), "{stderr}");
        assert!(!csv.exists());
    }
    let unwritable = dir.path().join("missing/dir/out.csv");
    let out = stragen()
        .args(["generate", "-n", "5", "-o"])
        .arg(&unwritable)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing/dir/out.csv"));
}
