//! # wmr-sensing
//!
//! What the robot measures and what it makes of it, as scenario-file plug-ins of `wmr-core`'s
//! [`Sensor`] and [`EstimatorSpec`] traits. Sensors (`[[sensors]]`, each writes its field of
//! [`Measurements`] at every control sample, or at its own lower rate):
//! - [`Gaussian`] (`gaussian`): the true state plus seeded Gaussian noise, optionally delayed
//!   (the `[sim.sensor]` model as a plug-in, the same draws for the same seed);
//! - [`Encoders`] (`encoders`): the wheels' angles quantized to whole counts;
//! - [`Gyro`] (`gyro`): the yaw rate with white noise and a random-walk bias;
//! - [`PoseFixes`] (`pose_fix`): the absolute pose at a lower rate, late and noisy.
//!
//! Estimators (`[estimator]`, the runtime of `wmr-controllers`' [`wmr_controllers::estimate`]
//! behind [`Spec`]): `perfect`, `odometry` and `ekf`. See docs/model.md, "Sensing and
//! estimation".

#![warn(missing_docs)]

mod encoders;
mod estimators;
mod gaussian;
mod gyro;
mod pose_fix;

pub use encoders::{quantize, Encoders};
pub use estimators::Spec;
pub use gaussian::Gaussian;
pub use gyro::Gyro;
pub use pose_fix::PoseFixes;
pub use wmr_core::sensing::{
    EstimatorSetup, EstimatorSpec, Measurements, Sensor, SensorKind, SensorRun, Truth,
};
