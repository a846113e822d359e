//! A robot playing its trajectories in one self-contained HTML page.
//!
//! The main types: [`View`] (a robot's [`Model`] and what it plays), [`Playback`] (one
//! trajectory: the actuated coordinates of each frame, optionally the time of each frame
//! and the graph node it is at) and [`Graph`] (points and edges drawn beside the robot,
//! such as a map's nodes in the tips' space). Every link pose of every frame is computed
//! here, with [`urdf_model`]'s forward kinematics, and embedded in the page as
//! little-endian `f64`s; the page's script (no library, no request: it opens from
//! `file://` with no network) only projects and draws. Nothing here knows of maps: a
//! graph is points and edges.
//!
//! What the page shows: the links' `<visual>` boxes, cylinders, capsules and spheres
//! (flat-shaded, depth-sorted on a 2-D canvas), their meshes when
//! [`View::with_visual_meshes`] read them (else a mesh shape as its frame's three axes,
//! with a note saying so), the links' collision geometry instead when the page's box is
//! ticked ([`View::with_collision_geometry`]), the links in contact at a frame in red
//! ([`Playback::with_contacts`]), a line from parent to child where a parent has no drawn
//! shape (a skeleton for mesh-only robots), the tips' traces, the graph with the
//! current node highlighted. Controls: play/pause, frame slider, speed, trajectory
//! chooser, orbit (drag), pan (shift-drag or right-drag), zoom (wheel), keys (space,
//! ←/→, shift for ten frames, Home/End).
//!
//! # Conventions
//! World frame = the URDF's root link frame, z up for the camera, metres. A pose is
//! stored as `(x, y, z, qx, qy, qz, qw)`, frame-major then link.
//!
//! # Test hook
//! `window.stragenViewer` is the page's first viewer (`window.stragenViewers` all of
//! them): `seek(k)` shows frame `k` (0-based, clamped) and returns it, `frameCount()`,
//! `frame()`, `linkPosition(name)` the world position of a carried link's origin at the
//! current frame (m, `null` for a link not carried), `links()`, `tips()`,
//! `trajectories()`, `current()`, `select(i)`, `play()`, `pause()`, `isPlaying()`,
//! `contacts()` (the pairs in contact at the current frame), `contactFrames()`,
//! `showCollision(on)` (returns whether the collision geometry is shown),
//! `collisionShown()`, `facesDrawn()`.
//! The page carries the links with a shape, the tips, and the root.
//!
//! # Example
//! ```
//! use robot_view::{Playback, View};
//! let model = urdf_model::Model::from_urdf_str(r#"<robot name="arm">
//!   <link name="base"><visual><geometry><box size="0.1 0.1 0.05"/></geometry></visual></link>
//!   <link name="rod"><visual><origin xyz="0.25 0 0" rpy="0 1.5707963 0"/>
//!     <geometry><cylinder radius="0.02" length="0.5"/></geometry></visual></link>
//!   <link name="tip"/>
//!   <joint name="hinge" type="continuous"><parent link="base"/><child link="rod"/><axis xyz="0 0 1"/></joint>
//!   <joint name="end" type="fixed"><parent link="rod"/><child link="tip"/><origin xyz="0.5 0 0"/></joint>
//! </robot>"#)?;
//! let mut view = View::new(&model).titled("A swinging rod");
//! let q: Vec<Vec<f64>> = (0..50).map(|k| vec![k as f64 * 0.05]).collect();
//! view.add_playback(Playback::new("swing", q))?;
//! let html = view.to_html();
//! assert!(html.starts_with("<!doctype html>") && html.contains("stragenViewer"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use base64::Engine as _;
use serde_json::{Value, json};
use urdf_model::{Geometry, LinkId, Model, UrdfError};

/// The viewer's script, embedded in every page.
pub const SCRIPT: &str = include_str!("assets/viewer.js");
/// The viewer's style sheet, embedded in every page.
pub const STYLE: &str = include_str!("assets/viewer.css");
/// Largest amount of embedded pose and graph data, bytes (256 MiB, about 600 000 frames
/// of a 16-link robot): a larger view is refused with [`ViewError::TooLarge`].
pub const MAX_EMBEDDED_BYTES: usize = 256 << 20;

