//! Result folders that are either the complete new result or untouched, and that replace
//! only what wmr wrote.
//!
//! A program opens its output folder with [`ResultDir::options`]`(program)...begin(target)`
//! BEFORE any work. That refuses (exit 2, [`StudyError::Refused`]) a target that is not a
//! folder's name, the current folder or one holding it, the home folder or one holding it,
//! a folder holding one of the program's [inputs](Options::inputs) or inside an input folder
//! (canonical paths compared), and, unless [forced](Options::force), an existing folder that
//! is neither empty nor a result wmr wrote: one whose marker `.wmr-result.json` ([`MARKER`]:
//! the program, its version, every file and subfolder it wrote) lists everything in it (the
//! check enters only the subfolders the marker lists). Then it takes a lock on `.NAME.lock`
//! beside the target (opened without following a symlink and without blocking; anything but
//! a regular file there is refused; a second writer of the same folder is refused at once),
//! removes the leftovers of dead writers (`.NAME.staging-` + 12 letters or digits, of any
//! type; and, off Linux, `.NAME.old`), and makes an empty staging folder
//! `.NAME.staging-XXXXXXXXXXXX` (a fresh random name, mode 0700). The fixed names earlier
//! versions used (`.NAME.staging`, `.NAME.old`) are left alone: nothing uses them now, so
//! they block nothing, and a folder of the user's by that name is not deleted.
//!
//! Files are written into the staging folder through its handle (`openat`): each file is
//! created new (`O_EXCL`) and nothing is opened through a symlink, so a path swapped by
//! someone else cannot redirect a write. [`ResultDir::commit`] writes the marker, then swaps
//! the staging folder into place in one rename relative to the parent's handle (Linux's
//! `renameat2(RENAME_EXCHANGE)` when an older result exists, a plain rename otherwise), and
//! only then removes the older result (never following a symlink, one folder open at a time,
//! so a tree of any depth goes). Just before the swap, and again on the older folder just
//! after it, the ownership check runs once more under the lock: a file put into the folder
//! while the result was written (or a folder made meanwhile) is not replaced unless forced;
//! the older folder is swapped back and the commit refused. If the program fails, is interrupted or is killed before
//! that, the target is untouched; the next writer removes the leftover staging folder. The
//! handle-based code is Unix-only (Linux for the exchange; elsewhere three renames). Files
//! are flushed, not fsynced: a crash of the program leaves no partial result, a power
//! failure may.

mod dir;
mod marker;
mod place;

pub use marker::MARKER;

use crate::error::StudyError;
use dir::{Dir, Kind};
use marker::{Marker, NAMED};
use std::collections::BTreeSet;
use std::ffi::{OsStr, OsString};
use std::fs::{File, TryLockError};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// How a program opens its output folder: its name (for the marker), what it reads (never
/// replaced) and whether it may replace a folder holding files wmr did not write.
#[derive(Debug)]
pub struct Options {
    program: String,
    inputs: Vec<PathBuf>,
    force: bool,
}

impl Options {
    /// Files or folders the program reads (a scenario file, shard folders): the output may
    /// neither hold one nor be inside one, even when forced.
    pub fn inputs<P: AsRef<Path>>(mut self, inputs: impl IntoIterator<Item = P>) -> Self {
        self.inputs
            .extend(inputs.into_iter().map(|p| p.as_ref().to_path_buf()));
        self
    }

    /// Replace an existing folder even when it holds files wmr did not write (`--force`).
    pub fn force(mut self, force: bool) -> Self {
        self.force = force;
        self
    }

