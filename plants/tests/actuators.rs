//! The actuators against independent values: the DC motor's closed-form steady states
//! (stall, no-load, viscous balance), the energy balance of motor and robot, and the
//! zero-lag limit.

use serde::{Deserialize, Serialize};
use wmr_core::plant::{rk4_step, StagePerturbations};
use wmr_core::{Actuator, Perturbation, Plant, PlantState, Vec2};
use wmr_plants::actuator::{Command, Control, DcMotor, Lag};
use wmr_plants::{Actuated, DifferentialDrive, NominalParameters};

const PAPER: NominalParameters = NominalParameters::PAPER;

fn exact() -> Box<dyn Plant> {
    Box::new(DifferentialDrive::exact(PAPER))
}

/// A frictionless-or-not motor driven by voltage, without Coulomb friction.
fn voltage_motor(viscous: f64) -> DcMotor {
    DcMotor {
        control: Control::Voltage,
        viscous_friction: viscous,
        coulomb_friction: 0.0,
        ..DcMotor::default()
    }
}

/// Integrates `plant` from rest with the input `u(t)` held over each control period `h`
/// (`m` RK4 steps of `h / m`), calling `each(t, x, z)` after every step.
fn integrate(
    plant: &dyn Plant,
    t_end: f64,
    h: f64,
    m: usize,
    u: impl Fn(f64) -> Vec2,
    mut each: impl FnMut(f64, &PlantState, &[f64], &Vec2),
) -> (PlantState, Vec<f64>) {
    let n_z = plant.internal_names().len();
    let mut x = PlantState::default();
    let mut z = vec![0.0; n_z];
    plant.initial_internal(&x, &mut z);
    let dt = h / m as f64;
    let periods = (t_end / h).round() as usize;
    for k in 0..periods {
        let held = plant.actuate(&u(k as f64 * h));
        for j in 0..m {
            let t = (k * m + j) as f64 * dt;
            x = rk4_step(
                plant,
                t,
                dt,
                &x,
                &mut z,
                &held,
                &StagePerturbations::default(),
            );
            each(t + dt, &x, &z, &held);
        }
    }
    (x, z)
}

#[test]
fn constant_voltage_settles_where_torque_balances_viscous_friction() {
    let volts = 6.0;
    for viscous in [0.0, 2e-3, 2e-2] {
        let motor = voltage_motor(viscous);
        let (n, kt, ke, r) = (
            motor.gear_ratio,
            motor.torque_constant,
            motor.back_emf_constant,
            motor.resistance,
        );
        let plant = Actuated::new(exact(), Box::new(motor));
        let (x, z) = integrate(
            &plant,
            1.0,
            1e-3,
            10,
            |_| Vec2::new(volts, volts),
            |_, _, _, _| {},
        );
        // N k_t (V - k_e N omega) / R = b omega: omega = N k_t V / (R b + k_t k_e N^2); with
        // b = 0 the no-load speed V / (k_e N), at zero current.
        let omega = n * kt * volts / (r * viscous + kt * ke * n * n);
        let speed = x.nu[0] / PAPER.wheel_radius;
        assert!(
            (speed - omega).abs() < 1e-9 * omega,
            "b = {viscous}: {speed} vs {omega}"
        );
        let current = (volts - ke * n * omega) / r;
        assert!(
            (z[0] - current).abs() < 1e-9,
            "b = {viscous}: i {} vs {current}",
            z[0]
        );
        assert!(x.nu[1].abs() < 1e-12, "equal voltages drive straight");
    }
}

