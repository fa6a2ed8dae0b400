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
pub fn simulate<P: Plant + ?Sized>(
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
    max_power: f64,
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
        self.max_power = self.max_power.max(p_slip);
        self.end = kinetic;
        self.last = Some((t, p_in, p_slip));
    }

    /// The largest slip power seen (W).
    pub fn max_slip_power(&self) -> f64 {
        self.max_power
    }

    /// Asserts that slip never fed energy in and that `input - (end - start) - dissipated`
    /// is zero to 1e-6 of the input work.
    pub fn assert_closes(&self) {
        assert!(self.min_power >= 0.0, "slip power {} W", self.min_power);
        let residual = self.input - (self.end - self.start) - self.dissipated;
        assert!(
            residual.abs() < 1e-6 * self.input.abs(),
            "{residual} J of {} J",
            self.input
        );
    }
}

/// The energy balance of 1 s of `plant` from `x0` under the torques `u(t)`, by steps of
/// 10 us, for a body of mass `m` and inertia `i` on drive trains of inertia `j` each:
/// `T = m (v^2 + v_y^2) / 2 + i w^2 / 2 + j (omega_r^2 + omega_l^2) / 2`.
pub fn balance_of<P: Plant + ?Sized>(
    plant: &P,
    x0: PlantState,
    u: impl Fn(f64) -> Vec2,
    (m, i, j): (f64, f64, f64),
) -> Balance {
    let kinetic = |run: &Run| {
        let (v, w, v_y) = (run.x.nu[0], run.x.nu[1], run.z[2]);
        0.5 * m * (v * v + v_y * v_y)
            + 0.5 * i * w * w
            + 0.5 * j * (run.z[0].powi(2) + run.z[1].powi(2))
    };
    let mut balance = Balance::default();
    simulate(plant, x0, 1e-5, 100_000, u, |t, run, before, after| {
        let p_slip = output(plant, "slip_power", t, run, after);
        let omega = Vec2::new(run.z[0], run.z[1]);
        balance.add(t, omega, before, after, p_slip, kinetic(run));
    });
    balance
}

/// The value of the output `name` of `plant` at `(t, x, z)` with input `u`.
pub fn output<P: Plant + ?Sized>(plant: &P, name: &str, t: f64, run: &Run, u: &Vec2) -> f64 {
    let names = plant.output_names();
    let mut out = vec![0.0; names.len()];
    plant.outputs(t, &run.x, &run.z, u, &mut out);
    out[names
        .iter()
        .position(|n| *n == name)
        .expect("an output of the plant")]
}

/// A way to spoil a valid plant, and the field its validation must then name.
pub type Spoil<P> = (fn(&mut P), &'static str);

/// Checks that the default plant validates and that each spoiled one is refused by the
/// field named.
pub fn assert_refused<P: Plant + Default>(spoils: &[Spoil<P>]) {
    assert!(P::default().validate().is_ok());
    for (spoil, field) in spoils {
        let mut p = P::default();
        spoil(&mut p);
        assert_eq!(p.validate().unwrap_err().field(), *field);
    }
}

/// Drives `plant` from rest for 1 s with the torque `tau` (N m) on both sides and checks the
/// straight line: no yaw, no lateral velocity, and the momentum of body (mass `m`) and drive
/// trains (inertia `j` per side, rims of radius `r`), on which the floor's forces are
/// internal: `m v + j (omega_r + omega_l) / r = 2 tau t / r`. Returns the final state.
pub fn assert_straight<P: Plant + ?Sized>(plant: &P, tau: f64, (m, j, r): (f64, f64, f64)) -> Run {
    let u = Vec2::new(tau, tau);
    let run = simulate(
        plant,
        PlantState::default(),
        1e-5,
        100_000,
        |_| u,
        |_, _, _, _| {},
    );
    let momentum = m * run.x.nu[0] + j * (run.z[0] + run.z[1]) / r;
    assert!(
        (momentum - 2.0 * tau / r).abs() < 1e-9 * momentum,
        "{momentum}"
    );
    assert_eq!(
        (run.x.nu[1], run.z[2], run.x.pose.y, run.x.pose.phi),
        (0.0, 0.0, 0.0, 0.0)
    );
    run
}
