//! The allowed-collision matrix: pairs of links never checked against each other, as
//! MoveIt's setup assistant computes them and SRDF writes them.
//!
//! [`AllowedCollisions::compute`] disables, in this order:
//! * **Adjacent** — a link and its parent (through links without collision geometry,
//!   whose neighbours are then adjacent to each other);
//! * **Default** — pairs in contact at the default configuration (every joint at 0,
//!   clamped into its limits);
//! * **Always** — pairs in contact in at least 95 % of the sampled configurations;
//! * **Never** — pairs in contact in none of them.
//!
//! The samples are [`AcmOptions::samples`] configurations drawn uniformly inside the
//! joint limits (continuous joints over [−π, π]) from a ChaCha8 generator seeded with
//! [`AcmOptions::seed`]; 10 000 by default, MoveIt's default sampling density. "Never"
//! is a statistical verdict, as in MoveIt: a pair in contact in fewer than one
//! configuration in 10 000 is not checked at all.

use crate::CollisionError;
use crate::checker::CollisionModel;
use crate::geometry::RobotGeometry;
use crate::scene::Scene;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;
use urdf_model::Model;

/// Why a pair is not checked (SRDF's `reason`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Reason {
    /// Joined by a joint.
    Adjacent,
    /// In contact at the default configuration.
    Default,
    /// In contact in (almost) every sample.
    Always,
    /// In contact in no sample.
    Never,
    /// Given by a user (any other reason an SRDF writes).
    User,
}

impl Reason {
    /// The SRDF spelling.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Adjacent => "Adjacent",
            Reason::Default => "Default",
            Reason::Always => "Always",
            Reason::Never => "Never",
            Reason::User => "User",
        }
    }

    fn parse(s: &str) -> Reason {
        match s {
            "Adjacent" => Reason::Adjacent,
            "Default" => Reason::Default,
            "Always" => Reason::Always,
            "Never" => Reason::Never,
            _ => Reason::User,
        }
    }
}

/// How [`AllowedCollisions::compute`] samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AcmOptions {
    /// Configurations sampled.
    pub samples: usize,
    /// The generator's seed.
    pub seed: u64,
    /// The fraction of samples in contact from which a pair is "Always".
    pub always: f64,
}

impl Default for AcmOptions {
    fn default() -> AcmOptions {
        AcmOptions {
            samples: 10_000,
            seed: 0,
            always: 0.95,
        }
    }
}

/// Pairs of links that are not checked, each with its reason; names kept in order
/// (`a < b`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct AllowedCollisions {
    robot: String,
    pairs: BTreeMap<(String, String), Reason>,
}

fn key(a: &str, b: &str) -> (String, String) {
    if a <= b {
        (a.to_owned(), b.to_owned())
    } else {
        (b.to_owned(), a.to_owned())
    }
}

impl AllowedCollisions {
    /// No pair allowed: every pair of links with shapes is checked.
    pub fn none(robot: &str) -> AllowedCollisions {
        AllowedCollisions {
            robot: robot.to_owned(),
            pairs: BTreeMap::new(),
        }
    }

    /// Allows a pair.
    pub fn insert(&mut self, a: &str, b: &str, reason: Reason) {
        self.pairs.entry(key(a, b)).or_insert(reason);
    }

    /// Whether the pair is allowed to touch (not checked).
    pub fn allows(&self, a: &str, b: &str) -> bool {
        a == b || self.pairs.contains_key(&key(a, b))
    }

    /// The reason a pair is allowed, if it is.
    pub fn reason(&self, a: &str, b: &str) -> Option<Reason> {
        self.pairs.get(&key(a, b)).copied()
    }

