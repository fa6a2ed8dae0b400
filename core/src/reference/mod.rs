//! Reference trajectories (eq 4): the reference robot's pose, body velocity and its time
//! derivative at any time, all in closed form.
//!
//! Every built-in reference is a plane curve `p(t) = (x_r(t), y_r(t))` given with its first
//! three time derivatives; [`RefSample::from_curve`] turns those into the reference robot's
//! state (eq 4): `v_r = |p'|`, `phi_r = atan2(y_r', x_r')`,
//! `w_r = (x_r' y_r'' - y_r' x_r'') / v_r^2` and their derivatives.

mod circle;
mod lemniscate;
mod line;
mod sinusoid;

pub use circle::Circle;
pub use lemniscate::Lemniscate;
pub use line::Line;
pub use sinusoid::Sinusoid;

use crate::error::ConfigError;
use crate::types::{Pose, Vec2};
use dyn_clone::DynClone;
use std::fmt::Debug;

/// The reference robot at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RefSample {
    /// `q_r = (x_r, y_r, phi_r)`, with `phi_r` in (-pi, pi].
    pub pose: Pose,
    /// `nu_r = (v_r, w_r)` (m/s, rad/s).
    pub nu: Vec2,
    /// `nu_r' = (v_r', w_r')` (m/s^2, rad/s^2), needed by the dynamic laws through `nu_c'`.
    pub nu_dot: Vec2,
}

/// A plane curve and its first three time derivatives at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    pub p: [f64; 2],
    pub d1: [f64; 2],
    pub d2: [f64; 2],
    pub d3: [f64; 2],
}

impl RefSample {
    /// The reference robot that follows a curve point, eq 4 and its derivatives:
    /// with `c = x' y'' - y' x''`, `w_r = c / v^2`, `v_r' = (x' x'' + y' y'') / v`,
    /// `w_r' = (x' y''' - y' x''') / v^2 - 2 c (x' x'' + y' y'') / v^4`.
    ///
    /// The curve must be regular (`|p'| > 0`); every built-in is, which [`Reference::validate`]
    /// checks.
    pub fn from_curve(c: &CurvePoint) -> Self {
        let [xd, yd] = c.d1;
        let [xdd, ydd] = c.d2;
        let [xddd, yddd] = c.d3;
        let v2 = xd * xd + yd * yd;
        let v = v2.sqrt();
        let cross = xd * ydd - yd * xdd;
        let dot = xd * xdd + yd * ydd;
        Self {
            pose: Pose::new(c.p[0], c.p[1], yd.atan2(xd)),
            nu: Vec2::new(v, cross / v2),
            nu_dot: Vec2::new(
                dot / v,
                (xd * yddd - yd * xddd) / v2 - 2.0 * cross * dot / (v2 * v2),
            ),
        }
    }
}

/// A reference trajectory: the state of the reference robot at any time `t >= 0`, in closed
/// form. Named in scenario files by its `type` tag.
///
/// Only [`Reference::sample`] is required. Implementors register with
/// `#[typetag::serde(name = "...")]` (see the README on plug-ins).
#[typetag::serde(tag = "type")]
pub trait Reference: DynClone + Debug + Send + Sync {
    /// The reference robot at time `t` (s).
    fn sample(&self, t: f64) -> RefSample;

    /// Checks every parameter; the error names the field. Called once, before a run.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }
}

dyn_clone::clone_trait_object!(Reference);

/// Refuses a curve whose speed `|p'|` can reach zero: `phi_r` and `w_r` are undefined there.
pub(crate) fn positive_speed(field: &str, min_speed: f64) -> Result<(), ConfigError> {
    if min_speed.is_finite() && min_speed > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::new(
            field,
            format!(
                "the reference speed must stay > 0 (phi_r and w_r are undefined where it is 0), \
                 but its minimum is {min_speed}; change the parameters so the curve never stops"
            ),
        ))
    }
}

#[cfg(test)]
pub(crate) mod test_support {
    use super::*;

    /// Central finite-difference check of `phi_r`, `v_r`, `w_r` against the sample's own
    /// `nu` and `nu_dot`, and of the position against `v_r (cos phi_r, sin phi_r)`.
    pub fn check_derivatives(r: &dyn Reference, times: &[f64]) {
        let h = 1e-5;
        for &t in times {
            let s = r.sample(t);
            let (a, b) = (r.sample(t - h), r.sample(t + h));
            let d = |f: fn(&RefSample) -> f64| (f(&b) - f(&a)) / (2.0 * h);
            let xd = d(|s| s.pose.x);
            let yd = d(|s| s.pose.y);
            let phid = crate::types::wrap_angle(b.pose.phi - a.pose.phi) / (2.0 * h);
            let tol = 1e-6 * (1.0 + s.nu.norm() + s.nu_dot.norm());
            assert!((xd - s.nu[0] * s.pose.phi.cos()).abs() < tol, "x' at t={t}");
            assert!((yd - s.nu[0] * s.pose.phi.sin()).abs() < tol, "y' at t={t}");
            assert!(
                (phid - s.nu[1]).abs() < tol,
                "phi' = {phid} vs w_r = {} at t={t}",
                s.nu[1]
            );
            assert!((d(|s| s.nu[0]) - s.nu_dot[0]).abs() < tol, "v_r' at t={t}");
            assert!((d(|s| s.nu[1]) - s.nu_dot[1]).abs() < tol, "w_r' at t={t}");
        }
    }
}
