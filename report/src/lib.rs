//! # wmr-report
//!
//! The results of wmr's runs and studies, on top of `wmr-core` alone:
//!
//! - [`results`]: output folders that are either the complete new result or untouched, and
//!   that replace only what wmr wrote ([`ResultDir`]);
//! - [`output`]: one run's files, `trace.csv` and `metrics.json`;
//! - [`plot`]: line plots and histograms as SVG;
//! - [`html`]: the building blocks of self-contained HTML pages (tables whose numbers carry
//!   their exact values, figures, claims, an animation, the provenance).
//!
//! Errors are [`OutputError`]s. The studies (in `wmr-studies`) build their pages from these
//! blocks.

#![warn(missing_docs)]

pub mod error;
pub mod html;
pub mod output;
pub mod plot;
pub mod results;

pub use error::OutputError;
pub use results::ResultDir;
