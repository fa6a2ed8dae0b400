//! Output folders under hostile use (issue 19, classes 1, 2, 3, 9), the commands run as a user
//! runs them: a folder of the user's, the current or home folder, a folder holding an input,
//! a lock or a leftover that is a symlink, a FIFO or a deep tree, refused `--out` values.
//! Each case checks the exit status, the message, and that nothing outside what the command
//! may write changed (the whole temporary tree, snapshot before and after).

#[path = "folders/harness.rs"]
mod harness;

use harness::{changed, deep_tree, holding_thesis, mkfifo, run, scenario, shards, snapshot};
use harness::{tempdir, users_folder};
use std::os::unix::fs::symlink;
use std::path::Path;
use std::process::Command;

/// One hostile case.
#[derive(Clone, Copy)]
struct Case {
    what: &'static str,
    /// Builds the temporary tree (the root given).
    setup: fn(&Path),
    program: &'static str,
    /// `{root}` stands for the temporary tree's path.
    args: &'static [&'static str],
    /// The working folder, relative to the root.
    cwd: &'static str,
    code: i32,
    says: &'static str,
    /// Paths (relative to the root) the command may change.
    may_change: &'static [&'static str],
    /// Checked on the root afterwards.
    then: fn(&Path),
}

const RUN_U: &[&str] = &["run", "paper-asmdc", "--no-trace", "--out", "u"];
const U: &[&str] = &["u", ".u.lock", ".u.staging", ".u.old"];

fn nothing(_: &Path) {}

