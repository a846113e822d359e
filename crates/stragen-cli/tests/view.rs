//! `stragen view`: a page of the hand (through its URDF) or of any URDF robot playing
//! `plan --json` trajectories, optionally on their map; bad inputs named, and nothing
//! written when anything is wrong.

mod common;
use common::{fails, ok, plan_args, trained};
use std::path::Path;

const ARM: &str = r#"<robot name="arm">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="l1"><visual><geometry><cylinder radius="0.02" length="0.3"/></geometry></visual></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="1.5"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="tool"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="0.7"/></joint>
</robot>"#;

/// The `sv-data` JSON of a page.
fn data(path: &Path) -> serde_json::Value {
    let html = std::fs::read_to_string(path).unwrap();
    let start = html.find(r#"class="sv-data">"#).unwrap() + r#"class="sv-data">"#.len();
    let end = start + html[start..].find("</script>").unwrap();
    serde_json::from_str(&html[start..end]).unwrap()
}

fn rows(path: &Path) -> usize {
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    t["rows"].as_array().unwrap().len()
}

#[test]
fn the_hand_plays_its_trajectories_on_its_map() {
    let tmp = trained();
    let dir = tmp.path();
    ok(dir, &plan_args(&["--json", "t.json"]));
    ok(
        dir,
        &plan_args(&["--planner", "optimal", "--json", "u.json"]),
    );
    ok(
        dir,
        &[
            "view",
            "--trajectory",
            "t.json",
            "--trajectory",
            "u.json",
            "--map",
            "m.stragen",
            "-o",
            "v.html",
        ],
    );
    let page = data(&dir.join("v.html"));
    assert_eq!(page["title"], "The Kanguera hand");
    let tips: Vec<&str> = page["tips"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| {
            page["links"][t.as_u64().unwrap() as usize]["name"]
                .as_str()
                .unwrap()
        })
        .collect();
    assert_eq!(tips, ["A_tip", "B_tip", "C_tip", "D_tip", "E_tip"]);
    let t = &page["trajectories"];
    assert_eq!(t[0]["name"], "t");
    assert_eq!(t[0]["frames"], rows(&dir.join("t.json")));
    assert_eq!(t[1]["frames"], rows(&dir.join("u.json")));
    assert_eq!(t[0]["graph"], 0);
    // Every frame has a node: the one it is at or last passed.
    assert!(t[0]["nodes"].as_array().unwrap().iter().all(|n| n.is_u64()));
    assert_eq!(page["graphs"][0]["layers"].as_array().unwrap().len(), 5);
}

#[test]
fn any_urdf_robot_plays_from_the_columns_named_as_its_joints() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    std::fs::write(dir.join("arm.urdf"), ARM).unwrap();
    ok(
        dir,
        &[
            "generate", "--urdf", "arm.urdf", "--mode", "babble", "-n", "2000", "-o", "a.csv",
        ],
    );
    ok(
        dir,
        &[
            "train",
            "--data",
            "a.csv",
            "--layout",
            "a.layout.json",
            "-o",
            "a.stragen",
            "--p",
            "0.05",
            "--zeta",
            "angles",
            "--eta",
            "angles",
        ],
    );
    ok(
        dir,
        &[
            "plan",
            "--map",
            "a.stragen",
            "--from",
            "j1=-1.2,j2=-0.8",
            "--to",
            "j1=1.2,j2=0.7",
            "--max-acceleration",
            "3",
            "--urdf",
            "arm.urdf",
            "--json",
            "t.json",
        ],
    );
    ok(
        dir,
        &[
            "view",
            "--urdf",
            "arm.urdf",
            "--trajectory",
            "t.json",
            "--map",
            "a.stragen",
            "--title",
            "Two joints",
            "-o",
            "v.html",
        ],
    );
    let page = data(&dir.join("v.html"));
    assert_eq!(page["title"], "Two joints");
    let t = &page["trajectories"][0];
    assert_eq!(t["frames"], rows(&dir.join("t.json")));
    assert!(t["times"].is_array(), "a timed plan plays in real time");
    // The hand's joint names are not this trajectory's columns.
    fails(
        dir,
        &["view", "--trajectory", "t.json", "-o", "w.html"],
        "no column `A.theta1`",
    );
    assert!(!dir.join("w.html").exists());
}

