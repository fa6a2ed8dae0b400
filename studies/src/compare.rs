//! The comparison study: every sensible kinematic x dynamic pair of the library on a matrix
//! of scenarios (nominal; the paper's uncertain and disturbed robot; a 5 N m actuator limit;
//! noisy sensors; 100 Hz control), on equal terms: same plant, reference, initial state,
//! disturbance, sample rate and metrics. [`tuned`] compares the torque laws tuned rather than
//! at their defaults.

pub mod page;
pub mod tuned;

use crate::error::StudyError;
use crate::progress::Progress;
use rayon::prelude::*;
use std::fmt::Write as _;
use std::hint::black_box;
use std::io::Write;
use std::time::Instant;
use wmr_core::catalog::{self, Kind};
use wmr_core::{
    DynamicLaw, GaussianSensor, KinematicInput, KinematicLaw, Metrics, Observer, RunError, Sample,
    Scenario, Trace, Window,
};
use wmr_plants::{DifferentialDrive, NominalParameters};
use wmr_report::plot::{self, Panel, Series, PALETTE};
use wmr_report::{OutputError, ResultDir};

/// The post-transient window of the table (s).
pub const AFTER: f64 = 15.0;

/// The torque limit of the torque-limited scenario and of the QP law (N m).
pub const TAU_LIMIT: f64 = 5.0;

/// A scenario of the matrix: the paper's setup with one change.
pub struct Case {
    /// Its name (`nominal`, `paper`, ...), a prefix of its files.
    pub name: &'static str,
    /// What changes from the paper's setup, in words.
    pub what: &'static str,
    /// The scenario, whose laws each pair replaces.
    pub scenario: Scenario,
}

/// A run whose position error passes this (m) counts as diverged: the path is ~6 m long and
/// 0.5 m wide, and the initial error is 0.58 m.
pub const DIVERGED_BEYOND: f64 = 2.0;

/// The six scenarios: five built from `paper-asmdc`, and the realistic robot of
/// `realistic-asmdc` (each pair replaces the laws).
pub fn cases() -> Vec<Case> {
    let paper = || {
        let mut s = wmr_scenarios::builtin("paper-asmdc").expect("a built-in");
        s.windows = vec![Window::new("after", AFTER, s.sim.t_end)];
        s.sim.max_position_error = Some(DIVERGED_BEYOND);
        s
    };
    let mut nominal = paper();
    nominal.plant = Box::new(DifferentialDrive::exact(NominalParameters::PAPER));
    nominal.disturbances.clear();
    let mut limited = paper();
    limited.plant = Box::new(DifferentialDrive {
        torque_limit: Some(TAU_LIMIT),
        ..DifferentialDrive::default()
    });
    let mut noisy = paper();
    noisy.sim.sensor = GaussianSensor {
        pose_std: [1e-3, 1e-3, 5e-3],
        velocity_std: [5e-3, 1e-2],
        delay: 0,
        seed: 1,
    };
    let mut slow = paper();
    slow.sim.control_every = 10;
    let mut realistic = wmr_scenarios::builtin("realistic-asmdc").expect("a built-in");
    realistic.windows = vec![Window::new("after", AFTER, realistic.sim.t_end)];
    realistic.sim.max_position_error = Some(DIVERGED_BEYOND);
    vec![
        Case {
            name: "nominal",
            what: "exact plant, no disturbance",
            scenario: nominal,
        },
        Case {
            name: "paper",
            what: "m 4 -> 6 kg, I 3.75 -> 5, delta = (2 sin 3t, 2 cos 3t) after 10 s",
            scenario: paper(),
        },
        Case {
            name: "limited",
            what: "paper + motors saturating at 5 N m",
            scenario: limited,
        },
        Case {
            name: "noisy",
            what: "paper + sensor noise (1 mm, 5 mrad, 5 mm/s, 10 mrad/s)",
            scenario: noisy,
        },
        Case {
            name: "100Hz",
            what: "paper with the controller at 100 Hz (plant at 1 kHz)",
            scenario: slow,
        },
        Case {
            name: "realistic",
            what: "DC motors (12 V, 20 ms delay), slip (mu 0.5), encoders + gyro + 10 Hz fixes via an EKF; start on the path, disturbance / 10",
            scenario: realistic,
        },
    ]
}

