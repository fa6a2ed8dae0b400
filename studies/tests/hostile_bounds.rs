//! Hostile bounds (class 19): seeds are any u64 and round-trip, counts are bounded before
//! anything is allocated, no silent wrong result from bounds, angles or a capped solver,
//! control characters are refused in names and escaped when echoed, and `wmr merge` names
//! what differs between shards.

use std::path::Path;
use std::process::Output;
use std::time::{Duration, Instant};

mod hostile;
use hostile::*;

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
