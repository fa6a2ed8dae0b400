//! The lossless text of a study or a part of one ([`Study::encode`], [`Study::decode`]): what a
//! shard folder keeps and what a distributed engine ships between processes. It is JSON with
//! every `f64` in exact form ([`crate::exact`]), so a decoded study equals the encoded one bit
//! for bit, NaN and infinities included.

use crate::error::BatchError;
use crate::exact::{self, Exact};
use crate::study::{RunResult, Study};
use serde::{Deserialize, Serialize};
use wmr_core::error::printable;
use wmr_core::metrics::{ErrorStats, EstimationStats, InputStats, SignalStats};
use wmr_core::{Scenario, WindowMetrics};

/// The format tag of the text; a change of the layout changes it.
const FORMAT: &str = "wmr-montecarlo-part/1";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct PartText {
    format: String,
    scenario: String,
    definition: String,
    range: [u64; 2],
    columns: Vec<String>,
    runs: Vec<RunText>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunText {
    run: u64,
    values: Vec<Exact>,
    diverged: Option<String>,
    post: WindowText,
    all: WindowText,
}

impl RunText {
    /// The first metric of a window with samples that is not finite (`post.position[1]`),
    /// or a drawn value that is not (`values[2]`).
    fn non_finite(&self) -> Option<String> {
        if let Some(i) = self.values.iter().position(|v| !v.0.is_finite()) {
            return Some(format!("values[{i}]"));
        }
        [("post", &self.post), ("all", &self.all)]
            .into_iter()
            .filter(|(_, w)| w.samples > 0)
            .find_map(|(name, w)| {
                [
                    ("position", &w.position[..]),
                    ("heading", &w.heading[..]),
                    ("commanded", &w.commanded[..]),
                    ("applied", &w.applied[..]),
                ]
                .into_iter()
                .find_map(|(stat, v)| {
                    v.iter()
                        .position(|x| !x.0.is_finite())
                        .map(|i| format!("{name}.{stat}[{i}]"))
                })
            })
    }
}

impl From<&RunResult> for RunText {
    fn from(r: &RunResult) -> Self {
        Self {
            run: r.run,
            values: exact::all(&r.values),
            diverged: r.diverged.clone(),
            post: (&r.post).into(),
            all: (&r.all).into(),
        }
    }
}

impl From<RunText> for RunResult {
    fn from(r: RunText) -> Self {
        Self {
            run: r.run,
            values: exact::values(&r.values),
            diverged: r.diverged,
            post: r.post.into(),
            all: r.all.into(),
        }
    }
}

/// A window's metrics: `position` and `heading` as `[rms, max, iae, ise]`, `commanded` and
/// `applied` as `[tv, energy, peak]`; for a run with an estimator, `estimation` as its
/// position and heading statistics then the NEES; for a plant with internal states or
/// outputs, `signals` as `[name, [rms, peak]]`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct WindowText {
    name: String,
    start: Exact,
    end: Exact,
    samples: u64,
    position: [Exact; 4],
    heading: [Exact; 4],
    commanded: [Exact; 3],
    applied: [Exact; 3],
    #[serde(default, skip_serializing_if = "Option::is_none")]
    estimation: Option<([Exact; 4], [Exact; 4], Exact)>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    signals: Vec<(String, [Exact; 2])>,
}

impl From<&WindowMetrics> for WindowText {
    fn from(w: &WindowMetrics) -> Self {
        let e = |s: &ErrorStats| [s.rms, s.max, s.iae, s.ise].map(Exact);
        let i = |s: &InputStats| [s.tv, s.energy, s.peak].map(Exact);
        Self {
            name: w.name.clone(),
            start: Exact(w.start),
            end: Exact(w.end),
            samples: w.samples,
            position: e(&w.position),
            heading: e(&w.heading),
            commanded: i(&w.commanded),
            applied: i(&w.applied),
            estimation: w
                .estimation
                .as_ref()
                .map(|s| (e(&s.position), e(&s.heading), Exact(s.nees))),
            signals: w
                .signals
                .iter()
                .map(|s| (s.name.clone(), [Exact(s.rms), Exact(s.peak)]))
                .collect(),
        }
    }
}

