//! Planning from queries to trajectories, one or a batch in parallel.
//!
//! As Pinocchio keeps a `Model` apart from its `Data`, a [`Planner`] keeps the map (shared,
//! read-only, an [`Arc<Map>`]) apart from what planning on it prepares: the map's
//! component labels, built once, and each roadmap, built the first time a query asks for
//! its k and kept for every later query. Build one planner per map and reuse it.

use crate::SmoothMode;
use crate::state::{StateModel, States};
use crate::trajectory::{End, RowKind, Smooth, TIES_WORTH_A_WARNING};
use crate::validity::{Blocked, BlockedSummary, Validity};
use crate::{
    Criterion, DiffusionOptions, Path, PlanError, Query, Roadmap, Trajectory, diffusion_path,
    match_query, roadmap_path,
};
use rayon::prelude::*;
use std::str::FromStr;
use std::sync::{Arc, Mutex, PoisonError};
use stragen_groups::Layout;
use stragen_map::{Map, NodeId};

/// Which planner. The default is the paper's diffusion with default options.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Method {
    /// The paper's energy diffusion (fewest hops, roughly).
    Diffusion(DiffusionOptions),
    /// The exact minimum-cost path under a criterion.
    Optimal(Criterion),
    /// The exact minimum-cost path on a roadmap of known segments (spec section 13).
    Roadmap(RoadmapOptions),
}

/// A planner by name, as the CLI's `--planner` and Python's `planner=` give it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlannerKind {
    /// `diffusion`: the paper's energy diffusion.
    Diffusion,
    /// `optimal`: the exact minimum-cost path under a criterion.
    Optimal,
    /// `roadmap`: the minimum-cost path on the roadmap of known segments.
    Roadmap,
}

impl PlannerKind {
    /// Every planner, in the order the documentation lists them.
    pub const ALL: [PlannerKind; 3] = [
        PlannerKind::Diffusion,
        PlannerKind::Optimal,
        PlannerKind::Roadmap,
    ];

    /// Its name: `diffusion`, `optimal` or `roadmap`.
    pub fn name(self) -> &'static str {
        match self {
            PlannerKind::Diffusion => "diffusion",
            PlannerKind::Optimal => "optimal",
            PlannerKind::Roadmap => "roadmap",
        }
    }
}

impl std::fmt::Display for PlannerKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PlannerKind {
    type Err = PlanError;

    fn from_str(s: &str) -> Result<PlannerKind, PlanError> {
        PlannerKind::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| PlanError::UnknownPlanner { name: s.to_owned() })
    }
}

/// The roadmap planner's options.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadmapOptions {
    /// The edge cost.
    pub criterion: Criterion,
    /// Nearest neighbours (on η) each node is offered to.
    pub k: usize,
    /// Multiples of the map's threshold that count as known (1: training's own test).
    pub tolerance: f64,
}

/// How queries become trajectories, whatever the planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanOptions {
    /// Shortcut the path ([`shortcut`](crate::shortcut())): rows then stay on known states.
    pub shortcut: bool,
    /// Smooth the trajectory ([`crate::smooth_polyline`]): move its corners wherever the
    /// new segments are known (at the roadmap's tolerance, else training's test) and, with
    /// a validity, valid; the ends and every map edge that is not known stay.
    /// [`Trajectory::smoothing`] says how much it shortened.
    pub smooth: Option<SmoothMode>,
    /// A start or target the map does not know ([`PlanError::UnknownQuery`]), or an
    /// exact one joined to its node by a segment the map does not know
    /// ([`PlanError::UnknownJoin`]), is an error instead of a warning.
    pub strict: bool,
    /// A partial target keeps the start's values on the columns it leaves unnamed in
    /// the groups it names (MoveIt's joint goal: name one joint, the others stay where
    /// they are). Default on; off, the target's node supplies them.
    pub keep_rest: bool,
}

impl Default for PlanOptions {
    /// No shortcut or smoothing, unknown queries a warning, keep-rest on.
    fn default() -> PlanOptions {
        PlanOptions {
            shortcut: false,
            smooth: None,
            strict: false,
            keep_rest: true,
        }
    }
}

impl Default for Method {
    fn default() -> Method {
        Method::diffusion()
    }
}

impl Method {
    /// The paper's diffusion with default options.
    pub fn diffusion() -> Method {
        Method::Diffusion(DiffusionOptions::default())
    }

    /// The exact minimum-cost path under `criterion`.
    pub fn optimal(criterion: Criterion) -> Method {
        Method::Optimal(criterion)
    }

    /// The criterion-optimal path on the roadmap of `k` nearest neighbours.
    pub fn roadmap(criterion: Criterion, k: usize) -> Method {
        Method::Roadmap(RoadmapOptions {
            criterion,
            k,
            tolerance: 1.0,
        })
    }

    /// This roadmap method with the known set widened (or narrowed) to `tolerance` times
    /// the map's threshold ([`Roadmap::build_with_tolerance`]).
    ///
    /// # Errors
    /// [`PlanError::OptionNotApplicable`] for another planner,
    /// [`PlanError::InvalidTolerance`].
    pub fn with_tolerance(self, tolerance: f64) -> Result<Method, PlanError> {
        match self {
            Method::Roadmap(options) => {
                crate::roadmap::check_tolerance(tolerance)?;
                Ok(Method::Roadmap(RoadmapOptions {
                    tolerance,
                    ..options
                }))
            }
            other => Err(PlanError::OptionNotApplicable {
                option: "tolerance",
                planner: other.kind(),
            }),
        }
    }

