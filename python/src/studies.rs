//! The studies, called with the GIL released and interrupted by Ctrl-C ([`interrupt`]): one
//! run (Rust laws or Python ones), a Monte Carlo study, a tuning; and the catalog of plug-ins and built-in scenarios. Results come
//! back as the CLI writes them (numpy columns of the trace, the text of `metrics.json`,
//! `runs.csv`, `summary.json`, `report.json`, `history.csv`), so they equal its files.

use crate::errors;
use crate::errors::Failure;
use crate::interrupt::{self, interrupted, Stoppable};
use crate::laws::{PyDynamic, PyKinematic, PyLaw};
use crate::scenario::{to_python, PyScenario};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::atomic::AtomicBool;
use toml::Value;
use wmr_batch::{self as mc, Flags};
use wmr_core::catalog;
use wmr_core::{Cascade, DynamicController, KinematicController, Trace};
use wmr_report::output;
use wmr_tuner::{Assessment, Problem, Tuner, Tuning};

/// One run's trace columns (names and values) and `metrics.json`.
pub type RunResult<'py> = (Vec<String>, Vec<Bound<'py, PyArray1<f64>>>, String);

/// Runs `scenario`, with the Python laws `kinematic` / `dynamic` in place of its own when
/// given; returns the trace columns and the text of `metrics.json`. Ctrl-C stops a run of
/// Rust laws at the control step under way (`KeyboardInterrupt`, `.partial` None); holding
/// `scenario` for the whole call, it refuses a law's edit of it (see `__setitem__`).
#[pyfunction]
#[pyo3(signature = (scenario, kinematic=None, dynamic=None))]
pub fn run<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    kinematic: Option<Bound<'py, PyAny>>,
    dynamic: Option<Bound<'py, PyAny>>,
) -> PyResult<RunResult<'py>> {
    let s = scenario.load()?;
    let setup = s.setup();
    let mut py_kin = PyLaw::prepare(
        py,
        kinematic.as_ref(),
        ("kinematic", "command"),
        "kinematic law's command()",
        &setup,
    )?
    .map(PyKinematic);
    let mut py_dyn = PyLaw::prepare(
        py,
        dynamic.as_ref(),
        ("dynamic", "control"),
        "dynamic law's control()",
        &setup,
    )?
    .map(PyDynamic);
    let stop = AtomicBool::new(false);
    let python_laws = py_kin.is_some() || py_dyn.is_some();
    let go = || -> Result<_, wmr_core::ConfigError> {
        let mut own = s.controllers()?;
        let k: &mut dyn KinematicController = match &mut py_kin {
            Some(k) => k,
            None => &mut *own.kinematic,
        };
        let d: &mut dyn DynamicController = match &mut py_dyn {
            Some(d) => d,
            None => &mut *own.dynamic,
        };
        let mut cascade = Cascade {
            kinematic: k,
            dynamic: d,
        };
        let stoppable = &mut Stoppable {
            inner: &mut cascade,
            stop: &stop,
        };
        let outcome = output::run_with(&s, stoppable, true);
        let columns = outcome.trace.as_ref().map(columns).unwrap_or_default();
        Ok((outcome, columns))
    };
    // A law written in Python runs on this thread, where Python raises Ctrl-C's
    // `KeyboardInterrupt` in the law's own code (re-raised below like any exception of it).
    let (result, raised) = if python_laws {
        (py.detach(go), None)
    } else {
        interrupt::run(py, &stop, go)
    };
    if let Some(raised) = raised {
        let message = "wmr.run: stopped by Ctrl-C (a run has no partial result)".to_string();
        return Err(interrupted(py, raised, message, None));
    }
    let (outcome, columns) = result.map_err(|e| errors::config(&e))?;
    let failure = [
        py_kin.and_then(|k| k.0.failure),
        py_dyn.and_then(|d| d.0.failure),
    ]
    .into_iter()
    .flatten()
    .min_by(|a, b| a.t.total_cmp(&b.t));
    if let Some(f) = failure {
        return Err(f.into_err(py));
    }
    let report = output::metrics_file(&s, &outcome).map_err(|e| errors::study(&e.into()))?;
    let json = serde_json::to_string_pretty(&report).expect("a report is plain data") + "\n";
    let (names, arrays) = columns
        .into_iter()
        .map(|(n, v)| (n, PyArray1::from_vec(py, v)))
        .unzip();
    Ok((names, arrays, json))
}

/// The trace's columns, in one pass over its rows (the trace is stored row by row).
fn columns(trace: &Trace) -> Vec<(String, Vec<f64>)> {
    let mut values = vec![Vec::with_capacity(trace.len()); trace.columns().len()];
    for i in 0..trace.len() {
        for (column, v) in values.iter_mut().zip(trace.row(i)) {
            column.push(*v);
        }
    }
    trace.columns().iter().cloned().zip(values).collect()
}

