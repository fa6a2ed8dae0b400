//! How a program opens its output folder ([`Options`]): the checks before any work, the
//! lock beside the target, the removal of dead writers' leftovers, the staging folder.

use super::dir::{self, Dir, Kind};
use super::folder::ResultDir;
use super::{marker, place};
use crate::error::OutputError;
use std::collections::BTreeSet;
use std::ffi::{OsStr, OsString};
use std::fs::{File, TryLockError};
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
    pub fn begin(self, target: &Path) -> Result<ResultDir, OutputError> {
        let place = place::check(target, &self.inputs)?;
        let refused = |why: String| OutputError::Refused {
            path: target.to_path_buf(),
            why,
        };
        if place.parent.is_dir() {
            let parent = Dir::open(&place.parent).map_err(OutputError::io(&place.parent))?;
            match parent.kind(&place.name).map_err(OutputError::io(target))? {
                None => {}
                Some(Kind::Folder) if self.force => {}
                Some(Kind::Folder) => {
                    let folder = parent.sub(&place.name).map_err(OutputError::io(target))?;
                    let found = marker::foreign(&folder).map_err(OutputError::io(target))?;
                    if !found.is_empty() {
                        return Err(refused(marker::foreign_message(&found)));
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
        std::fs::create_dir_all(&place.parent).map_err(OutputError::io(&place.parent))?;
        let parent = Dir::open(&place.parent).map_err(OutputError::io(&place.parent))?;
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
        for (name, _) in parent.entries().map_err(OutputError::io(&place.parent))? {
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
}

/// Opens and locks the lock file `name` of the folder `parent`: refused (naming it) unless
/// it is a regular file; [`OutputError::Busy`] if another writer holds it.
fn take_lock(parent: &Dir, name: &OsStr, target: &Path, at: &Path) -> Result<File, OutputError> {
    let path = at.join(name);
    let refused = |what: &str| OutputError::Refused {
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
            _ => return Err(OutputError::io(&path)(e)),
        },
    };
    match dir::kind_of(&lock).map_err(OutputError::io(&path))? {
        Kind::File => {}
        k => return Err(refused(k.words())),
    }
    match lock.try_lock() {
        Ok(()) => Ok(lock),
        Err(TryLockError::WouldBlock) => Err(OutputError::Busy {
            path: target.to_path_buf(),
        }),
        Err(TryLockError::Error(e)) => Err(OutputError::io(&path)(e)),
    }
}

/// How many random letters and digits a staging folder's name ends with.
const RANDOM: usize = 12;

/// Makes the staging folder `PREFIX` + [`RANDOM`] random characters in `parent` (mode 0700,
/// a new name on a clash) and opens it.
fn make_staging(parent: &Dir, prefix: &OsStr, at: &Path) -> Result<(OsString, Dir), OutputError> {
    for _ in 0..64 {
        let mut name = prefix.to_os_string();
        name.push(dir::random_name(RANDOM).map_err(OutputError::io(at))?);
        match parent.mkdir(&name, 0o700) {
            Ok(()) => {
                let d = parent.sub(&name).map_err(OutputError::io(at.join(&name)))?;
                return Ok((name, d));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(OutputError::io(at.join(&name))(e)),
        }
    }
    Err(OutputError::io(at)(std::io::Error::other(
        "no free name for a staging folder after 64 tries",
    )))
}
