//! Cables, cams and pulleys: motor angle ↔ cable displacement ↔ joint angle.
//!
//! A motor turns a spool (a [`Cam`] or a plain [`Pulley`]) that winds a cable; the
//! cable ([`Tendon`]) crosses one or more joints and its length is a nonlinear
//! function L(θ) of the actuated angle. A cam of effective radius
//! ρ(φ) = k·|L′(θ_min + k·φ)| makes the joint angle linear in the motor angle,
//! θ = θ_min + k·φ; a pulley of constant radius does not.

use crate::cable::{CableRoute, RollingContact};
use crate::params::JointLimits;
use crate::{Hand, Joint, JointId, ModelError};
use serde::{Deserialize, Serialize};

/// Which of a joint's two antagonistic cables.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Cable {
    /// Pulls the joint towards larger angles (flexion, abduction).
    Flexor,
    /// Pulls the joint towards smaller angles.
    Extensor,
}

/// One stretch of a tendon.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum TendonSegment {
    /// Across a rolling-contact joint whose angle is `ratio` times the actuated angle.
    Rolling {
        /// The straight cable across the joint.
        route: CableRoute,
        /// The crossed joint's angle per unit of the actuated angle (c for a coupled joint).
        ratio: f64,
    },
    /// Wrapped on a drum of `radius` on a revolute axis: length changes by
    /// `−sign·radius·θ`.
    Drum {
        /// Drum radius, m.
        radius: f64,
        /// +1 if the cable shortens as θ grows, −1 if it lengthens.
        sign: f64,
    },
}

impl TendonSegment {
    fn length(&self, theta: f64) -> f64 {
        match *self {
            TendonSegment::Rolling { route, ratio } => route.length(ratio * theta),
            TendonSegment::Drum { radius, sign } => -sign * radius * theta,
        }
    }

    fn derivative(&self, theta: f64) -> f64 {
        match *self {
            TendonSegment::Rolling { route, ratio } => {
                ratio * route.length_derivative(ratio * theta)
            }
            TendonSegment::Drum { radius, sign } => -sign * radius,
        }
    }
}

/// A cable driving one actuated angle, as the sum of the lengths of its segments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tendon {
    /// The actuated joint it drives.
    pub joint: JointId,
    /// Flexor or extensor.
    pub cable: Cable,
    /// The stretches whose lengths change with the joint.
    pub segments: Vec<TendonSegment>,
}

impl Tendon {
    /// Length of the variable part of the cable at actuated angle θ (m).
    pub fn length(&self, theta: f64) -> f64 {
        self.segments.iter().map(|s| s.length(theta)).sum()
    }

    /// dL/dθ (m/rad).
    pub fn length_derivative(&self, theta: f64) -> f64 {
        self.segments.iter().map(|s| s.derivative(theta)).sum()
    }

    /// Checks that L is strictly monotone over `limits` (probing `probes` points),
    /// so that cable displacement and joint angle determine each other.
    pub fn check_monotone(&self, limits: JointLimits, probes: usize) -> Result<f64, ModelError> {
        let probes = probes.max(2);
        let sign = self.length_derivative(limits.lower).signum();
        for i in 0..=probes {
            let theta = limits.lerp(i as f64 / probes as f64);
            let d = self.length_derivative(theta);
            if d == 0.0 || d.signum() != sign || !d.is_finite() {
                return Err(ModelError::TendonNotMonotone {
                    joint: self.joint,
                    angle: theta,
                    derivative: d,
                });
            }
        }
        Ok(sign)
    }
}

