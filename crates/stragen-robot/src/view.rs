//! The viewer's bridge: a map as a [`robot_view::Graph`] and a trajectory as a
//! [`robot_view::Playback`], the one place `stragen view` and the pipeline's pages make
//! them.

use crate::RobotError;
use robot_view::{Graph, GraphId, Layer, Playback};
use stragen_groups::GroupId;
use stragen_map::Map;
use stragen_plan::Trajectory;

/// The robot a trajectory is played on.
#[derive(Clone, Copy, Debug)]
pub enum Played<'m> {
    /// The Kanguera hand through its exported URDF (`model` is that URDF's): the rows'
    /// joint angles as its 16 independent URDF joints ([`kanguera_data::urdf_rows`]).
    Hand(&'m urdf_model::Model),
    /// A robot from its URDF: the trajectory's columns named as its actuated joints.
    Urdf(&'m urdf_model::Model),
    /// A sub-chain of a robot from its URDF (a data set with joints held): the columns
    /// name the varying joints; each held joint (by name) at its value — as the map's
    /// robot record has them ([`held_joints`]).
    Held(&'m urdf_model::Model, &'m [(String, f64)]),
}

/// The joints a layout's URDF robot holds, by name, at their values (empty when every
/// joint varies, or the layout records no URDF robot).
///
/// # Errors
/// [`RobotError::UrdfData`] for a URDF record it cannot read.
pub fn held_joints(layout: &stragen_groups::Layout) -> Result<Vec<(String, f64)>, RobotError> {
    match layout
        .robot()
        .filter(|r| r.kind == urdf_data::UrdfRobot::KIND)
    {
        Some(record) => Ok(urdf_data::UrdfRobot::from_record(record)?
            .held
            .into_iter()
            .collect()),
        None => Ok(Vec::new()),
    }
}

/// The links whose positions `map` learned: the subgroups of its `positions` group that
/// name links of `model` (a URDF data set's `--tip` links), in the layout's order —
/// the tips a viewer of the map draws, rather than every leaf of the tree.
pub fn learned_tips<'a>(map: &'a Map, model: &urdf_model::Model) -> Vec<&'a str> {
    let layout = map.layout();
    layout
        .group_id(stragen_groups::names::POSITIONS)
        .map(|g| layout.group(g).subgroups())
        .unwrap_or_default()
        .iter()
        .map(stragen_groups::Subgroup::name)
        .filter(|name| model.link_id(name).is_ok())
        .collect()
}

/// The map's nodes at each three-column subgroup of `group` (a tip's learned position),
/// and its edges, named `name`.
///
/// # Errors
/// [`RobotError::NoPointGroup`] when `group` has no subgroup of three columns.
pub fn map_graph(map: &Map, name: &str, group: GroupId) -> Result<Graph, RobotError> {
    let layers: Vec<Layer> = stragen_map::export::subgroup_points(map, group)
        .into_iter()
        .map(|(name, points)| Layer { name, points })
        .collect();
    if layers.is_empty() {
        return Err(RobotError::NoPointGroup {
            group: map.layout().group(group).name().to_owned(),
        });
    }
    Ok(Graph {
        name: name.to_owned(),
        layers,
        edges: map.edges().map(|(a, b)| [a.0, b.0]).collect(),
    })
}

/// A trajectory's playback named `name`: each row's actuated coordinates on the robot,
/// its row times when timed, and, on `graph`, per frame the node last passed.
///
/// # Errors
/// [`RobotError::Hand`] for rows without the hand's angle columns,
/// [`RobotError::Urdf`] for an actuated joint without a column.
pub fn playback(
    robot: Played<'_>,
    name: &str,
    t: &Trajectory,
    graph: Option<GraphId>,
) -> Result<Playback, RobotError> {
    let mut p = Playback::new(name, configurations(robot, t)?);
    if let Some(times) = t.times() {
        p = p.timed(times.to_vec());
    }
    if let Some(id) = graph {
        // Between nodes, the node last passed.
        let nodes = t
            .row_nodes()
            .iter()
            .scan(None, |last, n| {
                *last = n.map(|n| n.0).or(*last);
                Some(*last)
            })
            .collect();
        p = p.on_graph(id, nodes);
    }
    Ok(p)
}

/// Each row's actuated coordinates on the robot (the hand's through its exported URDF).
fn configurations(robot: Played<'_>, t: &Trajectory) -> Result<Vec<Vec<f64>>, RobotError> {
    let (model, names, rows) = match robot {
        Played::Hand(model) => {
            let rows =
                kanguera_data::urdf_rows(&kanguera_model::Hand::kanguera(), t.columns(), t.rows())?;
            (model, rows.joints, rows.q)
        }
        Played::Urdf(model) => (model, t.columns().to_vec(), t.rows().to_vec()),
        Played::Held(model, held) => {
            // The held joints as constant columns after the trajectory's own.
            let mut names = t.columns().to_vec();
            names.extend(held.iter().map(|(n, _)| n.clone()));
            let rows = t
                .rows()
                .iter()
                .map(|row| {
                    row.iter()
                        .copied()
                        .chain(held.iter().map(|h| h.1))
                        .collect()
                })
                .collect();
            (model, names, rows)
        }
    };
    let index = model.actuated_columns(&names)?;
    Ok(rows
        .iter()
        .map(|row| index.iter().map(|&c| row[c]).collect())
        .collect())
}

/// What a page draws of a robot's collisions: its collision geometry, and the checker
/// of its frames (the pairs the allowed-collision matrix, computed as MoveIt's setup
/// assistant does, leaves).
#[derive(Debug, Clone)]
pub struct ViewCollisions {
    /// Every link's collision shapes.
    pub geometry: robot_collision::RobotGeometry,
    /// The frames' checker.
    pub checker: robot_collision::CollisionModel,
}

/// The collision geometry of `model`, read from `urdf` (meshes through `packages`), and
/// its checker.
///
/// # Errors
/// [`RobotError::Collision`]: a mesh missing or unreadable.
pub fn view_collisions(
    model: &urdf_model::Model,
    urdf: &std::path::Path,
    packages: &robot_collision::PackagePaths,
) -> Result<ViewCollisions, RobotError> {
    let geometry = robot_collision::RobotGeometry::from_urdf(
        model,
        urdf,
        packages,
        robot_collision::MissingMeshes::Error,
    )?;
    let allowed = robot_collision::AllowedCollisions::compute(
        model,
        &geometry,
        &robot_collision::AcmOptions::default(),
    )?;
    let checker = robot_collision::CollisionModel::new(
        model,
        geometry.clone(),
        allowed,
        &robot_collision::Scene::empty(),
    )?;
    Ok(ViewCollisions { geometry, checker })
}

/// The pairs in contact at each row of `t` played on `robot` (for
/// [`Playback::with_contacts`]).
///
/// # Errors
/// As [`playback`].
pub fn frame_contacts(
    checker: &robot_collision::CollisionModel,
    robot: Played<'_>,
    t: &Trajectory,
) -> Result<Vec<Vec<[String; 2]>>, RobotError> {
    let mut data = checker.data();
    configurations(robot, t)?
        .iter()
        .map(|q| {
            Ok(checker
                .contacts(&mut data, q)?
                .into_iter()
                .map(|c| [c.a, c.b])
                .collect())
        })
        .collect()
}
