//! Hostile input and faults, one table per class: no input or environment makes a program
//! crash, write outside its folder, leave a result that lies, bypass a size guard, accept a
//! value silently, report a figure that looks like success, or give a message that does not
//! name what the user wrote.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn wmr() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
}

fn run_in(dir: &Path, args: &[&str]) -> Output {
    wmr().current_dir(dir).args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn paper() -> String {
    String::from_utf8(wmr().args(["show", "paper-asmdc"]).output().unwrap().stdout).unwrap()
}

/// The paper scenario with `from` replaced by `to` (which must apply).
fn edited(from: &str, to: &str) -> String {
    let text = paper();
    assert!(text.contains(from), "the case does not apply: {from}");
    text.replacen(from, to, 1)
}

/// Runs `wmr <args...> FILE` on `text` in a fresh folder; returns the output and the folder.
fn with_file(text: &str, args: &[&str]) -> (Output, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let mut a: Vec<&str> = args.to_vec();
    a.push("s.toml");
    (run_in(dir.path(), &a), dir)
}

/// Entries of `dir` other than the scenario file.
fn written(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != "s.toml")
        .collect()
}

/// (what, scenario text, subcommand, exit status, stderr must contain)
type Case = (&'static str, String, &'static str, i32, &'static str);

fn check(cases: Vec<Case>) {
    for (what, text, cmd, code, says) in cases {
        let (o, dir) = with_file(&text, &[cmd]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(code), "{what}: {e}");
        assert!(e.contains(says), "{what}: expected `{says}` in: {e}");
        assert!(!e.contains("panicked"), "{what}: {e}");
        if code == 2 {
            let left: Vec<String> = written(dir.path())
                .into_iter()
                .filter(|n| n != "out")
                .collect();
            assert!(left.is_empty(), "{what}: refused input wrote {left:?}");
            let out = dir.path().join("out");
            assert!(
                !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
                "{what}: refused input wrote into out/"
            );
        }
    }
}

#[test]
fn class_1_no_crash_on_closed_or_full_outputs_or_overflowing_spreads() {
    let full = std::fs::File::options().write(true).open("/dev/full");
    if let Ok(full) = full {
        let o = wmr()
            .args(["show", "paper-asmdc"])
            .stdout(full)
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
        assert!(stderr(&o).contains("cannot write to standard output"));
    } else {
        eprintln!("no /dev/full here: skipping the full-stdout case");
    }
    // A reader that stops after one byte.
    let tmp = tempfile::tempdir().unwrap();
    let mut child = wmr()
        .args(["list"])
        .current_dir(tmp.path())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut one = [0u8; 1];
    child.stdout.take().unwrap().read_exact(&mut one).unwrap();
    let o = child.wait_with_output().unwrap();
    assert!(o.status.code() != Some(101), "{}", stderr(&o));
    assert!(!stderr(&o).contains("panicked"));
    check(vec![(
        "a spread wider than a number",
        paper() + "\n[montecarlo]\n[montecarlo.initial]\nx = { uniform = [-1e308, 1e308] }\n",
        "montecarlo",
        2,
        "`montecarlo.initial.x`",
    )]);
}

#[test]
fn class_2_a_scenario_never_chooses_where_files_go() {
    for name in ["../../x", "/tmp/abs", "", "a b", ".hidden"] {
        let text = edited("name = \"paper-asmdc\"", &format!("name = {name:?}"));
        let (o, dir) = with_file(&text, &["run"]);
        assert_eq!(o.status.code(), Some(2), "{name:?}: {}", stderr(&o));
        assert!(stderr(&o).contains("not a safe name"), "{}", stderr(&o));
        assert!(written(dir.path()).is_empty(), "{name:?}");
        assert!(!Path::new("/tmp/abs").exists());
    }
    // `--out` is the way to choose a folder.
    let tmp = tempfile::tempdir().unwrap();
    let o = run_in(
        tmp.path(),
        &["run", "paper-asmdc", "--out", "elsewhere/r", "--no-trace"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tmp.path().join("elsewhere/r/metrics.json").exists());
}

/// A scenario that runs for a couple of seconds (LTV-MPC through clarabel).
fn slow() -> String {
    let text = edited("type = \"backstepping\"\nk1 = 10.0\nk2 = 25.0\nk3 = 10.0", "type = \"ltv_mpc\"\nhorizon = 20\nstep = 0.1\nq = [10.0, 10.0, 1.0]\nr = [0.1, 0.1]\nv_range = [-1.0, 1.0]\nw_range = [-4.0, 4.0]\naccel_max = [5.0, 20.0]\nsolver = \"clarabel\"");
    let text = text.replace("t_end = 30.0", "t_end = 4.0");
    text[..text.find("[[windows]]").unwrap()].to_string()
}

fn snapshot(dir: &Path) -> Vec<(PathBuf, Vec<u8>)> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| {
            let p = e.unwrap().path();
            let bytes = std::fs::read(&p).unwrap();
            (p, bytes)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn class_3_a_result_folder_is_complete_or_untouched() {
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("slow.toml"), slow()).unwrap();
    // An older, complete result.
    let o = run_in(tmp.path(), &["run", "paper-asmdc", "--out", "res"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = snapshot(&tmp.path().join("res"));
    // Killed midway: the old result stays as it was, and the next run cleans up.
    let mut child = wmr()
        .current_dir(tmp.path())
        .args(["run", "slow.toml", "--out", "res"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(400));
    child.kill().unwrap();
    child.wait().unwrap();
    assert_eq!(
        snapshot(&tmp.path().join("res")),
        before,
        "killed run changed the result"
    );
    // Two writers at once: the second is refused at once, the first completes.
    let first = wmr()
        .current_dir(tmp.path())
        .args(["run", "slow.toml", "--out", "res"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(400));
    let second = run_in(tmp.path(), &["run", "paper-asmdc", "--out", "res"]);
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(stderr(&second).contains("being written by another run"));
    let first = first.wait_with_output().unwrap();
    assert!(first.status.success(), "{}", stderr(&first));
    let metrics = std::fs::read_to_string(tmp.path().join("res/metrics.json")).unwrap();
    assert!(metrics.contains("\"scenario\": \"paper-asmdc\"") && metrics.contains("complete"));
    let trace = std::fs::read_to_string(tmp.path().join("res/trace.csv")).unwrap();
    assert_eq!(trace.lines().count(), 4_002, "a whole trace, not two mixed");
    assert!(trace
        .lines()
        .next()
        .unwrap()
        .ends_with("mpc_fallback,mpc_capped"));
    let hidden: Vec<_> = written(tmp.path())
        .into_iter()
        .filter(|n| n.contains("staging"))
        .collect();
    assert!(hidden.is_empty(), "{hidden:?}");
    // An --out under a regular file is refused before the work (compare would run seconds).
    std::fs::write(tmp.path().join("file"), b"x").unwrap();
    let start = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_compare"))
        .current_dir(tmp.path())
        .args(["--out", "file/sub", "--quiet"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "refused after the work"
    );
    assert!(o.stdout.is_empty());
}

#[test]
fn class_3_a_full_disk_leaves_nothing_behind() {
    let tmp = tempfile::tempdir().unwrap();
    let disk = tmp.path().join("disk");
    std::fs::create_dir(&disk).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=1m", "tmpfs"])
        .arg(&disk)
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("cannot mount a small tmpfs here (needs root): skipping the full-disk case");
        return;
    }
    let o = run_in(&disk, &["run", "paper-asmdc", "--out", "res"]);
    let left: Vec<String> = std::fs::read_dir(&disk)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| !n.ends_with(".lock"))
        .collect();
    let _ = Command::new("umount").arg(&disk).status();
    assert_eq!(o.status.code(), Some(3), "{}", stderr(&o));
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));
    assert!(left.is_empty(), "a full disk left {left:?}");
}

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
        ("plant: an unknown type", edit(&paper, "type = \"differential_drive\"", "type = \"differential\""), "type = \"differential\"", "plant.type", "`differential_drive`, `unicycle`"),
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

/// The paper's scenario with a small `[tune]` table (2 draws, 2 evaluations) on `k1`, with
/// `edit` applied to the table's text.
fn tuned_paper(from: &str, to: &str) -> String {
    let table = "\n[tune]\nruns = 2\nseed = 1\nbudget = 2\nvalidation = { runs = 2, seed = 2 }\n\
                 [[tune.parameters]]\npath = \"kinematic.k1\"\nlow = 1.0\nhigh = 30.0\n\
                 [tune.objective]\nwindow = \"all\"\nweights = { rms_position = 1.0 }\n";
    assert!(table.contains(from), "the case does not apply: {from}");
    paper() + &table.replacen(from, to, 1)
}

/// Runs `wmr ARGS` in `dir` and insists that it ends within `limit` (no allocation of the
/// size asked for, no work on it).
fn quick(dir: &Path, args: &[&str], limit: Duration) -> Output {
    let t = Instant::now();
    let o = run_in(dir, args);
    assert!(t.elapsed() < limit, "{args:?} took {:?}", t.elapsed());
    o
}

#[test]
fn class_19_seeds_are_any_u64_in_every_program_and_round_trip() {
    const BIG: &str = "9223372036854775808"; // 2^63, above the largest TOML integer
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path();
    std::fs::write(p.join("t.toml"), tuned_paper("budget = 2", "budget = 2")).unwrap();
    // tune: the flag, and tuned.toml writing it as a string that loads back.
    let o = run_in(
        p,
        &["tune", "t.toml", "--seed", BIG, "--out", "tu", "--quiet"],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let tuned = std::fs::read_to_string(p.join("tu/tuned.toml")).unwrap();
    assert!(tuned.contains(&format!("seed = \"{BIG}\"")), "{tuned}");
    let report = std::fs::read_to_string(p.join("tu/report.json")).unwrap();
    assert!(report.contains(&format!("\"seed\": {BIG}")), "{report}");
    let o = run_in(p, &["tune", "tu/tuned.toml", "--out", "tu2", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let again = std::fs::read_to_string(p.join("tu2/tuned.toml")).unwrap();
    assert!(again.contains(&format!("seed = \"{BIG}\"")), "{again}");
    // The largest u64 in a file, as a string.
    std::fs::write(
        p.join("max.toml"),
        tuned_paper("seed = 1", "seed = \"18446744073709551615\""),
    )
    .unwrap();
    let o = run_in(p, &["tune", "max.toml", "--out", "tmax", "--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // montecarlo, its shards and merge: the same runs, the seed in summary.json.
    std::fs::write(p.join("mc.toml"), paper()).unwrap();
    let mc = |extra: &[&str]| {
        let mut a = vec![
            "montecarlo",
            "mc.toml",
            "--runs",
            "4",
            "--seed",
            BIG,
            "--quiet",
        ];
        a.extend_from_slice(extra);
        let o = run_in(p, &a);
        assert_eq!(o.status.code(), Some(0), "{extra:?}: {}", stderr(&o));
    };
    mc(&["--out", "whole"]);
    mc(&["--shard", "1/2", "--out", "s1"]);
    mc(&["--shard", "2/2", "--out", "s2"]);
    let o = run_in(p, &["merge", "s1", "s2", "--out", "merged"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(p.join("merged/summary.json")).unwrap();
    assert!(summary.contains(&format!("\"seed\": {BIG}")), "{summary}");
    assert_eq!(
        std::fs::read(p.join("merged/runs.csv")).unwrap(),
        std::fs::read(p.join("whole/runs.csv")).unwrap()
    );
    // The sensor's seed.
    let text = edited(
        "[sim]\n",
        &format!("[sim]\nsensor = {{ pose_std = [0.01, 0.01, 0.0], seed = \"{BIG}\" }}\n"),
    );
    let (o, _dir) = with_file(&text, &["run", "--no-trace"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    // Not a seed: negative, a fraction, not digits, too large.
    for bad in ["-1", "1.5", "\"12x\"", "\"18446744073709551616\""] {
        let (o, _dir) = with_file(
            &tuned_paper("seed = 1", &format!("seed = {bad}")),
            &["tune"],
        );
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{bad}: {e}");
        assert!(
            e.contains("0 to 18446744073709551615") && e.contains("seed"),
            "{bad}: {e}"
        );
        assert!(!e.contains("panicked"), "{e}");
    }
}

#[test]
fn class_19_counts_are_bounded_before_anything_is_allocated() {
    let cases: Vec<(&str, String, &[&str], &str)> = vec![
        (
            "tune runs 10^9",
            tuned_paper("runs = 2\n", "runs = 1000000000\n"),
            &[],
            "`tune.runs`: 1000000000 training draws: give 1 to 1000000",
        ),
        (
            "tune runs 2e6",
            tuned_paper("runs = 2\n", "runs = 2000000\n"),
            &[],
            "`tune.runs`: 2000000 training draws: give 1 to 1000000",
        ),
        (
            "validation runs 10^9",
            tuned_paper("runs = 2, seed = 2", "runs = 1000000000, seed = 2"),
            &[],
            "`tune.validation.runs`: 1000000000 validation draws: give 1 to 1000000",
        ),
        (
            "budget 10^9",
            tuned_paper("budget = 2", "budget = 1000000000"),
            &[],
            "`tune.budget`: 1000000000 evaluations: give 1 to 100000",
        ),
        (
            "runs * budget",
            tuned_paper(
                "runs = 2\nseed = 1\nbudget = 2",
                "runs = 1000000\nseed = 1\nbudget = 1000",
            ),
            &[],
            "runs * budget = 1000000 * 1000",
        ),
        (
            "--budget 10^9",
            tuned_paper("budget = 2", "budget = 2"),
            &["--budget", "1000000000"],
            "--budget 1000000000: give 1 to 100000",
        ),
        (
            "--budget 0",
            tuned_paper("budget = 2", "budget = 2"),
            &["--budget", "0"],
            "--budget 0: give 1 to 100000",
        ),
    ];
    for (what, text, flags, says) in cases {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("s.toml"), &text).unwrap();
        let mut args = vec!["tune", "s.toml"];
        args.extend_from_slice(flags);
        let o = quick(dir.path(), &args, Duration::from_secs(10));
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {e}");
        assert!(e.contains(says), "{what}: expected `{says}` in: {e}");
        assert!(
            written(dir.path()).is_empty(),
            "{what}: wrote {:?}",
            written(dir.path())
        );
    }
}

#[test]
fn class_19_no_silent_wrong_results_from_bounds_angles_or_a_capped_solver() {
    let mpc = |q: &str| {
        let text = edited(
            "type = \"backstepping\"\nk1 = 10.0\nk2 = 25.0\nk3 = 10.0",
            &format!("type = \"ltv_mpc\"\nhorizon = 10\nstep = 0.1\nq = {q}\nr = [0.1, 0.1]\nv_range = [-1.0, 1.0]\nw_range = [-4.0, 4.0]\naccel_max = [5.0, 20.0]"),
        );
        text.replace("t_end = 30.0", "t_end = 1.0")
            .replace("start = 15.0\nend = 30.0", "start = 0.5\nend = 1.0")
            .replace("start = 5.0\nend = 10.0", "start = 0.1\nend = 0.5")
    };
    check(vec![
        ("bounds whose span overflows", tuned_paper("low = 1.0\nhigh = 30.0", "low = -1e308\nhigh = 1e308"), "tune", 2, "`tune.parameters[0].high`: [-1e308, 1e308] is wider than a number can hold (high - low overflows)"),
        ("log bounds whose ratio overflows", tuned_paper("low = 1.0\nhigh = 30.0", "low = 1e-300\nhigh = 1e300\nscale = \"log\""), "tune", 2, "`tune.parameters[0].high`: a log scale over [1e-300, 1e300] spans more than a number can hold (high / low overflows)"),
        ("an initial heading of 1e300", edited("phi = 0.0", "phi = 1e300"), "run", 2, "`initial.phi`: 1e300 rad is not an angle within +-1e6 rad"),
        ("a reference phase of -1e17", edited("phase = 0.0", "phase = -1e17"), "run", 2, "`reference.phase`: -1e17 rad is not an angle"),
        ("a drawn heading offset beyond the limit", paper() + "\n[montecarlo]\n[montecarlo.initial]\nphi = { uniform = [0.0, 1e300] }\n", "montecarlo", 2, "`montecarlo.initial.phi`: 1e300 rad is not an angle"),
        ("MPC weights that overflow the QP", mpc("[1e308, 10.0, 1.0]"), "run", 2, "`kinematic.q[0]`: 1e308 overflows the QP's arithmetic"),
        ("MPC capped at every sample", mpc("[1e300, 10.0, 1.0]"), "run", 1, "the run is degraded"),
    ]);
}

#[test]
fn class_19_control_characters_are_refused_in_names_and_escaped_when_echoed() {
    let cases: Vec<(&str, String, &str)> = vec![
        ("a window name", edited("name = \"15-30s\"", "name = \"a\\u001b]0;pwned\\u0007\\u001b[2J\""), "`windows[1].name`: \"a\\u{1b}]0;pwned\\u{7}\\u{1b}[2J\" holds the control character \\u{1b}"),
        ("a C1 control in a window name", edited("name = \"15-30s\"", "name = \"a\\u009b2J\""), "`windows[1].name`"),
        ("a bidi override in a window name", edited("name = \"15-30s\"", "name = \"a\\u202eb\""), "`windows[1].name`"),
        ("the description", edited("description = \"Koubaa", "description = \"\\u001b[2J Koubaa"), "`description`"),
        ("an unknown type", edited("type = \"backstepping\"", "type = \"\\u001b]0;pwned\\u0007\""), "`kinematic.type`: `\\u{1b}]0;pwned\\u{7}` is not a known `kinematic` plug-in"),
        ("an unknown field", edited("k3 = 10.0", "k3 = 10.0\n\"k\\u001b[2J\" = 1.0"), "\\u{1b}[2J"),
        ("a raw control character in the file", edited("k3 = 10.0", "k3 = 10.0 # \u{1b}[2J"), "\\u{1b}[2J"),
        ("an unknown metric", tuned_paper("rms_position = 1.0", "\"x\\u001b[2J\" = 1.0"), "unknown metric `x\\u{1b}[2J`"),
    ];
    for (what, text, says) in cases {
        let (o, dir) = with_file(&text, &["tune"]);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{what}: {e}");
        assert!(e.contains(says), "{what}: expected `{says}` in: {e}");
        assert!(
            !o.stderr.iter().any(|&b| b == 0x1b || b == 0x07) && !e.contains('\u{9b}'),
            "{what}: a raw control character reached the terminal: {e:?}"
        );
        assert!(written(dir.path()).is_empty(), "{what}");
    }
}

#[test]
fn class_19_control_characters_typed_on_the_command_line_are_escaped_when_echoed() {
    let tmp = tempfile::tempdir().unwrap();
    for args in [
        vec!["run", "no-such\u{1b}]0;pwned\u{7}\u{1b}[2J"],
        vec![
            "run",
            "paper-asmdc",
            "--no-trace",
            "--out",
            "a\u{1b}[2J/../..",
        ],
        vec!["montecarlo", "x\u{9b}2J.toml"],
    ] {
        let o = run_in(tmp.path(), &args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains("\\u{1b}") || e.contains("\\u{9b}"),
            "{args:?}: not escaped: {e:?}"
        );
        assert!(
            !o.stderr.iter().any(|&b| b == 0x1b || b == 0x07) && !e.contains('\u{9b}'),
            "{args:?}: a raw control character reached the terminal: {e:?}"
        );
    }
    // A success line names the folder as typed: escaped too.
    let o = run_in(
        tmp.path(),
        &["run", "paper-asmdc", "--no-trace", "--out", "x\u{1b}[2J"],
    );
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.contains("x\\u{1b}[2J"), "{out:?}");
    assert!(
        !o.stdout.contains(&0x1b),
        "a raw ESC reached the terminal: {out:?}"
    );
}

#[test]
fn class_19_merge_names_what_differs_and_refuses_a_nan_in_a_completed_run() {
    let tmp = tempfile::tempdir().unwrap();
    let p = tmp.path();
    std::fs::write(p.join("mc.toml"), paper()).unwrap();
    for (i, dir) in [(1, "s1"), (2, "s2")] {
        let shard = format!("{i}/2");
        let o = run_in(
            p,
            &[
                "montecarlo",
                "mc.toml",
                "--runs",
                "4",
                "--shard",
                &shard,
                "--out",
                dir,
                "--quiet",
            ],
        );
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let manifest = p.join("s1/shard.json");
    let original = std::fs::read_to_string(&manifest).unwrap();
    let tamper = |edit: &dyn Fn(&mut serde_json::Value)| {
        let mut m: serde_json::Value = serde_json::from_str(&original).unwrap();
        edit(&mut m);
        std::fs::write(&manifest, m.to_string()).unwrap();
        let o = run_in(p, &["merge", "s1", "s2", "--out", "m"]);
        assert!(!p.join("m").exists(), "a refused merge wrote its folder");
        o
    };
    // The manifest's run range disagrees with its part: both ranges named, and which is which.
    let o = tamper(&|m| m["runs"] = serde_json::json!([0, 3]));
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("s1: shard.json is damaged (its `runs` field says [0, 3], but shard 1/2 of 4 runs (the part it holds) is runs [0, 2])"),
        "{e}"
    );
    // A NaN metric in a run that completed: refused, naming the shard, the run and the field.
    let o = tamper(&|m| m["part"]["runs"][1]["post"]["position"][1] = "7ff8000000000000".into());
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(
        e.contains("s1: shard.json is damaged")
            && e.contains("run 1 completed but its `post.position[1]` is not a finite number"),
        "{e}"
    );
    // Untampered, the merge holds no null: every number is a number.
    std::fs::write(&manifest, &original).unwrap();
    let o = run_in(p, &["merge", "s1", "s2", "--out", "m"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(p.join("m/summary.json")).unwrap();
    assert!(!summary.contains("null"), "{summary}");
}
