//! The identify study (issue 22): the design loop log -> identify -> tune on the paper's
//! robot, whose mass and inertia the user does not know.
//!
//! 1. **The log.** The paper's robot (`paper-asmdc`: true m = 6 kg, I = 5 kg m^2; docs/model.md,
//!    "Paper parameters") tracks its path for [`Settings::log_seconds`] without the
//!    disturbance, its velocity sensor noisy ([`SENSOR`]); the log is what the robot records:
//!    the measured `v`, `w` and the applied wheel torques ([`log::record`]).
//! 2. **Identify.** [`wmr_identify::identify`] with the rigid model, on the scenario the user
//!    believes (the paper's nominal m = 4, I = 3.75 as both nominal and actual): the estimates
//!    and intervals, and the identified scenario (nominal and actual set to the estimates, the
//!    `[montecarlo]` set from the intervals).
//! 3. **Tune.** ASMDC's registered gains (beta, eps, rho) tuned as `wmr tune` does
//!    ([`crate::tune::run`]) with the tuned comparison's objective
//!    ([`crate::compare::tuned::problem`]: mean over the draws of `1000 rms_position + 1e-4
//!    torque_tv` over 15-30 s) on the identified scenario and, for reference, on the true
//!    model (nominal = actual = the truth, the same Monte Carlo set without the parameter
//!    factors: nothing to be unsure of).
//! 4. **Compare on the true robot.** The two tuned laws and the paper's untuned ASMDC (which
//!    believes m = 4, I = 3.75), each run once on the true robot with the disturbance: the
//!    RMS position error over 15-30 s, the paper's metric window ([`Comparison`]).
//!
//! [`run()`] gives the [`Results`]; [`write()`] stages the files and [`page`] the
//! `index.html`.

mod log;
mod page;

pub use log::{csv, record};
pub use page::page;

use crate::compare::tuned::{problem, Settings as TuneSettings};
use crate::compare::Case;
use crate::error::StudyError;
use crate::tune::Results as Tuned;
use serde_json::{json, Value};
use std::sync::atomic::AtomicBool;
use std::time::Instant;
use toml::Value as Toml;
use wmr_core::{ConfigError, GaussianSensor, Scenario, Window};
use wmr_identify::{Identification, Identified, Log, ModelKind, Options, Report};
use wmr_report::{output, ResultDir};

/// The velocity sensor of the logged run (`[sim.sensor]`): white Gaussian noise of 5 mm/s on
/// `v` and 0.01 rad/s on `w` (and 1 mm, 5 mrad on the pose the laws see), as the `noisy`
/// case of the comparison.
pub const SENSOR: GaussianSensor = GaussianSensor {
    pose_std: [1e-3, 1e-3, 5e-3],
    velocity_std: [5e-3, 1e-2],
    delay: 0,
    seed: 7,
};

/// The metric window of the comparison and of the tuning objective: after the disturbance's
/// transient, the paper's second window.
pub const WINDOW: (&str, f64, f64) = ("15-30s", 15.0, 30.0);

/// The torque law tuned: the catalog's `asmdc` example (its registered tunable ranges).
pub const LAW: &str = "asmdc";

/// The study's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// The log's length (s).
    pub log_seconds: f64,
    /// The tunings' budget, draws and seeds (the same for both).
    pub tune: TuneSettings,
}

impl Default for Settings {
    /// 20 s of log; each tuning 100 evaluations over 16 training draws, 32 validation draws.
    fn default() -> Self {
        Self {
            log_seconds: 20.0,
            tune: TuneSettings::default(),
        }
    }
}

/// One law on the true robot.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The law, in words.
    pub law: &'static str,
    /// The scenario run: the law (with its nominal model) on the true robot.
    pub scenario: Scenario,
    /// The law's nominal mass and inertia (what it believes).
    pub nominal: [f64; 2],
    /// Its tunable gains (beta, eps, rho as the catalog names them) and their values.
    pub gains: Vec<(String, f64)>,
    /// The RMS position error over [`WINDOW`] (m).
    pub rms_position: f64,
    /// The largest position error over [`WINDOW`] (m).
    pub max_position: f64,
    /// The applied torques' total variation over [`WINDOW`] (N m).
    pub torque_tv: f64,
}

