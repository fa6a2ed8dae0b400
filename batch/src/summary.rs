//! The summary of a study ([`Study::summary`]): mean and quantiles of the post-transient
//! error, divergences, and the success probability with its Clopper-Pearson 95% interval;
//! `summary.json` is its JSON, [`Summary::text`] its lines for the terminal.

use crate::stats::{clopper_pearson, mean, quantile};
use crate::study::Study;
use serde::Serialize;
use std::fmt::Write as _;
use wmr_core::metrics::{number, Number};

/// What `wmr montecarlo` reports; in `summary.json` a non-finite number is the string
/// `"NaN"`, `"inf"` or `"-inf"`, never `null`.
#[derive(Clone, Debug, Serialize)]
pub struct Summary {
    /// The base scenario's name.
    pub scenario: String,
    /// The number of runs summarized.
    pub runs: u64,
    /// The seed of the draws.
    pub seed: u64,
    /// The runs that diverged.
    pub diverged: u64,
    /// Mean of the post-transient max position error over completed runs (m).
    #[serde(serialize_with = "number")]
    pub post_max_mean: f64,
    /// Its 5% quantile (m).
    #[serde(serialize_with = "number")]
    pub post_max_p05: f64,
    /// Its median (m).
    #[serde(serialize_with = "number")]
    pub post_max_p50: f64,
    /// Its 95% quantile (m).
    #[serde(serialize_with = "number")]
    pub post_max_p95: f64,
    /// Its maximum (m).
    #[serde(serialize_with = "number")]
    pub post_max_max: f64,
    /// The success threshold on the post-transient max position error (m).
    #[serde(serialize_with = "number")]
    pub threshold: f64,
    /// The start of the post-transient window (s).
    #[serde(serialize_with = "number")]
    pub transient: f64,
    /// The runs that succeeded ([`RunResult::success`](crate::RunResult::success)).
    pub successes: u64,
    /// `successes / runs`.
    #[serde(serialize_with = "number")]
    pub success_probability: f64,
    /// Clopper-Pearson 95% interval of the success probability.
    #[serde(serialize_with = "pair")]
    pub ci95: (f64, f64),
}

/// A pair of `f64` as a JSON array through [`number`].
fn pair<S: serde::Serializer>(v: &(f64, f64), s: S) -> Result<S::Ok, S::Error> {
    (Number(v.0), Number(v.1)).serialize(s)
}

impl Study {
    /// Mean and quantiles of the post-transient error, divergences, and the success
    /// probability with its Clopper-Pearson 95% interval (of the runs this study holds).
    pub fn summary(&self) -> Summary {
        let mut post: Vec<f64> = self
            .runs
            .iter()
            .filter(|r| r.diverged.is_none())
            .map(|r| r.post.position.max)
            .collect();
        post.sort_by(f64::total_cmp);
        let n = self.runs.len() as u64;
        let successes = self
            .runs
            .iter()
            .filter(|r| r.success(self.spec.threshold))
            .count() as u64;
        Summary {
            scenario: self.scenario.clone(),
            runs: n,
            seed: self.spec.seed,
            diverged: n - post.len() as u64,
            post_max_mean: mean(&post),
            post_max_p05: quantile(&post, 0.05),
            post_max_p50: quantile(&post, 0.5),
            post_max_p95: quantile(&post, 0.95),
            post_max_max: quantile(&post, 1.0),
            threshold: self.spec.threshold,
            transient: self.spec.transient,
            successes,
            success_probability: successes as f64 / n as f64,
            // An empty part (a shard of no runs) knows nothing: the whole interval.
            ci95: if n == 0 {
                (0.0, 1.0)
            } else {
                clopper_pearson(successes, n, 0.95)
            },
        }
    }
}

impl Summary {
    /// A few lines for the terminal.
    pub fn text(&self) -> String {
        let mut s = String::new();
        let mm = |v: f64| v * 1e3;
        let _ = writeln!(
            s,
            "{}: {} runs (seed {}), {} diverged",
            self.scenario, self.runs, self.seed, self.diverged
        );
        let _ = writeln!(
            s,
            "max position error after {} s (mm): mean {:.3}, p5 {:.3}, median {:.3}, p95 {:.3}, max {:.3}",
            self.transient,
            mm(self.post_max_mean),
            mm(self.post_max_p05),
            mm(self.post_max_p50),
            mm(self.post_max_p95),
            mm(self.post_max_max)
        );
        let _ = writeln!(
            s,
            "P(max error after {} s < {} mm) = {}/{} = {:.3}, 95% Clopper-Pearson [{:.3}, {:.3}]",
            self.transient,
            mm(self.threshold),
            self.successes,
            self.runs,
            self.success_probability,
            self.ci95.0,
            self.ci95.1
        );
        s
    }

    /// The JSON of `summary.json`: pretty, with a final line feed.
    pub fn json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a summary is plain numbers and strings") + "\n"
    }
}
