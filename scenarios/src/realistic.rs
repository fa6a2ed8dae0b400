//! The built-in scenarios of robots as they are built (docs/model.md, "Actuators", "Wheel
//! slip", "Skid steering", "Sensing and estimation"): the paper's experiment through DC
//! motors, slipping wheels and an EKF, and on a skid-steer robot. Each is a scenario file
//! compiled in (`wmr show NAME` prints it back).

use wmr_core::{DynamicLaw, Scenario};

/// The paper's experiment on a realistic robot, with ASMDC (the file's law).
const REALISTIC: &str = include_str!("realistic.toml");

/// The paper's experiment on a skid-steer robot, with ASMDC.
const SKID_STEER: &str = include_str!("skid_steer.toml");

/// The realistic robot (`realistic.toml`) named `name`, with `dynamic` as its dynamic law
/// when given (the file's ASMDC otherwise).
pub fn realistic(name: &str, description: &str, dynamic: Option<Box<dyn DynamicLaw>>) -> Scenario {
    let mut s = Scenario::from_toml(REALISTIC, "realistic.toml")
        .expect("the built-in realistic.toml loads");
    s.name = name.to_string();
    s.description = description.to_string();
    if let Some(d) = dynamic {
        s.dynamic = d;
    }
    s
}

/// The skid-steer robot (`skid_steer.toml`).
pub fn skid_steer() -> Scenario {
    Scenario::from_toml(SKID_STEER, "skid_steer.toml").expect("the built-in skid_steer.toml loads")
}