    /// The method a user names: a planner, the group an edge costs (a name or a 1-based
    /// number, [`Layout::find_group`]), and the roadmap's k. This is the one place the
    /// CLI's `--planner/--criterion/--k` and Python's `planner=, criterion=, k=` are
    /// checked.
    ///
    /// * `criterion` — optimal and roadmap planners; `None` is the layout's first group.
    ///   Given to the diffusion planner (which has no edge cost) it is an error.
    /// * `k` — the roadmap planner only, 1 ..= [`MAX_K`](crate::MAX_K); `None` is
    ///   [`DEFAULT_K`](crate::DEFAULT_K).
    ///
    /// # Errors
    /// [`PlanError::OptionNotApplicable`] for a criterion or k the planner does not take,
    /// [`PlanError::InvalidK`], [`PlanError::UnknownGroup`].
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::Layout;
    /// use stragen_plan::{Method, PlannerKind};
    /// # let layout = Layout::from_json(r#"{"groups": [
    /// #   {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
    /// #   {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]}]}"#)?;
    /// let by_angle = Method::resolve(&layout, PlannerKind::Roadmap, Some("ang"), Some(12))?;
    /// assert_eq!(by_angle, Method::resolve(&layout, PlannerKind::Roadmap, Some("2"), Some(12))?);
    /// assert!(Method::resolve(&layout, PlannerKind::Optimal, None, Some(24)).is_err());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn resolve(
        layout: &Layout,
        planner: PlannerKind,
        criterion: Option<&str>,
        k: Option<usize>,
    ) -> Result<Method, PlanError> {
        if let Some(k) = k {
            if planner != PlannerKind::Roadmap {
                return Err(PlanError::OptionNotApplicable {
                    option: "k",
                    planner,
                });
            }
            crate::roadmap::check_k(k)?;
        }
        if criterion.is_some() && planner == PlannerKind::Diffusion {
            return Err(PlanError::OptionNotApplicable {
                option: "criterion",
                planner,
            });
        }
        let criterion = || -> Result<Criterion, PlanError> {
            let group = match criterion {
                Some(given) => layout.find_group(given)?,
                None => stragen_groups::GroupId(0),
            };
            Criterion::group(layout, group)
        };
        Ok(match planner {
            PlannerKind::Diffusion => Method::diffusion(),
            PlannerKind::Optimal => Method::Optimal(criterion()?),
            PlannerKind::Roadmap => Method::roadmap(criterion()?, k.unwrap_or(crate::DEFAULT_K)),
        })
    }

    /// Which planner this is.
    pub fn kind(&self) -> PlannerKind {
        match self {
            Method::Diffusion(_) => PlannerKind::Diffusion,
            Method::Optimal(_) => PlannerKind::Optimal,
            Method::Roadmap(_) => PlannerKind::Roadmap,
        }
    }
}

/// Plans on one map. The map is shared ([`Arc<Map>`]: pass a `Map` to move it in, or an
/// `Arc` to share it); the planner prepares the map's components when it is made and each
/// roadmap the first time a query needs its k, then keeps them, so every later query
/// reuses them. It answers queries read-only: one planner serves many threads (it is
/// `Send + Sync`; clone the `Arc` of it, or call it from rayon).
///
/// # Example
/// ```
/// # use stragen_groups::Layout;
/// # use stragen_map::{MapParams, TrainingSet, train};
/// # use stragen_plan::{Method, Planner, Query, DiffusionOptions};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let data = TrainingSet::new(layout.clone(), (0..200).map(f64::from).collect()).unwrap();
/// let map = train(&data, &MapParams::default().with_p(0.02).check(&layout).unwrap()).unwrap();
/// let planner = Planner::new(map).unwrap();
/// let from = Query::group(&layout, "p", &[0.0]).unwrap();
/// let to = Query::group(&layout, "p", &[199.0]).unwrap();
/// let t = planner.plan(&from, &to, &Method::Diffusion(DiffusionOptions::default())).unwrap();
/// assert!(t.rows().first().unwrap()[0] < 5.0 && t.rows().last().unwrap()[0] > 194.0);
/// ```
#[derive(Debug)]
pub struct Planner {
    map: Arc<Map>,
    components: Vec<u32>,
    /// How nodes and segments become rows: the robot's model, or the data's range.
    states: States,
    /// The roadmaps built so far, by their k (at most N − 1); few, so a list.
    roadmaps: Mutex<Vec<Arc<Roadmap>>>,
    /// With a validity (collisions): the map as planners may search it.
    valid: Option<Valid>,
}

/// A map under a [`Validity`]: what was checked once and is reused by every query.
#[derive(Debug)]
struct Valid {
    test: Arc<dyn Validity>,
    /// The map keeping only valid nodes' valid edges (same nodes, same ids).
    graph: Arc<Map>,
    /// Component labels of `graph`.
    components: Vec<u32>,
    /// Per node, whether its row is valid.
    node_ok: Vec<bool>,
    /// Why each invalid node is, and each blocked map edge (`a < b`).
    node_blocked: Vec<Option<Blocked>>,
    edge_blocked: std::collections::HashMap<(u32, u32), Blocked>,
    /// What was blocked.
    summary: BlockedSummary,
    /// The roadmaps without their invalid edges, by k.
    roadmaps: Mutex<Vec<Arc<Roadmap>>>,
}

