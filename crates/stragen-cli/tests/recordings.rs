//! Recorded data (issue 31): columns a layout does not name left out on request, and no
//! silent damage from data that does not fit a map.

mod common;

use common::{fails, ok, run, trained};
use std::path::Path;

/// `d.csv` with a recording's columns around the layout's: a time, a trial number, a text
/// column and a temperature.
fn recording(dir: &Path) {
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        if i == 0 {
            out.push_str(&format!("timestamp,trial_id,{line},gripper,motor_temp\n"));
        } else {
            let gripper = if i % 2 == 0 {
                "open"
            } else {
                "\"closed, firmly\""
            };
            out.push_str(&format!(
                "{},{},{line},{gripper},{}\n",
                i as f64 * 0.01,
                i / 50,
                40.0 + i as f64
            ));
        }
    }
    std::fs::write(dir.join("rec.csv"), out).unwrap();
}

/// `d.csv` with its first data row's first value moved `by` (physical units) to `name`.
fn shifted(dir: &Path, name: &str, by: f64) {
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[1].split(',').map(str::to_owned).collect();
    let v: f64 = fields[0].parse().unwrap();
    fields[0] = (v + by).to_string();
    lines[1] = fields.join(",");
    std::fs::write(dir.join(name), lines.join("\n") + "\n").unwrap();
}

#[test]
fn extra_columns_are_refused_with_a_hint_or_left_out_with_a_note() {
    let tmp = trained();
    let dir = tmp.path();
    recording(dir);
    let train = |data: &str, out: &str, extra: &[&str]| {
        let base = [
            "train",
            "--data",
            data,
            "--layout",
            "d.layout.json",
            "-o",
            out,
            "--p",
            "0.02",
        ];
        run(dir, &[&base[..], extra].concat())
    };
    let (code, stderr) = train("rec.csv", "r.stragen", &[]);
    assert_eq!(code, Some(1), "{stderr}");
    for part in [
        "rec.csv, line 1",
        "4 not in the layout (`timestamp`, `trial_id`, `gripper`, `motor_temp`)",
        "--ignore-extra",
    ] {
        assert!(stderr.contains(part), "{stderr}");
    }
    assert!(!dir.join("r.stragen").exists());

    let (code, stderr) = train("rec.csv", "r.stragen", &["--ignore-extra"]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("note: rec.csv: 4 column(s) not in the layout left out: timestamp, trial_id, gripper, motor_temp"),
        "{stderr}"
    );
    // The same map as from the layout's columns alone (m.stragen: `trained()`'s).
    assert_eq!(
        std::fs::read(dir.join("r.stragen")).unwrap(),
        std::fs::read(dir.join("m.stragen")).unwrap()
    );
    // validate and prune read it so too.
    ok(
        dir,
        &[
            "validate",
            "--map",
            "m.stragen",
            "--data",
            "rec.csv",
            "--ignore-extra",
        ],
    );
    ok(
        dir,
        &[
            "prune",
            "--map",
            "r.stragen",
            "--data",
            "rec.csv",
            "--ignore-extra",
        ],
    );

    // A column the layout names is still read as a number, at its line and name.
    let text = std::fs::read_to_string(dir.join("rec.csv")).unwrap();
    let header = text.lines().next().unwrap().to_owned();
    let third = header.split(',').nth(2).unwrap().to_owned();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let mut fields: Vec<String> = lines[3].split(',').map(str::to_owned).collect();
    fields[2] = "n/a".to_owned();
    lines[3] = fields.join(",");
    std::fs::write(dir.join("bad.csv"), lines.join("\n") + "\n").unwrap();
    let (code, stderr) = train("bad.csv", "b.stragen", &["--ignore-extra"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("bad.csv, line 4") && stderr.contains(&format!("`{third}`")),
        "{stderr}"
    );
}

#[test]
fn prune_refuses_data_outside_the_maps_range_and_leaves_the_map() {
    let tmp = trained();
    let dir = tmp.path();
    let header = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let first = header.split([',', '\n']).next().unwrap().to_owned();
    shifted(dir, "other.csv", 0.5);
    let before = std::fs::read(dir.join("m.stragen")).unwrap();
    let (code, stderr) = run(dir, &["prune", "--map", "m.stragen", "--data", "other.csv"]);
    assert_eq!(code, Some(1), "{stderr}");
    for part in [
        "other.csv: 1 of 200 rows lie outside the range the map was trained on",
        &format!("`{first}` in 1 rows, up to "),
        "above its maximum",
        "--force",
    ] {
        assert!(stderr.contains(part), "`{part}` not in: {stderr}");
    }
    assert_eq!(std::fs::read(dir.join("m.stragen")).unwrap(), before);

    // validate says so and goes on.
    let (code, stderr) = run(
        dir,
        &["validate", "--map", "m.stragen", "--data", "other.csv"],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("note: other.csv: 1 of 200 rows lie outside"),
        "{stderr}"
    );

    // --force prunes with it, warning.
    let (code, stderr) = run(
        dir,
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "other.csv",
            "--force",
            "-o",
            "p.stragen",
        ],
    );
    assert_eq!(code, Some(0), "{stderr}");
    assert!(
        stderr.contains("warning: other.csv: 1 of 200 rows"),
        "{stderr}"
    );
    // A round-off's worth beyond the range is within it: the map's own data, written
    // and read back, always is.
    ok(
        dir,
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "-o",
            "q.stragen",
        ],
    );
}

