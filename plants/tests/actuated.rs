//! The `actuated` plant in the simulator's loop: a delay against a shifted command, the
//! saturation actuator against `differential_drive`'s `torque_limit` bit for bit, the motor
//! line, refusals at load, and the Monte Carlo names.

use wmr_controllers::{
    Asmdc, Backstepping, Build, Cascade, CascadeController, CascadeOutput, DynamicOutput,
    KinematicInput, KinematicOutput, Motor,
};
use wmr_core::reference::Sinusoid;
use wmr_core::sim::{self, Observer, RunInfo, Sample};
use wmr_core::{
    Actuator, Disturbance, Harmonic, Initial, Perturbation, Plant, PlantState, SimSettings,
    Simulator, Vec2,
};
use wmr_plants::actuator::{Command, Control, DcMotor, Lag, Saturation};
use wmr_plants::{Actuated, DifferentialDrive, NominalParameters};

const PAPER: NominalParameters = NominalParameters::PAPER;

fn exact() -> Box<dyn Plant> {
    Box::new(DifferentialDrive::exact(PAPER))
}

/// An open-loop controller: the plant input `u(t)`, whatever the measurement.
struct OpenLoop(fn(f64) -> Vec2);

impl CascadeController for OpenLoop {
    fn control(&mut self, input: &KinematicInput) -> CascadeOutput {
        CascadeOutput {
            kinematic: KinematicOutput::default(),
            dynamic: DynamicOutput {
                u: (self.0)(input.t),
                channels: Default::default(),
            },
        }
    }
    fn fallbacks(&self) -> u64 {
        0
    }
}