impl Valid {
    fn refused(&self, e: crate::ModelError) -> PlanError {
        PlanError::Model {
            robot: self.test.name().to_owned(),
            problem: e.to_string(),
        }
    }
}

/// Nodes a query's end may be moved to when its own node is invalid or cannot be
/// joined: the nearest this many valid nodes on the query's columns.
const END_CANDIDATES: usize = 32;

impl Planner {
    /// A planner on `map` (which must have at least two nodes).
    ///
    /// # Errors
    /// [`PlanError::EmptyMap`], [`PlanError::TooFewNodes`].
    pub fn new(map: impl Into<Arc<Map>>) -> Result<Planner, PlanError> {
        let map = map.into();
        crate::usable(&map)?;
        Ok(Planner {
            components: map.components().0,
            states: States::of_data(&map),
            map,
            roadmaps: Mutex::new(Vec::new()),
            valid: None,
        })
    }

    /// This planner with a validity test (collisions): every node's row and every map
    /// edge's segment is checked now, in parallel, and planners search only the valid
    /// ones; roadmap edges are checked when a roadmap is first used; ends, their joins
    /// and every segment of a trajectory are checked before it is returned (see
    /// [`Validity`]). Set the robot model first ([`Planner::with_model`]): the rows
    /// checked are the rows planned.
    ///
    /// # Errors
    /// [`PlanError::Model`] for a test that cannot judge a row.
    pub fn with_validity(mut self, test: Arc<dyn Validity>) -> Result<Planner, PlanError> {
        let map = &*self.map;
        let n = map.node_count();
        let refused = |e: crate::ModelError| PlanError::Model {
            robot: test.name().to_owned(),
            problem: e.to_string(),
        };
        let rows: Vec<Vec<f64>> = (0..n)
            .into_par_iter()
            .map(|k| self.node_state(NodeId(k as u32)))
            .collect::<Result<_, _>>()?;
        let nodes: Vec<Option<Blocked>> = rows
            .par_iter()
            .map(|r| test.row(r))
            .collect::<Result<_, _>>()
            .map_err(refused)?;
        let edges: Vec<(NodeId, NodeId)> = map.edges().collect();
        let checked: Vec<Option<Blocked>> = edges
            .par_iter()
            .map(|&(a, b)| {
                if nodes[a.index()].is_some() || nodes[b.index()].is_some() {
                    return Ok(None);
                }
                test.segment(&rows[a.index()], &rows[b.index()])
            })
            .collect::<Result<_, _>>()
            .map_err(refused)?;
        let node_ok: Vec<bool> = nodes.iter().map(Option::is_none).collect();
        let kept: Vec<(u32, u32)> = edges
            .iter()
            .zip(&checked)
            .filter(|((a, b), c)| node_ok[a.index()] && node_ok[b.index()] && c.is_none())
            .map(|((a, b), _)| (a.0, b.0))
            .collect();
        let mut summary = BlockedSummary {
            nodes: nodes.iter().flatten().count(),
            edges: checked.iter().flatten().count(),
            of_nodes: n,
            of_edges: edges.len(),
            causes: Vec::new(),
        };
        summary.count(nodes.iter().chain(&checked).flatten());
        let edge_blocked = edges
            .iter()
            .zip(checked)
            .filter_map(|((a, b), c)| c.map(|c| ((a.0.min(b.0), a.0.max(b.0)), c)))
            .collect();
        let weights: Vec<f64> = map
            .node_ids()
            .flat_map(|k| map.weight(k).iter().copied())
            .collect();
        let graph = Map::from_parts(
            map.layout().clone(),
            map.normalization().clone(),
            map.params().clone(),
            weights,
            &kept,
        )?;
        self.valid = Some(Valid {
            test,
            components: graph.components().0,
            graph: Arc::new(graph),
            node_ok,
            node_blocked: nodes,
            edge_blocked,
            summary,
            roadmaps: Mutex::new(Vec::new()),
        });
        Ok(self)
    }

    /// Where the map's own shortest path (by hops) between two nodes is blocked: its
    /// first invalid node or edge, with why.
    fn blocked_on_map_path(&self, valid: &Valid, start: NodeId, target: NodeId) -> Option<String> {
        let path = crate::optimal::hops_path(&self.map, start, target)?;
        for (k, &n) in path.iter().enumerate() {
            if let Some(b) = &valid.node_blocked[n.index()] {
                return Some(format!("node {} ({b})", n.0));
            }
            if let Some(&m) = path.get(k + 1)
                && let Some(b) = valid.edge_blocked.get(&(n.0.min(m.0), n.0.max(m.0)))
            {
                return Some(format!(
                    "the segment from node {} to node {} ({b})",
                    n.0, m.0
                ));
            }
        }
        None
    }

    /// The validity test, if the planner has one.
    pub fn validity(&self) -> Option<&Arc<dyn Validity>> {
        self.valid.as_ref().map(|v| &v.test)
    }

    /// What the validity test blocked of the map's nodes and edges (`None` without one).
    pub fn blocked(&self) -> Option<&BlockedSummary> {
        self.valid.as_ref().map(|v| &v.summary)
    }

