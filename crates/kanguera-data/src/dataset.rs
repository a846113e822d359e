//! Data-set parameters, their validation, and the row generator.

use crate::layout::DIM;
use crate::robot::{HandRobot, HandRowModel};
use crate::{DataError, Poses};
use kanguera_model::{Digit, Hand, JointId, NUM_ACTUATED};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use std::fmt;
use std::str::FromStr;
use stragen_groups::table::{RowSource, SourceRows};

/// How the samples move the hand.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// The paper's simulation 1: starting from the closed fist, the digits open one
    /// after another in `order` (the others held) until the hand is open. Between
    /// two consecutive rows exactly one digit moves.
    Sequential {
        /// The order in which the digits open.
        order: [Digit; 5],
    },
    /// The paper's simulation 2: all digits open together from the closed fist, digit
    /// d at opening s^γ_d for a common s ∈ [0, 1], with γ_d = exp(variation·z_d),
    /// z_d standard normal drawn from the seed — so the fingers are at different
    /// positions at each instant, and every digit moves between consecutive rows.
    Parallel {
        /// Spread of the per-digit exponents (0: all digits identical).
        variation: f64,
    },
    /// Every digit's closure drawn independently and uniformly in [0, 1] for each row.
    Independent,
    /// Every actuated angle drawn uniformly inside its limits, abduction included.
    Workspace,
}

impl Mode {
    /// Default per-digit variation of the parallel mode.
    pub const DEFAULT_VARIATION: f64 = 0.3;

