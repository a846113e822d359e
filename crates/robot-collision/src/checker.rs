//! Self- and scene-collision checks of configurations and of straight joint-space
//! segments.
//!
//! [`CollisionModel`] is immutable and shared (the robot, its bodies, the pairs to
//! check, the motion bounds); [`CollisionData`] is one thread's workspace, made once
//! with [`CollisionModel::data`] and reused — Pinocchio's Model/Data split.
//!
//! # The segment guarantee
//! A segment `q(t) = q0 + t·(q1 − q0)`, t ∈ [0, 1], is checked by conservative
//! advancement (Mirtich 1996; for articulated robots, Schwarzer, Saha and Latombe,
//! "Adaptive dynamic collision checking for single and multiple articulated robots in
//! complex environments", IEEE T-RO 21(3), 2005). Along the segment no point of link
//! `L` moves farther than `μ_L = Σ_j |Δq_j|·R_j(L)` (times the segment's length in t),
//! where the sum runs over the movable joints from the root to `L`, `R_j(L)` bounds
//! the distance from joint `j`'s axis to any point of `L`'s shapes (a revolute joint;
//! 1 for a prismatic one) and mimic joints count with their multiplier. Two links move
//! relative to each other only by the joints between their common ancestor and each
//! (those above it move both rigidly), so a pair's bound `μ_AB` sums those joints'
//! terms alone (an obstacle does not move: `μ_A`). At a checked `t` where a pair is `d`
//! apart, the next check of the pair is at most `(d + margin)/μ_AB` later: between two
//! checks the two bodies close by at most `d + margin`, so **no point of one body lies deeper than `margin` inside the other
//! anywhere on a segment called free**. Both ends are checked exactly.

use crate::CollisionError;
use crate::acm::AllowedCollisions;
use crate::geometry::{Body, RobotGeometry};
use crate::scene::Scene;
use parry3d_f64::math::Pose;
use parry3d_f64::query;
use serde::{Deserialize, Serialize};
use urdf_model::{JointKind, LinkId, Model};

/// Two bodies in contact at one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Contact {
    /// The first body (a link).
    pub a: String,
    /// The second body (a link or an obstacle).
    pub b: String,
    /// How deep they overlap (m): the distance to move one to separate them.
    pub depth: f64,
    /// A point of the contact, in the root frame (on `a`'s surface).
    pub point: [f64; 3],
}

impl std::fmt::Display for Contact {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "`{}` and `{}` overlap by {:.2} mm",
            self.a,
            self.b,
            self.depth * 1e3
        )
    }
}

/// The nearest two bodies at one configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clearance {
    /// Their distance (m); 0 when they touch or overlap.
    pub distance: f64,
    /// The first body.
    pub a: String,
    /// The second body.
    pub b: String,
}

/// The verdict on one segment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SegmentCheck {
    /// Configurations evaluated.
    pub checks: usize,
    /// The first checked fraction t ∈ [0, 1] in collision, with its contacts; `None`
    /// when the segment is free (to the margin: see the module's guarantee).
    pub blocked: Option<(f64, Vec<Contact>)>,
}

impl SegmentCheck {
    /// Whether the segment is free.
    pub fn is_free(&self) -> bool {
        self.blocked.is_none()
    }
}

/// One term of a link's motion bound: coordinate `k` moves the link's points by at
/// most `|Δq_k|·factor`.
#[derive(Debug, Clone, Copy)]
struct Term {
    /// The joint (index into the model's joints).
    joint: usize,
    k: usize,
    factor: f64,
}

/// The robot's bodies, the scene's, the pairs checked and the motion bounds.
#[derive(Debug, Clone)]
pub struct CollisionModel {
    model: Model,
    /// The links' bodies (indexed as the model's links), then the obstacles'.
    bodies: Vec<Body>,
    /// The link of each robot body.
    link_ids: Vec<LinkId>,
    /// Bodies `(a, b)`, `a` a link, checked for contact.
    pairs: Vec<(u32, u32)>,
    /// Per pair: the terms of its relative motion bound — the joints between the two
    /// bodies' common ancestor and each (joints above it move both rigidly).
    pair_terms: Vec<Vec<Term>>,
    /// The allowed pairs (names in order).
    allowed: AllowedCollisions,
}

