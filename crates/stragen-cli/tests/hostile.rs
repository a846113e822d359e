//! Hostile input, third round (issue 30): the URDF, trajectory JSON and map readers held
//! to the README's promises — a clear one-line error naming the file and line, bounded
//! memory, no panic, nothing written — through the binary.

mod common;

use common::{fails, ok, run, trained};
use std::path::Path;

const HINGE: &str = r#"<joint name="hinge" type="revolute">
  <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/>
</joint>"#;

fn robot(dir: &Path, name: &str, body: &str) -> String {
    let text = format!(
        "<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\"/>\n{body}\n</robot>\n"
    );
    std::fs::write(dir.join(name), text).unwrap();
    name.to_owned()
}

/// Every command that reads a URDF refuses it the same way, and writes nothing.
fn refused_everywhere(dir: &Path, urdf: &str, message: &str) {
    fails(
        dir,
        &["generate", "--urdf", urdf, "-n", "3", "-o", "g.csv"],
        message,
    );
    fails(
        dir,
        &[
            "view",
            "--urdf",
            urdf,
            "--trajectory",
            "t.json",
            "-o",
            "v.html",
        ],
        message,
    );
    fails(dir, &["srdf", "--urdf", urdf, "-o", "r.srdf"], message);
    for f in ["g.csv", "g.layout.json", "v.html", "r.srdf"] {
        assert!(!dir.join(f).exists(), "{f} was written");
    }
}

/// Classes 4 and 5: deep nesting, a revolute joint without limits, two roots and bad
/// attributes are refused with their line; textures without a file name and foreign
/// elements are no obstacle.
#[test]
fn urdfs_are_refused_with_their_line_or_read() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let deep = robot(
        dir,
        "deep.urdf",
        &format!("{HINGE}\n{}{}", "<a>".repeat(30_000), "</a>".repeat(30_000)),
    );
    refused_everywhere(
        dir,
        &deep,
        "deep.urdf: line 8: not a readable URDF: elements nested deeper than 256",
    );
    let no_limit = robot(
        dir,
        "nolimit.urdf",
        &HINGE.replace(
            "  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n",
            "",
        ),
    );
    refused_everywhere(
        dir,
        &no_limit,
        "nolimit.urdf: line 4: joint `hinge` is revolute but has no <limit>",
    );
    let roots = robot(
        dir,
        "roots.urdf",
        &format!("{HINGE}\n<link name=\"lost\"/>"),
    );
    refused_everywhere(
        dir,
        &roots,
        "roots.urdf: line 8: link `lost` is a second root",
    );
    let number = robot(
        dir,
        "number.urdf",
        &HINGE.replace("upper=\"1\"", "upper=\"one\""),
    );
    refused_everywhere(
        dir,
        &number,
        "number.urdf: line 6: <limit upper=\"one\">: expected 1 number(s)",
    );
    // One line, the file named once.
    let (_, stderr) = run(dir, &["generate", "--urdf", &roots, "-o", "g.csv"]);
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert_eq!(stderr.matches("roots.urdf").count(), 1, "{stderr}");
    // What real robots ship.
    let textured = robot(
        dir,
        "textured.urdf",
        &format!(
            "<material name=\"skin\"><texture/></material>\n<gazebo><plugin><x/></plugin></gazebo>\n\
             <transmission name=\"t\"><joint name=\"hinge\"/></transmission>\n{HINGE}"
        ),
    );
    ok(
        dir,
        &["generate", "--urdf", &textured, "-n", "3", "-o", "g.csv"],
    );
}

/// Classes 6 and 7: a model whose numbers overflow, or whose data set no reader could
/// take, is refused before anything is written.
#[test]
fn generate_never_writes_what_train_refuses() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Two fixed joints 1e308 m long end a link at infinity, whatever the joints.
    let fixed = |j: &str, p: &str, c: &str| {
        format!(
            "<link name=\"{c}\"/><joint name=\"{j}\" type=\"fixed\"><origin xyz=\"1e308 0 0\"/><parent link=\"{p}\"/><child link=\"{c}\"/></joint>"
        )
    };
    let far = robot(
        dir,
        "far.urdf",
        &format!(
            "{HINGE}\n{}\n{}",
            fixed("f", "base", "b"),
            fixed("g", "b", "c")
        ),
    );
    fails(
        dir,
        &["generate", "--urdf", &far, "-n", "5", "-o", "far.csv"],
        "is not a finite number (a data table holds finite numbers only)",
    );
    assert!(!dir.join("far.csv").exists() && !dir.join("far.layout.json").exists());
    let leaves: String = (0..9_000)
        .map(|i| {
            format!(
                "<link name=\"leaf{i}\"/><joint name=\"j{i}\" type=\"continuous\"><parent link=\"base\"/><child link=\"leaf{i}\"/></joint>\n"
            )
        })
        .collect();
    let wide = robot(dir, "wide.urdf", &format!("{HINGE}\n{leaves}"));
    fails(
        dir,
        &["generate", "--urdf", &wide, "-n", "2", "-o", "wide.csv"],
        "beyond the limit of 1048576 bytes that `train`, `validate` and `read_csv` read",
    );
    assert!(!dir.join("wide.csv").exists());
    // Naming the tips wanted makes it readable.
    ok(
        dir,
        &[
            "generate", "--urdf", &wide, "-n", "2", "-o", "wide.csv", "--tip", "arm",
        ],
    );
}