    /// Prepares to write the folder `target`, creating its parents; refuses what the module
    /// documentation lists. Nothing at `target` changes until [`ResultDir::commit`].
    pub fn begin(self, target: &Path) -> Result<ResultDir, StudyError> {
        let place = place::check(target, &self.inputs)?;
        let refused = |why: String| StudyError::Refused {
            path: target.to_path_buf(),
            why,
        };
        if place.parent.is_dir() {
            let parent = Dir::open(&place.parent).map_err(StudyError::io(&place.parent))?;
            match parent.kind(&place.name).map_err(StudyError::io(target))? {
                None => {}
                Some(Kind::Folder) if self.force => {}
                Some(Kind::Folder) => {
                    let folder = parent.sub(&place.name).map_err(StudyError::io(target))?;
                    let found = marker::foreign(&folder).map_err(StudyError::io(target))?;
                    if !found.is_empty() {
                        return Err(refused(foreign_message(&found)));
                    }
                }
                Some(other) => {
                    return Err(refused(format!(
                        "it is {}, not a folder; choose another --out",
                        other.words()
                    )))
                }
            }
        }
        std::fs::create_dir_all(&place.parent).map_err(StudyError::io(&place.parent))?;
        let parent = Dir::open(&place.parent).map_err(StudyError::io(&place.parent))?;
        let hidden = |role: &str| {
            let mut n = OsString::from(".");
            n.push(&place.name);
            n.push(".");
            n.push(role);
            n
        };
        let lock = take_lock(&parent, &hidden("lock"), target, &place.parent)?;
        // Holding the lock, any staging or old entry of this target is a leftover.
        let staging_prefix = hidden("staging-");
        for (name, _) in parent.entries().map_err(StudyError::io(&place.parent))? {
            // `.NAME.staging-` and exactly the random part (not another target's hidden names).
            let random = name
                .as_encoded_bytes()
                .strip_prefix(staging_prefix.as_encoded_bytes())
                .is_some_and(|r| r.len() == RANDOM && r.iter().all(u8::is_ascii_alphanumeric));
            // The fixed names of earlier versions (`.NAME.staging`, and on Linux `.NAME.old`)
            // are left alone: nothing uses them any more, so they block nothing, and a user's
            // folder of that name is not ours to delete. Elsewhere the exchange's three
            // renames pass through `.NAME.old`, so one left there is this code's.
            let old = cfg!(not(target_os = "linux")) && name == hidden("old");
            if random || old {
                parent.remove(&name).map_err(|e| {
                    refused(format!(
                        "cannot remove {}, left by an earlier run ({e}); remove it by hand",
                        place.parent.join(&name).display()
                    ))
                })?;
            }
        }
        let (staging_name, staging) = make_staging(&parent, &staging_prefix, &place.parent)?;
        Ok(ResultDir {
            target: target.to_path_buf(),
            program: self.program,
            parent,
            name: place.name,
            staging_name,
            staging,
            written: Mutex::new(BTreeSet::new()),
            force: self.force,
            _lock: lock,
            committed: false,
        })
    }
}

/// The refusal of a folder holding `found` (entries wmr did not write).
fn foreign_message(found: &[String]) -> String {
    let mut names: Vec<String> = found.iter().take(NAMED).map(|n| format!("`{n}`")).collect();
    if found.len() > NAMED {
        names.push("more".into());
    }
    format!(
        "it holds files wmr did not write ({}), which would be deleted; choose a new --out, \
         or remove them, or pass --force to replace the folder anyway",
        names.join(", ")
    )
}

/// Opens and locks the lock file `name` of the folder `parent`: refused (naming it) unless
/// it is a regular file; [`StudyError::Busy`] if another writer holds it.
fn take_lock(parent: &Dir, name: &OsStr, target: &Path, at: &Path) -> Result<File, StudyError> {
    let path = at.join(name);
    let refused = |what: &str| StudyError::Refused {
        path: target.to_path_buf(),
        why: format!(
            "its lock {} is {what}, not a regular file; remove it and run again",
            path.display()
        ),
    };
    let lock = match parent.lock_file(name) {
        Ok(f) => f,
        Err(e) if e.raw_os_error() == Some(libc::ELOOP) => return Err(refused("a symlink")),
        Err(e) => match parent.kind(name) {
            Ok(Some(k @ Kind::Other(_))) | Ok(Some(k @ Kind::Folder)) => {
                return Err(refused(k.words()))
            }
            _ => return Err(StudyError::io(&path)(e)),
        },
    };
    match dir::kind_of(&lock).map_err(StudyError::io(&path))? {
        Kind::File => {}
        k => return Err(refused(k.words())),
    }
    match lock.try_lock() {
        Ok(()) => Ok(lock),
        Err(TryLockError::WouldBlock) => Err(StudyError::Busy {
            path: target.to_path_buf(),
        }),
        Err(TryLockError::Error(e)) => Err(StudyError::io(&path)(e)),
    }
}

/// How many random letters and digits a staging folder's name ends with.
const RANDOM: usize = 12;

