//! `stragen plan --max-speed`: the speed applies to the group named `angles` unless
//! `--speed-group` names another; the times land in the CSV.

mod common;
use common::{fails, ok, plan_args, trained};

#[test]
fn max_speed_times_the_angles_group_by_default() {
    let tmp = trained();
    let dir = tmp.path();
    ok(dir, &plan_args(&["--max-speed", "0.5", "-o", "a.csv"]));
    ok(
        dir,
        &plan_args(&[
            "--max-speed",
            "0.5",
            "--speed-group",
            "angles",
            "-o",
            "b.csv",
        ]),
    );
    let a = std::fs::read_to_string(dir.join("a.csv")).unwrap();
    let b = std::fs::read_to_string(dir.join("b.csv")).unwrap();
    assert!(a.starts_with("step,node,time_s,"), "{}", &a[..40]);
    assert_eq!(a, b, "the default is the group named angles");
    // The largest angle step over its time is the speed, never more.
    let rows = timed_rows(&a);
    let cells: Vec<&str> = a.lines().next().unwrap().split(',').collect();
    assert_eq!(cells[2..5], ["time_s", "row", "values"]);
    let header: Vec<&str> = std::iter::once(cells[2])
        .chain(cells[5..].iter().copied())
        .collect();
    let angles: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.contains(".theta"))
        .map(|(k, _)| k)
        .collect();
    for w in rows.windows(2) {
        let dt = w[1][0] - w[0][0];
        let step = angles
            .iter()
            .map(|&k| (w[1][k] - w[0][k]).abs())
            .fold(0.0, f64::max);
        assert!(
            step <= 0.5 * dt * (1.0 + 1e-9) + 1e-12,
            "{step} rad in {dt} s"
        );
    }
    // Another group by name, and --speed-group alone is an error, not ignored.
    ok(
        dir,
        &plan_args(&[
            "--max-speed",
            "0.1",
            "--speed-group",
            "positions",
            "-o",
            "c.csv",
        ]),
    );
    // …and c.csv is timed by the positions: no position column moves faster than 0.1 m/s.
    let c = std::fs::read_to_string(dir.join("c.csv")).unwrap();
    let cells: Vec<&str> = c.lines().next().unwrap().split(',').collect();
    let header: Vec<&str> = std::iter::once(cells[2])
        .chain(cells[5..].iter().copied())
        .collect();
    let positions: Vec<usize> = header
        .iter()
        .enumerate()
        .filter(|(_, h)| h.ends_with(".x") || h.ends_with(".y") || h.ends_with(".z"))
        .map(|(k, _)| k)
        .collect();
    assert_eq!(positions.len(), 15, "{header:?}");
    let rows = timed_rows(&c);
    let mut fastest = 0.0f64;
    for w in rows.windows(2) {
        let dt = w[1][0] - w[0][0];
        let step = positions
            .iter()
            .map(|&k| (w[1][k] - w[0][k]).abs())
            .fold(0.0, f64::max);
        assert!(
            step <= 0.1 * dt * (1.0 + 1e-9) + 1e-12,
            "{step} m in {dt} s"
        );
        if dt > 0.0 {
            fastest = fastest.max(step / dt);
        }
    }
    assert!(
        fastest > 0.1 * (1.0 - 1e-9),
        "some step runs at the limit: {fastest}"
    );
    assert_ne!(a, c, "another group, another timing");
    fails(
        dir,
        &plan_args(&["--speed-group", "angles"]),
        "--speed-group applies to --max-speed only",
    );
}

/// A timed trajectory CSV's rows as numbers: `time_s`, then the layout's columns (`step`,
/// `node`, `row` and `values` left out).
fn timed_rows(csv: &str) -> Vec<Vec<f64>> {
    csv.lines()
        .skip(1)
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            std::iter::once(cells[2])
                .chain(cells[5..].iter().copied())
                .map(|v| v.parse().unwrap())
                .collect()
        })
        .collect()
}
