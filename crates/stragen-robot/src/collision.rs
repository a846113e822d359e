//! Collision checking of a map's rows: the robot the map records (a URDF robot), its
//! collision geometry, allowed-collision matrix and scene ([`robot_collision`]), as a
//! planner's [`Validity`].

use crate::RobotError;
use robot_collision::{
    AcmOptions, AllowedCollisions, CollisionModel, Contact, MissingMeshes, PackagePaths,
    RobotGeometry, Scene, SegmentCheck,
};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use stragen_groups::Layout;
use stragen_plan::{Blocked, ModelError, Validity};
use urdf_data::UrdfRobot;

/// The default margin of segment checks (m): no point of a link lies deeper than this
/// inside another body anywhere on a segment called collision-free.
pub const DEFAULT_MARGIN: f64 = 1e-3;

/// How to build a [`CollisionCheck`].
#[derive(Debug, Clone)]
pub struct CollisionOptions {
    /// Where `package://` meshes are found.
    pub packages: PackagePaths,
    /// Missing meshes: an error (default) or skipped with a warning.
    pub missing: MissingMeshes,
    /// An SRDF whose `<disable_collisions>` to use; without one the matrix is computed
    /// ([`AllowedCollisions::compute`] with [`CollisionOptions::acm`]).
    pub srdf: Option<PathBuf>,
    /// Obstacles.
    pub scene: Option<PathBuf>,
    /// The segment margin, m.
    pub margin: f64,
    /// How the matrix is computed without an SRDF.
    pub acm: AcmOptions,
}

impl Default for CollisionOptions {
    fn default() -> CollisionOptions {
        CollisionOptions {
            packages: PackagePaths::default().with_ros_package_path(),
            missing: MissingMeshes::Error,
            srdf: None,
            scene: None,
            margin: DEFAULT_MARGIN,
            acm: AcmOptions::default(),
        }
    }
}

/// How a row becomes the robot's configuration.
#[derive(Debug, Clone)]
enum Joints {
    /// `(layout column, actuated coordinate)` of every joint column of a URDF robot, and
    /// its configuration with the held joints at their values (the others written over).
    Urdf {
        columns: Vec<(usize, usize)>,
        base: Vec<f64>,
    },
    /// The Kanguera hand: its 16 actuated angles (clamped to its limits) as its exported
    /// URDF's independent joints ([`kanguera_data::urdf_rows`]), each at its actuated
    /// coordinate in `order`.
    Hand {
        hand: Box<kanguera_model::Hand>,
        columns: Vec<String>,
        order: Vec<usize>,
    },
}

/// A map's rows checked for self-collisions and collisions with a scene.
#[derive(Debug, Clone)]
pub struct CollisionCheck {
    checker: Arc<CollisionModel>,
    joints: Joints,
    margin: f64,
    /// Where the allowed-collision matrix came from, for messages.
    matrix: String,
    urdf: PathBuf,
}

impl CollisionCheck {
    /// The check of the URDF robot `layout` records (or of `urdf` when given).
    ///
    /// # Errors
    /// [`RobotError::Collision`] for geometry, an SRDF or a scene that cannot be read;
    /// [`RobotError::NoCollisionModel`] for a map of no URDF robot; as
    /// [`crate::robot_model`] for the robot itself.
    pub fn for_layout(
        layout: &Layout,
        urdf: Option<&Path>,
        options: &CollisionOptions,
    ) -> Result<CollisionCheck, RobotError> {
        if urdf.is_none() && crate::is_hand_layout(layout) {
            return CollisionCheck::for_hand(layout, options);
        }
        let record = layout.robot().filter(|r| r.kind == UrdfRobot::KIND);
        let rows = match (record, urdf) {
            (Some(record), _) => UrdfRobot::from_record(record)?.open(urdf)?,
            (None, Some(path)) => crate::model::unrecorded_rows(layout, path)?.1,
            (None, None) => {
                return Err(RobotError::NoCollisionModel {
                    robot: layout.robot().map_or_else(
                        || "no robot".to_owned(),
                        |r| format!("a robot of kind `{}`", r.kind),
                    ),
                });
            }
        };
        if !rows.layout().same_columns(layout) {
            return Err(RobotError::Columns {
                robot: rows.model().name().to_owned(),
                problem: "its data sets' columns are not the map's".to_owned(),
            });
        }
        let file = match (urdf, record) {
            (Some(p), _) => p.to_path_buf(),
            (None, Some(r)) => UrdfRobot::from_record(r)?.source.file,
            (None, None) => unreachable!("refused above"),
        };
        let model = rows.model();
        let columns = rows
            .joint_columns()
            .zip(rows.joint_order().iter().copied())
            .collect();
        let base = rows.base_configuration().to_vec();
        CollisionCheck::build(model, &file, Joints::Urdf { columns, base }, options)
    }