/// Makes the staging folder `PREFIX` + [`RANDOM`] random characters in `parent` (mode 0700,
/// a new name on a clash) and opens it.
fn make_staging(parent: &Dir, prefix: &OsStr, at: &Path) -> Result<(OsString, Dir), StudyError> {
    for _ in 0..64 {
        let mut name = prefix.to_os_string();
        name.push(dir::random_name(RANDOM).map_err(StudyError::io(at))?);
        match parent.mkdir(&name, 0o700) {
            Ok(()) => {
                let d = parent.sub(&name).map_err(StudyError::io(at.join(&name)))?;
                return Ok((name, d));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(StudyError::io(at.join(&name))(e)),
        }
    }
    Err(StudyError::io(at)(std::io::Error::other(
        "no free name for a staging folder after 64 tries",
    )))
}

/// An output folder being written.
#[derive(Debug)]
pub struct ResultDir {
    /// The folder as the user named it (for messages).
    target: PathBuf,
    program: String,
    /// The canonical parent folder, and the target's name there.
    parent: Dir,
    name: OsString,
    staging_name: OsString,
    staging: Dir,
    /// Every file and subfolder (`a/`) staged, for the marker.
    written: Mutex<BTreeSet<String>>,
    /// Whether the older folder may hold files wmr did not write (`--force`).
    force: bool,
    /// Held (an advisory lock on `.NAME.lock`) until the value is dropped; the kernel releases
    /// it if the process dies.
    _lock: File,
    committed: bool,
}

impl ResultDir {
    /// How the program `program` (named in the marker: `wmr run`, `paper`, ...) opens its
    /// output folder: no inputs, not forced, until said otherwise.
    pub fn options(program: &str) -> Options {
        Options {
            program: program.to_string(),
            inputs: Vec::new(),
            force: false,
        }
    }

    /// The folder the result will be in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The components of the relative path `name`, checked: no empty part, `.` or `..`.
    fn parts<'a>(&self, name: &'a str) -> Result<Vec<&'a str>, StudyError> {
        let parts: Vec<&str> = name.split('/').collect();
        if parts
            .iter()
            .any(|p| p.is_empty() || *p == "." || *p == "..")
            || name == MARKER
        {
            return Err(StudyError::io(self.target.join(name))(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "not a plain relative file name",
            )));
        }
        Ok(parts)
    }

    /// The staged subfolder `parts` (made if `make`), opened through the staging handle.
    fn folder(&self, parts: &[&str], make: bool) -> Result<Option<Dir>, StudyError> {
        let mut here: Option<Dir> = None;
        for (i, p) in parts.iter().enumerate() {
            let path = parts[..=i].join("/");
            let at = here.as_ref().unwrap_or(&self.staging);
            if make {
                match at.mkdir(OsStr::new(p), 0o777) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                    Err(e) => return Err(StudyError::io(self.target.join(&path))(e)),
                }
                self.record(format!("{path}/"));
            }
            here = Some(
                at.sub(OsStr::new(p))
                    .map_err(StudyError::io(self.target.join(&path)))?,
            );
        }
        Ok(here)
    }

    fn record(&self, entry: String) {
        self.written
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(entry);
    }

    /// A buffered writer of the new staged file `name` (a relative path, `/` between
    /// folders), creating its subfolders.
    pub fn create(&self, name: &str) -> Result<Staged, StudyError> {
        let parts = self.parts(name)?;
        let (file, folders) = parts.split_last().expect("split gives one part at least");
        let sub = self.folder(folders, true)?;
        let path = self.target.join(name);
        let handle = sub
            .as_ref()
            .unwrap_or(&self.staging)
            .create(OsStr::new(file))
            .map_err(StudyError::io(&path))?;
        self.record(name.to_string());
        Ok(Staged {
            writer: BufWriter::with_capacity(1 << 16, handle),
            path,
        })
    }

    /// Writes the staged file `name` whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), StudyError> {
        let mut f = self.create(name)?;
        f.write_all(bytes).map_err(StudyError::io(&f.path))?;
        f.finish()
    }

    /// Reads back the staged file `name` (to inline a figure in a report, say).
    pub fn read(&self, name: &str) -> Result<String, StudyError> {
        let parts = self.parts(name)?;
        let (file, folders) = parts.split_last().expect("split gives one part at least");
        let path = self.target.join(name);
        let sub = self.folder(folders, false)?;
        let mut text = String::new();
        sub.as_ref()
            .unwrap_or(&self.staging)
            .read(OsStr::new(file))
            .and_then(|mut f| f.read_to_string(&mut text))
            .map_err(|source| StudyError::Io { path, source })?;
        Ok(text)
    }

    /// The files staged so far (relative paths), in order.
    pub fn files(&self) -> Vec<String> {
        let written = self.written.lock().unwrap_or_else(|e| e.into_inner());
        written
            .iter()
            .filter(|n| !n.ends_with('/'))
            .cloned()
            .collect()
    }

    /// Writes the marker, puts the staged folder in place of the target in one rename and
    /// removes the older result. Returns the target.
    pub fn commit(mut self) -> Result<PathBuf, StudyError> {
        let io = StudyError::io(&self.target);
        let marker = Marker {
            program: self.program.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            written: std::mem::take(&mut *self.written.lock().unwrap_or_else(|e| e.into_inner())),
        };
        let mut f = self
            .staging
            .create(OsStr::new(MARKER))
            .map_err(StudyError::io(self.target.join(MARKER)))?;
        f.write_all(marker.json().as_bytes())
            .map_err(StudyError::io(self.target.join(MARKER)))?;
        drop(f);
        self.staging
            .chmod(0o777 & !dir::umask())
            .map_err(StudyError::io(&self.target))?;
        // The staging name must still be the folder written through the handle.
        let same = self
            .parent
            .sub(&self.staging_name)
            .and_then(|d| d.id())
            .ok()
            == self.staging.id().ok();
        if !same {
            return Err(StudyError::io(&self.target)(std::io::Error::other(
                "the staging folder was moved or replaced while the result was written; \
                 nothing was replaced",
            )));
        }
        match self
            .parent
            .kind(&self.name)
            .map_err(StudyError::io(&self.target))?
        {
            Some(Kind::Folder) => {
                // Under the lock, again: files put into the folder since `begin` (or into a
                // folder made meanwhile) are not replaced unless forced.
                self.refuse_foreign(&self.name)?;
                self.parent
                    .exchange(&self.staging_name, &self.name)
                    .map_err(io)?;
                // The staging name now holds the older result. A file that slipped in between
                // the check and the swap puts the older folder back.
                if let Err(e) = self.refuse_foreign(&self.staging_name) {
                    self.parent
                        .exchange(&self.staging_name, &self.name)
                        .map_err(StudyError::io(&self.target))?;
                    return Err(e);
                }
                self.committed = true;
                self.parent
                    .remove(&self.staging_name)
                    .map_err(StudyError::io(&self.target))?;
            }
            None => {
                self.parent
                    .rename(&self.staging_name, &self.name)
                    .map_err(io)?;
                self.committed = true;
            }
            Some(other) => {
                return Err(StudyError::Refused {
                    path: self.target.clone(),
                    why: format!(
                        "it became {} while the result was written; nothing was replaced",
                        other.words()
                    ),
                })
            }
        }
        Ok(self.target.clone())
    }
}