fn cases() -> Vec<Case> {
    let base = Case {
        what: "",
        setup: nothing,
        program: "wmr",
        args: RUN_U,
        cwd: "",
        code: 2,
        says: "",
        may_change: &[],
        then: nothing,
    };
    vec![
        Case {
            what: "class 1: a folder holding a file of the user's",
            setup: users_folder,
            says: "it holds files wmr did not write (`thesis.tex`)",
            then: |r| assert_eq!(std::fs::read(r.join("u/thesis.tex")).unwrap(), b"x\n"),
            ..base
        },
        Case {
            what: "class 1: --out \"$PWD\"",
            setup: |r| holding_thesis(&r.join("w")),
            args: &["run", "paper-asmdc", "--no-trace", "--out", "{root}/w"],
            cwd: "w",
            says: "the current folder",
            ..base
        },
        Case {
            what: "class 1: --out ../cwd",
            setup: |r| holding_thesis(&r.join("cwd")),
            args: &[
                "run",
                "paper-asmdc",
                "--no-trace",
                "--out",
                "../cwd",
                "--force",
            ],
            cwd: "cwd",
            says: "the current folder",
            ..base
        },
        Case {
            what: "class 1: --out a folder holding the current folder, forced",
            setup: |r| std::fs::create_dir_all(r.join("a/b")).unwrap(),
            args: &[
                "run",
                "paper-asmdc",
                "--no-trace",
                "--out",
                "../../a",
                "--force",
            ],
            cwd: "a/b",
            says: "the current folder or holds it",
            ..base
        },
        Case {
            what: "class 1: --out the home folder, forced",
            setup: |r| std::fs::create_dir(r.join("home")).unwrap(),
            args: &[
                "run",
                "paper-asmdc",
                "--no-trace",
                "--out",
                "{root}/home",
                "--force",
            ],
            says: "your home folder",
            ..base
        },
        Case {
            what: "class 1: wmr run proj/s.toml --out proj",
            setup: |r| scenario(&r.join("proj/s.toml")),
            args: &["run", "proj/s.toml", "--out", "proj"],
            says: "an input of this run",
            ..base
        },
        Case {
            what: "class 1: wmr run proj/s.toml --out proj --force",
            setup: |r| scenario(&r.join("proj/s.toml")),
            args: &["run", "proj/s.toml", "--out", "proj", "--force"],
            says: "an input of this run",
            ..base
        },
        Case {
            what: "class 1: merge par/sh1 par/sh2 par/sh3 --out par",
            setup: |r| shards(r, ["par/sh1", "par/sh2", "par/sh3"]),
            args: &[
                "merge", "par/sh1", "par/sh2", "par/sh3", "--out", "par", "--force",
            ],
            says: "an input of this run",
            ..base
        },
        Case {
            what: "class 1: merge c1 c2 c3 --out c1",
            setup: |r| shards(r, ["c1", "c2", "c3"]),
            args: &["merge", "c1", "c2", "c3", "--out", "c1"],
            says: "an input of this run",
            ..base
        },
        Case {
            what: "class 1: merge into a shard folder's subfolder",
            setup: |r| shards(r, ["c1", "c2", "c3"]),
            args: &["merge", "c1", "c2", "c3", "--out", "c2/merged", "--force"],
            says: "it is inside",
            ..base
        },
        Case {
            what: "class 1: paper --out NONEMPTY",
            setup: |r| holding_thesis(&r.join("p")),
            program: "paper",
            args: &["--out", "p"],
            says: "`thesis.tex`",
            ..base
        },
        Case {
            what: "class 2: a lock that is a symlink to a file elsewhere (none there yet)",
            setup: |r| {
                std::fs::create_dir(r.join("elsewhere")).unwrap();
                symlink("elsewhere/f", r.join(".u.lock")).unwrap();
            },
            says: "is a symlink, not a regular file; remove it",
            then: |r| assert!(!r.join("elsewhere/f").exists()),
            ..base
        },
        Case {
            what: "class 2: a lock that is a symlink to a file of the user's",
            setup: |r| {
                std::fs::write(r.join("mine"), b"keep\n").unwrap();
                symlink("mine", r.join(".u.lock")).unwrap();
            },
            says: "is a symlink",
            ..base
        },
        Case {
            what: "class 3: a lock that is a FIFO (no hang)",
            setup: |r| mkfifo(&r.join(".u.lock")),
            says: "is a FIFO, not a regular file; remove it",
            ..base
        },
        Case {
            what: "class 3: a leftover regular file at .u.staging",
            setup: |r| std::fs::write(r.join(".u.staging"), b"old").unwrap(),
            code: 0,
            may_change: U,
            // An earlier version's fixed name: nothing uses it now, so it blocks nothing and
            // is not deleted (it could be a user's folder).
            then: |r| {
                assert_eq!(std::fs::read(r.join(".u.staging")).unwrap(), b"old");
                assert!(r.join("u/metrics.json").exists());
            },
            ..base
        },
        Case {
            what: "class 3: a leftover FIFO at .u.staging, and a symlink at .u.old",
            setup: |r| {
                mkfifo(&r.join(".u.staging"));
                std::fs::create_dir(r.join("elsewhere")).unwrap();
                std::fs::write(r.join("elsewhere/keep"), b"k").unwrap();
                symlink("elsewhere", r.join(".u.old")).unwrap();
            },
            code: 0,
            may_change: U,
            then: |r| {
                assert!(r.join(".u.staging").exists() && r.join(".u.old").is_symlink());
                assert!(r.join("u/metrics.json").exists() && r.join("elsewhere/keep").exists());
            },
            ..base
        },
        Case {
            what: "class 3: a 30 000-deep leftover tree at .u.staging (left alone, blocks nothing)",
            setup: |r| deep_tree(r, &r.join(".u.staging")),
            code: 0,
            may_change: &["u", ".u.lock"],
            then: |r| assert!(r.join(".u.staging/a").is_dir() && r.join("u/metrics.json").exists()),
            ..base
        },
        Case {
            what: "class 3: a leftover staging folder of a dead writer",
            setup: |r| std::fs::create_dir_all(r.join(".u.staging-abcdef012345/x")).unwrap(),
            code: 0,
            may_change: &["u", ".u.lock", ".u.staging-abcdef012345"],
            then: |r| assert!(!r.join(".u.staging-abcdef012345").exists()),
            ..base
        },
        Case {
            what: "class 1: a re-run onto a folder wmr wrote is replaced whole",
            setup: |r| {
                let args = ["run", "paper-asmdc", "--out", "u"].map(String::from);
                assert!(run("wmr", &args, r, r).status.success());
                assert!(r.join("u/trace.csv").exists());
            },
            code: 0,
            may_change: U,
            then: |r| {
                assert!(!r.join("u/trace.csv").exists(), "the old result stayed");
                assert!(r.join("u/metrics.json").exists());
            },
            ..base
        },
        Case {
            what: "class 1: --force onto a folder of the user's replaces it",
            setup: users_folder,
            args: &["run", "paper-asmdc", "--no-trace", "--out", "u", "--force"],
            code: 0,
            may_change: U,
            then: |r| {
                assert!(!r.join("u/thesis.tex").exists());
                assert!(r.join("u/metrics.json").exists());
            },
            ..base
        },
        Case {
            what: "class 1: --force onto the current folder",
            setup: |r| holding_thesis(&r.join("w")),
            args: &[
                "run",
                "paper-asmdc",
                "--no-trace",
                "--out",
                "{root}/w",
                "--force",
            ],
            cwd: "w",
            says: "the current folder",
            ..base
        },
        Case {
            what: "class 9: --out /",
            args: &["run", "paper-asmdc", "--no-trace", "--out", "/"],
            says: "needs a name",
            ..base
        },
        Case {
            what: "class 9: --out .",
            args: &["run", "paper-asmdc", "--no-trace", "--out", ".", "--force"],
            says: "needs a name",
            ..base
        },
        Case {
            what: "class 9: --out dir/..",
            setup: |r| std::fs::create_dir(r.join("dir")).unwrap(),
            args: &[
                "run",
                "paper-asmdc",
                "--no-trace",
                "--out",
                "dir/..",
                "--force",
            ],
            says: "needs a name",
            ..base
        },
        Case {
            what: "class 9: --out an existing file",
            setup: |r| std::fs::write(r.join("f"), b"x").unwrap(),
            args: &["run", "paper-asmdc", "--no-trace", "--out", "f", "--force"],
            says: "is a file, not a folder",
            ..base
        },
        Case {
            what: "class 9: --out a path under a file",
            setup: |r| std::fs::write(r.join("f"), b"x").unwrap(),
            args: &["run", "paper-asmdc", "--no-trace", "--out", "f/sub/deeper"],
            says: "is a file, not a folder",
            ..base
        },
        Case {
            what: "class 9: --out a dangling symlink",
            setup: |r| symlink("nowhere", r.join("u")).unwrap(),
            args: &["run", "paper-asmdc", "--no-trace", "--out", "u", "--force"],
            says: "it is a symlink, not a folder",
            ..base
        },
    ]
}