/// What the study found.
pub struct Results {
    /// The true robot: `paper-asmdc` (actual m = 6, I = 5), with its disturbance.
    pub truth: Scenario,
    /// What the user believes: the paper's scenario on its nominal plant (m = 4, I = 3.75).
    pub believed: Scenario,
    /// The robot's log.
    pub log: Log,
    /// The identification.
    pub identification: Identification,
    /// The identified scenario.
    pub identified: Identified,
    /// The identification's wall time (s).
    pub identify_seconds: f64,
    /// ASMDC tuned on the identified scenario, then on the true model.
    pub tuned: [Tuned; 2],
    /// The tunings' wall times (s), in [`Results::tuned`] order.
    pub tune_seconds: [f64; 2],
    /// On the true robot: the paper's untuned law, tuned on the identified model, tuned on the
    /// true model.
    pub comparison: [Comparison; 3],
}

/// Runs the study.
pub fn run(settings: &Settings) -> Result<Results, StudyError> {
    settings.tune.check()?;
    if !(settings.log_seconds.is_finite() && settings.log_seconds >= 1.0) {
        return Err(ConfigError::whole(format!(
            "--log-seconds {}: give at least 1 s of log",
            settings.log_seconds
        ))
        .into());
    }
    let truth = crate::builtin::builtin("paper-asmdc").expect("the paper's scenario is built in");
    let mut logged = truth.clone();
    logged.name = format!("{}-logged", truth.name);
    logged.disturbances.clear();
    logged.sim.t_end = settings.log_seconds;
    logged.sim.sensor = SENSOR;
    logged.windows = vec![Window::new("log", 0.0, settings.log_seconds)];
    let source = format!(
        "the paper robot's log ({} s simulated, noisy v and w)",
        settings.log_seconds
    );
    let log = record(&logged, &source)?;

    let mut believed = crate::builtin::with_exact_plant(&truth);
    believed.name = truth.name.clone();
    let started = Instant::now();
    let options = Options {
        model: Some(ModelKind::Rigid),
        ..Options::default()
    };
    let identification = wmr_identify::identify(&log, &believed, &options)?;
    let identify_seconds = started.elapsed().as_secs_f64();
    let identified = wmr_identify::identified(&believed, &identification)?;

    let on_identified = tuning_scenario(&identified.scenario);
    let mut on_truth = tuning_scenario(&with_tree(&truth, |t| {
        let actual = t["plant"]["actual"].clone();
        t["plant"]["nominal"] = actual;
    })?);
    let mut known = identified.scenario.montecarlo.clone().unwrap_or_default();
    known.parameters.clear();
    on_truth.montecarlo = Some(known);
    let cases = [
        ("identified", "the identified model", on_identified),
        ("truth", "the true model", on_truth),
    ];
    let mut tuned = Vec::new();
    let mut tune_seconds = [0.0; 2];
    for (i, (name, what, scenario)) in cases.into_iter().enumerate() {
        let case = Case {
            name,
            what,
            scenario,
        };
        let p = problem(&case, LAW, case.scenario.dynamic.clone(), &settings.tune)?;
        let started = Instant::now();
        tuned.push(crate::tune::run(
            p,
            settings.tune.threads,
            &AtomicBool::new(false),
            None,
        )?);
        tune_seconds[i] = started.elapsed().as_secs_f64();
    }
    let [on_identified, on_truth]: [Tuned; 2] = tuned
        .try_into()
        .unwrap_or_else(|_| unreachable!("two tunings"));
    let comparison = [
        compare("the paper's ASMDC, untuned", &truth, &truth)?,
        compare(
            "ASMDC tuned on the identified model",
            &best(&on_identified)?,
            &truth,
        )?,
        compare("ASMDC tuned on the true model", &best(&on_truth)?, &truth)?,
    ];
    Ok(Results {
        truth,
        believed,
        log,
        identification,
        identified,
        identify_seconds,
        tuned: [on_identified, on_truth],
        tune_seconds,
        comparison,
    })
}

