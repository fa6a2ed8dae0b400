//! The result folders' unit tests: replacement whole or not at all, refusals, the marker,
//! locks, leftovers, files that come in meanwhile, names that stay inside.

use super::folder::ResultDir;
use super::marker::{Marker, MARKER};

use crate::error::OutputError;
use std::collections::BTreeSet;
use std::fs;
use std::path::Path;

fn begin(target: &Path) -> Result<ResultDir, OutputError> {
    ResultDir::options("test").begin(target)
}

fn names(dir: &Path) -> Vec<String> {
    let mut n: Vec<_> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    n.sort();
    n
}

#[test]
fn a_result_replaces_the_old_one_whole_and_a_failed_one_leaves_it() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out");
    let r = begin(&target).unwrap();
    r.write("a.txt", b"first").unwrap();
    r.commit().unwrap();
    assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"first");
    {
        let r = begin(&target).unwrap();
        r.write("b.txt", b"partial").unwrap();
        // Dropped without commit: a failure midway.
    }
    assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"first");
    assert!(!target.join("b.txt").exists());
    let r = begin(&target).unwrap();
    r.write("b.txt", b"second").unwrap();
    r.commit().unwrap();
    assert!(
        !target.join("a.txt").exists(),
        "the old result is gone whole"
    );
    assert_eq!(fs::read(target.join("b.txt")).unwrap(), b"second");
    assert_eq!(names(tmp.path()), [".out.lock", "out"]);
}

#[test]
fn a_second_writer_and_a_file_are_refused_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out");
    let first = begin(&target).unwrap();
    assert!(matches!(begin(&target), Err(OutputError::Busy { .. })));
    drop(first);
    assert!(begin(&target).is_ok(), "free again once dropped");
    let file = tmp.path().join("file");
    fs::write(&file, b"x").unwrap();
    for bad in [file.clone(), file.join("sub"), file.join("sub/deeper")] {
        let e = begin(&bad).unwrap_err();
        assert!(matches!(e, OutputError::Refused { .. }), "{e}");
        assert!(e.to_string().contains("is a file"), "{e}");
    }
    for bad in ["/", ".", "..", "a/..", ""] {
        let e = begin(Path::new(bad)).unwrap_err();
        assert!(matches!(e, OutputError::Refused { .. }), "{bad}: {e}");
    }
}

#[test]
fn the_marker_lists_what_was_written_and_only_that_may_be_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out");
    let r = begin(&target).unwrap();
    r.write("a.txt", b"1").unwrap();
    r.write("sub/deep/b.txt", b"2").unwrap();
    r.commit().unwrap();
    let m: Marker =
        serde_json::from_str(&fs::read_to_string(target.join(MARKER)).unwrap()).unwrap();
    let expected: BTreeSet<String> = ["a.txt", "sub/", "sub/deep/", "sub/deep/b.txt"]
        .map(String::from)
        .into();
    assert_eq!((m.program.as_str(), m.written), ("test", expected));
    // Written by wmr: replaced.
    begin(&target).unwrap().commit().unwrap();
    assert_eq!(names(&target), [MARKER]);
    // A file of the user's anywhere in it: refused, naming it; nothing changes.
    let r = begin(&target).unwrap();
    r.write("sub/x.txt", b"1").unwrap();
    r.commit().unwrap();
    fs::write(target.join("sub/thesis.tex"), b"mine").unwrap();
    let e = begin(&target).unwrap_err();
    assert!(matches!(e, OutputError::Refused { .. }), "{e}");
    let e = e.to_string();
    assert!(
        e.contains("`sub/thesis.tex`") && e.contains("--force"),
        "{e}"
    );
    assert_eq!(fs::read(target.join("sub/thesis.tex")).unwrap(), b"mine");
    assert_eq!(
        names(tmp.path()),
        [".out.lock", "out"],
        "a refusal creates nothing"
    );
    // A folder without a marker, a forged marker.
    let plain = tmp.path().join("plain");
    fs::create_dir_all(plain.join("d")).unwrap();
    let e = begin(&plain).unwrap_err().to_string();
    assert!(e.contains("`d/`"), "{e}");
    fs::write(plain.join(MARKER), b"{\"program\": 1}").unwrap();
    let e = begin(&plain).unwrap_err().to_string();
    assert!(e.contains(MARKER) && e.contains("`d/`"), "{e}");
    // Forced: replaced whole.
    let r = ResultDir::options("test")
        .force(true)
        .begin(&target)
        .unwrap();
    r.commit().unwrap();
    assert_eq!(names(&target), [MARKER]);
    // An empty folder is taken.
    let empty = tmp.path().join("empty");
    fs::create_dir(&empty).unwrap();
    begin(&empty).unwrap().commit().unwrap();
}

