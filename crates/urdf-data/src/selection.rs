//! [`Joints`]: which of a robot's actuated joints a data set varies, and the values the
//! others are held at — a sub-chain of a big robot (a PR2's right arm from its full
//! URDF), as Pinocchio's `buildReducedModel` locks joints at a reference configuration.

use crate::DataError;
use std::collections::BTreeMap;
use urdf_model::model::Model;

/// Which actuated joints vary; every other actuated joint is held at a value, left out
/// of the columns, and used by the model for every row (tips and torques are those of
/// the whole robot with the held joints where they are held).
///
/// A held joint's value is the one given in [`Joints::hold`], else its **default**: 0
/// when 0 lies inside its limits (a continuous joint: always 0), else the middle of
/// its limits — Pinocchio's neutral configuration where it is inside the limits.
/// Mimic joints follow their leaders, held or varying.
///
/// # Example
/// ```
/// use urdf_data::Joints;
/// let urdf = r#"<robot name="arm"><link name="base"/><link name="l1"/><link name="tip"/>
///   <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
///     <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="5" velocity="1"/></joint>
///   <joint name="j2" type="revolute"><parent link="l1"/><child link="tip"/>
///     <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
///     <limit lower="0.5" upper="1.5" effort="5" velocity="1"/></joint></robot>"#;
/// let model = urdf_model::Model::from_urdf_str(urdf)?;
/// let picked = Joints::only(["j1"]).resolve(&model)?;
/// assert_eq!(picked.varying(), &[0]);
/// // j2 held at the middle of its limits (0 is outside them).
/// assert_eq!(picked.held(&model), vec![("j2".to_owned(), 1.0)]);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Joints {
    /// The joints that vary.
    pub vary: Vary,
    /// Held joints' values (rad or m), by joint name: each must be an actuated joint that
    /// does not vary, the value finite and inside its limits. With [`Vary::All`], the
    /// joints named here are the ones held.
    pub hold: Vec<(String, f64)>,
}

/// Which actuated joints vary ([`Joints::vary`]).
#[derive(Debug, Clone, PartialEq, Default)]
#[non_exhaustive]
pub enum Vary {
    /// Every actuated joint not named in [`Joints::hold`].
    #[default]
    All,
    /// These actuated joints (by name), the rest held.
    Only(Vec<String>),
    /// The actuated joints between two links: those on the way from the root to `tip`
    /// that are not on the way to `root` (`root` must be `tip`'s ancestor).
    Chain {
        /// The chain's first link.
        root: String,
        /// Its last link.
        tip: String,
    },
}

impl Joints {
    /// The selection of the command-line options (`--joints`, `--chain`, `--hold`; the
    /// Python keywords `joints`, `chain`, `hold`): a chain when one is given, else the
    /// joints named, else every joint; `hold` as given.
    pub fn from_options(
        joints: Option<Vec<String>>,
        chain: Option<(String, String)>,
        hold: Vec<(String, f64)>,
    ) -> Joints {
        let vary = match (chain, joints) {
            (Some((root, tip)), _) => Vary::Chain { root, tip },
            (None, Some(names)) => Vary::Only(names),
            (None, None) => Vary::All,
        };
        Joints { vary, hold }
    }

    /// Every actuated joint varies (no joint held).
    pub fn all() -> Joints {
        Joints::default()
    }

    /// Only the joints named vary.
    pub fn only(names: impl IntoIterator<Item = impl Into<String>>) -> Joints {
        Joints {
            vary: Vary::Only(names.into_iter().map(Into::into).collect()),
            hold: Vec::new(),
        }
    }

    /// The joints between links `root` and `tip` vary ([`Vary::Chain`]).
    pub fn chain(root: impl Into<String>, tip: impl Into<String>) -> Joints {
        Joints {
            vary: Vary::Chain {
                root: root.into(),
                tip: tip.into(),
            },
            hold: Vec::new(),
        }
    }

    /// Holds joint `name` at `value`.
    pub fn holding(mut self, name: impl Into<String>, value: f64) -> Joints {
        self.hold.push((name.into(), value));
        self
    }

    /// Whether every actuated joint varies and none is held (today's data sets).
    pub fn is_all(&self) -> bool {
        matches!(self.vary, Vary::All) && self.hold.is_empty()
    }

