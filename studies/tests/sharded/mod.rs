//! What the tests of studies in parts share (`shard.rs`, `parts.rs`, `slurm.rs`): a short
//! study with diverged and completed runs, running `wmr`, and comparing result folders.
//! Each test file uses some of them.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use wmr_core::{MonteCarlo, Scenario};
use wmr_studies::builtin;

pub const RUNS: u64 = 10;
pub const SEED: u64 = 3;

/// The paper's ASMDC cut to 6 s, with a divergence bound that some draws of the default
/// uncertainty set (the initial pose offsets) break before the transient ends and others
/// never: both kinds of rows (and empty metric cells) are in every comparison.
pub fn short() -> Scenario {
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

pub fn spec() -> MonteCarlo {
    short().montecarlo.unwrap()
}

pub fn wmr(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
        .args(args)
        .output()
        .unwrap()
}

pub fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn refused(o: &Output) -> String {
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The scenario file and the unsharded study's folder.
pub fn unsharded(tmp: &Path) -> (PathBuf, PathBuf) {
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

pub const WRITTEN: [&str; 3] = ["runs.csv", "summary.json", "histogram.svg"];

pub fn same_bytes(a: &Path, b: &Path, what: &str) {
    for f in WRITTEN {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{what}: {f} differs");
    }
}
