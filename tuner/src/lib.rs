//! # wmr-tuner
//!
//! Gain tuning of a `wmr` scenario: its `[tune]` table (the schema, re-exported from
//! `wmr-core`, where a scenario keeps it and refuses a bad one on load: [`Tune`],
//! [`Parameter`], [`Objective`], [`Constraint`], [`Validation`], [`Aggregate`], [`Metric`]),
//! solved by CMA-ES over Monte Carlo draws.
//!
//! - [`Problem`]: the table on its scenario, ready to evaluate; [`Problem::evaluate`] scores
//!   candidates ([`Scores`]) on a set of draws ([`Draws`]), every candidate on the same ones
//!   (common random numbers), candidates x draws in parallel, reduced in a fixed order, so the
//!   same seed gives the same scores on any thread count. A candidate is a scenario loaded
//!   back through its validation ([`Candidates`]), so a law refuses a candidate that breaks
//!   its conditions itself; one refused, or with a diverged draw, is infeasible and ranks
//!   after every feasible one ([`Scores::better_than`]).
//! - [`Search`]: the ask/tell CMA-ES search, a function of the problem, the seed and the
//!   scores alone, wherever the candidates are scored; with a lossless text of [`Scores`]
//!   ([`Scores::encode`]) for scores computed in another process. Bounds are kept by a
//!   transformation: each parameter maps `[low, high]` (linearly, or in its logarithm) to
//!   `[0, 1]`, and the optimizer's coordinate is folded into `[0, 1]` by reflection.
//! - [`Tuner`]: the driver that owns the loop, the worker threads and the observers
//!   ([`TuneObserver`]); stopping is a flag passed in ([`Tuner::stop_on`]). Its result is a
//!   [`Tuning`]; [`Assessment`] scores the initial and tuned values on held-out draws, with
//!   its text table, `report.json` ([`Assessment::json`]) and `history.csv`
//!   ([`Tuning::history_csv`]) as strings.
//!
//! This crate writes no files and owns no terminal: `wmr tune` (in `wmr-studies`) does.

#![warn(missing_docs)]

mod assessment;
mod bounds;
mod candidate;
pub mod cmaes;
mod encode;
mod error;
mod evaluation;
mod json;
mod problem;
mod scores;
mod search;
mod tuner;

pub use assessment::{Assessment, Side};
pub use candidate::Candidates;
pub use error::TuneError;
pub use evaluation::{Evaluation, TuneObserver, Tuning};
pub use problem::{Draws, Problem};
pub use scores::{metric_names, Scores};
pub use search::{Search, SIGMA0};
pub use tuner::{Tuner, MAX_LAMBDA};
pub use wmr_core::tunable::{Range, Scale};
pub use wmr_core::tune::{
    Aggregate, Constraint, Metric, Objective, Parameter, Tune, Validation, MAX_BUDGET,
    MAX_PARAMETERS, MAX_RUNS, MAX_SIMULATIONS,
};
