//! The plain C structs of an estimator: what it is built for ([`WmrEstimatorSetup`]), its
//! parameters ([`WmrOdometryParams`], [`WmrEkfParams`]), what it reads at a sample
//! ([`WmrMeasurements`]) and what it answers ([`WmrEstimate`]), with their conversions to the
//! estimator runtime of `wmr-controllers` (`controllers/src/estimate/`).

use crate::codes::*;
use crate::io::WmrPose;
use crate::step::Flat;
use wmr_controllers::error::in_range;
use wmr_controllers::{
    BuildError, Ekf, Estimate, Field, Geometry, Measurements, Odometry, Pose, PoseFix, Vec2,
};

/// What an estimator is built for: the control period (one step per period), the robot's
/// NOMINAL wheel radius and half-track (which turn wheel angles into motion), and the state it
/// starts from. Each value is checked at creation (error `WMR_ERROR_PARAMETER`, field
/// `setup.<name>`), with the ranges of `WmrSetup`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrEstimatorSetup {
    /// Control period `h` (s), in [`WMR_CONTROL_PERIOD_MIN`, `WMR_CONTROL_PERIOD_MAX`].
    pub control_period: f64,
    /// Nominal wheel radius `r` (m), in [`WMR_LENGTH_MIN`, `WMR_LENGTH_MAX`].
    pub wheel_radius: f64,
    /// Nominal half-track `b` (m, HALF the wheel separation), in [`WMR_LENGTH_MIN`,
    /// `WMR_LENGTH_MAX`].
    pub half_track: f64,
    /// The initial pose: `x`, `y` within `WMR_MAX_INPUT` (m), `phi` within `WMR_MAX_ANGLE`.
    pub pose: WmrPose,
    /// The initial body velocity `(v, w)` (m/s, rad/s), each within `WMR_MAX_INPUT`.
    pub nu: [f64; 2],
}

/// The setup's control period, geometry, pose and velocity, checked (fields `setup.<name>`).
pub(crate) fn checked(s: &WmrEstimatorSetup) -> Result<(f64, Geometry, Pose, Vec2), BuildError> {
    let at = |key| Field::key(key).within("setup");
    in_range(
        at("control_period"),
        s.control_period,
        "the control period (s)",
        WMR_CONTROL_PERIOD_MIN,
        WMR_CONTROL_PERIOD_MAX,
    )?;
    for (key, value, what) in [
        (
            "wheel_radius",
            s.wheel_radius,
            "the nominal wheel radius r (m)",
        ),
        ("half_track", s.half_track, "the nominal half-track b (m)"),
    ] {
        in_range(at(key), value, what, WMR_LENGTH_MIN, WMR_LENGTH_MAX)?;
    }
    let (m, a) = (WMR_MAX_INPUT, WMR_MAX_ANGLE);
    let pose = |key| Field::key(key).within("pose").within("setup");
    in_range(pose("x"), s.pose.x, "the initial x (m)", -m, m)?;
    in_range(pose("y"), s.pose.y, "the initial y (m)", -m, m)?;
    in_range(pose("phi"), s.pose.phi, "the initial heading (rad)", -a, a)?;
    for i in 0..2 {
        let field = Field::element("nu", i).within("setup");
        in_range(field, s.nu[i], "the initial body velocity", -m, m)?;
    }
    let geometry = Geometry {
        wheel_radius: s.wheel_radius,
        half_track: s.half_track,
    };
    let p = Pose::new(s.pose.x, s.pose.y, s.pose.phi);
    Ok((s.control_period, geometry, p, Vec2::new(s.nu[0], s.nu[1])))
}

/// Parameters of dead reckoning (`odometry`): the pose integrated along exact circular arcs
/// from the encoders' increments, the heading from the gyro with `use_gyro`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrOdometryParams {
    /// Non-zero: turn the heading by the gyro's yaw rate (trapezoid) instead of the wheels'
    /// difference; the measurements then need `has_gyro`.
    pub use_gyro: u32,
}

impl From<&WmrOdometryParams> for Odometry {
    fn from(p: &WmrOdometryParams) -> Self {
        Odometry {
            use_gyro: p.use_gyro != 0,
        }
    }
}

impl From<Odometry> for WmrOdometryParams {
    fn from(p: Odometry) -> Self {
        Self {
            use_gyro: u32::from(p.use_gyro),
        }
    }
}