/// What a view refuses.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ViewError {
    /// A trajectory has no frame.
    #[error("trajectory `{trajectory}` has no frame")]
    Empty {
        /// The trajectory's name.
        trajectory: String,
    },
    /// A frame has not one value per actuated coordinate.
    #[error(
        "trajectory `{trajectory}`, frame {frame}: {got} coordinates, the robot has {expected}"
    )]
    WrongWidth {
        /// The trajectory's name.
        trajectory: String,
        /// The frame (0-based).
        frame: usize,
        /// The robot's actuated coordinates.
        expected: usize,
        /// Values given.
        got: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("trajectory `{trajectory}`, frame {frame}: joint `{joint}` is {value}")]
    NotFinite {
        /// The trajectory's name.
        trajectory: String,
        /// The frame (0-based).
        frame: usize,
        /// The actuated joint.
        joint: String,
        /// The value.
        value: f64,
    },
    /// Frame times that are not one finite, non-decreasing value per frame.
    #[error("trajectory `{trajectory}`: times: {problem}")]
    Times {
        /// The trajectory's name.
        trajectory: String,
        /// What is wrong.
        problem: String,
    },
    /// Graph nodes per frame that do not fit the graph.
    #[error("trajectory `{trajectory}`: nodes: {problem}")]
    Nodes {
        /// The trajectory's name.
        trajectory: String,
        /// What is wrong.
        problem: String,
    },
    /// A graph that cannot be drawn.
    #[error("graph `{graph}`: {problem}")]
    Graph {
        /// The graph's name.
        graph: String,
        /// What is wrong.
        problem: String,
    },
    /// A tip named that the robot does not have.
    #[error(transparent)]
    Urdf(#[from] UrdfError),
    /// Collision geometry of another robot, or contacts that do not fit a trajectory.
    #[error("{problem}")]
    Collisions {
        /// What is wrong.
        problem: String,
    },
    /// More data than [`MAX_EMBEDDED_BYTES`].
    #[error("the view would embed {bytes} bytes of poses and graphs, more than {limit}")]
    TooLarge {
        /// Bytes the view would embed.
        bytes: usize,
        /// The limit.
        limit: usize,
    },
}

/// A graph's index in its [`View`], from [`View::add_graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GraphId(pub usize);

/// Points and edges drawn beside the robot, in the world frame: one [`Layer`] of points
/// per drawing of the nodes (the same edges join each layer's points).
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    /// Its name, shown in the page.
    pub name: String,
    /// The node positions, one layer per way of placing them (a map's nodes at each
    /// tip's learned position, say); every layer has one point per node.
    pub layers: Vec<Layer>,
    /// The edges, as pairs of node indices.
    pub edges: Vec<[u32; 2]>,
}

/// One placing of a graph's nodes.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Its name (a tip's, say).
    pub name: String,
    /// A world position per node, m.
    pub points: Vec<[f64; 3]>,
}

/// One trajectory to play.
#[derive(Debug, Clone, PartialEq)]
pub struct Playback {
    name: String,
    q: Vec<Vec<f64>>,
    times: Option<Vec<f64>>,
    graph: Option<(GraphId, Vec<Option<u32>>)>,
    contacts: Option<Vec<Vec<[String; 2]>>>,
}

impl Playback {
    /// A trajectory named `name`: per frame the robot's actuated coordinates, in
    /// [`Model::actuated`] order (rad or m). Played at 30 frames per second unless
    /// [timed](Playback::timed).
    pub fn new(name: impl Into<String>, q: Vec<Vec<f64>>) -> Playback {
        Playback {
            name: name.into(),
            q,
            times: None,
            graph: None,
            contacts: None,
        }
    }

