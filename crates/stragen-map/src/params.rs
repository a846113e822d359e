//! The map's parameters (spec section 2), their paper defaults and their validation.

use serde::{Deserialize, Serialize};
use stragen_groups::{GroupId, Layout};

/// A rejected parameter. One variant per parameter, each carrying the value given.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ParamError {
    /// P must satisfy 0 < P < 1.
    #[error("activity percentage P must be in (0, 1), got {0}")]
    ActivityPercentage(f64),
    /// ε_b must satisfy 0 < ε_b < 1.
    #[error("learning rate ε_b must be in (0, 1), got {0}")]
    LearningRate(f64),
    /// α_f must satisfy 0 < α_f ≤ 1.
    #[error("final learning-rate factor α_f must be in (0, 1], got {0}")]
    FinalRateFactor(f64),
    /// σ_f must be positive and finite.
    #[error("σ_f (firings until the rate stops decaying) must be positive, got {0}")]
    SigmaF(f64),
    /// Q must be at least 1.
    #[error("the number of Motor Babbling candidates Q must be at least 1, got {0}")]
    Candidates(usize),
    /// t_max must be at least 1.
    #[error("the number of training iterations t_max must be at least 1, got {0}")]
    TrainingIterations(u64),
    /// The noise must be between 0 and [`MAX_NOISE`] (normalized units).
    #[error("the training noise must be in [0, 1] (normalized units), got {0}")]
    Noise(f64),
    /// I must be at least 1.
    #[error("the pruning and validation iterations I must be at least 1, got {0}")]
    PruneIterations(u64),
    /// ζ or η is not a group of the layout.
    #[error("{which} = {id} is not a group of the layout, which has {groups} groups")]
    UnknownGroup {
        /// ζ or η.
        which: GroupRole,
        /// The id given.
        id: GroupId,
        /// How many groups the layout has.
        groups: usize,
    },
    /// Training needs at least two samples.
    #[error("training needs at least 2 samples, got {0}")]
    TooFewSamples(usize),
}

/// The two roles a group plays in a map's parameters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GroupRole {
    /// ζ, the activity group: thresholds, insertion, pruning, validation.
    Activity,
    /// η, the neighbourhood group: best-matching search.
    Neighbourhood,
}

impl std::fmt::Display for GroupRole {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            GroupRole::Activity => "ζ (activity group)",
            GroupRole::Neighbourhood => "η (neighbourhood group)",
        })
    }
}

/// The parameters of a map, as given. [`check`](MapParams::check) validates them
/// against a layout and a number of samples and resolves the derived defaults.
///
/// Defaults are the paper's simulation 1 (spec section 2): ζ = η = the first group,
/// P = 1 %, ε_b = 0.2, α_f = 0.1, σ_f = 2·t_max/L, Q = 10, t_max = 3·L, noise 0.1 %,
/// I = 3000, seed 0, the paper's pruning (no `preserve_connectivity`).
///
/// # Example
/// ```
/// use stragen_groups::{GroupId, Layout};
/// use stragen_map::{MapParams, ParamError};
/// # let layout = Layout::from_json(r#"{"groups": [{"name": "p", "subgroups": [
/// #   {"name": "a", "columns": [{"name": "x", "unit": "m"}]}]}]}"#).unwrap();
/// let params = MapParams::default().with_p(0.003).check(&layout)?;
/// // t_max and σ_f are resolved for the data when training starts.
/// let schedule = params.fit(2000)?;
/// assert_eq!(schedule.t_max(), 6000);
/// assert_eq!(schedule.sigma_f(), 6.0);
/// assert_eq!(MapParams::default().with_q(0).check(&layout), Err(ParamError::Candidates(0)));
/// # Ok::<(), ParamError>(())
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapParams {
    /// ζ: the activity group, whose subgroups decide insertion.
    pub zeta: GroupId,
    /// η: the neighbourhood group (best-matching search, rewiring, Motor Babbling).
    pub eta: GroupId,
    /// P: activity percentage, 0 < P < 1.
    pub p: f64,
    /// ε_b: learning rate.
    pub epsilon_b: f64,
    /// α_f: final learning-rate factor.
    pub alpha_f: f64,
    /// σ_f: firings after which the rate stops decaying; `None` = 2·t_max/L.
    pub sigma_f: Option<f64>,
    /// Q: Motor Babbling candidates.
    pub q: usize,
    /// t_max: training iterations; `None` = 3·L.
    pub t_max: Option<u64>,
    /// Standard deviation of the Gaussian noise added to each presented training
    /// sample, in normalized units (0.001 = 0.1 % of the range).
    pub noise: f64,
    /// I: pruning and validation iterations.
    pub iterations: u64,
    /// Seed of the one generator every random draw comes from.
    pub seed: u64,
    /// Keep unused nodes whose deletion would separate used nodes (spec section 6).
    pub preserve_connectivity: bool,
}

impl Default for MapParams {
    fn default() -> Self {
        MapParams {
            zeta: GroupId(0),
            eta: GroupId(0),
            p: 0.01,
            epsilon_b: 0.2,
            alpha_f: 0.1,
            sigma_f: None,
            q: 10,
            t_max: None,
            noise: 0.001,
            iterations: 3000,
            seed: 0,
            preserve_connectivity: false,
        }
    }
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $field:ident: $ty:ty) => {
        $(#[$doc])*
        pub fn $name(mut self, value: $ty) -> MapParams {
            self.$field = value;
            self
        }
    };
}