    /// The Kanguera hand's check: its exported URDF's collision primitives (each
    /// phalanx's cylinder, the palm's box), the rolling contacts' links adjacent.
    fn for_hand(layout: &Layout, options: &CollisionOptions) -> Result<CollisionCheck, RobotError> {
        let hand = kanguera_model::Hand::kanguera();
        let text = hand.urdf_string().map_err(|source| {
            RobotError::Hand(kanguera_data::DataError::Model {
                context: "the hand's URDF".into(),
                source,
            })
        })?;
        let model = urdf_model::Model::from_urdf_str(&text)?;
        let columns: Vec<String> = layout.columns().iter().map(|c| c.name.clone()).collect();
        let names = kanguera_data::urdf_rows(&hand, &columns, &[vec![0.0; columns.len()]])?.joints;
        let order = names
            .iter()
            .map(|n| {
                model
                    .actuated()
                    .iter()
                    .position(|&j| model.joint(j).name == *n)
                    .ok_or_else(|| RobotError::Columns {
                        robot: "the Kanguera hand".into(),
                        problem: format!("its URDF has no independent joint `{n}`"),
                    })
            })
            .collect::<Result<_, _>>()?;
        CollisionCheck::build(
            &model,
            Path::new("kanguera.urdf (the hand's exported URDF)"),
            Joints::Hand {
                hand: Box::new(hand),
                columns,
                order,
            },
            options,
        )
    }

    fn build(
        model: &urdf_model::Model,
        file: &Path,
        joints: Joints,
        options: &CollisionOptions,
    ) -> Result<CollisionCheck, RobotError> {
        let geometry = RobotGeometry::from_urdf(model, file, &options.packages, options.missing)?;
        let (allowed, matrix) = match &options.srdf {
            Some(srdf) => (
                AllowedCollisions::read_srdf(srdf, model)?,
                format!("{}", srdf.display()),
            ),
            None => (
                AllowedCollisions::compute(model, &geometry, &options.acm)?,
                format!(
                    "computed ({} samples, seed {})",
                    options.acm.samples, options.acm.seed
                ),
            ),
        };
        let scene = match &options.scene {
            Some(path) => Scene::read(path)?,
            None => Scene::empty(),
        };
        let checker = CollisionModel::new(model, geometry, allowed, &scene)?;
        if !(options.margin > 0.0 && options.margin.is_finite()) {
            return Err(RobotError::Collision(
                robot_collision::CollisionError::Options {
                    problem: format!(
                        "the collision margin must be positive, not {}",
                        options.margin
                    ),
                },
            ));
        }
        Ok(CollisionCheck {
            checker: Arc::new(checker),
            joints,
            margin: options.margin,
            matrix,
            urdf: file.to_path_buf(),
        })
    }

    /// The checker.
    pub fn checker(&self) -> &CollisionModel {
        &self.checker
    }

    /// The segment margin, m.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// Where the allowed-collision matrix came from (an SRDF, or computed).
    pub fn matrix(&self) -> &str {
        &self.matrix
    }

    /// The URDF.
    pub fn urdf(&self) -> &Path {
        &self.urdf
    }

    /// The robot's configuration in a row (held joints at their values).
    ///
    /// # Errors
    /// A hand row the hand's model refuses (a row of another width).
    pub fn configuration(&self, row: &[f64]) -> Result<Vec<f64>, RobotError> {
        let mut q = vec![0.0; self.checker.model().dof()];
        match &self.joints {
            Joints::Urdf { columns, base } => {
                q.copy_from_slice(base);
                for &(c, a) in columns {
                    q[a] = row[c];
                }
            }
            Joints::Hand {
                hand,
                columns,
                order,
            } => {
                let rows = kanguera_data::urdf_rows(hand, columns, &[row.to_vec()])?;
                for (&a, &v) in order.iter().zip(&rows.q[0]) {
                    q[a] = v;
                }
            }
        }
        Ok(q)
    }

    /// Every contact at a row, deepest first.
    ///
    /// # Errors
    /// A row the robot cannot take (a joint not a number).
    pub fn contacts(&self, row: &[f64]) -> Result<Vec<Contact>, RobotError> {
        let mut data = self.checker.data();
        Ok(self
            .checker
            .contacts(&mut data, &self.configuration(row)?)?)
    }

    /// The straight segment between two rows.
    ///
    /// # Errors
    /// As [`CollisionCheck::contacts`].
    pub fn segment(&self, from: &[f64], to: &[f64]) -> Result<SegmentCheck, RobotError> {
        let mut data = self.checker.data();
        Ok(self.checker.check_segment(
            &mut data,
            &self.configuration(from)?,
            &self.configuration(to)?,
            self.margin,
        )?)
    }
}

fn blocked(at: f64, contacts: &[Contact]) -> Blocked {
    let c = &contacts[0];
    Blocked {
        at,
        by: format!("{} × {}", c.a, c.b),
        reason: if contacts.len() == 1 {
            c.to_string()
        } else {
            format!("{c} (and {} more pairs)", contacts.len() - 1)
        },
    }
}

impl Validity for CollisionCheck {
    fn name(&self) -> &str {
        "collisions"
    }

    fn row(&self, row: &[f64]) -> Result<Option<Blocked>, ModelError> {
        // The cheap test first (bounding spheres, no penetration depths): most rows pass.
        let mut data = self.checker.data();
        if self.checker.is_free(&mut data, &self.configuration(row)?)? {
            return Ok(None);
        }
        let contacts = self.contacts(row)?;
        Ok((!contacts.is_empty()).then(|| blocked(0.0, &contacts)))
    }

    fn segment(&self, from: &[f64], to: &[f64]) -> Result<Option<Blocked>, ModelError> {
        let check = CollisionCheck::segment(self, from, to)?;
        Ok(check.blocked.map(|(t, contacts)| {
            if contacts.is_empty() {
                Blocked {
                    at: t,
                    by: "contact".to_owned(),
                    reason: format!("a contact at {t:.3} of the segment"),
                }
            } else {
                let mut b = blocked(t, &contacts);
                b.reason = format!("{} at {t:.3} of the segment", b.reason);
                b
            }
        }))
    }
}
