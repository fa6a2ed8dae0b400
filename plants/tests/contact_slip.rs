//! The slipping differential drive against independent values: the no-slip plant in the
//! limit of stiff contact and light wheels, momentum on a straight line, the energy balance.

mod contact_common;

use contact_common::{assert_refused, assert_straight, balance_of, output, simulate, Run};
use wmr_core::plant::{rk4_step, StagePerturbations};
use wmr_core::{Plant, PlantState, Pose, Schedule, Vec2};
use wmr_plants::{DifferentialDrive, SlipDrive, Traction};

/// The wheel torques of the comparisons (N m): unequal and varying, held over 1 ms periods,
/// well inside the friction circle (the largest, 0.13 N m, needs 4.3 N of 23.5 N).
fn torques(t: f64) -> Vec2 {
    let k = (t * 1e3).floor() * 1e-3;
    Vec2::new(0.08 + 0.05 * (2.0 * k).sin(), 0.08 - 0.04 * (3.0 * k).cos())
}

#[test]
fn stiff_contact_and_light_wheels_approach_the_no_slip_plant() {
    let rigid = DifferentialDrive::default();
    let t_end = 1.0;
    let mut x = PlantState::default();
    let (dt, d) = (1e-4, StagePerturbations::default());
    for j in 0..(t_end / dt) as usize {
        let t = j as f64 * dt;
        x = rk4_step(&rigid, t, dt, &x, &mut [], &torques(t), &d);
    }
    let mut last = f64::INFINITY;
    for stiffness in [1e3, 3e3, 1e4] {
        // J shrinks with the stiffness; the step resolves the wheels' slip time J / (r^2 C).
        let plant = SlipDrive {
            wheel_inertia: 1e-5 * 1e3 / stiffness,
            traction: Traction {
                slip_stiffness: stiffness,
                lateral_stiffness: stiffness,
                friction: 0.8,
            },
            ..SlipDrive::default()
        };
        let dt = 1e-5 * (1e3 / stiffness).powi(2);
        let run = simulate(
            &plant,
            PlantState::default(),
            dt,
            (t_end / dt).round() as usize,
            torques,
            |_, _, _, _| {},
        );
        let err = (run.x.pose.x - x.pose.x)
            .hypot(run.x.pose.y - x.pose.y)
            .max((run.x.pose.phi - x.pose.phi).abs() * 0.15);
        // A slip of F / C (F <= 4.3 N) over 1 s and the wheels' mass 2 J / r^2 (0.022 kg at
        // C = 1e3 against 6 kg over 0.4 m) give 1-2 mm at C = 1e3, falling as 1 / C.
        assert!(err < 3.0 / stiffness, "C = {stiffness}: {err} m");
        assert!(
            err < 0.6 * last,
            "C = {stiffness}: {err} m, not below {last}"
        );
        last = err;
    }
}

#[test]
fn equal_torques_drive_straight_and_slip_by_force_over_stiffness() {
    let plant = SlipDrive::default();
    let tau = 0.5; // N m per wheel, 16.7 N of a 23.5 N friction circle
    let (m, r) = (6.0, 0.03);
    let run = assert_straight(&plant, tau, (m, plant.wheel_inertia, r));
    // Each wheel pushes F = (tau / r) m / (m + 2 J / r^2) and slips by F / C backwards.
    let slip = output(&plant, "slip_r", 1.0, &run, &Vec2::new(tau, tau));
    let force = m * 2.0 * tau / r / (m + 2.0 * plant.wheel_inertia / (r * r)) / 2.0;
    assert!(
        (slip + force / 500.0).abs() < 1e-3 * force / 500.0,
        "{slip}"
    );
}

#[test]
fn wheel_work_is_kinetic_energy_plus_slip_loss() {
    // Hard torques that spin a wheel on the friction circle, then a turn: every regime.
    let plant = SlipDrive {
        actual: wmr_plants::ActualParameters {
            mass: Schedule::Constant(6.0),
            inertia: Schedule::Constant(0.3),
            ..SlipDrive::default().actual
        },
        ..SlipDrive::default()
    };
    // 0.8 N m asks 26.7 N of the right wheel's 23.5 N circle: it spins up while it lasts.
    let u = |t: f64| {
        if t < 0.3 {
            Vec2::new(0.8, 0.3)
        } else {
            Vec2::new(-0.2, 0.4)
        }
    };
    let x0 = PlantState {
        pose: Pose::new(0.0, 0.0, 0.5),
        nu: Vec2::new(0.3, 0.2),
    };
    let (m, i) = (6.0, 0.3); // kg, kg m^2
    let balance = balance_of(&plant, x0, u, (m, i, plant.wheel_inertia));
    balance.assert_closes();
    // Saturated slip dissipates watts: the wheel spins.
    assert!(
        balance.max_slip_power() > 1.0,
        "{} W",
        balance.max_slip_power()
    );
}

#[test]
fn starts_rolling_without_slip_and_reports_it() {
    let plant = SlipDrive::default();
    let x = PlantState {
        pose: Pose::default(),
        nu: Vec2::new(0.2, 0.5),
    };
    let mut z = [0.0; 3];
    plant.initial_internal(&x, &mut z);
    assert_eq!(
        z,
        [(0.2 + 0.15 * 0.5) / 0.03, (0.2 - 0.15 * 0.5) / 0.03, 0.0]
    );
    assert_eq!(plant.wheel_speeds(0.0, &x, &z), Some(Vec2::new(z[0], z[1])));
    let run = Run { x, z: z.to_vec() };
    for name in [
        "slip_r",
        "slip_l",
        "traction_r",
        "lateral_force_l",
        "slip_power",
    ] {
        assert!(
            output(&plant, name, 0.0, &run, &Vec2::zeros()).abs() < 1e-12,
            "{name}"
        );
    }
    // Rolling, the body's only acceleration is the centripetal pull the tyres must supply.
    let mut dz = [0.0; 3];
    let f = plant.derivative(0.0, &x, &z, &Vec2::zeros(), &Default::default(), &mut dz);
    assert!(f.nu.norm() < 1e-12 && dz[2] == -0.5 * 0.2 && dz[0].abs() < 1e-9);
}

#[test]
fn parameters_are_checked_scaled_and_take_rotor_inertia_by_name() {
    assert_refused::<SlipDrive>(&[
        (|p| p.wheel_inertia = 0.0, "wheel_inertia"),
        (|p| p.traction.friction = -1.0, "traction.friction"),
        (|p| p.nominal.half_track = 0.0, "nominal.half_track"),
        (|p| p.actual.mass = Schedule::Constant(-1.0), "actual.mass"),
    ]);

    let mut p = SlipDrive::default();
    p.add_rotor_inertia(1e-3).unwrap();
    assert_eq!(p.wheel_inertia, 4.5e-5 + 1e-3);
    assert_eq!(
        p.add_rotor_inertia(-1.0).unwrap_err().field(),
        "rotor_inertia"
    );
    let u = p.uncertain().unwrap();
    for name in u.names() {
        u.scale(name, 2.0).unwrap();
    }
    let e = u.scale("wheelbase", 2.0).unwrap_err();
    assert!(
        e.message().contains("slip_stiffness") && e.field() == "wheelbase",
        "{e}"
    );
    assert_eq!((p.traction.friction, p.actual.mass.at(0.0)), (1.6, 12.0));
    assert_eq!(
        p.nominal_model(),
        Some(wmr_plants::NominalParameters::PAPER.model())
    );
}
