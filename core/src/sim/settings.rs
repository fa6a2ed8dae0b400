//! A run's time stepping and stop conditions: plain, validated settings.

use crate::error::{positive, ConfigError, Field};
use crate::reference::Reference;
use crate::sensor::GaussianSensor;
use serde::{Deserialize, Serialize};

/// Time stepping and stop conditions of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Final time (s).
    pub t_end: f64,
    /// Integration step of the plant (s).
    pub dt: f64,
    /// Controller period as a whole number of integration steps (1: the paper's 1 ms).
    #[serde(default = "one")]
    pub control_every: u32,
    /// A run whose position error exceeds this (m) stops as diverged. Unset, it follows the
    /// scenario's scale: half the diagonal of the box the reference path spans over the run,
    /// and at least 1 m ([`default_divergence_bound`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_position_error: Option<f64>,
    /// What the controller measures (exact and immediate unless set).
    #[serde(default, skip_serializing_if = "GaussianSensor::is_ideal")]
    pub sensor: GaussianSensor,
}

fn one() -> u32 {
    1
}

/// The divergence bound of a run whose settings give none: half the diagonal of the bounding
/// box of the reference path over `[0, t_end]` (sampled at 1001 times), at least 1 m. On the
/// paper's 6 m sinusoid it is 3 m.
pub fn default_divergence_bound<R: Reference + ?Sized>(reference: &R, t_end: f64) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for i in 0..=1000 {
        let p = reference.sample(t_end * i as f64 / 1000.0).pose;
        for (j, v) in [p.x, p.y].into_iter().enumerate() {
            lo[j] = lo[j].min(v);
            hi[j] = hi[j].max(v);
        }
    }
    let half_diagonal = 0.5 * (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    if half_diagonal.is_finite() {
        half_diagonal.max(1.0)
    } else {
        1.0
    }
}

/// The most control samples a run may have (a 20-column trace of them is about 2.4 GB).
pub const MAX_SAMPLES: u64 = 15_000_000;

/// The most plant integration steps a run may take (about two minutes of the paper's plant).
pub const MAX_PLANT_STEPS: u64 = 1_000_000_000;

impl SimSettings {
    /// Controller period `h = control_every * dt` (s).
    pub fn control_period(&self) -> f64 {
        self.control_every as f64 * self.dt
    }

    /// Number of control periods `N`; the run has `N + 1` samples, `k = 0..N`.
    pub fn periods(&self) -> u64 {
        (self.t_end / self.control_period()).round() as u64
    }

    /// Checks the settings; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive(Field::key("t_end"), self.t_end, "the final time")?;
        positive(Field::key("dt"), self.dt, "the integration step")?;
        if let Some(bound) = self.max_position_error {
            positive(
                Field::key("max_position_error"),
                bound,
                "the divergence bound (m)",
            )?;
        }
        self.sensor.validate().map_err(|e| e.within("sensor"))?;
        if self.control_every == 0 {
            return Err(ConfigError::at(
                "control_every",
                "must be a whole number >= 1",
            ));
        }
        // Every count is checked in floating point, before any cast to an integer.
        let h = self.control_period();
        let n = self.t_end / h;
        if !(n.is_finite() && n + 1.0 <= MAX_SAMPLES as f64) {
            return Err(ConfigError::at(
                "t_end",
                format!(
                    "t_end / (control_every * dt) = {n:.3e} periods, more than the {MAX_SAMPLES} \
                     samples a run may have; shorten t_end or lengthen the control period"
                ),
            ));
        }
        let plant_steps = self.t_end / self.dt;
        if plant_steps > MAX_PLANT_STEPS as f64 {
            return Err(ConfigError::at(
                "dt",
                format!(
                    "t_end / dt = {plant_steps:.3e} plant steps, more than the {MAX_PLANT_STEPS:e} \
                     a run may take; lengthen dt or shorten t_end"
                ),
            ));
        }
        // Within a millionth of a period, whatever the run length: the last sample is t_end.
        if (n - n.round()).abs() > 1e-6 {
            return Err(ConfigError::at(
                "t_end",
                format!(
                    "t_end = {:?} is not a whole number of control periods ({h:?} s): it lies \
                     {:.3} periods past {:?}; make it a multiple of control_every * dt",
                    self.t_end,
                    n - n.floor(),
                    n.floor() * h
                ),
            ));
        }
        Ok(())
    }
}
