//! STRAGEN data sets from any robot (spec section 12): rows of tip positions, actuated
//! joint positions and static torques, with their layout — beside `urdf-model` (which is
//! kinematics and statics only), as `kanguera-data` sits beside `kanguera-model`.
//!
//! [`DatasetParams`] (mode, L, seed, gravity, tips) → [`DatasetParams::check`] →
//! [`Dataset`], a [`RowSource`]: row i is a pure function of the parameters and i,
//! written by the one writer every data set shares ([`RowSource::write_csv`]).
//!
//! # Example
//! ```
//! use urdf_data::{DatasetParams, Mode};
//! let urdf = r#"<robot name="arm"><link name="base"/><link name="tip"/>
//!   <joint name="j1" type="revolute"><parent link="base"/><child link="tip"/>
//!     <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
//!     <limit lower="-1" upper="1" effort="5" velocity="1"/></joint></robot>"#;
//! let model = urdf_model::Model::from_urdf_str(urdf)?;
//! let data = DatasetParams::new(Mode::Workspace, 100).check(&model)?;
//! assert_eq!(data.layout().columns()[0].name, "tip.x");
//! assert_eq!(data.rows().count(), 100);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod free;
mod robot;
mod rows;
mod selection;

pub use error::DataError;
pub use free::{CollisionFree, MAX_DRAWS_PER_ROW};
pub use robot::{UrdfRobot, UrdfSource, sha256_hex};
pub use rows::{RowModel, RowWorkspace};
pub use selection::{Joints, Resolved, Vary};
pub use stragen_groups::table::RowSource;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::path::Path;
use stragen_groups::Layout;
use stragen_groups::table::SourceRows;
use urdf_model::STANDARD_GRAVITY;
use urdf_model::model::{LinkId, Model};

/// The group names (tip positions, joint positions, static torques), as every data set
/// names them.
pub use stragen_groups::names::{ANGLES, POSITIONS, TORQUES};

/// The group of a recording's measured efforts (`<joint>.effort`), beside the model's
/// static torques ([`RowModel::with_measured_efforts`]).
pub const EFFORTS: &str = "efforts";

/// How the robot moves from row to row.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Mode {
    /// Every actuated joint drawn uniformly inside its limits, independently per row
    /// (continuous joints in [−π, π]).
    Workspace,
    /// Smooth seeded motion inside the limits, as a robot's motor babbling: joint k is
    /// at `lower + (upper − lower)·(1 − cos φ_k(i))/2`, its phase φ_k advancing by a
    /// seeded base rate (one full swing in `period`·[0.6, 1.4] rows) modulated by three
    /// seeded sines (the rate stays between 0.25 and 1.75 times the base), so the
    /// joints drift in and out of step and reach every combination of their ranges.
    Babble {
        /// Mean number of rows of one full swing lower → upper → lower.
        period: f64,
    },
    /// One joint after another from its lower to its upper limit (every joint starts at
    /// its lower limit), in the order of the angle columns — like the paper's
    /// simulation 1.
    Sweep,
}

impl Mode {
    /// The default babbling period, rows.
    pub const DEFAULT_PERIOD: f64 = 400.0;

    /// The mode's name.
    pub fn name(&self) -> &'static str {
        match self {
            Mode::Workspace => "workspace",
            Mode::Babble { .. } => "babble",
            Mode::Sweep => "sweep",
        }
    }
}

impl std::str::FromStr for Mode {
    type Err = DataError;

    fn from_str(s: &str) -> Result<Mode, DataError> {
        match s {
            "workspace" => Ok(Mode::Workspace),
            "babble" => Ok(Mode::Babble {
                period: Mode::DEFAULT_PERIOD,
            }),
            "sweep" => Ok(Mode::Sweep),
            _ => Err(DataError::InvalidParameter {
                what: "mode",
                value: s.to_owned(),
                reason: "expected one of: workspace, babble, sweep",
            }),
        }
    }
}

/// What data set to make; checked against a model by [`DatasetParams::check`].
#[derive(Debug, Clone, PartialEq)]
pub struct DatasetParams {
    /// How the robot moves.
    pub mode: Mode,
    /// Number of rows L.
    pub samples: u64,
    /// Seed of every random draw.
    pub seed: u64,
    /// Gravity in the root frame, m/s².
    pub gravity: [f64; 3],
    /// The links whose origins make the positions group; empty: the tree's leaves
    /// (as [`RowModel::with_joints`] chooses them when joints are held).
    pub tips: Vec<String>,
    /// Which joints vary, the others held ([`Joints`]); by default all vary.
    pub joints: Joints,
}

impl DatasetParams {
    /// `samples` rows of `mode`, seed 0, standard gravity along −z, the leaves as tips.
    pub fn new(mode: Mode, samples: u64) -> DatasetParams {
        DatasetParams {
            mode,
            samples,
            seed: 0,
            gravity: STANDARD_GRAVITY,
            tips: Vec::new(),
            joints: Joints::all(),
        }
    }