/// Laws with the catalog's name of each example.
pub type NamedLaws<L> = Vec<(&'static str, Box<L>)>;

/// The kinematic laws of the study: every example of every kinematic law in the catalog.
pub fn kinematic_laws() -> Result<NamedLaws<dyn KinematicLaw>, StudyError> {
    Ok(catalog::examples(Kind::KinematicLaw)?)
}

/// The torque laws of the study: every example of every dynamic law in the catalog that
/// drives the paper's torque plant (paper gains where the paper gives them).
pub fn dynamic_laws() -> Result<NamedLaws<dyn DynamicLaw>, StudyError> {
    let setup = wmr_scenarios::builtin("paper-asmdc")
        .expect("a built-in")
        .setup();
    Ok(catalog::examples::<Box<dyn DynamicLaw>>(Kind::DynamicLaw)?
        .into_iter()
        .filter(|(_, law)| law.build(&setup).is_ok())
        .collect())
}

/// One cell of the table.
#[derive(Clone, Debug)]
pub struct Row {
    /// The scenario of the matrix ([`Case::name`]).
    pub case: &'static str,
    /// The kinematic law's catalog name.
    pub kinematic: &'static str,
    /// The torque law's catalog name.
    pub dynamic: &'static str,
    /// Why the run stopped early, if it did.
    pub diverged: Option<RunError>,
    /// RMS position error after [`AFTER`] s (m).
    pub rms_after: f64,
    /// Max position error after [`AFTER`] s (m).
    pub max_after: f64,
    /// Max absolute heading error after [`AFTER`] s (rad).
    pub max_e3_after: f64,
    /// Total variation of the applied torques over the run (N m).
    pub torque_tv: f64,
    /// Peak absolute applied torque over the run (N m).
    pub peak_torque: f64,
    /// Energy of the applied torques over the run (N^2 m^2 s).
    pub energy: f64,
    /// Mean wall time of one controller step (kinematic + dynamic law), ns.
    pub step_ns: f64,
    /// `(t, position error)` from 5 s on, for the plots.
    pub error: (Vec<f64>, Vec<f64>),
    /// The plant's signals of [`PANELS`] it has (motor current, wheel slip) at the times of
    /// `error`, for the plots.
    pub signals: Vec<(&'static str, Vec<f64>)>,
}

/// The plant signals the study plots where a plant has them, with their axis labels: the
/// right motor's current and the right wheel's longitudinal slip velocity.
pub const PANELS: [(&str, &str); 2] = [
    ("i_r", "right motor current (A)"),
    ("slip_r", "right wheel slip velocity (m/s)"),
];

/// What the cascade saw at one sample, to replay it for timing.
struct Seen {
    t: f64,
    state: wmr_core::PlantState,
    reference: wmr_core::RefSample,
    error: wmr_core::PoseError,
}

/// Records what the cascade saw at every sample, to replay the controller inputs for timing.
#[derive(Default)]
struct Samples(Vec<Seen>);

impl Observer for Samples {
    fn observe(&mut self, s: &Sample) {
        self.0.push(Seen {
            t: s.t,
            state: s.seen,
            reference: s.reference,
            error: wmr_core::PoseError::between(&s.reference.pose, &s.seen.pose),
        });
    }
}

/// Mean per-step time of the pair over the run's own samples: the cascade, built afresh as
/// runs build it, is fed the recorded states in a tight loop (the plant and observers are not
/// timed).
fn time_step(s: &Scenario, samples: &[Seen]) -> f64 {
    let Ok(mut c) = s.controller() else {
        return f64::NAN;
    };
    if samples.is_empty() {
        return f64::NAN;
    }
    let start = Instant::now();
    for x in samples {
        black_box(c.control(&KinematicInput {
            t: x.t,
            pose: x.state.pose,
            nu: x.state.nu,
            reference: &x.reference,
            error: x.error,
        }));
    }
    start.elapsed().as_secs_f64() * 1e9 / samples.len() as f64
}

fn run_one(
    case: &Case,
    (kname, kin): &(&'static str, Box<dyn KinematicLaw>),
    (dname, dynamic): &(&'static str, Box<dyn DynamicLaw>),
) -> Row {
    let mut s = case.scenario.clone();
    s.name = format!("{}/{kname}+{dname}", case.name);
    s.kinematic = kin.clone();
    s.dynamic = dynamic.clone();
    let mut obs = (Metrics::new(&s.windows), (Trace::new(), Samples::default()));
    let result = s.run(&mut obs);
    let (metrics, (trace, samples)) = obs;
    let after = metrics.window("after").unwrap_or_default();
    let all = metrics.window("all").unwrap_or_default();
    let (t, e1, e2) = (
        trace.column("t").unwrap_or_default(),
        trace.column("e1").unwrap_or_default(),
        trace.column("e2").unwrap_or_default(),
    );
    let keep: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= 5.0).collect();
    Row {
        case: case.name,
        kinematic: kname,
        dynamic: dname,
        diverged: result.err(),
        rms_after: after.position.rms,
        max_after: after.position.max,
        max_e3_after: after.heading.max,
        torque_tv: all.applied.tv,
        peak_torque: all.applied.peak,
        energy: all.applied.energy,
        step_ns: time_step(&s, &samples.0),
        error: (
            keep.iter().map(|&i| t[i]).collect(),
            keep.iter().map(|&i| e1[i].hypot(e2[i])).collect(),
        ),
        signals: PANELS
            .iter()
            .filter_map(|&(name, _)| {
                let v = trace.column(name)?;
                Some((name, keep.iter().map(|&i| v[i]).collect()))
            })
            .collect(),
    }
}

/// Runs every pair of the study on every case, spread over the cores, telling `progress`
/// of each run; rows in (case, kinematic, dynamic) order.
pub fn run(cases: &[Case], progress: &dyn Progress) -> Result<Vec<Row>, StudyError> {
    let (kin, dynamic) = (kinematic_laws()?, dynamic_laws()?);
    progress.start((cases.len() * kin.len() * dynamic.len()) as u64, "runs");
    let rows = run_pairs_with(cases, &kin, &dynamic, &|| progress.advance(1));
    progress.finish();
    Ok(rows)
}

/// Runs every pair of the given laws on every case.
pub fn run_pairs(
    cases: &[Case],
    kin: &[(&'static str, Box<dyn KinematicLaw>)],
    dynamic: &[(&'static str, Box<dyn DynamicLaw>)],
) -> Vec<Row> {
    run_pairs_with(cases, kin, dynamic, &|| {})
}

/// [`run_pairs`], calling `done` after each run.
fn run_pairs_with(
    cases: &[Case],
    kin: &[(&'static str, Box<dyn KinematicLaw>)],
    dynamic: &[(&'static str, Box<dyn DynamicLaw>)],
    done: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let (nk, nd) = (kin.len(), dynamic.len());
    let jobs: Vec<(usize, usize, usize)> = (0..cases.len())
        .flat_map(|c| (0..nk).flat_map(move |k| (0..nd).map(move |d| (c, k, d))))
        .collect();
    jobs.par_iter()
        .map(|&(c, k, d)| {
            let row = run_one(&cases[c], &kin[k], &dynamic[d]);
            done();
            row
        })
        .collect()
}

fn fmt_mm(v: f64) -> String {
    format!("{:.3}", v * 1e3)
}

/// The table as markdown, one section per case.
pub fn markdown(cases: &[Case], rows: &[Row]) -> String {
    let mut out = String::new();
    for case in cases {
        let _ = writeln!(out, "\n### {} ({})\n", case.name, case.what);
        let _ = writeln!(
            out,
            "| kinematic | dynamic | RMS e_p >15 s (mm) | max e_p >15 s (mm) | max abs e3 >15 s (mrad) | torque TV (N m) | peak abs tau (N m) | energy (N^2 m^2 s) | diverged | step (ns) |"
        );
        let _ = writeln!(out, "|---|---|---:|---:|---:|---:|---:|---:|---|---:|");
        for r in rows.iter().filter(|r| r.case == case.name) {
            if let Some(e) = &r.diverged {
                let _ = writeln!(
                    out,
                    "| {} | {} | - | - | - | - | - | - | YES: {e} | {:.0} |",
                    r.kinematic, r.dynamic, r.step_ns
                );
                continue;
            }
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {:.3} | {:.1} | {:.2} | {:.2} | no | {:.0} |",
                r.kinematic,
                r.dynamic,
                fmt_mm(r.rms_after),
                fmt_mm(r.max_after),
                r.max_e3_after * 1e3,
                r.torque_tv,
                r.peak_torque,
                r.energy,
                r.step_ns
            );
        }
    }
    out
}

/// The table as CSV (SI units).
pub fn write_csv<W: Write>(rows: &[Row], out: W) -> std::io::Result<()> {
    let mut w = csv::Writer::from_writer(out);
    w.write_record([
        "scenario",
        "kinematic",
        "dynamic",
        "rms_position_after_15s",
        "max_position_after_15s",
        "max_heading_after_15s",
        "torque_tv",
        "peak_torque",
        "energy",
        "diverged",
        "step_ns",
    ])?;
    for r in rows {
        w.write_record([
            r.case.to_string(),
            r.kinematic.to_string(),
            r.dynamic.to_string(),
            r.rms_after.to_string(),
            r.max_after.to_string(),
            r.max_e3_after.to_string(),
            r.torque_tv.to_string(),
            r.peak_torque.to_string(),
            r.energy.to_string(),
            r.diverged
                .as_ref()
                .map(|e| e.to_string())
                .unwrap_or_default(),
            r.step_ns.to_string(),
        ])?;
    }
    w.flush()
}

/// One SVG per case and kinematic law: log10 of the position error from 5 s on, one curve
/// per torque law. Returns the files written.
pub fn plots(cases: &[Case], rows: &[Row], dir: &ResultDir) -> Result<Vec<String>, OutputError> {
    let mut files = Vec::new();
    let mut kinematic: Vec<&str> = Vec::new();
    for r in rows {
        if !kinematic.contains(&r.kinematic) {
            kinematic.push(r.kinematic);
        }
    }
    for case in cases {
        for &kname in &kinematic {
            let picked: Vec<&Row> = rows
                .iter()
                .filter(|r| r.case == case.name && r.kinematic == kname)
                .collect();
            let logs: Vec<Vec<f64>> = picked
                .iter()
                .map(|r| r.error.1.iter().map(|e| e.max(1e-9).log10()).collect())
                .collect();
            let series = picked
                .iter()
                .zip(&logs)
                .enumerate()
                .map(|(i, (r, y))| {
                    Series::solid(r.dynamic, &r.error.0, y, PALETTE[i % PALETTE.len()])
                })
                .collect();
            let file = format!("{}-{kname}.svg", case.name);
            plot::render(
                &Panel {
                    title: format!("{}: {kname} + each torque law", case.name),
                    x_label: "t (s)".to_string(),
                    y_label: "log10 position error (m)".to_string(),
                    series,
                    markers: if case.name == "nominal" {
                        vec![]
                    } else {
                        vec![(10.0, "disturbance onset".to_string())]
                    },
                },
                dir,
                &file,
                (1000, 560),
            )?;
            files.push(file);
            for (name, label) in PANELS {
                let series: Vec<Series> = picked
                    .iter()
                    .enumerate()
                    .filter_map(|(i, r)| {
                        let (_, y) = r.signals.iter().find(|(n, _)| *n == name)?;
                        Some(Series::solid(
                            r.dynamic,
                            &r.error.0,
                            y,
                            PALETTE[i % PALETTE.len()],
                        ))
                    })
                    .collect();
                if series.is_empty() {
                    continue;
                }
                let file = format!("{}-{kname}-{name}.svg", case.name);
                plot::render(
                    &Panel {
                        title: format!("{}: {kname} + each torque law, {label}", case.name),
                        x_label: "t (s)".to_string(),
                        y_label: label.to_string(),
                        series,
                        markers: vec![(10.0, "disturbance onset".to_string())],
                    },
                    dir,
                    &file,
                    (1000, 560),
                )?;
                files.push(file);
            }
        }
    }
    Ok(files)
}
