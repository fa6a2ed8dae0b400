//! A `[tune]` table's candidates as scenarios: the scenario's own values of the parameters
//! (the search's starting point) and the scenario with a candidate's values, loaded back
//! through deserialization and validation, so a law refuses a candidate that breaks its
//! conditions itself. Works for every plug-in without per-law code: a parameter is a TOML path.

use wmr_core::tune::path::{locate, numeric, set};
use wmr_core::{ConfigError, Scenario, Tune};

/// The candidates of a [`Tune`] table on the scenario that holds it.
pub trait Candidates {
    /// The scenario's own value of each parameter (the optimizer's starting point).
    fn initial(&self, scenario: &Scenario) -> Result<Vec<f64>, ConfigError>;

    /// `scenario` with parameter `i` set to `values[i]`, loaded back through deserialization
    /// and [`Scenario::validate`]; the error (a law refusing the candidate) names the field.
    /// With `keep_tune` false the result has no `[tune]` table (a candidate to run).
    fn apply(
        &self,
        scenario: &Scenario,
        values: &[f64],
        keep_tune: bool,
    ) -> Result<Scenario, ConfigError>;
}

impl Candidates for Tune {
    fn initial(&self, scenario: &Scenario) -> Result<Vec<f64>, ConfigError> {
        let mut tree = scenario.tree();
        self.parameters
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let v = locate(&mut tree, &p.path).map_err(|m| param_error(i, m))?;
                numeric(v, &p.path).map_err(|m| param_error(i, m))
            })
            .collect()
    }

    fn apply(
        &self,
        scenario: &Scenario,
        values: &[f64],
        keep_tune: bool,
    ) -> Result<Scenario, ConfigError> {
        let mut tree = scenario.tree();
        if !keep_tune {
            if let toml::Value::Table(t) = &mut tree {
                t.remove("tune");
            }
        }
        for (i, (p, x)) in self.parameters.iter().zip(values).enumerate() {
            let v = locate(&mut tree, &p.path).map_err(|m| param_error(i, m))?;
            set(v, *x);
        }
        let s: Scenario = tree.try_into().map_err(|e: toml::de::Error| {
            ConfigError::whole(format!("the candidate does not load: {}", e.message()))
        })?;
        s.validate()?;
        Ok(s)
    }
}

/// An error about the path of parameter `i`.
fn param_error(i: usize, message: String) -> ConfigError {
    ConfigError::at("path", message).within(&format!("parameters[{i}]"))
}
