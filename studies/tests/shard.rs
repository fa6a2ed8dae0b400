//! Monte Carlo in parts: `run_range` parts and `wmr montecarlo --shard I/N` folders merge into
//! exactly the study run whole (the same bytes in runs.csv, summary.json and histogram.svg),
//! whatever the number of shards and the threads of each; parts and folders of other studies,
//! overlapping or missing ones are refused by name; the Slurm example runs step by step.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wmr_core::{MonteCarlo, Scenario, Spread};
use wmr_studies::builtin;
use wmr_studies::montecarlo::{run, run_range, Shard, Study};
use wmr_studies::progress::Silent;

const RUNS: u64 = 10;
const SEED: u64 = 3;

/// The paper's ASMDC cut to 6 s, with a divergence bound that some draws of the default
/// uncertainty set (the initial pose offsets) break before the transient ends and others
/// never: both kinds of rows (and empty metric cells) are in every comparison.
fn short() -> Scenario {
    let mut s = builtin::builtin("paper-asmdc").unwrap();
    s.sim.t_end = 6.0;
    s.windows.clear();
    s.sim.max_position_error = Some(0.7);
    s.montecarlo = Some(MonteCarlo {
        runs: RUNS,
        seed: SEED,
        transient: 4.0,
        ..MonteCarlo::default()
    });
    s
}

fn spec() -> MonteCarlo {
    short().montecarlo.unwrap()
}

fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .output()
        .unwrap()
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn refused(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The scenario file and the unsharded study's folder.
fn unsharded(tmp: &Path) -> (PathBuf, PathBuf) {
    let file = tmp.join("mc.toml");
    std::fs::write(&file, short().to_toml()).unwrap();
    let whole = tmp.join("whole");
    ok(&wmr(&[
        "montecarlo",
        s(&file),
        "--threads",
        "2",
        "--out",
        s(&whole),
    ]));
    let csv = std::fs::read_to_string(whole.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count() as u64, RUNS + 1);
    assert!(
        csv.contains(",diverged,false,,") && csv.contains(",complete,"),
        "the study must hold diverged runs (empty cells) and completed ones:\n{csv}"
    );
    (file, whole)
}

const WRITTEN: [&str; 3] = ["runs.csv", "summary.json", "histogram.svg"];

fn same_bytes(a: &Path, b: &Path, what: &str) {
    for f in WRITTEN {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{what}: {f} differs");
    }
}

#[test]
fn merged_shards_write_the_same_bytes_as_the_unsharded_run_for_any_count_and_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let (file, whole) = unsharded(tmp.path());
    for n in [1u64, 3, 7, RUNS + 3] {
        let mut dirs = Vec::new();
        for i in 1..=n {
            let dir = tmp.path().join(format!("n{n}/shard-{i}"));
            let threads = (1 + i % 3).to_string();
            let shard = format!("{i}/{n}");
            let out = ok(&wmr(&[
                "montecarlo",
                s(&file),
                "--shard",
                &shard,
                "--threads",
                &threads,
                "--out",
                s(&dir),
            ]));
            let r = Shard { index: i, count: n }.range(RUNS);
            assert!(
                out.contains(&format!("runs {}..{} of {RUNS}", r.start, r.end)),
                "{out}"
            );
            // The shard's runs.csv is its slice of the whole one.
            let csv = std::fs::read_to_string(dir.join("runs.csv")).unwrap();
            assert_eq!(csv.lines().count() as u64, 1 + r.end - r.start, "{shard}");
            dirs.push(dir);
        }
        // Any order.
        dirs.reverse();
        let merged = tmp.path().join(format!("merged-{n}"));
        let mut args = vec!["merge".to_string()];
        args.extend(dirs.iter().map(|d| s(d).to_string()));
        args.extend(["--out".to_string(), s(&merged).to_string()]);
        let out = ok(&wmr(&args.iter().map(String::as_str).collect::<Vec<_>>()));
        assert!(out.contains(&format!("merged {n} shards")), "{out}");
        same_bytes(&whole, &merged, &format!("{n} shards"));
        let html = std::fs::read_to_string(merged.join("index.html")).unwrap();
        assert!(html.contains("histogram.svg") && html.contains("summary.json"));
    }
}