#[test]
fn inputs_are_never_replaced_even_forced() {
    let tmp = tempfile::tempdir().unwrap();
    let proj = tmp.path().join("proj");
    fs::create_dir_all(proj.join("sh1")).unwrap();
    fs::write(proj.join("s.toml"), b"x").unwrap();
    let cases = [
        (proj.clone(), proj.join("s.toml"), "it holds"),
        (tmp.path().to_path_buf(), proj.join("sh1"), "it holds"),
        (proj.join("sh1"), proj.join("sh1"), "it holds"),
        (proj.join("sh1/out"), proj.join("sh1"), "it is inside"),
        (proj.join("sh1/../sh1"), proj.join("sh1"), "it holds"),
    ];
    for (out, input, says) in cases {
        for force in [false, true] {
            let e = ResultDir::options("test")
                .inputs([&input])
                .force(force)
                .begin(&out)
                .unwrap_err();
            assert!(matches!(e, OutputError::Refused { .. }), "{e}");
            assert!(e.to_string().contains(says), "{}: {e}", out.display());
        }
    }
    assert_eq!(names(&proj), ["s.toml", "sh1"]);
    assert_eq!(names(&proj.join("sh1")), Vec::<String>::new());
}

#[test]
fn a_lock_that_is_not_a_regular_file_is_refused_without_blocking() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("u");
    let elsewhere = tmp.path().join("elsewhere");
    std::os::unix::fs::symlink(&elsewhere, tmp.path().join(".u.lock")).unwrap();
    let e = begin(&target).unwrap_err().to_string();
    assert!(
        e.contains(".u.lock") && e.contains("a symlink") && e.contains("remove it"),
        "{e}"
    );
    assert!(
        fs::symlink_metadata(&elsewhere).is_err(),
        "wrote through the symlink"
    );
    fs::remove_file(tmp.path().join(".u.lock")).unwrap();
    let fifo = std::ffi::CString::new(
        tmp.path()
            .join(".u.lock")
            .into_os_string()
            .into_encoded_bytes(),
    )
    .unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o600) }, 0);
    let e = begin(&target).unwrap_err().to_string();
    assert!(e.contains("a FIFO"), "{e}");
    fs::remove_file(tmp.path().join(".u.lock")).unwrap();
    fs::create_dir(tmp.path().join(".u.lock")).unwrap();
    let e = begin(&target).unwrap_err().to_string();
    assert!(e.contains("a folder"), "{e}");
}

#[test]
fn leftovers_of_any_type_and_depth_are_removed() {
    // In memory where there is a tmpfs: a deep tree is slow to remove from a disk.
    let shm = Path::new("/dev/shm");
    let tmp = if shm.is_dir() {
        tempfile::tempdir_in(shm)
    } else {
        tempfile::tempdir()
    }
    .unwrap();
    let target = tmp.path().join("u");
    let outside = tmp.path().join("outside");
    fs::create_dir(&outside).unwrap();
    fs::write(outside.join("keep"), b"k").unwrap();
    fs::write(tmp.path().join(".u.staging"), b"file").unwrap();
    std::os::unix::fs::symlink(&outside, tmp.path().join(".u.old")).unwrap();
    // A 5000-deep tree (more levels than open files allowed), built with short paths.
    let deep = tmp.path().join(".u.staging-deadbeef0000");
    fs::create_dir(&deep).unwrap();
    for _ in 0..5000 {
        fs::create_dir(tmp.path().join("n")).unwrap();
        fs::rename(&deep, tmp.path().join("n/a")).unwrap();
        fs::rename(tmp.path().join("n"), &deep).unwrap();
    }
    std::os::unix::fs::symlink(&outside, deep.join("a/a/link")).unwrap();
    let r = begin(&target).unwrap();
    r.write("x", b"1").unwrap();
    r.commit().unwrap();
    // Another target's hidden names that share the prefix are not leftovers of this one.
    let other = [".u.staging-x.lock", ".u.staging-deadbeef00001"];
    for n in other {
        fs::write(tmp.path().join(n), b"").unwrap();
    }
    begin(&target).unwrap().commit().unwrap();
    // The fixed names of earlier versions are nobody's leftovers now: left as they were.
    let mut expected = vec![".u.lock", ".u.old", ".u.staging", "outside", "u"];
    expected.extend(other);
    expected.sort();
    assert_eq!(names(tmp.path()), expected);
    assert_eq!(names(&outside), ["keep"], "a symlink was followed");
}

