//! Rolling-contact joints and the length of the cables that cross them.
//!
//! Everything here lives in a joint's **flexion plane**, with 2-D coordinates
//! `(x, w)`: x along the proximal link, w towards its palmar side. Flexion by a
//! positive angle turns x towards w (in 3-D: a rotation about the link's y axis).

use crate::ModelError;
use serde::{Deserialize, Serialize};

/// A rolling-contact joint: a circular profile of radius `r1` on the proximal link
/// rolling without slip on one of radius `r2` on the distal link.
///
/// For a relative rotation θ of the distal link, the line of centres turns by
/// θ·r2/(r1+r2) about the proximal centre and the distal link turns a further
/// θ·r1/(r1+r2) about the distal centre, which stays r1 + r2 away: exactly two
/// revolute joints at the two centres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RollingContact {
    r1: f64,
    r2: f64,
}

impl RollingContact {
    /// A joint with profile radii `r1` (proximal) and `r2` (distal), both positive.
    pub fn new(r1: f64, r2: f64) -> Result<RollingContact, ModelError> {
        for (name, value) in [("r1", r1), ("r2", r2)] {
            if !value.is_finite() {
                return Err(ModelError::NotFinite {
                    name: name.to_owned(),
                    value,
                });
            }
            if value <= 0.0 {
                return Err(ModelError::NonPositive {
                    name: name.to_owned(),
                    value,
                });
            }
        }
        Ok(RollingContact { r1, r2 })
    }

    /// Radius of the proximal profile.
    pub fn r1(&self) -> f64 {
        self.r1
    }

    /// Radius of the distal profile.
    pub fn r2(&self) -> f64 {
        self.r2
    }

    /// Share of θ turned at the proximal centre: r2/(r1+r2).
    pub fn proximal_share(&self) -> f64 {
        self.r2 / (self.r1 + self.r2)
    }

    /// Share of θ turned at the distal centre: r1/(r1+r2).
    pub fn distal_share(&self) -> f64 {
        self.r1 / (self.r1 + self.r2)
    }

    /// The distal profile's centre in the proximal frame (origin at the proximal centre).
    pub fn distal_centre(&self, theta: f64) -> [f64; 2] {
        let a = theta * self.proximal_share();
        let d = self.r1 + self.r2;
        [d * a.cos(), d * a.sin()]
    }

    /// The contact point of the two profiles in the proximal frame.
    pub fn contact_point(&self, theta: f64) -> [f64; 2] {
        let a = theta * self.proximal_share();
        [self.r1 * a.cos(), self.r1 * a.sin()]
    }

    /// A point given in the distal frame (origin at the distal centre, x along the
    /// distal link), expressed in the proximal frame.
    pub fn to_proximal(&self, theta: f64, point: [f64; 2]) -> [f64; 2] {
        let c = self.distal_centre(theta);
        let (s, co) = theta.sin_cos();
        [
            c[0] + co * point[0] - s * point[1],
            c[1] + s * point[0] + co * point[1],
        ]
    }
}

/// A cable crossing a rolling-contact joint straight from a routing point on the
/// proximal link to one on the distal link.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CableRoute {
    /// The joint crossed.
    pub joint: RollingContact,
    /// Routing point on the proximal link, proximal frame (m).
    pub proximal: [f64; 2],
    /// Routing point on the distal link, distal frame (m).
    pub distal: [f64; 2],
}

impl CableRoute {
    /// The flexor: holes at both profile centres, `offset` towards the palm.
    pub fn flexor(joint: RollingContact, offset: f64) -> CableRoute {
        CableRoute {
            joint,
            proximal: [0.0, offset],
            distal: [0.0, offset],
        }
    }

    /// The extensor: holes at both profile centres, `offset` towards the back of the hand.
    pub fn extensor(joint: RollingContact, offset: f64) -> CableRoute {
        CableRoute {
            joint,
            proximal: [0.0, -offset],
            distal: [0.0, -offset],
        }
    }

    fn span(&self, theta: f64) -> [f64; 2] {
        let b = self.joint.to_proximal(theta, self.distal);
        [b[0] - self.proximal[0], b[1] - self.proximal[1]]
    }

    /// Length of the cable between the two routing points at joint angle θ (m).
    pub fn length(&self, theta: f64) -> f64 {
        let [x, w] = self.span(theta);
        x.hypot(w)
    }

    /// dL/dθ (m/rad), in closed form.
    pub fn length_derivative(&self, theta: f64) -> f64 {
        let v = self.span(theta);
        // d/dθ of the distal centre plus the rotated distal point.
        let a = theta * self.joint.proximal_share();
        let d = self.joint.r1 + self.joint.r2;
        let share = self.joint.proximal_share();
        let (s, c) = theta.sin_cos();
        let [px, pw] = self.distal;
        let dv = [
            -d * share * a.sin() - s * px - c * pw,
            d * share * a.cos() + c * px - s * pw,
        ];
        (v[0] * dv[0] + v[1] * dv[1]) / v[0].hypot(v[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_point_lies_on_both_profiles() {
        let j = RollingContact::new(0.004, 0.006).unwrap();
        for theta in [-0.5, 0.0, 0.7, 1.5] {
            let p = j.contact_point(theta);
            let c = j.distal_centre(theta);
            assert!((p[0].hypot(p[1]) - 0.004).abs() < 1e-15);
            assert!(((p[0] - c[0]).hypot(p[1] - c[1]) - 0.006).abs() < 1e-15);
        }
    }

    #[test]
    fn rolls_without_slip() {
        // Arc length travelled by the contact point on each profile is equal.
        let j = RollingContact::new(0.003, 0.007).unwrap();
        let theta = 1.1;
        let on_proximal = j.r1() * theta * j.proximal_share();
        let on_distal = j.r2() * theta * j.distal_share();
        assert!((on_proximal - on_distal).abs() < 1e-15);
    }

    #[test]
    fn derivative_matches_finite_difference() {
        let j = RollingContact::new(0.004, 0.0065).unwrap();
        let route = CableRoute {
            joint: j,
            proximal: [-0.001, 0.003],
            distal: [0.0015, 0.0025],
        };
        for theta in [-0.3, 0.0, 0.4, 1.2, 1.7] {
            let h = 1e-6;
            let numeric = (route.length(theta + h) - route.length(theta - h)) / (2.0 * h);
            assert!((numeric - route.length_derivative(theta)).abs() < 1e-9);
        }
    }

    #[test]
    fn rejects_non_positive_radius() {
        assert!(matches!(
            RollingContact::new(0.0, 0.01),
            Err(ModelError::NonPositive { ref name, .. }) if name == "r1"
        ));
        assert!(matches!(
            RollingContact::new(0.01, f64::NAN),
            Err(ModelError::NotFinite { ref name, .. }) if name == "r2"
        ));
    }
}
