//! A gain-tuning problem, plain data: which numeric fields of a scenario vary and within which
//! bounds, the objective (a weighted sum of one window's metrics, aggregated over Monte Carlo
//! draws), constraints, the draws and the evaluation budget. The optimizer that solves it
//! lives in `wmr-studies` (`wmr tune`).
//!
//! A parameter names any numeric field by its TOML path, so tuning works for every plug-in
//! without per-law code: [`Tune::apply`] edits the scenario's TOML value tree and loads it back
//! through [`Scenario`] deserialization and validation, so a candidate that breaks a law's
//! conditions is refused by the law itself.
//!
//! In a scenario file, the `[tune]` table:
//!
//! ```toml
//! [tune]
//! runs = 16               # training draws of the [montecarlo] set (or the default set)
//! seed = 1                # seed of the training draws and of the optimizer
//! budget = 200            # objective evaluations, the scenario's own values first
//! validation = { runs = 32, seed = 2 }   # held-out draws for the report
//! [[tune.parameters]]
//! path = "dynamic.k"      # an array: all its elements tied to one decision variable
//! low = 0.5
//! high = 20.0
//! scale = "log"           # or "linear" (the default)
//! [[tune.parameters]]
//! path = "kinematic.k2"
//! low = 1.0
//! high = 100.0
//! [tune.objective]
//! window = "15-30s"       # a [[windows]] name, or "all"
//! aggregate = "mean"      # over draws: "mean", "max" or { quantile = 0.9 }
//! weights = { rms_position = 1000.0, torque_tv = 1e-4 }
//! [[tune.constraints]]
//! metric = "success_probability"   # [montecarlo] threshold and transient
//! min = 0.95
//! [[tune.constraints]]
//! metric = "peak_torque"  # aggregated like the objective, over its window unless `window`
//! max = 10.0
//! ```

use crate::error::{ConfigError, Shown};
use crate::metrics::{WindowMetrics, ALL};
use crate::scenario::Scenario;
pub use crate::tunable::Scale;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use toml::Value;

/// The metrics an objective or a constraint may name, with what they read from a window (the
/// APPLIED input for the input metrics).
pub const METRICS: [&str; 7] = [
    "rms_position",
    "max_position",
    "rms_heading",
    "max_heading",
    "torque_tv",
    "peak_torque",
    "energy",
];

/// The constraint on the fraction of draws that succeed ([`crate::MonteCarlo`] threshold and
/// transient).
pub const SUCCESS_PROBABILITY: &str = "success_probability";

/// The most tuned parameters.
pub const MAX_PARAMETERS: usize = 32;

/// The most training draws (`runs`) and the most validation draws (`validation.runs`), as
/// for a Monte Carlo study.
pub const MAX_RUNS: u64 = 1_000_000;

/// The largest `budget` (evaluations; the history keeps each one).
pub const MAX_BUDGET: u64 = 100_000;

/// The most simulations a tuning may run, `runs * budget` (the training draws of every
/// evaluation).
pub const MAX_SIMULATIONS: u64 = 100_000_000;

/// Metric `name` (one of [`METRICS`]) of a window; `None` for an unknown name.
pub fn metric(name: &str, w: &WindowMetrics) -> Option<f64> {
    Some(match name {
        "rms_position" => w.position.rms,
        "max_position" => w.position.max,
        "rms_heading" => w.heading.rms,
        "max_heading" => w.heading.max,
        "torque_tv" => w.applied.tv,
        "peak_torque" => w.applied.peak,
        "energy" => w.applied.energy,
        _ => return None,
    })
}

/// One decision variable: a numeric field (or every element of an array field) of the
/// scenario, within `[low, high]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// The field's TOML path: `kinematic.k2`, `dynamic.switching.eps`, `dynamic.k[1]`,
    /// `disturbances[0].onset`.
    pub path: String,
    pub low: f64,
    pub high: f64,
    #[serde(default)]
    pub scale: Scale,
}

/// How the per-draw values of a metric are reduced to one number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Aggregate {
    #[default]
    Mean,
    Max,
    /// The `q`-quantile, `0 <= q <= 1` (linear between order statistics).
    Quantile(f64),
}

impl Aggregate {
    /// The aggregate of `values` (NaN when empty).
    pub fn of(&self, values: &[f64]) -> f64 {
        if values.is_empty() {
            return f64::NAN;
        }
        match *self {
            Aggregate::Mean => values.iter().sum::<f64>() / values.len() as f64,
            Aggregate::Max => values.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Quantile(q) => {
                let mut v = values.to_vec();
                v.sort_by(f64::total_cmp);
                let h = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
                let lo = h.floor() as usize;
                let hi = (lo + 1).min(v.len() - 1);
                v[lo] + (h - lo as f64) * (v[hi] - v[lo])
            }
        }
    }
}

/// A weighted sum of metrics of one window, each aggregated over the draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objective {
    /// A `[[windows]]` name, or `all`.
    pub window: String,
    #[serde(default)]
    pub aggregate: Aggregate,
    /// Weight per metric name (see [`METRICS`]).
    pub weights: BTreeMap<String, f64>,
}