/// Runs a Monte Carlo study of `scenario` (its `[montecarlo]` table with `runs` and `seed`
/// overridden when given) on `threads` worker threads; returns the text of `runs.csv` and of
/// `summary.json`. Ctrl-C stops it after the chunk of runs under way: `KeyboardInterrupt`,
/// with the runs done as `.partial`.
#[pyfunction]
#[pyo3(signature = (scenario, runs=None, seed=None, threads=None))]
pub fn montecarlo(
    py: Python<'_>,
    scenario: &PyScenario,
    runs: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
) -> PyResult<(String, String)> {
    let s = scenario.load()?;
    let stop = AtomicBool::new(false);
    let (result, raised) = interrupt::run(py, &stop, || {
        let flags = Flags {
            runs,
            seed,
            ..Flags::default()
        };
        let spec = mc::spec_with(&s, &flags)?;
        mc::run_range_until(&s, &spec, 0..spec.runs, threads, &|| (), &stop)
    });
    match (result, raised) {
        (Ok(study), None) => Ok(study_files(&study)),
        (Err(e), None) => Err(errors::study(&e.into())),
        (study, Some(raised)) => {
            let study = study.ok().filter(|s| !s.runs.is_empty());
            let message = match &study {
                Some(s) => format!(
                    "wmr.montecarlo: stopped by Ctrl-C after {} of {} runs; `.partial` holds \
                     them (a wmr.MonteCarlo of runs 0..{})",
                    s.runs.len(),
                    s.spec.runs,
                    s.range.end
                ),
                None => "wmr.montecarlo: stopped by Ctrl-C before any run".to_string(),
            };
            let partial = study
                .map(|s| study_files(&s).into_pyobject(py))
                .transpose()?;
            Err(interrupted(
                py,
                raised,
                message,
                partial.map(Bound::into_any),
            ))
        }
    }
}

/// The text of `runs.csv` and `summary.json` of a study.
pub fn study_files(study: &mc::Study) -> (String, String) {
    let mut csv = Vec::new();
    study
        .write_csv(&mut csv)
        .expect("writing CSV into memory cannot fail");
    (
        String::from_utf8(csv).expect("the CSV writer writes UTF-8"),
        study.summary().json(),
    )
}

/// Tunes `scenario`'s `[tune]` problem (with `budget` and `seed` overridden when given);
/// returns the tuned scenario and the text of `report.json` and `history.csv`. Ctrl-C stops
/// it after the generation under way, as `wmr tune`: `KeyboardInterrupt`, with the tuning of
/// the evaluations done (the best so far, its report on the validation draws) as `.partial`.
#[pyfunction]
#[pyo3(signature = (scenario, budget=None, seed=None, threads=None))]
pub fn tune(
    py: Python<'_>,
    scenario: &PyScenario,
    budget: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
) -> PyResult<(PyScenario, String, String)> {
    let problem = problem(scenario, budget, seed)?;
    let stop = AtomicBool::new(false);
    let (result, raised) = interrupt::run(py, &stop, || {
        mc::check_threads(threads)?;
        let outcome = Tuner::new(&problem).threads(threads).stop_on(&stop).run()?;
        let assessment = Assessment::new(&problem, &outcome, threads)?;
        Ok::<_, Failure>((
            outcome.history.len(),
            tuning_files(&problem, &outcome, &assessment)?,
        ))
    });
    match (result, raised) {
        (Ok((_, files)), None) => Ok(files),
        (Err(e), None) => Err(errors::study(&e)),
        (result, Some(raised)) => {
            let (message, partial) = match result {
                Ok((done, files)) => (
                    format!(
                        "wmr.tune: stopped by Ctrl-C after {done} of {} evaluations; `.partial` \
                         is the best so far (a wmr.Tuning)",
                        problem.tune.budget
                    ),
                    Some(files.into_pyobject(py)?.into_any()),
                ),
                Err(_) => ("wmr.tune: stopped by Ctrl-C".to_string(), None),
            };
            Err(interrupted(py, raised, message, partial))
        }
    }
}

/// The `[tune]` problem of `scenario` with `budget` and `seed` overridden when given.
pub fn problem(scenario: &PyScenario, budget: Option<u64>, seed: Option<u64>) -> PyResult<Problem> {
    let mut s = scenario.load()?;
    if let Some(t) = s.tune.as_mut() {
        t.budget = budget.unwrap_or(t.budget);
        t.seed = seed.unwrap_or(t.seed);
    }
    Problem::new(&s).map_err(|e| errors::config(&e))
}

/// The tuned scenario and the text of `report.json` and `history.csv` of a search.
pub fn tuning_files(
    problem: &Problem,
    outcome: &Tuning,
    assessment: &Assessment,
) -> Result<(PyScenario, String, String), Failure> {
    let tuned = problem
        .scenario_at(&outcome.best().parameters)
        .map_err(|e| e.within("tune"))?;
    Ok((
        PyScenario::of(&tuned),
        assessment.json(problem, outcome),
        outcome.history_csv(problem),
    ))
}

/// Every registered plug-in, as `wmr list` shows them: section, kind, `type` tag, summary,
/// default parameters and named examples.
#[pyfunction]
pub fn plugins(py: Python<'_>) -> PyResult<Vec<Bound<'_, PyDict>>> {
    catalog::plugins()
        .into_iter()
        .map(|p| {
            let d = PyDict::new(py);
            d.set_item("section", p.kind.section())?;
            d.set_item("kind", format!("{:?}", p.kind))?;
            d.set_item("type", p.tag())?;
            d.set_item("summary", p.summary)?;
            let examples = (p.examples)();
            let mut defaults = examples
                .first()
                .map(|e| e.table.clone())
                .unwrap_or_default();
            defaults.remove("type");
            d.set_item("parameters", to_python(py, &Value::Table(defaults))?)?;
            let named = PyDict::new(py);
            for e in examples {
                named.set_item(e.name, to_python(py, &Value::Table(e.table))?)?;
            }
            d.set_item("examples", named)?;
            Ok(d)
        })
        .collect()
}

/// The built-in scenarios' names and descriptions, in `wmr list` order.
#[pyfunction]
pub fn builtins(py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for n in wmr_scenarios::NAMES {
        let s = wmr_scenarios::builtin(n).expect("every listed built-in exists");
        d.set_item(n, s.description)?;
    }
    Ok(d)
}
