//! Scenario files: a whole closed-loop experiment in TOML, plug-ins named by `type` tags, and
//! the study tables that go with it.

use crate::cascade::{self, BoxedPair};
use crate::disturbance::Disturbance;
use crate::dynamic::DynamicLaw;
use crate::error::{printable, ConfigError};
use crate::kinematic::KinematicLaw;
use crate::locate;
use crate::metrics::{Window, MAX_WINDOWS};
use crate::montecarlo::MonteCarlo;
use crate::plant::{Initial, Plant};
use crate::reference::Reference;
use crate::sensing::{EstimatorSpec, Sensing, Sensor};
use crate::sim::{self, Observer, RunError, RunInfo, SimSettings, Simulator};
use crate::tune::Tune;
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;
use thiserror::Error;
use wmr_controllers::{CascadeController, Setup};

/// One experiment: plant (nominal and actual parameters), reference, the two laws,
/// disturbances, initial state, time stepping and metric windows; and the uncertainty set
/// of a Monte Carlo study on it (plain data, ignored by a single run).
///
/// A scenario file names each part by its `type` tag; every plug-in the program links can be
/// named (here the plant of `wmr-plants` and the laws of `wmr-laws`). The paper's ASMDC
/// scenario (docs/model.md, section 9), to 10 s, gives the README's 5-10 s RMS position error,
/// 1.383 mm, and a refused value is reported with its line and field:
///
/// ```
/// use wmr_core::{Metrics, Scenario};
/// use wmr_laws as _; // links the `backstepping` and `asmdc` plug-ins
/// use wmr_plants as _; // and `differential_drive`
///
/// let text = r#"
/// name = "asmdc-10s"
/// [sim]
/// t_end = 10.0
/// dt = 0.001
/// [plant]
/// type = "differential_drive"
/// nominal = { mass = 4.0, inertia = 3.75, wheel_radius = 0.03, half_track = 0.15 }
/// actual = { mass = 6.0, inertia = 5.0, wheel_radius = 0.03, half_track = 0.15 }
/// [reference]
/// type = "sinusoid"
/// x0 = 0.3
/// speed = 0.2
/// y0 = 0.5
/// amplitude = 0.25
/// omega = 0.6283185307179586
/// [kinematic]
/// type = "backstepping"
/// k1 = 10.0
/// k2 = 25.0
/// k3 = 10.0
/// [dynamic]
/// type = "asmdc"
/// beta = 5.0
/// eps = [0.05, 0.05]
/// rho = [50.0, 50.0]
/// gamma0 = [0.0, 0.0]
/// [[windows]]
/// name = "5-10s"
/// start = 5.0
/// end = 10.0
/// "#;
/// let scenario = Scenario::from_toml(text, "asmdc-10s.toml")?;
/// let mut metrics = Metrics::new(&scenario.windows);
/// scenario.run(&mut metrics)?;
/// let rms = metrics.window("5-10s").unwrap().position.rms;
/// assert!((rms * 1e3 - 1.383).abs() < 5e-4, "{rms}");
///
/// let refused = Scenario::from_toml(&text.replace("mass = 6.0", "mass = -6.0"), "bad.toml");
/// let message = refused.unwrap_err().to_string();
/// assert!(message.contains("`plant.actual.mass`"), "{message}");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The scenario's name (its result folder's name).
    pub name: String,
    #[serde(default)]
    /// What it shows, in a sentence (optional).
    pub description: String,
    /// Time stepping: step, end time, control period, divergence bound.
    pub sim: SimSettings,
    #[serde(default)]
    /// The robot's state at `t = 0` (0 by default, the paper's start).
    pub initial: Initial,
    /// The robot's model (`[plant]`): nominal and actual parameters.
    pub plant: Box<dyn Plant>,
    /// The trajectory to track (`[reference]`, eq 4).
    pub reference: Box<dyn Reference>,
    /// The outer, kinematic law (`[kinematic]`, eq 7).
    pub kinematic: Box<dyn KinematicLaw>,
    /// The inner, dynamic law (`[dynamic]`).
    pub dynamic: Box<dyn DynamicLaw>,
    #[serde(default)]
    /// The input disturbances (`[[disturbances]]`), added together.
    pub disturbances: Vec<Box<dyn Disturbance>>,
    /// The sensors (`[[sensors]]`) whose measurements the estimator turns into what the laws
    /// see; none by default (the laws see `[sim.sensor]`'s measurement).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sensors: Vec<Box<dyn Sensor>>,
    /// The estimator (`[estimator]`) between the sensors and the laws.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimator: Option<Box<dyn EstimatorSpec>>,
    #[serde(default)]
    /// Named time windows metrics are also reported over.
    pub windows: Vec<Window>,
    /// The uncertainty set of `wmr montecarlo`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub montecarlo: Option<MonteCarlo>,
    /// The gain-tuning problem of `wmr tune`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tune: Option<Tune>,
}

