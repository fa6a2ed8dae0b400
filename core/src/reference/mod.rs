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
use dyn_clone::DynClone;
use std::fmt::Debug;
pub use wmr_controllers::{CurvePoint, RefSample};

/// A reference trajectory: the state of the reference robot at any time `t >= 0`, in closed
/// form. Named in scenario files by its `type` tag.
///
/// Only [`Reference::sample`] is required. Implementors register with
/// `#[typetag::serde(name = "...")]` and [`register_plugin!`](crate::register_plugin), like
/// the laws (see [`crate::DynamicLaw`]).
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
        Err(ConfigError::at(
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
            let phid = wmr_controllers::wrap_angle(b.pose.phi - a.pose.phi) / (2.0 * h);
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
