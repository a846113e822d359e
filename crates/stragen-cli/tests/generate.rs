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
        // Options the mode does not use are still checked (issue 13, class 11).
        vec!["--mode", "sequential", "--variation=-1"],
        vec!["--mode", "workspace", "--order", "XYZ"],
        vec!["--mode", "parallel", "--variation", "inf"],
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

fn panda() -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/robots/panda/panda.urdf")
}

#[test]
fn generates_from_a_urdf_the_same_bytes_for_the_same_seed() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let csv = dir.path().join(name);
        let out = stragen()
            .args(["generate", "--urdf"])
            .arg(panda())
            .args([
                "--tip",
                "panda_hand_tcp",
                "--mode",
                "babble",
                "-n",
                "2000",
                "--seed",
                "4",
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
        std::fs::read(&csv).unwrap()
    };
    let a = run("a.csv");
    assert_eq!(a, run("b.csv"));
    let mut reader = csv::Reader::from_reader(&a[..]);
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(header[0], "panda_hand_tcp.x");
    assert_eq!(header[3], "panda_joint1");
    assert_eq!(header.last().unwrap(), "panda_finger_joint1.tau");
    assert_eq!(reader.records().count(), 2000);
    let layout = std::fs::read_to_string(dir.path().join("a.layout.json")).unwrap();
    assert!(layout.contains("\"torques\""));
}

#[test]
fn urdf_errors_exit_1_with_one_line_and_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.urdf");
    std::fs::write(
        &bad,
        "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/></robot>",
    )
    .unwrap();
    let cases: Vec<(Vec<std::ffi::OsString>, &str)> = vec![
        (
            vec![
                "--urdf".into(),
                panda().into(),
                "--tip".into(),
                "nope".into(),
            ],
            "no link `nope`",
        ),
        (vec!["--urdf".into(), bad.clone().into()], "root links"),
        (
            vec!["--urdf".into(), dir.path().join("none.urdf").into()],
            "cannot read",
        ),
        (
            vec![
                "--urdf".into(),
                panda().into(),
                "--mode".into(),
                "sequential".into(),
            ],
            "Kanguera hand mode",
        ),
        (
            vec!["--urdf".into(), panda().into(), "--grip".into(), "2".into()],
            "--grip applies",
        ),
        (vec!["--mode".into(), "sweep".into()], "need a robot"),
        (vec!["--tip".into(), "palm".into()], "--tip applies"),
        (
            vec![
                "--urdf".into(),
                panda().into(),
                "--mode".into(),
                "babble".into(),
                "--period".into(),
                "0".into(),
            ],
            "period",
        ),
        (
            vec![
                "--urdf".into(),
                panda().into(),
                "--mode".into(),
                "sweep".into(),
                "--period=-3".into(),
            ],
            "period",
        ),
    ];
    for (args, message) in cases {
        let csv = dir.path().join("out.csv");
        let out = stragen()
            .arg("generate")
            .args(&args)
            .arg("-o")
            .arg(&csv)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(
            stderr.contains(message) && stderr.lines().count() == 1,
            "{args:?}: {stderr}"
        );
        assert!(!csv.exists(), "{args:?} left a file");
    }
}