    /// Every allowed pair, in name order.
    pub fn pairs(&self) -> impl Iterator<Item = (&str, &str, Reason)> + '_ {
        self.pairs
            .iter()
            .map(|((a, b), r)| (a.as_str(), b.as_str(), *r))
    }

    /// The number of allowed pairs.
    pub fn len(&self) -> usize {
        self.pairs.len()
    }

    /// Whether no pair is allowed.
    pub fn is_empty(&self) -> bool {
        self.pairs.is_empty()
    }

    /// How many pairs each reason allows.
    pub fn counts(&self) -> BTreeMap<Reason, usize> {
        let mut counts = BTreeMap::new();
        for r in self.pairs.values() {
            *counts.entry(*r).or_insert(0) += 1;
        }
        counts
    }

    /// The matrix MoveIt's setup assistant would compute (see the module's steps).
    ///
    /// # Errors
    /// [`CollisionError::Options`] for no samples or an `always` outside (0, 1].
    pub fn compute(
        model: &Model,
        geometry: &RobotGeometry,
        options: &AcmOptions,
    ) -> Result<AllowedCollisions, CollisionError> {
        if options.samples == 0 || !(options.always > 0.0 && options.always <= 1.0) {
            return Err(CollisionError::Options {
                problem: format!(
                    "the allowed-collision matrix needs samples > 0 and 0 < always ≤ 1 (given {} and {})",
                    options.samples, options.always
                ),
            });
        }
        let mut acm = AllowedCollisions::none(model.name());
        let links = geometry.links();
        let has = |l: usize| !links[l].shapes.is_empty();
        // Adjacent: every link's nearest ancestor with shapes; the neighbours of a link
        // without shapes adjacent to each other.
        let parent_of = |l: usize| -> Option<usize> {
            let id = if l == 0 {
                return None;
            } else {
                model.joints()[l - 1].parent
            };
            Some(id.index())
        };
        for l in 0..links.len() {
            let mut neighbours: Vec<usize> = Vec::new();
            if let Some(p) = parent_of(l) {
                neighbours.push(p);
            }
            for &j in &model.links()[l].children {
                neighbours.push(j.child().index());
            }
            if has(l) {
                for &n in &neighbours {
                    if has(n) {
                        acm.insert(&links[l].name, &links[n].name, Reason::Adjacent);
                    }
                }
            } else {
                // Through shapeless links: the nearest links with shapes on every side.
                let mut reach: Vec<usize> = Vec::new();
                let mut stack = neighbours.clone();
                let mut seen = vec![false; links.len()];
                seen[l] = true;
                while let Some(n) = stack.pop() {
                    if std::mem::replace(&mut seen[n], true) {
                        continue;
                    }
                    if has(n) {
                        reach.push(n);
                    } else {
                        if let Some(p) = parent_of(n) {
                            stack.push(p);
                        }
                        stack.extend(model.links()[n].children.iter().map(|j| j.child().index()));
                    }
                }
                for (i, &x) in reach.iter().enumerate() {
                    for &y in &reach[i + 1..] {
                        acm.insert(&links[x].name, &links[y].name, Reason::Adjacent);
                    }
                }
            }
        }
        // The pairs left, checked at the default configuration and the samples.
        let checker = CollisionModel::new(model, geometry.clone(), acm.clone(), &Scene::empty())?;
        let pairs: Vec<(String, String)> = checker
            .pairs()
            .map(|(a, b)| (a.to_owned(), b.to_owned()))
            .collect();
        let dof = model.dof();
        let default: Vec<f64> = (0..dof)
            .map(|k| {
                let r = model.sampling_range(k);
                0.0_f64.clamp(r.lower.min(r.upper), r.upper.max(r.lower))
            })
            .collect();
        let mut data = checker.data();
        let at_default = checker.distances(&mut data, &default)?;
        // Samples in parallel chunks, each chunk its own stream of the one seed.
        const CHUNK: usize = 256;
        let chunks = options.samples.div_ceil(CHUNK);
        let counts = (0..chunks)
            .into_par_iter()
            .map(|c| -> Result<Vec<usize>, CollisionError> {
                let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
                rng.set_stream(c as u64);
                let mut data = checker.data();
                let mut q = vec![0.0; dof];
                let mut counts = vec![0usize; pairs.len()];
                let n = CHUNK.min(options.samples - c * CHUNK);
                for _ in 0..n {
                    for (k, v) in q.iter_mut().enumerate() {
                        *v = model.sampling_range(k).lerp(rng.random::<f64>());
                    }
                    for (count, d) in counts.iter_mut().zip(checker.distances(&mut data, &q)?) {
                        *count += usize::from(d <= 0.0);
                    }
                }
                Ok(counts)
            })
            .try_reduce(
                || vec![0; pairs.len()],
                |mut a, b| {
                    a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
                    Ok(a)
                },
            )?;
        let always = (options.always * options.samples as f64).ceil() as usize;
        for (k, (a, b)) in pairs.iter().enumerate() {
            if at_default[k] <= 0.0 {
                acm.insert(a, b, Reason::Default);
            } else if counts[k] >= always {
                acm.insert(a, b, Reason::Always);
            } else if counts[k] == 0 {
                acm.insert(a, b, Reason::Never);
            }
        }
        Ok(acm)
    }

    /// The matrix as an SRDF document (`<disable_collisions>` lines, name order).
    pub fn to_srdf(&self) -> String {
        let mut s = String::from("<?xml version=\"1.0\" ?>\n");
        s.push_str(&format!("<robot name=\"{}\">\n", xml_escape(&self.robot)));
        for ((a, b), r) in &self.pairs {
            s.push_str(&format!(
                "  <disable_collisions link1=\"{}\" link2=\"{}\" reason=\"{}\"/>\n",
                xml_escape(a),
                xml_escape(b),
                r.name()
            ));
        }
        s.push_str("</robot>\n");
        s
    }

    /// Reads an SRDF's `<disable_collisions>` (and `<disable_default_collisions>`,
    /// which allows a link against every other) for `model`.
    ///
    /// # Errors
    /// [`CollisionError::Srdf`] for XML that does not parse or a link the robot does
    /// not have, naming the line; [`CollisionError::Io`].
    pub fn read_srdf(path: &Path, model: &Model) -> Result<AllowedCollisions, CollisionError> {
        let io = |source| CollisionError::Io {
            path: path.to_path_buf(),
            source,
        };
        let size = std::fs::metadata(path).map_err(io)?.len();
        if size > crate::scene::MAX_SCENE_BYTES {
            return Err(CollisionError::Srdf {
                file: path.to_path_buf(),
                line: 0,
                problem: format!("{size} bytes, more than an SRDF read here may have"),
            });
        }
        let text = std::fs::read_to_string(path).map_err(io)?;
        AllowedCollisions::parse_srdf(&text, path, model)
    }

    /// [`AllowedCollisions::read_srdf`] on text; `path` names it in errors.
    ///
    /// # Errors
    /// As [`AllowedCollisions::read_srdf`].
    pub fn parse_srdf(
        text: &str,
        path: &Path,
        model: &Model,
    ) -> Result<AllowedCollisions, CollisionError> {
        let bad = |line: usize, problem: String| CollisionError::Srdf {
            file: path.to_path_buf(),
            line,
            problem,
        };
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| bad(e.pos().row as usize, e.to_string()))?;
        let mut acm = AllowedCollisions::none(model.name());
        let known = |name: &str| model.links().iter().any(|l| l.name == name);
        for node in doc.descendants().filter(|n| n.is_element()) {
            let line = doc.text_pos_at(node.range().start).row as usize;
            let attr = |name: &str| {
                node.attribute(name).ok_or_else(|| {
                    bad(
                        line,
                        format!("<{}> has no `{name}` attribute", node.tag_name().name()),
                    )
                })
            };
            let link = |name: &str| -> Result<String, CollisionError> {
                let v = attr(name)?;
                if known(v) {
                    Ok(v.to_owned())
                } else {
                    Err(bad(
                        line,
                        format!(
                            "{name}=\"{v}\": the robot `{}` has no such link",
                            model.name()
                        ),
                    ))
                }
            };
            match node.tag_name().name() {
                "disable_collisions" => {
                    let (a, b) = (link("link1")?, link("link2")?);
                    let reason = node.attribute("reason").map_or(Reason::User, Reason::parse);
                    acm.insert(&a, &b, reason);
                }
                "disable_default_collisions" => {
                    let a = link("link")?;
                    for l in model.links() {
                        if l.name != a {
                            acm.insert(&a, &l.name, Reason::User);
                        }
                    }
                }
                "enable_collisions" => {
                    let (a, b) = (link("link1")?, link("link2")?);
                    acm.pairs.remove(&key(&a, &b));
                }
                _ => {}
            }
        }
        Ok(acm)
    }
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