impl From<WindowText> for WindowMetrics {
    fn from(w: WindowText) -> Self {
        let e = |[rms, max, iae, ise]: [Exact; 4]| ErrorStats {
            rms: rms.0,
            max: max.0,
            iae: iae.0,
            ise: ise.0,
        };
        let i = |[tv, energy, peak]: [Exact; 3]| InputStats {
            tv: tv.0,
            energy: energy.0,
            peak: peak.0,
        };
        WindowMetrics {
            name: w.name,
            start: w.start.0,
            end: w.end.0,
            samples: w.samples,
            position: e(w.position),
            heading: e(w.heading),
            commanded: i(w.commanded),
            applied: i(w.applied),
            estimation: w
                .estimation
                .map(|(position, heading, nees)| EstimationStats {
                    position: e(position),
                    heading: e(heading),
                    nees: nees.0,
                }),
            signals: w
                .signals
                .into_iter()
                .map(|(name, [rms, peak])| SignalStats {
                    name,
                    rms: rms.0,
                    peak: peak.0,
                })
                .collect(),
        }
    }
}

impl Study {
    /// The study as text that [`Study::decode`] reads back to an equal study, every number bit
    /// for bit.
    pub fn encode(&self) -> String {
        let text = PartText {
            format: FORMAT.to_string(),
            scenario: self.scenario.clone(),
            definition: self.definition.clone(),
            range: [self.range.start, self.range.end],
            columns: self.columns.clone(),
            runs: self.runs.iter().map(RunText::from).collect(),
        };
        serde_json::to_string(&text).expect("a part is plain strings and integers")
    }

    /// Reads a study back from [`Study::encode`]'s text. Refused (saying what is wrong) when
    /// the text is not such a part, is of another format version, or does not hold together:
    /// a scenario that does not load, runs that are not exactly its range, drawn values that
    /// do not match its columns.
    pub fn decode(text: &str) -> Result<Study, BatchError> {
        // `why` may quote the text (a parser's message): its control characters are escaped.
        let bad = |why: String| {
            BatchError::Parts(format!(
                "not a Monte Carlo part written by this wmr: {}; write it again with the \
                 same wmr (`wmr montecarlo --shard`, or the engine that ran it)",
                printable(&why)
            ))
        };
        let format = serde_json::from_str::<FormatOnly>(text)
            .map_err(|e| bad(e.to_string()))?
            .format;
        if format != FORMAT {
            return Err(bad(format!(
                "its format is `{format}`, this wmr reads `{FORMAT}`"
            )));
        }
        let p: PartText = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        let scenario = Scenario::from_toml(&p.definition, "the part's scenario")
            .map_err(|e| bad(e.to_string()))?;
        let spec = scenario
            .montecarlo
            .clone()
            .ok_or_else(|| bad("its scenario has no [montecarlo] table".into()))?;
        if scenario.name != p.scenario {
            return Err(bad(format!(
                "it names scenario `{}` but holds `{}`",
                p.scenario, scenario.name
            )));
        }
        if p.columns != spec.columns() {
            return Err(bad(format!(
                "its columns {:?} are not those of its [montecarlo] table {:?}",
                p.columns,
                spec.columns()
            )));
        }
        let [start, end] = p.range;
        if start > end || end > spec.runs {
            return Err(bad(format!(
                "its runs {start}..{end} are not a part of 0..{}",
                spec.runs
            )));
        }
        let indices: Vec<u64> = p.runs.iter().map(|r| r.run).collect();
        if !indices.iter().copied().eq(start..end) {
            return Err(bad(format!(
                "it should hold runs {start}..{end} in order, it holds {} runs{}",
                indices.len(),
                match (indices.first(), indices.last()) {
                    (Some(a), Some(b)) => format!(" from {a} to {b}"),
                    _ => String::new(),
                }
            )));
        }
        if let Some(r) = p.runs.iter().find(|r| r.values.len() != p.columns.len()) {
            return Err(bad(format!(
                "run {} has {} drawn values for {} columns",
                r.run,
                r.values.len(),
                p.columns.len()
            )));
        }
        for r in p.runs.iter().filter(|r| r.diverged.is_none()) {
            if let Some(field) = r.non_finite() {
                return Err(bad(format!(
                    "run {} completed but its `{field}` is not a finite number; a completed \
                     run's metrics are finite",
                    r.run
                )));
            }
        }
        Ok(Study {
            scenario: p.scenario,
            spec,
            columns: p.columns,
            definition: p.definition,
            range: start..end,
            runs: p.runs.into_iter().map(RunResult::from).collect(),
        })
    }
}

/// The format tag alone, read first so another version is named as such.
#[derive(Deserialize)]
struct FormatOnly {
    format: String,
}
