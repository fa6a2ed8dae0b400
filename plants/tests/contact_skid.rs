//! The skid-steer robot against independent values: momentum on a straight line, the ICRs of
//! a spin in place in closed form, friction only removing energy, and the paper's laws
//! tracking the paper's reference on it through its nominal model.

mod contact_common;

use contact_common::{assert_refused, assert_straight, balance_of, output, simulate};
use wmr_controllers::{Asmdc, Backstepping, Build, Cascade};
use wmr_core::reference::Sinusoid;
use wmr_core::{
    sim, Initial, Metrics, Plant, PlantState, Pose, SimSettings, Simulator, Vec2, Window,
};
use wmr_plants::{SkidSteer, Traction};

#[test]
fn equal_torques_drive_straight_without_lateral_slip() {
    let plant = SkidSteer::default();
    let tau = 0.3; // N m per side, 5 N per wheel of a 7.8 N friction circle
    let run = assert_straight(&plant, tau, (4.0, plant.side_inertia, 0.03));
    for name in ["skid_front", "skid_rear", "x_icr", "y_icr"] {
        assert_eq!(
            output(&plant, name, 1.0, &run, &Vec2::new(tau, tau)),
            0.0,
            "{name}"
        );
    }
}

#[test]
fn spinning_in_place_puts_the_icrs_where_the_closed_form_says() {
    // Opposite side torques tau, -tau; in the linear range the steady spin balances the yaw
    // moments: 4 C_y a^2 w = 2 c (tau / r), and each wheel slips by V_sx = -+tau / (2 r C_x),
    // so the treads' ICRs are at y = -+c (1 + (C_y / C_x) (a / c)^2) and the body's at 0.
    let traction = Traction {
        slip_stiffness: 800.0,
        lateral_stiffness: 1200.0,
        friction: 0.8,
    };
    let plant = SkidSteer {
        traction,
        ..SkidSteer::default()
    };
    let (tau, r, a, c) = (0.05, 0.03, 0.1, 0.15);
    let u = Vec2::new(tau, -tau);
    let run = simulate(
        &plant,
        PlantState::default(),
        2e-5,
        150_000,
        |_| u,
        |_, _, _, _| {},
    );
    let w = c * tau / (2.0 * r * 1200.0 * a * a);
    assert!(
        (run.x.nu[1] - w).abs() < 1e-6 * w,
        "w = {} against {w}",
        run.x.nu[1]
    );
    let tread = c * (1.0 + 1200.0 / 800.0 * (a / c).powi(2));
    let at = |name| output(&plant, name, 3.0, &run, &u);
    assert!(
        (at("y_icr_r") + tread).abs() < 1e-5 * tread,
        "{} against {}",
        at("y_icr_r"),
        -tread
    );
    assert!(
        (at("y_icr_l") - tread).abs() < 1e-5 * tread,
        "{}",
        at("y_icr_l")
    );
    assert!(at("x_icr").abs() < 1e-9 && at("y_icr").abs() < 1e-9);
    // The front wheels skid outwards at w a, the rear ones the other way.
    assert!(
        (at("skid_front") - w * a).abs() < 1e-6 * w * a
            && (at("skid_rear") + w * a).abs() < 1e-6 * w * a
    );
}

#[test]
fn friction_only_removes_energy_and_the_balance_closes() {
    let plant = SkidSteer::default();
    // A turn hard enough to saturate every wheel, then braking one side.
    let u = |t: f64| {
        if t < 0.5 {
            Vec2::new(0.4, -0.1)
        } else {
            Vec2::new(-0.1, 0.05)
        }
    };
    let x0 = PlantState {
        pose: Pose::new(1.0, -1.0, 0.3),
        nu: Vec2::new(0.2, 0.1),
    };
    let (m, i) = (4.0, 0.1); // kg, kg m^2
    let balance = balance_of(&plant, x0, u, (m, i, plant.side_inertia));
    balance.assert_closes();
    // Turning skids: a fifth of the work goes into the floor, at up to watts.
    assert!(
        balance.dissipated > 0.2 * balance.input && balance.max_slip_power() > 1.0,
        "{} J of {} J",
        balance.dissipated,
        balance.input
    );
}

#[test]
fn the_papers_laws_track_the_papers_reference_on_it() {
    // From a start on the reference: the paper's start, 0.58 m off it, has the kinematic law
    // ask for 3 m/s and 4.7 rad/s at once, beyond what the floor's mu g lets the robot turn
    // at, and the run diverges (it does on the real robot too).
    let plant = SkidSteer::default();
    let reference = Sinusoid::default();
    let start = Initial {
        x: 0.3,
        y: 0.5,
        phi: 0.6658,
        v: 0.2543,
        w: 0.0,
    };
    // A side slips back to rolling in J_s / (2 r^2 C_x) = 0.1 ms: a 0.1 ms step resolves it.
    let settings = SimSettings {
        t_end: 20.0,
        dt: 1e-4,
        control_every: 10,
        max_position_error: Some(0.5),
        sensor: Default::default(),
    };
    let setup = sim::setup(&plant, &settings);
    let mut controller = Cascade {
        kinematic: Backstepping::PAPER.build(&setup).unwrap(),
        dynamic: Asmdc::PAPER.build(&setup).unwrap(),
    };
    let mut metrics = Metrics::new(&[
        Window::new("0-20s", 0.0, 20.0),
        Window::new("10-20s", 10.0, 20.0),
    ]);
    let mut simulator = Simulator {
        plant: &plant,
        reference: &reference,
        controller: &mut controller,
        disturbances: &[],
        sensing: Default::default(),
    };
    simulator
        .run(&settings, &start.state(), &mut metrics)
        .unwrap();
    // The lateral friction resists every turn (up to mu m g a = 3.1 N m): the law's adaptive
    // gain absorbs it (while it grows, the error reaches 1.4 cm) and the error settles to
    // millimetres.
    let all = metrics.window("0-20s").unwrap().position.max;
    let late = metrics.window("10-20s").unwrap().position.max;
    assert!(
        all < 0.02 && late < 0.005,
        "max {all} m, after 10 s {late} m"
    );
}

#[test]
fn parameters_are_checked_scaled_and_take_rotor_inertia_by_name() {
    assert_refused::<SkidSteer>(&[
        (|p| p.half_wheelbase = 0.0, "half_wheelbase"),
        (|p| p.side_inertia = f64::NAN, "side_inertia"),
        (
            |p| p.traction.slip_stiffness = 0.0,
            "traction.slip_stiffness",
        ),
        (|p| p.nominal.inertia = -1.0, "nominal.inertia"),
    ]);

    let mut p = SkidSteer::default();
    p.add_rotor_inertia(1e-3).unwrap();
    assert_eq!(p.side_inertia, 9e-5 + 1e-3);
    let u = p.uncertain().unwrap();
    for name in u.names() {
        u.scale(name, 2.0).unwrap();
    }
    assert!(u
        .scale("wheel_inertia", 2.0)
        .unwrap_err()
        .message()
        .contains("side_inertia"));
    assert_eq!((p.half_wheelbase, p.actual.half_track.at(0.0)), (0.2, 0.3));
    // E0 is the differential drive's with b = c, from the nominal parameters.
    assert_eq!(p.nominal_model(), Some(SkidSteer::NOMINAL.model()));
}
