//! # wmr
//!
//! Design, simulate and compare trajectory-tracking controllers of nonholonomic
//! differential-drive robots. This facade re-exports the workspace's crates:
//!
//! - [`controllers`] (`wmr-controllers`, `no_std`): every built-in law's parameters and its
//!   runtime controller, the code that also runs on a robot;
//! - [`core`] (`wmr-core`): plug-in traits, references, disturbances, the simulator, traces,
//!   metrics, scenario files, the catalog;
//! - [`plants`] (`wmr-plants`): the differential-drive robot and the kinematic unicycle;
//! - [`laws`] (`wmr-laws`): the built-in laws as scenario-file plug-ins ([`laws::Law`]),
//!   LTV-MPC and the clarabel options;
//! - [`batch`] (`wmr-batch`): the Monte Carlo runner, shards, their encoding and merging,
//!   statistics;
//! - [`tuner`] (`wmr-tuner`): gain tuning, the `[tune]` problem solved by CMA-ES over Monte
//!   Carlo draws;
//! - [`scenarios`] (`wmr-scenarios`): the built-in scenarios, a scenario by name or file;
//! - [`report`] (`wmr-report`): result folders, a run's `trace.csv` and `metrics.json`, SVG
//!   plots, the building blocks of HTML pages;
//! - [`studies`] (`wmr-studies`): the studies, one module each, and the programs.
//!
//! Linking this crate links every plug-in of the workspace, so that scenario files can name
//! any of them.

#![warn(missing_docs)]

pub use wmr_batch as batch;
pub use wmr_controllers as controllers;
pub use wmr_core as core;
pub use wmr_laws as laws;
pub use wmr_plants as plants;
pub use wmr_report as report;
pub use wmr_scenarios as scenarios;
pub use wmr_sensing as sensing;
pub use wmr_studies as studies;
pub use wmr_tuner as tuner;

pub use wmr_core::*;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;

/// The guide's pages with Rust examples (`docs/`), compiled and run as doctests.
#[cfg(doctest)]
pub mod guide_doctests {
    /// `docs/scenarios.md`.
    #[doc = include_str!("../docs/scenarios.md")]
    pub struct Scenarios;
    /// `docs/deployment.md`.
    #[doc = include_str!("../docs/deployment.md")]
    pub struct Deployment;
}
