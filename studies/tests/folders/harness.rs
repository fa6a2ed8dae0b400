//! The harness of `folders.rs`: temporary trees, snapshots and what changed between two, the
//! programs run as a user runs them, and the trees the hostile cases start from.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A temporary folder, in memory where there is a tmpfs (a deep tree is slow to remove from
/// a disk).
pub fn tempdir() -> tempfile::TempDir {
    let shm = Path::new("/dev/shm");
    if shm.is_dir() {
        tempfile::tempdir_in(shm)
    } else {
        tempfile::tempdir()
    }
    .unwrap()
}

/// One entry of a snapshot: a file's bytes, a symlink's target, a folder, or another kind.
#[derive(Debug, PartialEq)]
pub enum Entry {
    File(Vec<u8>),
    Link(PathBuf),
    Folder,
    Other,
}

/// Every entry under `root` by relative path; folders deeper than 40 levels are not entered.
pub fn snapshot(root: &Path) -> BTreeMap<String, Entry> {
    let mut out = BTreeMap::new();
    let mut pending = vec![(PathBuf::new(), 0)];
    while let Some((rel, depth)) = pending.pop() {
        for e in std::fs::read_dir(root.join(&rel)).unwrap() {
            let e = e.unwrap();
            let path = rel.join(e.file_name());
            let t = e.file_type().unwrap();
            let entry = if t.is_symlink() {
                Entry::Link(std::fs::read_link(e.path()).unwrap())
            } else if t.is_dir() {
                if depth < 40 {
                    pending.push((path.clone(), depth + 1));
                }
                Entry::Folder
            } else if t.is_file() {
                Entry::File(std::fs::read(e.path()).unwrap())
            } else {
                Entry::Other
            };
            out.insert(path.to_string_lossy().into_owned(), entry);
        }
    }
    out
}

/// The entries that differ between two snapshots, except under the `allowed` paths.
pub fn changed(
    before: &BTreeMap<String, Entry>,
    after: &BTreeMap<String, Entry>,
    allowed: &[&str],
) -> Vec<String> {
    let free = |p: &str| {
        allowed
            .iter()
            .any(|a| p == *a || p.starts_with(&format!("{a}/")))
    };
    let mut keys: Vec<&String> = before.keys().chain(after.keys()).collect();
    keys.sort();
    keys.dedup();
    keys.into_iter()
        .filter(|k| !free(k) && before.get(*k) != after.get(*k))
        .cloned()
        .collect()
}

pub fn bin(name: &str) -> &'static str {
    match name {
        "wmr" => env!("CARGO_BIN_EXE_wmr"),
        "paper" => env!("CARGO_BIN_EXE_paper"),
        "compare" => env!("CARGO_BIN_EXE_compare"),
        "robustness" => env!("CARGO_BIN_EXE_robustness"),
        _ => unreachable!("{name}"),
    }
}

/// Runs `program args` in `cwd` with `HOME` set to `home`, killed after 30 s (a hang: no
/// exit status).
pub fn run(program: &str, args: &[String], cwd: &Path, home: &Path) -> Output {
    let mut child = Command::new(bin(program))
        .args(args)
        .current_dir(cwd)
        .env("HOME", home)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            // Hung: killed, so its exit status is none.
            child.kill().unwrap();
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

pub fn mkfifo(path: &Path) {
    let c = std::ffi::CString::new(path.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
}

/// The paper scenario as a file.
pub fn scenario(path: &Path) {
    let o = Command::new(bin("wmr"))
        .args(["show", "paper-asmdc"])
        .output()
        .unwrap();
    assert!(o.status.success());
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, o.stdout).unwrap();
}

/// `wmr montecarlo` shards 1..=3 of 3 (3 runs) of the paper scenario into `dirs`.
pub fn shards(root: &Path, dirs: [&str; 3]) {
    scenario(&root.join("mc.toml"));
    for (i, d) in dirs.iter().enumerate() {
        let args: Vec<String> = [
            "montecarlo",
            "mc.toml",
            "--runs",
            "3",
            "--quiet",
            "--shard",
            &format!("{}/3", i + 1),
            "--out",
            d,
        ]
        .map(String::from)
        .into();
        let o = run("wmr", &args, root, root);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
}

/// The folder `dir`, holding a file of the user's.
pub fn holding_thesis(dir: &Path) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("thesis.tex"), b"x\n").unwrap();
}

/// A folder `u` holding a file of the user's.
pub fn users_folder(root: &Path) {
    holding_thesis(&root.join("u"));
}

/// A 30 000-deep folder tree at `path` (built with short paths: each level is renamed in).
pub fn deep_tree(root: &Path, path: &Path) {
    std::fs::create_dir(path).unwrap();
    for _ in 0..30_000 {
        std::fs::create_dir(root.join("n")).unwrap();
        std::fs::rename(path, root.join("n/a")).unwrap();
        std::fs::rename(root.join("n"), path).unwrap();
    }
}