impl Hand {
    /// The flexor or extensor tendon of an actuated joint. A finger's θ3 tendon also
    /// crosses the coupled distal joint (at ratio c), so that it carries the distal
    /// joint's load; a coupled joint has no tendon of its own.
    pub fn tendon(&self, joint: JointId, cable: Cable) -> Result<Tendon, ModelError> {
        if joint.is_coupled() {
            return Err(ModelError::NotActuated { joint });
        }
        let p = self.params().digit(joint.digit);
        let sign = match cable {
            Cable::Flexor => 1.0,
            Cable::Extensor => -1.0,
        };
        let rolling = |k: usize, ratio: f64| {
            let r = p.rolling[k];
            let joint_contact =
                RollingContact::new(r.r1, r.r2).expect("radii validated by HandParams::check");
            let route = match cable {
                Cable::Flexor => CableRoute::flexor(joint_contact, p.routing[k].flexor_offset),
                Cable::Extensor => {
                    CableRoute::extensor(joint_contact, p.routing[k].extensor_offset)
                }
            };
            TendonSegment::Rolling { route, ratio }
        };
        let segments = match joint.joint {
            Joint::Theta1 => vec![TendonSegment::Drum {
                radius: p.abduction_drum_radius,
                sign,
            }],
            Joint::Theta2 => vec![rolling(0, 1.0)],
            Joint::Theta3 if joint.digit.is_thumb() => vec![rolling(1, 1.0)],
            Joint::Theta3 => vec![rolling(1, 1.0), rolling(2, self.coupling())],
            Joint::Theta4 => vec![rolling(2, 1.0)],
        };
        Ok(Tendon {
            joint,
            cable,
            segments,
        })
    }
}

/// What a motor turns to wind a cable: motor angle φ ↔ cable displacement s.
pub trait Spool {
    /// The motor's working range: φ ∈ [0, motor_range] (rad).
    fn motor_range(&self) -> f64;
    /// Lever arm of the cable at motor angle φ (m): ds/dφ.
    fn effective_radius(&self, phi: f64) -> f64;
    /// Cable wound in after turning from 0 to φ (m).
    fn displacement(&self, phi: f64) -> f64;
    /// The motor angle that has wound in `s` (inverse of [`Spool::displacement`]).
    fn motor_angle(&self, s: f64) -> f64;
}

/// Parameters of a cam's design.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CamParams {
    /// Motor angle that sweeps the joint's whole range, rad.
    pub motor_range: f64,
    /// Number of profile intervals (the cam is made from `samples + 1` radii).
    pub samples: usize,
}

impl Default for CamParams {
    /// 270° of motor for the whole joint range, a radius every 3° of motor angle.
    fn default() -> Self {
        CamParams {
            motor_range: 1.5 * std::f64::consts::PI,
            samples: 90,
        }
    }
}

/// A cam designed so that the joint angle is linear in the motor angle, as a table of
/// `samples + 1` profile points: at each, the cable wound so far and the effective
/// radius ρ (its slope). Between samples the wound cable is the cubic Hermite
/// interpolant of those values and slopes, so the cam is exact at its samples and
/// off by O(h⁴) between them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cam {
    ratio: f64,
    motor_range: f64,
    step: f64,
    radii: Vec<f64>,
    slopes: Vec<f64>,
    cumulative: Vec<f64>,
}

impl Cam {
    /// Designs the cam for `tendon` over `limits`: k = range / motor_range and
    /// ρ(φᵢ) = k·|L′(θ_min + k·φᵢ)| at `samples + 1` motor angles.
    pub fn design(
        tendon: &Tendon,
        limits: JointLimits,
        params: &CamParams,
    ) -> Result<Cam, ModelError> {
        if !(params.motor_range.is_finite() && params.motor_range > 0.0) {
            return Err(ModelError::NonPositive {
                name: "cam.motor_range".to_owned(),
                value: params.motor_range,
            });
        }
        if params.samples == 0 {
            return Err(ModelError::NonPositive {
                name: "cam.samples".to_owned(),
                value: 0.0,
            });
        }
        tendon.check_monotone(limits, 8 * params.samples)?;
        let ratio = limits.range() / params.motor_range;
        let step = params.motor_range / params.samples as f64;
        let radius = |phi: f64| ratio * tendon.length_derivative(limits.lower + ratio * phi).abs();
        let radii: Vec<f64> = (0..=params.samples)
            .map(|i| radius(i as f64 * step))
            .collect();
        // Slope dρ/dφ of the exact profile at each sample (for the pitch curve).
        let h = 1e-6 * params.motor_range;
        let slopes = (0..=params.samples)
            .map(|i| {
                let phi = i as f64 * step;
                let (a, b) = ((phi - h).max(0.0), (phi + h).min(params.motor_range));
                (radius(b) - radius(a)) / (b - a)
            })
            .collect();
        // Cable wound at each sample: exactly the tendon's change of length there.
        let wound = |phi: f64| {
            (tendon.length(limits.lower) - tendon.length(limits.lower + ratio * phi)).abs()
        };
        let cumulative = (0..=params.samples)
            .map(|i| wound(i as f64 * step))
            .collect();
        Ok(Cam {
            ratio,
            motor_range: params.motor_range,
            step,
            radii,
            slopes,
            cumulative,
        })
    }