    /// The roadmap of `k` without its invalid edges (kept per k).
    fn valid_roadmap(
        &self,
        valid: &Valid,
        k: usize,
        tolerance: f64,
    ) -> Result<Arc<Roadmap>, PlanError> {
        let roadmap = self.roadmap_with_tolerance(k, tolerance)?;
        let mut kept = valid
            .roadmaps
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        if let Some(r) = kept
            .iter()
            .find(|r| r.k() == roadmap.k() && r.tolerance() == tolerance)
        {
            return Ok(Arc::clone(r));
        }
        let graph = &valid.graph;
        let edges = roadmap.joined_edges();
        let ok: Vec<bool> = edges
            .par_iter()
            .map(|&(a, b)| -> Result<bool, PlanError> {
                let (na, nb) = (NodeId(a), NodeId(b));
                if !valid.node_ok[a as usize] || !valid.node_ok[b as usize] {
                    return Ok(false);
                }
                if graph.neighbor_indices(na).contains(&b) {
                    return Ok(true);
                }
                if self.map.neighbor_indices(na).contains(&b) {
                    // A map edge the check refused.
                    return Ok(false);
                }
                let blocked = valid
                    .test
                    .segment(&self.node_state(na)?, &self.node_state(nb)?)
                    .map_err(|e| PlanError::Model {
                        robot: valid.test.name().to_owned(),
                        problem: e.to_string(),
                    })?;
                Ok(blocked.is_none())
            })
            .collect::<Result<_, _>>()?;
        let keep: std::collections::HashSet<(u32, u32)> = edges
            .iter()
            .zip(&ok)
            .filter(|(_, ok)| **ok)
            .map(|(e, _)| *e)
            .collect();
        let filtered = Arc::new(roadmap.retain(|a, b| keep.contains(&(a.min(b), a.max(b)))));
        kept.push(Arc::clone(&filtered));
        Ok(filtered)
    }

    /// This planner with the map's robot: every row it plans is then a state of the
    /// robot — joints inside their limits, every other column the model's (see
    /// [`StateModel`]).
    ///
    /// # Errors
    /// [`PlanError::Model`] for a model whose columns do not fit the map's layout.
    pub fn with_model(mut self, model: Arc<dyn StateModel>) -> Result<Planner, PlanError> {
        self.states = States::of_model(&self.map, model)?;
        Ok(self)
    }

    /// The robot model, if the planner has one.
    pub fn model(&self) -> Option<&Arc<dyn StateModel>> {
        self.states.model()
    }

    /// A planner on `map` with a roadmap built beforehand ([`Roadmap::build`] or
    /// [`Roadmap::read`] on the same map).
    ///
    /// # Errors
    /// As [`Planner::new`], and [`PlanError::RoadmapMismatch`] for a roadmap of another
    /// map.
    pub fn with_roadmap(map: impl Into<Arc<Map>>, roadmap: Roadmap) -> Result<Planner, PlanError> {
        let planner = Planner::new(map)?;
        roadmap.check_map(&planner.map)?;
        planner.lock_roadmaps().push(Arc::new(roadmap));
        Ok(planner)
    }

    fn lock_roadmaps(&self) -> std::sync::MutexGuard<'_, Vec<Arc<Roadmap>>> {
        // A panic while a roadmap was pushed leaves the list whole (push is one step).
        self.roadmaps.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The roadmap of `k` neighbours: the one kept if it was built before, else built now
    /// (once: concurrent callers wait for the first build) and kept.
    ///
    /// # Errors
    /// [`PlanError::InvalidK`].
    pub fn roadmap(&self, k: usize) -> Result<Arc<Roadmap>, PlanError> {
        self.roadmap_with_tolerance(k, 1.0)
    }

    /// [`Planner::roadmap`] with the known set widened to `tolerance` times the map's
    /// threshold (kept per k and tolerance).
    ///
    /// # Errors
    /// [`PlanError::InvalidK`], [`PlanError::InvalidTolerance`].
    pub fn roadmap_with_tolerance(
        &self,
        k: usize,
        tolerance: f64,
    ) -> Result<Arc<Roadmap>, PlanError> {
        crate::roadmap::check_k(k)?;
        crate::roadmap::check_tolerance(tolerance)?;
        let wanted = k.min(self.map.node_count() - 1);
        let mut kept = self.lock_roadmaps();
        if let Some(r) = kept
            .iter()
            .find(|r| r.k() == wanted && r.tolerance() == tolerance)
        {
            return Ok(Arc::clone(r));
        }
        let built = Arc::new(Roadmap::build_with_tolerance(&self.map, k, tolerance)?);
        kept.push(Arc::clone(&built));
        Ok(built)
    }

    /// The roadmaps built so far (their k).
    pub fn roadmap_ks(&self) -> Vec<usize> {
        self.lock_roadmaps().iter().map(|r| r.k()).collect()
    }

    /// The map.
    pub fn map(&self) -> &Map {
        &self.map
    }

    /// The shared map.
    pub fn shared_map(&self) -> &Arc<Map> {
        &self.map
    }

