//! The identified scenario's own plant replayed on a log's inputs: a second simulation of
//! the identified model, by `wmr`'s plant code rather than the estimator's, that `fit.svg`
//! draws next to [`crate::OutputFit::simulated`].
//!
//! From the log's state at sample `from` (pose, `v`, `w`, and every internal state of the
//! plant that the log holds by the same name, such as `i_r` or `omega_r`; the others as the
//! plant starts them, [`Plant::initial_internal`]), the plant's [`Plant::derivative`] is
//! integrated by classic RK4 over each step `dt` of the log ([`rk4_step`], the simulator's
//! integrator) with the log's input at the step's start held (zero-order hold, as the
//! simulator holds a command over its control period): the wheel torques `tau_r`, `tau_l`
//! for a torque plant, the armature voltages `voltage_r`, `voltage_l` for a plant whose
//! motors take voltages. The input goes through the plant's [`Plant::actuate`] (a saturation,
//! a voltage clamp) but not its command path: the log's inputs are taken as what reached the
//! actuators. The scenario's disturbances are not applied: a log records what the robot was
//! given, not what pushed it.

use crate::error::IdentifyError;
use crate::log::Log;
use crate::signal::Signal;
use wmr_core::plant::{rk4_step, StagePerturbations};
use wmr_core::{InputKind, Plant, PlantState, Pose, Scenario, Vec2, MAX_INTERNAL};

/// The replayed outputs, sample `k` at the log's sample `from + k`.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    /// The time of each sample (s), the log's.
    pub time: Vec<f64>,
    /// Each output simulated: `v`, `w`, then the plant's internal states that are
    /// [`Signal`]s (`omega_r`, `i_r`, ...), then the wheel speeds of a plant that has wheels
    /// but no wheel-speed states.
    pub signals: Vec<(Signal, Vec<f64>)>,
}

impl Replay {
    /// The replayed samples of `signal`, if the plant gives it.
    pub fn get(&self, signal: Signal) -> Option<&[f64]> {
        self.signals
            .iter()
            .find(|(s, _)| *s == signal)
            .map(|(_, v)| v.as_slice())
    }
}

/// Replays `scenario`'s plant on `log`'s inputs from sample `from` to the log's end (see the
/// module). Refused when the log lacks the plant's inputs or `v`, `w` (naming the column),
/// when `from` leaves fewer than two samples, when the plant takes body velocities (nothing
/// to identify), or when the simulation leaves the finite numbers (naming the time).
pub fn replay(scenario: &Scenario, log: &Log, from: usize) -> Result<Replay, IdentifyError> {
    let plant: &dyn Plant = &*scenario.plant;
    let inputs = match plant.input_kind() {
        InputKind::Torque => [Signal::TauR, Signal::TauL],
        InputKind::Voltage => [Signal::VoltageR, Signal::VoltageL],
        InputKind::Velocity => {
            return Err(IdentifyError::Scenario {
                scenario: scenario.name.clone(),
                message: "its plant takes body velocities, which it follows exactly: there is \
                          no dynamics to replay; give a torque or voltage plant"
                    .into(),
            })
        }
    };
    let column = |signal: Signal, why: &str| {
        log.get(signal).ok_or_else(|| IdentifyError::MissingSignal {
            source_name: log.source().into(),
            model: format!("replay of `{}`", scenario.name),
            signal: signal.name().into(),
            why: why.into(),
            present: log.signal_list(),
        })
    };
    let u = [
        column(inputs[0], "the plant's input, held between samples")?,
        column(inputs[1], "the plant's input, held between samples")?,
    ];
    let measured = [
        column(Signal::V, "the initial forward velocity")?,
        column(Signal::W, "the initial yaw rate")?,
    ];
    if from + 2 > log.len() {
        return Err(IdentifyError::Option {
            option: "replay start".into(),
            message: format!(
                "sample {from} leaves fewer than two of the log's {} samples to replay; start \
                 earlier",
                log.len()
            ),
        });
    }
    let at = |signal: Signal| log.get(signal).map_or(0.0, |c| c[from]);
    let mut x = PlantState {
        pose: Pose::new(at(Signal::X), at(Signal::Y), at(Signal::Phi)),
        nu: Vec2::new(measured[0][from], measured[1][from]),
    };
    let names = plant.internal_names();
    let mut z = [0.0; MAX_INTERNAL];
    let z = &mut z[..names.len().min(MAX_INTERNAL)];
    plant.initial_internal(&x, z);
    let states: Vec<(usize, Signal)> = names
        .iter()
        .enumerate()
        .filter_map(|(i, n)| Signal::from_name(n).map(|s| (i, s)))
        .filter(|&(i, _)| i < z.len())
        .collect();
    for &(i, s) in &states {
        if let Some(c) = log.get(s) {
            z[i] = c[from];
        }
    }
    let wheels = plant.wheel_speeds(log.time(from), &x, z).is_some()
        && !states.iter().any(|&(_, s)| s == Signal::OmegaR);
    let n = log.len() - from;
    let mut time = Vec::with_capacity(n);
    let mut out: Vec<Vec<f64>> = vec![Vec::with_capacity(n); 2 + states.len() + 2];
    let (dt, still) = (log.dt(), StagePerturbations::default());
    for (k, (&right, &left)) in u[0].iter().zip(u[1]).enumerate().skip(from) {
        let t = log.time(k);
        time.push(t);
        out[0].push(x.nu[0]);
        out[1].push(x.nu[1]);
        for (j, &(i, _)) in states.iter().enumerate() {
            out[2 + j].push(z[i]);
        }
        if let (true, Some(o)) = (wheels, plant.wheel_speeds(t, &x, z)) {
            out[2 + states.len()].push(o[0]);
            out[3 + states.len()].push(o[1]);
        }
        if k + 1 == log.len() {
            break;
        }
        let input = plant.actuate(&Vec2::new(right, left));
        plant.hold(&mut x, &input);
        x = rk4_step(plant, t, dt, &x, z, &input, &still);
        let internal = states
            .iter()
            .map(|&(i, s)| (s.name(), z[i]))
            .find(|(_, v)| !v.is_finite());
        if let Some((name, value)) = x.first_non_finite().or(internal) {
            return Err(IdentifyError::Fit {
                source_name: log.source().into(),
                message: format!(
                    "the replay of `{}` on the log's inputs gives {name} = {value} at t = {} s; \
                     the identified parameters do not describe the log (check its columns and \
                     units)",
                    scenario.name,
                    log.time(k + 1)
                ),
            });
        }
    }
    let mut signals = vec![(Signal::V, out.remove(0)), (Signal::W, out.remove(0))];
    for &(_, s) in &states {
        signals.push((s, out.remove(0)));
    }
    if wheels {
        signals.push((Signal::OmegaR, out.remove(0)));
        signals.push((Signal::OmegaL, out.remove(0)));
    }
    Ok(Replay { time, signals })
}