#[test]
fn bad_inputs_are_named_and_nothing_is_written() {
    let tmp = trained();
    let dir = tmp.path();
    ok(dir, &plan_args(&["--json", "t.json"]));
    std::fs::write(dir.join("v.html"), "before").unwrap();
    let keep = |dir: &Path| {
        assert_eq!(
            std::fs::read_to_string(dir.join("v.html")).unwrap(),
            "before"
        )
    };
    std::fs::write(dir.join("arm.urdf"), ARM).unwrap();
    fails(
        dir,
        &[
            "view",
            "--urdf",
            "arm.urdf",
            "--trajectory",
            "t.json",
            "-o",
            "v.html",
        ],
        "no column named as the actuated joint `j1`",
    );
    keep(dir);
    // A plan's JSON with one value made a string, one row cut short, or cut off: each
    // refused naming the file, the line and the field (Trajectory::read_json).
    let plan = std::fs::read_to_string(dir.join("t.json")).unwrap();
    let first_row = plan.find("\"rows\": [").unwrap();
    let number_at = first_row
        + plan[first_row..]
            .find(|c: char| c.is_ascii_digit() || c == '-')
            .unwrap();
    let number_end = number_at + plan[number_at..].find([',', '\n', ']']).unwrap();
    let junk = format!("{}\"x\"{}", &plan[..number_at], &plan[number_end..]);
    std::fs::write(dir.join("junk.json"), junk).unwrap();
    fails(
        dir,
        &["view", "--trajectory", "junk.json", "-o", "v.html"],
        "junk.json, line ",
    );
    let (_, said) = common::run(dir, &["view", "--trajectory", "junk.json", "-o", "v.html"]);
    assert!(
        said.contains("field `rows[0][0]`: invalid type: string \"x\""),
        "{said}"
    );
    keep(dir);
    let short = format!("{}{}", &plan[..number_at], &plan[number_end + 1..]);
    std::fs::write(dir.join("short.json"), short).unwrap();
    fails(
        dir,
        &["view", "--trajectory", "short.json", "-o", "v.html"],
        "field `rows[0]`: 54 values for the 55 columns",
    );
    std::fs::write(dir.join("broken.json"), "{\"columns\": [").unwrap();
    fails(
        dir,
        &["view", "--trajectory", "broken.json", "-o", "v.html"],
        "broken.json, line 1: field `columns`: EOF while parsing a list (column 13)",
    );
    fails(
        dir,
        &["view", "--trajectory", "missing.json", "-o", "v.html"],
        "missing.json",
    );
    fails(
        dir,
        &[
            "view",
            "--trajectory",
            "t.json",
            "--map",
            "t.json",
            "-o",
            "v.html",
        ],
        "--map: t.json is not a STRAGEN map file",
    );
    fails(
        dir,
        &[
            "view",
            "--trajectory",
            "t.json",
            "--tips",
            "nope",
            "-o",
            "v.html",
        ],
        "--tips: the robot has no link `nope`",
    );
    fails(
        dir,
        &[
            "view",
            "--trajectory",
            "t.json",
            "--map",
            "m.stragen",
            "--graph-group",
            "angles",
            "-o",
            "v.html",
        ],
        "no subgroup of three columns",
    );
    keep(dir);
}

#[test]
fn the_page_is_never_written_over_an_input() {
    let tmp = trained();
    let dir = tmp.path();
    ok(dir, &plan_args(&["--json", "t.json"]));
    std::fs::write(dir.join("arm.urdf"), ARM).unwrap();
    let before = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let (map, plan, urdf) = (before("m.stragen"), before("t.json"), before("arm.urdf"));
    for (args, flag) in [
        (
            vec![
                "view",
                "--trajectory",
                "t.json",
                "--map",
                "m.stragen",
                "-o",
                "m.stragen",
            ],
            "--map",
        ),
        (
            vec!["view", "--trajectory", "t.json", "-o", "t.json"],
            "--trajectory",
        ),
        (
            vec![
                "view",
                "--urdf",
                "arm.urdf",
                "--trajectory",
                "t.json",
                "-o",
                "arm.urdf",
            ],
            "--urdf",
        ),
    ] {
        fails(dir, &args, &format!("is the same file as the input {flag}"));
    }
    assert_eq!(before("m.stragen"), map);
    assert_eq!(before("t.json"), plan);
    assert_eq!(before("arm.urdf"), urdf);
}
