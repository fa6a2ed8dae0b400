//! Errors: a bad configuration names its field and the fix; a failed run names the time and
//! the quantity.

use std::fmt;
use thiserror::Error;
pub use wmr_controllers::error::{
    finite, finite_each, non_negative, non_negative_each, positive, positive_each, BuildError,
    Field, Rule,
};

/// A value that a plug-in, a scenario or a setting refuses: the path of the field in the
/// scenario file (`dynamic.rho[1]`, or the section `dynamic` when the section as a whole is
/// refused) and what is wrong, with the fix. One pointer wide, so that `Result`s carrying it
/// stay small on the paths that succeed.
#[derive(Clone, Debug, PartialEq)]
pub struct ConfigError(Box<Refusal>);

/// The contents of a [`ConfigError`].
#[derive(Clone, Debug, PartialEq)]
struct Refusal {
    /// Keys and `[i]` indices, outermost first; empty until the error is placed in a section.
    path: Vec<String>,
    problem: Problem,
}

/// What a [`ConfigError`] says is wrong.
#[derive(Clone, Debug, PartialEq)]
pub enum Problem {
    /// A law's parameters or its setup, refused by the law itself (typed, from
    /// `wmr-controllers`).
    Build(BuildError),
    /// Anything else, in words.
    Message(String),
}

impl ConfigError {
    /// `message` about the field `field` (a key, or a dotted path such as `nominal.mass`).
    pub fn at(field: &str, message: impl Into<String>) -> Self {
        Self::new(
            field.split('.').map(str::to_string).collect(),
            Problem::Message(message.into()),
        )
    }

    /// `message` about element `i` of the array field `field`.
    pub fn at_element(field: &str, i: usize, message: impl Into<String>) -> Self {
        let mut e = Self::at(field, message);
        e.0.path.push(format!("[{i}]"));
        e
    }

    /// `message` about a whole section, which [`ConfigError::within`] then names.
    pub fn whole(message: impl Into<String>) -> Self {
        Self::new(Vec::new(), Problem::Message(message.into()))
    }

    fn new(path: Vec<String>, problem: Problem) -> Self {
        Self(Box::new(Refusal { path, problem }))
    }

    /// The same error one level out: `k1` within `kinematic` becomes `kinematic.k1`.
    pub fn within(mut self, section: &str) -> Self {
        self.0.path.insert(0, section.to_string());
        self
    }

    /// The dotted path of the field (`dynamic.rho[1]`), or of the refused section.
    pub fn field(&self) -> String {
        let mut s = String::new();
        for p in &self.0.path {
            if !s.is_empty() && !p.starts_with('[') {
                s.push('.');
            }
            s.push_str(p);
        }
        s
    }

    /// What is wrong, without the field.
    pub fn problem(&self) -> &Problem {
        &self.0.problem
    }

    /// What is wrong and the fix, in words, without the field.
    pub fn message(&self) -> String {
        match &self.0.problem {
            Problem::Message(m) => m.clone(),
            Problem::Build(e) => {
                let mut s = String::new();
                let _ = e.describe(&mut s);
                s
            }
        }
    }
}

impl From<BuildError> for ConfigError {
    fn from(e: BuildError) -> Self {
        let mut path = Vec::new();
        if let Some(f) = e.field() {
            path.extend(f.keys().iter().map(|k| k.to_string()));
            if let Some(i) = f.index() {
                path.push(format!("[{i}]"));
            }
        }
        Self::new(path, Problem::Build(e))
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0.path.is_empty() {
            write!(f, "{}", self.message())
        } else {
            write!(f, "`{}`: {}", self.field(), self.message())
        }
    }
}

impl std::error::Error for ConfigError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.0.problem {
            Problem::Build(e) => Some(e),
            Problem::Message(_) => None,
        }
    }
}

/// Why a simulation stopped before `t_end`. The observers keep what they saw up to `t`.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum SimError {
    /// A state, command or output became NaN or infinite.
    #[error("diverged at t = {t} s: {quantity} is not finite ({value})")]
    NonFinite {
        t: f64,
        quantity: &'static str,
        value: f64,
    },
    /// The position error left the divergence bound (`sim.max_position_error`, or its
    /// default that follows the reference's extent).
    #[error(
        "diverged at t = {t} s: position error {value} m exceeds the divergence bound {bound} m (sim.max_position_error)"
    )]
    ErrorBound { t: f64, value: f64, bound: f64 },
    /// A controller reported a different number of diagnostic channels than at the first
    /// sample (a plug-in bug: a controller's channels are fixed for a run).
    #[error("at t = {t} s the {side} controller reported {got} diagnostic channels, {expected} at t = 0; a controller's channels must not change during a run")]
    Channels {
        t: f64,
        side: &'static str,
        expected: usize,
        got: usize,
    },
}

impl SimError {
    /// Time of the sample at which the run stopped (s).
    pub fn time(&self) -> f64 {
        match self {
            SimError::NonFinite { t, .. }
            | SimError::ErrorBound { t, .. }
            | SimError::Channels { t, .. } => *t,
        }
    }
}