    /// Sets which joints vary and where the others are held.
    pub fn with_joints(mut self, joints: Joints) -> DatasetParams {
        self.joints = joints;
        self
    }

    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> DatasetParams {
        self.seed = seed;
        self
    }

    /// Sets gravity (m/s², root frame).
    pub fn with_gravity(mut self, gravity: [f64; 3]) -> DatasetParams {
        self.gravity = gravity;
        self
    }

    /// Sets the tip links.
    pub fn with_tips(mut self, tips: impl IntoIterator<Item = impl Into<String>>) -> DatasetParams {
        self.tips = tips.into_iter().map(Into::into).collect();
        self
    }

    /// Checks the parameters against `model` and fixes the columns.
    ///
    /// # Errors
    /// [`DataError::InvalidParameter`] for L = 0, too few rows for a sweep (L ≤ the
    /// number of varying joints), a babbling period below 2 rows or not finite, a
    /// non-finite gravity, a tip named twice; [`DataError::Model`] (the model's
    /// [`UnknownLink`](urdf_model::UrdfError::UnknownLink)) for a tip that is not a
    /// link; [`DataError::Layout`] when joint and link names make two
    /// columns of one name; [`DataError::Joints`] for joints to vary or hold that do
    /// not fit the robot ([`Joints::resolve`]).
    pub fn check(self, model: &Model) -> Result<Dataset, DataError> {
        let invalid = |what, value: String, reason| DataError::InvalidParameter {
            what,
            value,
            reason,
        };
        if self.samples == 0 {
            return Err(invalid("samples", "0".into(), "at least one row is needed"));
        }
        let rows = RowModel::with_joints(model, &self.tips, self.gravity, &self.joints)?;
        if self.mode == Mode::Sweep && self.samples <= rows.varying().len() as u64 {
            return Err(invalid(
                "samples",
                self.samples.to_string(),
                "a sweep needs more rows than the robot has varying joints",
            ));
        }
        if let Mode::Babble { period } = self.mode
            && !(period.is_finite() && period >= 2.0)
        {
            return Err(invalid(
                "period",
                period.to_string(),
                "must be a finite number of rows ≥ 2",
            ));
        }
        let mut waves = Vec::new();
        if let Mode::Babble { period } = self.mode {
            let mut rng = ChaCha8Rng::seed_from_u64(self.seed);
            rng.set_stream(2);
            waves = (0..rows.varying().len())
                .map(|_| Wave::draw(&mut rng, period))
                .collect();
        }
        Ok(Dataset {
            rows,
            params: self,
            waves,
        })
    }
}

/// One joint's babbling phase: φ(t) = φ₀ + ω·t + Σ (b/ν)·sin(ν·t + ψ).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wave {
    phase: f64,
    rate: f64,
    modulation: [(f64, f64, f64); 3],
}

impl Wave {
    fn draw(rng: &mut ChaCha8Rng, period: f64) -> Wave {
        let rate = TAU / (period * (0.6 + 0.8 * rng.random::<f64>()));
        let phase = TAU * rng.random::<f64>();
        let modulation = std::array::from_fn(|_| {
            let nu = rate * (0.05 + 0.45 * rng.random::<f64>());
            let b = rate * 0.25 * rng.random::<f64>();
            (b, nu, TAU * rng.random::<f64>())
        });
        Wave {
            phase,
            rate,
            modulation,
        }
    }

    /// The position in [0, 1] at row `t`.
    fn at(&self, t: f64) -> f64 {
        let phi = self.phase
            + self.rate * t
            + self
                .modulation
                .iter()
                .map(|&(b, nu, psi)| b / nu * (nu * t + psi).sin())
                .sum::<f64>();
        0.5 * (1.0 - phi.cos())
    }
}

/// A data set: parameters checked against a model, the columns fixed. Rows are made
/// on demand by [`Dataset::row_into`]; [`Dataset::write_csv`] writes them all.
#[derive(Debug, Clone)]
pub struct Dataset {
    rows: RowModel,
    params: DatasetParams,
    waves: Vec<Wave>,
}

impl Dataset {
    /// The columns: `<tip>.x/.y/.z` (m), `<joint>` (rad or m), `<joint>.tau` (N·m or N);
    /// with the robot's record once [`Dataset::with_source`] gave it.
    pub fn layout(&self) -> &Layout {
        self.rows.layout()
    }

    /// The model of every row: a row's tips and torques from its joints.
    pub fn row_model(&self) -> &RowModel {
        &self.rows
    }

    /// This data set recording its robot in its layout (so in the layout file it writes
    /// and every map trained on it): `source`, the tips and gravity
    /// ([`UrdfRobot`]).
    pub fn with_source(mut self, source: &UrdfSource) -> Dataset {
        self.rows = self.rows.with_source(source);
        self
    }