/// One thread's workspace for a [`CollisionModel`].
#[derive(Debug, Clone)]
pub struct CollisionData {
    kin: urdf_model::Data,
    /// Every body's pose in the root frame (obstacles' fixed).
    poses: Vec<Pose>,
    q: Vec<f64>,
}

impl CollisionModel {
    /// The checks of `model` with its `geometry`: every pair of links with shapes that
    /// `allowed` does not allow, and every link with shapes against every obstacle.
    ///
    /// # Errors
    /// [`CollisionError::Options`] for geometry of another model.
    pub fn new(
        model: &Model,
        geometry: RobotGeometry,
        allowed: AllowedCollisions,
        scene: &Scene,
    ) -> Result<CollisionModel, CollisionError> {
        if geometry.links.len() != model.links().len()
            || geometry
                .links
                .iter()
                .zip(model.links())
                .any(|(b, l)| b.name != l.name)
        {
            return Err(CollisionError::Options {
                problem: "the collision geometry is of another robot".to_owned(),
            });
        }
        let links = geometry.links.len();
        let mut link_ids = vec![LinkId::ROOT];
        link_ids.extend(model.joints().iter().map(|j| j.child));
        let mut bodies = geometry.links;
        bodies.extend(scene.bodies().iter().cloned());
        let mut pairs = Vec::new();
        for a in 0..links {
            if bodies[a].shapes.is_empty() {
                continue;
            }
            for b in a + 1..bodies.len() {
                if bodies[b].shapes.is_empty() {
                    continue;
                }
                if b < links && allowed.allows(&bodies[a].name, &bodies[b].name) {
                    continue;
                }
                pairs.push((a as u32, b as u32));
            }
        }
        let motion: Vec<Vec<Term>> = (0..links)
            .map(|l| motion_terms(model, &link_ids, &bodies[l], l))
            .collect();
        let pair_terms = pairs
            .iter()
            .map(|&(a, b)| {
                let (a, b) = (a as usize, b as usize);
                let Some(theirs) = motion.get(b) else {
                    return motion[a].clone();
                };
                let shared = |t: &Term, other: &[Term]| other.iter().any(|o| o.joint == t.joint);
                motion[a]
                    .iter()
                    .filter(|t| !shared(t, theirs))
                    .chain(theirs.iter().filter(|t| !shared(t, &motion[a])))
                    .copied()
                    .collect()
            })
            .collect();
        Ok(CollisionModel {
            model: model.clone(),
            bodies,
            link_ids,
            pairs,
            pair_terms,
            allowed,
        })
    }

    /// A workspace.
    pub fn data(&self) -> CollisionData {
        CollisionData {
            kin: self.model.data(),
            // Obstacles stay at the identity: their shapes carry their pose in the root
            // frame.
            poses: vec![Pose::IDENTITY; self.bodies.len()],
            q: vec![0.0; self.model.dof()],
        }
    }