    /// The path between two nodes.
    ///
    /// With a validity ([`Planner::with_validity`]), only valid nodes and segments.
    ///
    /// # Errors
    /// [`PlanError::NoRoute`] for nodes the map does not join;
    /// [`PlanError::NoValidRoute`] for nodes it joins only through invalid ones.
    pub fn path(&self, start: NodeId, target: NodeId, method: &Method) -> Result<Path, PlanError> {
        let no_valid_route = |e: PlanError, valid: &Valid| match e {
            PlanError::NoRoute { .. }
                if self.components.get(start.index()) == self.components.get(target.index()) =>
            {
                PlanError::NoValidRoute {
                    start,
                    target,
                    validity: valid.test.name().to_owned(),
                    summary: Box::new(valid.summary.clone()),
                    on_path: self.blocked_on_map_path(valid, start, target),
                }
            }
            other => other,
        };
        if let Method::Roadmap(options) = method {
            return match &self.valid {
                None => {
                    let roadmap = self.roadmap_with_tolerance(options.k, options.tolerance)?;
                    roadmap_path(&self.map, &roadmap, start, target, &options.criterion)
                }
                Some(valid) => {
                    let roadmap = self.valid_roadmap(valid, options.k, options.tolerance)?;
                    roadmap_path(&self.map, &roadmap, start, target, &options.criterion)
                        .map_err(|e| no_valid_route(e, valid))
                }
            };
        }
        let (graph, components) = match &self.valid {
            Some(v) => (&*v.graph, &v.components),
            None => (&*self.map, &self.components),
        };
        if let Err(e) = crate::check_route(graph, start, target, Some(components)) {
            return Err(match &self.valid {
                Some(valid) => no_valid_route(e, valid),
                None => e,
            });
        }
        Ok(match method {
            Method::Diffusion(options) => diffusion_path(graph, start, target, *options)?,
            Method::Optimal(criterion) => crate::optimal::found(graph, start, target, criterion),
            Method::Roadmap(_) => unreachable!("planned above"),
        })
    }

    /// Matches both queries, plans between the nodes and returns the trajectory
    /// ([`PlanOptions::default`]: no shortcut, far queries a warning).
    pub fn plan(&self, from: &Query, to: &Query, method: &Method) -> Result<Trajectory, PlanError> {
        self.plan_with(from, to, method, PlanOptions::default())
    }

