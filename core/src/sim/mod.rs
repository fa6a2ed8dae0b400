//! The sampled-control simulator and the observers it feeds.
//!
//! At each sample `t_k = k h` (`h = control_every * dt`, `k = 0..N`) the controllers read the
//! (measured) state: the kinematic controller computes `nu_c, nu_c'`, the dynamic controller
//! computes `u_k` and advances its own state by forward Euler; observers see the sample; then
//! `u_k` is held while the plant takes `control_every` classic RK4 steps of `dt`, with
//! disturbances evaluated at every stage (docs/model.md, "Sampled control").

mod sample;
mod settings;

pub use sample::{Observer, RunInfo, Sample, SampleChannels};
pub use settings::{default_divergence_bound, SimSettings, MAX_PLANT_STEPS, MAX_SAMPLES};

use crate::command_path::CommandPathState;
use crate::disturbance::{Disturbance, Perturbation};
use crate::error::{ConfigError, SimError, MAX_ANGLE};
use crate::plant::{rk4_step, Plant, PlantState, StagePerturbations, MAX_INTERNAL, MAX_OUTPUTS};
use crate::reference::Reference;
use crate::sensing::{truth, EstimatorSetup, Sensing, WithWheelAngles};
use crate::sensor::GaussianState;
use wmr_controllers::{
    CascadeController, CascadeOutput, KinematicInput, PoseError, Setup, Vec2, VelocityCommand,
    MAX_CHANNELS,
};

