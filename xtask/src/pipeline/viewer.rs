//! The viewer stage: every trajectory of the hand and of the Panda in self-contained
//! pages (`view/hand.html`, `view/panda.html`, [`robot_view`]), the same viewers in
//! `report.html`, and the report itself as HTML.

use anyhow::{Context, Result};
use robot_view::{GraphId, Playback, View};
use stragen_robot::view::Played;

use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use stragen_map::Map;
use stragen_plan::Trajectory;
use urdf_model::Model;

use super::Options;
use crate::output::write_atomic;

/// The robot a trajectory was planned for.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Robot {
    /// The Kanguera hand, played through its exported URDF.
    Hand,
    /// A robot from its URDF file, its joint columns named as the URDF's joints.
    Urdf(PathBuf),
}

/// A trajectory to show.
pub(crate) struct Viewed {
    pub(crate) robot: Robot,
    pub(crate) name: String,
    /// The map it was planned on.
    pub(crate) map: PathBuf,
    pub(crate) trajectory: Trajectory,
}

/// A viewer of the report: the placeholder its frame (`view/<robot>.html`) replaces in
/// `report.html`.
pub(crate) struct Fragment {
    pub(crate) placeholder: String,
    pub(crate) html: String,
}

/// A trajectory's playback on its robot ([`stragen_robot::view::playback`]).
fn playback(model: &Model, v: &Viewed, graph: GraphId) -> Result<Playback> {
    let robot = match &v.robot {
        Robot::Hand => Played::Hand(model),
        Robot::Urdf(_) => Played::Urdf(model),
    };
    stragen_robot::view::playback(robot, &v.name, &v.trajectory, Some(graph))
        .with_context(|| v.name.clone())
}

/// A robot's page as written, and its notes.
struct Page {
    html: String,
    notes: Vec<String>,
    /// Frames in which two links overlap.
    touching: usize,
}

/// One robot's page: every trajectory of `viewed` for it, each on its map's graph.
fn page(
    model: &Model,
    urdf: &Path,
    title: &str,
    viewed: &[&Viewed],
    path: &Path,
    out: &Path,
) -> Result<Page> {
    // The collision geometry (the fixtures' meshes) drawn with a toggle, and every frame
    // in contact marked.
    let packages = robot_collision::PackagePaths::new([
        crate::shared::workspace_root().join("fixtures/robots/packages")
    ]);
    let collisions = stragen_robot::view::view_collisions(model, urdf, &packages)?;
    let mut view = View::new(model)
        .titled(title)
        .with_collision_geometry(&collisions.geometry)?;
    // The tips the robot's map learned (the Panda's tool centre point), not every leaf.
    if let (false, Some(first)) = (
        viewed.iter().all(|v| v.robot == Robot::Hand),
        viewed.first(),
    ) {
        let map = Map::load(&first.map)?;
        let learned = stragen_robot::view::learned_tips(&map, model);
        if !learned.is_empty() {
            view = view.with_tips(&learned)?;
        }
    }
    let mut touching = 0;
    let mut graphs: HashMap<&Path, GraphId> = HashMap::new();
    for v in viewed {
        let id = match graphs.get(v.map.as_path()) {
            Some(&id) => id,
            None => {
                let map = Map::load(&v.map)?;
                let name = v
                    .map
                    .strip_prefix(out)
                    .unwrap_or(&v.map)
                    .display()
                    .to_string();
                let positions = map
                    .layout()
                    .group_id(stragen_groups::names::POSITIONS)
                    .context("the map has no `positions` group")?;
                let id = view.add_graph(stragen_robot::view::map_graph(&map, &name, positions)?)?;
                graphs.insert(&v.map, id);
                id
            }
        };
        let robot = match &v.robot {
            Robot::Hand => Played::Hand(model),
            Robot::Urdf(_) => Played::Urdf(model),
        };
        let contacts =
            stragen_robot::view::frame_contacts(&collisions.checker, robot, &v.trajectory)?;
        touching += contacts.iter().filter(|c| !c.is_empty()).count();
        view.add_playback(playback(model, v, id)?.with_contacts(contacts))
            .with_context(|| v.name.clone())?;
    }
    let html = view.to_html();
    write_atomic(path, html.as_bytes())?;
    Ok(Page {
        html,
        notes: view.notes(),
        touching,
    })
}

