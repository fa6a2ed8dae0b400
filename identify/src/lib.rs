#![warn(missing_docs)]
//! # wmr-identify
//!
//! From a robot's log to the plant's parameters: [`log`] reads a log (`wmr`'s own
//! `trace.csv`, any CSV with a column map, an MCAP bag of ROS 2 messages) onto one uniform
//! time base of named [`Signal`]s; [`identify`] estimates the unknown parameters of a base
//! scenario's plant from it ([`model`]: the rigid differential drive, a DC-motor drive, the
//! slip model), by a filtered linear regression refined by output error ([`method`]), with
//! standard errors that hold under coloured noise; [`scenario`] writes the base scenario
//! with the estimates and an uncertainty set built from the intervals, for `wmr tune` and
//! `wmr montecarlo`. docs/identify.md is the user's page; docs/model.md gives the equations.

pub mod error;
pub mod identification;
pub mod log;
pub mod method;
pub mod model;
pub mod options;
pub mod replay;
pub mod report;
pub mod scenario;
pub mod signal;

pub use error::IdentifyError;
pub use identification::{Diagnostics, Estimate, Identification, OutputFit};
pub use log::{Log, LogError};
pub use model::ModelKind;
pub use options::Options;
pub use report::Report;
pub use scenario::{identified, Identified};
pub use signal::Signal;

use wmr_core::Scenario;

/// Estimates the unknown parameters of `base`'s plant from `log` (see [`model`] for which
/// parameters each model estimates from which signals).
pub fn identify(
    log: &Log,
    base: &Scenario,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    options.validate()?;
    let kind = match options.model {
        Some(k) => k,
        None => ModelKind::for_scenario(base)?,
    };
    let known = model::Known::of(base, kind)?;
    match kind {
        ModelKind::Rigid => model::rigid::identify(log, &known, options),
        ModelKind::DcMotor => model::dc_motor::identify(log, &known, options),
        ModelKind::Slip => model::slip::identify(log, &known, options),
    }
}