/// Parameters of the EKF (`ekf`) over `(x, y, phi, v, w, b_g, s_o, psi_o)`, fusing encoders,
/// gyro and late pose fixes (docs/model.md, "Sensing and estimation"). Every value is also at
/// most `WMR_MAX_INPUT`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrEkfParams {
    /// Standard deviation of a wheel-angle reading's error (rad), > 0.
    pub encoder_std: f64,
    /// Standard deviation of the gyro's white noise per sample (rad/s), > 0.
    pub gyro_std: f64,
    /// The gyro bias's random walk (rad/s per sqrt(s)), >= 0.
    pub gyro_bias_walk: f64,
    /// Standard deviation of a pose fix's noise: x, y (m), phi (rad), each > 0.
    pub pose_std: [f64; 3],
    /// White-noise accelerations driving `v` (m/s^2 per sqrt(Hz)) and `w` (rad/s^2 per
    /// sqrt(Hz)), each > 0.
    pub acceleration_std: [f64; 2],
    /// Initial standard deviations of x, y (m), phi (rad), v (m/s), w (rad/s), the gyro bias
    /// (rad/s), each >= 0.
    pub initial_std: [f64; 6],
    /// Random walks of the odometer's distance (m per sqrt(s)) and turn (rad per sqrt(s)),
    /// each >= 0: wheel slip.
    pub slip_std: [f64; 2],
}

/// For the EKF's C struct, its conversions to and from `Ekf`, field by field.
macro_rules! ekf_fields {
    ($($field:ident),+) => {
        impl From<&WmrEkfParams> for Ekf {
            fn from(p: &WmrEkfParams) -> Self {
                Ekf { $($field: p.$field),+ }
            }
        }

        impl From<Ekf> for WmrEkfParams {
            fn from(p: Ekf) -> Self {
                Self { $($field: p.$field),+ }
            }
        }
    };
}

ekf_fields!(
    encoder_std,
    gyro_std,
    gyro_bias_walk,
    pose_std,
    acceleration_std,
    initial_std,
    slip_std
);

/// The EKF's parameters, checked by `Ekf::check`, then each bounded by `WMR_MAX_INPUT` (so
/// that its squares cannot overflow); the error names the field.
pub(crate) fn ekf(p: &WmrEkfParams) -> Result<Ekf, BuildError> {
    let ekf = Ekf::from(p);
    ekf.check()?;
    let (what, m) = ("a noise parameter", WMR_MAX_INPUT);
    in_range(Field::key("encoder_std"), p.encoder_std, what, 0.0, m)?;
    in_range(Field::key("gyro_std"), p.gyro_std, what, 0.0, m)?;
    in_range(Field::key("gyro_bias_walk"), p.gyro_bias_walk, what, 0.0, m)?;
    for (name, values) in [
        ("pose_std", &p.pose_std[..]),
        ("acceleration_std", &p.acceleration_std),
        ("initial_std", &p.initial_std),
        ("slip_std", &p.slip_std),
    ] {
        for (i, v) in values.iter().enumerate() {
            in_range(Field::element(name, i), *v, what, 0.0, m)?;
        }
    }
    Ok(ekf)
}

/// What the sensors gave at one control sample. A `has_*` flag is non-zero when that sensor
/// gave a new value at this sample; the fields of an absent one are not read (nor checked).
/// Every number read must be finite (`WMR_ERROR_NONFINITE_INPUT`) and within `WMR_MAX_INPUT`,
/// the headings within `WMR_MAX_ANGLE`, the fix's age >= 0 (`WMR_ERROR_INPUT_RANGE`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrMeasurements {
    /// Non-zero: `state_pose` and `state_nu` hold a full-state measurement.
    pub has_state: u32,
    /// The measured pose of a full-state sensor.
    pub state_pose: WmrPose,
    /// The measured body velocity `(v, w)` of a full-state sensor (m/s, rad/s).
    pub state_nu: [f64; 2],
    /// Non-zero: `wheel_angles` holds the encoders' reading.
    pub has_wheel_angles: u32,
    /// The wheels' cumulative angles `(theta_r, theta_l)` (rad), as the encoders read them.
    pub wheel_angles: [f64; 2],
    /// Non-zero: `gyro` holds the gyro's reading.
    pub has_gyro: u32,
    /// The yaw rate the gyro reads (rad/s).
    pub gyro: f64,
    /// Non-zero: `pose_fix` and `pose_fix_age` hold an absolute pose fix.
    pub has_pose_fix: u32,
    /// The measured absolute pose.
    pub pose_fix: WmrPose,
    /// How long before this sample the fix was taken (s), >= 0.
    pub pose_fix_age: f64,
}

