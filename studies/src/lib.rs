//! # wmr-studies
//!
//! The study harness of `wmr`: built-in scenarios, running and writing results, SVG plots,
//! and the paper study. The `wmr` program and one program per study live in `src/bin`.

pub mod builtin;
pub mod cli;
pub mod compare;
pub mod error;
pub mod montecarlo;
pub mod output;
pub mod progress;
pub mod results;

pub use error::StudyError;
// The lossless text of `f64` values, shared with the tuner's encoding.
pub use wmr_batch::exact;
// Link every plug-in crate, so that typetag and the catalog see their registrations.
pub use wmr_laws;
pub use wmr_plants;
pub mod paper;
pub mod plot;
pub mod report;
pub mod tune;