impl MapParams {
    setter!(/// Sets ζ.
        with_zeta, zeta: GroupId);
    setter!(/// Sets η.
        with_eta, eta: GroupId);
    setter!(/// Sets P.
        with_p, p: f64);
    setter!(/// Sets ε_b.
        with_epsilon_b, epsilon_b: f64);
    setter!(/// Sets α_f.
        with_alpha_f, alpha_f: f64);
    setter!(/// Sets σ_f (`None`: 2·t_max/L).
        with_sigma_f, sigma_f: Option<f64>);
    setter!(/// Sets Q.
        with_q, q: usize);
    setter!(/// Sets t_max (`None`: 3·L).
        with_t_max, t_max: Option<u64>);
    setter!(/// Sets the noise (normalized units).
        with_noise, noise: f64);
    setter!(/// Sets I.
        with_iterations, iterations: u64);
    setter!(/// Sets the seed.
        with_seed, seed: u64);
    setter!(/// Sets `preserve_connectivity`.
        with_preserve_connectivity, preserve_connectivity: bool);

    /// Validates every parameter that does not depend on the data: the values, and ζ
    /// and η against `layout`. t_max and σ_f, which default from the number of rows L,
    /// are resolved when training starts ([`Params::fit`], called by
    /// [`crate::train`]).
    ///
    /// # Errors
    /// One [`ParamError`] variant per rejected value.
    pub fn check(&self, layout: &Layout) -> Result<Params, ParamError> {
        let in_open_unit = |v: f64| v > 0.0 && v < 1.0;
        if !in_open_unit(self.p) {
            return Err(ParamError::ActivityPercentage(self.p));
        }
        if !in_open_unit(self.epsilon_b) {
            return Err(ParamError::LearningRate(self.epsilon_b));
        }
        if !(self.alpha_f > 0.0 && self.alpha_f <= 1.0) {
            return Err(ParamError::FinalRateFactor(self.alpha_f));
        }
        if self.q == 0 {
            return Err(ParamError::Candidates(self.q));
        }
        // Normalized units: the data span [0, 1]; noise beyond that drowns the data (and
        // a huge one overflows the nodes' weights).
        if !(self.noise >= 0.0 && self.noise <= MAX_NOISE) {
            return Err(ParamError::Noise(self.noise));
        }
        if self.iterations == 0 {
            return Err(ParamError::PruneIterations(self.iterations));
        }
        if self.t_max == Some(0) {
            return Err(ParamError::TrainingIterations(0));
        }
        if let Some(sigma_f) = self.sigma_f.filter(|s| !(s.is_finite() && *s > 0.0)) {
            return Err(ParamError::SigmaF(sigma_f));
        }
        for (which, id) in [
            (GroupRole::Activity, self.zeta),
            (GroupRole::Neighbourhood, self.eta),
        ] {
            if layout.check_group(id).is_none() {
                return Err(ParamError::UnknownGroup {
                    which,
                    id,
                    groups: layout.groups().len(),
                });
            }
        }
        Ok(Params {
            given: self.clone(),
        })
    }
}

/// Largest training noise, normalized units (the data span [0, 1]).
pub const MAX_NOISE: f64 = 1.0;

/// Parameters checked against a layout ([`MapParams::check`]); the only way to make
/// one. What depends on the data is resolved by [`Params::fit`].
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    given: MapParams,
}

impl Params {
    /// The parameters as given.
    pub fn given(&self) -> &MapParams {
        &self.given
    }

    /// The schedule of a training on `samples` rows: t_max (default 3·L) and σ_f
    /// (default 2·t_max/L).
    ///
    /// # Errors
    /// [`ParamError::TooFewSamples`] below two rows, [`ParamError::SigmaF`] when the
    /// default σ_f is not a positive finite number.
    pub fn fit(&self, samples: usize) -> Result<Schedule, ParamError> {
        if samples < 2 {
            return Err(ParamError::TooFewSamples(samples));
        }
        let t_max = self.given.t_max.unwrap_or(3 * samples as u64);
        let sigma_f = self
            .given
            .sigma_f
            .unwrap_or(2.0 * t_max as f64 / samples as f64);
        Schedule::new(t_max, sigma_f)
    }
}

/// The schedule a map was trained with: t_max and σ_f resolved for its data, and the
/// learning rate ρ.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    t_max: u64,
    sigma_f: f64,
}

impl Schedule {
    /// A schedule of `t_max` iterations and `sigma_f` firings of rate decay.
    ///
    /// # Errors
    /// [`ParamError::TrainingIterations`] for t_max = 0, [`ParamError::SigmaF`] for a
    /// σ_f that is not a positive finite number.
    pub fn new(t_max: u64, sigma_f: f64) -> Result<Schedule, ParamError> {
        if t_max == 0 {
            return Err(ParamError::TrainingIterations(t_max));
        }
        if !(sigma_f.is_finite() && sigma_f > 0.0) {
            return Err(ParamError::SigmaF(sigma_f));
        }
        Ok(Schedule { t_max, sigma_f })
    }

    /// t_max: the training's iterations.
    pub fn t_max(&self) -> u64 {
        self.t_max
    }

    /// σ_f: firings after which the rate stops decaying.
    pub fn sigma_f(&self) -> f64 {
        self.sigma_f
    }

    /// The learning rate ρ of a winner that has fired σ times (after the increment):
    /// ε_b·α_f^(σ/σ_f) while σ ≤ σ_f, ε_b·α_f after.
    pub fn rate(&self, params: &MapParams, sigma: u64) -> f64 {
        let s = sigma as f64;
        if s <= self.sigma_f {
            params.epsilon_b * params.alpha_f.powf(s / self.sigma_f)
        } else {
            params.epsilon_b * params.alpha_f
        }
    }
}
