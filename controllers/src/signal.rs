//! The signals of the control loop: pose, tracking error, body velocities and the reference
//! robot, all small fixed-size values.

use crate::math;
use core::f64::consts::PI;
use nalgebra::{Matrix2, Vector2};

/// A 2-vector of `f64`: body velocity `nu = (v, w)`, wheel torques `tau = (tau_r, tau_l)`,
/// accelerations. Which one is meant is said by the field's name and doc.
pub type Vec2 = Vector2<f64>;

/// A 2x2 matrix of `f64`: the input matrix `E` of eq 11 and its inverse.
pub type Mat2 = Matrix2<f64>;

/// Planar pose `q = (x, y, phi)` of eq 2: position of the wheel-axle centre (m) and heading
/// (rad, not wrapped: it is the integral of `w`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct Pose {
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Heading `phi` (rad).
    pub phi: f64,
}

impl Pose {
    /// The pose at `(x, y)` with heading `phi`.
    pub const fn new(x: f64, y: f64, phi: f64) -> Self {
        Self { x, y, phi }
    }
}

/// Posture tracking error `q_e = (e1, e2, e3)` of eq 5, in the robot's body frame:
/// `e1` along the heading, `e2` lateral (m), `e3 = wrap(phi_r - phi)` (rad, in (-pi, pi]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct PoseError {
    /// Along the robot's heading (m).
    pub e1: f64,
    /// Lateral, to the robot's left (m).
    pub e2: f64,
    /// Heading error `wrap(phi_r - phi)` (rad).
    pub e3: f64,
}

impl PoseError {
    /// Eq 5: `e1 = cos(phi) dx + sin(phi) dy`, `e2 = -sin(phi) dx + cos(phi) dy`, with
    /// `(dx, dy) = (x_r - x, y_r - y)`, and `e3 = wrap(phi_r - phi)`.
    #[inline]
    pub fn between(reference: &Pose, actual: &Pose) -> Self {
        let dx = reference.x - actual.x;
        let dy = reference.y - actual.y;
        let (s, c) = math::sin_cos(actual.phi);
        Self {
            e1: c * dx + s * dy,
            e2: -s * dx + c * dy,
            e3: wrap_angle(reference.phi - actual.phi),
        }
    }

    /// Position error `sqrt(e1^2 + e2^2)` (m), the distance to the reference point.
    #[inline]
    pub fn position(&self) -> f64 {
        math::hypot(self.e1, self.e2)
    }
}

/// Wraps an angle into `(-pi, pi]`. Angles already in range are returned unchanged, bit for bit.
#[inline]
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let w = a - 2.0 * PI * math::ceil((a - PI) / (2.0 * PI));
    // Rounding can land a hair outside the interval; fold it back.
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// The reference robot at one instant (eq 4).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefSample {
    /// `q_r = (x_r, y_r, phi_r)`, with `phi_r` in (-pi, pi].
    pub pose: Pose,
    /// `nu_r = (v_r, w_r)` (m/s, rad/s).
    pub nu: Vec2,
    /// `nu_r' = (v_r', w_r')` (m/s^2, rad/s^2), needed by the dynamic laws through `nu_c'`.
    pub nu_dot: Vec2,
}

/// A plane curve `p(t) = (x_r(t), y_r(t))` and its first three time derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    /// `p(t)` (m).
    pub p: [f64; 2],
    /// `p'(t)` (m/s).
    pub d1: [f64; 2],
    /// `p''(t)` (m/s^2).
    pub d2: [f64; 2],
    /// `p'''(t)` (m/s^3).
    pub d3: [f64; 2],
}

impl RefSample {
    /// The reference robot that follows a curve point, eq 4 and its derivatives:
    /// `v_r = |p'|`, `phi_r = atan2(y_r', x_r')`, and with `c = x' y'' - y' x''`,
    /// `w_r = c / v^2`, `v_r' = (x' x'' + y' y'') / v`,
    /// `w_r' = (x' y''' - y' x''') / v^2 - 2 c (x' x'' + y' y'') / v^4`.
    ///
    /// The curve must be regular (`|p'| > 0`).
    #[inline]
    pub fn from_curve(c: &CurvePoint) -> Self {
        let [xd, yd] = c.d1;
        let [xdd, ydd] = c.d2;
        let [xddd, yddd] = c.d3;
        let v2 = xd * xd + yd * yd;
        let v = math::sqrt(v2);
        let cross = xd * ydd - yd * xdd;
        let dot = xd * xdd + yd * ydd;
        Self {
            pose: Pose::new(c.p[0], c.p[1], math::atan2(yd, xd)),
            nu: Vec2::new(v, cross / v2),
            nu_dot: Vec2::new(
                dot / v,
                (xd * yddd - yd * xddd) / v2 - 2.0 * cross * dot / (v2 * v2),
            ),
        }
    }
}

/// A velocity command and its time derivative, the kinematic law's output.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VelocityCommand {
    /// `nu_c = (v_c, w_c)` (m/s, rad/s).
    pub nu_c: Vec2,
    /// `nu_c' = (v_c', w_c')` (m/s^2, rad/s^2).
    pub nu_c_dot: Vec2,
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
                (turns - libm::round(turns)).abs() < 1e-9,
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
        assert!((e.position() - libm::sqrt(5.0)).abs() < 1e-12);
    }
}
