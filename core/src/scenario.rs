//! Scenario files: a whole closed-loop experiment in TOML, plug-ins named by `type` tags, and
//! the study tables that go with it.

use crate::disturbance::Disturbance;
use crate::dynamic::DynamicLaw;
use crate::error::ConfigError;
use crate::kinematic::KinematicLaw;
use crate::metrics::Window;
use crate::montecarlo::MonteCarlo;
use crate::plant::{Initial, Plant};
use crate::reference::Reference;
use crate::sim::{self, Observer, RunError, RunInfo, SimSettings, Simulator};
use serde::{Deserialize, Serialize};
use std::path::Path;
use thiserror::Error;
use wmr_controllers::{DynamicController, KinematicController, Setup};

/// One experiment: plant (nominal and actual parameters), reference, the two laws,
/// disturbances, initial state, time stepping and metric windows; and the uncertainty set
/// of a Monte Carlo study on it (plain data, ignored by a single run).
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
    /// The uncertainty set of `wmr montecarlo`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub montecarlo: Option<MonteCarlo>,
}

/// Why a scenario could not be loaded.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("cannot read {origin}: {source}")]
    Io {
        origin: String,
        #[source]
        source: std::io::Error,
    },
    /// Malformed TOML, a missing or unknown field, a wrong type or an unknown `type` tag; the
    /// message carries the line and column.
    #[error("{origin}: {}", .source.to_string().trim_end())]
    Parse {
        origin: String,
        #[source]
        source: toml::de::Error,
    },
    /// Well-formed but refused by validation; names the field.
    #[error("{origin}: {error}")]
    Invalid {
        origin: String,
        #[source]
        error: ConfigError,
    },
}

/// The two running controllers of a scenario, as its laws build them.
pub struct Controllers {
    pub kinematic: Box<dyn KinematicController>,
    pub dynamic: Box<dyn DynamicController>,
}

impl Scenario {
    /// Parses and validates a scenario; `origin` (a file name) prefixes every error.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|source| ScenarioError::Parse {
            origin: origin.to_string(),
            source,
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

    /// What the laws' controllers are built for.
    pub fn setup(&self) -> Setup {
        sim::setup(&*self.plant, &self.sim)
    }

    /// Builds both controllers in their initial state; the error names the field.
    pub fn controllers(&self) -> Result<Controllers, ConfigError> {
        let setup = self.setup();
        Ok(Controllers {
            kinematic: self
                .kinematic
                .build(&setup)
                .map_err(|e| e.within("kinematic"))?,
            dynamic: self
                .dynamic
                .build(&setup)
                .map_err(|e| e.within("dynamic"))?,
        })
    }

    /// Checks every part, as a run would before its first step; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        sim::check(
            &self.sim,
            &*self.plant,
            &*self.reference,
            &self.disturbances,
        )?;
        self.initial.validate().map_err(|e| e.within("initial"))?;
        for (i, w) in self.windows.iter().enumerate() {
            w.validate(self.sim.t_end)
                .map_err(|e| e.within(&format!("windows[{i}]")))?;
        }
        if let Some(mc) = &self.montecarlo {
            mc.validate(self.sim.t_end, &*self.plant, &self.disturbances)
                .map_err(|e| e.within("montecarlo"))?;
        }
        self.controllers().map(|_| ())
    }

    /// Runs the scenario with freshly built controllers, feeding `observer`. The scenario
    /// itself is not changed, so runs repeat.
    pub fn run<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<RunInfo, RunError> {
        let mut c = self.controllers()?;
        self.run_with(&mut *c.kinematic, &mut *c.dynamic, observer)
    }

    /// Runs the scenario's plant, reference and disturbances with the given controllers
    /// (built by the caller for [`Scenario::setup`]), feeding `observer`.
    pub fn run_with<K, D, O>(
        &self,
        kinematic: &mut K,
        dynamic: &mut D,
        observer: &mut O,
    ) -> Result<RunInfo, RunError>
    where
        K: KinematicController + ?Sized,
        D: DynamicController + ?Sized,
        O: Observer + ?Sized,
    {
        Simulator {
            plant: &*self.plant,
            reference: &*self.reference,
            kinematic,
            dynamic,
            disturbances: &self.disturbances,
        }
        .run(&self.sim, &self.initial.state(), observer)
    }
}