#[test]
fn run_range_parts_merge_into_the_whole_study_and_read_back_bit_for_bit() {
    let (base, spec) = (short(), spec());
    let whole = run(&base, &spec, Some(2), &Silent).unwrap();
    assert_eq!(whole.range, 0..RUNS);
    assert!(whole
        .runs
        .iter()
        .any(|r| r.diverged.is_some() && r.post.samples == 0));
    for cuts in [
        vec![0, RUNS],
        vec![0, 3, 3, 4, 9, RUNS],
        vec![0, 1, 2, 5, 8, RUNS],
    ] {
        let mut parts: Vec<Study> = cuts
            .windows(2)
            .map(|w| run_range(&base, &spec, w[0]..w[1], Some(1), &Silent).unwrap())
            .collect();
        parts.reverse();
        // Through text, as a distributed engine ships them.
        let parts: Vec<Study> = parts
            .iter()
            .map(|p| Study::decode(&p.encode()).unwrap())
            .collect();
        let merged = Study::merge(parts).unwrap();
        // Bit for bit (the encoding holds every bit of every number; NaN != NaN in `==`).
        assert_eq!(merged.encode(), whole.encode(), "{cuts:?}");
        assert_eq!(merged.definition, whole.definition);
        assert_eq!(
            (
                &merged.scenario,
                &merged.spec,
                &merged.columns,
                &merged.range
            ),
            (&whole.scenario, &whole.spec, &whole.columns, &whole.range)
        );
        assert_eq!(
            serde_json::to_string(&merged.summary()).unwrap(),
            serde_json::to_string(&whole.summary()).unwrap()
        );
    }
    // Each run independently of the others: run i of a part is run i of the whole.
    let part = run_range(&base, &spec, 4..7, Some(3), &Silent).unwrap();
    for (r, w) in part.runs.iter().zip(&whole.runs[4..7]) {
        assert_eq!(r.run, w.run);
        assert_eq!(format!("{r:?}"), format!("{w:?}"));
    }
    for bad in [
        5..(RUNS + 1),
        RUNS + 1..RUNS + 2,
        std::ops::Range { start: 6, end: 5 },
    ] {
        let e = run_range(&base, &spec, bad.clone(), None, &Silent)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("0..{RUNS}")), "{bad:?}: {e}");
    }
}