#[cfg(test)]
mod tests {
    use super::*;
    use wmr_core::{Observer, Sample};
    use wmr_plants::{DifferentialDrive, Friction};

    /// A log of `n` samples at `dt` holding constant torques from rest.
    fn constant_torques(n: usize, dt: f64, tau: [f64; 2]) -> Log {
        Log::uniform(
            "<constant>",
            0.0,
            dt,
            vec![
                (Signal::V, vec![0.0; n]),
                (Signal::W, vec![0.0; n]),
                (Signal::TauR, vec![tau[0]; n]),
                (Signal::TauL, vec![tau[1]; n]),
            ],
        )
        .expect("a valid log")
    }

    fn paper_with(plant: DifferentialDrive) -> Scenario {
        let mut s = wmr_scenarios::builtin("paper-asmdc").expect("a built-in");
        s.plant = Box::new(plant);
        s
    }

    /// Without friction, constant torques from rest accelerate linearly (eq 10):
    /// `v = (tau_r + tau_l) t / (r m)`, `w = b (tau_r - tau_l) t / (r I)`; RK4 is exact on it.
    #[test]
    fn constant_torques_accelerate_linearly() {
        let (m, i, r, b) = (6.0, 5.0, 0.03, 0.15);
        let log = constant_torques(1000, 1e-3, [0.3, 0.1]);
        let out = replay(&paper_with(DifferentialDrive::default()), &log, 0).expect("replays");
        assert_eq!(out.time.len(), 1000);
        for (k, &t) in out.time.iter().enumerate() {
            let v = 0.4 * t / (r * m);
            let w = b * 0.2 * t / (r * i);
            assert!(
                (out.get(Signal::V).unwrap()[k] - v).abs() < 1e-12,
                "v at {t}"
            );
            assert!(
                (out.get(Signal::W).unwrap()[k] - w).abs() < 1e-12,
                "w at {t}"
            );
        }
        // The wheel speeds of rolling without slip, `(v +- b w) / r`.
        let k = 999;
        let (v, w) = (
            out.get(Signal::V).unwrap()[k],
            out.get(Signal::W).unwrap()[k],
        );
        assert!((out.get(Signal::OmegaR).unwrap()[k] - (v + b * w) / r).abs() < 1e-12);
    }

