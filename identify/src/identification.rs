//! What an identification found: each parameter's estimate with its standard error and
//! interval, the output fit, and the excitation diagnostics (data; the files that present it
//! are written by `wmr-studies`).

use crate::model::ModelKind;
use crate::signal::Signal;
use serde::Serialize;

/// One estimated parameter.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// Its name (`mass`, `inertia`, `viscous_v`, `resistance`, ...): the Monte Carlo name
    /// where it has one.
    pub name: String,
    /// Its SI unit (`kg`, `kg m^2`, `N s/m`, ...).
    pub unit: String,
    /// The estimate.
    pub value: f64,
    /// Its standard error (heteroscedasticity- and autocorrelation-consistent).
    pub std_error: f64,
    /// The confidence interval `[low, high]` at [`crate::Options::confidence`].
    pub interval: [f64; 2],
    /// The scenario fields (dotted TOML paths, e.g. `plant.nominal.mass`,
    /// `plant.actual.mass`) the estimate is written to.
    pub fields: Vec<String>,
    /// The name of the plant's uncertain parameter (`[montecarlo.parameters]`) the interval
    /// becomes, if the plant has one for it.
    pub montecarlo: Option<String>,
}

/// A measured signal against the identified model's simulation of it, replayed on the log's
/// inputs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OutputFit {
    /// The signal (`v`, `w`, `i_r`, `omega_r`, ...).
    pub signal: Signal,
    /// The measured samples (the ones used).
    pub measured: Vec<f64>,
    /// The model's output at the same times.
    pub simulated: Vec<f64>,
    /// The RMS of `measured - simulated`.
    pub residual_rms: f64,
}

/// How well the log determines the parameters.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Diagnostics {
    /// Samples in the log.
    pub samples: usize,
    /// Samples used by the fit (after the filter's start-up is dropped).
    pub samples_used: usize,
    /// The log's time step (s).
    pub dt: f64,
    /// The condition number of the (column-scaled) regressor or Jacobian matrix.
    pub condition_number: f64,
    /// Each regressor's RMS excitation, by the parameter it determines.
    pub excitation: Vec<(String, f64)>,
    /// The method, in words (e.g. "filtered regression (2nd-order SVF, 5 Hz) refined by
    /// output error (LM, 6 iterations); Newey-West covariance, bandwidth 38").
    pub method: String,
    /// The output-error refinement's iterations (0 when not refined).
    pub iterations: usize,
    /// The lag window of the autocorrelation-consistent covariance (samples).
    pub bandwidth: usize,
}

/// The result of [`crate::identify`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Identification {
    /// The model fitted.
    pub model: ModelKind,
    /// The log's file (or `<array>`).
    pub source: String,
    /// The estimates, in the model's order.
    pub estimates: Vec<Estimate>,
    /// The time of each fit sample (s).
    pub time: Vec<f64>,
    /// Measured against simulated, per output.
    pub fits: Vec<OutputFit>,
    /// Excitation and method.
    pub diagnostics: Diagnostics,
    /// The confidence level of the intervals.
    pub confidence: f64,
    /// Parameters the model has but did not estimate, each with why (e.g. the slip model's
    /// lateral stiffness: "no lateral velocity in the log").
    pub not_estimated: Vec<(String, String)>,
}

impl Identification {
    /// The estimate of `name`, if the model estimated it.
    pub fn estimate(&self, name: &str) -> Option<&Estimate> {
        self.estimates.iter().find(|e| e.name == name)
    }
}