    /// The mode's name.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Sequential { .. } => "sequential",
            Mode::Parallel { .. } => "parallel",
            Mode::Independent => "independent",
            Mode::Workspace => "workspace",
        }
    }

    /// Fewest samples the mode accepts.
    pub fn min_samples(&self) -> u64 {
        match self {
            Mode::Sequential { .. } => 6,
            Mode::Parallel { .. } => 2,
            Mode::Independent | Mode::Workspace => 1,
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Mode {
    type Err = DataError;

    /// Parses a mode name; parameters take their defaults (order A..E, variation 0.3).
    fn from_str(s: &str) -> Result<Mode, DataError> {
        match s {
            "sequential" => Ok(Mode::Sequential { order: Digit::ALL }),
            "parallel" => Ok(Mode::Parallel {
                variation: Mode::DEFAULT_VARIATION,
            }),
            "independent" => Ok(Mode::Independent),
            "workspace" => Ok(Mode::Workspace),
            other => Err(DataError::UnknownMode {
                given: other.to_owned(),
            }),
        }
    }
}

/// Parses a digit order such as `"BCDEA"` or `"B,C,D,E,A"`.
pub fn parse_order(s: &str) -> Result<[Digit; 5], DataError> {
    let bad = || DataError::InvalidOrder {
        given: s.to_owned(),
    };
    let letters: Vec<char> = s.chars().filter(|c| !matches!(c, ',' | ' ')).collect();
    if letters.len() != 5 {
        return Err(bad());
    }
    let mut order = [Digit::A; 5];
    for (slot, c) in order.iter_mut().zip(&letters) {
        *slot = Digit::ALL
            .into_iter()
            .find(|d| d.letter().starts_with(c.to_ascii_uppercase()))
            .ok_or_else(bad)?;
    }
    check_order(&order).map_err(|_| bad())?;
    Ok(order)
}

/// Checks a parallel mode's variation (finite, not negative); the CLI checks it in every
/// mode, so that a bad value is never silently ignored.
pub fn check_variation(variation: f64) -> Result<(), DataError> {
    check_non_negative("variation", variation)
}

/// `value` finite and not negative, else the error naming `what`.
pub(crate) fn check_non_negative(what: &'static str, value: f64) -> Result<(), DataError> {
    if !value.is_finite() {
        return Err(DataError::NotFinite { what, value });
    }
    if value < 0.0 {
        return Err(DataError::InvalidParameter {
            what,
            value,
            reason: "must not be negative",
        });
    }
    Ok(())
}

fn check_order(order: &[Digit; 5]) -> Result<(), DataError> {
    let mut seen = [false; 5];
    for d in order {
        if std::mem::replace(&mut seen[d.index()], true) {
            return Err(DataError::InvalidOrder {
                given: order.iter().map(|d| d.letter()).collect(),
            });
        }
    }
    Ok(())
}

/// Everything that defines a data set. [`check`](DatasetParams::check) validates it.
///
/// # Example
/// ```
/// use kanguera_data::{DatasetParams, Mode};
/// use kanguera_model::Hand;
/// let data = DatasetParams::new(Mode::Workspace, 100).with_seed(7).check(&Hand::kanguera())?;
/// let rows: Vec<_> = data.rows().collect();
/// assert_eq!(rows.len(), 100);
/// assert_eq!(rows[0].len(), 55);
/// # Ok::<(), kanguera_data::DataError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct DatasetParams {
    /// How the hand moves.
    pub mode: Mode,
    /// Number of samples L.
    pub samples: u64,
    /// Seed of every random draw.
    pub seed: u64,
    /// Palm orientation in the world, roll-pitch-yaw (rad); default palm down.
    pub palm_rpy: [f64; 3],
    /// Grip force (N) each fingertip exerts along its distal phalanx's palmar normal.
    pub grip_force: f64,
    /// The open and closed poses.
    pub poses: Poses,
}

impl DatasetParams {
    /// `samples` rows of `mode`, seed 0, palm down, no grip force, default poses.
    pub fn new(mode: Mode, samples: u64) -> DatasetParams {
        DatasetParams {
            mode,
            samples,
            seed: 0,
            palm_rpy: [0.0; 3],
            grip_force: 0.0,
            poses: Poses::default(),
        }
    }

    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> DatasetParams {
        self.seed = seed;
        self
    }

    /// Sets the palm orientation (roll, pitch, yaw in rad).
    pub fn with_palm_rpy(mut self, rpy: [f64; 3]) -> DatasetParams {
        self.palm_rpy = rpy;
        self
    }

    /// Sets the grip force (N).
    pub fn with_grip_force(mut self, force: f64) -> DatasetParams {
        self.grip_force = force;
        self
    }

    /// Validates the parameters against `hand`.
    pub fn check(self, hand: &Hand) -> Result<Dataset, DataError> {
        if self.samples == 0 {
            return Err(DataError::ZeroSamples);
        }
        if self.samples < self.mode.min_samples() {
            return Err(DataError::TooFewSamples {
                mode: self.mode.name(),
                min: self.mode.min_samples(),
                got: self.samples,
            });
        }
        let rows = HandRowModel::new(hand, self.palm_rpy, self.grip_force)?;
        let mut exponents = [1.0; 5];
        match self.mode {
            Mode::Sequential { order } => check_order(&order)?,
            Mode::Parallel { variation } => {
                check_variation(variation)?;
                let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
                for e in &mut exponents {
                    let z: f64 = rng.sample(StandardNormal);
                    *e = (variation * z).exp();
                }
            }
            Mode::Independent | Mode::Workspace => {}
        }
        self.poses.check(hand)?;
        let robot = HandRobot {
            palm_rpy: self.palm_rpy,
            grip_force: self.grip_force,
        };
        Ok(Dataset {
            rows,
            params: self,
            exponents,
            layout: crate::layout().with_robot(Some(robot.record())),
        })
    }
}

/// Random 32-bit words reserved for each row (a row uses at most 2·16).
const WORDS_PER_ROW: u128 = 64;

/// A validated data set: a recipe for its rows, generated on demand in constant memory.
#[derive(Clone, Debug)]
pub struct Dataset {
    rows: HandRowModel,
    params: DatasetParams,
    exponents: [f64; 5],
    layout: stragen_groups::Layout,
}

impl Dataset {
    /// The parameters.
    pub fn params(&self) -> &DatasetParams {
        &self.params
    }

    /// Number of rows L.
    pub fn len(&self) -> u64 {
        self.params.samples
    }

    /// Always `false`: a data set has at least one row.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The per-digit exponents γ_d of the parallel mode (1 in the other modes).
    pub fn exponents(&self) -> [f64; 5] {
        self.exponents
    }

    /// The rows, in order, each of [`DIM`] values in physical units (the
    /// [`RowSource`] iterator, as every data set's).
    pub fn rows(&self) -> SourceRows<'_, Dataset> {
        RowSource::rows(self)
    }

    /// Every row, row-major in one buffer of L × [`DIM`] values ([`RowSource::values`]).
    pub fn values(&self) -> Vec<f64> {
        RowSource::values(self)
    }

    /// The paper's D = 55 layout ([`crate::layout`]) recording the hand
    /// ([`HandRobot`]: palm orientation, grip force), so that maps trained on the rows
    /// know their robot.
    pub fn layout(&self) -> &stragen_groups::Layout {
        &self.layout
    }

    /// The model of every row: a row from its 16 actuated angles.
    pub fn row_model(&self) -> &HandRowModel {
        &self.rows
    }

    /// Writes row `i` (0-based, `i < len`) into `out` (length [`DIM`]). Every row is a
    /// pure function of the parameters and `i`: its random draws come from the seed's
    /// generator at a position fixed by `i`, so rows can be made in any order or in
    /// parallel and are the same bytes.
    ///
    /// # Panics
    /// If `i ≥ len` or `out.len() ≠ DIM`.
    pub fn row_into(&self, i: u64, out: &mut [f64]) {
        assert!(
            i < self.len(),
            "row {i} of a data set of {} rows",
            self.len()
        );
        assert_eq!(out.len(), DIM, "a Kanguera row has {DIM} values");
        let mut rng = ChaCha8Rng::seed_from_u64(self.params.seed);
        // A stream apart from the one the parallel mode's exponents came from.
        rng.set_stream(1);
        rng.set_word_pos(u128::from(i) * WORDS_PER_ROW);
        self.fill(i, &mut rng, out);
    }

    fn closures(&self, i: u64, rng: &mut ChaCha8Rng) -> [f64; 5] {
        let last = (self.params.samples - 1).max(1) as f64;
        match self.params.mode {
            Mode::Sequential { order } => {
                // L − 1 steps shared out among the digits, the first ones one more.
                let steps = self.params.samples - 1;
                let (base, extra) = (steps / 5, steps % 5);
                let mut closures = [1.0; 5];
                let mut start = 0;
                for (k, digit) in order.iter().enumerate() {
                    let n = base + u64::from((k as u64) < extra);
                    let done = i.saturating_sub(start).min(n);
                    closures[digit.index()] = 1.0 - done as f64 / n as f64;
                    start += n;
                }
                closures
            }
            Mode::Parallel { .. } => {
                let s = i as f64 / last;
                self.exponents.map(|g| 1.0 - s.powf(g))
            }
            Mode::Independent => std::array::from_fn(|_| rng.random::<f64>()),
            Mode::Workspace => [0.0; 5],
        }
    }

    fn fill(&self, i: u64, rng: &mut ChaCha8Rng, out: &mut [f64]) {
        let hand = self.rows.hand();
        let actuated: [f64; NUM_ACTUATED] = match self.params.mode {
            Mode::Workspace => {
                let mut a = [0.0; NUM_ACTUATED];
                for (slot, joint) in a.iter_mut().zip(JointId::actuated()) {
                    *slot = hand.limits(joint).lerp(rng.random::<f64>());
                }
                a
            }
            _ => self.params.poses.at(&self.closures(i, rng)),
        };
        self.rows
            .row_from_actuated(&actuated, out)
            .expect("poses and draws are inside the limits (checked)");
    }
}

/// The hand's data set as a row source: no workspace (a row is made from the seed and
/// its index alone).
impl RowSource for Dataset {
    type Workspace = ();

    fn layout(&self) -> &stragen_groups::Layout {
        &self.layout
    }

    fn len(&self) -> u64 {
        Dataset::len(self)
    }

    fn workspace(&self) {}

    fn row_into(&self, (): &mut (), i: u64, out: &mut [f64]) {
        Dataset::row_into(self, i, out);
    }
}
