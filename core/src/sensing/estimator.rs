//! Estimators as plug-ins: the configuration in a scenario's `[estimator]` section, which
//! builds the running [`Estimator`] of `wmr-controllers`.

use super::SensorKind;
use crate::error::ConfigError;
use dyn_clone::DynClone;
use std::fmt::Debug;
use wmr_controllers::{Estimator, NominalModel};

/// What an estimator is built for: the control period, the plant's nominal geometry and
/// the state the run starts from (what the estimator is initialised with).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorSetup {
    /// Control period `h` (s).
    pub control_period: f64,
    /// The plant's nominal model (wheel radius, half-track), if it has one.
    pub nominal: Option<NominalModel>,
    /// The initial pose `(x, y, phi)` and body velocity `(v, w)`.
    pub initial: crate::plant::PlantState,
}

/// An estimator's configuration: plain, serializable, validated data named in a scenario's
/// `[estimator]` section by its `type` tag.
#[typetag::serde(tag = "type")]
pub trait EstimatorSpec: DynClone + Debug + Send + Sync {
    /// The measurements it needs; a scenario whose sensors lack one is refused at load.
    fn needs(&self) -> &'static [SensorKind];

    /// Checks every parameter (the error names the field) and returns the estimator in its
    /// initial state.
    fn build(&self, setup: &EstimatorSetup) -> Result<Box<dyn Estimator + Send>, ConfigError>;
}

dyn_clone::clone_trait_object!(EstimatorSpec);