/// `s` with its metric windows replaced by [`WINDOW`] (the tuning objective's window).
fn tuning_scenario(s: &Scenario) -> Scenario {
    let mut s = s.clone();
    s.windows = vec![Window::new(WINDOW.0, WINDOW.1, WINDOW.2)];
    s
}

/// `s` with its TOML tree edited by `edit`, loaded back (validated).
fn with_tree(s: &Scenario, edit: impl FnOnce(&mut Toml)) -> Result<Scenario, StudyError> {
    let mut tree = s.tree();
    edit(&mut tree);
    let text = toml::to_string(&tree)
        .map_err(|e| ConfigError::whole(format!("{}: does not serialize: {e}", s.name)))?;
    Ok(Scenario::from_toml(&text, &s.name)?)
}

/// The tuned scenario of a tuning: its best gains.
fn best(t: &Tuned) -> Result<Scenario, StudyError> {
    Ok(t.problem.scenario_at(&t.tuning.best().parameters)?)
}

/// The law of `law` (its gains and nominal model) on the true robot of `truth` (its actual
/// parameters and friction, its disturbance, its windows), run once.
fn compare(name: &'static str, law: &Scenario, truth: &Scenario) -> Result<Comparison, StudyError> {
    let plant = |t: &Toml, key: &str| t.get("plant").and_then(|p| p.get(key)).cloned();
    let own = law.tree();
    let mut s = with_tree(truth, |t| {
        if let (Some(n), Some(p)) = (plant(&own, "nominal"), t["plant"].as_table_mut()) {
            p.insert("nominal".into(), n);
        }
        if let Some(d) = own.get("dynamic") {
            t["dynamic"] = d.clone();
        }
    })?;
    s.name = format!("{} on the true robot", law.name);
    let gains = crate::compare::tuned::parameters(LAW)
        .unwrap_or_default()
        .iter()
        .map(|p| {
            let mut tree = s.tree();
            let v = wmr_core::tune::path::locate(&mut tree, &p.path)
                .ok()
                .and_then(|v| v.as_float().or_else(|| first(v)))
                .unwrap_or(f64::NAN);
            (p.path.clone(), v)
        })
        .collect();
    let out = output::run(&s, false);
    if let Err(error) = out.result {
        return Err(wmr_report::OutputError::Run {
            what: s.name.clone(),
            error,
        }
        .into());
    }
    let windows = out.metrics.results();
    let w = windows
        .iter()
        .find(|w| w.name == WINDOW.0)
        .ok_or_else(|| ConfigError::whole(format!("{}: no window {}", s.name, WINDOW.0)))?;
    Ok(Comparison {
        law: name,
        nominal: [
            number(&s, "mass").unwrap_or(f64::NAN),
            number(&s, "inertia").unwrap_or(f64::NAN),
        ],
        gains,
        rms_position: w.position.rms,
        max_position: w.position.max,
        torque_tv: w.applied.tv,
        scenario: s,
    })
}

/// The first number of an array value (a per-channel gain such as `eps = [e, e]`).
fn first(v: &Toml) -> Option<f64> {
    v.as_array()?.first()?.as_float()
}

impl Results {
    /// The RMS position error of the law tuned on the identified model over the one tuned on
    /// the true model, both on the true robot.
    pub fn ratio(&self) -> f64 {
        self.comparison[1].rms_position / self.comparison[2].rms_position
    }

    /// The true value of an estimated parameter (the true robot's), by estimate name.
    pub fn true_value(&self, name: &str) -> Option<f64> {
        let tree = self.truth.tree();
        let plant = tree.get("plant")?;
        match name {
            "mass" | "inertia" => plant.get("actual")?.get(name)?.as_float(),
            _ => Some(
                plant
                    .get("friction")
                    .and_then(|f| f.get(name))
                    .and_then(Toml::as_float)
                    .unwrap_or(0.0),
            ),
        }
    }

