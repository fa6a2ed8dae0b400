//! A robot's log on one uniform time base: named [`Signal`]s sampled every `dt`.
//!
//! Readers: [`csv`] (`wmr`'s own `trace.csv`, or any CSV with a header and a
//! [`ColumnMap`]), [`mcap`] (a ROS 2 bag: `nav_msgs/Odometry` and the command topic). Both
//! go through [`Log::from_samples`], which refuses gaps, non-monotonic time, NaN and too
//! few samples (naming the row and column) and resamples onto one time base: commands by
//! zero-order hold, measurements linearly.

pub mod columns;
pub mod csv;
pub mod error;
pub mod mcap;
pub mod resample;

pub use columns::ColumnMap;
pub use error::LogError;

use crate::signal::Signal;
use std::collections::BTreeMap;
use std::path::Path;

/// The fewest samples a log may have.
pub const MIN_SAMPLES: usize = 100;

/// Signals on one uniform time base `t_k = t0 + k dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct Log {
    source: String,
    t0: f64,
    dt: f64,
    len: usize,
    columns: BTreeMap<Signal, Vec<f64>>,
}

impl Log {
    /// A log already on a uniform base (a simulation's, a test's): every column has the same
    /// length (at least [`MIN_SAMPLES`]) and only finite values, `dt > 0`. `source` names it
    /// in messages (a file, or `<array>`).
    pub fn uniform(
        source: &str,
        t0: f64,
        dt: f64,
        columns: Vec<(Signal, Vec<f64>)>,
    ) -> Result<Log, LogError> {
        let source = wmr_core::error::printable(source);
        if !(dt.is_finite() && dt > 0.0 && t0.is_finite()) {
            return Err(LogError::Time {
                source_name: source,
                row: 0,
                message: format!(
                    "the time step must be positive and finite, got dt = {dt}, t0 = {t0}"
                ),
            });
        }
        let len = columns.first().map_or(0, |(_, c)| c.len());
        let mut map = BTreeMap::new();
        for (signal, values) in columns {
            if values.len() != len {
                return Err(LogError::Column {
                    source_name: source,
                    column: signal.name().into(),
                    row: values.len().min(len),
                    message: format!(
                        "has {} samples where the first column has {len}; give every column \
                         the same length",
                        values.len()
                    ),
                });
            }
            if let Some(row) = values.iter().position(|x| !x.is_finite()) {
                return Err(LogError::Column {
                    source_name: source,
                    column: signal.name().into(),
                    row,
                    message: format!("is {} there; remove or repair the sample", values[row]),
                });
            }
            if map.insert(signal, values).is_some() {
                return Err(LogError::Column {
                    source_name: source,
                    column: signal.name().into(),
                    row: 0,
                    message: "is given twice; give each signal once".into(),
                });
            }
        }
        if len < MIN_SAMPLES {
            return Err(LogError::TooFew {
                source_name: source,
                samples: len,
                needed: MIN_SAMPLES,
            });
        }
        Ok(Log {
            source,
            t0,
            dt,
            len,
            columns: map,
        })
    }

    /// Reads a log file: MCAP (by its magic bytes or a `.mcap` extension) or CSV, with
    /// `columns` mapping the file's names onto [`Signal`]s (empty: the file uses `wmr`'s
    /// trace names).
    pub fn read(path: &Path, columns: &ColumnMap) -> Result<Log, LogError> {
        if mcap::is_mcap(path)? {
            mcap::read(path, columns)
        } else {
            csv::read(path, columns)
        }
    }

    /// The file (or `<array>`) it came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The number of samples.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether it has no samples (never, for a constructed log).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The time step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The time of sample `k` (s).
    pub fn time(&self, k: usize) -> f64 {
        self.t0 + k as f64 * self.dt
    }

    /// The samples of `signal`, if the log has it.
    pub fn get(&self, signal: Signal) -> Option<&[f64]> {
        self.columns.get(&signal).map(Vec::as_slice)
    }

    /// The signals it holds, in [`Signal::ALL`] order.
    pub fn signals(&self) -> impl Iterator<Item = Signal> + '_ {
        self.columns.keys().copied()
    }

    /// The signals it holds, comma separated (for messages).
    pub fn signal_list(&self) -> String {
        self.signals()
            .map(Signal::name)
            .collect::<Vec<_>>()
            .join(", ")
    }
}
