//! The robot's log of the study: the paper's robot run in closed loop, recorded as a robot
//! records itself: the velocities its sensor measured (`[sim.sensor]`'s noisy `v`, `w`, what
//! the laws saw; a trace's `v`, `w` are the true state) and the torques applied.

use crate::error::StudyError;
use std::fmt::Write as _;
use wmr_core::{Observer, RunError, Sample, Scenario};
use wmr_identify::{Log, Signal};

/// The measured velocities and the applied torques at every control sample.
#[derive(Default)]
struct Recorder {
    v: Vec<f64>,
    w: Vec<f64>,
    tau_r: Vec<f64>,
    tau_l: Vec<f64>,
}

impl Observer for Recorder {
    fn observe(&mut self, s: &Sample) {
        self.v.push(s.seen.nu[0]);
        self.w.push(s.seen.nu[1]);
        self.tau_r.push(s.applied[0]);
        self.tau_l.push(s.applied[1]);
    }
}

/// Runs `scenario` and returns its log (`v`, `w` as measured, `tau_r`, `tau_l` as applied;
/// one sample per control period), named `source`. A run that does not complete is refused:
/// its log would end early.
pub fn record(scenario: &Scenario, source: &str) -> Result<Log, StudyError> {
    let mut r = Recorder::default();
    scenario
        .run(&mut r)
        .map_err(|error: RunError| wmr_report::OutputError::Run {
            what: format!("{} (the robot whose log is identified)", scenario.name),
            error,
        })?;
    let columns = vec![
        (Signal::V, r.v),
        (Signal::W, r.w),
        (Signal::TauR, r.tau_r),
        (Signal::TauL, r.tau_l),
    ];
    let period = scenario.sim.control_period();
    Ok(Log::uniform(source, 0.0, period, columns).map_err(wmr_identify::IdentifyError::from)?)
}

/// The log as CSV text with `wmr`'s trace names (`t,v,w,tau_r,tau_l`; each number in the
/// shortest form that reads back to the same `f64`), which `wmr identify` reads back.
pub fn csv(log: &Log) -> String {
    let signals = [Signal::V, Signal::W, Signal::TauR, Signal::TauL];
    let columns: Vec<&[f64]> = signals.iter().map(|&s| log.get(s).unwrap_or(&[])).collect();
    let mut text = String::from("t,v,w,tau_r,tau_l\n");
    for k in 0..log.len() {
        let _ = write!(text, "{}", log.time(k));
        for c in &columns {
            let _ = write!(text, ",{}", c.get(k).copied().unwrap_or(f64::NAN));
        }
        text.push('\n');
    }
    text
}