    /// [`Planner::plan`] with options: shortcutting, strict matching, keep-rest.
    ///
    /// Each end is matched to a node on the columns its query gives. When the query
    /// fixes a state — every joint column with a robot model, every column of ζ without
    /// — the trajectory begins (ends) exactly at that state, joined to its node by a
    /// straight segment; a joint outside its limit is refused
    /// ([`PlanError::OutsideLimits`]). Whether the map knows each end is training's own
    /// test ([`stragen_map::Known::check`]); what is unknown, tied, bridged or kept is
    /// said in [`Trajectory::warnings`] and [`Trajectory::start`] / `target`.
    pub fn plan_with(
        &self,
        from: &Query,
        to: &Query,
        method: &Method,
        options: PlanOptions,
    ) -> Result<Trajectory, PlanError> {
        let map = &*self.map;
        let mut warnings = Vec::new();
        let (start, start_state) = self.end("start", from, Vec::new(), options, &mut warnings)?;
        let to = if options.keep_rest {
            let start_row = match &start_state {
                Some(state) => state.clone(),
                None => self.node_state(start.node)?,
            };
            keep_rest(map, &self.states, to, &start_row)
        } else {
            (to.clone(), Vec::new())
        };
        let (target, target_state) = self.end("target", &to.0, to.1, options, &mut warnings)?;
        let path = self.path(start.node, target.node, method)?;
        let plain = path.clone();
        // What counts as known for the shortcut and the smoothing: the roadmap's tolerance,
        // training's own test for the other planners.
        let tolerance = match method {
            Method::Roadmap(r) => r.tolerance,
            _ => 1.0,
        };
        let path = if options.shortcut {
            crate::shortcut::shortcut_with_tolerance(map, &path, tolerance)
        } else {
            path
        };
        if let (Method::Roadmap(_), Some(unknown)) = (method, &path.unknown)
            && unknown.length > 0.0
        {
            let (hop, at) = unknown.worst_at;
            if options.strict {
                return Err(PlanError::UnknownMotion {
                    length: unknown.length,
                    hops: unknown.hops.iter().filter(|&&u| u > 0.0).count(),
                    worst: unknown.worst,
                    hop,
                    at,
                });
            }
            warnings.push(format!(
                "the roadmap's known segments do not join the start to the target: the path \
                 travels {:.6} (normalized, on ζ) outside the states the map knows, on {} of \
                 the map's edges (data hops), at worst {:.3} thresholds from its node (hop {hop}, \
                 {:.0} % along); --strict refuses it",
                unknown.length,
                unknown.hops.iter().filter(|&&u| u > 0.0).count(),
                unknown.worst,
                100.0 * at
            ));
        }
        let build = |path: Path, smooth: Option<Smooth<'_>>| {
            Trajectory::build(
                map,
                path,
                &self.states,
                Some((start.clone(), start_state.clone())),
                Some((target.clone(), target_state.clone())),
                smooth,
            )
        };
        let Some(valid) = &self.valid else {
            let smooth = options.smooth.map(|mode| Smooth {
                mode,
                tolerance,
                valid: None,
            });
            let mut t = build(path, smooth)?;
            t.warnings = warnings;
            return Ok(t);
        };
        // Every segment between consecutive rows, checked; a shortcut that leaves the valid
        // states is given up for the path it shortened, a smoothing for the path it smoothed.
        let shortcut_taken = path.nodes != plain.nodes || path.straight != plain.straight;
        let mut t = build(path, None)?;
        if let Some(blocked) = self.first_blocked(valid, &t)? {
            if !shortcut_taken {
                return Err(blocked);
            }
            t = build(plain, None)?;
            if let Some(blocked) = self.first_blocked(valid, &t)? {
                return Err(blocked);
            }
            warnings.push(
                "shortcutting was given up: a shortcut's segment is not collision-free".to_owned(),
            );
        }
        if let Some(mode) = options.smooth {
            let valid_segment = |a: &[f64], b: &[f64]| -> Result<bool, PlanError> {
                Ok(valid
                    .test
                    .segment(a, b)
                    .map_err(|e| valid.refused(e))?
                    .is_none())
            };
            let smooth = Smooth {
                mode,
                tolerance,
                valid: Some(&valid_segment),
            };
            let smoothed = build(t.path().clone(), Some(smooth))?;
            if self.first_blocked(valid, &smoothed)?.is_some() {
                warnings.push(
                    "smoothing was given up: a smoothed segment is not collision-free between its rows"
                        .to_owned(),
                );
            } else {
                t = smoothed;
            }
        }
        t.warnings = warnings;
        Ok(t)
    }

    /// The first row or segment of `t` the validity refuses, as the error to return.
    ///
    /// A segment between two node rows joined by an edge of the valid graph was checked
    /// when the planner was prepared (a node row is the node's state, as checked then):
    /// it is not checked again.
    fn first_blocked(&self, valid: &Valid, t: &Trajectory) -> Result<Option<PlanError>, PlanError> {
        let rows = t.rows();
        let checked = |k: usize| {
            let (kinds, nodes) = (t.row_kinds(), t.row_nodes());
            match (kinds[k], kinds[k + 1], nodes[k], nodes[k + 1]) {
                (RowKind::Node, RowKind::Node, Some(a), Some(b)) => {
                    valid.graph.neighbor_indices(a).contains(&b.0)
                }
                _ => false,
            }
        };
        let refused = |e: crate::ModelError| PlanError::Model {
            robot: valid.test.name().to_owned(),
            problem: e.to_string(),
        };
        let blocked = |which: String, b: Blocked| PlanError::Blocked {
            which,
            validity: valid.test.name().to_owned(),
            blocked: Box::new(b),
        };
        if rows.len() == 1
            && let Some(b) = valid.test.row(&rows[0]).map_err(refused)?
        {
            return Ok(Some(blocked("trajectory's row 0".to_owned(), b)));
        }
        let found = rows
            .par_windows(2)
            .enumerate()
            .filter(|(k, _)| !checked(*k))
            .map(|(k, w)| valid.test.segment(&w[0], &w[1]).map(|b| b.map(|b| (k, b))))
            .collect::<Result<Vec<_>, _>>()
            .map_err(refused)?
            .into_iter()
            .flatten()
            .next();
        Ok(found.map(|(k, b)| {
            blocked(
                format!("trajectory's segment from row {k} to row {}", k + 1),
                b,
            )
        }))
    }

    /// Pattern completion on this planner's map ([`crate::complete`]) giving a state of
    /// the robot: the matched node's joints clamped into their limits and every column
    /// the model computes the model's at them (without a model, the node's values
    /// clamped into the data's range). The node's learned vector is the
    /// [`crate::complete`] of the map alone.
    ///
    /// # Errors
    /// As [`crate::complete`], and [`PlanError::Model`].
    pub fn complete(&self, query: &Query) -> Result<crate::Completion, PlanError> {
        let mut c = crate::complete(&self.map, query)?;
        c.values = self.node_state(c.matched.node)?;
        Ok(c)
    }

    /// A node as a row: its learned values clamped into the limits, the computed
    /// columns the model's.
    fn node_state(&self, node: stragen_map::NodeId) -> Result<Vec<f64>, PlanError> {
        let mut row = vec![0.0; self.map.layout().dim()];
        self.map.weight_physical(node, &mut row);
        self.states.clamp(&mut row);
        self.states.complete(std::slice::from_mut(&mut row))?;
        Ok(row)
    }

    /// One end: its match, its state when the query fixes one, whether the map knows
    /// it; warnings (or, strict, errors) for what a user should know.
    fn end(
        &self,
        which: &'static str,
        query: &Query,
        kept: Vec<String>,
        options: PlanOptions,
        warnings: &mut Vec<String>,
    ) -> Result<(End, Option<Vec<f64>>), PlanError> {
        let map = &*self.map;
        let layout = map.layout();
        let mut matched = match_query(map, query)?;
        let mut learned = vec![0.0; layout.dim()];
        map.weight_physical(matched.node, &mut learned);
        let exact = self.states.determined_by(map, query.columns());
        // The query's state: its values, its node's elsewhere (clamped into the limits)
        // and, with a robot, the model's values at those joints for every computed
        // column the query does not give — all of them when it is exact.
        let mut state = learned.clone();
        self.states.clamp(&mut state);
        for (&c, &v) in query.columns().iter().zip(query.values()) {
            state[c] = v;
        }
        // A joint beyond its limit is no state of the robot; without a robot, an exact
        // end (a row) stays inside the data's range.
        let checked = exact || self.states.model().is_some();
        if let Some((c, lower, upper)) = self
            .states
            .outside(&state, query.columns())
            .filter(|_| checked)
        {
            return Err(PlanError::OutsideLimits {
                which,
                column: layout.columns()[c].name.clone(),
                value: state[c],
                lower,
                upper,
                what: if self.states.model().is_some() {
                    "the joint's limits"
                } else {
                    "the data's range"
                },
            });
        }
        let given = state.clone();
        self.states.complete(std::slice::from_mut(&mut state))?;
        if exact {
            if let Some((c, d)) = query
                .columns()
                .iter()
                .map(|&c| (c, (given[c] - state[c]).abs()))
                .filter(|(_, d)| *d > 1e-9)
                .max_by(|a, b| a.1.total_cmp(&b.1))
            {
                warnings.push(format!(
                    "the {which} gives `{}` = {}, the robot's model has {} at its joints (off by {d:.3e}): every row takes the model's",
                    layout.columns()[c].name,
                    given[c],
                    state[c]
                ));
            }
        } else {
            for &c in query.columns() {
                state[c] = given[c];
            }
        }
        if let Some(valid) = &self.valid {
            if exact && let Some(b) = valid.test.row(&state).map_err(|e| valid.refused(e))? {
                return Err(PlanError::Blocked {
                    which: which.to_owned(),
                    validity: valid.test.name().to_owned(),
                    blocked: Box::new(b),
                });
            }
            matched = self.valid_match(valid, query, exact.then_some(&state), matched, which)?;
        }
        let mut known = map.known();
        let check = known.check(&state)?;
        if !check.known {
            if options.strict {
                return Err(PlanError::UnknownQuery {
                    which,
                    check: Box::new(check),
                });
            }
            warnings.push(format!("the {which} is not a state the map knows: {check}"));
        }
        // An exact end is joined to its node by a straight segment: to the node it
        // matched, or — when that segment leaves the known states — to the node training
        // would take for it (its best match on η), whose segment is known when the state
        // is (with ζ = η every point of it is nearer that node than the state is).
        let joined_known = if exact {
            let mut joined = known.segment(&state, &self.node_state(matched.node)?)?;
            if !joined && check.node != matched.node && self.joins_validly(check.node, &state)? {
                let other = self.node_state(check.node)?;
                if known.segment(&state, &other)? {
                    joined = true;
                    matched.distance = query_distance(map, query, check.node);
                    matched.node = check.node;
                }
            }
            if !joined {
                if options.strict {
                    return Err(PlanError::UnknownJoin {
                        which,
                        node: matched.node,
                    });
                }
                warnings.push(format!(
                    "the {which} is joined to its node {} by a straight segment that leaves the states the map knows (a bridge)",
                    matched.node.0
                ));
            }
            Some(joined)
        } else {
            None
        };
        // Ties matter where the match decides the state: an exact end fixes its own.
        if !exact && matched.ties > TIES_WORTH_A_WARNING {
            warnings.push(format!(
                "the {which} matches {} nodes about as well on the {} column(s) it gives (within a tenth of the map's threshold {:.6} of the best): node {} was taken; give more columns to choose",
                matched.ties,
                query.columns().len(),
                matched.threshold,
                matched.node.0
            ));
        }
        let end = End {
            node: matched.node,
            distance: matched.distance,
            threshold: matched.threshold,
            ties: matched.ties,
            exact,
            known: check,
            joined_known,
            kept,
        };
        Ok((end, exact.then_some(state)))
    }

    /// Whether `node` may be an end's node for `state` under the validity (always
    /// without one): its row valid, the segment joining them too.
    fn joins_validly(&self, node: NodeId, state: &[f64]) -> Result<bool, PlanError> {
        let Some(valid) = &self.valid else {
            return Ok(true);
        };
        if !valid.node_ok[node.index()] {
            return Ok(false);
        }
        Ok(valid
            .test
            .segment(state, &self.node_state(node)?)
            .map_err(|e| valid.refused(e))?
            .is_none())
    }

    /// The match moved, when its node is invalid or cannot be joined validly to the
    /// end's `state`, to the nearest of the [`END_CANDIDATES`] valid nodes nearest the
    /// query that can.
    fn valid_match(
        &self,
        valid: &Valid,
        query: &Query,
        state: Option<&[f64]>,
        matched: crate::Match,
        which: &'static str,
    ) -> Result<crate::Match, PlanError> {
        let ok = |n: NodeId| -> Result<Option<Blocked>, PlanError> {
            if !valid.node_ok[n.index()] {
                return Ok(Some(Blocked {
                    at: 0.0,
                    by: "node".to_owned(),
                    reason: format!("node {} is not valid", n.0),
                }));
            }
            match state {
                None => Ok(None),
                Some(s) => valid
                    .test
                    .segment(s, &self.node_state(n)?)
                    .map_err(|e| valid.refused(e)),
            }
        };
        let Some(first) = ok(matched.node)? else {
            return Ok(matched);
        };
        let map = &*self.map;
        let mut order: Vec<(f64, u32)> = map
            .node_ids()
            .filter(|n| valid.node_ok[n.index()] && *n != matched.node)
            .map(|n| (query_distance(map, query, n), n.0))
            .collect();
        let take = END_CANDIDATES.min(order.len());
        if take < order.len() {
            order.select_nth_unstable_by(take, |a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            order.truncate(take);
        }
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        for &(distance, n) in &order {
            if ok(NodeId(n))?.is_none() {
                return Ok(crate::Match {
                    node: NodeId(n),
                    distance,
                    ..matched
                });
            }
        }
        Err(PlanError::Blocked {
            which: which.to_owned(),
            validity: valid.test.name().to_owned(),
            blocked: Box::new(Blocked {
                at: first.at,
                by: first.by.clone(),
                reason: format!(
                    "its node {}: {}; and none of the {} valid nodes nearest it can be joined to it",
                    matched.node.0,
                    first.reason,
                    order.len()
                ),
            }),
        })
    }

    /// Plans every pair, in parallel on all cores; results in input order.
    ///
    /// # Errors
    /// The outer error is one that every pair would meet (a roadmap that cannot be
    /// built); each pair's own errors are in its place.
    pub fn plan_batch(
        &self,
        pairs: &[(Query, Query)],
        method: &Method,
    ) -> Result<Vec<Result<Trajectory, PlanError>>, PlanError> {
        self.plan_batch_with(pairs, method, PlanOptions::default())
    }

    /// [`Planner::plan_batch`] with options.
    pub fn plan_batch_with(
        &self,
        pairs: &[(Query, Query)],
        method: &Method,
        options: PlanOptions,
    ) -> Result<Vec<Result<Trajectory, PlanError>>, PlanError> {
        if let Method::Roadmap(r) = method {
            // Built once before the threads start.
            self.roadmap(r.k)?;
        }
        Ok(pairs
            .par_iter()
            .map(|(a, b)| self.plan_with(a, b, method, options))
            .collect())
    }
}

