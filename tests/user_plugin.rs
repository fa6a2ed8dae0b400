//! The README's plug-in example, verbatim: a dynamic law defined outside the workspace,
//! registered with typetag and the catalog, loaded from a scenario file and run.

use serde::{Deserialize, Serialize};
use wmr::error::{positive, ConfigError};
use wmr::{DynamicInput, DynamicLaw, DynamicOutput, Setup};

/// tau = E0^-1 (nu_c' + kp e_c): a computed-torque law without integral action.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Proportional {
    pub kp: f64,
    #[serde(skip)]
    e0_inv: nalgebra::Matrix2<f64>,
}

#[typetag::serde(name = "proportional")]
impl DynamicLaw for Proportional {
    fn control(&mut self, x: &DynamicInput) -> DynamicOutput {
        let e_c = x.command.nu_c - x.nu;
        DynamicOutput {
            u: self.e0_inv * (x.command.nu_c_dot + e_c * self.kp),
            ..Default::default()
        }
    }
    fn prepare(&mut self, setup: &Setup) -> Result<(), ConfigError> {
        self.e0_inv = wmr::dynamic::require_nominal(setup, "proportional")?.e_inv;
        Ok(())
    }
    fn validate(&self) -> Result<(), ConfigError> {
        positive("kp", self.kp, "the gain kp").map(|_| ())
    }
}
wmr::register_plugin!(DynamicLaw, Proportional, "tau = E0^-1 (nu_c' + kp e_c)"); // for `wmr list`

#[test]
fn a_user_law_runs_from_a_scenario_file_and_is_listed() {
    let paper = wmr::studies::builtin::builtin("paper-asmdc")
        .unwrap()
        .to_toml();
    let start = paper.find("[dynamic]").unwrap();
    let end = paper.find("[[disturbances]]").unwrap();
    let text = format!(
        "{}[dynamic]\ntype = \"proportional\"\nkp = 20.0\n\n{}",
        &paper[..start],
        &paper[end..]
    );
    let s = wmr::Scenario::from_toml(&text, "user.toml").unwrap();
    let mut m = wmr::Metrics::new(&s.windows);
    s.run(&mut m).unwrap();
    // Without robust or integral action the disturbance leaves a larger error than ASMDC's
    // 0.27 mm, but the loop is stable and tracks to within a few centimetres.
    let late = m.window("15-30s").unwrap();
    assert!(
        late.position.rms > 1e-3 && late.position.rms < 0.05,
        "{}",
        late.position.rms
    );
    assert!(wmr::core::catalog::plugins()
        .iter()
        .any(|p| p.tag() == "proportional"));
    let bad = text.replace("kp = 20.0", "kp = -1.0");
    let e = wmr::Scenario::from_toml(&bad, "user.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("`dynamic.kp`"), "{e}");
}
