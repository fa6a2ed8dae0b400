//! Sensing as plug-ins: the sensors of a scenario's `[[sensors]]` tables measure the true
//! state at each control sample into one [`Measurements`] value, and the `[estimator]` turns
//! it into the pose and velocity the laws see ([`EstimatorSpec`], [`Estimator`]).
//!
//! Without either section a run is as before: the laws see the `[sim.sensor]` measurement
//! ([`crate::sensor::GaussianSensor`]), exact and immediate unless configured.

mod estimator;
mod run;

pub use estimator::{EstimatorSetup, EstimatorSpec};
pub use run::{truth, Sensing, SensingRun, WithWheelAngles};
pub use wmr_controllers::{Estimate, Estimator, Measurements, PoseFix};

use crate::error::ConfigError;
use crate::plant::UncertainParameters;
use dyn_clone::DynClone;
use std::fmt::Debug;
use wmr_controllers::{Pose, Vec2};

/// What a sensor measures, for an estimator's [`EstimatorSpec::needs`] and the load-time
/// check that the scenario has it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorKind {
    /// The full state `(pose, nu)` ([`Measurements::state`]).
    State,
    /// The wheels' angles ([`Measurements::wheel_angles`]).
    WheelAngles,
    /// The yaw rate ([`Measurements::gyro`]).
    Gyro,
    /// Absolute pose fixes ([`Measurements::pose_fix`]).
    PoseFix,
}

impl SensorKind {
    /// The `type` tag of the built-in sensor of this kind; Monte Carlo names a sensor's
    /// parameters `sensors.<tag>.<name>`.
    pub fn tag(self) -> &'static str {
        match self {
            SensorKind::State => "gaussian",
            SensorKind::WheelAngles => "encoders",
            SensorKind::Gyro => "gyro",
            SensorKind::PoseFix => "pose_fix",
        }
    }

    /// The name a message gives it, with the sensor `type` that provides it.
    pub fn describe(self) -> &'static str {
        match self {
            SensorKind::State => "a full-state measurement (a `gaussian` sensor)",
            SensorKind::WheelAngles => "wheel angles (an `encoders` sensor)",
            SensorKind::Gyro => "a yaw rate (a `gyro` sensor)",
            SensorKind::PoseFix => "pose fixes (a `pose_fix` sensor)",
        }
    }
}

/// The truth a sensor measures at one control sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Truth {
    /// The sample's index, from 0.
    pub k: u64,
    /// Its time (s).
    pub t: f64,
    /// The true pose.
    pub pose: Pose,
    /// The true body velocity `(v, w)`.
    pub nu: Vec2,
    /// The wheels' true cumulative angles `(theta_r, theta_l)` (rad), integrated with the
    /// plant when a sensor [`Sensor::needs_wheels`]; zero otherwise.
    pub wheel_angles: Vec2,
    /// The wheels' true angular speeds (rad/s) when a sensor needs wheels; zero otherwise.
    pub wheel_speeds: Vec2,
}

/// A sensor's configuration: plain, serializable, validated data named in a scenario's
/// `[[sensors]]` table by its `type` tag. It starts the running [`SensorRun`] that owns the
/// noise generator and any buffer, allocated once.
#[typetag::serde(tag = "type")]
pub trait Sensor: DynClone + Debug + Send + Sync {
    /// What it measures.
    fn kind(&self) -> SensorKind;

    /// Whether it reads the wheels (the simulator then integrates their angles and refuses a
    /// plant without wheels).
    fn needs_wheels(&self) -> bool {
        false
    }

    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError>;

    /// Checks that it can run at control period `h` (s) (a rate that must divide the control
    /// rate, a latency in whole periods); the error names the field and the fix. Called once
    /// at load, before [`Sensor::start`].
    fn check_period(&self, h: f64) -> Result<(), ConfigError> {
        let _ = h;
        Ok(())
    }

    /// The running sensor for control period `h` (s), its noise seeded by its own seed.
    fn start(&self, h: f64) -> Box<dyn SensorRun>;

    /// Sets the seed of its noise: each run of a Monte Carlo study gives every sensor its own.
    fn reseed(&mut self, seed: u64);

    /// Opt-in capability for uncertainty studies: the parameters (noise levels, biases...) a
    /// Monte Carlo study may scale, named `sensors.<kind tag>.<name>` in
    /// `[montecarlo.parameters]`. `None` by default.
    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        None
    }
}

dyn_clone::clone_trait_object!(Sensor);

/// A running sensor: at each control sample it writes its measurement, if it gives one at
/// this sample, into `out`. Must not allocate.
pub trait SensorRun: Send {
    /// Measures `truth` into `out`.
    fn measure(&mut self, truth: &Truth, out: &mut Measurements);
}

/// The normalized estimation error squared of a pose estimate (Bar-Shalom et al. 2001,
/// section 5.4): `e^T P^-1 e` with `e = (x_hat - x, y_hat - y, wrap(phi_hat - phi))` and `P`
/// the estimate's pose covariance. `None` for an estimate without a covariance, or one that
/// is not positive definite.
pub fn nees(estimate: &Estimate, truth: &Pose) -> Option<f64> {
    let p = estimate.pose_covariance?;
    let p = nalgebra::Matrix3::from_fn(|i, j| p[i][j]);
    let e = nalgebra::Vector3::new(
        estimate.pose.x - truth.x,
        estimate.pose.y - truth.y,
        wmr_controllers::wrap_angle(estimate.pose.phi - truth.phi),
    );
    let chol = p.cholesky()?;
    Some(e.dot(&chol.solve(&e)))
}
