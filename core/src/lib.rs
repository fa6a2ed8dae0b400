#![warn(missing_docs)]
//! # wmr-core
//!
//! The plug-in simulation core of `wmr`: the plug-in traits [`Plant`], [`Reference`],
//! [`Disturbance`] and the law configurations [`KinematicLaw`], [`DynamicLaw`] (which build
//! the running controllers of `wmr-controllers`); the [`cascade`] a scenario's two laws build
//! (one monomorphized controller for known pairs); the sampled-control [`Simulator`] (see
//! `docs/model.md`); the observers [`Trace`] and [`Metrics`]; [`Scenario`] files that name
//! plug-ins by their `type` tag; Monte Carlo specifications and the [`catalog`] of plug-ins.
//!
//! Equation numbers refer to Koubaa, Boukattaya, Dammak, "Adaptive Sliding-Mode Dynamic
//! Control for Path Tracking of Nonholonomic Wheeled Mobile Robot", JASE 9-2 (2015).

pub mod actuator;
pub mod cascade;
pub mod catalog;
pub mod command_path;
pub mod disturbance;
mod draw;
pub mod dynamic;
pub mod error;
pub mod exact;
pub mod kinematic;
pub mod locate;
pub mod metrics;
pub mod montecarlo;
pub mod plant;
#[cfg(feature = "proptest")]
pub mod proptest;
pub mod reference;
mod register;
pub mod scenario;
pub mod schedule;
pub mod sensing;
pub mod sensor;
pub mod sim;
pub mod trace;
pub mod tunable;
#[allow(missing_docs)] // the tuning schema, which moves to wmr-tuner (issue 20)
pub mod tune;
pub mod uncertain;
pub mod unsigned;

pub use actuator::Actuator;
pub use cascade::{Cascade, CascadeController, CascadeOutput};
pub use command_path::CommandPath;
pub use disturbance::{Disturbance, Harmonic, Level, Perturbation, Variable, Variation};
pub use draw::Draw;
pub use dynamic::DynamicLaw;
pub use error::{ConfigError, SimError};
pub use kinematic::KinematicLaw;
pub use metrics::{ErrorStats, EstimationStats, Metrics, SignalStats, Window, WindowMetrics};
pub use montecarlo::{Drawn, MonteCarlo, Spread};
pub use plant::{Initial, Plant, PlantState, UncertainParameters, MAX_INTERNAL, MAX_OUTPUTS};
pub use reference::Reference;
pub use scenario::{Scenario, ScenarioError};
pub use schedule::Schedule;
pub use sensing::{EstimatorSpec, Sensor, SensorKind};
pub use sensor::GaussianSensor;
pub use sim::{Observer, RunError, RunInfo, Sample, SimSettings, Simulator};
pub use trace::Trace;
pub use tune::{Aggregate, Constraint, Metric, Objective, Parameter, Scale, Tune, Validation};
pub use wmr_controllers::{
    wrap_angle, Build, BuildError, Channels, CurvePoint, DynamicController, DynamicInput,
    DynamicOutput, InputKind, KinematicController, KinematicInput, KinematicOutput, Mat2,
    NominalModel, Pose, PoseError, RefSample, Setup, Vec2, VelocityCommand, MAX_CHANNELS,
};

#[doc(hidden)]
pub use inventory;
#[doc(hidden)]
pub use toml;
