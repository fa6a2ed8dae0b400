//! Monte Carlo in shards: `wmr montecarlo --shard I/N` folders merge into exactly the study
//! run whole (the same bytes in runs.csv, summary.json and histogram.svg), whatever the
//! number of shards and the threads of each; folders of other studies, overlapping or
//! missing ones, and bad `--shard` flags are refused by name.

use std::path::{Path, PathBuf};
use wmr_batch::Shard;

mod sharded;
use sharded::*;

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
