//! Run metrics over the whole run and over named windows, accumulated online.
//!
//! Over the samples `t_k` of a window (both ends included), with `h` the control period:
//! RMS `sqrt(mean e^2)`, max `max |e|`, IAE `sum |e| h`, ISE `sum e^2 h` of the position error
//! `sqrt(e1^2 + e2^2)` and of `e3`; and for the plant input, both as the law commanded it and
//! as the plant applied it (they differ when actuators saturate): total variation
//! `sum |u_k - u_{k-1}|` over both channels (pairs of consecutive samples inside the window),
//! energy `sum |u|^2 h` and peak `max |u_i|`. A window without samples has no metrics (NaN in
//! Rust, `"status": "no samples"` in JSON), never zeros.

mod extra;

pub use extra::{EstimationStats, SignalStats};

use crate::error::{non_negative, ConfigError, Field};
use crate::sim::{Observer, RunInfo, Sample};
use extra::{ErrorAcc, EstimationAcc, SignalAcc};
use serde::ser::SerializeMap;
use serde::{Deserialize, Serialize, Serializer};
use wmr_controllers::Vec2;

/// The name of the whole-run window that every [`Metrics`] reports first.
pub const ALL: &str = "all";

/// The most named windows a scenario may have.
pub const MAX_WINDOWS: usize = 1000;

/// A named time window `[start, end]` (s) over which metrics are also reported.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Window {
    /// The name metrics.json reports it under.
    pub name: String,
    /// Its first time (s).
    pub start: f64,
    /// Its last time (s).
    pub end: f64,
}

impl Window {
    /// A window `[start, end]` named `name` (checked by the scenario's validation, not here).
    pub fn new(name: &str, start: f64, end: f64) -> Self {
        Self {
            name: name.to_string(),
            start,
            end,
        }
    }

