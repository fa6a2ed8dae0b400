//! Hostile values, one table per class: no input bypasses a size guard, is accepted
//! silently, gives a figure that looks like success, or gets a message that does not name
//! what the user wrote (plug-in sections name the line and the field).

mod hostile;
use hostile::*;

#[test]
fn class_4_size_guards_hold() {
    let many_windows: String = (0..1001)
        .map(|i| format!("\n[[windows]]\nname = \"w{i}\"\nstart = 1.0\nend = 2.0\n"))
        .collect();
    check(vec![
        (
            "a huge t_end",
            edited("t_end = 30.0", "t_end = 1e30"),
            "run",
            2,
            "`sim.t_end`",
        ),
        (
            "a tiny dt",
            edited("dt = 0.001", "dt = 1e-320"),
            "run",
            2,
            "`sim.t_end`",
        ),
        (
            "too many windows",
            paper() + &many_windows,
            "run",
            2,
            "`windows`",
        ),
    ]);
    let tmp = tempfile::tempdir().unwrap();
    let o = run_in(tmp.path(), &["run", "/dev/zero"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("larger than"), "{}", stderr(&o));
    for (flag, value, says) in [
        ("--threads", "1000000000", "--threads 1000000000"),
        ("--runs", "0", "--runs 0"),
        ("--runs", "100000000", "--runs 100000000"),
    ] {
        let o = run_in(tmp.path(), &["montecarlo", "paper-asmdc", flag, value]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains(says), "{}", stderr(&o));
    }
    assert!(written(tmp.path()).is_empty());
}

#[test]
fn class_5_nothing_is_accepted_silently() {
    check(vec![
        (
            "a longer pose_std",
            edited("[sim]\n", "[sim]\nsensor = { pose_std = [0.0, 0.0, 0.0, 1.0, 99.0] }\n"),
            "run",
            2,
            "exactly 3",
        ),
        (
            "a longer uniform",
            paper() + "\n[montecarlo]\n[montecarlo.parameters]\nmass = { uniform = [0.5, 1.5, 99.0] }\n",
            "montecarlo",
            2,
            "exactly 2",
        ),
        (
            "eps with sgn",
            String::from_utf8(wmr().args(["show", "paper-smdc"]).output().unwrap().stdout)
                .unwrap()
                .replace("kind = \"sgn\"", "kind = \"sgn\"\neps = [0.1, 0.1]"),
            "run",
            2,
            "no effect",
        ),
        (
            "a negative frequency factor",
            paper() + "\n[montecarlo]\n[montecarlo.disturbance]\nfrequency = { uniform = [-1.0, 1.0] }\n",
            "montecarlo",
            2,
            "`montecarlo.disturbance.frequency`",
        ),
        (
            "a window called all",
            edited("name = \"15-30s\"", "name = \"all\""),
            "run",
            2,
            "`windows[1].name`",
        ),
        (
            "a t_end a fraction of a period past a sample",
            edited("t_end = 30.0", "t_end = 1000.0006"),
            "run",
            2,
            "`sim.t_end`",
        ),
    ]);
}

#[test]
fn class_6_no_figure_looks_like_success() {
    check(vec![(
        "a window between two samples",
        edited("start = 15.0\nend = 30.0", "start = 29.9995\nend = 29.9999"),
        "run",
        2,
        "holds no control sample",
    )]);
    // A window that a divergence cuts off reports no samples, not zeros.
    let text = edited("max_position_error = 2.0", "max_position_error = 0.1");
    let (o, dir) = with_file(&text, &["run"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/paper-asmdc/metrics.json")).unwrap(),
    )
    .unwrap();
    let late = &json["windows"][2];
    assert_eq!(late["status"], "no samples", "{late}");
    assert!(late.get("position").is_none());
    // LTV-MPC whose bounds cannot hold falls back at every sample: the run is degraded.
    let infeasible = edited(
        "type = \"backstepping\"\nk1 = 10.0\nk2 = 25.0\nk3 = 10.0",
        "type = \"ltv_mpc\"\nhorizon = 10\nstep = 0.1\nq = [10.0, 10.0, 1.0]\nr = [0.1, 0.1]\nv_range = [0.5, 1.0]\nw_range = [-4.0, 4.0]\naccel_max = [5.0, 20.0]",
    )
    .replace("t_end = 30.0", "t_end = 2.0")
    .replace("start = 15.0\nend = 30.0", "start = 1.0\nend = 2.0")
    .replace("start = 5.0\nend = 10.0", "start = 0.5\nend = 1.0");
    let (o, dir) = with_file(&infeasible, &["run"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("degraded"), "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("out/paper-asmdc/metrics.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(json["status"], "degraded");
    assert!(
        json["fallbacks"].as_u64().unwrap() > 1000,
        "{}",
        json["fallbacks"]
    );
}

#[test]
fn class_7_messages_name_what_the_user_wrote() {
    let short = edited("t_end = 30.0", "t_end = 10.0")
        .replace("start = 15.0\nend = 30.0", "start = 5.0\nend = 10.0")
        .replacen("name = \"15-30s\"", "name = \"late\"", 1);
    let huge_line = format!("name = \"x\"\n[sim {}\n", "y".repeat(1 << 20));
    check(vec![
        (
            "the default transient past t_end",
            short,
            "montecarlo",
            2,
            "default transient",
        ),
        (
            "a huge number",
            edited("k1 = 10.0", "k1 = -1e300"),
            "run",
            2,
            "-1e300",
        ),
        ("a very long line", huge_line, "run", 2, "[...]"),
    ]);
    let (o, _dir) = with_file(
        &format!("name = \"x\"\n[sim {}\n", "z".repeat(1 << 20)),
        &["run"],
    );
    assert!(
        stderr(&o).len() < 4000,
        "the message echoes the file: {} bytes",
        stderr(&o).len()
    );
}

/// The paper scenario with a torque-limited ASMDC, whose sliding law is the nested table
/// `[dynamic.law]`.
fn nested_law() -> String {
    edited(
        "[dynamic]\ntype = \"asmdc\"",
        "[dynamic]\ntype = \"torque_qp\"\ntau_max = 5.0\n\n[dynamic.law]\ntype = \"asmdc\"",
    )
}

/// `base` with `from` replaced by `to` (which must apply).
fn edit(base: &str, from: &str, to: &str) -> String {
    assert!(base.contains(from), "the case does not apply: {from}");
    base.replacen(from, to, 1)
}

#[test]
fn class_7_plugin_sections_name_the_line_and_the_field() {
    let paper = paper();
    let atan = String::from_utf8(
        wmr()
            .args(["show", "paper-smdc-atan"])
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    let nested = nested_law();
    let circle = edit(
        &paper,
        "type = \"sinusoid\"\nx0 = 0.3\nspeed = 0.2\ny0 = 0.5\namplitude = 0.25\nomega = 0.6283185307179586\nphase = 0.0",
        "type = \"circle\"\ncenter = [0.0, 1.0, 2.0]\nradius = 1.0\nomega = 0.2\nphase = 0.0",
    );
    let mpc = edit(
        &paper,
        "type = \"backstepping\"\nk1 = 10.0\nk2 = 25.0\nk3 = 10.0",
        "type = \"ltv_mpc\"\nhorizon = 10\nstep = 0.1\nq = [10.0, 10.0]\nr = [0.1, 0.1]\nv_range = [-1.0, 1.0]\nw_range = [-4.0, 4.0]\naccel_max = [5.0, 20.0]",
    );
    let second = paper.replacen(
        "[[windows]]",
        "[[disturbances]]\ntype = \"harmonic\"\nomega = [1.0, true]\n\n[[windows]]",
        1,
    );
    // (what, scenario, the line the message must name (its text), the field, the fix)
    let cases: Vec<(&str, String, &str, &str, &str)> = vec![
        // plant
        ("plant: a wrong type", edit(&paper, "mass = 6.0", "mass = \"6\""), "mass = \"6\"", "plant.actual.mass", "where a number"),
        ("plant: a missing field", edit(&paper, "mass = 6.0\n", ""), "[plant.actual]", "plant.actual.mass", "add `mass = ...`"),
        ("plant: an unknown field in a nested table", edit(&paper, "mass = 6.0", "mas = 6.0"), "mas = 6.0", "plant.actual.mas", "remove it or correct its spelling"),
        ("plant: an unknown field in a schedule", edit(&paper, "mass = 6.0", "mass = { schedule = \"step\", before = 6.0, after = 7.0, at = 3.0, when = 1 }"), "mass = { schedule", "plant.actual.mass.when", "`before`, `after`, `at`"),
        // reference
        ("reference: a wrong type", edit(&paper, "x0 = 0.3", "x0 = true"), "x0 = true", "reference.x0", "where a number"),
        ("reference: a wrong length", circle, "center = [0.0, 1.0, 2.0]", "reference.center", "3 values where 2 are expected"),
        ("reference: a missing field", edit(&paper, "x0 = 0.3\n", ""), "[reference]", "reference.x0", "add `x0 = ...`"),
        ("reference: an unknown field", edit(&paper, "x0 = 0.3", "x0 = 0.3\nx1 = 0.3"), "x1 = 0.3", "reference.x1", "remove it"),
        // kinematic
        ("kinematic: a wrong type", edit(&paper, "k1 = 10.0", "k1 = \"ten\""), "k1 = \"ten\"", "kinematic.k1", "string \"ten\" where a number"),
        ("kinematic: a wrong length", mpc, "q = [10.0, 10.0]", "kinematic.q", "2 values where an array of length 3"),
        ("kinematic: a missing field", edit(&paper, "k2 = 25.0\n", ""), "[kinematic]", "kinematic.k2", "add `k2 = ...`"),
        ("kinematic: an unknown field", edit(&paper, "k3 = 10.0", "k3 = 10.0\nk4 = 1.0"), "k4 = 1.0", "kinematic.k4", "`k1`, `k2`, `k3`"),
        // dynamic
        ("dynamic: a wrong element type", edit(&paper, "rho = [50.0, 50.0]", "rho = [50.0, \"x\"]"), "rho = [50.0, \"x\"]", "dynamic.rho[1]", "where a number"),
        ("dynamic: a longer array", edit(&paper, "eps = [0.05, 0.05]", "eps = [0.05, 0.05, 0.1]"), "eps = [0.05, 0.05, 0.1]", "dynamic.eps", "remove the extra ones"),
        ("dynamic: a missing field", edit(&paper, "beta = 5.0\n", ""), "[dynamic]", "dynamic.beta", "add `beta = ...`"),
        ("dynamic: a wrong type in a nested table", edit(&atan, "eps = [0.05, 0.05]", "eps = [0.05, \"x\"]"), "eps = [0.05, \"x\"]", "dynamic.switching.eps[1]", "where a number"),
        ("dynamic: a shorter array in a nested table", edit(&atan, "eps = [0.05, 0.05]", "eps = [0.05]"), "eps = [0.05]", "dynamic.switching.eps", "1 value where"),
        ("dynamic: an unknown field in a nested table", edit(&atan, "eps = [0.05, 0.05]", "eps = [0.05, 0.05]\nwidth = 1.0"), "width = 1.0", "dynamic.switching.width", "remove it"),
        // a law nested in a law
        ("dynamic.law: a wrong element type", edit(&nested, "rho = [50.0, 50.0]", "rho = [50.0, \"x\"]"), "rho = [50.0, \"x\"]", "dynamic.law.rho[1]", "where a number"),
        ("dynamic.law: a wrong length", edit(&nested, "rho = [50.0, 50.0]", "rho = [50.0]"), "rho = [50.0]", "dynamic.law.rho", "1 value where an array of length 2"),
        ("dynamic.law: a missing field", edit(&nested, "beta = 5.0\n", ""), "[dynamic.law]", "dynamic.law.beta", "add `beta = ...`"),
        ("dynamic.law: an unknown field", edit(&nested, "beta = 5.0", "bta = 5.0"), "bta = 5.0", "dynamic.law.bta", "`beta`, `eps`, `rho`"),
        ("dynamic.law: a switching table inside", edit(&nested, "type = \"asmdc\"\nbeta = 5.0\neps = [0.05, 0.05]\nrho = [50.0, 50.0]\ngamma0 = [0.0, 0.0]", "type = \"smdc\"\nbeta = 5.0\nk = [2.0, 2.0]\nswitching = { kind = \"atan\", eps = [0.05, \"x\"] }"), "switching = {", "dynamic.law.switching.eps[1]", "where a number"),
        ("dynamic: an unknown field in the motor table", edit(&nested, "tau_max = 5.0", "tau_max = 5.0\nmotor = { stall_torque = 1.0, free_sped = 3.0 }"), "motor = {", "dynamic.motor.free_sped", "`stall_torque`, `free_speed`"),
        // disturbances
        ("disturbances: a wrong type", edit(&paper, "onset = 10.0", "onset = \"10\""), "onset = \"10\"", "disturbances[0].onset", "where a number"),
        ("disturbances: a wrong length", edit(&paper, "omega = [3.0, 3.0]", "omega = [3.0]"), "omega = [3.0]", "disturbances[0].omega", "1 value where"),
        ("disturbances: an unknown field", edit(&paper, "onset = 10.0", "onset = 10.0\nphase = 1.0"), "phase = 1.0", "disturbances[0].phase", "remove it"),
        ("disturbances: the second one", second, "omega = [1.0, true]", "disturbances[1].omega[1]", "boolean `true` where a number"),
        ("disturbances: a wrong choice", edit(&paper, "level = \"acceleration\"", "level = 3"), "level = 3", "disturbances[0].level", "`acceleration`, `torque`"),
        // unknown or missing `type`
        ("plant: an unknown type", edit(&paper, "type = \"differential_drive\"", "type = \"differential\""), "type = \"differential\"", "plant.type", "`actuated`, `differential_drive`, `skid_steer`, `slip_drive`, `unicycle`"),
        ("reference: an unknown type", edit(&paper, "type = \"sinusoid\"", "type = \"sine\""), "type = \"sine\"", "reference.type", "`circle`, `lemniscate`, `line`, `sinusoid`"),
        ("kinematic: an unknown type", edit(&paper, "type = \"backstepping\"", "type = \"backstep\""), "type = \"backstep\"", "kinematic.type", "`backstepping`, `ltv_mpc`, `pure_pursuit`"),
        ("dynamic: an unknown type", edit(&paper, "type = \"asmdc\"", "type = \"asmd\""), "type = \"asmd\"", "dynamic.type", "`asmdc`, `computed_torque`"),
        ("disturbances: an unknown type", edit(&paper, "type = \"harmonic\"", "type = \"harm\""), "type = \"harm\"", "disturbances[0].type", "`harmonic`"),
        ("dynamic.law: an unknown type", edit(&nested, "type = \"asmdc\"", "type = \"asmd\""), "type = \"asmd\"", "dynamic.law.type", "`smdc`, `asmdc`"),
        ("dynamic: no type", edit(&paper, "type = \"asmdc\"\n", ""), "[dynamic]", "dynamic.type", "`type = \"...\"` with one of `asmdc`"),
    ];
    for (what, text, line, field, fix) in cases {
        let n = 1 + text
            .lines()
            .position(|l| l.starts_with(line))
            .unwrap_or_else(|| panic!("{what}: no line {line:?}"));
        let (o, dir) = with_file(&text, &["run"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {e}");
        assert!(
            e.contains(&format!("s.toml: line {n}, ")),
            "{what}: expected line {n} in: {e}"
        );
        assert!(
            e.contains(&format!("`{field}`: ")),
            "{what}: expected `{field}` in: {e}"
        );
        assert!(e.contains(fix), "{what}: expected `{fix}` in: {e}");
        assert!(
            e.contains(&format!("{n:>5} | {line}")),
            "{what}: the line is not quoted: {e}"
        );
        assert!(
            written(dir.path()).is_empty(),
            "{what}: refused input wrote files"
        );
    }
}