/// A bound on a metric aggregated like the objective (over `window`, default the objective's),
/// or on [`SUCCESS_PROBABILITY`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    pub metric: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl Constraint {
    /// Column name: `success_probability>=0.95`, `peak_torque<=10`.
    pub fn label(&self) -> String {
        let mut s = self.metric.clone();
        if let Some(w) = &self.window {
            s = format!("{s}@{w}");
        }
        match (self.min, self.max) {
            (Some(lo), Some(hi)) => format!("{lo}<={s}<={hi}"),
            (Some(lo), None) => format!("{s}>={lo}"),
            (None, Some(hi)) => format!("{s}<={hi}"),
            (None, None) => s,
        }
    }

    /// How far `value` lies outside the bounds (0 inside; infinite for NaN).
    pub fn violation(&self, value: f64) -> f64 {
        if value.is_nan() {
            return f64::INFINITY;
        }
        let below = self.min.map_or(0.0, |lo| (lo - value).max(0.0));
        let above = self.max.map_or(0.0, |hi| (value - hi).max(0.0));
        below + above
    }
}

/// The held-out draws of the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Validation {
    #[serde(serialize_with = "crate::unsigned::serialize")]
    pub runs: u64,
    #[serde(default, with = "crate::unsigned")]
    pub seed: u64,
}

/// A tuning problem on the scenario that holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tune {
    pub parameters: Vec<Parameter>,
    pub objective: Objective,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<Constraint>,
    /// Training draws (every candidate sees the same ones).
    #[serde(
        default = "Tune::default_runs",
        serialize_with = "crate::unsigned::serialize"
    )]
    pub runs: u64,
    /// Seed of the training draws and of the optimizer.
    #[serde(default, with = "crate::unsigned")]
    pub seed: u64,
    /// Objective evaluations, the scenario's own values first.
    #[serde(
        default = "Tune::default_budget",
        serialize_with = "crate::unsigned::serialize"
    )]
    pub budget: u64,
    /// Held-out draws [default: as many as `runs`, seed `seed + 1`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub validation: Option<Validation>,
}

/// One element of a parsed path: a key, then indices.
struct Step<'a> {
    key: &'a str,
    indices: Vec<usize>,
}

fn parse_path(path: &str) -> Result<Vec<Step<'_>>, String> {
    if path.is_empty() {
        return Err("an empty path; name a field such as `kinematic.k2`".into());
    }
    path.split('.')
        .map(|seg| {
            let (key, mut rest) = match seg.find('[') {
                Some(i) => (&seg[..i], &seg[i..]),
                None => (seg, ""),
            };
            if key.is_empty() {
                return Err(format!("`{path}` has an empty key"));
            }
            let mut indices = Vec::new();
            while !rest.is_empty() {
                let close = rest
                    .find(']')
                    .filter(|_| rest.starts_with('['))
                    .ok_or_else(|| format!("`{path}`: write an element as `key[i]`"))?;
                let i = rest[1..close]
                    .parse::<usize>()
                    .map_err(|_| format!("`{path}`: `{}` is not an index", &rest[1..close]))?;
                indices.push(i);
                rest = &rest[close + 1..];
            }
            Ok(Step { key, indices })
        })
        .collect()
}

/// The value at `path` (`dynamic.rho`, `disturbances[0].amplitude[1]`) in `root`, a scenario's
/// TOML value tree; the error says which step of the path is missing and what is there.
pub fn locate<'v>(root: &'v mut Value, path: &str) -> Result<&'v mut Value, String> {
    let steps = parse_path(path)?;
    let mut v = root;
    let mut at = String::new();
    for step in steps {
        let name = if at.is_empty() {
            step.key.to_string()
        } else {
            format!("{at}.{}", step.key)
        };
        let table = match v {
            Value::Table(t) => t,
            _ => {
                return Err(format!(
                    "`{at}` is not a table, so it has no field `{}`",
                    step.key
                ))
            }
        };
        let known: Vec<String> = table.keys().map(|k| format!("`{k}`")).collect();
        v = table.get_mut(step.key).ok_or_else(|| {
            format!(
                "no field `{name}` in this scenario{}",
                if known.is_empty() {
                    String::new()
                } else {
                    format!(" (there: {})", known.join(", "))
                }
            )
        })?;
        at = name;
        for i in step.indices {
            let len = match v {
                Value::Array(a) => a.len(),
                _ => {
                    return Err(format!(
                        "`{at}` is not an array, so it has no element [{i}]"
                    ))
                }
            };
            if i >= len {
                return Err(format!("`{at}` has {len} elements, no element [{i}]"));
            }
            let Value::Array(a) = v else { unreachable!() };
            v = &mut a[i];
            at = format!("{at}[{i}]");
        }
    }
    Ok(v)
}

