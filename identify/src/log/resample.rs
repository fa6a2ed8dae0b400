//! Non-uniform samples onto one time base: [`Log::from_samples`].
//!
//! A file gives one or more [`Stream`]s, each on its own times (a CSV one, an MCAP one per
//! topic). They are checked (finite, increasing time without a gap, finite values, at least
//! [`MIN_SAMPLES`] samples in the first stream and two in the others) and put on one
//! uniform base `t_k = t0 + k dt`: `dt` is the median step of the first stream (the
//! odometry of an MCAP), `t0` the latest first time of the streams, and the base ends at
//! the earliest last time. A first stream already uniform (every time within [`SNAP`]
//! steps of `t0 + k dt`, `dt` its mean step) keeps its own samples and times. On the base,
//! commands ([`Signal::is_command`]) are held from their latest sample (zero-order hold, as
//! the robot applied them); measurements are interpolated linearly between the two samples
//! around; `phi` is unwrapped (made continuous, steps within (-pi, pi]) first and stays
//! unwrapped.

use crate::log::{Log, LogError, MIN_SAMPLES};
use crate::signal::Signal;
use std::f64::consts::PI;
use wmr_core::error::Shown;

/// A step longer than this many median steps is a gap, and refused: a resampled value
/// across it would be invented.
pub const GAP_FACTOR: f64 = 4.0;

/// A time within this fraction of a step of a base time counts as at it (for a command
/// sample held from there, and for a stream to count as already uniform).
pub const SNAP: f64 = 1e-4;

/// One source's samples on its own times: a CSV's rows, or one MCAP topic's messages.
#[derive(Clone, Debug, PartialEq)]
pub struct Stream {
    /// How its rows are named in messages, before the row's number: `line` (a CSV),
    /// `` `/odom` message `` (an MCAP topic).
    pub row_name: String,
    /// The user's number of each sample (a CSV's line, a message's index on its topic).
    pub rows: Vec<usize>,
    /// The time of each sample (s).
    pub time: Vec<f64>,
    /// Its signals, each as long as `time`.
    pub columns: Vec<Column>,
}

/// One signal of a [`Stream`].
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The signal it holds.
    pub signal: Signal,
    /// Its name as the user knows it (a CSV's header name, a message's field).
    pub name: String,
    /// Its samples.
    pub values: Vec<f64>,
}

impl Stream {
    /// Where sample `i` is, as the user finds it (`line 17`).
    fn place(&self, i: usize) -> String {
        format!("{} {}", self.row_name, self.rows[i])
    }
}

impl Log {
    /// A log from samples on non-uniform times (see the [module](self)): the first stream
    /// gives the time step; refused, naming the place, for a time that is not finite or not
    /// increasing, a gap (a step over [`GAP_FACTOR`] median steps), a value that is not
    /// finite, fewer than [`MIN_SAMPLES`] samples, a signal given twice, or streams without
    /// a common time.
    pub fn from_samples(source: &str, mut streams: Vec<Stream>) -> Result<Log, LogError> {
        let source = wmr_core::error::printable(source);
        let columns_error = |message: String| LogError::Columns {
            source_name: source.clone(),
            message,
        };
        if streams.first().is_none_or(|s| s.columns.is_empty()) {
            return Err(columns_error(
                "holds no signal to identify from; name its columns with --columns".into(),
            ));
        }
        let mut seen: Vec<(Signal, String)> = Vec::new();
        for (i, stream) in streams.iter().enumerate() {
            check(&source, stream, if i == 0 { MIN_SAMPLES } else { 2 })?;
            for c in &stream.columns {
                if let Some((_, first)) = seen.iter().find(|(s, _)| *s == c.signal) {
                    return Err(columns_error(format!(
                        "`{}` is given by both `{first}` and `{}`; keep one",
                        c.signal, c.name
                    )));
                }
                seen.push((c.signal, c.name.clone()));
            }
        }
        for stream in &mut streams {
            for c in &mut stream.columns {
                if c.signal == Signal::Phi {
                    unwrap(&mut c.values);
                }
            }
        }
        let base = &streams[0];
        let dt = median_step(&base.time);
        let start = streams.iter().map(|s| s.time[0]).fold(f64::MIN, f64::max);
        let end = streams
            .iter()
            .map(|s| s.time[s.time.len() - 1])
            .fold(f64::MAX, f64::min);
        if end < start {
            return Err(columns_error(format!(
                "its topics share no time: the latest starts at t = {}, the earliest ends at \
                 t = {}; record them together",
                Shown(start),
                Shown(end)
            )));
        }
        let (t0, dt, len) = match uniform_step(&base.time) {
            // Already uniform: the base's own samples within [start, end].
            Some(step) => {
                let first = ((start - base.time[0]) / step - SNAP).ceil().max(0.0) as usize;
                let last = ((end - base.time[0]) / step + SNAP).floor() as usize;
                (base.time[0] + first as f64 * step, step, last + 1 - first)
            }
            None => (start, dt, ((end - start) / dt + SNAP).floor() as usize + 1),
        };
        let grid: Vec<f64> = (0..len).map(|k| t0 + k as f64 * dt).collect();
        let mut out = Vec::new();
        for stream in &streams {
            for c in &stream.columns {
                let values = if c.signal.is_command() {
                    hold(&stream.time, &c.values, &grid, SNAP * dt)
                } else {
                    interpolate(&stream.time, &c.values, &grid, SNAP * dt)
                };
                out.push((c.signal, values));
            }
        }
        Log::uniform(&source, t0, dt, out)
    }
}

