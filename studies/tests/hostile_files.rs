//! Hostile input and faults on the output side, one table per class: no input or
//! environment makes a program crash (closed or full outputs), write outside its folder, or
//! leave a result folder that is neither complete nor untouched.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod hostile;
use hostile::*;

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
