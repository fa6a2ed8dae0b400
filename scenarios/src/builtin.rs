//! The built-in scenarios: the paper's experiments, exactly as docs/model.md pins them, and
//! the same on robots as they are built ([`crate::realistic`]).

use crate::realistic;
use wmr_core::reference::Sinusoid;
use wmr_core::{DynamicLaw, GaussianSensor, Harmonic, Initial, Scenario, SimSettings, Window};
use wmr_laws::{Asmdc, Backstepping, Law, Smdc};
use wmr_plants::DifferentialDrive;

/// Names of the built-in scenarios, in the order `wmr list` shows them.
pub const NAMES: [&str; 8] = [
    "paper-smdc",
    "paper-smdc-atan",
    "paper-asmdc",
    "tune-smdc",
    "tune-asmdc-100hz",
    "realistic-asmdc",
    "realistic-smdc",
    "skid-steer-asmdc",
];

/// The `[tune]` table of `tune-smdc`: the switching gain K (both channels tied) and the
/// surface gain beta of the paper's SMDC, for tracking after the disturbance with a torque
/// total-variation penalty, over the default Monte Carlo set.
const TUNE_SMDC: &str = r#"
runs = 16
seed = 1
budget = 200
validation = { runs = 32, seed = 2 }
[[parameters]]
path = "dynamic.k"
low = 0.5
high = 20.0
scale = "log"
[[parameters]]
path = "dynamic.beta"
low = 1.0
high = 50.0
scale = "log"
[objective]
window = "15-30s"
aggregate = "mean"
weights = { rms_position = 1000.0, torque_tv = 1e-4 }
[[constraints]]
metric = "success_probability"
min = 0.9
"#;

/// The `[tune]` table of `tune-asmdc-100hz`: ASMDC's boundary layer, adaptation gain and
/// surface gain at 100 Hz control, where the paper's values chatter.
const TUNE_ASMDC_100HZ: &str = r#"
runs = 16
seed = 1
budget = 200
validation = { runs = 32, seed = 2 }
[[parameters]]
path = "dynamic.eps"
low = 0.01
high = 2.0
scale = "log"
[[parameters]]
path = "dynamic.rho"
low = 1.0
high = 200.0
scale = "log"
[[parameters]]
path = "dynamic.beta"
low = 0.5
high = 20.0
scale = "log"
[objective]
window = "15-30s"
aggregate = "mean"
weights = { rms_position = 1000.0, torque_tv = 1e-3 }
[[constraints]]
metric = "success_probability"
min = 0.9
"#;

/// The paper's metric windows: before the disturbance (after the initial transient) and after
/// the disturbance's transient.
pub fn paper_windows() -> Vec<Window> {
    vec![
        Window::new("5-10s", 5.0, 10.0),
        Window::new("15-30s", 15.0, 30.0),
    ]
}

/// The paper's scenario (section 4 and the table of docs/model.md) with the given dynamic law:
/// nominal m = 4, I = 3.75, r = 0.03, b = 0.15; actual m = 6, I = 5 from t = 0;
/// `delta = (2 sin 3t, 2 cos 3t)` for t > 10 s at acceleration level; start at rest at the
/// origin; backstepping k = (10, 25, 10); 30 s at dt = 1 ms, control every step.
pub fn paper(name: &str, description: &str, dynamic: Box<dyn DynamicLaw>) -> Scenario {
    Scenario {
        name: name.to_string(),
        description: description.to_string(),
        sim: SimSettings {
            t_end: 30.0,
            dt: 1e-3,
            control_every: 1,
            // The path is ~6 m long and 0.5 m wide, the initial error 0.58 m: 2 m off is lost.
            max_position_error: Some(2.0),
            sensor: GaussianSensor::default(),
        },
        initial: Initial::default(),
        plant: Box::new(DifferentialDrive::default()),
        reference: Box::new(Sinusoid::default()),
        kinematic: Box::new(Law(Backstepping::PAPER)),
        dynamic,
        disturbances: vec![Box::new(Harmonic::default())],
        sensors: Vec::new(),
        estimator: None,
        windows: paper_windows(),
        montecarlo: None,
        tune: None,
    }
}

/// A built-in scenario by name.
pub fn builtin(name: &str) -> Option<Scenario> {
    Some(match name {
        "paper-smdc" => paper(
            name,
            "Koubaa et al. 2015, Fig. 3: backstepping + SMDC with sgn (eq 22), K = diag(2, 2), beta = 5",
            Box::new(Law(Smdc::PAPER)),
        ),
        "paper-smdc-atan" => paper(
            name,
            "Koubaa et al. 2015, eq 23: backstepping + SMDC with the atan boundary layer, K = diag(2, 2), eps = 0.05",
            Box::new(Law(Smdc::PAPER_ATAN)),
        ),
        "paper-asmdc" => paper(
            name,
            "Koubaa et al. 2015, Fig. 4: backstepping + ASMDC (eqs 24-25), eps = 0.05, rho = 50, gamma(0) = 0",
            Box::new(Law(Asmdc::PAPER)),
        ),
        "tune-smdc" => {
            let mut s = paper(
                name,
                "The paper's SMDC (sgn) with a [tune] table over K and beta: `wmr tune tune-smdc`",
                Box::new(Law(Smdc::PAPER)),
            );
            s.tune = Some(toml::from_str(TUNE_SMDC).expect("the built-in [tune] table parses"));
            s
        }
        "tune-asmdc-100hz" => {
            let mut s = paper(
                name,
                "The paper's ASMDC at 100 Hz control with a [tune] table over eps, rho and beta: `wmr tune tune-asmdc-100hz`",
                Box::new(Law(Asmdc::PAPER)),
            );
            s.sim.control_every = 10;
            s.tune = Some(toml::from_str(TUNE_ASMDC_100HZ).expect("the built-in [tune] table parses"));
            s
        }
        "realistic-asmdc" => realistic::realistic(
            name,
            "The paper's ASMDC on a realistic robot: DC motors (12 V, 20 ms delay), slip (mu = 0.5), encoders + gyro + 10 Hz pose fixes through an EKF",
            None,
        ),
        "realistic-smdc" => realistic::realistic(
            name,
            "The paper's SMDC (sgn) on the realistic robot of realistic-asmdc",
            Some(Box::new(Law(Smdc::PAPER))),
        ),
        "skid-steer-asmdc" => realistic::skid_steer(),
        _ => return None,
    })
}

/// The same scenario on the exact plant (actual parameters = nominal): the reference run that
/// isolates the effect of the parameter variation.
pub fn with_exact_plant(scenario: &Scenario) -> Scenario {
    let mut s = scenario.clone();
    s.name = format!("{}-exact-plant", scenario.name);
    s.plant = Box::new(DifferentialDrive::exact(
        wmr_plants::NominalParameters::PAPER,
    ));
    s
}
