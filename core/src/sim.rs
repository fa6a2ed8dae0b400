//! The sampled-control simulator and the observers it feeds.
//!
//! At each sample `t_k = k h` (`h = control_every * dt`, `k = 0..N`) the controllers read the
//! (measured) state: the kinematic controller computes `nu_c, nu_c'`, the dynamic controller
//! computes `u_k` and advances its own state by forward Euler; observers see the sample; then
//! `u_k` is held while the plant takes `control_every` classic RK4 steps of `dt`, with
//! disturbances evaluated at every stage (docs/model.md, "Sampled control").

use crate::command_path::CommandPathState;
use crate::disturbance::{Disturbance, Perturbation};
use crate::error::{positive, ConfigError, Field, SimError, MAX_ANGLE};
use crate::plant::{rk4_step, Plant, PlantState, StagePerturbations, MAX_INTERNAL, MAX_OUTPUTS};
use crate::reference::Reference;
use crate::sensor::{GaussianSensor, GaussianState};
use serde::{Deserialize, Serialize};
use wmr_controllers::{
    CascadeController, CascadeOutput, InputKind, KinematicInput, PoseError, RefSample, Setup, Vec2,
    VelocityCommand, MAX_CHANNELS,
};

/// Time stepping and stop conditions of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimSettings {
    /// Final time (s).
    pub t_end: f64,
    /// Integration step of the plant (s).
    pub dt: f64,
    /// Controller period as a whole number of integration steps (1: the paper's 1 ms).
    #[serde(default = "one")]
    pub control_every: u32,
    /// A run whose position error exceeds this (m) stops as diverged. Unset, it follows the
    /// scenario's scale: half the diagonal of the box the reference path spans over the run,
    /// and at least 1 m ([`default_divergence_bound`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_position_error: Option<f64>,
    /// What the controller measures (exact and immediate unless set).
    #[serde(default, skip_serializing_if = "GaussianSensor::is_ideal")]
    pub sensor: GaussianSensor,
}

fn one() -> u32 {
    1
}

/// The divergence bound of a run whose settings give none: half the diagonal of the bounding
/// box of the reference path over `[0, t_end]` (sampled at 1001 times), at least 1 m. On the
/// paper's 6 m sinusoid it is 3 m.
pub fn default_divergence_bound<R: Reference + ?Sized>(reference: &R, t_end: f64) -> f64 {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for i in 0..=1000 {
        let p = reference.sample(t_end * i as f64 / 1000.0).pose;
        for (j, v) in [p.x, p.y].into_iter().enumerate() {
            lo[j] = lo[j].min(v);
            hi[j] = hi[j].max(v);
        }
    }
    let half_diagonal = 0.5 * (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    if half_diagonal.is_finite() {
        half_diagonal.max(1.0)
    } else {
        1.0
    }
}

/// The most control samples a run may have (a 20-column trace of them is about 2.4 GB).
pub const MAX_SAMPLES: u64 = 15_000_000;

/// The most plant integration steps a run may take (about two minutes of the paper's plant).
pub const MAX_PLANT_STEPS: u64 = 1_000_000_000;

impl SimSettings {
    /// Controller period `h = control_every * dt` (s).
    pub fn control_period(&self) -> f64 {
        self.control_every as f64 * self.dt
    }

    /// Number of control periods `N`; the run has `N + 1` samples, `k = 0..N`.
    pub fn periods(&self) -> u64 {
        (self.t_end / self.control_period()).round() as u64
    }

    /// Checks the settings; the error names the field.
    pub fn validate(&self) -> Result<(), ConfigError> {
        positive(Field::key("t_end"), self.t_end, "the final time")?;
        positive(Field::key("dt"), self.dt, "the integration step")?;
        if let Some(bound) = self.max_position_error {
            positive(
                Field::key("max_position_error"),
                bound,
                "the divergence bound (m)",
            )?;
        }
        self.sensor.validate().map_err(|e| e.within("sensor"))?;
        if self.control_every == 0 {
            return Err(ConfigError::at(
                "control_every",
                "must be a whole number >= 1",
            ));
        }
        // Every count is checked in floating point, before any cast to an integer.
        let h = self.control_period();
        let n = self.t_end / h;
        if !(n.is_finite() && n + 1.0 <= MAX_SAMPLES as f64) {
            return Err(ConfigError::at(
                "t_end",
                format!(
                    "t_end / (control_every * dt) = {n:.3e} periods, more than the {MAX_SAMPLES} \
                     samples a run may have; shorten t_end or lengthen the control period"
                ),
            ));
        }
        let plant_steps = self.t_end / self.dt;
        if plant_steps > MAX_PLANT_STEPS as f64 {
            return Err(ConfigError::at(
                "dt",
                format!(
                    "t_end / dt = {plant_steps:.3e} plant steps, more than the {MAX_PLANT_STEPS:e} \
                     a run may take; lengthen dt or shorten t_end"
                ),
            ));
        }
        // Within a millionth of a period, whatever the run length: the last sample is t_end.
        if (n - n.round()).abs() > 1e-6 {
            return Err(ConfigError::at(
                "t_end",
                format!(
                    "t_end = {:?} is not a whole number of control periods ({h:?} s): it lies \
                     {:.3} periods past {:?}; make it a multiple of control_every * dt",
                    self.t_end,
                    n - n.floor(),
                    n.floor() * h
                ),
            ));
        }
        Ok(())
    }
}

/// What observers are told before the first sample.
#[derive(Clone, Debug)]
pub struct RunInfo {
    /// Number of samples the run will have if it completes, `N + 1`.
    pub samples: usize,
    /// Controller period `h` (s).
    pub control_period: f64,
    /// What the plant input means (names its trace columns).
    pub input: InputKind,
    /// Whether the plant models its actuators, so that the applied input can differ from the
    /// commanded one (traces then record both).
    pub actuators: bool,
    /// The plant's internal states, by name ([`Plant::internal_names`]).
    pub internal: Vec<&'static str>,
    /// The plant's derived outputs, by name ([`Plant::output_names`]).
    pub outputs: Vec<&'static str>,
    /// Diagnostic channel names: the dynamic controller's, then the kinematic controller's.
    pub channels: Vec<&'static str>,
    /// Steps at which a controller fell back to a degraded output: 0 when observers start,
    /// the run's total in the value [`Simulator::run`] returns.
    pub fallbacks: u64,
}

/// Diagnostic channels of both controllers at one sample.
pub type SampleChannels = [f64; 2 * MAX_CHANNELS];

/// Everything known at one sample `t_k`.
#[derive(Clone, Copy, Debug)]
pub struct Sample<'a> {
    /// Index of the sample, from 0.
    pub k: u64,
    /// Its time `t_k = k T_c` (s).
    pub t: f64,
    /// The (true) plant state at `t_k`.
    pub state: PlantState,
    /// The state the laws saw at `t_k`: the true state, or what the sensor or estimator made
    /// of it.
    pub seen: PlantState,
    /// The plant's internal states at `t_k`, as named by [`RunInfo::internal`].
    pub internal: &'a [f64],
    /// The plant's derived outputs at `t_k`, as named by [`RunInfo::outputs`].
    pub outputs: &'a [f64],
    /// The reference robot at `t_k` (eq 4).
    pub reference: RefSample,
    /// The tracking error `e = (e1, e2, e3)` (eq 5).
    pub error: PoseError,
    /// The kinematic law's command `nu_c` and its derivative (eq 7).
    pub command: VelocityCommand,
    /// The input `u_k` the law commanded.
    pub u: Vec2,
    /// The input the plant applies over `[t_k, t_k + h)` (`u` after its command path and
    /// actuators).
    pub applied: Vec2,
    /// Diagnostic channels, as named by [`RunInfo::channels`]; `n_channels` are meaningful.
    pub channels: SampleChannels,
    /// How many of `channels` are meaningful.
    pub n_channels: usize,
}