    /// The designed ratio k = dθ/dφ.
    pub fn ratio(&self) -> f64 {
        self.ratio
    }

    /// The tabulated radii ρ(φᵢ), φᵢ = i·motor_range/samples (m).
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// The motor angle of sample `i`.
    pub fn sample_angle(&self, i: usize) -> f64 {
        i as f64 * self.step
    }

    fn segment(&self, phi: f64) -> (usize, f64) {
        let last = self.radii.len() - 2;
        let i = ((phi / self.step).floor().max(0.0) as usize).min(last);
        (i, phi - i as f64 * self.step)
    }

    /// The cam's pitch curve in its own frame (m): the envelope of the cable lines,
    /// whose support function in the direction at angle −φ is ρ(φ). Point i is where
    /// the cable leaves the cam at motor angle φᵢ.
    pub fn pitch_curve(&self) -> Vec<[f64; 2]> {
        self.radii
            .iter()
            .zip(&self.slopes)
            .enumerate()
            .map(|(i, (&p, &slope))| {
                let psi = -self.sample_angle(i);
                let dp = -slope; // dρ/dψ with ψ = −φ
                let (s, c) = psi.sin_cos();
                [p * c - dp * s, p * s + dp * c]
            })
            .collect()
    }
}

impl Spool for Cam {
    fn motor_range(&self) -> f64 {
        self.motor_range
    }

    fn effective_radius(&self, phi: f64) -> f64 {
        let (i, t) = self.segment(phi);
        let h = self.step;
        let u = t / h;
        let (s0, s1) = (self.cumulative[i], self.cumulative[i + 1]);
        let (m0, m1) = (self.radii[i] * h, self.radii[i + 1] * h);
        // Derivative of the Hermite basis with respect to u, divided by h.
        let d00 = 6.0 * u * u - 6.0 * u;
        let d10 = 3.0 * u * u - 4.0 * u + 1.0;
        let d01 = -d00;
        let d11 = 3.0 * u * u - 2.0 * u;
        (d00 * s0 + d10 * m0 + d01 * s1 + d11 * m1) / h
    }

    fn displacement(&self, phi: f64) -> f64 {
        let (i, t) = self.segment(phi);
        let h = self.step;
        let u = t / h;
        let (s0, s1) = (self.cumulative[i], self.cumulative[i + 1]);
        let (m0, m1) = (self.radii[i] * h, self.radii[i + 1] * h);
        let (u2, u3) = (u * u, u * u * u);
        (2.0 * u3 - 3.0 * u2 + 1.0) * s0
            + (u3 - 2.0 * u2 + u) * m0
            + (-2.0 * u3 + 3.0 * u2) * s1
            + (u3 - u2) * m1
    }

    fn motor_angle(&self, s: f64) -> f64 {
        solve_increasing(
            |phi| self.displacement(phi),
            |phi| self.effective_radius(phi),
            s,
            0.0,
            self.motor_range,
        )
    }
}

/// A plain pulley of constant radius.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pulley {
    /// Radius, m.
    pub radius: f64,
    /// Motor range, rad.
    pub motor_range: f64,
}

