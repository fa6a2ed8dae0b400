//! The tuned comparison (`compare --tuned`): every torque law of the catalog, with the
//! paper's backstepping, tuned by [`Tuner`] on the `paper` and `limited` scenarios with one
//! objective, one budget and the same training draws for every law, then its default and
//! tuned gains scored on held-out validation draws.
//!
//! The objective, the same for every law: over the post-transient window (15-30 s), the mean
//! over the draws of `1000 rms_position + 1e-4 torque_tv` (RMS position error in mm, plus
//! 1 mm per 10 000 N m of applied-torque total variation). The penalty is small for a smooth
//! law (~100 N m, 0.01 mm) and about the size of the error for a chattering `sgn` law
//! (~15 000 N m, 1.5 mm), so no law can buy micrometres with ever larger switching gains. A
//! draw that diverges (2 m off the path) makes the candidate infeasible.

pub mod page;

use super::Case;
use crate::error::StudyError;
use crate::progress::Progress;
use crate::tune::{self, metric_names, Draws, Evaluation, Outcome, Problem, Report, Scores};
use crate::tune::{TuneObserver, Tuner};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fmt::Write as _;
use wmr_core::catalog::{self, Kind};
use wmr_core::tune::{Objective, Parameter, Tune, Validation};
use wmr_core::{ConfigError, DynamicLaw};
use wmr_report::ResultDir;

/// The scenarios of the tuned comparison (names of [`super::cases`]).
pub const SCENARIOS: [&str; 2] = ["paper", "limited"];

/// The objective's weights: position error in mm, torque total variation.
pub const WEIGHTS: [(&str, f64); 2] = [("rms_position", 1000.0), ("torque_tv", 1e-4)];

/// The largest number of draws or evaluations a flag accepts.
const MAX_COUNT: u64 = 1_000_000;

/// The budget and draws of the comparison, the same for every law.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Objective evaluations per law and scenario, the default gains first.
    pub budget: u64,
    /// Training draws.
    pub runs: u64,
    /// Seed of the training draws and of the optimizer; the validation draws use `seed + 1`.
    pub seed: u64,
    /// Held-out validation draws.
    pub validation_runs: u64,
    /// Worker threads [default: one per core]; the results do not depend on it.
    pub threads: Option<usize>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            budget: 100,
            runs: 16,
            seed: 1,
            validation_runs: 32,
            threads: None,
        }
    }
}

impl Settings {
    /// Refuses a count outside `1..=1000000` or a bad thread count, naming the flag.
    pub fn check(&self) -> Result<(), StudyError> {
        for (flag, v, what) in [
            (
                "--budget",
                self.budget,
                "objective evaluations per law and scenario",
            ),
            ("--runs", self.runs, "training draws"),
            (
                "--validation-runs",
                self.validation_runs,
                "validation draws",
            ),
        ] {
            if !(1..=MAX_COUNT).contains(&v) {
                return Err(ConfigError::whole(format!(
                    "{flag} {v}: give 1 to {MAX_COUNT} {what}"
                ))
                .into());
            }
        }
        if self.seed == u64::MAX {
            return Err(ConfigError::whole(format!(
                "--seed {}: the validation draws use seed + 1; give a seed below {}",
                self.seed,
                u64::MAX
            ))
            .into());
        }
        crate::montecarlo::check_threads(self.threads)
    }

    /// The training draws.
    pub fn training(&self) -> Draws {
        Draws {
            runs: self.runs,
            seed: self.seed,
        }
    }

    /// The held-out draws.
    pub fn validation(&self) -> Draws {
        Draws {
            runs: self.validation_runs,
            seed: self.seed + 1,
        }
    }
}

/// One law tuned on one scenario.
pub struct Entry {
    /// The scenario's name in [`super::cases`].
    pub case: &'static str,
    /// The law's example name in the catalog.
    pub law: &'static str,
    /// The `[tune]` problem (the scenario with the law at its default gains).
    pub problem: Problem,
    /// Every evaluation of the search, and the best.
    pub outcome: Outcome,
    /// Default (initial) and tuned gains on the training and validation draws.
    pub report: Report,
}

impl Entry {
    /// The file name stem of this entry's files: `paper-smdc`.
    pub fn stem(&self) -> String {
        format!("{}-{}", self.case, self.law)
    }
}

/// The parameters the catalog registers for the torque-law example `name` (its
/// `register_plugin!`'s `tune [..]`), as paths into a scenario (`dynamic.beta`), or `None`
/// when the example registers none.
pub fn parameters(name: &str) -> Option<Vec<Parameter>> {
    let ranges = catalog::of_kind(Kind::DynamicLaw)
        .into_iter()
        .flat_map(|p| (p.examples)())
        .find(|e| e.name == name)?
        .tunable;
    (!ranges.is_empty()).then(|| {
        ranges
            .iter()
            .map(|r| Parameter {
                path: format!("{}.{}", Kind::DynamicLaw.section(), r.path),
                low: r.low,
                high: r.high,
                scale: r.scale,
            })
            .collect()
    })
}

