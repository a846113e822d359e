//! Every read is bounded (issue 13, classes 6 and 10): an endless or huge file as a
//! layout, map, URDF or query fails at its limit with a message, quickly and in bounded
//! memory; a query file is one row.

mod common;

use common::{fails, ok, trained};

#[test]
fn endless_and_huge_inputs_fail_at_their_limits() {
    let tmp = trained();
    let dir = tmp.path();
    // A 3 GiB sparse file: nothing is read beyond what decides.
    let sparse = dir.join("sparse.bin");
    std::fs::File::create(&sparse)
        .unwrap()
        .set_len(3 << 30)
        .unwrap();
    let sparse = sparse.to_str().unwrap();
    fails(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "/dev/zero",
            "-o",
            "x.stragen",
        ],
        "larger than the limit",
    );
    fails(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            sparse,
            "-o",
            "x.stragen",
        ],
        "larger than the limit",
    );
    fails(
        dir,
        &["inspect", "--map", "/dev/zero"],
        "not a STRAGEN map file",
    );
    fails(dir, &["inspect", "--map", sparse], "not a STRAGEN map file");
    fails(
        dir,
        &["generate", "--urdf", "/dev/zero", "-o", "u.csv"],
        "larger than the limit",
    );
    fails(
        dir,
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            sparse,
            "--to",
            "B.theta2=0",
        ],
        "larger than the limit",
    );
    assert!(!dir.join("x.stragen").exists() && !dir.join("u.csv").exists());
}

#[test]
fn a_query_file_is_one_row_of_bounded_lines() {
    let tmp = trained();
    let dir = tmp.path();
    std::fs::write(dir.join("one.csv"), "B.theta2\n1.4\n").unwrap();
    ok(
        dir,
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "one.csv",
            "--to",
            "B.theta2=0",
        ],
    );
    std::fs::write(dir.join("two.csv"), "B.theta2\n1.4\n0.2\n").unwrap();
    fails(
        dir,
        &[
            "plan",
            "--map",
            "m.stragen",
            "--from",
            "two.csv",
            "--to",
            "B.theta2=0",
        ],
        "a query is one row",
    );
    std::fs::write(
        dir.join("long.csv"),
        format!("B.theta2\r{}\r", "1".repeat(1_100_000)),
    )
    .unwrap();
    fails(
        dir,
        &["complete", "--map", "m.stragen", "--query", "long.csv"],
        "long.csv, line 2: longer than",
    );
}

#[test]
fn a_trajectory_is_read_back_as_a_query_by_its_first_or_last_row() {
    let tmp = trained();
    let dir = tmp.path();
    let plan = |from: &str, to: &str, out: &str, extra: &[&str]| {
        let mut args = vec![
            "plan",
            "--map",
            "m.stragen",
            "--from",
            from,
            "--to",
            to,
            "-o",
            out,
        ];
        args.extend_from_slice(extra);
        ok(dir, &args);
        std::fs::read_to_string(dir.join(out)).unwrap()
    };
    let first = plan("B.theta2=1.4", "B.theta2=0", "t1.csv", &[]);
    // The next plan starts where the first one ended.
    let second = plan(
        "t1.csv",
        "B.theta2=1.4",
        "t2.csv",
        &["--from-row", "last", "--max-speed", "1"],
    );
    let last_row = |text: &str| -> Vec<String> {
        text.lines()
            .last()
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect()
    };
    let first_row = |text: &str| -> Vec<String> {
        text.lines()
            .nth(1)
            .unwrap()
            .split(',')
            .map(str::to_owned)
            .collect()
    };
    // Same node (column 2 is `node`); the timed file's own first row is read back too.
    assert_eq!(last_row(&first)[1], first_row(&second)[1]);
    let third = plan(
        "t2.csv",
        "t2.csv",
        "t3.csv",
        &["--from-row", "first", "--to-row", "last"],
    );
    assert_eq!(first_row(&third)[1], first_row(&second)[1]);
    assert_eq!(last_row(&third)[1], last_row(&second)[1]);
    // Without a row, a trajectory is refused, naming the line of the second row.
    fails(
        dir,
        &["complete", "--map", "m.stragen", "--query", "t1.csv"],
        "t1.csv, line 3: a query is one row",
    );
    ok(
        dir,
        &[
            "complete",
            "--map",
            "m.stragen",
            "--query",
            "t1.csv",
            "--query-row",
            "last",
        ],
    );
    // A row of something that is not a file is an error, not ignored.
    fails(
        dir,
        &[
            "complete",
            "--map",
            "m.stragen",
            "--query",
            "B.theta2=1",
            "--query-row",
            "last",
        ],
        "a row can only be chosen in a query file",
    );
}

#[test]
fn a_query_path_that_is_not_a_regular_file_is_refused_as_such() {
    let tmp = trained();
    let dir = tmp.path();
    fails(
        dir,
        &["complete", "--map", "m.stragen", "--query", "/dev/zero"],
        "/dev/zero is not a regular file",
    );
    fails(
        dir,
        &["complete", "--map", "m.stragen", "--query", "."],
        ". is not a regular file",
    );
}

#[test]
fn negative_numbers_are_values_and_checked_as_such() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Not a usage error (exit 2): the value reaches its check.
    fails(
        dir,
        &[
            "generate",
            "--mode",
            "sequential",
            "--variation",
            "-1",
            "-n",
            "5",
            "-o",
            "v.csv",
        ],
        "variation = -1 is invalid",
    );
    // A count that cannot be negative is a usage error naming the value, not a flag.
    let (code, stderr) = common::run(
        dir,
        &[
            "generate",
            "--mode",
            "sequential",
            "-n",
            "-5",
            "-o",
            "v.csv",
        ],
    );
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("invalid value '-5'"), "{stderr}");
}

#[test]
fn a_huge_or_endless_trajectory_for_view_fails_at_its_limit() {
    let tmp = trained();
    let dir = tmp.path();
    let sparse = dir.join("huge.json");
    std::fs::File::create(&sparse)
        .unwrap()
        .set_len(3 << 30)
        .unwrap();
    for path in [sparse.to_str().unwrap(), "/dev/zero"] {
        let (code, stderr) = common::run(dir, &["view", "--trajectory", path, "-o", "v.html"]);
        assert_eq!(code, Some(1), "{stderr}");
        // A file is refused by its size; a device is parsed as it is read (NUL bytes are
        // no JSON: refused at the first).
        assert!(
            stderr.contains("larger than the limit")
                || stderr.contains("/dev/zero, line 1: expected value"),
            "{stderr}"
        );
        assert!(!dir.join("v.html").exists());
    }
}