#[test]
fn merge_refuses_parts_of_other_studies_overlaps_and_gaps_naming_the_part() {
    let (base, spec) = (short(), spec());
    let part = |b: &Scenario, m: &MonteCarlo, r: std::ops::Range<u64>| {
        run_range(b, m, r, Some(2), &Silent).unwrap()
    };
    let first = part(&base, &spec, 0..5);
    let rest = || part(&base, &spec, 5..RUNS);
    let with = |f: &dyn Fn(&mut MonteCarlo)| {
        let mut m = spec.clone();
        f(&mut m);
        part(&base, &m, 5..RUNS)
    };
    let edited = |f: &dyn Fn(&mut Scenario)| {
        let mut b = base.clone();
        f(&mut b);
        part(&b, &spec, 5..RUNS)
    };
    let cases: Vec<(&str, Vec<Study>, &str)> = vec![
        ("nothing", vec![], "no parts to merge"),
        (
            "another seed",
            vec![first.clone(), with(&|m| m.seed = 4)],
            "part 2 is not a part of the same study as part 1: seed 4 instead of 3",
        ),
        (
            "other runs",
            vec![first.clone(), with(&|m| m.runs = RUNS + 1)],
            "11 runs instead of 10",
        ),
        (
            "another threshold",
            vec![first.clone(), with(&|m| m.threshold = 0.02)],
            "threshold 0.02 m instead of 0.01",
        ),
        (
            "another transient",
            vec![first.clone(), with(&|m| m.transient = 3.0)],
            "transient 3 s instead of 4",
        ),
        (
            "other spreads",
            vec![
                first.clone(),
                with(&|m| m.initial.x = Spread::Uniform([-0.1, 0.1])),
            ],
            "other spreads",
        ),
        (
            "another scenario of the same name",
            vec![first.clone(), edited(&|b| b.sim.t_end = 5.5)],
            "scenario `paper-asmdc` with other contents",
        ),
        (
            "another scenario",
            vec![first.clone(), edited(&|b| b.name = "other".into())],
            "its scenario is `other`, not `paper-asmdc`",
        ),
        (
            "an overlap",
            vec![first.clone(), part(&base, &spec, 4..RUNS)],
            "part 2 (runs 4..10) overlaps part 1 (up to run 5)",
        ),
        (
            "a gap",
            vec![first.clone(), part(&base, &spec, 6..RUNS)],
            "runs 5..6 are in no part (the next part is part 2)",
        ),
        (
            "a missing end",
            vec![first.clone(), part(&base, &spec, 5..8)],
            "runs 8..10 of the study's 10 are in no part",
        ),
        ("a missing start", vec![rest()], "runs 0..5 are in no part"),
    ];
    for (what, parts, says) in cases {
        let e = Study::merge(parts).unwrap_err().to_string();
        assert!(e.contains(says), "{what}: {e}");
    }
    // Empty parts (more shards than runs) fit anywhere.
    let empty = part(&base, &spec, 5..5);
    let nothing = empty.summary();
    assert_eq!(
        (nothing.runs, nothing.ci95),
        (0, (0.0, 1.0)),
        "an empty part knows nothing"
    );
    assert_eq!(
        Study::merge(vec![rest(), empty, first]).unwrap().runs.len() as u64,
        RUNS
    );
}

#[test]
fn decode_refuses_text_that_is_not_a_part_saying_why() {
    let p = run_range(&short(), &spec(), 2..4, Some(1), &Silent).unwrap();
    let text = p.encode();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = v.clone();
        f(&mut v);
        v.to_string()
    };
    let cases = [
        ("garbage".to_string(), "expected value"),
        (
            edit(&|v| v["format"] = "wmr-montecarlo-part/0".into()),
            "its format is `wmr-montecarlo-part/0`",
        ),
        (
            edit(&|v| v["range"] = serde_json::json!([2, 5])),
            "it should hold runs 2..5 in order, it holds 2 runs from 2 to 3",
        ),
        (
            edit(&|v| v["range"] = serde_json::json!([9, 11])),
            "its runs 9..11 are not a part of 0..10",
        ),
        (
            edit(&|v| v["runs"][0]["values"][0] = "1.5".into()),
            "is not a number in exact form",
        ),
        (
            edit(&|v| v["runs"][1]["values"] = serde_json::json!([])),
            "run 3 has 0 drawn values for 8 columns",
        ),
        (
            edit(&|v| v["scenario"] = "other".into()),
            "it names scenario `other` but holds `paper-asmdc`",
        ),
        (
            edit(&|v| v["definition"] = "name = 1".into()),
            "the part's scenario",
        ),
    ];
    for (text, says) in cases {
        let e = Study::decode(&text).unwrap_err().to_string();
        assert!(
            e.contains(says) && e.contains("not a Monte Carlo part"),
            "{says}: {e}"
        );
    }
}

/// Runs shards `indices` of `n` into `root/shard-I` and gives their folders.
fn shards(file: &Path, root: &Path, n: u64, indices: &[u64], flags: &[&str]) -> Vec<PathBuf> {
    indices
        .iter()
        .map(|i| {
            let dir = root.join(format!("shard-{i}"));
            let shard = format!("{i}/{n}");
            let mut args = vec!["montecarlo", s(file), "--shard", &shard, "--out", s(&dir)];
            args.extend(flags);
            ok(&wmr(&args));
            dir
        })
        .collect()
}