pub(crate) fn run(
    options: &Options,
    viewed: &[Viewed],
    fragments: &mut Vec<Fragment>,
) -> Result<String> {
    let dir = options.out.join("view");
    std::fs::create_dir_all(&dir)?;
    // A map with the same nodes and edges as one before it (sim 1 and sim 1 with
    // preserve: pruning removed nothing either way) gives the same trajectories: shown
    // once.
    let mut seen: Vec<(PathBuf, Vec<u8>)> = Vec::new();
    let mut skipped = Vec::new();
    for v in viewed {
        if seen.iter().any(|(p, _)| *p == v.map) {
            continue;
        }
        let bytes = stragen_map::export::to_json(&Map::load(&v.map)?)
            .to_string()
            .into_bytes();
        if let Some((first, _)) = seen.iter().find(|(_, b)| *b == bytes) {
            skipped.push((v.map.clone(), first.clone()));
        }
        seen.push((v.map.clone(), bytes));
    }
    let viewed: Vec<&Viewed> = viewed
        .iter()
        .filter(|v| !skipped.iter().any(|(s, _)| *s == v.map))
        .collect();
    let hand_urdf = kanguera_model::Hand::kanguera().urdf_string()?;
    let mut robots: Vec<(String, &str, Model, PathBuf, Vec<&Viewed>)> = vec![(
        "hand".into(),
        "The Kanguera hand: every planned trajectory (sim 1 and sim 2)",
        Model::from_urdf_str(&hand_urdf)?,
        PathBuf::from("kanguera.urdf"),
        viewed
            .iter()
            .copied()
            .filter(|v| v.robot == Robot::Hand)
            .collect(),
    )];
    let mut urdfs: Vec<&PathBuf> = viewed
        .iter()
        .filter_map(|v| match &v.robot {
            Robot::Urdf(p) => Some(p),
            Robot::Hand => None,
        })
        .collect();
    urdfs.dedup();
    for urdf in urdfs {
        let name = urdf
            .file_stem()
            .map_or("robot".into(), |s| s.to_string_lossy().into_owned());
        robots.push((
            name,
            "The Panda: its trajectories on its map",
            Model::from_urdf_file(urdf)?,
            urdf.clone(),
            viewed
                .iter()
                .copied()
                .filter(|v| v.robot == Robot::Urdf(urdf.clone()))
                .collect(),
        ));
    }
    let mut body = String::from(
        "Each robot's trajectories in a page of its own that opens from `file://` with no \
         network (`stragen view` writes the same for any URDF): every link pose of every frame \
         computed in Rust and embedded, drawn by a script of ~600 lines embedded too. The \
         map's nodes are drawn at each tip's learned position, the node each frame has last \
         passed highlighted; trajectories play in real time on their ROS timing. Drag to orbit, \
         shift-drag to pan, wheel to zoom; space, ←/→, Home/End.\n",
    );
    for (map, first) in &skipped {
        let rel = |p: &Path| {
            p.strip_prefix(&options.out)
                .unwrap_or(p)
                .display()
                .to_string()
        };
        writeln!(
            body,
            "\n{}'s trajectories are not shown: the map has the same nodes and edges as {} (so its plans are the same).\n",
            rel(map),
            rel(first)
        )?;
    }
    body.push_str(
        "\nThe links' collision geometry (the hand's cylinders and box; the Panda's mesh hulls) is \
         drawn with the *collision geometry* box, and every frame in which two links overlap \
         (the pairs the allowed-collision matrix, computed as MoveIt's setup assistant does, \
         leaves) colours them red and names them.\n\
         \n| page | trajectories | frames | frames with a contact | size |\n|---|---:|---:|---:|---:|\n",
    );
    let mut viewers = String::new();
    for (name, title, model, urdf, list) in &robots {
        if list.is_empty() {
            continue;
        }
        let path = dir.join(format!("{name}.html"));
        let Page {
            html,
            notes,
            touching,
        } = page(model, urdf, title, list, &path, &options.out)?;
        let frames: usize = list.iter().map(|v| v.trajectory.rows().len()).sum();
        writeln!(
            body,
            "| [view/{name}.html](view/{name}.html) | {} | {frames} | {touching} | {:.2} MB |",
            list.len(),
            html.len() as f64 / 1e6
        )?;
        // The report loads each page beside it in a frame when it is scrolled to, so
        // report.html stays small (the pages hold every frame's link poses).
        let placeholder = format!("<!-- viewer:{name} -->");
        fragments.push(Fragment {
            placeholder: placeholder.clone(),
            html: format!(
                "<iframe class=\"report-viewer\" src=\"view/{name}.html\" title=\"{}\" loading=\"lazy\"></iframe>",
                robot_view::escape_html(title)
            ),
        });
        viewers.push_str(&format!("\n### {title}\n\n"));
        for note in &notes {
            viewers.push_str(&format!("{note}; a skeleton joins the links.\n\n"));
        }
        viewers.push_str(&format!("{placeholder}\n"));
        println!(
            "    {}: {} trajectories, {frames} frames, {:.2} MB",
            path.display(),
            list.len(),
            html.len() as f64 / 1e6
        );
    }
    body.push_str(&viewers);
    Ok(body)
}

/// `report.md` as HTML, beside it: tables and plots, and the viewers in place of their
/// placeholders.
pub(crate) fn report_html(markdown: &str, fragments: &[Fragment]) -> String {
    use pulldown_cmark::{Options as Md, Parser, html};
    let mut body = String::new();
    html::push_html(&mut body, Parser::new_ext(markdown, Md::ENABLE_TABLES));
    for f in fragments {
        body = body.replace(&f.placeholder, &f.html);
    }
    format!(
        "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <link rel=\"icon\" href=\"data:,\">\n<title>STRAGEN pipeline report</title>\n<style>\n\
         body {{ font: 15px/1.5 system-ui, sans-serif; max-width: 1150px; margin: 2em auto; padding: 0 1em; color: #222; }}\n\
         table {{ border-collapse: collapse; margin: 1em 0; font-size: 13px; }}\n\
         th, td {{ border: 1px solid #ccc; padding: 2px 6px; }}\n\
         th {{ background: #f3f3f0; }}\n\
         td[style*=\"right\"] {{ white-space: nowrap; }}\n\
         img {{ max-width: 100%; }}\n\
         code {{ background: #f3f3f0; padding: 0 3px; }}\n\
         iframe.report-viewer {{ width: 100%; height: 760px; border: 1px solid #ccc; }}\n\
         </style>\n</head>\n<body>\n{body}</body>\n</html>\n"
    )
}