/// Classes 3 and 11: a trajectory JSON with more rows than the limit, and a map whose
/// header announces a payload its checksum does not match, fail with one line.
#[test]
fn trajectory_and_map_readers_stop_at_their_limits() {
    let tmp = trained();
    let dir = tmp.path();
    ok(dir, &common::plan_args(&["--json", "t.json"]));
    let text = std::fs::read_to_string(dir.join("t.json")).unwrap();
    let start = text.find("\"rows\": [").unwrap() + "\"rows\": [".len();
    let end = text[start..].find("\n  ],").unwrap() + start;
    let many = vec!["[0]"; stragen_plan::MAX_TRAJECTORY_ROWS + 1].join(",");
    std::fs::write(
        dir.join("many.json"),
        format!("{}{many}{}", &text[..start], &text[end..]),
    )
    .unwrap();
    fails(
        dir,
        &["view", "--trajectory", "many.json", "-o", "v.html"],
        "many.json, line ",
    );
    let (_, stderr) = run(dir, &["check", "many.json", "--map", "m.stragen"]);
    assert!(stderr.contains("more than 1000000 entries"), "{stderr}");
    // A map announcing 256 MiB (a sparse file) with a wrong checksum.
    let bytes = std::fs::read(dir.join("m.stragen")).unwrap();
    let mut head = bytes[..24].to_vec();
    head[12..20].copy_from_slice(&(256u64 << 20).to_le_bytes());
    let forged = dir.join("forged.stragen");
    std::fs::write(&forged, &head).unwrap();
    std::fs::OpenOptions::new()
        .write(true)
        .open(&forged)
        .unwrap()
        .set_len(24 + (256 << 20))
        .unwrap();
    fails(
        dir,
        &["inspect", "--map", "forged.stragen"],
        "forged.stragen is corrupted: checksum mismatch",
    );
}

/// `plan` from the data's first row to its last.
const PLAN_FIRST_TO_LAST: &[&str] = &[
    "plan",
    "--map",
    "m.stragen",
    "--from",
    "d.csv",
    "--from-row",
    "first",
    "--to",
    "d.csv",
    "--to-row",
    "last",
];

/// Class 1: the URDF a map records is an input of every command that finds its robot
/// there, though no option names it: never replaced by an output.
#[test]
fn the_recorded_urdf_is_never_an_output() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let fixture =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/robots/ur5/ur5_robot.urdf");
    std::fs::copy(&fixture, dir.join("ur5.urdf")).unwrap();
    ok(
        dir,
        &[
            "generate", "--urdf", "ur5.urdf", "--mode", "babble", "-n", "300", "-o", "d.csv",
        ],
    );
    ok(
        dir,
        &[
            "train",
            "--data",
            "d.csv",
            "--layout",
            "d.layout.json",
            "-o",
            "m.stragen",
            "--p",
            "0.05",
        ],
    );
    ok(dir, &[PLAN_FIRST_TO_LAST, &["--json", "t.json"]].concat());
    let before = std::fs::read(dir.join("ur5.urdf")).unwrap();
    let refused = "is the same file as the input the URDF the layout records";
    fails(
        dir,
        &[
            "view",
            "--trajectory",
            "t.json",
            "--map",
            "m.stragen",
            "-o",
            "ur5.urdf",
        ],
        refused,
    );
    fails(
        dir,
        &[PLAN_FIRST_TO_LAST, &["-o", "ur5.urdf"]].concat(),
        refused,
    );
    fails(
        dir,
        &[
            "complete",
            "--map",
            "m.stragen",
            "--query",
            "d.csv",
            "--query-row",
            "first",
            "-o",
            "ur5.urdf",
        ],
        refused,
    );
    fails(
        dir,
        &[
            "check",
            "t.json",
            "--map",
            "m.stragen",
            "--json",
            "ur5.urdf",
        ],
        refused,
    );
    assert_eq!(std::fs::read(dir.join("ur5.urdf")).unwrap(), before);
}