#[test]
fn hostile_output_folders_are_refused_or_handled_and_nothing_else_changes() {
    let mut failed = vec![];
    for case in cases() {
        let tmp = tempdir();
        let root = tmp.path().canonicalize().unwrap();
        (case.setup)(&root);
        let before = snapshot(&root);
        let args: Vec<String> = case
            .args
            .iter()
            .map(|a| a.replace("{root}", root.to_str().unwrap()))
            .collect();
        let o = run(
            case.program,
            &args,
            &root.join(case.cwd),
            &root.join("home"),
        );
        let what = case.what;
        let e = String::from_utf8_lossy(&o.stderr);
        let left = changed(&before, &snapshot(&root), case.may_change);
        let mut wrong = vec![];
        if o.status.code() != Some(case.code) {
            wrong.push(format!("exit {:?}, not {}", o.status.code(), case.code));
        }
        if !e.contains(case.says) || e.contains("panicked") {
            wrong.push(format!("expected `{}` in the message", case.says));
        }
        if !left.is_empty() {
            wrong.push(format!("changed {left:?}"));
        }
        if wrong.is_empty() {
            (case.then)(&root);
        } else {
            failed.push(format!("{what}: {}; stderr: {e}", wrong.join("; ")));
        }
        // `rm -rf`, not the temporary folder's own removal: std's recursion overflows the
        // stack on a deep tree left behind.
        let _ = Command::new("rm").arg("-rf").arg(&root).status();
    }
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

#[test]
fn every_writing_program_documents_force() {
    for (program, sub) in [
        ("wmr", "run"),
        ("wmr", "montecarlo"),
        ("wmr", "merge"),
        ("wmr", "tune"),
        ("paper", ""),
        ("compare", ""),
        ("robustness", ""),
    ] {
        let mut args: Vec<String> = vec![];
        if !sub.is_empty() {
            args.push(sub.into());
        }
        args.push("--help".into());
        let o = run(program, &args, Path::new("."), Path::new("."));
        let help = String::from_utf8_lossy(&o.stdout);
        assert!(
            help.contains("--force") && help.contains("did not write"),
            "{program} {sub}: {help}"
        );
    }
}
