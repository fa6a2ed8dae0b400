//! The dc_motor model.

use crate::error::IdentifyError;
use crate::identification::Identification;
use crate::log::Log;
use crate::model::Known;
use crate::options::Options;

/// Identifies the dc_motor model's parameters from `log`.
pub fn identify(
    log: &Log,
    known: &Known,
    options: &Options,
) -> Result<Identification, IdentifyError> {
    let _ = (known, options);
    Err(IdentifyError::Fit {
        source_name: log.source().into(),
        message: "not yet implemented".into(),
    })
}
