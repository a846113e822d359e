//! Training (spec section 5).

use crate::activity::ActivityThresholds;
use crate::map::RngState;
use crate::search::BestTwo;
use crate::stats::{EpochStats, HistoryPoint};
use crate::store::Search;
use crate::{Map, MapError, MapParams, MotorBabbling, NodeId, Params, Schedule, TrainingSet};
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::ops::ControlFlow;
use stragen_groups::squared_distance;

/// Number of history points kept, about.
const HISTORY_POINTS: u64 = 500;

/// Iterations whose best-matching searches share one pass over the map. The stimuli
/// are known ahead, so the g + 1 nearest nodes of the next g stimuli are found on the
/// map as it is; each of those iterations then changes one node (the winner moves, or a
/// node is inserted), and the exact best two after j changes are among the j + 2
/// nearest found ahead that did not change, and the changed nodes measured anew (see
/// [`winners_after`]). The map is the one plain iteration would build, bit for bit.
const LOOKAHEAD: usize = 4;

/// Maps from this size on search ahead (below, one pass costs little anyway).
const LOOKAHEAD_NODES: usize = 1024;

/// The exact best two for `x` (η part) after the nodes `changed` were moved or
/// inserted, from the nearest `near` found before those changes (at least
/// `changed.len() + 2` of them, or every node).
///
/// Unchanged nodes keep their distances, and all but at most `changed.len()` of the
/// nodes in `near` are unchanged, so the two best unchanged nodes are in `near`; the
/// changed ones are measured again. Order: distance, then id (the scan's tie rule).
fn winners_after(map: &Map, x: &[f64], near: &[(u32, f64)], changed: &[u32]) -> (u32, u32) {
    let mut best = BestTwo::NONE;
    for &(id, sq) in near {
        if !changed.contains(&id) {
            best.offer(id, sq);
        }
    }
    for &c in changed {
        best.offer(c, squared_distance(map.store.eta_point(c), x));
    }
    best.ids()
}

/// Iterations between progress calls.
const BATCH: u64 = 1024;

/// Iterations per run: the stimuli of the next run are drawn while one trains, and the
/// first run's before any training, so runs are short enough that this wait is short
/// and that early runs, whose iterations on a small map cost less than drawing their
/// stimuli, overlap (see `docs/BENCHMARKS.md`).
const RUN: u64 = 64;

/// The stimuli of a run of iterations, drawn ahead.
#[derive(Default)]
struct Stimuli {
    dim: usize,
    /// Noisy samples, one after another.
    values: Vec<f64>,
    /// Per iteration: the epoch that ended just before it, if one did (not the first).
    epoch_begun: Vec<Option<u64>>,
}

impl Stimuli {
    /// Draws `n` stimuli: Motor Babbling, then the noise on every column that is not
    /// constant, in column order.
    fn draw(
        &mut self,
        n: u64,
        babbling: &mut MotorBabbling,
        rng: &mut ChaCha8Rng,
        data: &TrainingSet,
        eta: std::ops::Range<usize>,
        noise: f64,
    ) {
        self.dim = data.layout().dim();
        self.values.clear();
        self.epoch_begun.clear();
        // Constant columns get no noise: they stay at 0.5 in every node (spec section 1).
        let noisy: Vec<bool> = (0..self.dim)
            .map(|j| !data.normalization().is_constant(j))
            .collect();
        for _ in 0..n {
            let epochs_before = babbling.epochs();
            let i = babbling.next(rng, data, eta.clone());
            self.epoch_begun.push(
                (babbling.epochs() != epochs_before && epochs_before > 0).then_some(epochs_before),
            );
            let start = self.values.len();
            self.values.extend_from_slice(data.row(i));
            if noise > 0.0 {
                for (v, _) in self.values[start..]
                    .iter_mut()
                    .zip(&noisy)
                    .filter(|(_, n)| **n)
                {
                    let z: f64 = rng.sample(StandardNormal);
                    *v += noise * z;
                }
            }
        }
    }

    fn xi(&self, k: usize) -> &[f64] {
        &self.values[k * self.dim..(k + 1) * self.dim]
    }
}