/// Refuses a stream whose time is not finite, not increasing or has a gap, that has a value
/// not finite, or fewer than `least` samples (at least 2).
fn check(source: &str, stream: &Stream, least: usize) -> Result<(), LogError> {
    let n = stream.time.len();
    if stream.rows.len() != n || stream.columns.iter().any(|c| c.values.len() != n) {
        return Err(LogError::Columns {
            source_name: source.into(),
            message: format!(
                "{} rows: its times, row numbers and columns differ in length",
                stream.row_name
            ),
        });
    }
    let step_error = |i: usize, message: String| LogError::Step {
        source_name: source.into(),
        place: stream.place(i),
        message,
    };
    for (i, &t) in stream.time.iter().enumerate() {
        if !t.is_finite() {
            return Err(step_error(i, format!("is {t}; remove or repair the row")));
        }
        if i > 0 && t <= stream.time[i - 1] {
            return Err(step_error(
                i,
                format!(
                    "t = {} is not after t = {} at {}; sort the rows by time and remove \
                     repeated ones",
                    Shown(t),
                    Shown(stream.time[i - 1]),
                    stream.place(i - 1)
                ),
            ));
        }
    }
    for c in &stream.columns {
        if let Some(i) = c.values.iter().position(|x| !x.is_finite()) {
            return Err(LogError::Value {
                source_name: source.into(),
                place: stream.place(i),
                column: c.name.clone(),
                message: format!("is {}; remove or repair the row", c.values[i]),
            });
        }
    }
    if n < least {
        return Err(if least == MIN_SAMPLES {
            LogError::TooFew {
                source_name: source.into(),
                samples: n,
                needed: MIN_SAMPLES,
            }
        } else {
            LogError::Columns {
                source_name: source.into(),
                message: format!(
                    "{}s: {n}, too few to resample onto the base; log at least {least}",
                    stream.row_name
                ),
            }
        });
    }
    let median = median_step(&stream.time);
    for i in 1..n {
        let step = stream.time[i] - stream.time[i - 1];
        if step > GAP_FACTOR * median {
            return Err(step_error(
                i,
                format!(
                    "a gap: t jumps from {} at {} to {} ({} s, over {GAP_FACTOR} times the \
                     median step {} s); split the log at the gap or fill it",
                    Shown(stream.time[i - 1]),
                    stream.place(i - 1),
                    Shown(stream.time[i]),
                    Shown(step),
                    Shown(median)
                ),
            ));
        }
    }
    Ok(())
}

/// The median of the steps of increasing `time` (at least two samples).
fn median_step(time: &[f64]) -> f64 {
    let mut steps: Vec<f64> = time.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let m = steps.len() / 2;
    if steps.len() % 2 == 1 {
        steps[m]
    } else {
        0.5 * (steps[m - 1] + steps[m])
    }
}

/// The step of `time` when every time is within [`SNAP`] steps of `t0 + k dt`.
fn uniform_step(time: &[f64]) -> Option<f64> {
    let n = time.len();
    let dt = (time[n - 1] - time[0]) / (n - 1) as f64;
    time.iter()
        .enumerate()
        .all(|(k, &t)| (t - (time[0] + k as f64 * dt)).abs() <= SNAP * dt)
        .then_some(dt)
}

/// Makes an angle continuous: adds the multiple of `2 pi` that puts each step in (-pi, pi].
fn unwrap(angle: &mut [f64]) {
    let mut offset = 0.0;
    let mut previous = angle.first().copied().unwrap_or(0.0);
    for a in angle.iter_mut() {
        let raw = *a;
        let step = raw - previous;
        offset -= 2.0 * PI * ((step - PI) / (2.0 * PI)).ceil();
        previous = raw;
        *a = raw + offset;
    }
}

/// Zero-order hold of samples `(time, values)` at increasing `grid` times inside their
/// span: the value of the latest sample at or before each time (a sample within `snap`
/// after it counts as at it).
fn hold(time: &[f64], values: &[f64], grid: &[f64], snap: f64) -> Vec<f64> {
    let mut j = 0;
    grid.iter()
        .map(|&t| values[latest(time, &mut j, t, snap)])
        .collect()
}

/// Linear interpolation of samples `(time, values)` at increasing `grid` times inside their
/// span (a time within `snap` of a sample takes the sample's value).
fn interpolate(time: &[f64], values: &[f64], grid: &[f64], snap: f64) -> Vec<f64> {
    let mut j = 0;
    grid.iter()
        .map(|&t| {
            let i = latest(time, &mut j, t, snap);
            if (t - time[i]).abs() <= snap || i + 1 == time.len() {
                values[i]
            } else {
                let w = (t - time[i]) / (time[i + 1] - time[i]);
                values[i] + w * (values[i + 1] - values[i])
            }
        })
        .collect()
}

/// The latest sample at or before `t` (or within `snap` after it), searched onwards from
/// `*j` (the previous answer, for increasing `t`).
fn latest(time: &[f64], j: &mut usize, t: f64, snap: f64) -> usize {
    while *j + 1 < time.len() && time[*j + 1] <= t + snap {
        *j += 1;
    }
    *j
}
