//! What a run tells its observers: [`RunInfo`] once, then a [`Sample`] at every control
//! sample, and the [`Observer`] trait that sees them.

use crate::plant::PlantState;
use wmr_controllers::{
    Estimate, InputKind, PoseError, RefSample, Vec2, VelocityCommand, MAX_CHANNELS,
};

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
    /// The plant's internal states, by name ([`crate::Plant::internal_names`]).
    pub internal: Vec<&'static str>,
    /// The plant's derived outputs, by name ([`crate::Plant::output_names`]).
    pub outputs: Vec<&'static str>,
    /// Whether the laws see an estimator's estimate (`Some`), and whether it comes with a
    /// pose covariance (`Some(true)`: traces and metrics then also report the NEES).
    pub estimate: Option<bool>,
    /// Diagnostic channel names: the dynamic controller's, then the kinematic controller's.
    pub channels: Vec<&'static str>,
    /// Steps at which a controller fell back to a degraded output: 0 when observers start,
    /// the run's total in the value [`crate::Simulator::run`] returns.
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
    /// The estimator's output at `t_k` (its pose and velocity are `seen`), with its pose
    /// covariance where it keeps one; `None` without an estimator.
    pub estimate: Option<&'a Estimate>,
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
    /// This sample without the plant's internal states, outputs and estimator output (`seen`
    /// stays): what a recording of the rigid state, the reference and the commands keeps past
    /// the run.
    pub fn rigid(&self) -> Sample<'static> {
        Sample {
            internal: &[],
            outputs: &[],
            estimate: None,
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