/// Grows a map from `data` (spec section 5).
///
/// Two nodes start at two random samples whose vectors differ, joined by an edge. Then
/// for t = 1..t_max: draw ξ by Motor Babbling and add the noise to every non-constant
/// column; find the best and second-best matching nodes s1, s2 on η (ties: lower id);
/// σ_s1 += 1; add the edge s1–s2 if absent; if for some subgroup k of ζ the activity
/// exp(−‖ξ_ζk − w_ζk,s1‖) is below exp(−P·√D_ζk), insert a node r at ξ (whole vector),
/// remove s1–s2 and add the two shortest (on η) of r–s1, r–s2, s1–s2 (ties in the
/// order listed); otherwise move only the winner: w_s1 += ρ(σ_s1)·(ξ − w_s1).
///
/// # Arguments
/// * `data` — the normalized training set.
/// * `params` — validated parameters (their seed drives every random draw).
///
/// # Returns
/// The map, with its training statistics; or an error if the parameters do not fit
/// the data or no two samples differ.
///
/// # Complexity
/// O(t_max · (N·D_η + Q·D_η + D)) with N the number of nodes, by brute-force search.
///
/// # Example
/// ```
/// use stragen_groups::Layout;
/// use stragen_map::{MapParams, TrainingSet, train};
/// let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
///   {"name": "a", "columns": [{"name": "x", "unit": "m"}, {"name": "y", "unit": "m"}]}]}]}"#).unwrap();
/// // 200 points along a quarter circle.
/// let rows: Vec<f64> = (0..200)
///     .flat_map(|i| { let a = i as f64 / 199.0 * 1.5708; [a.cos(), a.sin()] })
///     .collect();
/// let data = TrainingSet::new(layout, rows).unwrap();
/// let params = MapParams::default().with_p(0.05).check(data.layout()).unwrap();
/// let map = train(&data, &params).unwrap();
/// assert!(map.node_count() > 10);
/// assert_eq!(map.stats().iterations, 600);
/// ```
pub fn train(data: &TrainingSet, params: &Params) -> Result<Map, MapError> {
    train_with_progress(data, params, |_| {})
}

/// [`train`], calling `progress(t)` every 1024 iterations and at the end.
pub fn train_with_progress(
    data: &TrainingSet,
    params: &Params,
    mut progress: impl FnMut(u64),
) -> Result<Map, MapError> {
    train_with_control(data, params, |t| {
        progress(t);
        ControlFlow::Continue(())
    })
}

/// [`train`], calling `control(t)` every 1024 iterations and at the end; training stops
/// with [`MapError::Interrupted`] when it returns [`ControlFlow::Break`] (a caller's
/// Ctrl-C, a deadline). Nothing outside the function is touched, so an interrupted
/// training leaves no partial map anywhere.
pub fn train_with_control(
    data: &TrainingSet,
    params: &Params,
    control: impl FnMut(u64) -> ControlFlow<()>,
) -> Result<Map, MapError> {
    train_inner(data, params, control, LOOKAHEAD_NODES)
}

/// Training, searching ahead on maps of `lookahead_nodes` nodes and more.
fn train_inner(
    data: &TrainingSet,
    params: &Params,
    progress: impl FnMut(u64) -> ControlFlow<()>,
    lookahead_nodes: usize,
) -> Result<Map, MapError> {
    // The groups checked against this data set's layout; t_max and σ_f resolved for it.
    let params = params.given().check(data.layout())?;
    let schedule = params.fit(data.len())?;
    let mut map = Map::empty(
        data.layout().clone(),
        data.normalization().clone(),
        params.clone(),
        schedule,
    );
    let mut rng = map.rng.rng();
    start(&mut map, data, &mut rng)?;
    run_iterations(
        &mut map,
        data,
        schedule.t_max(),
        rng,
        progress,
        lookahead_nodes,
    )?;
    Ok(map)
}

