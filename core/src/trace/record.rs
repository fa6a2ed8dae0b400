//! The [`Trace`] observer: one row per control sample, preallocated at the start of the run.

use super::csv;
use crate::sim::{Observer, RunInfo, Sample};
use std::io::{self, Write};

/// The first columns of every trace, in order; the plant input's two columns follow
/// (`tau_r,tau_l` for a torque plant), then, for a plant that models its actuators, the
/// applied input's (`tau_applied_r,tau_applied_l`), then the plant's internal states and
/// derived outputs by their names, then, when the laws see an estimator's estimate,
/// [`ESTIMATE_COLUMNS`] (and `nees` for an estimator with a covariance), then the laws'
/// diagnostic channels.
pub const STATE_COLUMNS: [&str; 14] = [
    "t", "x", "y", "phi", "xr", "yr", "phir", "e1", "e2", "e3", "v", "w", "vc", "wc",
];

/// The estimate's columns: what the laws saw, then the NEES of an estimate with a covariance.
pub const ESTIMATE_COLUMNS: [&str; 6] = ["x_hat", "y_hat", "phi_hat", "v_hat", "w_hat", "nees"];

/// Every sample of a run, row-major, with its column names.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Trace {
    columns: Vec<String>,
    data: Vec<f64>,
    /// Whether rows hold the applied input too.
    applied: bool,
    /// Whether rows hold the estimate, and its NEES.
    estimate: Option<bool>,
    /// Whether rows hold the plant's internal states or outputs.
    plant_columns: bool,
}

impl Trace {
    /// An empty trace; a run sets its columns.
    pub fn new() -> Self {
        Self::default()
    }

    /// Column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Number of rows recorded.
    pub fn len(&self) -> usize {
        if self.columns.is_empty() {
            0
        } else {
            self.data.len() / self.columns.len()
        }
    }

    /// Whether no row was recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[i * n..(i + 1) * n]
    }

    /// Index of a column by name.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A whole column by name (copied out; for plots and checks, not the hot path).
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index(name)?;
        Some((0..self.len()).map(|i| self.row(i)[j]).collect())
    }

    /// Writes the trace as CSV: one header row, then one row per sample, every number in the
    /// shortest form that reads back to the same `f64` (`zmij`); a non-finite value as `NaN`,
    /// `inf` or `-inf`. Rows are formatted in parallel, one block per core, and written in
    /// order through `w`.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        w.write_all(&self.header())?;
        let n = self.columns.len().max(1);
        let rows = self.data.len() / n;
        let threads = std::thread::available_parallelism()
            .map_or(1, |t| t.get())
            .clamp(1, 8)
            .min(rows.div_ceil(4096).max(1));
        let per = rows.div_ceil(threads).max(1);
        let blocks: Vec<Vec<u8>> = std::thread::scope(|scope| {
            let handles: Vec<_> = self
                .data
                .chunks(per * n)
                .map(|block| {
                    scope.spawn(move || {
                        let mut text = Vec::new();
                        csv::format_rows_into(block, n, &mut text);
                        text
                    })
                })
                .collect();
            handles
                .into_iter()
                .map(|h| h.join().unwrap_or_default())
                .collect()
        });
        for b in &blocks {
            w.write_all(b)?;
        }
        w.flush()
    }
}

impl Trace {
    /// The CSV header line (with its newline).
    pub(super) fn header(&self) -> Vec<u8> {
        let mut h = self.columns.join(",").into_bytes();
        h.push(b'\n');
        h
    }

    /// Sets the columns for a run and reserves `rows` rows.
    pub(super) fn begin(&mut self, info: &RunInfo, rows: usize) {
        let applied: &[&str] = if info.actuators {
            &info.input.applied_columns()
        } else {
            &[]
        };
        let estimate: &[&str] = match info.estimate {
            None => &[],
            Some(false) => &ESTIMATE_COLUMNS[..5],
            Some(true) => &ESTIMATE_COLUMNS,
        };
        self.columns = STATE_COLUMNS
            .iter()
            .chain(info.input.columns().iter())
            .chain(applied)
            .chain(info.internal.iter())
            .chain(info.outputs.iter())
            .chain(estimate)
            .chain(info.channels.iter())
            .map(|s| s.to_string())
            .collect();
        self.applied = info.actuators;
        self.estimate = info.estimate;
        self.plant_columns = !(info.internal.is_empty() && info.outputs.is_empty());
        self.data.clear();
        self.data.reserve_exact(rows * self.columns.len());
    }

    /// The rows recorded so far; `next` (emptied, with room for `rows` rows) takes their place.
    pub(super) fn swap_rows(&mut self, mut next: Vec<f64>, rows: usize) -> Vec<f64> {
        next.clear();
        next.reserve_exact(rows * self.columns.len());
        std::mem::replace(&mut self.data, next)
    }
}

impl Observer for Trace {
    fn start(&mut self, info: &RunInfo) {
        self.begin(info, info.samples);
    }

    fn observe(&mut self, s: &Sample) {
        let p = &s.state.pose;
        let r = &s.reference.pose;
        self.data.extend_from_slice(&[
            s.t,
            p.x,
            p.y,
            p.phi,
            r.x,
            r.y,
            r.phi,
            s.error.e1,
            s.error.e2,
            s.error.e3,
            s.state.nu[0],
            s.state.nu[1],
            s.command.nu_c[0],
            s.command.nu_c[1],
            s.u[0],
            s.u[1],
        ]);
        if self.applied {
            self.data.extend_from_slice(&[s.applied[0], s.applied[1]]);
        }
        if self.plant_columns {
            self.data.extend_from_slice(s.internal);
            self.data.extend_from_slice(s.outputs);
        }
        if let Some(covariance) = self.estimate {
            let (p, nu) = (&s.seen.pose, &s.seen.nu);
            self.data
                .extend_from_slice(&[p.x, p.y, p.phi, nu[0], nu[1]]);
            if covariance {
                let nees = s
                    .estimate
                    .and_then(|e| crate::sensing::nees(e, &s.state.pose));
                self.data.push(nees.unwrap_or(f64::NAN));
            }
        }
        self.data.extend_from_slice(&s.channels[..s.n_channels]);
    }
}