    /// The robot.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Every body: the links (as [`Model::links`]), then the obstacles.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The pairs checked, by name.
    pub fn pairs(&self) -> impl Iterator<Item = (&str, &str)> + '_ {
        self.pairs.iter().map(|&(a, b)| {
            (
                self.bodies[a as usize].name.as_str(),
                self.bodies[b as usize].name.as_str(),
            )
        })
    }

    /// The number of pairs checked.
    pub fn pair_count(&self) -> usize {
        self.pairs.len()
    }

    /// The allowed pairs.
    pub fn allowed(&self) -> &AllowedCollisions {
        &self.allowed
    }

    /// Places every body at configuration `q` (actuated coordinates).
    fn place(&self, data: &mut CollisionData, q: &[f64]) -> Result<(), CollisionError> {
        if let Some(v) = q.iter().find(|v| !v.is_finite()) {
            return Err(CollisionError::Configuration {
                problem: format!("a joint position is {v}, not a number"),
            });
        }
        self.model.forward(&mut data.kin, q)?;
        for (l, &id) in self.link_ids.iter().enumerate() {
            data.poses[l] = crate::geometry::pose(self.model.link_pose(&data.kin, id));
        }
        Ok(())
    }

    /// Every pair in contact at `q`, deepest first.
    ///
    /// # Errors
    /// [`CollisionError::Configuration`], [`CollisionError::Urdf`] for a `q` of the
    /// wrong length or not finite.
    pub fn contacts(
        &self,
        data: &mut CollisionData,
        q: &[f64],
    ) -> Result<Vec<Contact>, CollisionError> {
        self.place(data, q)?;
        let mut found: Vec<Contact> = self
            .pairs
            .iter()
            .filter_map(|&(a, b)| self.pair_contact(data, a as usize, b as usize))
            .collect();
        found.sort_by(|x, y| y.depth.total_cmp(&x.depth));
        Ok(found)
    }

    /// Whether no pair overlaps at `q` (cheaper than [`CollisionModel::contacts`]).
    ///
    /// # Errors
    /// As [`CollisionModel::contacts`].
    pub fn is_free(&self, data: &mut CollisionData, q: &[f64]) -> Result<bool, CollisionError> {
        self.place(data, q)?;
        Ok(self
            .pairs
            .iter()
            .all(|&(a, b)| self.pair_distance(data, a as usize, b as usize, 0.0) > 0.0))
    }

    /// Every checked pair's distance at `q` (0 when they overlap), in
    /// [`CollisionModel::pairs`] order.
    ///
    /// # Errors
    /// As [`CollisionModel::contacts`].
    pub fn distances(
        &self,
        data: &mut CollisionData,
        q: &[f64],
    ) -> Result<Vec<f64>, CollisionError> {
        self.place(data, q)?;
        Ok(self
            .pairs
            .iter()
            .map(|&(a, b)| self.pair_distance(data, a as usize, b as usize, f64::INFINITY))
            .collect())
    }

    /// The nearest pair at `q`; `None` with no pair to check.
    ///
    /// # Errors
    /// As [`CollisionModel::contacts`].
    pub fn clearance(
        &self,
        data: &mut CollisionData,
        q: &[f64],
    ) -> Result<Option<Clearance>, CollisionError> {
        let d = self.distances(data, q)?;
        Ok(d.iter()
            .enumerate()
            .min_by(|x, y| x.1.total_cmp(y.1))
            .map(|(k, &distance)| {
                let (a, b) = self.pairs[k];
                Clearance {
                    distance,
                    a: self.bodies[a as usize].name.clone(),
                    b: self.bodies[b as usize].name.clone(),
                }
            }))
    }

    /// The straight segment from `q0` to `q1`, checked to `margin` (m, > 0) by
    /// conservative advancement (see the module's guarantee).
    ///
    /// # Errors
    /// [`CollisionError::Options`] for a margin that is not positive and finite; as
    /// [`CollisionModel::contacts`] for the configurations.
    pub fn check_segment(
        &self,
        data: &mut CollisionData,
        q0: &[f64],
        q1: &[f64],
        margin: f64,
    ) -> Result<SegmentCheck, CollisionError> {
        if !(margin > 0.0 && margin.is_finite()) {
            return Err(CollisionError::Options {
                problem: format!("the collision margin must be positive, not {margin}"),
            });
        }
        if q0.len() != q1.len() || q0.len() != self.model.dof() {
            return Err(CollisionError::Configuration {
                problem: format!(
                    "a segment's ends have {} and {} joint positions, the robot {}",
                    q0.len(),
                    q1.len(),
                    self.model.dof()
                ),
            });
        }
        // Each pair's bound on how far their points close per unit t.
        let reach: Vec<f64> = self
            .pair_terms
            .iter()
            .map(|terms| {
                terms
                    .iter()
                    .map(|t| (q1[t.k] - q0[t.k]).abs() * t.factor)
                    .sum()
            })
            .collect();
        let mut t = 0.0_f64;
        let mut checks = 0;
        let mut next = vec![0.0_f64; self.pairs.len()];
        let mut q = std::mem::take(&mut data.q);
        q.resize(q0.len(), 0.0);
        let result = loop {
            for (k, v) in q.iter_mut().enumerate() {
                *v = if t >= 1.0 {
                    q1[k]
                } else {
                    q0[k] + t * (q1[k] - q0[k])
                };
            }
            if let Err(e) = self.place(data, &q) {
                break Err(e);
            }
            checks += 1;
            // Each pair is due again once it could have closed its distance plus the
            // margin; both ends check every pair.
            let mut hit = false;
            for (p, &(a, b)) in self.pairs.iter().enumerate() {
                if next[p] > t && t > 0.0 && t < 1.0 {
                    continue;
                }
                let mu = reach[p];
                // Far enough that this pair cannot reach contact before t = 1: its
                // bodies' spheres tell, no exact distance needed.
                let need = mu * (1.0 - t) - margin;
                let d = self.pair_distance(data, a as usize, b as usize, need.max(0.0));
                if d <= 0.0 {
                    hit = true;
                    break;
                }
                next[p] = if mu > 0.0 {
                    t + (d + margin) / mu
                } else {
                    f64::INFINITY
                };
            }
            if hit {
                let contacts = self
                    .pairs
                    .iter()
                    .filter_map(|&(a, b)| self.pair_contact(data, a as usize, b as usize))
                    .collect();
                break Ok(SegmentCheck {
                    checks,
                    blocked: Some((t, contacts)),
                });
            }
            if t >= 1.0 {
                break Ok(SegmentCheck {
                    checks,
                    blocked: None,
                });
            }
            t = next.iter().copied().fold(1.0, f64::min);
        };
        data.q = q;
        result
    }

    /// The distance between two placed bodies, or any lower bound of it above `enough`
    /// (their bounding spheres' distance, when that already exceeds it).
    fn pair_distance(&self, data: &CollisionData, a: usize, b: usize, enough: f64) -> f64 {
        let mut best = f64::INFINITY;
        for sa in &self.bodies[a].shapes {
            let pa = data.poses[a] * sa.local;
            let ca = data.poses[a].transform_point(sa.sphere.0);
            for sb in &self.bodies[b].shapes {
                let cb = data.poses[b].transform_point(sb.sphere.0);
                let spheres = (ca - cb).length() - sa.sphere.1 - sb.sphere.1;
                let d = if spheres > enough {
                    spheres
                } else {
                    let pb = data.poses[b] * sb.local;
                    query::distance(&pa, &*sa.shape, &pb, &*sb.shape)
                        .map_or(spheres.max(0.0), |d| d.distance)
                };
                best = best.min(d);
                if best <= 0.0 {
                    return 0.0;
                }
            }
        }
        best
    }

    /// Two placed bodies' deepest overlap, if they overlap.
    fn pair_contact(&self, data: &CollisionData, a: usize, b: usize) -> Option<Contact> {
        let mut deepest: Option<Contact> = None;
        for sa in &self.bodies[a].shapes {
            let pa = data.poses[a] * sa.local;
            let ca = data.poses[a].transform_point(sa.sphere.0);
            for sb in &self.bodies[b].shapes {
                let cb = data.poses[b].transform_point(sb.sphere.0);
                if (ca - cb).length() > sa.sphere.1 + sb.sphere.1 {
                    continue;
                }
                let pb = data.poses[b] * sb.local;
                if let Ok(Some(c)) = query::contact(&pa, &*sa.shape, &pb, &*sb.shape, 0.0) {
                    let depth = (-c.dist).max(0.0);
                    if c.dist <= 0.0 && deepest.as_ref().is_none_or(|d| depth > d.depth) {
                        deepest = Some(Contact {
                            a: self.bodies[a].name.clone(),
                            b: self.bodies[b].name.clone(),
                            depth,
                            point: [c.point1.x, c.point1.y, c.point1.z],
                        });
                    }
                }
            }
        }
        deepest
    }
}

