//! # wmr
//!
//! Design, simulate and compare trajectory-tracking controllers of nonholonomic
//! differential-drive robots. This facade re-exports the workspace's crates:
//!
//! - [`core`] (`wmr-core`): traits, types, references, disturbances, simulator, traces,
//!   metrics, scenario files;
//! - [`plants`] (`wmr-plants`): the differential-drive robot and the kinematic unicycle;
//! - [`controllers`] (`wmr-controllers`): backstepping, SMDC, ASMDC;
//! - [`studies`] (`wmr-studies`): built-in scenarios, output writers, plots, the paper study.
//!
//! Linking this crate links every plug-in of the workspace, so that scenario files can name
//! any of them.

pub use wmr_controllers as controllers;
pub use wmr_core as core;
pub use wmr_plants as plants;
pub use wmr_studies as studies;

pub use wmr_core::*;
