//! Non-finite arithmetic (issue 13, class 1): values whose normalization or distances
//! would overflow are typed errors naming the column, never a panic or a silent
//! infinity.

mod common;

use common::{fails, run};

#[test]
fn overflowing_values_are_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(
        dir.join("l.json"),
        r#"{"groups": [{"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#,
    )
    .unwrap();
    let rows: String = (0..100)
        .map(|i| format!("{},{}\n", f64::from(i) / 99.0, f64::from(i % 7) / 6.0))
        .collect();
    std::fs::write(dir.join("d.csv"), format!("x,y\n{rows}")).unwrap();
    let (code, stderr) = run(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "l.json",
            "-o",
            "m.stragen",
            "--p",
            "0.05",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    // One value far outside the map's range: validation and pruning refuse it.
    std::fs::write(dir.join("far.csv"), format!("x,y\n{rows}1e300,0.5\n")).unwrap();
    fails(
        dir,
        &["validate", "--map", "m.stragen", "--data", "far.csv"],
        "column `x`",
    );
    fails(
        dir,
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "far.csv",
            "-o",
            "p.stragen",
        ],
        "column `x`",
    );
    // A column whose range overflows f64.
    std::fs::write(dir.join("wide.csv"), "x,y\n-1e308,0\n1e308,1\n0,0.5\n").unwrap();
    fails(
        dir,
        &[
            "train",
            "--data",
            "wide.csv",
            "--layout",
            "l.json",
            "-o",
            "w.stragen",
        ],
        "wide.csv: column `x`: the range of its values, -1e308 to 1e308, overflows",
    );
    // Noise is bounded.
    fails(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "l.json",
            "-o",
            "n.stragen",
            "--noise",
            "1e300",
        ],
        "noise",
    );
    // A query beyond every finite distance.
    fails(
        dir,
        &["complete", "--map", "m.stragen", "--query", "x=1e300"],
        "outside",
    );
    assert!(
        !dir.join("p.stragen").exists()
            && !dir.join("w.stragen").exists()
            && !dir.join("n.stragen").exists()
    );
}
