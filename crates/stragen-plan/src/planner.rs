//! Planning from queries to trajectories, one or a batch in parallel.

use crate::{
    Criterion, DiffusionOptions, Match, Path, PlanError, Query, Roadmap, Trajectory,
    diffusion_path, match_query, roadmap_path, shortcut,
};
use rayon::prelude::*;
use std::sync::{Arc, OnceLock};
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

/// The roadmap planner's options.
#[derive(Clone, Debug, PartialEq)]
pub struct RoadmapOptions {
    /// The edge cost.
    pub criterion: Criterion,
    /// Nearest neighbours (on η) each node is offered to.
    pub k: usize,
}

/// How queries become trajectories, whatever the planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PlanOptions {
    /// Shortcut the path ([`shortcut`]): rows then stay on known states.
    pub shortcut: bool,
    /// A query that matches beyond the map's threshold distance is an error
    /// ([`PlanError::FarQuery`]) instead of a warning in the trajectory.
    pub strict: bool,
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
        Method::Roadmap(RoadmapOptions { criterion, k })
    }
}

/// Plans on one map: caches the map's components and, from the first roadmap query on,
/// the roadmap (of the first k asked; another k is built for its query), answers
/// queries read-only, so one planner serves many threads.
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
/// let planner = Planner::new(&map).unwrap();
/// let from = Query::group(&layout, "p", &[0.0]).unwrap();
/// let to = Query::group(&layout, "p", &[199.0]).unwrap();
/// let t = planner.plan(&from, &to, &Method::Diffusion(DiffusionOptions::default())).unwrap();
/// assert!(t.rows.first().unwrap()[0] < 5.0 && t.rows.last().unwrap()[0] > 194.0);
/// ```
#[derive(Clone, Debug)]
pub struct Planner<'m> {
    map: &'m Map,
    components: Vec<u32>,
    roadmap: OnceLock<Arc<Roadmap>>,
}

impl<'m> Planner<'m> {
    /// A planner on `map` (which must have nodes).
    pub fn new(map: &'m Map) -> Result<Planner<'m>, PlanError> {
        crate::usable(map)?;
        Ok(Planner {
            map,
            components: map.components().0,
            roadmap: OnceLock::new(),
        })
    }

    /// A planner on `map` with a roadmap built beforehand ([`Roadmap::build`] on the
    /// same map).
    pub fn with_roadmap(map: &'m Map, roadmap: Roadmap) -> Result<Planner<'m>, PlanError> {
        let planner = Planner::new(map)?;
        if roadmap.components().len() != map.node_count() {
            return Err(PlanError::InvalidRoadmap(format!(
                "built on a map of {} nodes, given with one of {}",
                roadmap.components().len(),
                map.node_count()
            )));
        }
        let _ = planner.roadmap.set(Arc::new(roadmap));
        Ok(planner)
    }

    /// The roadmap of `k` neighbours: the cached one if it has this k (the first built
    /// is cached), else built now.
    pub fn roadmap(&self, k: usize) -> Result<Arc<Roadmap>, PlanError> {
        let wanted = k.min(self.map.node_count() - 1);
        if let Some(r) = self.roadmap.get() {
            if r.k() == wanted {
                return Ok(Arc::clone(r));
            }
            return Ok(Arc::new(Roadmap::build(self.map, k)?));
        }
        let built = Arc::new(Roadmap::build(self.map, k)?);
        Ok(Arc::clone(self.roadmap.get_or_init(|| built)))
    }

    /// The map.
    pub fn map(&self) -> &'m Map {
        self.map
    }

    /// The path between two nodes.
    pub fn path(&self, start: NodeId, target: NodeId, method: &Method) -> Result<Path, PlanError> {
        if let Method::Roadmap(options) = method {
            let roadmap = self.roadmap(options.k)?;
            return roadmap_path(self.map, &roadmap, start, target, &options.criterion);
        }
        crate::check_route(self.map, start, target, Some(&self.components))?;
        Ok(match method {
            Method::Diffusion(options) => diffusion_path(self.map, start, target, *options)?,
            Method::Optimal(criterion) => crate::optimal::found(self.map, start, target, criterion),
            Method::Roadmap(_) => unreachable!("planned above"),
        })
    }

    /// Matches both queries, plans between the nodes and returns the trajectory
    /// ([`PlanOptions::default`]: no shortcut, far queries a warning).
    pub fn plan(&self, from: &Query, to: &Query, method: &Method) -> Result<Trajectory, PlanError> {
        self.plan_with(from, to, method, PlanOptions::default())
    }

    /// [`Planner::plan`] with options: shortcutting, strict matching.
    pub fn plan_with(
        &self,
        from: &Query,
        to: &Query,
        method: &Method,
        options: PlanOptions,
    ) -> Result<Trajectory, PlanError> {
        let start = match_query(self.map, from)?;
        let target = match_query(self.map, to)?;
        let mut warnings = Vec::new();
        for (which, m) in [("start", &start), ("target", &target)] {
            if let Some(w) = far(which, m, options.strict)? {
                warnings.push(w);
            }
        }
        let mut path = self.path(start.node, target.node, method)?;
        if options.shortcut {
            path = shortcut(self.map, &path);
        }
        if matches!(method, Method::Roadmap(_)) && path.map_edges() > 0 {
            warnings.push(format!(
                "the roadmap's known segments do not join the start to the target: the path \
                 takes {} of the map's edges, whose straight segments are not known to the map",
                path.map_edges()
            ));
        }
        let mut t = Trajectory::new(self.map, path);
        t.start_distance = start.distance;
        t.target_distance = target.distance;
        t.warnings = warnings;
        Ok(t)
    }

    /// Plans every pair, in parallel on all cores; results in input order.
    pub fn plan_batch(
        &self,
        pairs: &[(Query, Query)],
        method: &Method,
    ) -> Vec<Result<Trajectory, PlanError>> {
        self.plan_batch_with(pairs, method, PlanOptions::default())
    }

    /// [`Planner::plan_batch`] with options.
    pub fn plan_batch_with(
        &self,
        pairs: &[(Query, Query)],
        method: &Method,
        options: PlanOptions,
    ) -> Vec<Result<Trajectory, PlanError>> {
        if let Method::Roadmap(r) = method {
            // Built once before the threads start, not raced for.
            if let Err(e) = self.roadmap(r.k) {
                let message = e.to_string();
                return pairs
                    .iter()
                    .map(|_| Err(PlanError::InvalidRoadmap(message.clone())))
                    .collect();
            }
        }
        pairs
            .par_iter()
            .map(|(a, b)| self.plan_with(a, b, method, options))
            .collect()
    }
}

/// The warning for a far match, or the error when strict.
fn far(which: &'static str, m: &Match, strict: bool) -> Result<Option<String>, PlanError> {
    if !m.is_far() {
        return Ok(None);
    }
    let e = PlanError::FarQuery {
        which,
        node: m.node,
        distance: m.distance,
        threshold: m.threshold,
    };
    if strict {
        Err(e)
    } else {
        Ok(Some(e.to_string()))
    }
}