    /// The study's numbers (`identify.json`): the estimates against the truth, the tunings,
    /// the comparison on the true robot, the times.
    pub fn json(&self, total_seconds: f64) -> Value {
        let id = &self.identification;
        json!({
            "log": {
                "source": self.log.source(),
                "samples": self.log.len(),
                "dt": self.log.dt(),
                "sensor": { "velocity_std": SENSOR.velocity_std, "pose_std": SENSOR.pose_std, "seed": SENSOR.seed },
            },
            "believed": { "mass": number(&self.believed, "mass"), "inertia": number(&self.believed, "inertia") },
            "estimates": id.estimates.iter().map(|e| json!({
                "name": e.name,
                "unit": e.unit,
                "estimate": e.value,
                "std_error": e.std_error,
                "interval": e.interval,
                "truth": self.true_value(&e.name),
                "relative_error": self.true_value(&e.name).map(|t| (e.value - t) / t),
            })).collect::<Vec<_>>(),
            "not_estimated": id.not_estimated,
            "confidence": id.confidence,
            "tunings": self.tuned.iter().zip(["identified", "truth"]).zip(self.tune_seconds).map(|((t, on), secs)| json!({
                "on": on,
                "evaluations": t.tuning.history.len(),
                "training": t.problem.training().runs,
                "validation": t.problem.validation().runs,
                "initial_objective": t.tuning.initial().scores.objective,
                "tuned_objective": t.tuning.best().scores.objective,
                "validation_objective": t.assessment.tuned.validation.objective,
                "parameters": t.problem.tune.parameters.iter().map(|p| p.path.clone()).zip(t.tuning.best().parameters.iter().copied()).collect::<Vec<_>>(),
                "seconds": secs,
            })).collect::<Vec<_>>(),
            "comparison": self.comparison.iter().map(|c| json!({
                "law": c.law,
                "nominal": { "mass": c.nominal[0], "inertia": c.nominal[1] },
                "gains": c.gains,
                "window": WINDOW.0,
                "rms_position": c.rms_position,
                "max_position": c.max_position,
                "torque_tv": c.torque_tv,
            })).collect::<Vec<_>>(),
            "ratio_identified_over_truth": self.ratio(),
            "seconds": { "identify": self.identify_seconds, "tune": self.tune_seconds, "total": total_seconds },
        })
    }
}

/// A plant parameter of `s` (its nominal one: what the laws believe).
fn number(s: &Scenario, key: &str) -> Option<f64> {
    s.tree().get("plant")?.get("nominal")?.get(key)?.as_float()
}

/// Stages the study's files into `dir`: `identify.json` (the numbers), `log.csv` (the log,
/// which `wmr identify` reads), `identified.toml` and `report.json` (as `wmr identify`
/// writes them), and the two tuned scenarios (`tuned-identified.toml`,
/// `tuned-truth.toml`).
pub fn write(dir: &ResultDir, r: &Results, total_seconds: f64) -> Result<(), StudyError> {
    let text = serde_json::to_string_pretty(&r.json(total_seconds))
        .map_err(|e| StudyError::io("identify.json")(std::io::Error::other(e)))?;
    dir.write("identify.json", (text + "\n").as_bytes())?;
    dir.write("log.csv", csv(&r.log).as_bytes())?;
    dir.write("identified.toml", r.identified.toml.as_bytes())?;
    let report = Report::new(&r.believed.name, &r.identification, &r.identified);
    dir.write("report.json", (report.to_json() + "\n").as_bytes())?;
    for (t, name) in r
        .tuned
        .iter()
        .zip(["tuned-identified.toml", "tuned-truth.toml"])
    {
        dir.write(name, best(t)?.to_toml().as_bytes())?;
    }
    Ok(())
}