/// Continues training `map` on `data` from where its training stopped: the map's own
/// parameters (ζ, η, P, ε_b, α_f, Q, noise) and schedule (σ_f: each node's learning rate
/// goes on decaying from its firings so far), its random generator taken up where the
/// last training left it, and `data`'s Motor Babbling for `iterations` iterations
/// (default: the map's t_max if one was given to `train`, else 3 · the rows of `data`).
/// The map's statistics become this run's.
///
/// What equals what: [`Map::learn`] applied to rows A and then to rows B gives the same
/// map as applied to A followed by B, bit for bit (online learning has no other state).
/// A training on A continued on B is *not* a training on A ∪ B: Motor Babbling draws
/// each run's stimuli from its own data set. It equals, bit for bit, the training on A
/// followed by the iterations this function runs, whatever the runs between (saving
/// the map and loading it again included).
///
/// # Errors
/// [`MapError::LayoutMismatch`] when `data`'s layout or normalization is not the map's
/// (read it with [`TrainingSet::with_normalization`] and the map's normalization),
/// [`MapError::TooFewNodes`] below two nodes, [`MapError::Params`] for 0 iterations,
/// [`MapError::Interrupted`] when `control` breaks.
pub fn continue_training_with_control(
    map: &Map,
    data: &TrainingSet,
    iterations: Option<u64>,
    control: impl FnMut(u64) -> ControlFlow<()>,
) -> Result<Map, MapError> {
    if data.layout() != map.layout() || data.normalization() != map.normalization() {
        return Err(MapError::LayoutMismatch);
    }
    if map.node_count() < 2 {
        return Err(MapError::TooFewNodes {
            nodes: map.node_count(),
            needed: 2,
        });
    }
    let iterations = iterations
        .or(map.params().given().t_max)
        .unwrap_or(3 * data.len() as u64);
    if iterations == 0 {
        return Err(crate::ParamError::TrainingIterations(0).into());
    }
    let mut out = map.clone();
    let rng = out.rng.rng();
    run_iterations(&mut out, data, iterations, rng, control, LOOKAHEAD_NODES)?;
    Ok(out)
}

/// [`continue_training_with_control`] without a way to stop.
pub fn continue_training(
    map: &Map,
    data: &TrainingSet,
    iterations: Option<u64>,
) -> Result<Map, MapError> {
    continue_training_with_control(map, data, iterations, |_| ControlFlow::Continue(()))
}

/// `t_max` iterations of spec section 5 on `map` (two nodes at least), the stimuli from
/// `data` by Motor Babbling with the map's noise, drawn from `rng`; the statistics and
/// the generator's state left in the map.
fn run_iterations(
    map: &mut Map,
    data: &TrainingSet,
    t_max: u64,
    mut rng: ChaCha8Rng,
    mut progress: impl FnMut(u64) -> ControlFlow<()>,
    lookahead_nodes: usize,
) -> Result<(), MapError> {
    let given = map.params.given().clone();
    let rule = Rule::new(map.layout(), &map.params, map.schedule);
    let eta = map.store.eta_range();
    let mut recorder = Recorder::new(t_max, map);
    let mut babbling = MotorBabbling::new(data.len(), given.q);
    // Runs of `RUN` iterations, a `BATCH` of them at a time on a rayon worker: the
    // scans of large maps split over the pool with `join`, which is cheap from inside
    // the pool and costs a cross-thread wake-up from outside it. Motor Babbling and the
    // noise never depend on the map, so the next run's stimuli are drawn (in order,
    // from the one generator) while a run trains. `progress` is called between
    // batches, on the calling thread.
    let run_end = |from: u64| ((from - 1) / RUN * RUN + RUN).min(t_max);
    let mut current = Stimuli::default();
    let mut upcoming = Stimuli::default();
    let mut draw = |out: &mut Stimuli, from: u64, rng: &mut ChaCha8Rng| {
        out.draw(
            run_end(from) + 1 - from,
            &mut babbling,
            rng,
            data,
            eta.clone(),
            given.noise,
        )
    };
    if t_max > 0 {
        draw(&mut current, 1, &mut rng);
    }
    let mut from = 1;
    while from <= t_max {
        let batch_end = ((from - 1) / BATCH * BATCH + BATCH).min(t_max);
        rayon::scope(|_| {
            while from <= batch_end {
                let to = run_end(from);
                let run = Run {
                    stimuli: &current,
                    from,
                    to,
                    rule: &rule,
                    lookahead_nodes,
                };
                if to < t_max {
                    rayon::join(
                        || run.train(map, &mut recorder),
                        || draw(&mut upcoming, to + 1, &mut rng),
                    );
                } else {
                    run.train(map, &mut recorder);
                }
                std::mem::swap(&mut current, &mut upcoming);
                from = to + 1;
            }
        });
        if batch_end.is_multiple_of(BATCH) && progress(batch_end).is_break() {
            return Err(MapError::Interrupted {
                iterations: batch_end,
            });
        }
    }
    map.stats = recorder.finish(babbling.epochs(), map);
    if progress(t_max).is_break() {
        return Err(MapError::Interrupted { iterations: t_max });
    }
    map.rng = RngState::of(&rng);
    Ok(())
}