    /// With viscous friction `d_v`, `d_w` (docs/model.md "Friction") constant torques from
    /// rest give `v = F / d_v (1 - exp(-d_v t / m))` with `F = (tau_r + tau_l) / r`, and
    /// `w = M / d_w (1 - exp(-d_w t / I))` with `M = b (tau_r - tau_l) / r`.
    #[test]
    fn viscous_friction_settles_exponentially() {
        let (m, i, r, b, dv, dw) = (6.0, 5.0, 0.03, 0.15, 2.0, 0.5);
        let plant = DifferentialDrive {
            friction: Some(Friction {
                viscous_v: dv,
                viscous_w: dw,
                ..Friction::default()
            }),
            ..DifferentialDrive::default()
        };
        let log = constant_torques(2000, 5e-3, [0.3, 0.1]);
        let out = replay(&paper_with(plant), &log, 0).expect("replays");
        let (f, moment) = (0.4 / r, b * 0.2 / r);
        for (k, &t) in out.time.iter().enumerate() {
            let v = f / dv * (1.0 - (-dv * t / m).exp());
            let w = moment / dw * (1.0 - (-dw * t / i).exp());
            assert!(
                (out.get(Signal::V).unwrap()[k] - v).abs() < 1e-9,
                "v at {t}"
            );
            assert!(
                (out.get(Signal::W).unwrap()[k] - w).abs() < 1e-9,
                "w at {t}"
            );
        }
    }

    /// The simulator's samples: state, internal states, applied input.
    #[derive(Default)]
    struct Recorded {
        t: Vec<f64>,
        columns: Vec<Vec<f64>>,
        internal: Vec<&'static str>,
    }

    impl Observer for Recorded {
        fn start(&mut self, info: &wmr_core::RunInfo) {
            self.internal = info.internal.clone();
            self.columns = vec![Vec::new(); 7 + self.internal.len()];
        }
        fn observe(&mut self, s: &Sample) {
            self.t.push(s.t);
            let p = &s.state.pose;
            let rigid = [
                p.x,
                p.y,
                p.phi,
                s.state.nu[0],
                s.state.nu[1],
                s.applied[0],
                s.applied[1],
            ];
            let row = rigid.iter().chain(s.internal);
            for (c, &x) in self.columns.iter_mut().zip(row) {
                c.push(x);
            }
        }
    }

    /// On the realistic robot's plant (DC motors behind a 20 ms delay, wheels that slip,
    /// internal wheel speeds and lateral velocity), the replay on the applied torques of a
    /// closed-loop run of `wmr`'s simulator retraces that run: from the run's start (the
    /// same plant and integrator held on the same inputs) to rounding; from 0.5 s in, where
    /// the log has the wheel speeds but not the lateral velocity (started at 0 by rolling
    /// without slip), to within what that start costs (measured: 2.6e-6 in m/s, rad/s).
    #[test]
    fn retraces_the_simulators_run_of_a_slipping_robot() {
        let mut s = wmr_scenarios::builtin("realistic-asmdc").expect("a built-in");
        s.disturbances.clear();
        s.sim.t_end = 3.0;
        let mut rec = Recorded::default();
        s.run(&mut rec).expect("the run completes");
        let names = [Signal::X, Signal::Y, Signal::Phi, Signal::V, Signal::W];
        let mut columns: Vec<(Signal, Vec<f64>)> =
            names.into_iter().zip(rec.columns.iter().cloned()).collect();
        columns.push((Signal::TauR, rec.columns[5].clone()));
        columns.push((Signal::TauL, rec.columns[6].clone()));
        for (j, name) in rec.internal.iter().enumerate() {
            if let Some(sig) = Signal::from_name(name) {
                columns.push((sig, rec.columns[7 + j].clone()));
            }
        }
        let dt = rec.t[1] - rec.t[0];
        let log = Log::uniform("<simulated>", rec.t[0], dt, columns).expect("a valid log");
        for (from, tolerance) in [(0, 1e-12), (500, 1e-5)] {
            let out = replay(&s, &log, from).expect("replays");
            let mut worst = 0.0f64;
            for sig in [Signal::V, Signal::W, Signal::OmegaR, Signal::OmegaL] {
                let (a, b) = (
                    out.get(sig).expect("replayed"),
                    log.get(sig).expect("logged"),
                );
                assert_eq!(a.len(), log.len() - from);
                for k in 0..a.len() {
                    worst = worst.max((a[k] - b[from + k]).abs());
                }
            }
            assert!(
                worst < tolerance,
                "from sample {from}: the replay departs from the run by {worst:e}"
            );
        }
    }

    #[test]
    fn refuses_a_log_without_the_plants_inputs() {
        let log = Log::uniform(
            "run.csv",
            0.0,
            1e-3,
            vec![(Signal::V, vec![0.0; 200]), (Signal::W, vec![0.0; 200])],
        )
        .expect("a valid log");
        let e = replay(&paper_with(DifferentialDrive::default()), &log, 0).unwrap_err();
        let text = e.to_string();
        assert!(
            text.contains("run.csv") && text.contains("`tau_r`"),
            "{text}"
        );
    }
}