/// The states and applied inputs of a run, sample by sample.
#[derive(Default)]
struct Record(Vec<(PlantState, Vec2)>, Vec<&'static str>);

impl Observer for Record {
    fn start(&mut self, info: &RunInfo) {
        self.1 = info.outputs.clone();
    }
    fn observe(&mut self, s: &Sample) {
        self.0.push((s.state, s.applied));
    }
}

fn settings(t_end: f64) -> SimSettings {
    SimSettings {
        t_end,
        dt: 1e-3,
        control_every: 1,
        max_position_error: Some(1e6),
        sensor: Default::default(),
    }
}

fn open_loop(plant: &dyn Plant, u: fn(f64) -> Vec2) -> Record {
    let mut record = Record::default();
    Simulator {
        plant,
        reference: &Sinusoid::default(),
        controller: &mut OpenLoop(u),
        disturbances: &[],
        sensing: Default::default(),
    }
    .run(&settings(2.0), &Initial::default().state(), &mut record)
    .unwrap();
    record
}

#[test]
fn a_delay_of_whole_periods_is_the_command_shifted() {
    fn u(t: f64) -> Vec2 {
        Vec2::new((5.0 * t).sin(), 0.5 * (3.0 * t).cos())
    }
    fn shifted(t: f64) -> Vec2 {
        u((t - 0.007).max(0.0))
    }
    for command in [
        Command {
            delay: 7,
            ..Command::default()
        },
        Command {
            delay_seconds: Some(0.007),
            ..Command::default()
        },
    ] {
        let lag = Lag {
            tau_c: 0.0,
            command,
        };
        let delayed = open_loop(&Actuated::new(exact(), Box::new(lag)), u);
        let bare = open_loop(&*exact(), shifted);
        assert_eq!(delayed.0.len(), bare.0.len());
        for (k, (a, b)) in delayed.0.iter().zip(&bare.0).enumerate() {
            assert!(
                (a.0.pose.x - b.0.pose.x).abs() < 1e-12 && (a.1 - b.1).norm() < 1e-12,
                "{k}"
            );
        }
    }
    let bad = Lag {
        tau_c: 0.0,
        command: Command {
            delay_seconds: Some(0.0075),
            ..Command::default()
        },
    };
    let plant = Actuated::new(exact(), Box::new(bad));
    let e = sim::check(&settings(1.0), &plant, &Sinusoid::default(), &[]).unwrap_err();
    assert_eq!(e.field(), "plant.delay_seconds", "{e}");
}

/// The paper's closed loop (backstepping, ASMDC, harmonic disturbance) on `plant`, 8 s.
fn paper_loop(plant: &dyn Plant) -> Record {
    let s = settings(8.0);
    let setup = sim::setup(plant, &s);
    let mut controller = Cascade {
        kinematic: Backstepping::PAPER.build(&setup).unwrap(),
        dynamic: Asmdc::PAPER.build(&setup).unwrap(),
    };
    let disturbances: Vec<Box<dyn Disturbance>> = vec![Box::new(Harmonic::default())];
    let mut record = Record::default();
    Simulator {
        plant,
        reference: &Sinusoid::default(),
        controller: &mut controller,
        disturbances: &disturbances,
        sensing: Default::default(),
    }
    .run(&s, &Initial::default().state(), &mut record)
    .unwrap();
    record
}

#[test]
fn saturation_is_the_torque_limit_bit_for_bit() {
    let limit = 0.05;
    let old = paper_loop(&DifferentialDrive {
        torque_limit: Some(limit),
        ..DifferentialDrive::default()
    });
    let sat = Saturation {
        torque_limit: limit,
        motor: None,
        command: Command::default(),
    };
    let new = paper_loop(&Actuated::new(
        Box::new(DifferentialDrive::default()),
        Box::new(sat),
    ));
    assert_eq!(new.1, ["wheel_torque_r", "wheel_torque_l"]);
    let clamped = old.0.iter().filter(|(_, a)| a[0].abs() == limit).count();
    assert!(clamped > 10, "the limit is active ({clamped} samples)");
    assert!(
        old.0 == new.0,
        "the same states and applied torques, bit for bit"
    );
}

#[test]
fn the_motor_line_bounds_the_wheel_torque_at_the_wheel_speed() {
    let motor = Motor {
        stall_torque: 0.3,
        free_speed: 20.0,
    };
    let sat = Saturation {
        torque_limit: 0.2,
        motor: Some(motor),
        command: Command::default(),
    };
    for w in [0.0, 5.0, -12.0, 19.0, 25.0, f64::NAN] {
        let tau = sat.torque(0.0, &Vec2::new(1.0, -1.0), &Vec2::new(w, w), &[], &mut []);
        let line = (0.3 * (1.0 - w.abs() / 20.0)).clamp(0.0, 0.2);
        if w.is_nan() {
            assert!(
                tau[0].is_nan() || tau[0].abs() <= 0.2,
                "no panic, no excess: {tau}"
            );
        } else {
            assert_eq!((tau[0], tau[1]), (line, -line), "omega = {w}");
        }
    }
}

#[test]
fn impossible_pairings_are_refused_by_field() {
    let lag = || {
        Box::new(Lag {
            tau_c: 0.01,
            command: Command::default(),
        }) as Box<dyn Actuator>
    };
    let refused = |body: Box<dyn Plant>, actuator: Box<dyn Actuator>| {
        Actuated::new(body, actuator).validate().unwrap_err()
    };
    let e = refused(Box::new(wmr_plants::Unicycle {}), lag());
    assert_eq!(e.field(), "body.type");
    assert!(e.message().contains("differential_drive"), "{e}");
    let limited = DifferentialDrive {
        torque_limit: Some(1.0),
        ..DifferentialDrive::default()
    };
    let e = refused(Box::new(limited), lag());
    assert!(e.message().contains("saturation"), "{e}");
    let bad = DcMotor {
        resistance: 0.0,
        ..DcMotor::default()
    };
    assert_eq!(
        refused(exact(), Box::new(bad)).field(),
        "actuator.resistance"
    );
    let gain = DcMotor {
        kp: Some(2.0),
        ..DcMotor::default()
    };
    assert_eq!(gain.validate().unwrap_err().field(), "kp");
}

#[test]
fn a_torque_law_refuses_a_voltage_plant_naming_the_fix() {
    let motor = DcMotor {
        control: Control::Voltage,
        ..DcMotor::default()
    };
    let plant = Actuated::new(exact(), Box::new(motor));
    let setup = sim::setup(&plant, &settings(1.0));
    assert_eq!(setup.input, wmr_core::InputKind::Voltage);
    assert_eq!(setup.input.columns(), ["u_r", "u_l"]);
    let e = Asmdc::PAPER.build(&setup).unwrap_err().to_string();
    assert!(
        e.contains("voltages") && e.contains("control = \"pi\""),
        "{e}"
    );
}

#[test]
fn monte_carlo_names_are_the_bodys_then_the_motors_and_a_round_trip_keeps_the_inertia() {
    let mut plant = Actuated::new(exact(), Box::new(DcMotor::default()));
    let u = wmr_core::Plant::uncertain(&mut plant).unwrap();
    assert_eq!(
        &u.names()[..4],
        ["mass", "inertia", "wheel_radius", "half_track"]
    );
    assert!(u.names().contains(&"motor.resistance"), "{:?}", u.names());
    u.scale("motor.resistance", 2.0).unwrap();
    u.scale("mass", 2.0).unwrap();
    let e = u.scale("motor.mass", 2.0).unwrap_err();
    assert!(
        e.message().contains("motor.voltage_limit") && e.message().contains("mass"),
        "{e}"
    );
    // The scaled motor and body, and the rotor inertia added once, through TOML and back.
    let text = toml::to_string(&(Box::new(plant.clone()) as Box<dyn Plant>)).unwrap();
    let back: Box<dyn Plant> = toml::from_str(&text).unwrap();
    let x = PlantState {
        nu: Vec2::new(0.2, 0.3),
        ..PlantState::default()
    };
    let (u, d) = (Vec2::new(0.4, -0.1), Perturbation::default());
    let f = |p: &dyn Plant| p.derivative(0.0, &x, &[], &u, &d, &mut []);
    assert_eq!(f(&*back), f(&plant), "{text}");
    // v' = 2 tau_mean / (r m' + 2 N^2 J_m / r), m' = 8 kg, with the ideal motor's friction.
    let m = DcMotor::default();
    let w = plant.wheel_speeds(0.0, &x, &[]).unwrap();
    let tau = |k: usize| {
        u[k] - m.viscous_friction * w[k] - m.coulomb_friction * (w[k] / m.coulomb_speed).tanh()
    };
    let j = m.gear_ratio * m.gear_ratio * m.rotor_inertia;
    let r = PAPER.wheel_radius;
    let want = (tau(0) + tau(1)) / (r * 8.0 + 2.0 * j / r);
    assert!(
        (f(&plant).nu[0] - want).abs() < 1e-12,
        "{} vs {want}",
        f(&plant).nu[0]
    );
}

/// A torque plant that reports no wheel speeds (a point mass), which no actuator can drive.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
struct Wheelless;

#[typetag::serde(name = "wheelless_test")]
impl Plant for Wheelless {
    fn derivative(
        &self,
        _t: f64,
        x: &PlantState,
        _z: &[f64],
        u: &Vec2,
        _d: &Perturbation,
        _dz: &mut [f64],
    ) -> PlantState {
        PlantState {
            pose: wmr_core::Pose::new(x.nu[0], 0.0, 0.0),
            nu: *u,
        }
    }
}

#[test]
fn a_body_without_wheel_speeds_is_refused() {
    let lag = Lag {
        tau_c: 0.01,
        command: Command::default(),
    };
    let e = Actuated::new(Box::new(Wheelless), Box::new(lag))
        .validate()
        .unwrap_err();
    assert_eq!(e.field(), "body.type");
    assert!(e.message().contains("no wheel speeds"), "{e}");
}

#[test]
fn monte_carlo_scales_a_delay_in_whole_periods_and_refuses_one_in_seconds() {
    let delayed = |command: Command| {
        Actuated::new(
            exact(),
            Box::new(Lag {
                tau_c: 0.0,
                command,
            }),
        )
    };
    let mut plant = delayed(Command {
        delay: 20,
        ..Command::default()
    });
    let u = wmr_core::Plant::uncertain(&mut plant).unwrap();
    // 20 periods x 1.26 = 25.2, rounded to 25; then 25 x 0.4 = 10.
    u.scale("motor.delay", 1.26).unwrap();
    assert_eq!(plant.command_path().delay, 25);
    let u = wmr_core::Plant::uncertain(&mut plant).unwrap();
    u.scale("motor.delay", 0.4).unwrap();
    assert_eq!(plant.command_path().delay, 10);
    let u = wmr_core::Plant::uncertain(&mut plant).unwrap();
    let e = u.scale("motor.delay", 1e9).unwrap_err();
    assert!(e.message().contains("outside 0..=1024"), "{e}");
    let mut seconds = delayed(Command {
        delay_seconds: Some(0.02),
        ..Command::default()
    });
    let u = wmr_core::Plant::uncertain(&mut seconds).unwrap();
    let e = u.scale("motor.delay", 1.0).unwrap_err();
    assert!(e.message().contains("`command.delay = N`"), "{e}");
}