impl ResultDir {
    /// Refuses, unless forced, when the folder `name` of the parent holds entries its marker
    /// does not list (the older result about to be replaced).
    fn refuse_foreign(&self, name: &OsStr) -> Result<(), StudyError> {
        if self.force {
            return Ok(());
        }
        let io = StudyError::io(&self.target);
        let folder = self
            .parent
            .sub(name)
            .map_err(StudyError::io(&self.target))?;
        let found = marker::foreign(&folder).map_err(io)?;
        if found.is_empty() {
            return Ok(());
        }
        Err(StudyError::Refused {
            path: self.target.clone(),
            why: format!(
                "{} (they came while the result was being written; nothing was replaced)",
                foreign_message(&found)
            ),
        })
    }
}

impl Drop for ResultDir {
    /// An uncommitted result leaves nothing behind.
    fn drop(&mut self) {
        if !self.committed {
            let _ = self.parent.remove(&self.staging_name);
        }
    }
}

/// A staged file being written; [`Staged::finish`] flushes it and reports any error.
pub struct Staged {
    writer: BufWriter<File>,
    path: PathBuf,
}

impl Staged {
    /// Flushes the file; a full disk is reported here at the latest.
    pub fn finish(mut self) -> Result<(), StudyError> {
        self.writer.flush().map_err(StudyError::io(&self.path))
    }

    /// The file's path in the target (for error messages).
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Write for Staged {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.writer.write(buf)
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        self.writer.write_all(buf)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.writer.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    fn begin(target: &Path) -> Result<ResultDir, StudyError> {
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
        assert!(matches!(begin(&target), Err(StudyError::Busy { .. })));
        drop(first);
        assert!(begin(&target).is_ok(), "free again once dropped");
        let file = tmp.path().join("file");
        fs::write(&file, b"x").unwrap();
        for bad in [file.clone(), file.join("sub"), file.join("sub/deeper")] {
            let e = begin(&bad).unwrap_err();
            assert!(matches!(e, StudyError::Refused { .. }), "{e}");
            assert!(e.to_string().contains("is a file"), "{e}");
        }
        for bad in ["/", ".", "..", "a/..", ""] {
            let e = begin(Path::new(bad)).unwrap_err();
            assert!(matches!(e, StudyError::Refused { .. }), "{bad}: {e}");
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
        assert!(matches!(e, StudyError::Refused { .. }), "{e}");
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
                assert!(matches!(e, StudyError::Refused { .. }), "{e}");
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
        assert!(matches!(e, StudyError::Refused { .. }), "{e}");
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
}