    /// The parameters.
    pub fn params(&self) -> &DatasetParams {
        &self.params
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        self.rows.model()
    }

    /// The tip links, in column order.
    pub fn tips(&self) -> &[LinkId] {
        self.rows.tips()
    }

    /// The actuated coordinate (index into [`Model::actuated`]) of each angle column.
    pub fn joint_order(&self) -> &[usize] {
        self.rows.joint_order()
    }

    /// Number of rows L.
    pub fn len(&self) -> u64 {
        self.params.samples
    }

    /// Never true: a checked data set has at least one row.
    pub fn is_empty(&self) -> bool {
        self.params.samples == 0
    }

    /// Buffers for [`Dataset::row_into`].
    pub fn workspace(&self) -> RowWorkspace {
        self.rows.workspace()
    }

    /// The actuated coordinates of row `i` (every one: the held joints at their
    /// values).
    pub fn configuration_into(&self, i: u64, q: &mut [f64]) {
        let model = self.rows.model();
        let varying = self.rows.varying();
        let n = varying.len();
        q.copy_from_slice(self.rows.base_configuration());
        match self.params.mode {
            Mode::Workspace => {
                let mut rng = ChaCha8Rng::seed_from_u64(self.params.seed);
                rng.set_stream(1);
                // Each f64 draw reads two 32-bit words.
                rng.set_word_pos(u128::from(i) * 2 * n as u128);
                for &k in varying {
                    q[k] = model.sampling_range(k).lerp(rng.random::<f64>());
                }
            }
            Mode::Babble { .. } => {
                for (wave, &k) in self.waves.iter().zip(varying) {
                    q[k] = model.sampling_range(k).lerp(wave.at(i as f64));
                }
            }
            Mode::Sweep => {
                // L − 1 steps shared out among the joints, the first ones one more.
                let steps = self.params.samples - 1;
                let (base, extra) = (steps / n as u64, steps % n as u64);
                let mut start = 0;
                for (c, &a) in self.rows.joint_order().iter().enumerate() {
                    let len = base + u64::from((c as u64) < extra);
                    let done = i.saturating_sub(start).min(len);
                    q[a] = model.sampling_range(a).lerp(done as f64 / len as f64);
                    start += len;
                }
            }
        }
    }

    /// In a sweep, the angle column (index into [`Dataset::joint_order`]) that moves
    /// from row `i − 1` to row `i`; `None` for row 0 and in the other modes.
    pub fn sweeping(&self, i: u64) -> Option<usize> {
        if !matches!(self.params.mode, Mode::Sweep) || i == 0 {
            return None;
        }
        let n = self.rows.varying().len() as u64;
        let steps = self.params.samples - 1;
        let (base, extra) = (steps / n, steps % n);
        let mut start = 0;
        for c in 0..self.rows.joint_order().len() {
            let len = base + u64::from((c as u64) < extra);
            if i > start && i <= start + len {
                return Some(c);
            }
            start += len;
        }
        None
    }

    /// Writes row `i` into `out` (length: the layout's D): tip positions, joint
    /// positions, static torques. Every row is a pure function of the parameters and
    /// `i`, so rows can be made in any order or in parallel.
    ///
    /// # Panics
    /// If `out` is not D long (a caller's bug; [`Dataset::layout`] gives D).
    pub fn row_into(&self, ws: &mut RowWorkspace, i: u64, out: &mut [f64]) {
        let mut q = std::mem::take(&mut ws.q);
        self.configuration_into(i, &mut q);
        ws.q = q;
        self.rows.fill(ws, out);
    }

    /// All rows, in order (the [`RowSource`] iterator, as every data set's; large sets go
    /// to [`Dataset::write_csv`]).
    pub fn rows(&self) -> SourceRows<'_, Dataset> {
        RowSource::rows(self)
    }

    /// Every row, row-major in one buffer of L × D values ([`RowSource::values`]).
    pub fn values(&self) -> Vec<f64> {
        RowSource::values(self)
    }

    /// Streams the rows to `csv` (header of column names) on every core, in bounded
    /// memory, and writes the layout to `layout_json`; both atomically (a failure
    /// leaves no partial file). The same parameters give the same bytes.
    pub fn write_csv(
        &self,
        csv: &Path,
        layout_json: &Path,
        progress: impl FnMut(u64),
    ) -> Result<(), DataError> {
        Ok(RowSource::write_csv(self, csv, layout_json, progress)?)
    }
}

/// A URDF data set as a row source: a workspace of the model's buffers per task.
impl RowSource for Dataset {
    type Workspace = RowWorkspace;

    fn layout(&self) -> &Layout {
        self.rows.layout()
    }

    fn len(&self) -> u64 {
        Dataset::len(self)
    }

    fn workspace(&self) -> RowWorkspace {
        Dataset::workspace(self)
    }

    fn row_into(&self, ws: &mut RowWorkspace, i: u64, out: &mut [f64]) {
        Dataset::row_into(self, ws, i, out);
    }
}