impl Pulley {
    /// The pulley that winds the tendon's whole displacement over the joint's range in
    /// the same motor range as a cam would: R = ΔL / motor_range.
    pub fn matching(tendon: &Tendon, limits: JointLimits, motor_range: f64) -> Pulley {
        let total = (tendon.length(limits.upper) - tendon.length(limits.lower)).abs();
        Pulley {
            radius: total / motor_range,
            motor_range,
        }
    }
}

impl Spool for Pulley {
    fn motor_range(&self) -> f64 {
        self.motor_range
    }

    fn effective_radius(&self, _phi: f64) -> f64 {
        self.radius
    }

    fn displacement(&self, phi: f64) -> f64 {
        self.radius * phi
    }

    fn motor_angle(&self, s: f64) -> f64 {
        s / self.radius
    }
}

/// Solves `f(x) = target` for increasing `f` (derivative `df`) on [lo, hi]:
/// Newton steps kept inside a shrinking bracket, falling back to bisection whenever a
/// step would leave it; converges to the last representable digits.
fn solve_increasing(
    f: impl Fn(f64) -> f64,
    df: impl Fn(f64) -> f64,
    target: f64,
    mut lo: f64,
    mut hi: f64,
) -> f64 {
    if target <= f(lo) {
        return lo;
    }
    if target >= f(hi) {
        return hi;
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..100 {
        let r = f(x) - target;
        if r == 0.0 {
            return x;
        }
        if r < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let slope = df(x);
        let newton = x - r / slope;
        let next = if slope > 0.0 && newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 4.0 * f64::EPSILON * x.abs().max(1e-300)
            || hi - lo <= f64::EPSILON * hi.abs()
        {
            return next;
        }
        x = next;
    }
    x
}

/// Linearity of a transmission over its range.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Linearity {
    /// Largest |θ(φ) − (θ_min + k·φ)| (rad).
    pub max_deviation: f64,
    /// The same, in % of the joint's range.
    pub percent_of_range: f64,
    /// Motor angle where it occurs (rad).
    pub at_motor_angle: f64,
}

/// A tendon wound by a spool over a joint's range: the full motor ↔ joint map.
#[derive(Clone, Debug)]
pub struct Transmission<S> {
    tendon: Tendon,
    limits: JointLimits,
    spool: S,
    direction: f64,
}

impl<S: Spool> Transmission<S> {
    /// Joins a tendon, the joint's limits and a spool. Fails if the tendon is not
    /// monotone over the limits.
    pub fn new(
        tendon: Tendon,
        limits: JointLimits,
        spool: S,
    ) -> Result<Transmission<S>, ModelError> {
        let derivative_sign = tendon.check_monotone(limits, 512)?;
        Ok(Transmission {
            tendon,
            limits,
            spool,
            direction: -derivative_sign,
        })
    }

    /// The tendon.
    pub fn tendon(&self) -> &Tendon {
        &self.tendon
    }

    /// The spool.
    pub fn spool(&self) -> &S {
        &self.spool
    }

    /// The joint's limits.
    pub fn limits(&self) -> JointLimits {
        self.limits
    }

    /// The ideal ratio k = joint range / motor range.
    pub fn ideal_ratio(&self) -> f64 {
        self.limits.range() / self.spool.motor_range()
    }

    /// Cable displacement needed to move the joint from its lower limit to θ (m, ≥ 0):
    /// wound in for a shortening cable.
    pub fn cable_displacement(&self, theta: f64) -> f64 {
        self.direction * (self.tendon.length(self.limits.lower) - self.tendon.length(theta))
    }

    /// The joint angle reached for a cable displacement `s`.
    pub fn joint_angle_for_displacement(&self, s: f64) -> f64 {
        // Displacement grows with θ at rate −direction·L′(θ) = |L′(θ)|.
        let start = self.tendon.length(self.limits.lower);
        solve_increasing(
            |t| self.direction * (start - self.tendon.length(t)),
            |t| -self.direction * self.tendon.length_derivative(t),
            s,
            self.limits.lower,
            self.limits.upper,
        )
    }