    /// The pairs of links (or a link and an obstacle) in contact at each frame: the page
    /// marks those frames and colours the links.
    pub fn with_contacts(mut self, contacts: Vec<Vec<[String; 2]>>) -> Playback {
        self.contacts = Some(contacts);
        self
    }

    /// The time of each frame, s (non-decreasing): played in real time.
    pub fn timed(mut self, times: Vec<f64>) -> Playback {
        self.times = Some(times);
        self
    }

    /// The node of `graph` each frame is at (`None` between nodes), highlighted.
    pub fn on_graph(mut self, graph: GraphId, nodes: Vec<Option<u32>>) -> Playback {
        self.graph = Some((graph, nodes));
        self
    }
}

/// A robot and what it plays; written as a page by [`View::to_html`] (or as a
/// fragment for a page of one's own by [`View::to_fragment`]).
#[derive(Debug, Clone)]
pub struct View<'m> {
    model: &'m Model,
    title: String,
    /// The links carried, in tree order (the root first).
    carried: Vec<LinkId>,
    tips: Vec<usize>,
    graphs: Vec<Value>,
    graph_nodes: Vec<usize>,
    playbacks: Vec<Playback>,
    graph_bytes: usize,
    /// Per link of the model, its collision shapes as triangle meshes (JSON), when given.
    collision: Option<Vec<Vec<Value>>>,
    /// Visual meshes read from their files: (link of the model, visual) → triangles (JSON).
    meshes: std::collections::HashMap<(usize, usize), Value>,
    /// Bytes of the meshes embedded (collision and visual).
    mesh_bytes: usize,
}

/// The most triangles a visual mesh is drawn with: larger ones are simplified by vertex
/// clustering (Rossignac and Borrel, 1993) to at most this many.
pub const MAX_MESH_TRIANGLES: usize = 2000;

/// Vertices rounded to 10 µm and triangles, as the page reads a mesh.
fn mesh_json(vertices: &[[f64; 3]], triangles: &[[u32; 3]]) -> Value {
    let flat: Vec<f64> = vertices
        .iter()
        .flatten()
        .map(|v| (v * 1e5).round() / 1e5)
        .collect();
    let idx: Vec<u32> = triangles.iter().flatten().copied().collect();
    json!({"vertices": flat, "triangles": idx})
}