/// Why a scenario could not be loaded.
#[derive(Debug, Error)]
pub enum ScenarioError {
    #[error("cannot read {origin}: {source}")]
    /// The file could not be read.
    Io {
        /// The file's path, or what the text came from.
        origin: String,
        #[source]
        /// The reading's error.
        source: std::io::Error,
    },
    /// Malformed TOML, or a missing or unknown field or a wrong type outside the plug-in
    /// sections; the message carries the line and column.
    #[error("{origin}: {}", shorten(.source.to_string().trim_end()))]
    Parse {
        /// The file's path, or what the text came from.
        origin: String,
        #[source]
        /// The TOML parser's error.
        source: toml::de::Error,
    },
    /// A value inside a plug-in section (`[plant]`, `[dynamic.law]`, `[[disturbances]]`...)
    /// that its type refuses, an unknown `type` or none: the line and column, the full path
    /// of the field (`plant.actual.mass`) with the fix, and the line itself.
    #[error("{origin}: line {line}, column {column}: {error}\n{line:>5} | {}", shorten(.text))]
    Field {
        /// The file's path, or what the text came from.
        origin: String,
        /// The line of the refused value (from 1).
        line: usize,
        /// Its column (from 1).
        column: usize,
        /// The line of the file, as written.
        text: String,
        #[source]
        /// The refusal, naming the field.
        error: ConfigError,
    },
    /// Well-formed but refused by validation; names the field.
    #[error("{origin}: {error}")]
    Invalid {
        /// The file's path, or what the text came from.
        origin: String,
        #[source]
        /// The refusal, naming the field.
        error: ConfigError,
    },
    /// Larger than a scenario file may be.
    #[error("{origin}: larger than the {limit} bytes a scenario file may have")]
    TooLarge {
        /// The file's path, or what the text came from.
        origin: String,
        /// The largest size a scenario file may have (bytes).
        limit: u64,
    },
}

