//! Estimators as they run on a robot: what the sensors measured at a control sample
//! ([`Measurements`]) becomes the pose and body velocity the laws see ([`Estimate`]). Like the
//! controllers, an estimator is plain validated parameters that build a fixed-size runtime
//! value owning every state (the pose, its covariance); a step neither allocates nor locks.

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
