//! The metrics of runs beyond the paper's robot: how far the estimate the laws saw was from
//! the truth (and, for an estimator with a covariance, its NEES), and the RMS and peak of the
//! plant's internal states and outputs (motor currents, slip). Reported only for runs that
//! have them, so a run of the paper's plant reports what it always did.

use super::{number, ErrorStats};
use crate::sim::Sample;
use serde::Serialize;

/// How far the estimate was from the truth over a window.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EstimationStats {
    /// The estimated position's distance from the true one, `|(x_hat, y_hat) - (x, y)|` (m).
    pub position: ErrorStats,
    /// The estimated heading's error, `|wrap(phi_hat - phi)|` (rad).
    pub heading: ErrorStats,
    /// The mean normalized estimation error squared of the pose (3 degrees of freedom:
    /// consistent near 3), `"NaN"` for an estimator without a covariance.
    #[serde(serialize_with = "number")]
    pub nees: f64,
}

/// RMS and peak of one of the plant's internal states or outputs over a window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SignalStats {
    /// The trace column's name (`i_r`, `slip_r`...).
    pub name: String,
    /// `sqrt(mean s_k^2)`.
    #[serde(serialize_with = "number")]
    pub rms: f64,
    /// `max_k |s_k|`.
    #[serde(serialize_with = "number")]
    pub peak: f64,
}

/// Sum of squares, sum and max of one error signal.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct ErrorAcc {
    pub(super) sum2: f64,
    pub(super) sum: f64,
    pub(super) max: f64,
}

impl ErrorAcc {
    #[inline]
    pub(super) fn add(&mut self, e: f64) {
        self.sum2 += e * e;
        self.sum += e;
        self.max = self.max.max(e);
    }

    /// The statistics over `n` samples `h` apart (NaN without samples).
    pub(super) fn stats(&self, n: u64, h: f64) -> ErrorStats {
        if n == 0 {
            return ErrorStats {
                rms: f64::NAN,
                max: f64::NAN,
                iae: f64::NAN,
                ise: f64::NAN,
            };
        }
        ErrorStats {
            rms: (self.sum2 / n as f64).sqrt(),
            max: self.max,
            iae: self.sum * h,
            ise: self.sum2 * h,
        }
    }
}

/// The estimation accumulator of one window.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct EstimationAcc {
    position: ErrorAcc,
    heading: ErrorAcc,
    nees_sum: f64,
    nees_n: u64,
}

impl EstimationAcc {
    #[inline]
    pub(super) fn add(&mut self, s: &Sample) {
        let (p, q) = (&s.seen.pose, &s.state.pose);
        self.position.add((p.x - q.x).hypot(p.y - q.y));
        self.heading
            .add(wmr_controllers::wrap_angle(p.phi - q.phi).abs());
        if let Some(nees) = s.estimate.and_then(|e| crate::sensing::nees(e, q)) {
            self.nees_sum += nees;
            self.nees_n += 1;
        }
    }

    pub(super) fn stats(&self, n: u64, h: f64) -> EstimationStats {
        EstimationStats {
            position: self.position.stats(n, h),
            heading: self.heading.stats(n, h),
            nees: if self.nees_n == 0 {
                f64::NAN
            } else {
                self.nees_sum / self.nees_n as f64
            },
        }
    }
}

/// Sum of squares and peak of every internal state and output of one window.
#[derive(Clone, Debug, Default)]
pub(super) struct SignalAcc {
    sum2: Vec<f64>,
    peak: Vec<f64>,
}

impl SignalAcc {
    /// Room for `n` signals (allocated at the start of a run, not per sample).
    pub(super) fn new(n: usize) -> Self {
        Self {
            sum2: vec![0.0; n],
            peak: vec![0.0; n],
        }
    }

    #[inline]
    pub(super) fn add(&mut self, s: &Sample) {
        let values = s.internal.iter().chain(s.outputs);
        for ((v, sum2), peak) in values.zip(&mut self.sum2).zip(&mut self.peak) {
            *sum2 += v * v;
            *peak = peak.max(v.abs());
        }
    }

    pub(super) fn stats(&self, names: &[&'static str], n: u64) -> Vec<SignalStats> {
        names
            .iter()
            .zip(self.sum2.iter().zip(&self.peak))
            .map(|(name, (sum2, peak))| SignalStats {
                name: name.to_string(),
                rms: if n == 0 {
                    f64::NAN
                } else {
                    (sum2 / n as f64).sqrt()
                },
                peak: if n == 0 { f64::NAN } else { *peak },
            })
            .collect()
    }
}