/// A parse error's text with every line cut to 200 characters (the error quotes the line of
/// the file, which may be megabytes long) and its control characters escaped (it quotes
/// what the user wrote: [`printable`]).
fn shorten(message: &str) -> String {
    message
        .lines()
        .map(|l| {
            if l.chars().count() > 200 {
                printable(&l.chars().take(200).collect::<String>()) + " [...]"
            } else {
                printable(l)
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The error of a failed parse: the field inside a plug-in section where the parser's
/// error points into one (found again by [`locate::plugin_section`], as typetag hides it),
/// else the parser's own error.
fn parse_error(text: &str, origin: &str, source: toml::de::Error) -> ScenarioError {
    let Some(found) = locate::plugin_section(text, source.span()) else {
        return ScenarioError::Parse {
            origin: origin.to_string(),
            source,
        };
    };
    let start = found.span.start.min(text.len());
    let before = &text[..start];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    ScenarioError::Field {
        origin: origin.to_string(),
        line: before.matches('\n').count() + 1,
        column: before[line_start..].chars().count() + 1,
        text: text[line_start..line_end]
            .trim_end_matches('\r')
            .to_string(),
        error: found.error,
    }
}

/// The largest scenario file read (bytes).
pub const MAX_FILE_BYTES: u64 = 4 << 20;

/// The most disturbances a scenario may have.
pub const MAX_DISTURBANCES: usize = 100;

/// The longest scenario name.
pub const MAX_NAME: usize = 64;

/// A scenario's name names its default output folder, so it must be a safe slug: 1 to 64
/// letters, digits, `-`, `_` or `.`, starting with a letter or digit.
fn check_name(name: &str) -> Result<(), ConfigError> {
    let ok = !name.is_empty()
        && name.len() <= MAX_NAME
        && name
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_alphanumeric())
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if ok {
        Ok(())
    } else {
        let shown: String = name.chars().take(MAX_NAME).collect();
        Err(ConfigError::at(
            "name",
            format!(
                "{shown:?}{} is not a safe name: use 1 to {MAX_NAME} letters, digits, `-`, `_` or \
                 `.`, starting with a letter or digit (the name becomes a folder name)",
                if name.chars().count() > MAX_NAME {
                    "..."
                } else {
                    ""
                }
            ),
        ))
    }
}

impl Scenario {
    /// Parses and validates a scenario; `origin` (a file name) prefixes every error.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let s: Scenario =
            toml::from_str(text).map_err(|source| parse_error(text, origin, source))?;
        s.validate().map_err(|error| ScenarioError::Invalid {
            origin: origin.to_string(),
            error,
        })?;
        Ok(s)
    }

    /// Reads, parses and validates a scenario file of at most [`MAX_FILE_BYTES`].
    pub fn from_file(path: &Path) -> Result<Self, ScenarioError> {
        let origin = path.display().to_string();
        let io = |source| ScenarioError::Io {
            origin: origin.clone(),
            source,
        };
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MAX_FILE_BYTES + 1).read_to_end(&mut bytes))
            .map_err(io)?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(ScenarioError::TooLarge {
                origin,
                limit: MAX_FILE_BYTES,
            });
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            io(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
            ))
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

    /// Builds the laws' cascade in its initial state, as runs do: one monomorphized
    /// controller when a registered fusion knows both laws (the built-in laws' pairs), two
    /// trait objects otherwise ([`cascade::build`]); the error names the field.
    pub fn controller(&self) -> Result<Box<dyn CascadeController>, ConfigError> {
        cascade::build(&*self.kinematic, &*self.dynamic, &self.setup())
    }

    /// Builds both controllers apart, each behind its own trait object (to swap one for a
    /// controller built elsewhere); the error names the field.
    pub fn controllers(&self) -> Result<BoxedPair, ConfigError> {
        cascade::pair(&*self.kinematic, &*self.dynamic, &self.setup())
    }

    /// The scenario's sensors and estimator, as the simulator takes them.
    pub fn sensing(&self) -> Sensing<'_> {
        Sensing {
            sensors: &self.sensors,
            estimator: self.estimator.as_deref(),
        }
    }

    /// Checks every part, as a run would before its first step; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_name(&self.name)?;
        // The description is printed too: lines and tabs, but no other control character.
        crate::error::plain_name("description", &self.description.replace(['\n', '\t'], " "))?;
        if self.disturbances.len() > MAX_DISTURBANCES {
            return Err(ConfigError::at(
                "disturbances",
                format!(
                    "{} disturbances, more than the {MAX_DISTURBANCES} a scenario may have",
                    self.disturbances.len()
                ),
            ));
        }
        sim::check(
            &self.sim,
            &*self.plant,
            &*self.reference,
            &self.disturbances,
        )?;
        self.initial.validate().map_err(|e| e.within("initial"))?;
        self.sensing().check(
            &*self.plant,
            self.sim.control_period(),
            self.sim.sensor.is_ideal(),
        )?;
        if self.windows.len() > MAX_WINDOWS {
            return Err(ConfigError::at(
                "windows",
                format!(
                    "{} windows, more than the {MAX_WINDOWS} a scenario may have",
                    self.windows.len()
                ),
            ));
        }
        let h = self.sim.control_period();
        for (i, w) in self.windows.iter().enumerate() {
            let within = |e: ConfigError| e.within(&format!("windows[{i}]"));
            w.validate(self.sim.t_end, h).map_err(within)?;
            if self.windows[..i].iter().any(|o| o.name == w.name) {
                return Err(within(ConfigError::at(
                    "name",
                    format!(
                        "a second window called `{}`; give each window its own name",
                        w.name
                    ),
                )));
            }
        }
        if let Some(mc) = &self.montecarlo {
            mc.validate(
                self.sim.t_end,
                &*self.plant,
                &self.sensors,
                &self.disturbances,
            )
            .map_err(|e| e.within("montecarlo"))?;
        }
        if let Some(t) = &self.tune {
            t.validate(self.tree(), &self.windows)
                .map_err(|e| e.within("tune"))?;
        }
        self.controller().map(|_| ())
    }

    /// The scenario's TOML value tree, in which [`crate::tune::path::locate`] finds a field
    /// by its path. Every scenario serializes: its values are numbers, strings and tables,
    /// and its `u64` fields (seeds, counts) go through [`crate::unsigned`], which writes any
    /// `u64` TOML can hold.
    pub fn tree(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a scenario always serializes to a TOML table")
    }

    /// Runs the scenario with a freshly built controller, feeding `observer`. The scenario
    /// itself is not changed, so runs repeat.
    pub fn run<O: Observer + ?Sized>(&self, observer: &mut O) -> Result<RunInfo, RunError> {
        let mut c = self.controller()?;
        self.run_with(&mut *c, observer)
    }

    /// Runs the scenario's plant, reference and disturbances with the given cascade (built by
    /// the caller for [`Scenario::setup`]), feeding `observer`.
    pub fn run_with<C, O>(&self, controller: &mut C, observer: &mut O) -> Result<RunInfo, RunError>
    where
        C: CascadeController + ?Sized,
        O: Observer + ?Sized,
    {
        Simulator {
            plant: &*self.plant,
            reference: &*self.reference,
            controller,
            disturbances: &self.disturbances,
            sensing: self.sensing(),
        }
        .run(&self.sim, &self.initial.state(), observer)
    }
}
