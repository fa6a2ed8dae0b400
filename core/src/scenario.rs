//! Scenario files: a whole closed-loop experiment in TOML, plug-ins named by `type` tags.

use crate::disturbance::Disturbance;
use crate::dynamic::DynamicLaw;
use crate::error::ConfigError;
use crate::kinematic::KinematicLaw;
use crate::metrics::Window;
use crate::montecarlo::MonteCarlo;
use crate::plant::{Initial, Plant};
use crate::reference::Reference;
use crate::sim::{Observer, RunError, RunInfo, SimSettings, Simulator};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;

/// One experiment: plant (nominal and actual parameters), reference, the two laws,
/// disturbances, initial state, time stepping and metric windows.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub sim: SimSettings,
    #[serde(default)]
    pub initial: Initial,
    pub plant: Box<dyn Plant>,
    pub reference: Box<dyn Reference>,
    pub kinematic: Box<dyn KinematicLaw>,
    pub dynamic: Box<dyn DynamicLaw>,
    #[serde(default)]
    pub disturbances: Vec<Box<dyn Disturbance>>,
    #[serde(default)]
    pub windows: Vec<Window>,
    /// The uncertainty set of `wmr montecarlo`; ignored by a single run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub montecarlo: Option<MonteCarlo>,
}

/// Why a scenario could not be loaded.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("cannot read {origin}: {source}")]
    Io {
        origin: String,
        source: std::io::Error,
    },
    /// Malformed TOML, a missing or unknown field, a wrong type or an unknown `type` tag; the
    /// message carries the line and column.
    #[error("{origin}: {message}")]
    Parse { origin: String, message: String },
    /// Well-formed but refused by validation; names the field.
    #[error("{origin}: {error}")]
    Invalid { origin: String, error: ConfigError },
}

impl Scenario {
    /// Parses and validates a scenario; `origin` (a file name) prefixes every error.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            origin: origin.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        s.validate().map_err(|error| ScenarioError::Invalid {
            origin: origin.to_string(),
            error,
        })?;
        Ok(s)
    }

    /// Reads, parses and validates a scenario file.
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let origin = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            origin: origin.clone(),
            source,
        })?;
        Self::from_toml(&text, &origin)
    }

    /// The scenario as TOML that [`Scenario::from_toml`] reads back to the same scenario.
    pub fn to_toml(&self) -> String {
        toml::to_string(self)
            .expect("a scenario always serializes: every field is a plain value or table")
    }

    /// Checks every part, as a run would before its first step; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.sim.validate().map_err(|e| e.within("sim"))?;
        self.initial.validate().map_err(|e| e.within("initial"))?;
        for (i, w) in self.windows.iter().enumerate() {
            w.validate(self.sim.t_end)
                .map_err(|e| e.within(&format!("windows[{i}]")))?;
        }
        if let Some(mc) = &self.montecarlo {
            mc.validate(self).map_err(|e| e.within("montecarlo"))?;
        }
        let (mut k, mut d) = (self.kinematic.clone(), self.dynamic.clone());
        self.simulator(&mut k, &mut d)
            .prepare(&self.sim)
            .map(|_| ())
    }

    /// Runs the scenario, feeding `observer`. The scenario itself is not changed: the laws run
    /// on fresh copies, so runs are repeatable.
    pub fn run<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<RunInfo, RunError> {
        let (mut k, mut d) = (self.kinematic.clone(), self.dynamic.clone());
        self.simulator(&mut k, &mut d)
            .run(&self.sim, &self.initial.state(), observer)
    }

    fn simulator<'a>(
        &'a self,
        kinematic: &'a mut Box<dyn KinematicLaw>,
        dynamic: &'a mut Box<dyn DynamicLaw>,
    ) -> Simulator<'a, dyn Plant, dyn Reference, dyn KinematicLaw, dyn DynamicLaw> {
        Simulator {
            plant: &*self.plant,
            reference: &*self.reference,
            kinematic: &mut **kinematic,
            dynamic: &mut **dynamic,
            disturbances: &self.disturbances,
        }
    }
}
