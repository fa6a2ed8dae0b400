//! A gain-tuning problem, plain data: which numeric fields of a scenario vary and within which
//! bounds, the objective (a weighted sum of one window's metrics, aggregated over Monte Carlo
//! draws), constraints, the draws and the evaluation budget. The scenario keeps it as its
//! `[tune]` table and refuses a bad one on load ([`Tune::validate`], against the scenario's
//! TOML value tree and windows); the tuner that solves it, and loads candidates back as
//! scenarios, is the crate `wmr-tuner` (`wmr tune`).
//!
//! A parameter names any numeric field by its TOML path ([`path`]), so tuning works for every
//! plug-in without per-law code.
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

mod metric;
pub mod path;
mod validate;

pub use self::metric::Metric;
pub use crate::tunable::Scale;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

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

/// One decision variable: a numeric field (or every element of an array field) of the
/// scenario, within `[low, high]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// The field's TOML path: `kinematic.k2`, `dynamic.switching.eps`, `dynamic.k[1]`,
    /// `disturbances[0].onset`.
    pub path: String,
    /// The lower bound.
    pub low: f64,
    /// The upper bound.
    pub high: f64,
    /// How the search spreads between the bounds [default: linear].
    #[serde(default)]
    pub scale: Scale,
}

/// How the per-draw values of a metric are reduced to one number.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Aggregate {
    /// The mean over the draws.
    #[default]
    Mean,
    /// The largest value over the draws.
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
    /// How each metric's per-draw values are reduced [default: the mean].
    #[serde(default)]
    pub aggregate: Aggregate,
    /// Weight per metric, by its name as written (one of [`Metric::WINDOW`]).
    pub weights: BTreeMap<String, f64>,
}

impl Objective {
    /// The nonzero weights with their metrics, in name order; a name that is not one of
    /// [`Metric::WINDOW`] (refused by [`Tune::validate`]) is left out.
    pub fn weighed(&self) -> Vec<(Metric, f64)> {
        self.weights
            .iter()
            .filter(|(_, w)| **w != 0.0)
            .filter_map(|(name, w)| Some((Metric::named(name)?, *w)))
            .filter(|(m, _)| Metric::WINDOW.contains(m))
            .collect()
    }
}

/// A bound on a metric aggregated like the objective (over `window`, default the objective's),
/// or on [`Metric::SuccessProbability`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constraint {
    /// The metric's name as written (one of [`Metric::ALL`]).
    pub metric: String,
    /// The window it is read over [default: the objective's].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window: Option<String>,
    /// The smallest value allowed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<f64>,
    /// The largest value allowed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<f64>,
}

impl Constraint {
    /// The metric it bounds; `None` for a name that is none (refused by [`Tune::validate`]).
    pub fn named(&self) -> Option<Metric> {
        Metric::named(&self.metric)
    }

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
    /// How many draws.
    #[serde(serialize_with = "crate::unsigned::serialize")]
    pub runs: u64,
    /// The seed of the draws [default: 0].
    #[serde(default, with = "crate::unsigned")]
    pub seed: u64,
}

/// A tuning problem on the scenario that holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tune {
    /// The decision variables, at most [`MAX_PARAMETERS`].
    pub parameters: Vec<Parameter>,
    /// What the search minimizes.
    pub objective: Objective,
    /// Bounds a feasible candidate keeps.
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
}
