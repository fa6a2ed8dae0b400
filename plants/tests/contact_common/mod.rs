//! What the contact tests share: an open-loop run of a plant by RK4 with held inputs, and
//! the energy bookkeeping of the balance tests.

use wmr_core::plant::{rk4_step, StagePerturbations};
use wmr_core::{Plant, PlantState, Vec2};

/// The state `(x, z)` of a plant with internal states.
pub struct Run {
    /// The rigid state.
    pub x: PlantState,
    /// The internal states.
    pub z: Vec<f64>,
}

/// Integrates `plant` from `x0` (internal states from [`Plant::initial_internal`]) for
/// `steps` RK4 steps of `dt`, the input `u(t)` held over each step; calls
/// `each(t, run, before, after)` at every step's start and once at the end, with the inputs
/// held over the step that ends there (`before`) and the one that starts (`after`; the last
/// input at both ends of the run).
pub fn simulate<P: Plant>(
    plant: &P,
    x0: PlantState,
    dt: f64,
    steps: usize,
    u: impl Fn(f64) -> Vec2,
    mut each: impl FnMut(f64, &Run, &Vec2, &Vec2),
) -> Run {
    let mut run = Run {
        x: x0,
        z: vec![0.0; plant.internal_names().len()],
    };
    plant.initial_internal(&x0, &mut run.z);
    let d = StagePerturbations::default();
    let mut before = u(0.0);
    for j in 0..steps {
        let t = j as f64 * dt;
        let after = u(t);
        each(t, &run, &before, &after);
        run.x = rk4_step(plant, t, dt, &run.x, &mut run.z, &after, &d);
        before = after;
    }
    each(steps as f64 * dt, &run, &before, &before);
    run
}

/// The energy balance of a run: work of the wheel torques, work dissipated by slip, both by
/// the trapezoidal rule over the integration steps, and the kinetic energy at both ends.
#[derive(Default)]
pub struct Balance {
    /// `int (tau_r omega_r + tau_l omega_l) dt` (J).
    pub input: f64,
    /// `int slip_power dt` (J).
    pub dissipated: f64,
    /// Kinetic energy at the start (J).
    pub start: f64,
    /// Kinetic energy at the end (J).
    pub end: f64,
    last: Option<(f64, f64, f64)>,
    min_power: f64,
}

impl Balance {
    /// Adds the sample at `t`: the wheel speeds `omega`, the inputs held before and after it
    /// (N m), the slip power `p_slip` (W) and the kinetic energy `kinetic` (J). Each step's
    /// input work uses that step's input at both of its ends.
    pub fn add(
        &mut self,
        t: f64,
        omega: Vec2,
        before: &Vec2,
        after: &Vec2,
        p_slip: f64,
        kinetic: f64,
    ) {
        let (p_in_end, p_in) = (before.dot(&omega), after.dot(&omega));
        match self.last {
            None => self.start = kinetic,
            Some((t0, p0, s0)) => {
                self.input += 0.5 * (t - t0) * (p0 + p_in_end);
                self.dissipated += 0.5 * (t - t0) * (s0 + p_slip);
            }
        }
        self.min_power = self.min_power.min(p_slip);
        self.end = kinetic;
        self.last = Some((t, p_in, p_slip));
    }

    /// The smallest slip power seen (W): never negative, since friction only removes energy.
    pub fn min_slip_power(&self) -> f64 {
        self.min_power
    }

    /// `input - (end - start) - dissipated` (J): zero to integration accuracy.
    pub fn residual(&self) -> f64 {
        self.input - (self.end - self.start) - self.dissipated
    }
}

/// The value of the output `name` of `plant` at `(t, x, z)` with input `u`.
pub fn output<P: Plant>(plant: &P, name: &str, t: f64, run: &Run, u: &Vec2) -> f64 {
    let names = plant.output_names();
    let mut out = vec![0.0; names.len()];
    plant.outputs(t, &run.x, &run.z, u, &mut out);
    out[names
        .iter()
        .position(|n| *n == name)
        .expect("an output of the plant")]
}