/// The mesh simplified to at most `budget` triangles by vertex clustering: vertices in
/// one cell of a grid become their mean, triangles whose corners fall in fewer than
/// three cells are dropped; the grid coarsens until the budget is met.
fn simplify(
    vertices: &[[f64; 3]],
    triangles: &[[u32; 3]],
    budget: usize,
) -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
    if triangles.len() <= budget {
        return (vertices.to_vec(), triangles.to_vec());
    }
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in vertices {
        for a in 0..3 {
            lo[a] = lo[a].min(v[a]);
            hi[a] = hi[a].max(v[a]);
        }
    }
    let diagonal = (0..3)
        .map(|a| (hi[a] - lo[a]).powi(2))
        .sum::<f64>()
        .sqrt()
        .max(1e-9);
    let mut cell = diagonal / 256.0;
    loop {
        let mut index: std::collections::HashMap<[i64; 3], u32> = Default::default();
        let mut sums: Vec<([f64; 3], f64)> = Vec::new();
        let remap: Vec<u32> = vertices
            .iter()
            .map(|v| {
                let key = [0, 1, 2].map(|a| ((v[a] - lo[a]) / cell).floor() as i64);
                let k = *index.entry(key).or_insert_with(|| {
                    sums.push(([0.0; 3], 0.0));
                    (sums.len() - 1) as u32
                });
                let s = &mut sums[k as usize];
                for (sum, x) in s.0.iter_mut().zip(v) {
                    *sum += x;
                }
                s.1 += 1.0;
                k
            })
            .collect();
        let mut kept: Vec<[u32; 3]> = triangles
            .iter()
            .map(|t| t.map(|i| remap[i as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .collect();
        kept.sort_unstable();
        kept.dedup();
        if kept.len() <= budget {
            let merged = sums.iter().map(|(s, n)| s.map(|x| x / n)).collect();
            return (merged, kept);
        }
        cell *= 1.5;
    }
}

/// Little-endian bytes of `values`, in base 64.
fn base64_f64(values: &[f64]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

fn base64_u32(values: impl Iterator<Item = u32>) -> String {
    let bytes: Vec<u8> = values.flat_map(|v| v.to_le_bytes()).collect();
    base64::engine::general_purpose::STANDARD.encode(bytes)
}

/// `(x, y, z, qx, qy, qz, qw)` of a pose.
fn pose7(pose: &nalgebra::Isometry3<f64>) -> [f64; 7] {
    let t = pose.translation.vector;
    let q = pose.rotation.coords;
    [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
}

/// Text for HTML: `&`, `<`, `>` and `"` escaped.
pub fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl<'m> View<'m> {
    /// A view of `model`, its tips being its leaf links (change with
    /// [`View::with_tips`]).
    pub fn new(model: &'m Model) -> View<'m> {
        let carried: Vec<LinkId> = (0..model.links().len())
            .filter(|&k| {
                let link = &model.links()[k];
                k == 0 || !link.visuals.is_empty() || link.children.is_empty()
            })
            .map(|k| {
                model
                    .link_id(&model.links()[k].name)
                    .expect("a link of the model")
            })
            .collect();
        let tips = carried
            .iter()
            .enumerate()
            .filter(|&(k, &l)| k > 0 && model.link(l).children.is_empty())
            .map(|(k, _)| k)
            .collect();
        View {
            model,
            title: model.name().to_owned(),
            carried,
            tips,
            graphs: Vec::new(),
            graph_nodes: Vec::new(),
            playbacks: Vec::new(),
            graph_bytes: 0,
            collision: None,
            meshes: std::collections::HashMap::new(),
            mesh_bytes: 0,
        }
    }

    /// Draws each carried link's collision geometry (a robot-collision
    /// [`RobotGeometry`](robot_collision::RobotGeometry): primitives and mesh hulls) when
    /// the page's *collision geometry* box is ticked — ticked at first when some link's
    /// visuals are meshes the page has no triangles for.
    ///
    /// # Errors
    /// [`ViewError::Collisions`] for geometry of another robot; [`ViewError::TooLarge`].
    pub fn with_collision_geometry(
        mut self,
        geometry: &robot_collision::RobotGeometry,
    ) -> Result<View<'m>, ViewError> {
        let bodies = geometry.links();
        if bodies.len() != self.model.links().len()
            || bodies
                .iter()
                .zip(self.model.links())
                .any(|(b, l)| b.name != l.name)
        {
            return Err(ViewError::Collisions {
                problem: "the collision geometry is of another robot".to_owned(),
            });
        }
        let mut bytes = 0;
        let shapes: Vec<Vec<Value>> = bodies
            .iter()
            .map(|body| {
                body.shapes
                    .iter()
                    .map(|shape| {
                        let (v, t) = shape.triangles();
                        bytes += v.len() * 30 + t.len() * 18;
                        let mut j = mesh_json(&v, &t);
                        j["type"] = json!("trimesh");
                        j["convex"] = json!(true);
                        j["what"] = json!(shape.what);
                        j
                    })
                    .collect()
            })
            .collect();
        self.check_size(bytes)?;
        self.mesh_bytes += bytes;
        self.collision = Some(shapes);
        Ok(self)
    }

    /// Reads every carried link's visual meshes (STL, COLLADA, OBJ; `package://` names
    /// through `packages`, relative ones from the URDF's folder), each simplified to at
    /// most [`MAX_MESH_TRIANGLES`] triangles, to draw them as themselves. Returns one
    /// warning per mesh that could not be read (it stays drawn as its frame's axes).
    pub fn with_visual_meshes(
        &mut self,
        urdf: &std::path::Path,
        packages: &robot_collision::PackagePaths,
    ) -> Vec<String> {
        let base = urdf.parent().unwrap_or(std::path::Path::new("."));
        let mut warnings = Vec::new();
        for &l in &self.carried {
            let link = self.model.link(l);
            for (k, visual) in link.visuals.iter().enumerate() {
                let Geometry::Mesh { filename, scale } = &visual.geometry else {
                    continue;
                };
                let read = packages
                    .resolve(filename, base)
                    .map_err(|tried| {
                        format!(
                            "not found (tried {})",
                            tried
                                .iter()
                                .map(|p| p.display().to_string())
                                .collect::<Vec<_>>()
                                .join(", ")
                        )
                    })
                    .and_then(|path| {
                        robot_collision::read_triangles(&path, [scale.x, scale.y, scale.z])
                    });
                match read {
                    Ok((v, t)) => {
                        let (v, t) = simplify(&v, &t, MAX_MESH_TRIANGLES);
                        let bytes = v.len() * 30 + t.len() * 18;
                        if let Err(e) = self.check_size(bytes) {
                            warnings.push(format!("link `{}`: mesh `{filename}`: {e}", link.name));
                            continue;
                        }
                        self.mesh_bytes += bytes;
                        self.meshes.insert((l.index(), k), mesh_json(&v, &t));
                    }
                    Err(problem) => warnings.push(format!(
                        "link `{}`: visual mesh `{filename}`: {problem} (drawn as its frame's axes)",
                        link.name
                    )),
                }
            }
        }
        warnings
    }

    /// The page's title (the robot's name by default).
    pub fn titled(mut self, title: impl Into<String>) -> View<'m> {
        self.title = title.into();
        self
    }

    /// The links whose traces are drawn and which are marked, by name (carried too).
    ///
    /// # Errors
    /// [`ViewError::Urdf`] for a name the robot does not have; nothing is changed.
    pub fn with_tips<S: AsRef<str>>(mut self, names: &[S]) -> Result<View<'m>, ViewError> {
        let ids = names
            .iter()
            .map(|n| self.model.link_id(n.as_ref()))
            .collect::<Result<Vec<_>, _>>()?;
        for &id in &ids {
            if !self.carried.contains(&id) {
                self.carried.push(id);
            }
        }
        self.carried.sort_by_key(|l| l.index());
        self.tips = ids
            .iter()
            .map(|id| self.carried.iter().position(|c| c == id).expect("carried"))
            .collect();
        let bytes = self.bytes();
        if bytes > MAX_EMBEDDED_BYTES {
            return Err(ViewError::TooLarge {
                bytes,
                limit: MAX_EMBEDDED_BYTES,
            });
        }
        Ok(self)
    }

    /// Adds a graph drawn beside the robot; its id is for [`Playback::on_graph`].
    ///
    /// # Errors
    /// [`ViewError::Graph`] for a layer of another size than the first, a non-finite
    /// point or an edge to a node that does not exist; [`ViewError::TooLarge`].
    pub fn add_graph(&mut self, graph: Graph) -> Result<GraphId, ViewError> {
        let problem = |problem: String| ViewError::Graph {
            graph: graph.name.clone(),
            problem,
        };
        let nodes = graph.layers.first().map_or(0, |l| l.points.len());
        for layer in &graph.layers {
            if layer.points.len() != nodes {
                return Err(problem(format!(
                    "layer `{}` has {} points, the first has {nodes}",
                    layer.name,
                    layer.points.len()
                )));
            }
            if let Some(k) = layer
                .points
                .iter()
                .position(|p| p.iter().any(|v| !v.is_finite()))
            {
                return Err(problem(format!(
                    "layer `{}`: node {k} is not finite",
                    layer.name
                )));
            }
        }
        if let Some(e) = graph
            .edges
            .iter()
            .find(|e| e.iter().any(|&n| n as usize >= nodes))
        {
            return Err(problem(format!(
                "edge {}–{} names a node beyond the {nodes} nodes",
                e[0], e[1]
            )));
        }
        let bytes = (graph.layers.len() * nodes * 24).saturating_add(graph.edges.len() * 8);
        self.check_size(bytes)?;
        self.graph_bytes += bytes;
        self.graphs.push(json!({
            "name": graph.name,
            "layers": graph.layers.iter().map(|l| json!({
                "name": l.name,
                "points": base64_f64(&l.points.iter().flatten().copied().collect::<Vec<_>>()),
            })).collect::<Vec<_>>(),
            "edges": base64_u32(graph.edges.iter().flatten().copied()),
        }));
        self.graph_nodes.push(nodes);
        Ok(GraphId(self.graphs.len() - 1))
    }

    /// Bytes of poses (56 per carried link and frame) and graphs the page embeds.
    fn bytes(&self) -> usize {
        let frames: usize = self.playbacks.iter().map(|p| p.q.len()).sum();
        frames
            .saturating_mul(self.carried.len())
            .saturating_mul(56)
            .saturating_add(self.graph_bytes)
            .saturating_add(self.mesh_bytes)
    }

    /// Refuses `extra` more bytes beyond [`MAX_EMBEDDED_BYTES`].
    fn check_size(&self, extra: usize) -> Result<(), ViewError> {
        let bytes = self.bytes().saturating_add(extra);
        if bytes > MAX_EMBEDDED_BYTES {
            return Err(ViewError::TooLarge {
                bytes,
                limit: MAX_EMBEDDED_BYTES,
            });
        }
        Ok(())
    }

    /// Adds a trajectory (its poses are computed when the page is written).
    ///
    /// # Errors
    /// [`ViewError::Empty`], [`ViewError::WrongWidth`], [`ViewError::NotFinite`] for the
    /// coordinates, [`ViewError::Times`] and [`ViewError::Nodes`] for the optional
    /// parts, [`ViewError::TooLarge`]; the view is unchanged on error.
    ///
    /// # Complexity
    /// O(frames × coordinates); the page costs O(frames × links) time and embeds 56
    /// bytes per link and frame.
    pub fn add_playback(&mut self, playback: Playback) -> Result<(), ViewError> {
        let name = &playback.name;
        let frames = playback.q.len();
        if frames == 0 {
            return Err(ViewError::Empty {
                trajectory: name.clone(),
            });
        }
        let dof = self.model.dof();
        for (frame, q) in playback.q.iter().enumerate() {
            if q.len() != dof {
                return Err(ViewError::WrongWidth {
                    trajectory: name.clone(),
                    frame,
                    expected: dof,
                    got: q.len(),
                });
            }
            if let Some(k) = q.iter().position(|v| !v.is_finite()) {
                return Err(ViewError::NotFinite {
                    trajectory: name.clone(),
                    frame,
                    joint: self.model.joint(self.model.actuated()[k]).name.clone(),
                    value: q[k],
                });
            }
        }
        if let Some(times) = &playback.times {
            let problem = |problem: String| ViewError::Times {
                trajectory: name.clone(),
                problem,
            };
            if times.len() != frames {
                return Err(problem(format!(
                    "{} times for {frames} frames",
                    times.len()
                )));
            }
            if let Some(k) = times.iter().position(|t| !t.is_finite()) {
                return Err(problem(format!("frame {k}: {} is not finite", times[k])));
            }
            if let Some(k) = times.windows(2).position(|w| w[1] < w[0]) {
                return Err(problem(format!(
                    "frame {}: {} is before the previous frame's {}",
                    k + 1,
                    times[k + 1],
                    times[k]
                )));
            }
        }
        if let Some((id, nodes)) = &playback.graph {
            let problem = |problem: String| ViewError::Nodes {
                trajectory: name.clone(),
                problem,
            };
            let size = *self
                .graph_nodes
                .get(id.0)
                .ok_or_else(|| problem(format!("graph {} does not exist", id.0)))?;
            if nodes.len() != frames {
                return Err(problem(format!(
                    "{} nodes for {frames} frames",
                    nodes.len()
                )));
            }
            if let Some((k, n)) = nodes
                .iter()
                .enumerate()
                .find_map(|(k, n)| n.filter(|&n| n as usize >= size).map(|n| (k, n)))
            {
                return Err(problem(format!(
                    "frame {k}: node {n} is beyond the graph's {size} nodes"
                )));
            }
        }
        if let Some(contacts) = &playback.contacts
            && contacts.len() != frames
        {
            return Err(ViewError::Collisions {
                problem: format!(
                    "trajectory `{name}`: contacts for {} frames, {frames} frames",
                    contacts.len()
                ),
            });
        }
        self.check_size(frames.saturating_mul(self.carried.len()).saturating_mul(56))?;
        self.playbacks.push(playback);
        Ok(())
    }

    /// A trajectory's data, every carried link's pose at every frame computed.
    fn trajectory_data(&self, playback: &Playback) -> Value {
        let mut data = self.model.data();
        let mut poses = Vec::with_capacity(playback.q.len() * self.carried.len() * 7);
        for q in &playback.q {
            self.model
                .forward(&mut data, q)
                .expect("the coordinates were checked when the playback was added");
            for &l in &self.carried {
                poses.extend(pose7(self.model.link_pose(&data, l)));
            }
        }
        json!({
            "name": playback.name,
            "frames": playback.q.len(),
            "times": playback.times,
            "graph": playback.graph.as_ref().map(|(g, _)| g.0),
            "nodes": playback.graph.as_ref().map(|(_, n)| n),
            "contacts": playback.contacts,
            "poses": base64_f64(&poses),
        })
    }

    /// The number of trajectories added.
    pub fn len(&self) -> usize {
        self.playbacks.len()
    }

    /// Whether no trajectory was added.
    pub fn is_empty(&self) -> bool {
        self.playbacks.is_empty()
    }

    /// The notes the page shows: which shapes are meshes, drawn as their frames.
    pub fn notes(&self) -> Vec<String> {
        let meshes: Vec<String> = self
            .carried
            .iter()
            .flat_map(|&l| {
                let link = self.model.link(l);
                link.visuals
                    .iter()
                    .enumerate()
                    .filter_map(move |(k, v)| match &v.geometry {
                        Geometry::Mesh { .. } if self.meshes.contains_key(&(l.index(), k)) => None,
                        Geometry::Mesh { filename, .. } => {
                            let file = filename.rsplit('/').next().unwrap_or(filename);
                            Some(format!("{} ({file})", link.name))
                        }
                        _ => None,
                    })
            })
            .collect();
        if meshes.is_empty() {
            return Vec::new();
        }
        vec![format!(
            "{} drawn as {} axes (their files were not read: `stragen view --package-path` \
             finds them; the collision geometry box shows the links' collision shapes): {}",
            if meshes.len() == 1 {
                "one mesh shape is"
            } else {
                "mesh shapes are"
            },
            if meshes.len() == 1 {
                "its frame's"
            } else {
                "their frames'"
            },
            meshes.join(", ")
        )]
    }

    /// The view's data, as the page's script reads it.
    fn data(&self) -> Value {
        let index = |l: LinkId| self.carried.iter().position(|&c| c == l);
        let links: Vec<Value> = self
            .carried
            .iter()
            .map(|&l| {
                let link = self.model.link(l);
                // The nearest carried ancestor.
                let parent = self
                    .model
                    .path(l)
                    .iter()
                    .rev()
                    .map(|&j| self.model.joint(j).parent)
                    .find_map(index);
                let drawn = |l: LinkId| {
                    self.model
                        .link(l)
                        .visuals
                        .iter()
                        .any(|v| !matches!(v.geometry, Geometry::Mesh { .. }))
                };
                let bone = parent.is_some_and(|p| !drawn(self.carried[p]));
                let shapes: Vec<Value> = link
                    .visuals
                    .iter()
                    .enumerate()
                    .map(|(k, v)| {
                        let mut shape = match &v.geometry {
                            Geometry::Box { size } => {
                                json!({"type": "box", "size": [size.x, size.y, size.z]})
                            }
                            Geometry::Cylinder { radius, length } => {
                                json!({"type": "cylinder", "radius": radius, "length": length})
                            }
                            Geometry::Capsule { radius, length } => {
                                json!({"type": "capsule", "radius": radius, "length": length})
                            }
                            Geometry::Sphere { radius } => {
                                json!({"type": "sphere", "radius": radius})
                            }
                            Geometry::Mesh { filename, .. } => match self.meshes.get(&(l.index(), k)) {
                                Some(mesh) => {
                                    let mut m = mesh.clone();
                                    m["type"] = json!("trimesh");
                                    m["convex"] = json!(false);
                                    m["filename"] = json!(filename);
                                    m
                                }
                                None => json!({"type": "mesh", "filename": filename}),
                            },
                            _ => json!({"type": "unknown"}),
                        };
                        shape["origin"] = json!(pose7(&v.origin));
                        shape["rgba"] = json!(v.rgba);
                        shape
                    })
                    .collect();
                let collision = self
                    .collision
                    .as_ref()
                    .map_or_else(Vec::new, |c| c[l.index()].clone());
                json!({"name": link.name, "parent": parent, "bone": bone, "shapes": shapes, "collision": collision})
            })
            .collect();
        // Collision geometry shown at first where visual meshes have no triangles here.
        let undrawn = self.carried.iter().any(|&l| {
            self.model.link(l).visuals.iter().enumerate().any(|(k, v)| {
                matches!(v.geometry, Geometry::Mesh { .. })
                    && !self.meshes.contains_key(&(l.index(), k))
            })
        });
        json!({
            "title": self.title,
            "links": links,
            "collisionShown": self.collision.is_some() && undrawn,
            "tips": self.tips,
            "notes": self.notes(),
            "graphs": self.graphs,
            "trajectories": self.playbacks.iter().map(|p| self.trajectory_data(p)).collect::<Vec<_>>(),
        })
    }

    /// The viewer as an HTML fragment (a `<div class="sv">` with its data), for a page
    /// that includes [`STYLE`] and, after its last viewer, [`SCRIPT`].
    pub fn to_fragment(&self) -> String {
        // `<` escaped, so that no `</script>` can end the data early.
        let data = serde_json::to_string(&self.data())
            .expect("the view's data serializes")
            .replace('<', "\\u003c");
        format!(
            r#"<div class="sv">
<div class="sv-title">{title}</div>
<div class="sv-bar">
<select class="sv-trajectory" aria-label="trajectory"></select>
<button class="sv-play" type="button">▶ Play</button>
<input class="sv-slider" type="range" min="0" max="0" value="0" step="1" aria-label="frame">
<label>speed <select class="sv-speed" aria-label="speed"></select></label>
<label><input class="sv-traces" type="checkbox" checked> tip traces</label>
<label><input class="sv-graph" type="checkbox" checked> map</label>
<label class="sv-collision-label"><input class="sv-collision" type="checkbox"> collision geometry</label>
<button class="sv-reset" type="button">reset view</button>
<span class="sv-frame"></span>
<span class="sv-contact"></span>
</div>
<canvas class="sv-canvas" tabindex="0"></canvas>
<div class="sv-help">drag: orbit · shift-drag or right-drag: pan · wheel: zoom · space: play/pause · ←/→: one frame (shift: ten) · Home/End</div>
<ul class="sv-notes"></ul>
<script type="application/json" class="sv-data">{data}</script>
</div>
"#,
            title = escape_html(&self.title),
        )
    }

    /// The viewer as a whole page: self-contained, no request of any kind.
    pub fn to_html(&self) -> String {
        format!(
            "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <link rel=\"icon\" href=\"data:,\">\n<title>{title}</title>\n<style>\n{STYLE}</style>\n\
             </head>\n<body>\n{fragment}<script>\n{SCRIPT}</script>\n</body>\n</html>\n",
            title = escape_html(&self.title),
            fragment = self.to_fragment(),
        )
    }
}