/// Why a run did not complete: a configuration refused before the first step, or a
/// divergence during it (the observers keep what they saw).
#[derive(Clone, Debug, thiserror::Error, PartialEq)]
pub enum RunError {
    #[error("invalid configuration: {0}")]
    /// The configuration was refused before the first step.
    Config(#[from] ConfigError),
    #[error("{0}")]
    /// The run diverged.
    Diverged(#[from] SimError),
}

/// What a law's controller is built for in this loop: the control period, the plant's input
/// kind and its nominal model.
pub fn setup<P: Plant + ?Sized>(plant: &P, settings: &SimSettings) -> Setup {
    Setup {
        control_period: settings.control_period(),
        input: plant.input_kind(),
        nominal: plant.nominal_model(),
    }
}

/// Checks the parts of a loop other than its controllers (which their laws check when they
/// build them): settings, plant, reference and disturbances, each error within its section.
pub fn check<P: Plant + ?Sized, R: Reference + ?Sized>(
    settings: &SimSettings,
    plant: &P,
    reference: &R,
    disturbances: &[Box<dyn Disturbance>],
) -> Result<(), ConfigError> {
    settings.validate().map_err(|e| e.within("sim"))?;
    plant.validate().map_err(|e| e.within("plant"))?;
    (plant.command_path())
        .resolve(settings.control_period())
        .map_err(|e| e.within("plant"))?;
    reference.validate().map_err(|e| e.within("reference"))?;
    let levels = plant.disturbance_levels();
    for (i, d) in disturbances.iter().enumerate() {
        let section = format!("disturbances[{i}]");
        d.validate().map_err(|e| e.within(&section))?;
        if !levels.contains(&d.level()) {
            return Err(ConfigError::at(
                "level",
                format!(
                    "this plant takes no disturbance at level `{}`; remove it or use a plant that does",
                    d.level().name()
                ),
            )
            .within(&section));
        }
    }
    Ok(())
}

/// One closed loop: a plant, a reference, a running cascade of a kinematic and a dynamic
/// controller, and disturbances. Generic so that concrete types run without dynamic dispatch,
/// and the cascades that scenario files build (one trait object) run through the same code.
///
/// The paper's ASMDC run (docs/model.md, section 9) from concrete types, to 10 s, gives the
/// 5-10 s RMS position error of the README's table (1.383 mm):
///
/// ```
/// use wmr_controllers::{Asmdc, Backstepping, Build, Cascade};
/// use wmr_core::reference::Sinusoid;
/// use wmr_core::{sim, Disturbance, Harmonic, Initial, Metrics, SimSettings, Simulator, Window};
/// use wmr_plants::DifferentialDrive;
///
/// let plant = DifferentialDrive::default(); // nominal 4 kg, 3.75 kg m^2; actual 6 kg, 5 kg m^2
/// let reference = Sinusoid::default(); // y_r = 0.5 + 0.25 sin(0.2 pi t), x_r = 0.3 + 0.2 t
/// let disturbances: Vec<Box<dyn Disturbance>> = vec![Box::new(Harmonic::default())]; // eq 19
/// let settings = SimSettings {
///     t_end: 10.0,
///     dt: 1e-3,
///     control_every: 1,
///     max_position_error: Some(2.0),
///     sensor: Default::default(),
/// };
/// let setup = sim::setup(&plant, &settings);
/// let mut controller = Cascade {
///     kinematic: Backstepping::PAPER.build(&setup)?, // eq 7
///     dynamic: Asmdc::PAPER.build(&setup)?,         // eqs 24, 25
/// };
/// let mut metrics = Metrics::new(&[Window::new("5-10s", 5.0, 10.0)]);
/// let mut simulator = Simulator {
///     plant: &plant,
///     reference: &reference,
///     controller: &mut controller,
///     disturbances: &disturbances,
///     sensing: Default::default(), // the laws see the true state
/// };
/// let info = simulator.run(&settings, &Initial::default().state(), &mut metrics)?;
/// assert_eq!(info.samples, 10_001); // t_k = k ms, k = 0..=10 000
/// let late = metrics.window("5-10s").unwrap();
/// assert_eq!(late.samples, 5_001);
/// assert!((late.position.rms * 1e3 - 1.383).abs() < 5e-4, "{}", late.position.rms);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub struct Simulator<'a, P: ?Sized, R: ?Sized, C: ?Sized> {
    /// The robot.
    pub plant: &'a P,
    /// The trajectory to track.
    pub reference: &'a R,
    /// The running cascade of the two controllers.
    pub controller: &'a mut C,
    /// The input disturbances, added together.
    pub disturbances: &'a [Box<dyn Disturbance>],
    /// The sensors and estimator between the plant and the laws (none: the laws see the
    /// `[sim.sensor]` measurement).
    pub sensing: Sensing<'a>,
}

impl<P, R, C> Simulator<'_, P, R, C>
where
    P: Plant + ?Sized,
    R: Reference + ?Sized,
    C: CascadeController + ?Sized,
{
    /// Runs from `initial` to `t_end`, feeding `observer` every sample. The controller must
    /// have been built for [`setup`] of this plant and settings, and be in the state the run
    /// starts from. Stops early with [`RunError::Diverged`] on a non-finite quantity or a
    /// position error beyond `settings.max_position_error`; the observer keeps every sample up
    /// to there (the offending sample included when it was observable).
    pub fn run<O: Observer + ?Sized>(
        &mut self,
        settings: &SimSettings,
        initial: &PlantState,
        observer: &mut O,
    ) -> Result<RunInfo, RunError> {
        check(settings, self.plant, self.reference, self.disturbances)?;
        self.sensing.check(
            self.plant,
            settings.control_period(),
            settings.sensor.is_ideal(),
        )?;
        let n = settings.periods();
        let m = settings.control_every as u64;
        let dt = settings.dt;
        let bound = settings
            .max_position_error
            .unwrap_or_else(|| default_divergence_bound(self.reference, settings.t_end));
        let mut info = RunInfo {
            samples: n as usize + 1,
            control_period: settings.control_period(),
            input: self.plant.input_kind(),
            actuators: self.plant.models_actuators(),
            internal: self.plant.internal_names(),
            outputs: self.plant.output_names(),
            estimate: None,
            channels: Vec::new(),
            fallbacks: 0,
        };
        // The plant's own internal states, then the wheel angles when a sensor reads them.
        let n_plant = info.internal.len();
        if self.sensing.needs_wheels() {
            info.internal.extend(WHEEL_ANGLES);
        }
        let (n_z, n_out) = (info.internal.len(), info.outputs.len());
        if n_z > MAX_INTERNAL || n_out > MAX_OUTPUTS {
            return Err(ConfigError::at(
                "type",
                format!(
                    "this plant has {n_z} internal states and {n_out} outputs; at most \
                     {MAX_INTERNAL} and {MAX_OUTPUTS} are supported"
                ),
            )
            .within("plant")
            .into());
        }
        let path = (self.plant.command_path())
            .resolve(settings.control_period())
            .map_err(|e| e.within("plant"))?;
        let mut path = CommandPathState::new(&path, settings.control_period());
        let (mut n_dyn, mut n_kin) = (0, 0);
        check_state(0.0, initial)?;
        let mut x = *initial;
        let mut z = [0.0; MAX_INTERNAL];
        let z = &mut z[..n_z];
        self.plant.initial_internal(&x, &mut z[..n_plant]);
        check_internal(0.0, &info.internal, z)?;
        let angles = WithWheelAngles {
            plant: self.plant,
            n: n_plant,
        };
        let mut sensing = self.sensing.start(&EstimatorSetup {
            control_period: settings.control_period(),
            nominal: self.plant.nominal_model(),
            initial: *initial,
        })?;
        let mut outputs = [0.0; MAX_OUTPUTS];
        let outputs = &mut outputs[..n_out];
        // The disturbance at the end of one RK4 step is the one at the start of the next.
        let mut d_start = Perturbation::at(self.disturbances, 0.0);
        let mut sensor = GaussianState::new(&settings.sensor);
        // Whether the laws see the true state, decided once.
        let ideal = sensing.is_none() && sensor.is_ideal();
        for k in 0..=n {
            let t = (k * m) as f64 * dt;
            let reference = self.reference.sample(t);
            // The controllers see the measurement or the estimate; the observers, the true
            // state and error too.
            let (seen, estimate) = match &mut sensing {
                None => (sensor.measure(&x), None),
                Some(run) => {
                    let e = run.step(&truth(self.plant, k, t, &x, z, n_plant));
                    let seen = PlantState {
                        pose: e.pose,
                        nu: e.nu,
                    };
                    check_estimate(t, &seen)?;
                    (seen, Some(e))
                }
            };
            let error = PoseError::between(&reference.pose, &x.pose);
            let CascadeOutput {
                kinematic: kin,
                dynamic: out,
            } = self.controller.control(&KinematicInput {
                t,
                pose: seen.pose,
                nu: seen.nu,
                reference: &reference,
                error: if ideal {
                    error
                } else {
                    PoseError::between(&reference.pose, &seen.pose)
                },
            });
            let (dyn_ch, kin_ch) = (out.channels.values(), kin.channels.values());
            if k == 0 {
                // The channels come with the first outputs; observers start with their names.
                (n_dyn, n_kin) = (dyn_ch.len(), kin_ch.len());
                info.estimate = estimate.map(|e| e.pose_covariance.is_some());
                info.channels = out
                    .channels
                    .names()
                    .iter()
                    .chain(kin.channels.names())
                    .copied()
                    .collect();
                observer.start(&info);
            } else if dyn_ch.len() != n_dyn || kin_ch.len() != n_kin {
                let (side, expected, got) = if dyn_ch.len() != n_dyn {
                    ("dynamic", n_dyn, dyn_ch.len())
                } else {
                    ("kinematic", n_kin, kin_ch.len())
                };
                return Err(SimError::Channels {
                    t,
                    side,
                    expected,
                    got,
                }
                .into());
            }
            let mut channels = [0.0; 2 * MAX_CHANNELS];
            channels[..n_dyn].copy_from_slice(dyn_ch);
            channels[n_dyn..n_dyn + n_kin].copy_from_slice(kin_ch);
            let applied = self.plant.actuate(&path.pass(&out.u));
            if n_out > 0 {
                self.plant.outputs(t, &x, z, &applied, outputs);
            }
            observer.observe(&Sample {
                k,
                t,
                state: x,
                seen,
                estimate: estimate.as_ref(),
                internal: z,
                outputs,
                reference,
                error,
                command: kin.command,
                u: out.u,
                applied,
                channels,
                n_channels: n_dyn + n_kin,
            });
            check_output(t, &kin.command, &out.u)?;
            let e = error.position();
            if e > bound {
                return Err(SimError::ErrorBound { t, value: e, bound }.into());
            }
            if k == n {
                break;
            }
            self.plant.hold(&mut x, &applied);
            for j in k * m..(k + 1) * m {
                let t_j = j as f64 * dt;
                let d = StagePerturbations {
                    start: d_start,
                    mid: Perturbation::at(self.disturbances, t_j + 0.5 * dt),
                    end: Perturbation::at(self.disturbances, (j + 1) as f64 * dt),
                };
                x = if n_z > n_plant {
                    rk4_step(&angles, t_j, dt, &x, z, &applied, &d)
                } else {
                    rk4_step(self.plant, t_j, dt, &x, z, &applied, &d)
                };
                d_start = d.end;
            }
            let t_next = ((k + 1) * m) as f64 * dt;
            check_state(t_next, &x)?;
            if n_z > 0 {
                check_internal(t_next, &info.internal, z)?;
            }
        }
        info.fallbacks = self.controller.fallbacks();
        Ok(info)
    }
}

/// Refuses a state with a non-finite value, or a heading beyond [`MAX_ANGLE`]: one
/// branch-free test inline (NaN fails both comparisons), the error built out of line so the
/// step's loop stays as small as it was before the angle bound.
#[inline(always)]
fn check_state(t: f64, x: &PlantState) -> Result<(), SimError> {
    let ok = (x.pose.x.abs() <= f64::MAX)
        & (x.pose.y.abs() <= f64::MAX)
        & (x.pose.phi.abs() <= MAX_ANGLE)
        & (x.nu[0].abs() <= f64::MAX)
        & (x.nu[1].abs() <= f64::MAX);
    if ok {
        Ok(())
    } else {
        Err(state_error(t, x))
    }
}

/// Why [`check_state`] refused `x`: its first non-finite component, else its heading.
#[cold]
#[inline(never)]
fn state_error(t: f64, x: &PlantState) -> SimError {
    match x.first_non_finite() {
        Some((quantity, value)) => SimError::NonFinite { t, quantity, value },
        None => SimError::Angle {
            t,
            value: x.pose.phi,
        },
    }
}

/// The trace names of the wheel angles the simulator integrates for sensors that read them.
pub const WHEEL_ANGLES: [&str; 2] = ["theta_r", "theta_l"];

/// Refuses a non-finite estimate, naming the component.
fn check_estimate(t: f64, seen: &PlantState) -> Result<(), SimError> {
    match seen.first_non_finite() {
        None => Ok(()),
        Some((name, value)) => Err(SimError::NonFinite {
            t,
            quantity: estimated(name),
            value,
        }),
    }
}

/// The trace name of an estimated component (`x` -> `x_hat`).
fn estimated(name: &str) -> &'static str {
    match name {
        "x" => "x_hat",
        "y" => "y_hat",
        "phi" => "phi_hat",
        "v" => "v_hat",
        _ => "w_hat",
    }
}

/// Refuses non-finite internal states, naming the first by its trace name.
fn check_internal(t: f64, names: &[&'static str], z: &[f64]) -> Result<(), SimError> {
    match names.iter().zip(z).find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((&quantity, &value)) => Err(SimError::NonFinite { t, quantity, value }),
    }
}

fn check_output(t: f64, c: &VelocityCommand, u: &Vec2) -> Result<(), SimError> {
    let named = [
        ("vc", c.nu_c[0]),
        ("wc", c.nu_c[1]),
        ("vc'", c.nu_c_dot[0]),
        ("wc'", c.nu_c_dot[1]),
        ("u[0]", u[0]),
        ("u[1]", u[1]),
    ];
    match named.into_iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((quantity, value)) => Err(SimError::NonFinite { t, quantity, value }),
    }
}
