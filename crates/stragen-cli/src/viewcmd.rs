//! `stragen view`: a self-contained HTML page of the robot playing trajectories.

use anyhow::{Context, Result, bail};
use robot_view::{GraphId, View};
use std::path::{Path, PathBuf};
use stragen_map::Map;
use stragen_plan::Trajectory;
use stragen_robot::view::{Played, map_graph, playback};

#[derive(clap::Args, Debug)]
pub(crate) struct ViewArgs {
    /// The robot's URDF: its actuated joints are played from the trajectory columns of
    /// their names [default: the robot --map records (a map made from a URDF finds it;
    /// this option then overrides the path, checked against the recorded SHA-256),
    /// else the Kanguera hand, played from its joint-angle columns A.theta1 … E.theta4
    /// through its exported URDF].
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// A trajectory JSON written by `stragen plan --json`; repeat for several (the
    /// page has a chooser).
    #[arg(long = "trajectory", required = true)]
    trajectories: Vec<PathBuf>,
    /// The map the trajectories were planned on: its nodes and edges drawn at each
    /// tip's learned position (the subgroups of --graph-group), the node each frame is
    /// at highlighted.
    #[arg(long)]
    map: Option<PathBuf>,
    /// The map's group of positions drawn, each subgroup of three columns one layer
    /// [default: positions].
    #[arg(long, requires = "map")]
    graph_group: Option<String>,
    /// The links whose traces are drawn, comma-separated [default: the leaf links].
    #[arg(long, value_delimiter = ',')]
    tips: Vec<String>,
    /// A folder searched for `package://` meshes (visual meshes drawn as themselves,
    /// collision meshes for the collision geometry and the contacts); repeatable, then
    /// ROS_PACKAGE_PATH.
    #[arg(long = "package-path", value_name = "DIR")]
    package_path: Vec<PathBuf>,
    /// The page's title [default: the robot's name].
    #[arg(long)]
    title: Option<String>,
    /// The HTML file to write.
    #[arg(long, short = 'o')]
    out: PathBuf,
}

/// The name a file is shown by: its file name without its extension.
fn display_name(path: &Path) -> String {
    path.file_stem().map_or_else(
        || path.display().to_string(),
        |s| s.to_string_lossy().into_owned(),
    )
}

impl ViewArgs {
    /// The page is never written over one of its inputs (the plan, the map, the URDF).
    pub(crate) fn files(&self) -> crate::common::Files {
        crate::common::Files::default()
            .inputs("--trajectory", &self.trajectories)
            .input("--map", self.map.as_deref())
            .input("--urdf", self.urdf.as_deref())
            .inputs("--package-path", &self.package_path)
            .output("-o", self.out.as_path())
    }
}