    /// Checks the window against the run: a name that is not the reserved `all`, finite bounds
    /// with `0 <= start < end <= t_end`, and at least one control sample (a multiple of `h`)
    /// inside it.
    pub fn validate(&self, t_end: f64, h: f64) -> Result<(), ConfigError> {
        crate::error::plain_name("name", &self.name)?;
        if self.name == ALL {
            return Err(ConfigError::at(
                "name",
                "`all` is the whole-run window every run reports; give this window another name",
            ));
        }
        non_negative(Field::key("start"), self.start, "the window start")?;
        if !(self.end > self.start && self.end <= t_end * (1.0 + 1e-12)) {
            return Err(ConfigError::at(
                "end",
                format!(
                    "window `{}` needs start < end <= t_end = {t_end:?}, got [{:?}, {:?}]",
                    self.name, self.start, self.end
                ),
            ));
        }
        let first = (self.start / h - 1e-9).ceil() * h;
        if !self.contains(first) {
            return Err(ConfigError::at(
                "end",
                format!(
                    "window `{}` = [{:?}, {:?}] holds no control sample (they are {h:?} s \
                     apart); widen it",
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
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ErrorStats {
    #[serde(serialize_with = "number")]
    /// Root mean square over the samples, `sqrt(mean e_k^2)`.
    pub rms: f64,
    #[serde(serialize_with = "number")]
    /// Largest absolute value, `max_k |e_k|`.
    pub max: f64,
    #[serde(serialize_with = "number")]
    /// Integral of the absolute error, `sum_k |e_k| h`.
    pub iae: f64,
    #[serde(serialize_with = "number")]
    /// Integral of the squared error, `sum_k e_k^2 h`.
    pub ise: f64,
}

/// Total variation, energy and peak of a plant input (wheel torques for a torque plant).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct InputStats {
    /// `sum_k |u_k - u_{k-1}|` over both channels (N m for torques).
    #[serde(serialize_with = "number")]
    pub tv: f64,
    /// `sum_k |u_k|^2 h` (N^2 m^2 s for torques).
    #[serde(serialize_with = "number")]
    pub energy: f64,
    /// `max_k max_i |u_i|` (N m for torques).
    #[serde(serialize_with = "number")]
    pub peak: f64,
}

/// All metrics of one window. With no samples every statistic is NaN.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowMetrics {
    /// The window's name (`all` for the whole run).
    pub name: String,
    /// Its first time (s).
    pub start: f64,
    /// Its last time (s).
    pub end: f64,
    /// Samples that fell in the window.
    pub samples: u64,
    /// Position error `sqrt(e1^2 + e2^2)` (m).
    pub position: ErrorStats,
    /// Heading error `e3` (rad).
    pub heading: ErrorStats,
    /// The input as the law commanded it.
    pub commanded: InputStats,
    /// The input as the plant applied it (after actuator saturation).
    pub applied: InputStats,
    /// How far the estimate the laws saw was from the truth, for a run with an estimator.
    pub estimation: Option<EstimationStats>,
    /// RMS and peak of the plant's internal states and outputs, in the trace's order.
    pub signals: Vec<SignalStats>,
}

impl Default for WindowMetrics {
    /// A window that saw no samples: every statistic NaN.
    fn default() -> Self {
        Metrics::new(&[]).results().remove(0)
    }
}

impl WindowMetrics {
    /// Whether any sample fell in the window.
    pub fn has_samples(&self) -> bool {
        self.samples > 0
    }
}

impl Serialize for WindowMetrics {
    /// Every field; a window without samples says so (`"status": "no samples"`) instead of
    /// giving numbers.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("name", &self.name)?;
        m.serialize_entry("start", &Number(self.start))?;
        m.serialize_entry("end", &Number(self.end))?;
        m.serialize_entry("samples", &self.samples)?;
        if self.has_samples() {
            m.serialize_entry("position", &self.position)?;
            m.serialize_entry("heading", &self.heading)?;
            m.serialize_entry("commanded", &self.commanded)?;
            m.serialize_entry("applied", &self.applied)?;
            if let Some(e) = &self.estimation {
                m.serialize_entry("estimation", e)?;
            }
            if !self.signals.is_empty() {
                m.serialize_entry("signals", &self.signals)?;
            }
        } else {
            m.serialize_entry("status", "no samples")?;
        }
        m.end()
    }
}

/// An `f64` as a JSON number, or as the string `"NaN"`, `"inf"` or `"-inf"` (JSON has no
/// non-finite numbers; a silent `null` would hide them).
pub fn number<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_finite() {
        s.serialize_f64(*v)
    } else {
        s.serialize_str(&format!("{v}"))
    }
}

/// An `f64` that serializes through [`number`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Number(pub f64);

impl Serialize for Number {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        number(&self.0, s)
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct InputAcc {
    tv: f64,
    energy: f64,
    peak: f64,
    last: Option<Vec2>,
}

impl InputAcc {
    #[inline]
    fn add(&mut self, u: &Vec2, h: f64) {
        self.energy += u.norm_squared() * h;
        self.peak = self.peak.max(u[0].abs()).max(u[1].abs());
        if let Some(last) = self.last {
            self.tv += (u[0] - last[0]).abs() + (u[1] - last[1]).abs();
        }
        self.last = Some(*u);
    }

    fn stats(&self, n: u64) -> InputStats {
        let nan = |v: f64| if n == 0 { f64::NAN } else { v };
        InputStats {
            tv: nan(self.tv),
            energy: nan(self.energy),
            peak: nan(self.peak),
        }
    }
}

#[derive(Clone, Debug, Default)]
struct Acc {
    n: u64,
    position: ErrorAcc,
    heading: ErrorAcc,
    commanded: InputAcc,
    applied: InputAcc,
}

/// An observer that accumulates [`WindowMetrics`] for the whole run (window `all`) and for
/// each named window, without storing the trace.
///
/// Beside a [`Trace`](crate::Trace) (a tuple of observers feeds both), its statistics of the
/// position error `e_p = sqrt(e1^2 + e2^2)` are those of the trace's rows: here a unicycle
/// starting 10 cm off a straight line, on which backstepping (eq 7) closes the gap.
///
/// ```
/// use wmr_core::{Metrics, Scenario, Trace, Window};
/// use wmr_laws as _; // links the `backstepping` and `passthrough` plug-ins
/// use wmr_plants as _; // and `unicycle`
///
/// let scenario = Scenario::from_toml(
///     r#"
///     name = "line"
///     sim = { t_end = 4.0, dt = 0.01 }
///     initial = { y = 0.1 }
///     plant = { type = "unicycle" }
///     reference = { type = "line", start = [0.0, 0.0], heading = 0.0, speed = 0.2 }
///     kinematic = { type = "backstepping", k1 = 10.0, k2 = 25.0, k3 = 10.0 }
///     dynamic = { type = "passthrough" }
///     "#,
///     "line.toml",
/// )?;
/// let late = Window::new("late", 2.0, 4.0);
/// let mut observers = (Trace::new(), Metrics::new(&[late]));
/// scenario.run(&mut observers)?;
/// let (trace, metrics) = observers;
///
/// let column = |name| trace.index(name).unwrap();
/// let (t, e1, e2) = (column("t"), column("e1"), column("e2"));
/// let e_p: Vec<f64> = (0..trace.len())
///     .map(|i| trace.row(i))
///     .filter(|row| row[t] >= 2.0 - 1e-9)
///     .map(|row| row[e1].hypot(row[e2]))
///     .collect();
/// let rms = (e_p.iter().map(|e| e * e).sum::<f64>() / e_p.len() as f64).sqrt();
/// let max = e_p.iter().cloned().fold(0.0, f64::max);
///
/// let w = metrics.window("late").unwrap();
/// assert_eq!(w.samples, e_p.len() as u64); // t = 2.00, 2.01, ..., 4.00
/// assert!((w.position.rms - rms).abs() <= 1e-12 * rms, "{} vs {rms}", w.position.rms);
/// assert_eq!(w.position.max, max);
/// assert!(max < 0.1 && metrics.window("all").unwrap().position.max >= 0.1);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Clone, Debug, Default)]
pub struct Metrics {
    windows: Vec<Window>,
    acc: Vec<Acc>,
    h: f64,
    /// Per window, for a run whose laws saw an estimate (empty otherwise).
    estimation: Vec<EstimationAcc>,
    /// Per window, for a plant with internal states or outputs (empty otherwise).
    plant: Vec<SignalAcc>,
    /// The plant's internal states and outputs, by name.
    signals: Vec<&'static str>,
}

impl Metrics {
    /// Metrics over the whole run, plus the given windows.
    pub fn new(windows: &[Window]) -> Self {
        let mut all = vec![Window::new(ALL, 0.0, f64::INFINITY)];
        all.extend_from_slice(windows);
        Self {
            acc: vec![Acc::default(); all.len()],
            windows: all,
            h: 0.0,
            estimation: Vec::new(),
            plant: Vec::new(),
            signals: Vec::new(),
        }
    }

    /// The metrics of every window, `all` first, as seen so far.
    pub fn results(&self) -> Vec<WindowMetrics> {
        self.windows
            .iter()
            .zip(&self.acc)
            .enumerate()
            .map(|(i, (w, a))| WindowMetrics {
                name: w.name.clone(),
                start: w.start,
                end: w.end,
                samples: a.n,
                position: a.position.stats(a.n, self.h),
                heading: a.heading.stats(a.n, self.h),
                commanded: a.commanded.stats(a.n),
                applied: a.applied.stats(a.n),
                estimation: self.estimation.get(i).map(|e| e.stats(a.n, self.h)),
                signals: self
                    .plant
                    .get(i)
                    .map_or_else(Vec::new, |p| p.stats(&self.signals, a.n)),
            })
            .collect()
    }

    /// The metrics of the window called `name`.
    pub fn window(&self, name: &str) -> Option<WindowMetrics> {
        self.results().into_iter().find(|w| w.name == name)
    }
}

impl Metrics {
    /// The estimation and plant-signal accumulators of the windows holding `s`.
    #[cold]
    fn observe_extra(&mut self, s: &Sample) {
        for (i, w) in self.windows.iter().enumerate() {
            if !w.contains(s.t) {
                continue;
            }
            if let Some(e) = self.estimation.get_mut(i) {
                e.add(s);
            }
            if let Some(p) = self.plant.get_mut(i) {
                p.add(s);
            }
        }
    }
}

impl Observer for Metrics {
    fn start(&mut self, info: &RunInfo) {
        self.h = info.control_period;
        self.acc.iter_mut().for_each(|a| *a = Acc::default());
        let windows = self.windows.len();
        self.estimation = if info.estimate.is_some() {
            vec![EstimationAcc::default(); windows]
        } else {
            Vec::new()
        };
        self.signals = info.internal.iter().chain(&info.outputs).copied().collect();
        self.plant = if self.signals.is_empty() {
            Vec::new()
        } else {
            vec![SignalAcc::new(self.signals.len()); windows]
        };
    }

    fn observe(&mut self, s: &Sample) {
        let e = s.error.position();
        let eh = s.error.e3.abs();
        for (w, a) in self.windows.iter().zip(self.acc.iter_mut()) {
            if !w.contains(s.t) {
                continue;
            }
            a.n += 1;
            a.position.add(e);
            a.heading.add(eh);
            a.commanded.add(&s.u, self.h);
            a.applied.add(&s.applied, self.h);
        }
        if !(self.estimation.is_empty() && self.plant.is_empty()) {
            self.observe_extra(s);
        }
    }
}
