//! Result folders that are either the complete new result or untouched.
//!
//! A program opens its output folder with [`ResultDir::begin`] BEFORE any work: that checks
//! the path can be a folder, takes a lock (a second writer of the same folder is refused at
//! once) and makes an empty staging folder beside the target. Files are written into the
//! staging folder; [`ResultDir::commit`] then swaps it into place in one rename (Linux's
//! `renameat2(RENAME_EXCHANGE)` when an older result exists, a plain rename otherwise), and
//! only then removes the older result. If the program fails, is interrupted or is killed
//! before that, the target is untouched; the next writer removes the leftover staging folder.
//! Files are flushed, not fsynced: a crash of the program leaves no partial result, a power
//! failure may.

use crate::error::StudyError;
use std::fs::{self, File, TryLockError};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// An output folder being written.
#[derive(Debug)]
pub struct ResultDir {
    target: PathBuf,
    staging: PathBuf,
    /// Held (an advisory lock on `.NAME.lock`) until the value is dropped; the kernel releases
    /// it if the process dies.
    _lock: File,
    committed: bool,
}

/// The hidden sibling of `target` with the given role (`lock`, `staging`, `old`).
fn sibling(target: &Path, role: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.{role}"))
}

impl ResultDir {
    /// Prepares to write the folder `target`, creating its parents; refuses a path that is a
    /// file, or a folder another process is writing. Nothing at `target` changes until
    /// [`ResultDir::commit`].
    pub fn begin(target: &Path) -> Result<Self, StudyError> {
        if target.file_name().is_none() {
            return Err(StudyError::io(target)(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "an output folder needs a name (not `.`, `..` or `/`)",
            )));
        }
        if target.exists() && !target.is_dir() {
            return Err(StudyError::io(target)(std::io::Error::new(
                std::io::ErrorKind::AlreadyExists,
                "it is a file, not a folder; choose another --out",
            )));
        }
        let parent = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        fs::create_dir_all(parent).map_err(StudyError::io(parent))?;
        let lock_path = sibling(target, "lock");
        let lock = File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&lock_path)
            .map_err(StudyError::io(&lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                return Err(StudyError::Busy {
                    path: target.to_path_buf(),
                })
            }
            Err(TryLockError::Error(e)) => return Err(StudyError::io(&lock_path)(e)),
        }
        // Holding the lock, any staging or old folder of this target is a leftover.
        let (staging, old) = (sibling(target, "staging"), sibling(target, "old"));
        for leftover in [&staging, &old] {
            if leftover.exists() {
                fs::remove_dir_all(leftover).map_err(StudyError::io(leftover))?;
            }
        }
        fs::create_dir(&staging).map_err(StudyError::io(&staging))?;
        Ok(Self {
            target: target.to_path_buf(),
            staging,
            _lock: lock,
            committed: false,
        })
    }

    /// The folder the result will be in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Where the file `name` (a path relative to the folder) is staged.
    pub fn staged(&self, name: &str) -> PathBuf {
        self.staging.join(name)
    }

    /// A buffered writer of the staged file `name`, creating its subfolders.
    pub fn create(&self, name: &str) -> Result<Staged, StudyError> {
        let path = self.staged(name);
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir).map_err(StudyError::io(dir))?;
        }
        let file = File::create(&path).map_err(StudyError::io(&path))?;
        Ok(Staged {
            writer: BufWriter::with_capacity(1 << 16, file),
            path,
        })
    }

    /// Writes the staged file `name` whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), StudyError> {
        let mut f = self.create(name)?;
        f.write_all(bytes).map_err(StudyError::io(&f.path))?;
        f.finish()
    }

    /// Puts the staged folder in place of the target in one rename and removes the older
    /// result. Returns the target.
    pub fn commit(mut self) -> Result<PathBuf, StudyError> {
        if self.target.exists() {
            exchange(&self.staging, &self.target)?;
            // The staging path now holds the older result.
            fs::remove_dir_all(&self.staging).map_err(StudyError::io(&self.staging))?;
        } else {
            fs::rename(&self.staging, &self.target).map_err(StudyError::io(&self.target))?;
        }
        self.committed = true;
        Ok(self.target.clone())
    }
}

impl Drop for ResultDir {
    /// An uncommitted result leaves nothing behind.
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.staging);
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

    /// The staged file's path (for error messages).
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

/// Swaps two existing folders atomically.
#[cfg(target_os = "linux")]
fn exchange(a: &Path, b: &Path) -> Result<(), StudyError> {
    use std::ffi::CString;
    use std::os::unix::ffi::OsStrExt;
    let c = |p: &Path| {
        CString::new(p.as_os_str().as_bytes()).map_err(|e| {
            StudyError::io(p)(std::io::Error::new(std::io::ErrorKind::InvalidInput, e))
        })
    };
    let (ca, cb) = (c(a)?, c(b)?);
    // SAFETY: both are valid NUL-terminated paths that live across the call; renameat2 only
    // reads them.
    let r = unsafe {
        libc::renameat2(
            libc::AT_FDCWD,
            ca.as_ptr(),
            libc::AT_FDCWD,
            cb.as_ptr(),
            libc::RENAME_EXCHANGE,
        )
    };
    if r == 0 {
        Ok(())
    } else {
        Err(StudyError::io(b)(std::io::Error::last_os_error()))
    }
}

/// Swaps two existing folders: two renames (a crash between them leaves the older result
/// under its hidden `.old` name, where the next writer removes it).
#[cfg(not(target_os = "linux"))]
fn exchange(a: &Path, b: &Path) -> Result<(), StudyError> {
    let old = sibling(b, "old");
    fs::rename(b, &old).map_err(StudyError::io(b))?;
    fs::rename(a, b).map_err(StudyError::io(b))?;
    fs::rename(&old, a).map_err(StudyError::io(a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_result_replaces_the_old_one_whole_and_a_failed_one_leaves_it() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        let r = ResultDir::begin(&target).unwrap();
        r.write("a.txt", b"first").unwrap();
        r.commit().unwrap();
        assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"first");
        {
            let r = ResultDir::begin(&target).unwrap();
            r.write("b.txt", b"partial").unwrap();
            // Dropped without commit: a failure midway.
        }
        assert_eq!(fs::read(target.join("a.txt")).unwrap(), b"first");
        assert!(!target.join("b.txt").exists());
        let r = ResultDir::begin(&target).unwrap();
        r.write("b.txt", b"second").unwrap();
        r.commit().unwrap();
        assert!(
            !target.join("a.txt").exists(),
            "the old result is gone whole"
        );
        assert_eq!(fs::read(target.join("b.txt")).unwrap(), b"second");
        let names: Vec<_> = fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().into_string().unwrap())
            .collect();
        assert!(
            !names
                .iter()
                .any(|n| n.contains("staging") || n.contains("old")),
            "{names:?}"
        );
    }

    #[test]
    fn a_second_writer_and_a_file_are_refused_before_any_work() {
        let tmp = tempfile::tempdir().unwrap();
        let target = tmp.path().join("out");
        let first = ResultDir::begin(&target).unwrap();
        assert!(matches!(
            ResultDir::begin(&target),
            Err(StudyError::Busy { .. })
        ));
        drop(first);
        assert!(ResultDir::begin(&target).is_ok(), "free again once dropped");
        let file = tmp.path().join("file");
        fs::write(&file, b"x").unwrap();
        let e = ResultDir::begin(&file).unwrap_err().to_string();
        assert!(e.contains("is a file"), "{e}");
        let e = ResultDir::begin(&file.join("sub")).unwrap_err().to_string();
        assert!(e.contains("cannot write"), "{e}");
    }
}
