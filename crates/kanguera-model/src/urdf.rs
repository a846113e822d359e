//! URDF export of the hand (all URDF code of the crate lives here).
//!
//! Every link of [`Link::ALL`] becomes a URDF link named `<digit>_<link>` (for
//! example `B_phalanx2`, `A_tip`) below a `palm` root. Every elementary revolute
//! becomes a URDF revolute joint: `<digit>_theta1` for abduction,
//! `<digit>_thetaN_proximal` and `<digit>_thetaN_distal` for the two centres of a
//! rolling-contact joint. For each actuated angle the first of its revolutes is
//! independent and carries `weight·θ` (for a rolling joint's proximal revolute,
//! θ·r2/(r1+r2)); every other revolute driven by the same angle — the distal centre,
//! and both centres of a finger's coupled distal joint — is a `<mimic>` of it.
//! Links without a body have a zero-mass `<inertial>`. Every visual primitive (the
//! palm's box, each phalanx's cylinder) is also the link's `<collision>` geometry.
//!
//! **MuJoCo.** The rolling contacts' intermediate links are massless, which MuJoCo
//! refuses for moving bodies, and MuJoCo's URDF import fuses links on fixed joints, which
//! would remove the `<digit>_tip` frames. The export therefore carries MuJoCo's own
//! extension element, `<mujoco><compiler …/></mujoco>` ([`MUJOCO_COMPILER`]), which
//! every other loader ignores (urdfdom/Pinocchio, pybullet, yourdfpy, urdf-rs):
//! `fusestatic="false"` keeps the tips; `boundmass`/`boundinertia` give each massless
//! body [`MUJOCO_BOUND_MASS`] kg and [`MUJOCO_BOUND_INERTIA`] kg·m² *in MuJoCo only*, so
//! the masses every other tool reads stay exactly the model's. The bound changes
//! MuJoCo's gravity torques by at most m·g·(lever) ≈ 1e-12 · 9.81 · 0.2 ≈ 2e-12 N·m
//! (measured in CI: `xtask/oracles/test_mujoco.py`); writing the same minimal mass into
//! `<inertial>` instead would change every loader's statics by as much.

use crate::kinematics::{Link, NUM_LINKS, NUM_REVOLUTES, Revolute};
use crate::{Digit, Hand, Joint, JointId, ModelError, NUM_ACTUATED};
use nalgebra::Isometry3;
use urdf_rs::{
    Axis, Collision, Geometry, Inertia, Inertial, Joint as UrdfJoint, JointLimit, JointType,
    Link as UrdfLink, LinkName, Mass, Material, Mimic, Pose, Robot, Vec3, Visual,
};

/// Name of the exported robot.
pub const ROBOT_NAME: &str = "kanguera";
/// Name of the root link.
pub const ROOT_LINK: &str = "palm";
/// Effort limit written on every joint, N·m.
pub const JOINT_EFFORT_LIMIT: f64 = 2.0;
/// Velocity limit written on every joint, rad/s.
pub const JOINT_VELOCITY_LIMIT: f64 = 6.0;

/// Mass MuJoCo gives each massless body of the export, kg (its `boundmass`).
pub const MUJOCO_BOUND_MASS: f64 = 1e-12;
/// Principal inertia MuJoCo gives each body below it, kg·m² (its `boundinertia`).
pub const MUJOCO_BOUND_INERTIA: f64 = 1e-14;

/// The `<compiler>` element of the export's `<mujoco>` extension.
pub const MUJOCO_COMPILER: &str = "<compiler fusestatic=\"false\" discardvisual=\"false\" \
     boundmass=\"1e-12\" boundinertia=\"1e-14\" angle=\"radian\"/>";

/// URDF name of a link of a digit, e.g. `B_phalanx2`.
pub fn link_name(digit: Digit, link: Link) -> String {
    format!("{}_{}", digit.letter(), link.name())
}

/// URDF name of the `e`-th elementary revolute of a digit (0 = abduction).
fn revolute_name(digit: Digit, e: usize) -> String {
    match e {
        0 => format!("{}_theta1", digit.letter()),
        _ => {
            let joint = 2 + (e - 1) / 2;
            let side = if e % 2 == 1 { "proximal" } else { "distal" };
            format!("{}_theta{joint}_{side}", digit.letter())
        }
    }
}

