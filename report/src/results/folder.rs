//! An output folder being written ([`ResultDir`]) and its staged files ([`Staged`]): files
//! created through the staging folder's handle, the marker, and the commit that swaps the
//! staging folder into place.

use super::dir::{self, Dir, Kind};
use super::marker::{self, Marker, MARKER};
use crate::error::OutputError;
use std::collections::BTreeSet;
use std::ffi::{OsStr, OsString};
use std::fs::File;
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// An output folder being written.
#[derive(Debug)]
pub struct ResultDir {
    /// The folder as the user named it (for messages).
    pub(super) target: PathBuf,
    pub(super) program: String,
    /// The canonical parent folder, and the target's name there.
    pub(super) parent: Dir,
    pub(super) name: OsString,
    pub(super) staging_name: OsString,
    pub(super) staging: Dir,
    /// Every file and subfolder (`a/`) staged, for the marker.
    pub(super) written: Mutex<BTreeSet<String>>,
    /// Whether the older folder may hold files wmr did not write (`--force`).
    pub(super) force: bool,
    /// Held (an advisory lock on `.NAME.lock`) until the value is dropped; the kernel releases
    /// it if the process dies.
    pub(super) _lock: File,
    pub(super) committed: bool,
}

impl ResultDir {
    /// The folder the result will be in.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// The components of the relative path `name`, checked: no empty part, `.` or `..`.
    fn parts<'a>(&self, name: &'a str) -> Result<Vec<&'a str>, OutputError> {
        let parts: Vec<&str> = name.split('/').collect();
        if parts
            .iter()
            .any(|p| p.is_empty() || *p == "." || *p == "..")
            || name == MARKER
        {
            return Err(OutputError::io(self.target.join(name))(
                std::io::Error::new(
                    std::io::ErrorKind::InvalidInput,
                    "not a plain relative file name",
                ),
            ));
        }
        Ok(parts)
    }

    /// The staged subfolder `parts` (made if `make`), opened through the staging handle.
    fn folder(&self, parts: &[&str], make: bool) -> Result<Option<Dir>, OutputError> {
        let mut here: Option<Dir> = None;
        for (i, p) in parts.iter().enumerate() {
            let path = parts[..=i].join("/");
            let at = here.as_ref().unwrap_or(&self.staging);
            if make {
                match at.mkdir(OsStr::new(p), 0o777) {
                    Ok(()) => {}
                    Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                    Err(e) => return Err(OutputError::io(self.target.join(&path))(e)),
                }
                self.record(format!("{path}/"));
            }
            here = Some(
                at.sub(OsStr::new(p))
                    .map_err(OutputError::io(self.target.join(&path)))?,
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
    pub fn create(&self, name: &str) -> Result<Staged, OutputError> {
        let parts = self.parts(name)?;
        let (file, folders) = parts.split_last().expect("split gives one part at least");
        let sub = self.folder(folders, true)?;
        let path = self.target.join(name);
        let handle = sub
            .as_ref()
            .unwrap_or(&self.staging)
            .create(OsStr::new(file))
            .map_err(OutputError::io(&path))?;
        self.record(name.to_string());
        Ok(Staged {
            writer: BufWriter::with_capacity(1 << 16, handle),
            path,
        })
    }

    /// Writes the staged file `name` whole.
    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<(), OutputError> {
        let mut f = self.create(name)?;
        f.write_all(bytes).map_err(OutputError::io(&f.path))?;
        f.finish()
    }

    /// Reads back the staged file `name` (to inline a figure in a report, say).
    pub fn read(&self, name: &str) -> Result<String, OutputError> {
        let parts = self.parts(name)?;
        let (file, folders) = parts.split_last().expect("split gives one part at least");
        let path = self.target.join(name);
        let sub = self.folder(folders, false)?;
        let mut text = String::new();
        sub.as_ref()
            .unwrap_or(&self.staging)
            .read(OsStr::new(file))
            .and_then(|mut f| f.read_to_string(&mut text))
            .map_err(|source| OutputError::Io { path, source })?;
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
    pub fn commit(mut self) -> Result<PathBuf, OutputError> {
        let io = OutputError::io(&self.target);
        let marker = Marker {
            program: self.program.clone(),
            version: env!("CARGO_PKG_VERSION").to_string(),
            written: std::mem::take(&mut *self.written.lock().unwrap_or_else(|e| e.into_inner())),
        };
        let mut f = self
            .staging
            .create(OsStr::new(MARKER))
            .map_err(OutputError::io(self.target.join(MARKER)))?;
        f.write_all(marker.json().as_bytes())
            .map_err(OutputError::io(self.target.join(MARKER)))?;
        drop(f);
        self.staging
            .chmod(0o777 & !dir::umask())
            .map_err(OutputError::io(&self.target))?;
        // The staging name must still be the folder written through the handle.
        let same = self
            .parent
            .sub(&self.staging_name)
            .and_then(|d| d.id())
            .ok()
            == self.staging.id().ok();
        if !same {
            return Err(OutputError::io(&self.target)(std::io::Error::other(
                "the staging folder was moved or replaced while the result was written; \
                 nothing was replaced",
            )));
        }
        match self
            .parent
            .kind(&self.name)
            .map_err(OutputError::io(&self.target))?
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
                        .map_err(OutputError::io(&self.target))?;
                    return Err(e);
                }
                self.committed = true;
                self.parent
                    .remove(&self.staging_name)
                    .map_err(OutputError::io(&self.target))?;
            }
            None => {
                self.parent
                    .rename(&self.staging_name, &self.name)
                    .map_err(io)?;
                self.committed = true;
            }
            Some(other) => {
                return Err(OutputError::Refused {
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
    fn refuse_foreign(&self, name: &OsStr) -> Result<(), OutputError> {
        if self.force {
            return Ok(());
        }
        let io = OutputError::io(&self.target);
        let folder = self
            .parent
            .sub(name)
            .map_err(OutputError::io(&self.target))?;
        let found = marker::foreign(&folder).map_err(io)?;
        if found.is_empty() {
            return Ok(());
        }
        Err(OutputError::Refused {
            path: self.target.clone(),
            why: format!(
                "{} (they came while the result was being written; nothing was replaced)",
                marker::foreign_message(&found)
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
    pub fn finish(mut self) -> Result<(), OutputError> {
        self.writer.flush().map_err(OutputError::io(&self.path))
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