    /// The varying coordinates and the held configuration on `model`.
    ///
    /// # Errors
    /// [`DataError::Joints`] naming the joint or link: a name that is no joint (or no
    /// link, for a chain), a fixed or mimic joint named to vary or be held, a joint
    /// named twice, both varying and held, a held value not finite or outside the
    /// joint's limits, a chain whose root is not its tip's ancestor, no joint left
    /// to vary.
    pub fn resolve(&self, model: &Model) -> Result<Resolved, DataError> {
        let bad = |option: &'static str, problem: String| DataError::Joints { option, problem };
        // The option a name came from: `joints` (to vary) or `hold`.
        let option_of = |role: &str| if role == "hold" { "hold" } else { "joints" };
        let actuated_of = |name: &str, role: &str| -> Result<usize, DataError> {
            let id = model.joint_id(name).map_err(|_| {
                bad(
                    option_of(role),
                    format!(
                        "joint `{name}` (to {role}) is not a joint of robot `{}`",
                        model.name()
                    ),
                )
            })?;
            let joint = model.joint(id);
            if let Some(m) = joint.mimic.filter(|_| joint.kind.is_movable()) {
                return Err(bad(
                    option_of(role),
                    format!(
                        "joint `{name}` (to {role}) is a <mimic> of `{}`: it follows that joint; name the joint it follows",
                        model.joint(m.joint).name
                    ),
                ));
            }
            match joint.coordinate {
                Some(c) if joint.is_actuated() => Ok(c.actuated),
                _ => Err(bad(
                    option_of(role),
                    format!("joint `{name}` (to {role}) is a fixed joint: it never moves"),
                )),
            }
        };
        let dof = model.dof();
        let mut varies = vec![false; dof];
        match &self.vary {
            Vary::All => varies.fill(true),
            Vary::Only(names) => {
                for name in names {
                    let a = actuated_of(name, "vary")?;
                    if std::mem::replace(&mut varies[a], true) {
                        return Err(bad(
                            "joints",
                            format!("joint `{name}` is named twice to vary"),
                        ));
                    }
                }
            }
            Vary::Chain { root, tip } => {
                let link = |name: &str| {
                    model.link_id(name).map_err(|_| {
                        bad("chain", format!(
                            "link `{name}` (of the chain {root}:{tip}) is not a link of robot `{}`",
                            model.name()
                        ))
                    })
                };
                let (r, t) = (link(root)?, link(tip)?);
                let (to_root, to_tip) = (model.path(r), model.path(t));
                if r == t || !to_tip.starts_with(&to_root) {
                    return Err(bad(
                        "chain",
                        format!(
                            "the chain {root}:{tip}: link `{root}` is not on the way from the root to `{tip}` (give the chain's first link, then its last)"
                        ),
                    ));
                }
                for &j in &to_tip[to_root.len()..] {
                    let joint = model.joint(j);
                    if let (true, Some(c)) = (joint.is_actuated(), joint.coordinate) {
                        varies[c.actuated] = true;
                    }
                }
            }
        }
        let mut given: Vec<Option<f64>> = vec![None; dof];
        for (name, value) in &self.hold {
            let a = actuated_of(name, "hold")?;
            if matches!(self.vary, Vary::All) {
                varies[a] = false;
            } else if varies[a] {
                return Err(bad(
                    "hold",
                    format!(
                        "joint `{name}` is held (--hold) and also varies: hold only joints outside the chosen ones"
                    ),
                ));
            }
            if given[a].replace(*value).is_some() {
                return Err(bad("hold", format!("joint `{name}` is held twice")));
            }
            let limits = model.joint(model.actuated()[a]).limits;
            let inside = limits.is_none_or(|l| l.lower <= *value && *value <= l.upper);
            if !value.is_finite() || !inside {
                return Err(bad(
                    "hold",
                    format!(
                        "joint `{name}` held at {value}: {}",
                        match limits {
                            Some(l) if value.is_finite() => {
                                format!("outside its limits [{}, {}]", l.lower, l.upper)
                            }
                            _ => "not a finite number".to_owned(),
                        }
                    ),
                ));
            }
        }
        let varying: Vec<usize> = (0..dof).filter(|&a| varies[a]).collect();
        if varying.is_empty() {
            let option = match self.vary {
                Vary::Chain { .. } => "chain",
                _ if self.hold.is_empty() => "joints",
                _ => "hold",
            };
            return Err(bad(
                option,
                format!("no joint of robot `{}` is left to vary", model.name()),
            ));
        }
        let base = (0..dof)
            .map(|a| {
                if varies[a] {
                    return 0.0;
                }
                given[a].unwrap_or_else(|| default_hold(model, a))
            })
            .collect();
        Ok(Resolved { varying, base })
    }
}

/// A held joint's default value: 0 inside the limits, else their middle.
fn default_hold(model: &Model, a: usize) -> f64 {
    match model.joint(model.actuated()[a]).limits {
        Some(l) if !(l.lower <= 0.0 && 0.0 <= l.upper) => 0.5 * (l.lower + l.upper),
        _ => 0.0,
    }
}

/// [`Joints`] on a model: which coordinates vary, and the whole configuration the
/// held ones take.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    varying: Vec<usize>,
    base: Vec<f64>,
}

impl Resolved {
    /// Every coordinate of `model` varies.
    pub fn all(model: &Model) -> Resolved {
        Resolved {
            varying: (0..model.dof()).collect(),
            base: vec![0.0; model.dof()],
        }
    }

    /// The varying actuated coordinates (indices into [`Model::actuated`]), ascending.
    pub fn varying(&self) -> &[usize] {
        &self.varying
    }

    /// A configuration of every actuated coordinate: the held ones at their values (the
    /// varying ones at 0, to be overwritten).
    pub fn base(&self) -> &[f64] {
        &self.base
    }

    /// The held joints, by name, in coordinate order, with their values.
    pub fn held(&self, model: &Model) -> Vec<(String, f64)> {
        let mut varying = self.varying.iter().peekable();
        (0..self.base.len())
            .filter(|a| varying.next_if_eq(&a).is_none())
            .map(|a| (model.joint(model.actuated()[a]).name.clone(), self.base[a]))
            .collect()
    }

    /// The held joints as a record keeps them (by name).
    pub(crate) fn held_map(&self, model: &Model) -> BTreeMap<String, f64> {
        self.held(model).into_iter().collect()
    }
}