#[test]
fn a_stalled_motor_draws_v_over_r_and_gives_the_stall_torque() {
    let motor = voltage_motor(1e-3);
    let (u, omega) = (Vec2::new(12.0, -12.0), Vec2::zeros());
    // The armature alone (wheels held): L i' = u - R i, integrated by RK4 for 50 L/R.
    let (mut z, dt) = ([0.0; 2], 1e-5);
    let f = |z: &[f64; 2]| {
        let mut dz = [0.0; 2];
        motor.torque(0.0, &u, &omega, z, &mut dz);
        dz
    };
    let add = |z: &[f64; 2], k: &[f64; 2], s: f64| [z[0] + s * k[0], z[1] + s * k[1]];
    for _ in 0..(50.0 * motor.inductance / motor.resistance / dt) as usize {
        let k1 = f(&z);
        let k2 = f(&add(&z, &k1, dt / 2.0));
        let k3 = f(&add(&z, &k2, dt / 2.0));
        let k4 = f(&add(&z, &k3, dt));
        for i in 0..2 {
            z[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let stall_current = 12.0 / motor.resistance;
    assert!((z[0] - stall_current).abs() < 1e-9 && (z[1] + stall_current).abs() < 1e-9);
    let tau = motor.torque(0.0, &u, &omega, &z, &mut [0.0; 2]);
    let stall = motor.gear_ratio * motor.torque_constant * stall_current;
    assert!(
        (tau[0] - stall).abs() < 1e-9 && (tau[1] + stall).abs() < 1e-9,
        "{tau}"
    );
}

#[test]
fn ideal_current_control_gives_the_torque_within_the_voltage_limit() {
    let motor = DcMotor {
        coulomb_friction: 0.0,
        viscous_friction: 0.0,
        ..DcMotor::default()
    };
    let (n, kt, ke, r, v) = (
        motor.gear_ratio,
        motor.torque_constant,
        motor.back_emf_constant,
        motor.resistance,
        motor.voltage_limit,
    );
    let omega = Vec2::new(5.0, -5.0);
    let mut out = [0.0; 6];
    // A small torque is delivered exactly, at the voltage R i + k_e N omega.
    motor.outputs(0.0, &Vec2::new(0.5, 0.5), &omega, &[], &mut out);
    let i = 0.5 / (n * kt);
    assert!((out[2] - 0.5).abs() < 1e-12 && (out[0] - (r * i + ke * n * 5.0)).abs() < 1e-12);
    // A huge one saturates the voltage: i = (V - k_e N omega) / R.
    motor.outputs(0.0, &Vec2::new(100.0, 100.0), &omega, &[], &mut out);
    assert!(
        (out[0] - v).abs() < 1e-12 && (out[1] - v).abs() < 1e-12,
        "{out:?}"
    );
    assert!((out[4] - (v - ke * n * 5.0) / r).abs() < 1e-12);
    assert!((out[5] - (v + ke * n * 5.0) / r).abs() < 1e-12);
}

/// An actuated robot with two more states: the electrical energy in, `int u i dt`, and the
/// energy dissipated, `int (R i^2 + b omega^2 + c tanh(omega / omega_c) omega) dt`, summed
/// over the wheels, so that RK4 integrates them with the motion.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Metered {
    plant: Actuated,
    motor: DcMotor,
}

#[typetag::serde(name = "metered_test")]
impl Plant for Metered {
    fn derivative(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState {
        let n = z.len() - 2;
        let f = self.plant.derivative(t, x, &z[..n], u, d, &mut dz[..n]);
        let mut out = [0.0; 4];
        self.plant.outputs(t, x, &z[..n], u, &mut out);
        let omega = self.plant.wheel_speeds(t, x, z).unwrap();
        let m = &self.motor;
        (dz[n], dz[n + 1]) = (0.0, 0.0);
        for k in 0..2 {
            let (i, w) = (z[k], omega[k]);
            dz[n] += out[k] * i;
            dz[n + 1] += m.resistance * i * i
                + m.viscous_friction * w * w
                + m.coulomb_friction * (w / m.coulomb_speed).tanh() * w;
        }
        f
    }
    fn internal_names(&self) -> Vec<&'static str> {
        let mut names = self.plant.internal_names();
        names.extend(["energy_in", "energy_lost"]);
        names
    }
    fn actuate(&self, u: &Vec2) -> Vec2 {
        self.plant.actuate(u)
    }
}

#[test]
fn electrical_power_is_kinetic_energy_rate_plus_dissipation() {
    for control in [Control::Voltage, Control::Pi] {
        let motor = DcMotor {
            control,
            coulomb_friction: 0.02,
            ..DcMotor::default()
        };
        let metered = Metered {
            plant: Actuated::new(exact(), Box::new(motor.clone())),
            motor: motor.clone(),
        };
        let command = |t: f64| match control {
            Control::Voltage => Vec2::new(6.0 + 4.0 * (3.0 * t).sin(), 5.0 * (2.0 * t).cos()),
            _ => Vec2::new(0.8 * (3.0 * t).sin() + 0.3, 0.6 * (2.0 * t).cos()),
        };
        let (x, z) = integrate(&metered, 2.0, 1e-3, 50, command, |_, _, _, _| {});
        // Kinetic (body and reflected rotors) and magnetic energy, from rest.
        let jw = motor.gear_ratio * motor.gear_ratio * motor.rotor_inertia;
        let (r, b) = (PAPER.wheel_radius, PAPER.half_track);
        let (wr, wl) = ((x.nu[0] + b * x.nu[1]) / r, (x.nu[0] - b * x.nu[1]) / r);
        let stored = 0.5 * PAPER.mass * x.nu[0].powi(2)
            + 0.5 * PAPER.inertia * x.nu[1].powi(2)
            + 0.5 * jw * (wr * wr + wl * wl)
            + 0.5 * motor.inductance * (z[0] * z[0] + z[1] * z[1]);
        let n = z.len() - 2;
        let (e_in, e_lost) = (z[n], z[n + 1]);
        let gap = (e_in - stored - e_lost).abs();
        assert!(
            e_in > 1.0 && stored > 0.01 * e_in,
            "{control:?}: {e_in} J in, {stored} stored"
        );
        assert!(
            gap < 1e-7 * e_in,
            "{control:?}: in {e_in}, stored {stored}, lost {e_lost}, gap {gap}"
        );
    }
}

/// The largest pose difference over a run between the bare plant and the lagged one.
fn lag_error(tau_c: f64) -> f64 {
    let u = |t: f64| Vec2::new(0.2 * t.sin() + 0.1, 0.15 * (2.0 * t).cos());
    let bare = exact();
    let lagged = Actuated::new(
        exact(),
        Box::new(Lag {
            tau_c,
            command: Command::default(),
        }),
    );
    let mut poses = Vec::new();
    integrate(&*bare, 3.0, 1e-3, 10, u, |_, x, _, _| poses.push(x.pose));
    let mut k = 0;
    let mut worst: f64 = 0.0;
    integrate(&lagged, 3.0, 1e-3, 10, u, |_, x, _, _| {
        let p = poses[k];
        worst = worst.max((x.pose.x - p.x).hypot(x.pose.y - p.y));
        k += 1;
    });
    worst
}

#[test]
fn the_lag_approaches_the_bare_plant_as_tau_c_shrinks() {
    let taus = [0.04, 0.02, 0.01, 0.005];
    let errors = taus.map(lag_error);
    // First order in tau_c: the error over tau_c settles to a constant as tau_c -> 0.
    let slope = |k: usize| errors[k] / taus[k];
    for k in 1..4 {
        assert!(errors[k] < 0.52 * errors[k - 1], "{errors:?}");
    }
    assert!((slope(3) - slope(2)).abs() < 0.01 * slope(3), "{errors:?}");
    assert_eq!(lag_error(0.0), 0.0, "tau_c = 0 is the bare plant");
}
