//! Estimators as they run on a robot: what the sensors measured at a control sample
//! ([`Measurements`]) becomes the pose and body velocity the laws see ([`Estimate`]). Like the
//! controllers, an estimator is plain validated parameters that build a fixed-size runtime
//! value owning every state (the pose, its covariance); a step neither allocates nor locks.

mod ekf;
mod history;
mod odometry;
mod perfect;

pub use ekf::{Ekf, EkfEstimator, STATES};
pub use history::HISTORY;
pub use odometry::{Odometry, OdometryEstimator};
pub use perfect::{Perfect, PerfectEstimator};

use crate::error::{positive, BuildError, Field};
use crate::math;
use crate::setup::NominalModel;
use crate::signal::{Pose, Vec2};

/// An absolute pose measurement (motion capture, GNSS, a map match) that arrives late.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)]
pub struct PoseFix {
    /// The measured pose `(x, y, phi)`.
    pub pose: Pose,
    /// How long before the current sample it was taken (s), its latency; >= 0.
    pub age: f64,
}

/// What the robot's sensors gave at one control sample. A field is `None` when no sensor of
/// that kind gave a new value at this sample (a pose fix comes at its own, lower rate).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Measurements {
    /// A full-state measurement `(pose, nu)` (the Gaussian sensor: true state plus noise,
    /// optionally delayed).
    pub state: Option<(Pose, Vec2)>,
    /// The wheels' angles `(theta_r, theta_l)` (rad) as the encoders read them: cumulative,
    /// quantized to `2 pi / counts_per_revolution`.
    pub wheel_angles: Option<Vec2>,
    /// The yaw rate `w` (rad/s) as the gyro reads it (noise and bias included).
    pub gyro: Option<f64>,
    /// An absolute pose fix.
    pub pose_fix: Option<PoseFix>,
}

/// What an estimator makes of the measurements: the state the laws see, and its uncertainty
/// where the estimator keeps one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Estimate {
    /// The estimated pose.
    pub pose: Pose,
    /// The estimated body velocity `(v, w)`.
    pub nu: Vec2,
    /// The covariance of the pose estimate `(x, y, phi)`, for an estimator that keeps one
    /// (the EKF); what the normalized estimation error squared (NEES) is computed with.
    pub pose_covariance: Option<[[f64; 3]; 3]>,
}

/// A running estimator: one call per control sample, with that sample's measurements.
pub trait Estimator {
    /// The estimate at sample time `t` (s) from the measurements taken at `t`.
    fn estimate(&mut self, t: f64, measured: &Measurements) -> Estimate;

    /// Forgets every state: the estimator as it was built.
    fn reset(&mut self);
}

/// The pose after moving `ds` (m) along an arc that turns the heading by `dphi` (rad),
/// exactly (a circular arc of constant curvature, Thrun et al. 2005, sec 5.3):
/// `x += ds sinc(dphi / 2) cos(phi + dphi / 2)`, likewise `y` with `sin`, `phi += dphi`.
/// The chord form `sinc` (`sin u / u`) stays exact as `dphi -> 0`, where the arc is a
/// straight segment.
#[inline]
pub fn arc(pose: &Pose, ds: f64, dphi: f64) -> Pose {
    arc_along(pose, ds, dphi, math::sin_cos(pose.phi + 0.5 * dphi))
}

/// [`arc`] with `(sin, cos)` of the mean heading `phi + dphi / 2` given.
#[inline]
fn arc_along(pose: &Pose, ds: f64, dphi: f64, (s, c): (f64, f64)) -> Pose {
    let chord = ds * sinc(0.5 * dphi);
    Pose::new(pose.x + chord * c, pose.y + chord * s, pose.phi + dphi)
}

/// `sin u / u`, by its series `1 - u^2 / 6 + u^4 / 120` below `|u| = 0.01` (where the next
/// term, `u^6 / 5040`, is under 2e-16).
#[inline]
fn sinc(u: f64) -> f64 {
    if u.abs() < 0.01 {
        let u2 = u * u;
        1.0 - u2 / 6.0 * (1.0 - u2 / 20.0)
    } else {
        math::sin_cos(u).0 / u
    }
}

/// The wheels' geometry for dead reckoning: the nominal wheel radius `r` and half-track `b`
/// (m) that turn wheel-angle increments into the arc the robot drove:
/// `ds = r (d theta_r + d theta_l) / 2`, `dphi = r (d theta_r - d theta_l) / (2 b)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// Wheel radius `r` (m), > 0.
    pub wheel_radius: f64,
    /// Half-track `b` (m): half the wheel separation, > 0.
    pub half_track: f64,
}

impl Geometry {
    /// The geometry of a nominal model.
    pub fn of(nominal: &NominalModel) -> Self {
        Self {
            wheel_radius: nominal.wheel_radius,
            half_track: nominal.half_track,
        }
    }

    /// Checks both lengths; the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        positive(
            Field::key("wheel_radius"),
            self.wheel_radius,
            "the wheel radius r (m)",
        )?;
        positive(
            Field::key("half_track"),
            self.half_track,
            "the half-track b (m)",
        )?;
        Ok(())
    }

    /// `(ds, dphi)` (m, rad) of the wheel-angle increments `d = (d theta_r, d theta_l)`.
    #[inline]
    pub fn increment(&self, d: &Vec2) -> (f64, f64) {
        let (r, b) = (self.wheel_radius, self.half_track);
        (0.5 * r * (d[0] + d[1]), 0.5 * r * (d[0] - d[1]) / b)
    }
}

/// Refuses a control period that is not finite and positive.
fn check_period(h: f64) -> Result<(), BuildError> {
    positive(Field::key("control_period"), h, "the control period h (s)").map(|_| ())
}