/// The laws of `laws` that register tunable ranges, and the names of those that do not
/// (which the tuned comparison skips, with a note).
pub fn tunable<L: Clone>(
    laws: &[(&'static str, L)],
) -> (Vec<(&'static str, L)>, Vec<&'static str>) {
    let (with, without): (Vec<_>, Vec<_>) = laws
        .iter()
        .cloned()
        .partition(|(n, _)| parameters(n).is_some());
    (with, without.into_iter().map(|(n, _)| n).collect())
}

/// The `[tune]` problem of `law` on `case`: the law's parameters of [`tunable`], the shared
/// objective, the settings' budget and draws.
pub fn problem(
    case: &Case,
    name: &str,
    law: Box<dyn DynamicLaw>,
    settings: &Settings,
) -> Result<Problem, StudyError> {
    let parameters = parameters(name).ok_or_else(|| {
        ConfigError::whole(format!(
            "the torque law `{name}` registers no tunable ranges; end its example in \
             register_plugin! with `; tune [\"gain\": log(low, high), ..]`"
        ))
    })?;
    let mut s = case.scenario.clone();
    s.name = format!("{}-{name}-tuned", case.name);
    s.description = format!(
        "compare --tuned: backstepping + {name} on the `{}` scenario ({})",
        case.name, case.what
    );
    s.dynamic = law;
    let window = s
        .windows
        .first()
        .map(|w| w.name.clone())
        .ok_or_else(|| ConfigError::whole("a compare case has no window"))?;
    s.tune = Some(Tune {
        parameters,
        objective: Objective {
            window,
            aggregate: Default::default(),
            weights: WEIGHTS.iter().map(|(m, w)| (m.to_string(), *w)).collect(),
        },
        constraints: Vec::new(),
        runs: settings.runs,
        seed: settings.seed,
        budget: settings.budget,
        validation: Some(Validation {
            runs: settings.validation_runs,
            seed: settings.validation().seed,
        }),
    });
    Problem::new(&s).map_err(|e| match e {
        StudyError::Config(c) => StudyError::Config(c.within(&format!("{}/{name}", case.name))),
        e => e,
    })
}

/// Counts the evaluations on a progress bar.
struct Tick<'a>(&'a dyn Progress);

impl TuneObserver for Tick<'_> {
    fn evaluated(&mut self, _: &Evaluation, _: &Evaluation) {
        self.0.advance(1);
    }
}

/// Tunes every law on every case of [`SCENARIOS`] in `cases`, one after the other (each
/// search spreads its candidates x draws over the threads); entries in (case, law) order.
pub fn run(
    cases: &[Case],
    laws: &[(&'static str, Box<dyn DynamicLaw>)],
    settings: &Settings,
    progress: &dyn Progress,
) -> Result<Vec<Entry>, StudyError> {
    settings.check()?;
    let picked: Vec<&Case> = cases
        .iter()
        .filter(|c| SCENARIOS.contains(&c.name))
        .collect();
    let problems = picked
        .iter()
        .flat_map(|c| laws.iter().map(move |(n, l)| (*c, *n, l)))
        .map(|(c, n, l)| Ok((c.name, n, problem(c, n, l.clone(), settings)?)))
        .collect::<Result<Vec<_>, StudyError>>()?;
    progress.start(problems.len() as u64 * settings.budget, "evaluations");
    let mut entries = Vec::new();
    for (case, law, problem) in problems {
        let mut tick = Tick(progress);
        let outcome = Tuner::new(&problem)
            .threads(settings.threads)
            .observe(&mut tick)
            .run()?;
        // A search that stops early leaves its budget's remainder unticked.
        progress.advance(settings.budget.saturating_sub(outcome.history.len() as u64));
        let report = Report::new(&problem, &outcome, settings.threads)?;
        entries.push(Entry {
            case,
            law,
            problem,
            outcome,
            report,
        });
    }
    progress.finish();
    Ok(entries)
}

/// The four score sets of an entry: (gains, draws, scores).
fn sides(e: &Entry) -> [(&'static str, &'static str, &Scores); 4] {
    let r = &e.report;
    [
        ("default", "training", &r.initial.1),
        ("default", "validation", &r.initial.2),
        ("tuned", "training", &r.tuned.1),
        ("tuned", "validation", &r.tuned.2),
    ]
}

/// `tuned.csv`: per scenario, law, gains (default or tuned) and draws (training or
/// validation): the objective and every metric of the post-transient window (SI units).
pub fn write_csv<W: std::io::Write>(entries: &[Entry], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    let mut header: Vec<String> = ["scenario", "law", "gains", "draws", "runs", "seed"]
        .map(String::from)
        .into();
    header.extend(["feasible", "diverged", "objective"].map(String::from));
    header.extend(metric_names());
    header.push("evaluations".into());
    w.write_record(&header)?;
    for e in entries {
        for (gains, draws, s) in sides(e) {
            let d = if draws == "training" {
                e.problem.training()
            } else {
                e.problem.validation()
            };
            let mut row = vec![
                e.case.to_string(),
                e.law.to_string(),
                gains.to_string(),
                draws.to_string(),
                d.runs.to_string(),
                d.seed.to_string(),
                s.feasible().to_string(),
                s.diverged.to_string(),
                s.objective.to_string(),
            ];
            row.extend(s.metrics.iter().map(|v| v.to_string()));
            row.push(e.outcome.history.len().to_string());
            w.write_record(&row)?;
        }
    }
    w.flush()
}

/// `gains.csv`: per scenario, law and parameter: the bounds, the default and the tuned value.
pub fn write_gains<W: std::io::Write>(entries: &[Entry], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "scenario",
        "law",
        "parameter",
        "low",
        "high",
        "scale",
        "default",
        "tuned",
    ])?;
    for e in entries {
        for (k, p) in e.problem.tune.parameters.iter().enumerate() {
            w.write_record([
                e.case.to_string(),
                e.law.to_string(),
                p.path.clone(),
                p.low.to_string(),
                p.high.to_string(),
                format!("{:?}", p.scale).to_lowercase(),
                e.report.initial.0[k].to_string(),
                e.report.tuned.0[k].to_string(),
            ])?;
        }
    }
    w.flush()
}

/// A number of the JSON file: finite as a number, else `"NaN"`, `"inf"` (never a null).
fn num(v: f64) -> Value {
    if v.is_finite() {
        json!(v)
    } else {
        json!(v.to_string())
    }
}

fn scores_json(s: &Scores) -> Value {
    let metrics: serde_json::Map<String, Value> = metric_names()
        .into_iter()
        .zip(&s.metrics)
        .map(|(n, v)| (n, num(*v)))
        .collect();
    json!({
        "feasible": s.feasible(),
        "diverged": s.diverged,
        "objective": num(s.objective),
        "metrics": metrics,
        "refused": s.refused,
    })
}

/// `tuned.json`: the settings, the objective, and per entry its parameters (bounds, default,
/// tuned) and the default and tuned scores on the training and validation draws. The HTML
/// report's numbers point into it.
pub fn json(entries: &[Entry], settings: &Settings) -> String {
    let list: Vec<Value> = entries
        .iter()
        .map(|e| {
            let parameters: Vec<Value> = e
                .problem
                .tune
                .parameters
                .iter()
                .enumerate()
                .map(|(k, p)| {
                    json!({
                        "path": p.path,
                        "low": num(p.low),
                        "high": num(p.high),
                        "default": num(e.report.initial.0[k]),
                        "tuned": num(e.report.tuned.0[k]),
                    })
                })
                .collect();
            let mut side: BTreeMap<&str, BTreeMap<&str, Value>> = BTreeMap::new();
            for (gains, draws, s) in sides(e) {
                side.entry(gains).or_default().insert(draws, scores_json(s));
            }
            json!({
                "scenario": e.case,
                "law": e.law,
                "evaluations": e.outcome.history.len(),
                "best_evaluation": e.outcome.best().index,
                "stopped_early": e.outcome.stopped_early,
                "scenario_file": format!("scenarios/{}.toml", e.stem()),
                "parameters": parameters,
                "default": side["default"],
                "tuned": side["tuned"],
            })
        })
        .collect();
    let out = json!({
        "budget": settings.budget,
        "training": settings.training(),
        "validation": settings.validation(),
        "objective": {
            "window": entries.first().map(|e| e.problem.tune.objective.window.clone()),
            "aggregate": "mean",
            "weights": WEIGHTS.iter().map(|(m, w)| (m.to_string(), num(*w))).collect::<serde_json::Map<_, _>>(),
        },
        "entries": list,
    });
    serde_json::to_string_pretty(&out).expect("plain data") + "\n"
}

/// `name = default -> tuned` for each parameter, the path's last key as the name.
pub fn gains_text(e: &Entry) -> String {
    e.problem
        .tune
        .parameters
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let name = p.path.rsplit('.').next().unwrap_or(&p.path);
            format!(
                "{name} {} -> {}",
                short(e.report.initial.0[k]),
                short(e.report.tuned.0[k])
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Four significant digits.
fn short(v: f64) -> String {
    format!("{}", format!("{v:.3e}").parse::<f64>().unwrap_or(v))
}

/// The objective and metrics cells of one score set, as text; `-` for what a refused or
/// diverged candidate lacks.
fn cells(s: &Scores) -> Vec<String> {
    let m = |name: &str| {
        metric_names()
            .iter()
            .position(|n| n == name)
            .map_or(f64::NAN, |i| s.metrics[i])
    };
    let show = |v: f64, scale: f64, d: usize| {
        if v.is_finite() {
            format!("{:.*}", d, v * scale)
        } else {
            "-".to_string()
        }
    };
    vec![
        show(s.objective, 1.0, 4),
        show(m("rms_position"), 1e3, 4),
        show(m("max_position"), 1e3, 3),
        show(m("torque_tv"), 1.0, 1),
        show(m("peak_torque"), 1.0, 2),
        show(m("success_probability"), 100.0, 0),
        s.diverged.to_string(),
    ]
}

/// The columns of [`markdown`] after law and gains.
pub const COLUMNS: [&str; 8] = [
    "objective (training)",
    "objective (validation)",
    "RMS e_p (mm)",
    "max e_p (mm)",
    "torque TV (N m)",
    "peak abs tau (N m)",
    "success (%)",
    "diverged draws",
];

/// The table as markdown, one section per scenario: per law, the default and the tuned gains
/// with the training objective and every validation metric (post-transient window, mean over
/// the draws).
pub fn markdown(cases: &[Case], entries: &[Entry], settings: &Settings) -> String {
    let mut out = String::new();
    let (t, v) = (settings.training(), settings.validation());
    let spec = entries
        .first()
        .map(|e| e.problem.spec.clone())
        .unwrap_or_default();
    let _ = writeln!(
        out,
        "Objective: mean over the draws of 1000 rms_position + 1e-4 torque_tv after {} s; {} \
         evaluations per law on {} training draws (seed {}); metrics on {} validation draws \
         (seed {}), means over the draws; success: max error after {} s below {} m.",
        super::AFTER,
        settings.budget,
        t.runs,
        t.seed,
        v.runs,
        v.seed,
        spec.transient,
        spec.threshold,
    );
    for case in cases.iter().filter(|c| SCENARIOS.contains(&c.name)) {
        let _ = writeln!(out, "\n### {} ({}), tuned\n", case.name, case.what);
        let _ = writeln!(out, "| law | gains | {} |", COLUMNS.join(" | "));
        let _ = writeln!(out, "|---|---|{}", "---:|".repeat(COLUMNS.len()));
        for e in entries.iter().filter(|e| e.case == case.name) {
            let r = &e.report;
            for (label, train, val) in [
                ("default", &r.initial.1, &r.initial.2),
                ("tuned", &r.tuned.1, &r.tuned.2),
            ] {
                let gains = if label == "tuned" {
                    gains_text(e)
                } else {
                    "default".to_string()
                };
                let mut row = vec![e.law.to_string(), gains, cells(train)[0].clone()];
                row.extend(cells(val));
                let _ = writeln!(out, "| {} |", row.join(" | "));
            }
        }
    }
    out
}

/// Stages every file of the tuned comparison into `dir`: `tuned.csv`, `gains.csv`,
/// `tuned.md`, `tuned.json`, `scenarios/<scenario>-<law>.toml` (the complete scenario at the
/// tuned gains, with its `[tune]` table, for `wmr run`, `wmr montecarlo` or `wmr tune`) and
/// `history/<scenario>-<law>.csv` (every evaluation of the search).
pub fn write(
    dir: &ResultDir,
    cases: &[Case],
    entries: &[Entry],
    settings: &Settings,
) -> Result<(), StudyError> {
    let mut f = dir.create("tuned.csv")?;
    write_csv(entries, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let mut f = dir.create("gains.csv")?;
    write_gains(entries, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    dir.write("tuned.md", markdown(cases, entries, settings).as_bytes())?;
    dir.write("tuned.json", json(entries, settings).as_bytes())?;
    for e in entries {
        let s = e
            .problem
            .scenario_at(&e.outcome.best().parameters)
            .map_err(|err| err.within(&e.stem()))?;
        dir.write(
            &format!("scenarios/{}.toml", e.stem()),
            s.to_toml().as_bytes(),
        )?;
        let mut f = dir.create(&format!("history/{}.csv", e.stem()))?;
        tune::write_history(&e.problem, &e.outcome, &mut f)
            .map_err(StudyError::io(f.path().to_path_buf()))?;
        f.finish()?;
    }
    Ok(())
}
