//! # wmr-core
//!
//! The plug-in simulation core of `wmr`: the traits [`Plant`], [`Reference`],
//! [`KinematicLaw`], [`DynamicLaw`], [`Disturbance`]; the sampled-control [`Simulator`] of
//! MODEL.md; the observers [`Trace`] and [`Metrics`]; and [`Scenario`] files that name
//! plug-ins by their `type` tag.
//!
//! Equation numbers refer to Koubaa, Boukattaya, Dammak, "Adaptive Sliding-Mode Dynamic
//! Control for Path Tracking of Nonholonomic Wheeled Mobile Robot", JASE 9-2 (2015).

pub mod catalog;
pub mod disturbance;
pub mod dynamic;
pub mod error;
pub mod kinematic;
pub mod metrics;
pub mod montecarlo;
pub mod plant;
#[cfg(feature = "proptest")]
pub mod proptest;
pub mod reference;
pub mod scenario;
pub mod schedule;
pub mod sensor;
pub mod sim;
pub mod trace;
pub mod types;

pub use disturbance::{Disturbance, Harmonic, Level, Perturbation};
pub use dynamic::{DynamicInput, DynamicLaw, DynamicOutput, Setup};
pub use error::{ConfigError, SimError};
pub use kinematic::{KinematicInput, KinematicLaw, KinematicOutput, VelocityCommand};
pub use metrics::{ErrorStats, Metrics, Window, WindowMetrics};
pub use montecarlo::{MonteCarlo, Spread};
pub use plant::{Initial, InputKind, NominalModel, Plant, PlantState};
pub use reference::{RefSample, Reference};
pub use scenario::{Scenario, ScenarioError};
pub use schedule::Schedule;
pub use sensor::Sensor;
pub use sim::{Observer, RunError, RunInfo, Sample, SimSettings, Simulator};
pub use trace::Trace;
pub use types::{wrap_angle, Channels, Pose, PoseError, Vec2, MAX_CHANNELS};

#[doc(hidden)]
pub use inventory;
#[doc(hidden)]
pub use toml;

register_plugin!(
    Reference,
    reference::Sinusoid,
    "the paper's sinusoid x = x0 + speed t, y = y0 + A sin(omega t + phase) (eq 4, section 4)"
);
register_plugin!(
    Reference,
    reference::Line,
    "straight line at constant speed"
);
register_plugin!(
    Reference,
    reference::Circle,
    "circle at constant speed and turn rate"
);
register_plugin!(
    Reference,
    reference::Lemniscate,
    "figure-eight (lemniscate of Gerono)"
);
register_plugin!(Disturbance, disturbance::Harmonic, "per channel bias + sin sin(omega t) + cos cos(omega t) after an onset, at acceleration (eq 19) or torque level");
