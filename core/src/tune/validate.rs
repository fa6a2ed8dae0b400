//! The checks of a `[tune]` table against the scenario that holds it ([`Tune::validate`]) and
//! of its counts against their limits ([`Tune::check_counts`]).

use super::path::{locate, numeric};
use super::{
    Aggregate, Metric, Scale, Tune, MAX_BUDGET, MAX_PARAMETERS, MAX_RUNS, MAX_SIMULATIONS,
};
use crate::error::{ConfigError, Shown};
use crate::metrics::{Window, ALL};
use toml::Value;

impl Tune {
    /// Checks the table against the scenario that holds it, given as its TOML value `tree`
    /// ([`crate::Scenario::tree`]) and its `windows`; the error names the field (within
    /// `tune`).
    pub fn validate(&self, mut tree: Value, windows: &[Window]) -> Result<(), ConfigError> {
        if self.parameters.is_empty() {
            return Err(ConfigError::at(
                "parameters",
                "no parameters to tune; add [[tune.parameters]] with path, low, high",
            ));
        }
        if self.parameters.len() > MAX_PARAMETERS {
            return Err(ConfigError::at(
                "parameters",
                format!(
                    "{} parameters, more than the {MAX_PARAMETERS} a tuning may have",
                    self.parameters.len()
                ),
            ));
        }
        self.check_counts()?;
        let mut resolved: Vec<String> = Vec::new();
        for (i, p) in self.parameters.iter().enumerate() {
            let root = p.path.split(['.', '[']).next().unwrap_or("");
            if matches!(root, "tune" | "montecarlo") {
                return Err(param_error(
                    i,
                    "path",
                    format!("`{}`: the study tables cannot be tuned", p.path),
                ));
            }
            let v = locate(&mut tree, &p.path).map_err(|m| param_error(i, "path", m))?;
            let x = numeric(v, &p.path).map_err(|m| param_error(i, "path", m))?;
            if !p.low.is_finite() {
                return Err(param_error(
                    i,
                    "low",
                    format!("must be finite, got {}", p.low),
                ));
            }
            if !p.high.is_finite() {
                return Err(param_error(
                    i,
                    "high",
                    format!("must be finite, got {}", p.high),
                ));
            }
            let (lo, hi) = (Shown(p.low), Shown(p.high));
            if p.low >= p.high {
                return Err(param_error(
                    i,
                    "high",
                    format!("needs low < high, got [{lo}, {hi}]"),
                ));
            }
            if !(p.high - p.low).is_finite() {
                return Err(param_error(
                    i,
                    "high",
                    format!(
                        "[{lo}, {hi}] is wider than a number can hold (high - low overflows), \
                         so every candidate would sit at a bound; narrow it"
                    ),
                ));
            }
            if p.scale == Scale::Log && p.low <= 0.0 {
                return Err(param_error(
                    i,
                    "low",
                    format!("a log scale needs low > 0, got {lo}"),
                ));
            }
            if p.scale == Scale::Log && !(p.high / p.low).is_finite() {
                return Err(param_error(
                    i,
                    "high",
                    format!(
                        "a log scale over [{lo}, {hi}] spans more than a number can hold \
                         (high / low overflows), so every candidate would sit at a bound; \
                         narrow it"
                    ),
                ));
            }
            if !(p.low..=p.high).contains(&x) {
                return Err(param_error(
                    i,
                    "low",
                    format!(
                        "the scenario's own value {} of `{}` (the starting point) lies outside \
                         [{lo}, {hi}]",
                        Shown(x),
                        p.path
                    ),
                ));
            }
            // The same field twice (or an array and one of its elements) would fight.
            let norm = p.path.replace(' ', "");
            if let Some(j) = resolved.iter().position(|o| {
                o == &norm
                    || norm.starts_with(&format!("{o}["))
                    || o.starts_with(&format!("{norm}["))
            }) {
                return Err(param_error(
                    i,
                    "path",
                    format!("`{}` is also tuned by parameters[{j}]", p.path),
                ));
            }
            resolved.push(norm);
        }
        let windows: Vec<&str> = std::iter::once(ALL)
            .chain(windows.iter().map(|w| w.name.as_str()))
            .collect();
        let check_window = |w: &str, field: &str| {
            if windows.contains(&w) {
                Ok(())
            } else {
                Err(ConfigError::at(
                    field,
                    format!(
                        "no window `{w}`; the scenario's are {}",
                        windows
                            .iter()
                            .map(|n| format!("`{n}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ))
            }
        };
        let o = &self.objective;
        check_window(&o.window, "window").map_err(|e| e.within("objective"))?;
        check_aggregate(&o.aggregate).map_err(|e| e.within("objective"))?;
        if o.weights.is_empty() {
            return Err(ConfigError::at(
                "objective.weights",
                format!(
                    "no metrics; weigh one or more of {}",
                    Metric::listed(&Metric::WINDOW)
                ),
            ));
        }
        for (name, w) in &o.weights {
            let field = format!("objective.weights.{name}");
            if !Metric::named(name).is_some_and(|m| Metric::WINDOW.contains(&m)) {
                return Err(ConfigError::at(
                    &field,
                    format!(
                        "unknown metric `{name}`; the metrics are {}",
                        Metric::listed(&Metric::WINDOW)
                    ),
                ));
            }
            if !w.is_finite() || *w < 0.0 {
                return Err(ConfigError::at(
                    &field,
                    format!("a weight must be finite and >= 0, got {}", Shown(*w)),
                ));
            }
        }
        for (i, c) in self.constraints.iter().enumerate() {
            let within = |e: ConfigError| e.within(&format!("constraints[{i}]"));
            if c.named().is_none() {
                return Err(within(ConfigError::at(
                    "metric",
                    format!(
                        "unknown metric `{}`; the metrics are `{}`, {}",
                        c.metric,
                        Metric::SuccessProbability.name(),
                        Metric::listed(&Metric::WINDOW)
                    ),
                )));
            }
            if let Some(w) = &c.window {
                check_window(w, "window").map_err(within)?;
            }
            if c.min.is_none() && c.max.is_none() {
                return Err(within(ConfigError::at("min", "give `min`, `max` or both")));
            }
            for (name, b) in [("min", c.min), ("max", c.max)] {
                if let Some(b) = b {
                    if !b.is_finite() {
                        return Err(within(ConfigError::at(
                            name,
                            format!("must be finite, got {b}"),
                        )));
                    }
                }
            }
            if let (Some(lo), Some(hi)) = (c.min, c.max) {
                if lo > hi {
                    return Err(within(ConfigError::at(
                        "max",
                        format!("needs min <= max, got [{}, {}]", Shown(lo), Shown(hi)),
                    )));
                }
            }
        }
        Ok(())
    }

    /// Checks the counts against their limits ([`MAX_RUNS`], [`MAX_BUDGET`],
    /// [`MAX_SIMULATIONS`]) before anything is allocated for them; the error names the field.
    pub fn check_counts(&self) -> Result<(), ConfigError> {
        count("runs", self.runs, MAX_RUNS, "training draws")?;
        if self.budget == 0 {
            return Err(ConfigError::at(
                "budget",
                "must be >= 1 (the first evaluation is the scenario's own values)",
            ));
        }
        count("budget", self.budget, MAX_BUDGET, "evaluations")?;
        if let Some(v) = &self.validation {
            count("validation.runs", v.runs, MAX_RUNS, "validation draws")?;
        }
        if self.runs * self.budget > MAX_SIMULATIONS {
            return Err(ConfigError::at(
                "budget",
                format!(
                    "runs * budget = {} * {} = {} simulations, more than the {MAX_SIMULATIONS} a \
                     tuning may run; lower `runs` or `budget`",
                    self.runs,
                    self.budget,
                    self.runs * self.budget
                ),
            ));
        }
        Ok(())
    }
}

/// Refuses a count outside `1..=max` (of `what`), naming the field, the limit and the fix.
fn count(field: &str, n: u64, max: u64, what: &str) -> Result<(), ConfigError> {
    if (1..=max).contains(&n) {
        Ok(())
    } else {
        Err(ConfigError::at(
            field,
            format!("{n} {what}: give 1 to {max} (the limit of a tuning)"),
        ))
    }
}

fn check_aggregate(a: &Aggregate) -> Result<(), ConfigError> {
    if let Aggregate::Quantile(q) = *a {
        if !(0.0..=1.0).contains(&q) {
            return Err(ConfigError::at(
                "aggregate.quantile",
                format!("must lie in [0, 1], got {}", Shown(q)),
            ));
        }
    }
    Ok(())
}

fn param_error(i: usize, field: &str, message: impl Into<String>) -> ConfigError {
    ConfigError::at(field, message).within(&format!("parameters[{i}]"))
}
