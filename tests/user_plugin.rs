//! The README's plug-in example, verbatim (in `readme`, kept as the README shows it): a
//! dynamic law defined outside the workspace, registered with typetag and the catalog,
//! loaded from a scenario file and run.

#[rustfmt::skip]
mod readme {
    use serde::{Deserialize, Serialize};
    use wmr::error::{positive, ConfigError, Field};
    use wmr::{Channels, DynamicController, DynamicInput, DynamicLaw, DynamicOutput, Mat2, Setup};

    /// tau = E0^-1 (nu_c' + kp e_c): computed torque without integral action.
    #[derive(Clone, Debug, Serialize, Deserialize)]
    pub struct Proportional { pub kp: f64 }

    struct Running { kp: f64, e0_inv: Mat2 }

    impl DynamicController for Running {
        fn control(&mut self, x: &DynamicInput) -> DynamicOutput {
            let e_c = x.command.nu_c - x.nu;
            let u = self.e0_inv * (x.command.nu_c_dot + e_c * self.kp);
            DynamicOutput { u, channels: Channels::new(&["ec1", "ec2"], [e_c[0], e_c[1]]) }
        }
    }

    #[typetag::serde(name = "proportional")]
    impl DynamicLaw for Proportional {
        fn build(&self, setup: &Setup) -> Result<Box<dyn DynamicController>, ConfigError> {
            let kp = positive(Field::key("kp"), self.kp, "the gain kp")?;
            let e0_inv = setup.torque_model("proportional")?.e_inv;
            Ok(Box::new(Running { kp, e0_inv }))
        }
    }
    wmr::register_plugin!(DynamicLaw, "tau = E0^-1 (nu_c' + kp e_c)", "proportional" => Proportional { kp: 20.0 }; tune ["kp": log(1.0, 100.0)]);
}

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

#[test]
fn the_readme_shows_exactly_this_law() {
    let readme = include_str!("../README.md");
    let section = &readme[readme.find("## Adding a plug-in").unwrap()..];
    let start = section.find("```rust\n").unwrap() + "```rust\n".len();
    let shown = &section[start..start + section[start..].find("```").unwrap()];
    let here = include_str!("user_plugin.rs");
    let module = &here[here.find("mod readme {\n").unwrap() + "mod readme {\n".len()..];
    let module: String = module[..module.find("\n}\n").unwrap()]
        .lines()
        .map(|l| l.strip_prefix("    ").unwrap_or(l).to_string() + "\n")
        .collect();
    assert_eq!(module, shown, "tests/user_plugin.rs and README.md disagree");
    // The trait's doctest shows the same code.
    let doc: String = shown
        .lines()
        .map(|l| format!("///{}{l}\n", if l.is_empty() { "" } else { " " }))
        .collect();
    assert!(
        include_str!("../core/src/dynamic.rs").contains(&doc),
        "core/src/dynamic.rs's doctest and README.md disagree"
    );
}

#[test]
fn a_user_law_with_tunable_ranges_joins_the_tuned_comparison() {
    use wmr::studies::compare::{self, tuned};
    let laws = compare::dynamic_laws().unwrap();
    let (tunable, skipped) = tuned::tunable(&laws);
    let names: Vec<&str> = tunable.iter().map(|(n, _)| *n).collect();
    assert!(names.contains(&"proportional"), "{names:?}");
    // Every built-in torque law registers ranges; none is skipped.
    assert!(skipped.is_empty(), "{skipped:?}");
    let kp = tuned::parameters("proportional").unwrap();
    assert_eq!(kp.len(), 1);
    assert_eq!(
        (kp[0].path.as_str(), kp[0].low, kp[0].high),
        ("dynamic.kp", 1.0, 100.0)
    );
    // A tiny tuned comparison of the user's law alone: it is searched, validated and reported.
    let settings = tuned::Settings {
        budget: 3,
        runs: 1,
        validation_runs: 1,
        seed: 5,
        threads: Some(1),
    };
    let mine: Vec<_> = tunable
        .into_iter()
        .filter(|(n, _)| *n == "proportional")
        .collect();
    let entries = tuned::run(
        &compare::cases(),
        &mine,
        &settings,
        &wmr::studies::progress::Silent,
    )
    .unwrap();
    assert_eq!(entries.len(), tuned::SCENARIOS.len());
    assert!(entries
        .iter()
        .all(|e| e.law == "proportional" && e.tuning.history.len() == 3));
    // A law without ranges is skipped, not refused.
    let (kept, skipped) = tuned::tunable(&[("no_ranges", 0u8)]);
    assert!(kept.is_empty() && skipped == ["no_ranges"]);
}
