//! The Slurm example (`examples/slurm/`) runs step by step: the array tasks then the merge
//! job give the unsharded study, and `submit.sh` submits the array then a merge that waits
//! for it.

use std::path::{Path, PathBuf};
use std::process::Command;

mod sharded;
use sharded::*;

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