/// Two initial nodes at two random samples that differ, joined, outside the epochs.
fn start(map: &mut Map, data: &TrainingSet, rng: &mut ChaCha8Rng) -> Result<(), MapError> {
    let first = rng.random_range(0..data.len());
    let second = (0..64)
        .map(|_| rng.random_range(0..data.len()))
        .find(|&j| data.row(j) != data.row(first))
        .or_else(|| (0..data.len()).find(|&j| data.row(j) != data.row(first)))
        .ok_or(MapError::AllSamplesEqual(data.len()))?;
    let a = map.store.add_node(data.row(first));
    let b = map.store.add_node(data.row(second));
    map.store.add_edge(a, b);
    Ok(())
}

/// The statistics of a training run, kept as it goes.
struct Recorder {
    stats: crate::TrainStats,
    epoch_insertions: u64,
}

impl Recorder {
    /// For `t_max` iterations on `map` as it is now.
    fn new(t_max: u64, map: &Map) -> Recorder {
        Recorder {
            stats: crate::TrainStats {
                iterations: t_max,
                history_step: (t_max / HISTORY_POINTS).max(1),
                history: vec![HistoryPoint {
                    iteration: 0,
                    nodes: map.node_count() as u64,
                    edges: map.edge_count() as u64,
                }],
                ..Default::default()
            },
            epoch_insertions: 0,
        }
    }

    /// Closes the epoch before iteration `t`.
    fn epoch_ended(&mut self, epoch: u64, t: u64, map: &Map) {
        self.stats.epochs.push(EpochStats {
            epoch,
            end_iteration: t - 1,
            nodes: map.node_count() as u64,
            edges: map.edge_count() as u64,
            insertions: std::mem::take(&mut self.epoch_insertions),
        });
    }

    /// Counts iteration `t`'s step and records the map's size every history step.
    fn stepped(&mut self, t: u64, done: &Step, map: &Map) {
        match done {
            Step::Inserted { .. } => {
                self.stats.insertions += 1;
                self.epoch_insertions += 1;
            }
            Step::Moved { .. } => self.stats.moves += 1,
        }
        if t.is_multiple_of(self.stats.history_step) || t == self.stats.iterations {
            self.stats.history.push(HistoryPoint {
                iteration: t,
                nodes: map.node_count() as u64,
                edges: map.edge_count() as u64,
            });
        }
    }

    /// The statistics, the last epoch (`epochs` begun in all) closed.
    fn finish(mut self, epochs: u64, map: &Map) -> crate::TrainStats {
        self.epoch_ended(epochs, self.stats.iterations + 1, map);
        self.stats
    }
}

/// Iterations `from..=to` on stimuli drawn ahead.
struct Run<'a> {
    stimuli: &'a Stimuli,
    from: u64,
    to: u64,
    rule: &'a Rule,
    lookahead_nodes: usize,
}

/// What a step needs besides the map: the activity thresholds of ζ and the learning
/// rate's schedule.
#[derive(Clone, Debug)]
pub(crate) struct Rule {
    activity: ActivityThresholds,
    given: MapParams,
    schedule: Schedule,
}

impl Rule {
    pub(crate) fn new(
        layout: &stragen_groups::Layout,
        params: &Params,
        schedule: Schedule,
    ) -> Rule {
        let given = params.given().clone();
        Rule {
            activity: ActivityThresholds::new(layout, given.zeta, given.p)
                .expect("ζ and P were checked against the layout"),
            given,
            schedule,
        }
    }

