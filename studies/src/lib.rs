//! # wmr-studies
//!
//! The studies of `wmr`, one module each: [`paper`] (Koubaa et al. 2015 reproduced),
//! [`compare`] (every law pair on a matrix of scenarios; [`compare::tuned`] the torque laws
//! tuned), [`montecarlo`] and [`robustness`] (Monte Carlo studies), [`tune`] (tuning a
//! scenario's gains), [`identify_study`] (a log -> identify -> tune on the paper's robot).
//! Each runs, writes its files into a result folder ([`wmr_report::ResultDir`]) and builds
//! its HTML page from [`wmr_report::html`]. The programs (`wmr`, `paper`, `compare`,
//! `robustness`, `identify`) live in `src/bin` and talk to the user through [`cli`], the only
//! module that draws progress bars.

#![warn(missing_docs)]

pub mod cli;
pub mod compare;
pub mod error;
pub mod identify;
pub mod identify_study;
pub mod montecarlo;
pub mod paper;
pub mod progress;
pub mod robustness;
pub mod tune;

pub use error::StudyError;
/// The built-in scenarios (the crate `wmr-scenarios`) at the path programs and tests use.
pub use wmr_scenarios as builtin;
