//! Scenario files: every built-in round-trips; every bad input gets a message naming the field.

#[path = "support/proptest_config.rs"]
mod proptest_config;

use wmr::core::catalog::plugins;
use wmr::studies::builtin;
use wmr::{Scenario, ScenarioError};

fn paper_toml() -> String {
    builtin::builtin("paper-asmdc").unwrap().to_toml()
}

fn refuse(text: &str) -> String {
    match Scenario::from_toml(text, "bad.toml") {
        Ok(_) => panic!("accepted a bad scenario:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn every_built_in_round_trips_through_toml() {
    for name in builtin::NAMES {
        let s = builtin::builtin(name).unwrap();
        let text = s.to_toml();
        let back = Scenario::from_toml(&text, name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back.to_toml(), text, "{name}");
        // Same file, same run.
        let (mut a, mut b) = (wmr::Trace::new(), wmr::Trace::new());
        s.run(&mut a).unwrap();
        back.run(&mut b).unwrap();
        assert_eq!(a, b, "{name}");
    }
}

#[test]
fn every_catalog_entry_loads_back_from_its_example() {
    let base: toml::Table = toml::from_str(&paper_toml()).unwrap();
    let list = plugins();
    assert!(
        list.len() >= 11,
        "the workspace registers at least 11 plug-ins, found {}",
        list.len()
    );
    for p in list {
        let doc = base.clone();
        for e in (p.examples)() {
            let mut doc = doc.clone();
            let example = toml::Value::Table(e.table);
            let section = p.kind.section();
            if section == "disturbances" || section == "sensors" {
                doc.insert(section.into(), toml::Value::Array(vec![example]));
            } else if p.kind == wmr::core::catalog::Kind::Actuator {
                // An actuator goes inside an `actuated` plant, on the paper's body.
                let mut plant = toml::Table::new();
                plant.insert("type".into(), "actuated".into());
                plant.insert("body".into(), base["plant"].clone());
                plant.insert("actuator".into(), example);
                doc.insert("plant".into(), plant.into());
            } else {
                doc.insert(section.into(), example);
            }
            let text = toml::to_string(&doc).unwrap();
            // Parsing must succeed; validation may refuse a pairing (e.g. a unicycle under a
            // torque law).
            if let Err(e @ (ScenarioError::Parse { .. } | ScenarioError::Field { .. })) =
                Scenario::from_toml(&text, "example")
            {
                panic!("`{}` example `{}` does not load back: {e}", p.tag(), e);
            }
        }
    }
}

/// The tags typetag knows for a trait, read from its refusal of an unknown tag (which lists
/// every registered one).
fn registered<T: serde::de::DeserializeOwned>() -> Vec<String> {
    let mut t = toml::Table::new();
    t.insert("type".into(), "no-such-plugin".into());
    let e = match toml::Value::Table(t).try_into::<T>() {
        Ok(_) => panic!("an unknown tag loaded"),
        Err(e) => e.to_string(),
    };
    let expected = e
        .split("expected")
        .nth(1)
        .and_then(|rest| rest.lines().next())
        .unwrap_or_default();
    expected
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

#[test]
fn every_registered_type_is_in_the_catalog() {
    use wmr::core::catalog::{of_kind, Kind};
    let cases = [
        (Kind::Plant, registered::<Box<dyn wmr::Plant>>()),
        (Kind::Reference, registered::<Box<dyn wmr::Reference>>()),
        (
            Kind::KinematicLaw,
            registered::<Box<dyn wmr::KinematicLaw>>(),
        ),
        (Kind::DynamicLaw, registered::<Box<dyn wmr::DynamicLaw>>()),
        (Kind::Disturbance, registered::<Box<dyn wmr::Disturbance>>()),
        (Kind::Actuator, registered::<Box<dyn wmr::core::Actuator>>()),
    ];
    for (kind, mut tags) in cases {
        tags.sort();
        let listed: Vec<String> = of_kind(kind).iter().map(|p| p.tag()).collect();
        assert!(!tags.is_empty(), "{kind:?}: no registered types read");
        assert_eq!(listed, tags, "{kind:?}: catalog vs typetag registrations");
    }
}

#[test]
fn unknown_tag_lists_the_known_ones_with_the_line() {
    let text = paper_toml().replace("type = \"asmdc\"", "type = \"asmc\"");
    let e = refuse(&text);
    assert!(e.contains("bad.toml") && e.contains("line"), "{e}");
    assert!(
        e.contains("`dynamic.type`: `asmc` is not a known `dynamic` plug-in")
            && e.contains("`asmdc`")
            && e.contains("`smdc`"),
        "{e}"
    );
    let text = paper_toml().replace("type = \"sinusoid\"", "type = \"spiral\"");
    let e = refuse(&text);
    assert!(
        e.contains("`circle`") && e.contains("`lemniscate`") && e.contains("`line`"),
        "{e}"
    );
}

#[test]
fn missing_unknown_and_mistyped_fields_are_named() {
    let e = refuse(&paper_toml().replace("k2 = 25.0\n", ""));
    assert!(e.contains("`kinematic.k2`: missing: add `k2 = ...`"), "{e}");
    let e = refuse(&paper_toml().replace("k3 = 10.0\n", "k3 = 10.0\nk4 = 1.0\n"));
    assert!(e.contains("`kinematic.k4`: unknown field"), "{e}");
    let e = refuse(&paper_toml().replace("beta = 5.0", "beta = \"five\""));
    assert!(
        e.contains("`dynamic.beta`: string \"five\" where a number is expected"),
        "{e}"
    );
    let e = refuse(&paper_toml().replace("t_end = 30.0", "t_end = 30.0\nt_stop = 1.0"));
    assert!(e.contains("unknown field `t_stop`"), "{e}");
    let e = refuse("name = \"x\"\n[sim]\nt_end = 1.0\ndt = 0.001\n");
    assert!(e.contains("missing field `plant`"), "{e}");
}

#[test]
fn non_physical_values_are_refused_by_field() {
    let cases = [
        (
            "[plant.nominal]\nmass = 4.0",
            "[plant.nominal]\nmass = -4.0",
            "`plant.nominal.mass`",
        ),
        (
            "[plant.actual]\nmass = 6.0",
            "[plant.actual]\nmass = 0.0",
            "`plant.actual.mass`",
        ),
        (
            "inertia = 3.75",
            "inertia = -1.0",
            "`plant.nominal.inertia`",
        ),
        (
            "[plant.nominal]\nmass = 4.0\ninertia = 3.75\nwheel_radius = 0.03",
            "[plant.nominal]\nmass = 4.0\ninertia = 3.75\nwheel_radius = 0.0",
            "`plant.nominal.wheel_radius`",
        ),
        (
            "eps = [0.05, 0.05]",
            "eps = [0.05, 0.0]",
            "`dynamic.eps[1]`",
        ),
        (
            "rho = [50.0, 50.0]",
            "rho = [-50.0, 50.0]",
            "`dynamic.rho[0]`",
        ),
        (
            "half_track = 0.15",
            "half_track = -0.15",
            "`plant.nominal.half_track`",
        ),
        ("beta = 5.0", "beta = 0.0", "`dynamic.beta`"),
        (
            "gamma0 = [0.0, 0.0]",
            "gamma0 = [0.0, -1.0]",
            "`dynamic.gamma0[1]`",
        ),
        ("k2 = 25.0", "k2 = 0.0", "`kinematic.k2`"),
        ("k3 = 10.0", "k3 = -inf", "`kinematic.k3`"),
        ("k1 = 10.0", "k1 = -10.0", "`kinematic.k1`"),
        ("dt = 0.001", "dt = 0.0", "`sim.dt`"),
        ("t_end = 30.0", "t_end = nan", "`sim.t_end`"),
        ("t_end = 30.0", "t_end = 30.0005", "`sim.t_end`"),
        ("t_end = 30.0", "t_end = 1e9", "`sim.t_end`"),
        (
            "control_every = 1",
            "control_every = 0",
            "`sim.control_every`",
        ),
        ("speed = 0.2", "speed = 0.0", "`reference.speed`"),
        ("onset = 10.0", "onset = inf", "`disturbances[0].onset`"),
        ("[initial]\nx = 0.0", "[initial]\nx = nan", "`initial.x`"),
        (
            "start = 15.0\nend = 30.0",
            "start = 15.0\nend = 31.0",
            "`windows[1].end`",
        ),
    ];
    for (from, to, field) in cases {
        let text = paper_toml();
        assert!(text.contains(from), "test case does not apply: {from}");
        let e = refuse(&text.replacen(from, to, 1));
        assert!(
            e.contains(field),
            "expected the error to name {field}, got: {e}"
        );
    }
    let e = refuse(&paper_toml().replace("t_end = 30.0", "t_end = 1e9"));
    assert!(
        e.contains("samples"),
        "too-large traces say their size: {e}"
    );
}

#[test]
fn a_law_refuses_a_plant_it_cannot_drive() {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.plant = Box::new(wmr::plants::Unicycle::default());
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("`disturbances[0].level`") && e.contains("acceleration"),
        "{e}"
    );
    s.disturbances.clear();
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("`dynamic`") && e.contains("asmdc") && e.contains("velocity input"),
        "{e}"
    );
    s.dynamic = Box::new(wmr::laws::Law(wmr::laws::Passthrough {}));
    s.validate().unwrap();
    s.plant = Box::new(wmr::plants::DifferentialDrive::default());
    let e = s.validate().unwrap_err().to_string();
    assert!(
        e.contains("passthrough") && e.contains("wheel torques"),
        "{e}"
    );
}

#[test]
fn a_sliding_gain_outside_its_stability_condition_is_refused() {
    // eq 22 needs K > 0 (K must also dominate the lumped uncertainty, which is unknown).
    let text = builtin::builtin("paper-smdc").unwrap().to_toml();
    assert!(text.contains("k = [2.0, 2.0]"));
    let e = refuse(&text.replace("k = [2.0, 2.0]", "k = [2.0, -2.0]"));
    assert!(e.contains("`dynamic.k[1]`") && e.contains("> 0"), "{e}");
}

mod mutated_files {
    use super::*;
    use proptest::prelude::*;

    /// A one-line edit of a valid file: delete the line, give its value another type or an
    /// out-of-range number, duplicate it, or cut the file in the middle of it.
    fn mutate(text: &str, line: usize, op: usize, junk: &str) -> String {
        let lines: Vec<&str> = text.lines().collect();
        let i = line % lines.len();
        let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        match op % 4 {
            0 => {
                out.remove(i);
            }
            1 => {
                if let Some((key, _)) = lines[i].split_once(" = ") {
                    out[i] = format!("{key} = {junk}");
                }
            }
            2 => out.insert(i, lines[i].to_string()),
            _ => {
                let cut = lines[i].len() / 2;
                out.truncate(i + 1);
                out[i] = lines[i][..cut].to_string();
            }
        }
        out.join("\n")
    }

    proptest! {
        #![proptest_config(super::proptest_config::config(256))]

        /// Whatever the edit, loading returns (never panics); a refusal names the file, and
        /// an accepted file is a scenario that validates and writes itself back.
        #[test]
        fn loading_an_edited_file_never_panics(
            name in prop::sample::select(builtin::NAMES.to_vec()),
            line in any::<usize>(),
            op in any::<usize>(),
            junk in prop::sample::select(vec![
                "-1.0", "0.0", "nan", "inf", "-inf", "1e400", "\"text\"", "[1.0]", "[]",
                "{ a = 1 }", "true", "18446744073709551616", "[1.0, 2.0, 3.0]",
            ]),
        ) {
            let text = builtin::builtin(name).unwrap().to_toml();
            let edited = mutate(&text, line, op, junk);
            match Scenario::from_toml(&edited, "edited.toml") {
                Ok(s) => {
                    prop_assert!(s.validate().is_ok());
                    prop_assert!(Scenario::from_toml(&s.to_toml(), "back.toml").is_ok());
                }
                Err(e) => {
                    let m = e.to_string();
                    prop_assert!(m.starts_with("edited.toml"), "{m}");
                    prop_assert!(m.len() > "edited.toml: ".len() + 10, "{m}");
                }
            }
        }
    }
}
