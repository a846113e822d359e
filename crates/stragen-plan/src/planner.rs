//! Planning from queries to trajectories, one or a batch in parallel.

use crate::{
    Criterion, DiffusionOptions, Path, PlanError, Query, Trajectory, diffusion_path, match_query,
};
use rayon::prelude::*;
use stragen_map::{Map, NodeId};

/// Which planner. The default is the paper's diffusion with default options.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Method {
    /// The paper's energy diffusion (fewest hops, roughly).
    Diffusion(DiffusionOptions),
    /// The exact minimum-cost path under a criterion.
    Optimal(Criterion),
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
}

/// Plans on one map: caches the map's components, answers queries read-only, so one
/// planner serves many threads.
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
}

impl<'m> Planner<'m> {
    /// A planner on `map` (which must have nodes).
    pub fn new(map: &'m Map) -> Result<Planner<'m>, PlanError> {
        crate::usable(map)?;
        Ok(Planner {
            map,
            components: map.components().0,
        })
    }

    /// The map.
    pub fn map(&self) -> &'m Map {
        self.map
    }

    /// The path between two nodes.
    pub fn path(&self, start: NodeId, target: NodeId, method: &Method) -> Result<Path, PlanError> {
        crate::check_route(self.map, start, target, Some(&self.components))?;
        Ok(match method {
            Method::Diffusion(options) => diffusion_path(self.map, start, target, *options)?,
            Method::Optimal(criterion) => crate::optimal::found(self.map, start, target, criterion),
        })
    }

    /// Matches both queries, plans between the nodes and returns the trajectory.
    pub fn plan(&self, from: &Query, to: &Query, method: &Method) -> Result<Trajectory, PlanError> {
        let start = match_query(self.map, from)?;
        let target = match_query(self.map, to)?;
        let path = self.path(start.node, target.node, method)?;
        let mut t = Trajectory::new(self.map, path);
        t.start_distance = start.distance;
        t.target_distance = target.distance;
        Ok(t)
    }

    /// Plans every pair, in parallel on all cores; results in input order.
    pub fn plan_batch(
        &self,
        pairs: &[(Query, Query)],
        method: &Method,
    ) -> Vec<Result<Trajectory, PlanError>> {
        pairs
            .par_iter()
            .map(|(a, b)| self.plan(a, b, method))
            .collect()
    }
}