#[test]
fn wmr_merge_refuses_folders_that_are_not_the_shards_of_one_study_naming_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("mc.toml");
    std::fs::write(&file, short().to_toml()).unwrap();
    let root = tmp.path();
    let good = shards(&file, &root.join("good"), 3, &[1, 2, 3], &[]);
    let seed = shards(&file, &root.join("seed"), 3, &[2], &["--seed", "9"]);
    let four = shards(&file, &root.join("four"), 4, &[2], &[]);
    let empty = root.join("empty");
    std::fs::create_dir(&empty).unwrap();
    let garbled = root.join("garbled");
    std::fs::create_dir(&garbled).unwrap();
    let manifest = std::fs::read_to_string(good[1].join("shard.json")).unwrap();
    std::fs::write(garbled.join("shard.json"), &manifest[..manifest.len() / 2]).unwrap();
    let old = root.join("old");
    std::fs::create_dir(&old).unwrap();
    std::fs::write(
        old.join("shard.json"),
        manifest.replacen("\"format\":1", "\"format\":7", 1),
    )
    .unwrap();
    let moved = root.join("moved");
    std::fs::create_dir(&moved).unwrap();
    std::fs::write(
        moved.join("shard.json"),
        manifest.replacen("\"shard\":\"2/3\"", "\"shard\":\"3/3\"", 1),
    )
    .unwrap();
    let (g1, g2, g3) = (s(&good[0]), s(&good[1]), s(&good[2]));
    let cases: Vec<(Vec<&str>, String, &str)> = vec![
        (
            vec![g1, s(&empty), g3],
            s(&empty).to_string(),
            "not a shard folder: cannot read shard.json",
        ),
        (
            vec![g1, g2, s(&garbled)],
            s(&garbled).to_string(),
            "shard.json is damaged",
        ),
        (
            vec![g1, s(&old), g3],
            s(&old).to_string(),
            "shard.json is of format 7, this wmr reads format 1",
        ),
        (
            vec![g1, s(&moved), g2],
            s(&moved).to_string(),
            "its part holds runs 3..6, but shard 3/3 of 10 runs is runs 6..10",
        ),
        (
            vec![g1, s(&seed[0]), g3],
            s(&seed[0]).to_string(),
            "seed 9 instead of 3",
        ),
        (
            vec![g1, s(&four[0]), g3],
            s(&four[0]).to_string(),
            "is shard 2/4 but",
        ),
        (
            vec![g1, g2, g2],
            g2.to_string(),
            "are both shard 2/3; give each shard once",
        ),
        (
            vec![g1],
            "--shard 2/3".to_string(),
            "shards 2/3, 3/3 are missing",
        ),
        (
            vec![g3, g1],
            "--shard 2/3".to_string(),
            "shard 2/3 is missing",
        ),
    ];
    let out = root.join("merged");
    for (dirs, names, says) in cases {
        let mut args = vec!["merge"];
        args.extend(&dirs);
        args.extend(["--out", s(&out)]);
        let e = refused(&wmr(&args));
        assert!(e.contains(&names) && e.contains(says), "{dirs:?}: {e}");
        assert!(!out.exists(), "nothing is written when refused");
    }
    ok(&wmr(&["merge", g2, g3, g1, "--out", s(&out)]));
}

#[test]
fn a_bad_shard_flag_is_refused_naming_it() {
    for (flag, says) in [
        ("0/3", "counts from 1 to N = 3"),
        ("4/3", "counts from 1 to N = 3"),
        ("3", "give I/N"),
        ("1/0", "give 1 to 1000000 shards"),
    ] {
        let e = refused(&wmr(&["montecarlo", "paper-asmdc", "--shard", flag]));
        assert!(e.contains("--shard") && e.contains(says), "{flag}: {e}");
    }
}

fn slurm(script: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../examples/slurm/{script}"))
}