#[test]
fn files_that_come_into_the_folder_while_it_is_written_are_not_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let target = tmp.path().join("out");
    // Into an older result, after `begin` checked it.
    let r = begin(&target).unwrap();
    r.write("a", b"1").unwrap();
    r.commit().unwrap();
    let r = begin(&target).unwrap();
    r.write("a", b"2").unwrap();
    fs::write(target.join("notes.txt"), b"mine").unwrap();
    let e = r.commit().unwrap_err();
    assert!(matches!(e, OutputError::Refused { .. }), "{e}");
    assert!(e.to_string().contains("`notes.txt`"), "{e}");
    assert_eq!(fs::read(target.join("notes.txt")).unwrap(), b"mine");
    assert_eq!(
        fs::read(target.join("a")).unwrap(),
        b"1",
        "the older result stays"
    );
    // Into a folder made after `begin`, where there was none.
    let fresh = tmp.path().join("fresh");
    let r = begin(&fresh).unwrap();
    r.write("a", b"1").unwrap();
    fs::create_dir(&fresh).unwrap();
    fs::write(fresh.join("paper.tex"), b"draft").unwrap();
    assert!(r.commit().is_err());
    assert_eq!(names(&fresh), ["paper.tex"]);
    // Forced, the folder is replaced as the user asked.
    let r = ResultDir::options("test")
        .force(true)
        .begin(&fresh)
        .unwrap();
    r.write("a", b"1").unwrap();
    r.commit().unwrap();
    assert!(!fresh.join("paper.tex").exists());
    let staging = names(tmp.path())
        .into_iter()
        .filter(|n| n.contains("staging"))
        .count();
    assert_eq!(staging, 0, "no staging folder is left behind");
}

#[test]
fn staged_names_stay_inside_the_folder() {
    let tmp = tempfile::tempdir().unwrap();
    let r = begin(&tmp.path().join("out")).unwrap();
    for bad in ["../x", "a/../../x", "/abs", "", "a//b", ".", MARKER] {
        assert!(r.write(bad, b"1").is_err(), "{bad}");
    }
    r.write("f", b"1").unwrap();
    assert!(r.write("f", b"2").is_err(), "a file is written once");
    assert_eq!(r.read("f").unwrap(), "1");
    assert_eq!(r.files(), ["f"]);
    assert_eq!(
        names(tmp.path()).len(),
        2,
        "the lock and the staging folder only"
    );
}

#[test]
fn a_staging_folder_swapped_for_a_symlink_redirects_nothing() {
    use std::os::unix::fs::PermissionsExt;
    let tmp = tempfile::tempdir().unwrap();
    let (target, elsewhere) = (tmp.path().join("out"), tmp.path().join("elsewhere"));
    fs::create_dir(&elsewhere).unwrap();
    let r = begin(&target).unwrap();
    let staging = names(tmp.path())
        .into_iter()
        .find(|n| n.starts_with(".out.staging-") && n.len() == ".out.staging-".len() + 12)
        .expect("a staging folder with a random name");
    let at = tmp.path().join(&staging);
    assert_eq!(
        fs::metadata(&at).unwrap().permissions().mode() & 0o777,
        0o700
    );
    fs::rename(&at, tmp.path().join("moved")).unwrap();
    std::os::unix::fs::symlink(&elsewhere, &at).unwrap();
    r.write("a.txt", b"1").unwrap();
    r.write("sub/b.txt", b"2").unwrap();
    assert!(names(&elsewhere).is_empty(), "a write followed the symlink");
    assert_eq!(fs::read(tmp.path().join("moved/sub/b.txt")).unwrap(), b"2");
    let e = r.commit().unwrap_err().to_string();
    assert!(e.contains("moved or replaced"), "{e}");
    assert!(!target.exists() && names(&elsewhere).is_empty());
}