    /// ρ(σ).
    pub(crate) fn rate(&self, sigma: u64) -> f64 {
        self.schedule.rate(&self.given, sigma)
    }
}

impl Run<'_> {
    fn train(&self, map: &mut Map, recorder: &mut Recorder) {
        let eta = map.store.eta_range();
        let n = (self.to + 1 - self.from) as usize;
        // The last step's nodes nearest its stimulus: the next search's hints.
        let mut last: Option<[u32; 2]> = None;
        let mut k = 0;
        while k < n {
            // Up to four iterations searched together (see `LOOKAHEAD`).
            let g = LOOKAHEAD.min(n - k);
            let ahead =
                g > 1 && map.node_count() >= self.lookahead_nodes && map.store.index().is_none();
            let near = if ahead {
                let xs: Vec<&[f64]> = (k..k + g)
                    .map(|j| &self.stimuli.xi(j)[eta.clone()])
                    .collect();
                map.store.k_nearest_batch(&xs, g + 1)
            } else {
                Vec::new()
            };
            let mut changed = [0u32; LOOKAHEAD];
            for j in 0..g {
                let t = self.from + (k + j) as u64;
                if let Some(epoch) = self.stimuli.epoch_begun[k + j] {
                    recorder.epoch_ended(epoch, t, map);
                }
                let xi = self.stimuli.xi(k + j);
                let done = if ahead {
                    let (s1, s2) = winners_after(map, &xi[eta.clone()], &near[j], &changed[..j]);
                    apply(map, xi, s1, s2, self.rule)
                } else {
                    step_near(map, xi, self.rule, last.as_ref().map_or(&[], |l| &l[..]))
                };
                changed[j] = match done {
                    Step::Inserted { r, .. } => r,
                    Step::Moved { s1, .. } => s1,
                };
                recorder.stepped(t, &done, map);
                last = Some(done.near());
            }
            k += g;
        }
    }
}

/// What one training step did (see [`Map::learn`]).
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Learned {
    /// A node was inserted at the sample, between the winners.
    Inserted {
        /// The new node.
        node: NodeId,
        /// Best-matching node.
        s1: NodeId,
        /// Second-best-matching node.
        s2: NodeId,
    },
    /// The winner moved towards the sample.
    Moved {
        /// The winner.
        node: NodeId,
        /// Second-best-matching node.
        s2: NodeId,
        /// The learning rate ρ it moved by.
        rate: f64,
    },
}

