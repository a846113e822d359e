//! URDFs that real robots ship, and malformed ones, with urdf-model's verdict on each
//! (read, or refused with its problem), for `xtask/oracles/test_urdf_verdicts.py` to hold
//! against Pinocchio's (urdfdom's) on the same files.

use anyhow::Result;
use serde_json::json;
use std::path::Path;

const HINGE: &str = r#"<joint name="hinge" type="revolute">
  <parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
  <limit lower="-1" upper="1" effort="1" velocity="1"/>
</joint>"#;

const LIMIT: &str = "  <limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>\n";

fn robot(body: &str) -> String {
    format!("<robot name=\"r\">\n<link name=\"base\"/>\n<link name=\"arm\"/>\n{body}\n</robot>\n")
}

/// A link `tool` fixed to `arm`, holding `inside`.
fn tool(inside: &str) -> String {
    robot(&format!(
        "<link name=\"tool\">{inside}</link>\n{HINGE}\n<joint name=\"f\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tool\"/></joint>"
    ))
}

/// The cases: name and text.
fn cases() -> Vec<(&'static str, String)> {
    vec![
        ("valid", robot(HINGE)),
        ("revolute_without_limit", robot(&HINGE.replace(LIMIT, ""))),
        (
            "prismatic_without_limit",
            robot(&HINGE.replace("revolute", "prismatic").replace(LIMIT, "")),
        ),
        (
            "continuous_without_limit",
            robot(&HINGE.replace("revolute", "continuous").replace(LIMIT, "")),
        ),
        (
            "texture_without_filename",
            robot(&format!(
                "<material name=\"skin\"><color rgba=\"1 0 0 1\"/><texture/></material>\n{HINGE}"
            )),
        ),
        (
            "foreign_elements",
            robot(&format!(
                "<gazebo reference=\"arm\"><plugin name=\"p\"><x/></plugin></gazebo>\n\
                 <transmission name=\"t\"><joint name=\"hinge\"/></transmission>\n{HINGE}"
            )),
        ),
        (
            "two_roots",
            robot(&format!("{HINGE}\n<link name=\"lost\"/>")),
        ),
        (
            "duplicate_link",
            robot(&format!("{HINGE}\n<link name=\"arm\"/>")),
        ),
        (
            "missing_child",
            robot(&HINGE.replace("child link=\"arm\"", "child link=\"nope\"")),
        ),
        (
            "bad_number",
            robot(&HINGE.replace("upper=\"1\"", "upper=\"1.0.0\"")),
        ),
        (
            "short_axis",
            robot(&HINGE.replace("xyz=\"0 0 1\"", "xyz=\"0 0\"")),
        ),
        (
            "limit_without_velocity",
            robot(&HINGE.replace(" velocity=\"1\"", "")),
        ),
        (
            "limit_without_effort",
            robot(&HINGE.replace(" effort=\"1\"", "")),
        ),
        (
            "visual_mesh_without_filename",
            tool("<visual><geometry><mesh/></geometry></visual>"),
        ),
        (
            "visual_unknown_shape",
            tool("<visual><geometry><plane normal=\"0 0 1\"/></geometry></visual>"),
        ),
        (
            "collision_unknown_shape",
            tool("<collision><geometry><plane normal=\"0 0 1\"/></geometry></collision>"),
        ),
        (
            "two_axes",
            robot(&HINGE.replace("<axis", "<axis xyz=\"1 0 0\"/><axis")),
        ),
        (
            "zero_axis",
            robot(&HINGE.replace("xyz=\"0 0 1\"", "xyz=\"0 0 0\"")),
        ),
        (
            "reversed_limits",
            robot(&HINGE.replace("lower=\"-1\" upper=\"1\"", "lower=\"1\" upper=\"-1\"")),
        ),
        ("planar_joint", robot(&HINGE.replace("revolute", "planar"))),
        ("not_closed", robot(HINGE).replace("</robot>\n", "")),
        (
            "deep_nesting",
            robot(&format!(
                "{HINGE}\n{}{}",
                "<a>".repeat(30_000),
                "</a>".repeat(30_000)
            )),
        ),
    ]
}

/// Writes every case's URDF into `dir` and `verdicts.json` (name → accepted, problem).
pub(crate) fn write(dir: &Path) -> Result<usize> {
    let mut verdicts = serde_json::Map::new();
    let cases = cases();
    for (name, text) in &cases {
        let path = dir.join(format!("{name}.urdf"));
        crate::output::write_atomic(&path, text.as_str())?;
        let verdict = match urdf_model::Model::from_urdf_file(&path) {
            Ok(_) => json!({"accepted": true, "problem": null}),
            Err(e) => json!({"accepted": false, "problem": e.to_string()}),
        };
        verdicts.insert((*name).to_owned(), verdict);
    }
    crate::output::write_atomic(
        dir.join("verdicts.json"),
        serde_json::to_string_pretty(&verdicts)?,
    )?;
    Ok(cases.len())
}