impl Sample<'_> {
    /// This sample without the plant's internal states and outputs: what a recording of the
    /// rigid state, the reference and the commands keeps past the run.
    pub fn rigid(&self) -> Sample<'static> {
        Sample {
            internal: &[],
            outputs: &[],
            ..*self
        }
    }
}

/// Sees every sample of a run, like an argmin observer. Only [`Observer::observe`] is
/// required; `observe` is on the hot path and must not allocate (allocate in `start`).
pub trait Observer {
    /// Called once before the first sample is observed.
    fn start(&mut self, info: &RunInfo) {
        let _ = info;
    }
    /// Called at every sample.
    fn observe(&mut self, sample: &Sample);
}

impl<A: Observer, B: Observer> Observer for (A, B) {
    fn start(&mut self, info: &RunInfo) {
        self.0.start(info);
        self.1.start(info);
    }
    fn observe(&mut self, sample: &Sample) {
        self.0.observe(sample);
        self.1.observe(sample);
    }
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn start(&mut self, info: &RunInfo) {
        (**self).start(info);
    }
    fn observe(&mut self, sample: &Sample) {
        (**self).observe(sample);
    }
}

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
            channels: Vec::new(),
            fallbacks: 0,
        };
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
        self.plant.initial_internal(&x, z);
        check_internal(0.0, &info.internal, z)?;
        let mut outputs = [0.0; MAX_OUTPUTS];
        let outputs = &mut outputs[..n_out];
        // The disturbance at the end of one RK4 step is the one at the start of the next.
        let mut d_start = Perturbation::at(self.disturbances, 0.0);
        let mut sensor = GaussianState::new(&settings.sensor);
        for k in 0..=n {
            let t = (k * m) as f64 * dt;
            let reference = self.reference.sample(t);
            // The controllers see the measurement; the observers, the true state and error.
            let seen = sensor.measure(&x);
            let error = PoseError::between(&reference.pose, &x.pose);
            let CascadeOutput {
                kinematic: kin,
                dynamic: out,
            } = self.controller.control(&KinematicInput {
                t,
                pose: seen.pose,
                nu: seen.nu,
                reference: &reference,
                error: if sensor.is_ideal() {
                    error
                } else {
                    PoseError::between(&reference.pose, &seen.pose)
                },
            });
            let (dyn_ch, kin_ch) = (out.channels.values(), kin.channels.values());
            if k == 0 {
                // The channels come with the first outputs; observers start with their names.
                (n_dyn, n_kin) = (dyn_ch.len(), kin_ch.len());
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
                x = rk4_step(self.plant, t_j, dt, &x, z, &applied, &d);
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
