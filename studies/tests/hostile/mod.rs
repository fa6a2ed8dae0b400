//! What the hostile-input tests share (`hostile_*.rs`): running `wmr` on a scenario text in
//! a fresh folder, and checking a table of refusals. Each test file uses some of them.

#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

pub fn wmr() -> Command {
    Command::new(env!("CARGO_BIN_EXE_wmr"))
}

pub fn run_in(dir: &Path, args: &[&str]) -> Output {
    wmr().current_dir(dir).args(args).output().unwrap()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn paper() -> String {
    String::from_utf8(wmr().args(["show", "paper-asmdc"]).output().unwrap().stdout).unwrap()
}

/// The paper scenario with `from` replaced by `to` (which must apply).
pub fn edited(from: &str, to: &str) -> String {
    let text = paper();
    assert!(text.contains(from), "the case does not apply: {from}");
    text.replacen(from, to, 1)
}

/// Runs `wmr <args...> FILE` on `text` in a fresh folder; returns the output and the folder.
pub fn with_file(text: &str, args: &[&str]) -> (Output, tempfile::TempDir) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("s.toml"), text).unwrap();
    let mut a: Vec<&str> = args.to_vec();
    a.push("s.toml");
    (run_in(dir.path(), &a), dir)
}

/// Entries of `dir` other than the scenario file.
pub fn written(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n != "s.toml")
        .collect()
}

/// (what, scenario text, subcommand, exit status, stderr must contain)
pub type Case = (&'static str, String, &'static str, i32, &'static str);

pub fn check(cases: Vec<Case>) {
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