impl Map {
    /// One training step (spec section 5, steps 2–7) on a sample given in normalized
    /// units, every column: online learning beyond the paper's batch [`train`]. The
    /// map's own parameters (ζ, P, ε_b, α_f, σ_f) apply; nothing random is drawn, so
    /// the caller chooses the order (and any noise) of the samples.
    ///
    /// # Errors
    /// [`MapError::DimensionMismatch`] for a sample of the wrong length,
    /// [`MapError::SampleNotFinite`], [`MapError::TooFewNodes`] below two nodes.
    ///
    /// # Complexity
    /// One best-matching search (O(N·D_η) scan, or the index) plus O(D + degree).
    ///
    /// # Example
    /// ```
    /// # use stragen_groups::Layout;
    /// # use stragen_map::{Learned, MapParams, TrainingSet, train};
    /// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
    /// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
    /// let data = TrainingSet::new(layout, (0..100).map(f64::from).collect()).unwrap();
    /// let params = MapParams::default().with_p(0.05).check(data.layout()).unwrap();
    /// let mut map = train(&data, &params).unwrap();
    /// let before = map.node_count();
    /// // A sample beyond the data: far from every node, so a node is inserted.
    /// let learned = map.learn(&[1.5]).unwrap();
    /// assert!(matches!(learned, Learned::Inserted { .. }));
    /// assert_eq!(map.node_count(), before + 1);
    /// ```
    pub fn learn(&mut self, xi: &[f64]) -> Result<Learned, MapError> {
        let dim = self.layout().dim();
        if xi.len() != dim {
            return Err(MapError::DimensionMismatch {
                what: "the sample",
                expected: dim,
                got: xi.len(),
            });
        }
        if let Some(column) = xi.iter().position(|v| !v.is_finite()) {
            return Err(MapError::SampleNotFinite { column });
        }
        if self.node_count() < 2 {
            return Err(MapError::TooFewNodes {
                nodes: self.node_count(),
                needed: 2,
            });
        }
        let rule = Rule::new(self.layout(), &self.params, self.schedule);
        Ok(match step(self, xi, &rule) {
            Step::Inserted { s1, s2, r, .. } => Learned::Inserted {
                node: NodeId(r),
                s1: NodeId(s1),
                s2: NodeId(s2),
            },
            Step::Moved { s1, s2, rate } => Learned::Moved {
                node: NodeId(s1),
                s2: NodeId(s2),
                rate,
            },
        })
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Step {
    /// A node `r` was inserted at ξ; `edges` are the two added.
    Inserted {
        s1: u32,
        s2: u32,
        r: u32,
        edges: [(u32, u32); 2],
    },
    /// The winner moved by `rate`.
    Moved { s1: u32, s2: u32, rate: f64 },
}

/// Steps 2–7 of spec section 5 for one presented (noisy) ξ.
pub(crate) fn step(map: &mut Map, xi: &[f64], rule: &Rule) -> Step {
    step_near(map, xi, rule, &[])
}

/// [`step`] with nodes likely near ξ for the search (the same step whatever they are).
fn step_near(map: &mut Map, xi: &[f64], rule: &Rule, hints: &[u32]) -> Step {
    let (s1, s2) = map
        .store
        .best_two_near(&xi[map.store.eta_range()], Search::Parallel, hints)
        .ids();
    apply(map, xi, s1, s2, rule)
}

impl Step {
    /// The two nodes nearest ξ after the step: the next stimulus is drawn near this one
    /// (Motor Babbling), so they are the next search's hints.
    fn near(&self) -> [u32; 2] {
        match *self {
            Step::Inserted { s1, r, .. } => [r, s1],
            Step::Moved { s1, s2, .. } => [s1, s2],
        }
    }
}

/// Steps 3–7 with the winners found.
fn apply(map: &mut Map, xi: &[f64], s1: u32, s2: u32, rule: &Rule) -> Step {
    map.store.fire(s1);
    map.store.add_edge(s1, s2);
    if rule
        .activity
        .needs_new_node(xi, map.store.graph().weight(s1))
    {
        let r = map.store.add_node(xi);
        map.store.remove_edge(s1, s2);
        let mut pairs = [
            (map.store.eta_distance(r, s1), (r, s1)),
            (map.store.eta_distance(r, s2), (r, s2)),
            (map.store.eta_distance(s1, s2), (s1, s2)),
        ];
        // Stable: equal distances keep the order listed.
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        for &(_, (p, q)) in &pairs[..2] {
            map.store.add_edge(p, q);
        }
        Step::Inserted {
            s1,
            s2,
            r,
            edges: [pairs[0].1, pairs[1].1],
        }
    } else {
        let rate = rule.rate(map.store.graph().firings[s1 as usize]);
        map.store.move_node(s1, xi, rate);
        Step::Moved { s1, s2, rate }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::MapParams;
    use stragen_groups::{GroupId, Layout};

    /// Two groups: "p" (2-D, one subgroup) and "q" (1-D).
    fn layout() -> Layout {
        Layout::from_json(
            r#"{"groups": [
              {"name": "p", "subgroups": [{"name": "a", "columns": [{"name": "x", "unit": ""}, {"name": "y", "unit": ""}]}]},
              {"name": "q", "subgroups": [{"name": "b", "columns": [{"name": "z", "unit": ""}]}]}]}"#,
        )
        .unwrap()
    }

    fn setup(p: f64, nodes: &[[f64; 3]], edges: &[(u32, u32)]) -> (Map, Rule) {
        let layout = layout();
        let params = MapParams::default().with_p(p).check(&layout).unwrap();
        let schedule = params.fit(100).unwrap();
        let norm = stragen_groups::Normalization::fit(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0], 3).unwrap();
        let rule = Rule::new(&layout, &params, schedule);
        assert_eq!(rule.activity.group(), GroupId(0));
        let mut map = Map::empty(layout, norm, params.clone(), schedule);
        for n in nodes {
            map.store.add_node(n);
        }
        for &(a, b) in edges {
            map.store.add_edge(a, b);
        }
        (map, rule)
    }

