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
//! - [`scenarios`] (`wmr-scenarios`): the built-in scenarios, a scenario by name or file;
//! - [`report`] (`wmr-report`): result folders, a run's `trace.csv` and `metrics.json`, SVG
//!   plots, the building blocks of HTML pages;
//! - [`studies`] (`wmr-studies`): the studies, one module each, and the programs.
//!
//! Linking this crate links every plug-in of the workspace, so that scenario files can name
//! any of them.

pub use wmr_controllers as controllers;
pub use wmr_core as core;
pub use wmr_laws as laws;
pub use wmr_plants as plants;
pub use wmr_report as report;
pub use wmr_scenarios as scenarios;
pub use wmr_studies as studies;

pub use wmr_core::*;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