/// URDF name of the independent joint that carries an actuated angle.
pub fn independent_joint_name(joint: JointId) -> Option<String> {
    if joint.is_coupled() {
        return None;
    }
    Some(match joint.joint {
        Joint::Theta1 => revolute_name(joint.digit, 0),
        j => revolute_name(joint.digit, 2 * j.index() - 1),
    })
}

fn pose(iso: &Isometry3<f64>) -> Pose {
    let t = iso.translation.vector;
    let (roll, pitch, yaw) = iso.rotation.euler_angles();
    Pose {
        xyz: Vec3([t.x, t.y, t.z]),
        rpy: Vec3([roll, pitch, yaw]),
    }
}

fn zero_inertial() -> Inertial {
    Inertial::default()
}

fn cylinder_inertial(mass: f64, radius: f64, length: f64, com_x: f64) -> Inertial {
    let axial = 0.5 * mass * radius * radius;
    let transverse = mass * (3.0 * radius * radius + length * length) / 12.0;
    Inertial {
        origin: Pose {
            xyz: Vec3([com_x, 0.0, 0.0]),
            rpy: Vec3([0.0, 0.0, 0.0]),
        },
        mass: Mass { value: mass },
        inertia: Inertia {
            ixx: axial,
            iyy: transverse,
            izz: transverse,
            ..Inertia::default()
        },
    }
}

/// The collision geometry of a link: its visuals' primitives, at their origins.
fn collisions(visuals: &[Visual]) -> Vec<Collision> {
    visuals
        .iter()
        .map(|v| Collision {
            name: None,
            origin: v.origin.clone(),
            geometry: v.geometry.clone(),
        })
        .collect()
}

fn material() -> Material {
    Material {
        name: "polyurethane".to_owned(),
        color: Some(urdf_rs::Color {
            rgba: urdf_rs::Vec4([0.85, 0.8, 0.7, 1.0]),
        }),
        texture: None,
    }
}

impl Hand {
    /// The hand as a URDF robot.
    pub fn to_urdf(&self) -> Robot {
        let params = self.params();
        let palm = params.palm;
        let [sx, sy, sz] = palm.size;
        let box_inertia = |a: f64, b: f64| palm.mass * (a * a + b * b) / 12.0;
        let mut links = vec![UrdfLink {
            name: ROOT_LINK.to_owned(),
            inertial: Inertial {
                origin: Pose {
                    xyz: Vec3(palm.center),
                    rpy: Vec3([0.0; 3]),
                },
                mass: Mass { value: palm.mass },
                inertia: Inertia {
                    ixx: box_inertia(sy, sz),
                    iyy: box_inertia(sx, sz),
                    izz: box_inertia(sx, sy),
                    ..Inertia::default()
                },
            },
            visual: vec![Visual {
                name: None,
                origin: Pose {
                    xyz: Vec3(palm.center),
                    rpy: Vec3([0.0; 3]),
                },
                geometry: Geometry::Box {
                    size: Vec3(palm.size),
                },
                material: Some(material()),
            }],
            collision: vec![],
        }];
        links[0].collision = collisions(&links[0].visual);
        let mut joints = Vec::new();
        for digit in Digit::ALL {
            let chain = self.chain(digit);
            let p = params.digit(digit);
            for link in Link::ALL {
                let (inertial, visual) = match link {
                    Link::Phalanx1 | Link::Phalanx2 | Link::Phalanx3 => {
                        let k = (link.index() - 2) / 2;
                        let ph = p.phalanges[k];
                        let start = chain.proximal_contact_x[k];
                        let inertial =
                            cylinder_inertial(ph.mass, ph.radius, ph.length, chain.com[k].x);
                        let visual = Visual {
                            name: None,
                            origin: Pose {
                                xyz: Vec3([start + 0.5 * ph.length, 0.0, 0.0]),
                                rpy: Vec3([0.0, std::f64::consts::FRAC_PI_2, 0.0]),
                            },
                            geometry: Geometry::Cylinder {
                                radius: ph.radius,
                                length: ph.length,
                            },
                            material: Some(material()),
                        };
                        (inertial, vec![visual])
                    }
                    _ => (zero_inertial(), vec![]),
                };
                links.push(UrdfLink {
                    name: link_name(digit, link),
                    inertial,
                    collision: collisions(&visual),
                    visual,
                });
            }
            let mut parent = ROOT_LINK.to_owned();
            let mut primary: [Option<(String, f64)>; 4] = Default::default();
            for (e, rev) in chain.revolutes.iter().enumerate() {
                let (actuated, weight) = self.actuated_source(digit, rev);
                let limits = self.limits(JointId::new(digit, actuated));
                let name = revolute_name(digit, e);
                let mimic = match &primary[actuated.index()] {
                    Some((primary_name, primary_weight)) => Some(Mimic {
                        joint: primary_name.clone(),
                        multiplier: Some(weight / primary_weight),
                        offset: None,
                    }),
                    None => {
                        primary[actuated.index()] = Some((name.clone(), weight));
                        None
                    }
                };
                let child = link_name(digit, Link::ALL[e]);
                joints.push(UrdfJoint {
                    name,
                    joint_type: JointType::Revolute,
                    origin: pose(&rev.origin),
                    parent: LinkName { link: parent },
                    child: LinkName {
                        link: child.clone(),
                    },
                    axis: Axis {
                        xyz: Vec3(rev.axis.into_inner().into()),
                    },
                    limit: JointLimit {
                        lower: weight * limits.lower,
                        upper: weight * limits.upper,
                        effort: JOINT_EFFORT_LIMIT,
                        velocity: JOINT_VELOCITY_LIMIT,
                        ..JointLimit::default()
                    },
                    calibration: None,
                    dynamics: None,
                    mimic,
                    safety_controller: None,
                });
                parent = child;
            }
            debug_assert_eq!(NUM_LINKS, NUM_REVOLUTES + 1);
            joints.push(UrdfJoint {
                name: format!("{}_tip_fixed", digit.letter()),
                joint_type: JointType::Fixed,
                origin: pose(&chain.tip),
                parent: LinkName { link: parent },
                child: LinkName {
                    link: link_name(digit, Link::Tip),
                },
                axis: Axis::default(),
                limit: JointLimit::default(),
                calibration: None,
                dynamics: None,
                mimic: None,
                safety_controller: None,
            });
        }
        Robot {
            name: ROBOT_NAME.to_owned(),
            version: None,
            links,
            joints,
            materials: vec![material()],
        }
    }