pub(crate) fn view(args: ViewArgs, quiet: bool) -> Result<()> {
    let map = args
        .map
        .as_ref()
        .map(|path| {
            // Its errors name the file; the option is said once before.
            Map::load(path).context("--map").map(|m| (m, path))
        })
        .transpose()?;
    // The robot: --urdf, else the URDF the map records, else the hand.
    if let Some((map, _)) = &map {
        args.files().refuse_recorded_urdf(map.layout())?;
    }
    let recorded = match &map {
        Some((map, _)) => stragen_robot::urdf_of(map.layout(), args.urdf.as_deref())?,
        None => None,
    };
    let hand = args.urdf.is_none() && recorded.is_none();
    let model = match (recorded, &args.urdf) {
        (Some(model), _) => model,
        (None, Some(path)) => urdf_model::Model::from_urdf_file(path).context("--urdf")?,
        (None, None) => {
            let text = kanguera_model::Hand::kanguera().urdf_string()?;
            urdf_model::Model::from_urdf_str(&text).context("the Kanguera hand's URDF")?
        }
    };
    // The URDF's file: where meshes are found from.
    let urdf_file: PathBuf = match (&args.urdf, &map) {
        (Some(path), _) => path.clone(),
        (None, Some((map, _))) if !hand => map
            .layout()
            .robot()
            .and_then(|r| urdf_data::UrdfRobot::from_record(r).ok())
            .map_or_else(|| PathBuf::from("robot.urdf"), |r| r.source.file),
        _ => PathBuf::from("kanguera.urdf"),
    };
    let packages = robot_collision::PackagePaths::new(&args.package_path).with_ros_package_path();
    let mut view = View::new(&model);
    if let Some(title) = &args.title {
        view = view.titled(title.clone());
    } else if hand {
        view = view.titled("The Kanguera hand");
    }
    if !args.tips.is_empty() {
        view = view.with_tips(&args.tips).context("--tips")?;
    }
    if !hand {
        let warnings = view.with_visual_meshes(&urdf_file, &packages);
        match warnings.as_slice() {
            [] => {}
            [one] => errln!("note: {one}"),
            [first, rest @ ..] => errln!(
                "note: {first}; and {} more visual meshes not read (give their package's folder with --package-path)",
                rest.len()
            ),
        }
    }
    // The collision geometry (a toggle in the page) and each frame's contacts, when the
    // robot's collision meshes can be read.
    let collisions = match stragen_robot::view::view_collisions(&model, &urdf_file, &packages) {
        Ok(c) => {
            view = view.with_collision_geometry(&c.geometry)?;
            Some(c)
        }
        Err(e) => {
            errln!("note: no collision geometry or contacts drawn: {e}");
            None
        }
    };
    let graph: Option<GraphId> = match &map {
        Some((map, path)) => {
            let given = args
                .graph_group
                .as_deref()
                .unwrap_or(stragen_groups::names::POSITIONS);
            let group = crate::common::parse_group(map.layout(), given)?;
            let graph = map_graph(map, &display_name(path), group)
                .with_context(|| format!("--graph-group {given}"))?;
            Some(view.add_graph(graph)?)
        }
        None => None,
    };
    // The tips a user looks for are those the map learned: its positions' subgroups
    // when they name links (a URDF data set's --tip links), not every leaf of the tree.
    if let (true, false, Some((map, _))) = (args.tips.is_empty(), hand, &map) {
        let learned = stragen_robot::view::learned_tips(map, &model);
        if !learned.is_empty() {
            view = view.with_tips(&learned).context("the map's tips")?;
        }
    }
    // A sub-chain's map: its held joints where its data set held them.
    let held = match &map {
        Some((map, _)) if !hand => stragen_robot::view::held_joints(map.layout())?,
        _ => Vec::new(),
    };
    let robot = if hand {
        Played::Hand(&model)
    } else if held.is_empty() {
        Played::Urdf(&model)
    } else {
        Played::Held(&model, &held)
    };
    let mut frames = 0;
    let mut touching = 0;
    for path in &args.trajectories {
        let t = Trajectory::read_json(path)?;
        frames += t.rows().len();
        if let Some((map, map_path)) = &map {
            let names = map.layout().columns().iter().map(|c| &c.name);
            if t.columns().iter().ne(names) {
                bail!(
                    "trajectory {}: its columns are not those of --map {} (was it planned on another map?)",
                    path.display(),
                    map_path.display()
                );
            }
        }
        let mut playback = playback(robot, &display_name(path), &t, graph)
            .with_context(|| format!("trajectory {}", path.display()))?;
        if let Some(c) = &collisions {
            let contacts = stragen_robot::view::frame_contacts(&c.checker, robot, &t)?;
            touching += contacts.iter().filter(|c| !c.is_empty()).count();
            playback = playback.with_contacts(contacts);
        }
        view.add_playback(playback)
            .with_context(|| format!("trajectory {}", path.display()))?;
    }
    let html = view.to_html();
    stragen_groups::fsio::write_atomic(&args.out, |w| {
        std::io::Write::write_all(w, html.as_bytes())
    })?;
    for note in view.notes() {
        errln!("note: {note}");
    }
    crate::common::wrote(
        quiet,
        &args.out,
        format_args!(
            "viewer of {} {}, {frames} frames{}",
            args.trajectories.len(),
            if args.trajectories.len() == 1 {
                "trajectory"
            } else {
                "trajectories"
            },
            if collisions.is_some() {
                format!(" ({touching} with a contact, marked)")
            } else {
                String::new()
            },
        ),
    )?;
    Ok(())
}