    #[test]
    fn winner_fires_edge_is_added_and_only_the_winner_moves() {
        let (mut map, rule) = setup(
            0.5,
            &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.5]],
            &[],
        );
        let xi = [0.1, 0.0, 1.0];
        let s = step(&mut map, &xi, &rule);
        assert_eq!(
            s,
            Step::Moved {
                s1: 0,
                s2: 1,
                rate: rule.rate(1)
            }
        );
        assert_eq!(map.store.graph().firings, vec![1, 0, 0]);
        assert!(map.store.graph().has_edge(0, 1));
        assert_eq!(map.edge_count(), 1);
        // Every group of the winner moves (q too), nobody else.
        let rate = rule.rate(1);
        assert_eq!(map.store.graph().weight(0), &[rate * 0.1, 0.0, rate * 1.0]);
        assert_eq!(map.store.graph().weight(1), &[1.0, 0.0, 0.0]);
        assert_eq!(map.store.graph().weight(2), &[0.0, 1.0, 0.5]);
        // The η buffer follows the move.
        assert_eq!(map.store.eta_point(0), &map.store.graph().weight(0)[..2]);
        // Second time: the edge is not duplicated.
        step(&mut map, &xi, &rule);
        assert_eq!(map.edge_count(), 1);
        assert_eq!(map.store.graph().firings, vec![2, 0, 0]);
    }

    /// Searching ahead builds the same map as one search per iteration, bit for bit:
    /// 15-D random data (no index), a small P so that the map passes 1024 nodes.
    #[test]
    fn searching_ahead_changes_nothing() {
        use rand::SeedableRng;
        let layout = Layout::from_json(&format!(
            r#"{{"groups": [{{"name": "p", "subgroups": [{}]}}, {{"name": "q", "subgroups": [{{"name": "z", "columns": [{{"name": "z", "unit": ""}}]}}]}}]}}"#,
            (0..5)
                .map(|d| format!(
                    r#"{{"name": "s{d}", "columns": [{{"name": "x{d}", "unit": ""}}, {{"name": "y{d}", "unit": ""}}, {{"name": "w{d}", "unit": ""}}]}}"#
                ))
                .collect::<Vec<_>>()
                .join(",")
        ))
        .unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let rows: Vec<f64> = (0..3000 * 16).map(|_| rng.random::<f64>()).collect();
        let data = TrainingSet::new(layout, rows).unwrap();
        let params = MapParams::default()
            .with_p(0.05)
            .with_seed(3)
            .check(data.layout())
            .unwrap();
        let ahead = train_inner(&data, &params, |_| ControlFlow::Continue(()), 64).unwrap();
        let plain = train_inner(&data, &params, |_| ControlFlow::Continue(()), usize::MAX).unwrap();
        assert!(ahead.node_count() > 1024, "{} nodes", ahead.node_count());
        assert!(ahead.store.index().is_none());
        assert_eq!(ahead.store.graph(), plain.store.graph());
        assert_eq!(ahead.stats, plain.stats);
        assert_eq!(ahead.rng, plain.rng);
    }

    #[test]
    fn learn_rejects_bad_samples_and_tiny_maps() {
        let (mut map, _) = setup(0.5, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], &[]);
        assert!(matches!(
            map.learn(&[0.1, 0.2]),
            Err(MapError::DimensionMismatch {
                expected: 3,
                got: 2,
                ..
            })
        ));
        assert!(matches!(
            map.learn(&[0.1, f64::NAN, 0.0]),
            Err(MapError::SampleNotFinite { column: 1 })
        ));
        assert!(matches!(
            map.learn(&[0.1, 0.0, f64::INFINITY]),
            Err(MapError::SampleNotFinite { column: 2 })
        ));
        assert_eq!(
            map.learn(&[0.1, 0.0, 0.0]).unwrap(),
            Learned::Moved {
                node: NodeId(0),
                s2: NodeId(1),
                rate: map.rate(1)
            }
        );
        let (mut one, _) = setup(0.5, &[[0.0, 0.0, 0.0]], &[]);
        assert!(matches!(
            one.learn(&[0.1, 0.0, 0.0]),
            Err(MapError::TooFewNodes {
                nodes: 1,
                needed: 2
            })
        ));
    }

    #[test]
    fn ties_go_to_the_lower_id() {
        let (mut map, rule) = setup(
            0.9,
            &[[0.5, 0.0, 0.0], [0.5, 0.0, 0.0], [0.5, 0.0, 0.0]],
            &[],
        );
        let s = step(&mut map, &[0.5, 0.0, 0.0], &rule);
        assert_eq!(
            s,
            Step::Moved {
                s1: 0,
                s2: 1,
                rate: rule.rate(1)
            }
        );
    }

    #[test]
    fn a_far_stimulus_in_another_group_never_inserts() {
        let (mut map, rule) = setup(0.01, &[[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]], &[(0, 1)]);
        let s = step(&mut map, &[0.0, 0.0, 1.0], &rule);
        assert!(matches!(s, Step::Moved { s1: 0, .. }));
        assert_eq!(map.node_count(), 2);
    }

    /// Rewiring case 1: r falls between s1 and s2, so s1–s2 is the longest and goes.
    #[test]
    fn insertion_between_the_winners_drops_their_edge() {
        let (mut map, rule) = setup(0.01, &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], &[(0, 1)]);
        let s = step(&mut map, &[0.4, 0.0, 0.7], &rule);
        assert_eq!(
            s,
            Step::Inserted {
                s1: 0,
                s2: 1,
                r: 2,
                edges: [(2, 0), (2, 1)]
            }
        );
        assert!(!map.store.graph().has_edge(0, 1));
        assert!(map.store.graph().has_edge(2, 0) && map.store.graph().has_edge(2, 1));
        assert_eq!(
            map.store.graph().weight(2),
            &[0.4, 0.0, 0.7],
            "w_r = ξ, every group"
        );
        assert_eq!(
            map.store.graph().firings,
            vec![1, 0, 0],
            "σ counts insertion steps too"
        );
    }

    /// Rewiring case 2: r is beyond s1, so r–s2 is the longest: r–s1 and s1–s2 stay.
    #[test]
    fn insertion_beyond_the_winner_keeps_the_winners_edge() {
        let (mut map, rule) = setup(0.01, &[[0.5, 0.0, 0.0], [1.0, 0.0, 0.0]], &[]);
        let s = step(&mut map, &[0.3, 0.0, 0.0], &rule);
        assert_eq!(
            s,
            Step::Inserted {
                s1: 0,
                s2: 1,
                r: 2,
                edges: [(2, 0), (0, 1)]
            }
        );
        assert!(
            map.store.graph().has_edge(0, 1)
                && map.store.graph().has_edge(0, 2)
                && !map.store.graph().has_edge(1, 2)
        );
    }

    /// Rewiring case 3: r off to the side, equally far from s1 and s2 and the winners
    /// close together: s1–s2 is the shortest and stays, then r–s1 (listed first of the tie).
    #[test]
    fn insertion_to_the_side_keeps_the_shortest_pair() {
        let (mut map, rule) = setup(0.01, &[[0.45, 0.0, 0.0], [0.55, 0.0, 0.0]], &[]);
        let s = step(&mut map, &[0.5, 0.5, 0.0], &rule);
        assert_eq!(
            s,
            Step::Inserted {
                s1: 0,
                s2: 1,
                r: 2,
                edges: [(0, 1), (2, 0)]
            }
        );
        assert!(!map.store.graph().has_edge(2, 1));
    }

    #[test]
    fn rate_schedule() {
        let layout = layout();
        let params = MapParams::default()
            .with_sigma_f(Some(6.0))
            .check(&layout)
            .unwrap();
        let rule = Rule::new(&layout, &params, params.fit(100).unwrap());
        let (eb, af) = (0.2_f64, 0.1_f64);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-15;
        assert!(close(rule.rate(0), eb));
        assert!(close(rule.rate(3), eb * af.powf(0.5)));
        assert!(close(rule.rate(6), eb * af));
        assert!(close(rule.rate(12), eb * af));
        assert!(rule.rate(5) > rule.rate(6));
    }
}