/// A link's motion bound: per movable joint from the root, the largest distance from
/// its axis to the link's points (a revolute joint) or 1 (prismatic), times the
/// multiplier of a mimic.
fn motion_terms(model: &Model, link_ids: &[LinkId], body: &Body, l: usize) -> Vec<Term> {
    if body.shapes.is_empty() {
        return Vec::new();
    }
    let mut terms = Vec::new();
    // Distance from the current joint's origin to any point of the body, growing as the
    // walk climbs towards the root.
    let mut reach = body.reach();
    let mut link = link_ids[l];
    while let Some(j) = model.parent_joint(link) {
        let joint = model.joint(j);
        if let Some(c) = joint.coordinate {
            let factor = match joint.kind {
                JointKind::Prismatic => 1.0,
                _ => reach,
            };
            terms.push(Term {
                joint: j.index(),
                k: c.actuated,
                factor: factor * c.multiplier.abs(),
            });
        }
        reach += joint.origin.translation.vector.norm();
        if joint.kind == JointKind::Prismatic {
            let range = joint.coordinate.map_or(0.0, |c| {
                let r = model.sampling_range(c.actuated);
                (c.multiplier * r.lower + c.offset)
                    .abs()
                    .max((c.multiplier * r.upper + c.offset).abs())
            });
            reach += range;
        }
        link = joint.parent;
    }
    terms
}