    /// The URDF coordinates of a hand pose: for each of the 16 actuated angles (in
    /// [`JointId::actuated`] order), the name of its independent URDF joint and that
    /// joint's position, `weight·θ` (θ·r2/(r1 + r2) for a rolling contact's proximal
    /// centre, θ for abduction). The mimic joints follow from the URDF's `<mimic>`s.
    pub fn urdf_coordinates(&self, actuated: &[f64; NUM_ACTUATED]) -> Vec<(String, f64)> {
        JointId::actuated()
            .zip(actuated)
            .map(|(joint, &theta)| {
                let name = independent_joint_name(joint).expect("actuated joints are independent");
                let weight = self
                    .chain(joint.digit)
                    .revolutes
                    .iter()
                    .map(|rev| self.actuated_source(joint.digit, rev))
                    .find(|(source, _)| *source == joint.joint)
                    .map(|(_, w)| w)
                    .expect("every actuated angle drives a revolute");
                (name, weight * theta)
            })
            .collect()
    }

    /// The actuated angle driving a revolute and its weight per unit of that angle.
    fn actuated_source(&self, digit: Digit, rev: &Revolute) -> (Joint, f64) {
        if JointId::new(digit, rev.source).is_coupled() {
            (Joint::Theta3, self.coupling() * rev.weight)
        } else {
            (rev.source, rev.weight)
        }
    }

    /// The hand as URDF text, with MuJoCo's `<mujoco>` extension element first (see
    /// the module documentation).
    pub fn urdf_string(&self) -> Result<String, ModelError> {
        let text = urdf_rs::write_to_string(&self.to_urdf())
            .map_err(|e| ModelError::Urdf(e.to_string()))?;
        let open = format!("<robot name=\"{ROBOT_NAME}\">");
        let at = text
            .find(&open)
            .ok_or_else(|| ModelError::Urdf(format!("no `{open}` in the written URDF")))?
            + open.len();
        Ok(format!(
            "{}\n  <mujoco>\n    {MUJOCO_COMPILER}\n  </mujoco>{}",
            &text[..at],
            &text[at..]
        ))
    }
}
