//! Errors: a bad configuration names its field and the fix; a failed run names the time and
//! the quantity.

use thiserror::Error;

/// A value that a plug-in, a scenario or a setting refuses, with the dotted path of the field
/// (`dynamic.rho[1]`) and what would be accepted.
#[derive(Clone, Debug, Error, PartialEq)]
#[error("`{field}`: {message}")]
pub struct ConfigError {
    pub field: String,
    pub message: String,
}

impl ConfigError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            message: message.into(),
        }
    }

    /// Prefixes the field path with the section that holds it: `k1` within `kinematic`
    /// becomes `kinematic.k1`.
    pub fn within(mut self, section: &str) -> Self {
        self.field = if self.field.is_empty() {
            section.to_string()
        } else {
            format!("{section}.{}", self.field)
        };
        self
    }
}

/// Refuses a non-finite value.
pub fn finite(field: &str, value: f64) -> Result<f64, ConfigError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ConfigError::new(
            field,
            format!("must be a finite number, got {value}"),
        ))
    }
}

/// Refuses a value that is not finite and strictly positive; `what` says what the value is.
pub fn positive(field: &str, value: f64, what: &str) -> Result<f64, ConfigError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::new(
            field,
            format!("{what} must be > 0, got {value}; give a positive value"),
        ))
    }
}

/// Refuses a value that is not finite and at least zero; `what` says what the value is.
pub fn non_negative(field: &str, value: f64, what: &str) -> Result<f64, ConfigError> {
    finite(field, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ConfigError::new(
            field,
            format!("{what} must be >= 0, got {value}; give zero or a positive value"),
        ))
    }
}

/// [`positive`] for each channel of a per-channel gain, naming `field[i]`.
pub fn positive_each(field: &str, values: &[f64], what: &str) -> Result<(), ConfigError> {
    for (i, v) in values.iter().enumerate() {
        positive(&format!("{field}[{i}]"), *v, what)?;
    }
    Ok(())
}

/// [`non_negative`] for each channel, naming `field[i]`.
pub fn non_negative_each(field: &str, values: &[f64], what: &str) -> Result<(), ConfigError> {
    for (i, v) in values.iter().enumerate() {
        non_negative(&format!("{field}[{i}]"), *v, what)?;
    }
    Ok(())
}

/// [`finite`] for each channel, naming `field[i]`.
pub fn finite_each(field: &str, values: &[f64]) -> Result<(), ConfigError> {
    for (i, v) in values.iter().enumerate() {
        finite(&format!("{field}[{i}]"), *v)?;
    }
    Ok(())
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
    /// The position error left the bound set by `sim.max_position_error`.
    #[error(
        "diverged at t = {t} s: position error {value} m exceeds sim.max_position_error = {bound} m"
    )]
    ErrorBound { t: f64, value: f64, bound: f64 },
}

impl SimError {
    /// Time of the sample at which the run stopped (s).
    pub fn time(&self) -> f64 {
        match self {
            SimError::NonFinite { t, .. } | SimError::ErrorBound { t, .. } => *t,
        }
    }
}