#[test]
fn the_slurm_array_tasks_then_the_merge_job_give_the_unsharded_study() {
    let tmp = tempfile::tempdir().unwrap();
    let (file, whole) = unsharded(tmp.path());
    let out = tmp.path().join("cluster");
    let n = 4u64;
    let job = |script: &str, env: &[(&str, String)]| {
        let o = Command::new("bash")
            .arg(slurm(script))
            .current_dir(tmp.path())
            .env("WMR", env!("CARGO_BIN_EXE_wmr"))
            .env("SCENARIO", &file)
            .env("OUT", &out)
            .env_remove("SHARDS")
            .envs(env.iter().map(|(k, v)| (*k, v.as_str())))
            .output()
            .unwrap();
        ok(&o)
    };
    for i in 1..=n {
        // What Slurm sets in array task i of --array=1-N (different CPUs per task).
        job(
            "montecarlo-array.sh",
            &[
                ("SLURM_ARRAY_TASK_ID", i.to_string()),
                ("SLURM_ARRAY_TASK_COUNT", n.to_string()),
                ("SLURM_CPUS_PER_TASK", (1 + i % 2).to_string()),
            ],
        );
        assert!(out.join(format!("shard-{i}-of-{n}/shard.json")).exists());
    }
    // The merge job refuses while a shard is missing (a failed task), and merges once the
    // task is resubmitted alone (SHARDS given, as the README says).
    let missing = out.join(format!("shard-3-of-{n}"));
    std::fs::remove_dir_all(&missing).unwrap();
    let o = Command::new("bash")
        .arg(slurm("merge.sh"))
        .env("WMR", env!("CARGO_BIN_EXE_wmr"))
        .env("OUT", &out)
        .env("SHARDS", n.to_string())
        .output()
        .unwrap();
    let e = refused(&o);
    assert!(e.contains(s(&missing)), "{e}");
    job(
        "montecarlo-array.sh",
        &[
            ("SLURM_ARRAY_TASK_ID", "3".into()),
            ("SLURM_ARRAY_TASK_COUNT", "1".into()),
            ("SHARDS", n.to_string()),
        ],
    );
    job("merge.sh", &[("SHARDS", n.to_string())]);
    same_bytes(&whole, &out.join("merged"), "the Slurm steps");
}

#[test]
fn submit_sh_submits_the_array_then_a_merge_that_waits_for_it() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = tmp.path().join("bin");
    std::fs::create_dir(&bin).unwrap();
    let log = tmp.path().join("sbatch.log");
    // A stand-in sbatch: records its arguments and the exported N, answers job ids 41, 42.
    let fake = format!(
        "#!/usr/bin/env bash\necho \"$* SHARDS=$SHARDS SCENARIO=$SCENARIO\" >> {log}\n\
         n=$(wc -l < {log})\necho \"$((40 + n));cluster\"\n",
        log = s(&log)
    );
    std::fs::write(bin.join("sbatch"), fake).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(bin.join("sbatch"), std::fs::Permissions::from_mode(0o755)).unwrap();
    let path = format!("{}:{}", s(&bin), std::env::var("PATH").unwrap());
    let o = Command::new("bash")
        .arg(slurm("submit.sh"))
        .args(["paper-asmdc", "16", "--partition=cpu"])
        .env("PATH", path)
        .output()
        .unwrap();
    let stdout = ok(&o);
    assert!(
        stdout.contains("array job 41") && stdout.contains("merge: job 42"),
        "{stdout}"
    );
    let calls = std::fs::read_to_string(&log).unwrap();
    let calls: Vec<&str> = calls.lines().collect();
    assert_eq!(calls.len(), 2, "{calls:?}");
    assert!(
        calls[0].starts_with("--parsable --array=1-16 --export=ALL --partition=cpu ")
            && calls[0].contains("montecarlo-array.sh SHARDS=16 SCENARIO=paper-asmdc"),
        "{}",
        calls[0]
    );
    assert!(
        calls[1].starts_with("--parsable --dependency=afterok:41 --export=ALL --partition=cpu ")
            && calls[1].contains("merge.sh SHARDS=16"),
        "{}",
        calls[1]
    );
}