impl WmrMeasurements {
    /// The measurements as the estimator runtime reads them.
    #[inline]
    pub(crate) fn runtime(&self) -> Measurements {
        let pose = |p: &WmrPose| Pose::new(p.x, p.y, p.phi);
        let v = |a: [f64; 2]| Vec2::new(a[0], a[1]);
        Measurements {
            state: (self.has_state != 0).then(|| (pose(&self.state_pose), v(self.state_nu))),
            wheel_angles: (self.has_wheel_angles != 0).then(|| v(self.wheel_angles)),
            gyro: (self.has_gyro != 0).then_some(self.gyro),
            pose_fix: (self.has_pose_fix != 0).then(|| PoseFix {
                pose: pose(&self.pose_fix),
                age: self.pose_fix_age,
            }),
        }
    }
}

/// A step's time and measurements as numbers: those of an absent sensor read as 0 (not
/// checked), the first being `t`.
pub(crate) struct StepInput<'a> {
    pub(crate) t: f64,
    pub(crate) measured: &'a WmrMeasurements,
}

impl Flat<13> for StepInput<'_> {
    #[rustfmt::skip]
    const PATHS: [&'static str; 13] = [
        "t", "measurements.state_pose.x", "measurements.state_pose.y",
        "measurements.state_pose.phi", "measurements.state_nu[0]", "measurements.state_nu[1]",
        "measurements.wheel_angles[0]", "measurements.wheel_angles[1]", "measurements.gyro",
        "measurements.pose_fix.x", "measurements.pose_fix.y", "measurements.pose_fix.phi",
        "measurements.pose_fix_age",
    ];
    const ANGLES: &'static [usize] = &[3, 11];
    #[inline]
    fn values(&self) -> [f64; 13] {
        let m = self.measured;
        let on = |flag: u32, x: f64| if flag != 0 { x } else { 0.0 };
        let (s, w, g, f) = (m.has_state, m.has_wheel_angles, m.has_gyro, m.has_pose_fix);
        [
            self.t,
            on(s, m.state_pose.x),
            on(s, m.state_pose.y),
            on(s, m.state_pose.phi),
            on(s, m.state_nu[0]),
            on(s, m.state_nu[1]),
            on(w, m.wheel_angles[0]),
            on(w, m.wheel_angles[1]),
            on(g, m.gyro),
            on(f, m.pose_fix.x),
            on(f, m.pose_fix.y),
            on(f, m.pose_fix.phi),
            on(f, m.pose_fix_age),
        ]
    }
}

/// What an estimator answers at one sample: the state the laws see, and the pose's
/// uncertainty where the estimator keeps one.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrEstimate {
    /// The estimated pose.
    pub pose: WmrPose,
    /// The estimated body velocity `(v, w)` (m/s, rad/s).
    pub nu: [f64; 2],
    /// Non-zero when `pose_covariance` holds the estimate's covariance (the EKF); zero (and
    /// the matrix zero) for an estimator that keeps none.
    pub has_covariance: u32,
    /// The covariance of the pose estimate `(x, y, phi)`, row by row (m^2, m rad, rad^2).
    pub pose_covariance: [[f64; 3]; 3],
}

impl From<&Estimate> for WmrEstimate {
    #[inline]
    fn from(e: &Estimate) -> Self {
        Self {
            pose: WmrPose {
                x: e.pose.x,
                y: e.pose.y,
                phi: e.pose.phi,
            },
            nu: [e.nu[0], e.nu[1]],
            has_covariance: u32::from(e.pose_covariance.is_some()),
            pose_covariance: e.pose_covariance.unwrap_or_default(),
        }
    }
}

impl Flat<14> for WmrEstimate {
    #[rustfmt::skip]
    const PATHS: [&'static str; 14] = [
        "estimate.pose.x", "estimate.pose.y", "estimate.pose.phi",
        "estimate.nu[0]", "estimate.nu[1]",
        "estimate.pose_covariance[0][0]", "estimate.pose_covariance[0][1]",
        "estimate.pose_covariance[0][2]", "estimate.pose_covariance[1][0]",
        "estimate.pose_covariance[1][1]", "estimate.pose_covariance[1][2]",
        "estimate.pose_covariance[2][0]", "estimate.pose_covariance[2][1]",
        "estimate.pose_covariance[2][2]",
    ];
    #[inline]
    fn values(&self) -> [f64; 14] {
        let c = &self.pose_covariance;
        [
            self.pose.x,
            self.pose.y,
            self.pose.phi,
            self.nu[0],
            self.nu[1],
            c[0][0],
            c[0][1],
            c[0][2],
            c[1][0],
            c[1][1],
            c[1][2],
            c[2][0],
            c[2][1],
            c[2][2],
        ]
    }
}