#[test]
fn an_in_place_prune_that_removes_most_nodes_needs_force_or_another_file() {
    let tmp = trained();
    let dir = tmp.path();
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let few: Vec<&str> = text.lines().take(11).collect();
    std::fs::write(dir.join("few.csv"), few.join("\n") + "\n").unwrap();
    let before = std::fs::read(dir.join("m.stragen")).unwrap();
    fails(
        dir,
        &["prune", "--map", "m.stragen", "--data", "few.csv"],
        "more than half: m.stragen is left as it was",
    );
    assert_eq!(std::fs::read(dir.join("m.stragen")).unwrap(), before);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args([
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "few.csv",
            "-o",
            "p.stragen",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let said = String::from_utf8(out.stdout).unwrap();
    assert!(
        said.contains("removed ") && said.contains(" nodes ("),
        "{said}"
    );
    ok(
        dir,
        &[
            "prune",
            "--map",
            "m.stragen",
            "--data",
            "few.csv",
            "--force",
        ],
    );
    assert_ne!(std::fs::read(dir.join("m.stragen")).unwrap(), before);
}

#[test]
fn train_continues_a_map_on_new_data_clamping_or_refusing_what_leaves_its_range() {
    let tmp = trained();
    let dir = tmp.path();
    shifted(dir, "other.csv", 0.5);
    let more = |out: &str, extra: &[&str]| {
        let base = [
            "train",
            "--map",
            "m.stragen",
            "--data",
            "other.csv",
            "-o",
            out,
        ];
        std::process::Command::new(env!("CARGO_BIN_EXE_stragen"))
            .current_dir(dir)
            .args([&base[..], extra].concat())
            .output()
            .unwrap()
    };
    let out = more("m2.stragen", &[]);
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains(
            "note: other.csv: 1 of 200 rows lie outside the range the map was trained on"
        ) && stderr.contains("clamped to it"),
        "{stderr}"
    );
    assert!(stdout.contains("continued on 200 samples: "), "{stdout}");
    assert!(stdout.contains("wrote m2.stragen: map, "), "{stdout}");
    // The same command, the same map; the map given is left as it was.
    let m = std::fs::read(dir.join("m.stragen")).unwrap();
    assert!(more("m3.stragen", &[]).status.success());
    assert_eq!(
        std::fs::read(dir.join("m2.stragen")).unwrap(),
        std::fs::read(dir.join("m3.stragen")).unwrap()
    );
    assert_eq!(std::fs::read(dir.join("m.stragen")).unwrap(), m);
    // --t-max sets the continuation's iterations; the map then knows more rows.
    assert!(more("m4.stragen", &["--t-max", "50"]).status.success());
    ok(dir, &["inspect", "--map", "m4.stragen"]);

    // --strict refuses, writing nothing.
    let out = more("m5.stragen", &["--strict"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--strict: nothing written"));
    assert!(!dir.join("m5.stragen").exists());

    // The map's own parameters: a new one is a usage error, as is a layout.
    for extra in [
        &["--p", "0.5"][..],
        &["--layout", "d.layout.json"],
        &["--seed", "3"],
    ] {
        assert_eq!(
            more("m6.stragen", extra).status.code(),
            Some(2),
            "{extra:?}"
        );
    }
    // The output may not be the map continued.
    fails(
        dir,
        &[
            "train",
            "--map",
            "m.stragen",
            "--data",
            "d.csv",
            "-o",
            "m.stragen",
        ],
        "m.stragen",
    );
}

/// `stragen learn --map m.stragen --stream - -o OUT extra…` with `input` on standard input.
fn learn(dir: &Path, input: &[u8], out: &str, extra: &[&str]) -> std::process::Output {
    use std::io::Write as _;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args(["learn", "--map", "m.stragen", "--stream", "-", "-o", out])
        .args(extra)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // A stream refused early closes its end: the rest is not read.
    let _ = child.stdin.take().unwrap().write_all(input);
    child.wait_with_output().unwrap()
}

/// The map `Map::learn` makes from `m.stragen` on `d.csv`'s rows, in order.
fn learnt_in_rust(dir: &Path) -> Vec<u8> {
    let mut map = stragen_map::Map::load(dir.join("m.stragen")).unwrap();
    let table = stragen_groups::read_csv(dir.join("d.csv"), map.layout(), 1).unwrap();
    let n = map.normalization().clone();
    let mut x = vec![0.0; n.dim()];
    for i in 0..table.len() {
        n.normalize_row(table.row(i), &mut x);
        map.learn(&x).unwrap();
    }
    map.to_bytes()
}

#[test]
fn learn_streams_rows_as_csv_or_json_lines_into_the_map_learn_makes() {
    let tmp = trained();
    let dir = tmp.path();
    let csv = std::fs::read(dir.join("d.csv")).unwrap();
    let expected = learnt_in_rust(dir);
    let out = learn(dir, &csv, "l.stragen", &["--checkpoint-rows", "64"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(std::fs::read(dir.join("l.stragen")).unwrap(), expected);
    // A checkpoint every 64 rows and one at the end: 200 = 3 × 64 + 8.
    assert_eq!(
        stderr.matches("; checkpoint l.stragen").count(),
        4,
        "{stderr}"
    );
    let said = String::from_utf8_lossy(&out.stdout);
    assert!(
        said.contains("learnt 200 rows in ") && said.contains("ended by the end of the stream"),
        "{said}"
    );

    // The same rows as JSON lines, keys in any order, extra keys ignored on request.
    let text = String::from_utf8(csv).unwrap();
    let mut lines = text.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let mut json = String::new();
    for line in lines {
        let mut fields: Vec<String> = names
            .iter()
            .zip(line.split(','))
            .map(|(k, v)| format!("\"{k}\": {v}"))
            .collect();
        fields.reverse();
        json.push_str(&format!("{{\"stamp\": 1.5, {}}}\n", fields.join(", ")));
    }
    let out = learn(dir, json.as_bytes(), "j.stragen", &["--ignore-extra", "-q"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(std::fs::read(dir.join("j.stragen")).unwrap(), expected);
    let out = learn(dir, json.as_bytes(), "k.stragen", &[]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("standard input, line 1: `stamp` is not a column of the layout"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_bad_row_mid_stream_stops_it_after_a_checkpoint_of_the_rows_before() {
    let tmp = trained();
    let dir = tmp.path();
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[11] = lines[11].replacen(|c: char| c.is_ascii_digit(), "x", 1);
    let out = learn(
        dir,
        (lines[..20].join("\n") + "\n").as_bytes(),
        "l.stragen",
        &[],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("standard input, line 12"), "{stderr}");
    assert!(stderr.contains("learn: 10 rows"), "{stderr}");
    // The checkpoint holds the ten rows before it.
    stragen_map::Map::load(dir.join("l.stragen")).unwrap();
}

#[cfg(unix)]
#[test]
fn sigint_ends_a_stream_with_a_complete_checkpoint() {
    use std::io::Write as _;
    let tmp = trained();
    let dir = tmp.path();
    let text = std::fs::read_to_string(dir.join("d.csv")).unwrap();
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_stragen"))
        .current_dir(dir)
        .args([
            "learn",
            "--map",
            "m.stragen",
            "--stream",
            "-",
            "-o",
            "l.stragen",
            "--checkpoint-rows",
            "100",
        ])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // Half the rows, then the robot goes quiet with the pipe open.
    let mut stdin = child.stdin.take().unwrap();
    let half: Vec<&str> = text.lines().take(101).collect();
    stdin
        .write_all((half.join("\n") + "\n").as_bytes())
        .unwrap();
    stdin.flush().unwrap();
    // The checkpoint of the hundred rows, however busy the machine.
    let waited = std::time::Instant::now();
    while !dir.join("l.stragen").exists() && waited.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let killed = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    drop(stdin);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(130), "{stderr}");
    assert!(stderr.contains("learn: 100 rows"), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("ended by interrupted"));
    let map = stragen_map::Map::load(dir.join("l.stragen")).unwrap();
    assert!(map.node_count() >= 2);
}