/// A query's distance to `node` on the query's columns, normalized units.
fn query_distance(map: &Map, query: &Query, node: stragen_map::NodeId) -> f64 {
    let w = map.weight(node);
    query
        .columns()
        .iter()
        .zip(query.normalized(map.normalization()))
        .map(|(&c, t)| (w[c] - t) * (w[c] - t))
        .sum::<f64>()
        .sqrt()
}

/// The target with keep-rest: in every group whose columns it names some of, the
/// columns it leaves unnamed take the start's values (`start`, a whole row) — those the
/// robot's model computes excepted, which follow from the rest. Returns the query and
/// the names of the columns kept.
fn keep_rest(map: &Map, states: &States, to: &Query, start: &[f64]) -> (Query, Vec<String>) {
    let layout = map.layout();
    let named = to.columns();
    let mut pairs: Vec<(usize, f64)> = named
        .iter()
        .copied()
        .zip(to.values().iter().copied())
        .collect();
    let mut kept = Vec::new();
    let computed: Vec<usize> = states.computed().collect();
    for g in layout.groups() {
        let range = g.range();
        if !named.iter().any(|c| range.contains(c)) {
            continue;
        }
        for c in range.filter(|c| !named.contains(c) && !computed.contains(c)) {
            pairs.push((c, start[c]));
            kept.push(layout.columns()[c].name.clone());
        }
    }
    if kept.is_empty() {
        return (to.clone(), kept);
    }
    let query =
        Query::from_indexed(layout, pairs).expect("the columns are the layout's, each once");
    (query, kept)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn layout() -> Layout {
        Layout::from_json(
            r#"{"groups": [
              {"name": "pos", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": "m"}]}]},
              {"name": "3", "subgroups": [{"name": "a", "columns": [{"name": "q", "unit": "rad"}]}]},
              {"name": "ang", "subgroups": [{"name": "a", "columns": [{"name": "r", "unit": "rad"}]}]}]}"#,
        )
        .unwrap()
    }

    #[test]
    fn resolve_checks_what_each_planner_takes() {
        let l = layout();
        for p in PlannerKind::ALL {
            assert_eq!(p.name().parse::<PlannerKind>().unwrap(), p);
            assert_eq!(Method::resolve(&l, p, None, None).unwrap().kind(), p);
        }
        assert!(matches!(
            "dijkstra".parse::<PlannerKind>(),
            Err(PlanError::UnknownPlanner { .. })
        ));
        for p in [PlannerKind::Diffusion, PlannerKind::Optimal] {
            assert!(matches!(
                Method::resolve(&l, p, None, Some(24)),
                Err(PlanError::OptionNotApplicable { option: "k", .. })
            ));
        }
        assert!(matches!(
            Method::resolve(&l, PlannerKind::Diffusion, Some("pos"), None),
            Err(PlanError::OptionNotApplicable {
                option: "criterion",
                ..
            })
        ));
        for k in [0, crate::MAX_K + 1] {
            assert!(matches!(
                Method::resolve(&l, PlannerKind::Roadmap, None, Some(k)),
                Err(PlanError::InvalidK { .. })
            ));
        }
        // A group's name wins over a number: "3" is the group named so (the second),
        // "2" the second by number.
        let named = |g: &str| match Method::resolve(&l, PlannerKind::Optimal, Some(g), None) {
            Ok(Method::Optimal(c)) => c.name().to_owned(),
            other => panic!("{other:?}"),
        };
        assert_eq!(named("3"), "3");
        assert_eq!(named("2"), "3");
        assert_eq!(named("1"), "pos");
        assert_eq!(named("ang"), "ang");
        assert!(matches!(
            Method::resolve(&l, PlannerKind::Optimal, Some("4"), None),
            Err(PlanError::UnknownGroup { .. })
        ));
    }
}
