//! The tests' and benches' simulated logs: `wmr`'s own plant (any plant a scenario TOML
//! names) driven open-loop by an input sequence, sampled into a [`Log`] with seeded white or
//! AR(1) noise on chosen signals. The plant is integrated exactly as the simulator does it
//! (the input held over each step, [`rk4_step`], no disturbances), so a model integrated by
//! RK4 on the same step sees the plant's own discretisation.
#![allow(dead_code)]

use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, StandardNormal};
use std::collections::BTreeMap;
use wmr_core::plant::{rk4_step, StagePerturbations};
use wmr_core::{InputKind, PlantState, Scenario, Vec2};
use wmr_identify::{Log, Signal};

/// The paper's scenario (`paper-asmdc`) with its `[plant]` table replaced by `plant`, a TOML
/// table's text (e.g. the output of [`rigid_plant`]).
pub fn scenario(plant: &str) -> Scenario {
    let base = wmr_scenarios::builtin("paper-asmdc").expect("a built-in scenario");
    let mut tree = base.tree();
    let table: toml::Value = toml::from_str(plant).expect("the test's plant table parses");
    tree.as_table_mut()
        .expect("a scenario is a table")
        .insert("plant".into(), table);
    let text = toml::to_string(&tree).expect("the tree serializes");
    Scenario::from_toml(&text, "test.toml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// A `differential_drive` plant table with the paper's geometry (r = 0.03 m, b = 0.15 m),
/// nominal and actual mass and inertia `mass`, `inertia`, and `friction` =
/// `[viscous_v, viscous_w, coulomb_v, coulomb_w]` (no table when `None`).
pub fn rigid_plant(mass: f64, inertia: f64, friction: Option<[f64; 4]>) -> String {
    let mut t = format!(
        "type = \"differential_drive\"\n\
         nominal = {{ mass = {mass:?}, inertia = {inertia:?}, wheel_radius = 0.03, half_track = 0.15 }}\n\
         actual = {{ mass = {mass:?}, inertia = {inertia:?}, wheel_radius = 0.03, half_track = 0.15 }}\n"
    );
    if let Some([dv, dw, cv, cw]) = friction {
        t += &format!(
            "friction = {{ viscous_v = {dv:?}, viscous_w = {dw:?}, coulomb_v = {cv:?}, coulomb_w = {cw:?} }}\n"
        );
    }
    t
}

/// The robot with friction of the rigid model's tests and bench:
/// `[mass, inertia, viscous_v, viscous_w, coulomb_v, coulomb_w]` (kg, kg m^2, N s/m,
/// N m s/rad, N, N m), in the order of `wmr_identify::model::rigid::NAMES`.
pub const RIGID_TRUTH: [f64; 6] = [6.0, 5.0, 1.0, 0.2, 0.5, 0.1];

/// The scenario of [`RIGID_TRUTH`]'s robot.
pub fn rigid_truth() -> Scenario {
    let [m, i, dv, dw, cv, cw] = RIGID_TRUTH;
    scenario(&rigid_plant(m, i, Some([dv, dw, cv, cw])))
}

/// Measurement noise: stationary AR(1) `e_k = rho e_k-1 + sqrt(1 - rho^2) sigma n_k` (white
/// for `rho = 0`), independent per signal, of standard deviation `sigma` on each listed
/// signal.
#[derive(Clone, Debug, PartialEq)]
pub struct Noise {
    /// The lag-one correlation `rho`, in [0, 1).
    pub rho: f64,
    /// Each noisy signal and its `sigma`.
    pub std: Vec<(Signal, f64)>,
}

impl Noise {
    /// No noise.
    pub fn none() -> Noise {
        Noise {
            rho: 0.0,
            std: Vec::new(),
        }
    }

    /// Noise of correlation `rho` on the velocities `v` (`sigma_v`, m/s) and `w` (`sigma_w`,
    /// rad/s).
    pub fn velocities(rho: f64, sigma_v: f64, sigma_w: f64) -> Noise {
        Noise {
            rho,
            std: vec![(Signal::V, sigma_v), (Signal::W, sigma_w)],
        }
    }

    /// The same with `signal` noisy too.
    pub fn and(mut self, signal: Signal, sigma: f64) -> Noise {
        self.std.push((signal, sigma));
        self
    }
}

/// The plant's input signals for its input kind (torque: `tau_r`, `tau_l`; voltage:
/// `voltage_r`, `voltage_l`; velocity: `v_cmd`, `w_cmd`).
pub fn input_signals(kind: InputKind) -> [Signal; 2] {
    match kind {
        InputKind::Torque => [Signal::TauR, Signal::TauL],
        InputKind::Voltage => [Signal::VoltageR, Signal::VoltageL],
        InputKind::Velocity => [Signal::VCmd, Signal::WCmd],
    }
}

/// Drives `scenario`'s plant from rest at the origin with `inputs` (one per sample, what the
/// law would command: `[right, left]` torques or voltages), each held for `dt`, and samples
/// it into a log (`source` `<simulated>`): the pose and velocities, the applied inputs (after
/// the plant's actuators), its internal states and outputs that have a [`Signal`] name
/// (`i_r`, `voltage_r`, ...) and its wheel speeds; then adds `noise` (seeded by `seed`).
pub fn simulate(
    scenario: &Scenario,
    dt: f64,
    inputs: &[[f64; 2]],
    noise: &Noise,
    seed: u64,
) -> Log {
    let plant = &*scenario.plant;
    let mut x = PlantState::default();
    let internal = plant.internal_names();
    let outputs = plant.output_names();
    let mut z = vec![0.0; internal.len()];
    plant.initial_internal(&x, &mut z);
    let mut out = vec![0.0; outputs.len()];
    let mut columns: BTreeMap<Signal, Vec<f64>> = BTreeMap::new();
    let mut record = |s: Signal, value: f64, k: usize| {
        let c = columns.entry(s).or_default();
        if c.len() == k {
            c.push(value);
        }
    };
    let [in_r, in_l] = input_signals(plant.input_kind());
    let none = StagePerturbations::default();
    for (k, u) in inputs.iter().enumerate() {
        let t = k as f64 * dt;
        let u = plant.actuate(&Vec2::new(u[0], u[1]));
        for (s, value) in [
            (Signal::X, x.pose.x),
            (Signal::Y, x.pose.y),
            (Signal::Phi, x.pose.phi),
            (Signal::V, x.nu[0]),
            (Signal::W, x.nu[1]),
            (in_r, u[0]),
            (in_l, u[1]),
        ] {
            record(s, value, k);
        }
        plant.outputs(t, &x, &z, &u, &mut out);
        for (name, value) in internal.iter().zip(&z).chain(outputs.iter().zip(&out)) {
            if let Some(s) = Signal::from_name(name) {
                record(s, *value, k);
            }
        }
        if let Some(om) = plant.wheel_speeds(t, &x, &z) {
            record(Signal::OmegaR, om[0], k);
            record(Signal::OmegaL, om[1], k);
        }
        plant.hold(&mut x, &u);
        x = rk4_step(plant, t, dt, &x, &mut z, &u, &none);
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for (signal, sigma) in &noise.std {
        let Some(c) = columns.get_mut(signal) else {
            panic!("the plant has no signal {signal} to add noise to");
        };
        let innovation = (1.0 - noise.rho * noise.rho).sqrt() * sigma;
        let first: f64 = StandardNormal.sample(&mut rng);
        let mut e = sigma * first;
        for v in c.iter_mut() {
            *v += e;
            let n: f64 = StandardNormal.sample(&mut rng);
            e = noise.rho * e + innovation * n;
        }
    }
    Log::uniform("<simulated>", 0.0, dt, columns.into_iter().collect())
        .expect("a simulated log is uniform and finite")
}

/// A random-level excitation of a differential drive's two axes: the torque sum
/// `tau_r + tau_l` and difference `tau_r - tau_l` each jump to a level drawn uniformly from
/// `[-amplitude, amplitude]` (`amplitude = [sum, difference]`, N m) after holds drawn
/// uniformly from `hold = [shortest, longest]` (s), independently; `n` samples of `dt`,
/// returned as `[tau_r, tau_l]`. Zero-mean levels drive `v` and `w` through both signs.
pub fn random_levels(
    n: usize,
    dt: f64,
    amplitude: [f64; 2],
    hold: [f64; 2],
    seed: u64,
) -> Vec<[f64; 2]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut level = [0.0; 2];
    let mut until = [0.0; 2];
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            for a in 0..2 {
                if t >= until[a] {
                    level[a] = amplitude[a] * rng.random_range(-1.0..=1.0);
                    until[a] = t + rng.random_range(hold[0]..=hold[1]);
                }
            }
            [0.5 * (level[0] + level[1]), 0.5 * (level[0] - level[1])]
        })
        .collect()
}