    /// The joint angle reached at motor angle φ ∈ [0, motor_range].
    pub fn joint_angle(&self, phi: f64) -> Result<f64, ModelError> {
        let range = self.spool.motor_range();
        if !(0.0..=range).contains(&phi) {
            return Err(ModelError::OutOfRange {
                what: "motor angle",
                value: phi,
                lower: 0.0,
                upper: range,
            });
        }
        Ok(self.joint_angle_for_displacement(self.spool.displacement(phi)))
    }

    /// The motor angle that puts the joint at θ.
    pub fn motor_angle(&self, theta: f64) -> Result<f64, ModelError> {
        if !self.limits.contains(theta) || !theta.is_finite() {
            return Err(ModelError::OutOfLimits {
                joint: self.tendon.joint,
                value: theta,
                lower: self.limits.lower,
                upper: self.limits.upper,
            });
        }
        Ok(self.spool.motor_angle(self.cable_displacement(theta)))
    }

    /// Largest deviation of θ(φ) from θ_min + k·φ over `samples + 1` motor angles.
    pub fn linearity(&self, samples: usize) -> Linearity {
        let range = self.spool.motor_range();
        let k = self.ideal_ratio();
        let mut worst = Linearity {
            max_deviation: 0.0,
            percent_of_range: 0.0,
            at_motor_angle: 0.0,
        };
        for i in 0..=samples.max(1) {
            let phi = range * i as f64 / samples.max(1) as f64;
            let reached = self.joint_angle_for_displacement(self.spool.displacement(phi));
            let deviation = (reached - (self.limits.lower + k * phi)).abs();
            if deviation > worst.max_deviation {
                worst = Linearity {
                    max_deviation: deviation,
                    percent_of_range: 100.0 * deviation / self.limits.range(),
                    at_motor_angle: phi,
                };
            }
        }
        worst
    }

    /// Tension (N) this cable carries to hold a generalized torque `torque` (N·m, positive
    /// towards larger angles) of the actuated angle at θ. Pulling with tension T gives a
    /// torque −T·L′(θ) (virtual work), so T = τ / (−L′(θ)) when that is ≥ 0; otherwise
    /// this cable is slack (0) and its antagonist holds the load.
    pub fn cable_tension(&self, torque: f64, theta: f64) -> f64 {
        (torque / -self.tendon.length_derivative(theta)).max(0.0)
    }

    /// Magnitude of the motor torque (N·m) this cable needs to hold `torque` at θ:
    /// T·ρ(φ(θ)). For a cam this is k·|τ| whenever the cable is taut.
    pub fn motor_torque(&self, torque: f64, theta: f64) -> Result<f64, ModelError> {
        let phi = self.motor_angle(theta)?;
        Ok(self.cable_tension(torque, theta) * self.spool.effective_radius(phi))
    }
}

/// The two ways to drive one cable of an actuated joint over its range: the designed
/// cam, and a constant-radius pulley winding the same cable in the same motor range.
#[derive(Clone, Debug)]
pub struct Drives {
    /// Through the cam: θ linear in φ.
    pub cam: Transmission<Cam>,
    /// Through the matching pulley (R = ΔL / motor range).
    pub pulley: Transmission<Pulley>,
}

impl Hand {
    /// The cam and the matching pulley of `cable` of the actuated `joint`.
    pub fn drives(
        &self,
        joint: JointId,
        cable: Cable,
        params: &CamParams,
    ) -> Result<Drives, ModelError> {
        let tendon = self.tendon(joint, cable)?;
        let limits = self.limits(joint);
        let cam = Cam::design(&tendon, limits, params)?;
        let pulley = Pulley::matching(&tendon, limits, params.motor_range);
        Ok(Drives {
            cam: Transmission::new(tendon.clone(), limits, cam)?,
            pulley: Transmission::new(tendon, limits, pulley)?,
        })
    }
}
