//! The paper's planner: energy diffusion from the target, then a greedy climb.

use crate::{PlanError, check_route};
use stragen_map::{Map, NodeId};

/// Limits of the diffusion planner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DiffusionOptions {
    /// Most diffusion iterations before giving up; `None` = 2·N + 1000.
    pub max_iterations: Option<u64>,
}

/// A path found by diffusion.
#[derive(Clone, Debug, PartialEq)]
pub struct DiffusionPath {
    /// The node chain, start and target included.
    pub nodes: Vec<NodeId>,
    /// Diffusion iterations run (the start's hop distance, plus any resumed steps).
    pub iterations: u64,
}

/// Energies kept as natural logarithms (−∞ = no energy), so that paths of any length
/// work: in plain f64 the energy, which falls by about 1/(degree+1) per hop,
/// underflows beyond a few hundred hops.
struct Energy {
    log: Vec<f64>,
    next: Vec<f64>,
    log_mu: Vec<f64>,
    active: Vec<u32>,
    is_active: Vec<bool>,
    target: u32,
}

impl Energy {
    fn new(map: &Map, target: NodeId) -> Energy {
        let n = map.node_count();
        let mut log = vec![f64::NEG_INFINITY; n];
        log[target.index()] = 0.0;
        let log_mu = map
            .node_ids()
            .map(|m| -((map.degree(m) + 1) as f64).ln())
            .collect();
        let mut e = Energy {
            next: log.clone(),
            log,
            log_mu,
            active: Vec::new(),
            is_active: vec![false; n],
            target: target.0,
        };
        e.activate_around(map, target.0);
        e
    }

    fn activate_around(&mut self, map: &Map, n: u32) {
        for &m in map.neighbor_indices(NodeId(n)) {
            if !self.is_active[m as usize] && m != self.target {
                self.is_active[m as usize] = true;
                self.active.push(m);
            }
        }
    }

    /// f(t+1, n) = μ_n·Σ_{j∈N(n)} f(t, j) for every node that can have energy; the
    /// target stays at 1.
    fn step(&mut self, map: &Map) {
        let count = self.active.len();
        for k in 0..count {
            let n = self.active[k];
            let neighbours = map.neighbor_indices(NodeId(n));
            let max = neighbours
                .iter()
                .map(|&j| self.log[j as usize])
                .fold(f64::NEG_INFINITY, f64::max);
            self.next[n as usize] = if max == f64::NEG_INFINITY {
                max
            } else {
                let sum: f64 = neighbours
                    .iter()
                    .map(|&j| (self.log[j as usize] - max).exp())
                    .sum();
                self.log_mu[n as usize] + max + sum.ln()
            };
        }
        for k in 0..count {
            let n = self.active[k];
            let had = self.log[n as usize] > f64::NEG_INFINITY;
            self.log[n as usize] = self.next[n as usize];
            if !had && self.log[n as usize] > f64::NEG_INFINITY {
                self.activate_around(map, n);
            }
        }
    }
}

/// The paper's trajectory generation (spec section 7): energy diffuses from `target`
/// (clamped at 1, f(t+1, n) = Σ_{j∈N(n)} f(t, j) / (|N_n| + 1)) until `start` has some;
/// then the walk goes from `start` to the neighbour of greatest energy (ties: lower id)
/// until the target. Energies are kept in the log domain, so paths of tens of
/// thousands of hops work. The walk never revisits a node and only climbs; should
/// rounding ever leave no higher unvisited neighbour, diffusion runs on and the walk
/// resumes.
///
/// # Arguments
/// * `map` — the map, read only.
/// * `start`, `target` — nodes of the map.
/// * `options` — the iteration bound.
///
/// # Returns
/// The path, or [`PlanError::NoRoute`] (different components) or
/// [`PlanError::DiffusionLimit`].
///
/// # Complexity
/// O(h·(B + E_B)) for a start h hops from the target and B nodes within h hops.
///
/// # Example
/// ```
/// # use stragen_groups::{Layout, Normalization};
/// # use stragen_map::{Map, MapParams, NodeId};
/// # use stragen_plan::{DiffusionOptions, diffusion_path};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": ""}]}]}]}"#).unwrap();
/// # let norm = Normalization::from_bounds(vec![0.0], vec![1.0]).unwrap();
/// # let params = MapParams::default().check(&layout, 2).unwrap();
/// // A chain of 2000 nodes: far beyond what plain f64 energies survive.
/// let weights: Vec<f64> = (0..2000).map(|i| i as f64 / 2000.0).collect();
/// let edges: Vec<(u32, u32)> = (0..1999).map(|i| (i, i + 1)).collect();
/// let map = Map::from_parts(layout, norm, params, weights, &edges).unwrap();
/// let path = diffusion_path(&map, NodeId(0), NodeId(1999), DiffusionOptions::default()).unwrap();
/// assert_eq!(path.nodes.len(), 2000);
/// ```
pub fn diffusion_path(
    map: &Map,
    start: NodeId,
    target: NodeId,
    options: DiffusionOptions,
) -> Result<DiffusionPath, PlanError> {
    check_route(map, start, target, None)?;
    let max = options
        .max_iterations
        .unwrap_or(2 * map.node_count() as u64 + 1000);
    let mut energy = Energy::new(map, target);
    let mut iterations = 0;
    let mut diffuse =
        |energy: &mut Energy, until: &dyn Fn(&Energy) -> bool| -> Result<(), PlanError> {
            while !until(energy) {
                if iterations >= max {
                    return Err(PlanError::DiffusionLimit { iterations: max });
                }
                energy.step(map);
                iterations += 1;
            }
            Ok(())
        };
    diffuse(&mut energy, &|e| e.log[start.index()] > f64::NEG_INFINITY)?;
    let mut visited = vec![false; map.node_count()];
    let mut path = vec![start];
    visited[start.index()] = true;
    let mut at = start;
    while at != target {
        let next = loop {
            let here = energy.log[at.index()];
            let mut best: Option<(f64, u32)> = None;
            for &m in map.neighbor_indices(at) {
                let e = energy.log[m as usize];
                if !visited[m as usize] && e > here && best.is_none_or(|(b, _)| e > b) {
                    best = Some((e, m));
                }
            }
            if let Some((_, m)) = best {
                break NodeId(m);
            }
            // Rounding left no higher neighbour: diffuse on, then look again.
            let target_iterations = iterations + iterations.max(16);
            let stop = target_iterations.min(max);
            if iterations >= max {
                return Err(PlanError::DiffusionLimit { iterations: max });
            }
            while iterations < stop {
                energy.step(map);
                iterations += 1;
            }
        };
        visited[next.index()] = true;
        path.push(next);
        at = next;
    }
    Ok(DiffusionPath {
        nodes: path,
        iterations,
    })
}
