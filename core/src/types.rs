//! Small fixed-size quantities shared by every plug-in: pose, tracking error, channels.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A 2-vector of `f64`: body velocity `nu = (v, w)`, wheel torques `tau = (tau_r, tau_l)`,
/// accelerations. Which one is meant is said by the field's name and doc.
pub type Vec2 = Vector2<f64>;

/// Most diagnostic channels one law may report per step (see [`Channels`]).
pub const MAX_CHANNELS: usize = 6;

/// Fixed-size storage for a law's diagnostic channels (`s1`, `s2`, `gamma1`, `L1`...).
/// Only the first `law.channels().len()` entries are meaningful; the rest stay 0.
pub type Channels = [f64; MAX_CHANNELS];

/// Planar pose `q = (x, y, phi)` of eq 2: position of the wheel-axle centre (m) and heading
/// (rad, not wrapped: it is the integral of `w`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    pub x: f64,
    pub y: f64,
    pub phi: f64,
}

impl Pose {
    pub const fn new(x: f64, y: f64, phi: f64) -> Self {
        Self { x, y, phi }
    }
}

/// Posture tracking error `q_e = (e1, e2, e3)` of eq 5, in the robot's body frame:
/// `e1` along the heading, `e2` lateral (m), `e3 = wrap(phi_r - phi)` (rad, in (-pi, pi]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PoseError {
    pub e1: f64,
    pub e2: f64,
    pub e3: f64,
}

impl PoseError {
    /// Eq 5: `e1 = cos(phi) dx + sin(phi) dy`, `e2 = -sin(phi) dx + cos(phi) dy`, with
    /// `(dx, dy) = (x_r - x, y_r - y)`, and `e3 = wrap(phi_r - phi)`.
    pub fn between(reference: &Pose, actual: &Pose) -> Self {
        let dx = reference.x - actual.x;
        let dy = reference.y - actual.y;
        let (s, c) = actual.phi.sin_cos();
        Self {
            e1: c * dx + s * dy,
            e2: -s * dx + c * dy,
            e3: wrap_angle(reference.phi - actual.phi),
        }
    }

    /// Position error `sqrt(e1^2 + e2^2)` (m), the distance to the reference point.
    pub fn position(&self) -> f64 {
        self.e1.hypot(self.e2)
    }
}

/// Wraps an angle into `(-pi, pi]`. Angles already in range are returned unchanged, bit for bit.
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let w = a - 2.0 * PI * ((a - PI) / (2.0 * PI)).ceil();
    // Rounding can land a hair outside the interval; fold it back.
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_lands_in_half_open_interval() {
        for k in -50..=50 {
            let a = k as f64 * 0.37 - 3.0;
            let w = wrap_angle(a);
            assert!(w > -PI && w <= PI, "{a} -> {w}");
            let turns = (a - w) / (2.0 * PI);
            assert!(
                (turns - turns.round()).abs() < 1e-9,
                "{a} -> {w} is not a whole turn away"
            );
        }
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert_eq!(wrap_angle(3.0 * PI), PI);
    }

    #[test]
    fn body_frame_error_of_a_point_ahead_and_left() {
        // Robot at the origin facing +y; reference 1 m ahead (along +y) and 2 m to its left (-x).
        let actual = Pose::new(0.0, 0.0, PI / 2.0);
        let reference = Pose::new(-2.0, 1.0, PI / 2.0 + 0.1);
        let e = PoseError::between(&reference, &actual);
        assert!((e.e1 - 1.0).abs() < 1e-12);
        assert!((e.e2 - 2.0).abs() < 1e-12);
        assert!((e.e3 - 0.1).abs() < 1e-12);
        assert!((e.position() - 5f64.sqrt()).abs() < 1e-12);
    }
}
