//! The scenario the tuning tests share.

use wmr_core::{MonteCarlo, Scenario, Tune};
use wmr_studies::builtin;

/// The paper's ASMDC cut to 4 s with a late window, tuning two gains of two plug-ins over
/// three draws of the default uncertainty set.
pub fn short_asmdc(budget: u64) -> Scenario {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.t_end = 4.0;
    s.windows = vec![wmr_core::Window::new("late", 2.0, 4.0)];
    s.montecarlo = Some(MonteCarlo {
        transient: 2.0,
        threshold: 0.05,
        ..MonteCarlo::default()
    });
    let tune: Tune = toml::from_str(&format!(
        r#"
runs = 3
seed = 5
budget = {budget}
validation = {{ runs = 4, seed = 9 }}
[[parameters]]
path = "kinematic.k1"
low = -5.0
high = 30.0
[[parameters]]
path = "dynamic.beta"
low = 0.5
high = 20.0
scale = "log"
[objective]
window = "late"
aggregate = {{ quantile = 0.5 }}
weights = {{ rms_position = 1000.0, torque_tv = 0.01 }}
[[constraints]]
metric = "peak_torque"
window = "all"
max = 40.0
"#
    ))
    .unwrap();
    s.tune = Some(tune);
    s.validate().unwrap();
    s
}
