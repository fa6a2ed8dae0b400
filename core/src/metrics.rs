//! Run metrics over the whole run and over named windows, accumulated online.
//!
//! Over the samples `t_k` of a window (both ends included), with `h` the control period:
//! RMS `sqrt(mean e^2)`, max `max |e|`, IAE `sum |e| h`, ISE `sum e^2 h` of the position error
//! `sqrt(e1^2 + e2^2)` and of `e3`; torque total variation `sum |u_k - u_{k-1}|` over both
//! channels (pairs of consecutive samples inside the window); control energy `sum |u|^2 h`;
//! peak `max |u_i|`.

use crate::error::{non_negative, ConfigError, Field};
use crate::sim::{Observer, RunInfo, Sample};
use serde::{Deserialize, Serialize};
use wmr_controllers::Vec2;

/// A named time window `[start, end]` (s) over which metrics are also reported.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Window {
    pub name: String,
    pub start: f64,
    pub end: f64,
}

impl Window {
    pub fn new(name: &str, start: f64, end: f64) -> Self {
        Self {
            name: name.to_string(),
            start,
            end,
        }
    }

    /// Checks the bounds against the run's final time.
    pub fn validate(&self, t_end: f64) -> Result<(), ConfigError> {
        non_negative(Field::key("start"), self.start, "the window start")?;
        if !(self.end > self.start && self.end <= t_end * (1.0 + 1e-12)) {
            return Err(ConfigError::at(
                "end",
                format!(
                    "window `{}` needs start < end <= t_end = {t_end}, got [{}, {}]",
                    self.name, self.start, self.end
                ),
            ));
        }
        Ok(())
    }

    fn contains(&self, t: f64) -> bool {
        let tol = 1e-9 * (1.0 + t.abs());
        t >= self.start - tol && t <= self.end + tol
    }
}

/// RMS, max, IAE and ISE of one error signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ErrorStats {
    pub rms: f64,
    pub max: f64,
    pub iae: f64,
    pub ise: f64,
}

/// All metrics of one window.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct WindowMetrics {
    pub name: String,
    pub start: f64,
    pub end: f64,
    /// Samples that fell in the window.
    pub samples: u64,
    /// Position error `sqrt(e1^2 + e2^2)` (m).
    pub position: ErrorStats,
    /// Heading error `e3` (rad).
    pub heading: ErrorStats,
    /// `sum_k |u_k - u_{k-1}|` over both channels (N m for torques).
    pub torque_tv: f64,
    /// `sum_k |u_k|^2 h` (N^2 m^2 s for torques).
    pub energy: f64,
    /// `max_k max_i |u_i|` (N m for torques).
    pub peak_torque: f64,
}

#[derive(Clone, Debug, Default)]
struct Acc {
    n: u64,
    sum_e2: f64,
    sum_e: f64,
    max_e: f64,
    sum_h2: f64,
    sum_h: f64,
    max_h: f64,
    tv: f64,
    energy: f64,
    peak: f64,
    last_u: Option<Vec2>,
}

/// An observer that accumulates [`WindowMetrics`] for the whole run (window `all`) and for
/// each named window, without storing the trace.
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    windows: Vec<Window>,
    acc: Vec<Acc>,
    h: f64,
}

impl Metrics {
    /// Metrics over the whole run, plus the given windows.
    pub fn new(windows: &[Window]) -> Self {
        let mut all = vec![Window::new("all", 0.0, f64::INFINITY)];
        all.extend_from_slice(windows);
        Self {
            acc: vec![Acc::default(); all.len()],
            windows: all,
            h: 0.0,
        }
    }

    /// The metrics of every window, `all` first, as seen so far.
    pub fn results(&self) -> Vec<WindowMetrics> {
        self.windows
            .iter()
            .zip(&self.acc)
            .map(|(w, a)| {
                let n = a.n.max(1) as f64;
                WindowMetrics {
                    name: w.name.clone(),
                    start: w.start,
                    end: w.end,
                    samples: a.n,
                    position: ErrorStats {
                        rms: (a.sum_e2 / n).sqrt(),
                        max: a.max_e,
                        iae: a.sum_e * self.h,
                        ise: a.sum_e2 * self.h,
                    },
                    heading: ErrorStats {
                        rms: (a.sum_h2 / n).sqrt(),
                        max: a.max_h,
                        iae: a.sum_h * self.h,
                        ise: a.sum_h2 * self.h,
                    },
                    torque_tv: a.tv,
                    energy: a.energy,
                    peak_torque: a.peak,
                }
            })
            .collect()
    }

    /// The metrics of the window called `name`.
    pub fn window(&self, name: &str) -> Option<WindowMetrics> {
        self.results().into_iter().find(|w| w.name == name)
    }
}

impl Observer for Metrics {
    fn start(&mut self, info: &RunInfo) {
        self.h = info.control_period;
        self.acc.iter_mut().for_each(|a| *a = Acc::default());
    }

    fn observe(&mut self, s: &Sample) {
        let e = s.error.position();
        let eh = s.error.e3.abs();
        let u = s.u;
        for (w, a) in self.windows.iter().zip(self.acc.iter_mut()) {
            if !w.contains(s.t) {
                continue;
            }
            a.n += 1;
            a.sum_e2 += e * e;
            a.sum_e += e;
            a.max_e = a.max_e.max(e);
            a.sum_h2 += eh * eh;
            a.sum_h += eh;
            a.max_h = a.max_h.max(eh);
            a.energy += u.norm_squared() * self.h;
            a.peak = a.peak.max(u[0].abs()).max(u[1].abs());
            if let Some(last) = a.last_u {
                a.tv += (u[0] - last[0]).abs() + (u[1] - last[1]).abs();
            }
            a.last_u = Some(u);
        }
    }
}
