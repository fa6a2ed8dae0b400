//! The results of a study: one [`RunResult`] per run, gathered in run order into a
//! [`Study`] (all of a study's runs, or a contiguous part of them).

use crate::error::BatchError;
use std::ops::Range;
use wmr_core::{MonteCarlo, Scenario, WindowMetrics};

/// One run's outcome.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// The run's index in `0..runs`; its draw depends only on `(seed, run)`.
    pub run: u64,
    /// The drawn values, in [`MonteCarlo::columns`] order.
    pub values: Vec<f64>,
    /// Why the run stopped early (the simulator's divergence, as it reads: time, quantity,
    /// value), when it did.
    pub diverged: Option<String>,
    /// Metrics over `[transient, t_end]` (up to the divergence, if any).
    pub post: WindowMetrics,
    /// Metrics over the whole run.
    pub all: WindowMetrics,
}

impl RunResult {
    /// Completed, and the post-transient max position error is below `threshold`.
    pub fn success(&self, threshold: f64) -> bool {
        self.diverged.is_none() && self.post.samples > 0 && self.post.position.max < threshold
    }
}

/// The runs of one study (all of them, or a contiguous part), in run order.
#[derive(Clone, Debug, PartialEq)]
pub struct Study {
    /// The base scenario's name.
    pub scenario: String,
    /// The specification the runs were drawn from (with the flags applied).
    pub spec: MonteCarlo,
    /// The names of each run's drawn values ([`MonteCarlo::columns`]).
    pub columns: Vec<String>,
    /// The complete base scenario with `spec` as its `[montecarlo]` table, as TOML: what the
    /// runs depend on, compared by [`Study::merge`].
    pub definition: String,
    /// The run indices this study holds (`0..spec.runs` for a whole study).
    pub range: Range<u64>,
    /// The runs of `range`, in order.
    pub runs: Vec<RunResult>,
}

impl Study {
    /// The base scenario the runs were drawn on, with the study's specification as its
    /// `[montecarlo]` table (read back from [`Study::definition`]).
    pub fn base(&self) -> Result<Scenario, BatchError> {
        Ok(Scenario::from_toml(
            &self.definition,
            &format!("the study of `{}`", self.scenario),
        )?)
    }
}
