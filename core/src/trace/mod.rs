//! The trace: one row per control sample ([`Trace`], in memory), or written out in blocks as
//! the run goes ([`TraceStream`]), as CSV.

mod csv;
mod record;
mod stream;

pub use record::{Trace, ESTIMATE_COLUMNS, STATE_COLUMNS};
pub use stream::{stream_csv, TraceStream};
