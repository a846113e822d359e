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