/// The value of the numeric field or tied array `v` (every element equal), or why not.
fn numeric(v: &Value, path: &str) -> Result<f64, String> {
    let not = |what: &str| {
        format!("`{path}` is {what}; only real-valued fields (or arrays of them) can be tuned")
    };
    match v {
        Value::Float(x) => Ok(*x),
        Value::Integer(_) => Err(not("a whole number")),
        Value::Array(a) if a.is_empty() => Err(not("an empty array")),
        Value::Array(a) => {
            let xs: Vec<f64> = a
                .iter()
                .map(|e| match e {
                    Value::Float(x) => Ok(*x),
                    _ => Err(not("an array of non-real values")),
                })
                .collect::<Result<_, _>>()?;
            if xs.iter().any(|x| *x != xs[0]) {
                return Err(format!(
                    "the elements of `{path}` differ ({xs:?}), so one decision variable cannot \
                     start at the scenario's values; tune each as `{path}[i]`"
                ));
            }
            Ok(xs[0])
        }
        Value::String(_) => Err(not("a string")),
        Value::Boolean(_) => Err(not("a boolean")),
        Value::Table(_) => Err(not("a table")),
        Value::Datetime(_) => Err(not("a date")),
    }
}

/// Sets the numeric field or every element of the array `v` to `x`.
fn set(v: &mut Value, x: f64) {
    match v {
        Value::Array(a) => a.iter_mut().for_each(|e| *e = Value::Float(x)),
        _ => *v = Value::Float(x),
    }
}

impl Tune {
    fn default_runs() -> u64 {
        8
    }
    fn default_budget() -> u64 {
        200
    }

    /// The held-out draws: `validation`, or as many as `runs` with seed `seed + 1`.
    pub fn validation(&self) -> Validation {
        self.validation.unwrap_or(Validation {
            runs: self.runs,
            seed: self.seed.wrapping_add(1),
        })
    }

    /// The parameters' names (their paths).
    pub fn names(&self) -> Vec<String> {
        self.parameters.iter().map(|p| p.path.clone()).collect()
    }

    /// The scenario's own value of each parameter (the optimizer's starting point).
    pub fn initial(&self, scenario: &Scenario) -> Result<Vec<f64>, ConfigError> {
        let mut tree = tree(scenario);
        self.parameters
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let v = locate(&mut tree, &p.path).map_err(|m| param_error(i, "path", m))?;
                numeric(v, &p.path).map_err(|m| param_error(i, "path", m))
            })
            .collect()
    }

    /// `scenario` with parameter `i` set to `values[i]`, loaded back through deserialization
    /// and [`Scenario::validate`]; the error (a law refusing the candidate) names the field.
    /// With `keep_tune` false the result has no `[tune]` table (a candidate to run).
    pub fn apply(
        &self,
        scenario: &Scenario,
        values: &[f64],
        keep_tune: bool,
    ) -> Result<Scenario, ConfigError> {
        let mut tree = tree(scenario);
        if !keep_tune {
            if let Value::Table(t) = &mut tree {
                t.remove("tune");
            }
        }
        for (i, (p, x)) in self.parameters.iter().zip(values).enumerate() {
            let v = locate(&mut tree, &p.path).map_err(|m| param_error(i, "path", m))?;
            set(v, *x);
        }
        let s: Scenario = tree.try_into().map_err(|e: toml::de::Error| {
            ConfigError::whole(format!("the candidate does not load: {}", e.message()))
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Checks the table against the scenario that holds it; the error names the field
    /// (within `tune`).
    pub fn validate(&self, scenario: &Scenario) -> Result<(), ConfigError> {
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
        let mut tree = tree(scenario);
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
            .chain(scenario.windows.iter().map(|w| w.name.as_str()))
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
                format!("no metrics; weigh one or more of {}", known_metrics()),
            ));
        }
        for (name, w) in &o.weights {
            let field = format!("objective.weights.{name}");
            if !METRICS.contains(&name.as_str()) {
                return Err(ConfigError::at(
                    &field,
                    format!(
                        "unknown metric `{name}`; the metrics are {}",
                        known_metrics()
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
            if c.metric != SUCCESS_PROBABILITY && !METRICS.contains(&c.metric.as_str()) {
                return Err(within(ConfigError::at(
                    "metric",
                    format!(
                        "unknown metric `{}`; the metrics are `{SUCCESS_PROBABILITY}`, {}",
                        c.metric,
                        known_metrics()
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

fn known_metrics() -> String {
    METRICS
        .iter()
        .map(|m| format!("`{m}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

fn param_error(i: usize, field: &str, message: impl Into<String>) -> ConfigError {
    ConfigError::at(field, message).within(&format!("parameters[{i}]"))
}

/// The scenario's TOML value tree, which [`locate`] reads and edits. Every scenario
/// serializes: its values are numbers, strings and tables, and its `u64` fields (seeds,
/// counts) go through [`crate::unsigned`], which writes any `u64` TOML can hold.
pub fn tree(scenario: &Scenario) -> Value {
    Value::try_from(scenario).expect("a scenario always serializes to a TOML table")
}
