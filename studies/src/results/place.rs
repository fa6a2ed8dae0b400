//! Where an output folder may be: the checks on the path given as `--out` that no `--force`
//! lifts. It must name a folder (not `/`, `.`, `..`, a file or a path under a file), and may
//! be neither the current folder nor one holding it, nor the user's home or one holding it,
//! nor a folder holding one of the program's inputs or inside an input folder. Paths are
//! compared canonicalized, so `../cwd`, `$PWD` or a symlink to the home folder are caught.

use crate::error::StudyError;
use std::ffi::OsString;
use std::io;
use std::path::{Component, Path, PathBuf};

/// An output folder's place: its canonical parent folder (which may not exist yet) and its
/// name there.
#[derive(Debug)]
pub struct Place {
    pub parent: PathBuf,
    pub name: OsString,
}

fn refused(target: &Path, why: impl Into<String>) -> StudyError {
    StudyError::Refused {
        path: target.to_path_buf(),
        why: why.into(),
    }
}

/// The canonical form of `path`, which need not exist: its longest existing ancestor
/// canonicalized (symlinks resolved), then the rest. Refused when an existing ancestor is
/// not a folder, or the rest goes up (`..`) through a folder that does not exist.
fn canonical(target: &Path, path: &Path) -> Result<PathBuf, StudyError> {
    let mut rest = Vec::new();
    let mut base = path;
    let found = loop {
        match std::fs::canonicalize(base) {
            Ok(c) => break c,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) if e.raw_os_error() == Some(libc::ENOTDIR) => {}
            Err(e) => return Err(StudyError::io(base)(e)),
        }
        match (base.file_name(), base.parent()) {
            (Some(name), Some(parent)) => {
                rest.push(name.to_os_string());
                base = parent;
            }
            // `..` last, or a root: nothing further up to try.
            _ => {
                return Err(refused(
                    target,
                    format!("{} does not exist; choose another --out", base.display()),
                ))
            }
        }
    };
    if !rest.is_empty() && !found.is_dir() {
        return Err(refused(
            target,
            format!(
                "{} is a file, not a folder; choose another --out",
                base.display()
            ),
        ));
    }
    let mut out = found;
    for name in rest.iter().rev() {
        out.push(name);
    }
    Ok(out)
}

/// Checks `target` as an output folder of a program that reads `inputs` (files or folders);
/// returns its place.
pub fn check(target: &Path, inputs: &[PathBuf]) -> Result<Place, StudyError> {
    if target.file_name().is_none() || target.as_os_str().is_empty() {
        return Err(refused(
            target,
            "an output folder needs a name (not `.`, `..` or `/`); choose another --out",
        ));
    }
    let cwd = std::env::current_dir().map_err(StudyError::io("the current folder"))?;
    let absolute = cwd.join(target);
    // `a/../b` where `a` does not exist: the kernel would refuse it, so do we.
    let parent = absolute.parent().unwrap_or(&absolute);
    if parent.components().any(|c| c == Component::ParentDir) && !parent.exists() {
        return Err(refused(
            target,
            "it goes up (`..`) through a folder that does not exist; choose another --out",
        ));
    }
    let path = canonical(target, &absolute)?;
    if path.exists() && !path.is_dir() {
        return Err(refused(
            target,
            "it is a file, not a folder; choose another --out",
        ));
    }
    let (Some(parent), Some(name)) = (path.parent(), path.file_name()) else {
        return Err(refused(
            target,
            "it is the root folder; choose another --out",
        ));
    };
    let place = Place {
        parent: parent.to_path_buf(),
        name: name.to_os_string(),
    };
    if std::fs::canonicalize(&cwd)
        .unwrap_or(cwd)
        .starts_with(&path)
    {
        return Err(refused(
            target,
            "it is the current folder or holds it, which is never replaced (not even with \
             --force); choose another --out",
        ));
    }
    let home = std::env::var_os("HOME").map(PathBuf::from);
    if let Some(home) = home.and_then(|h| std::fs::canonicalize(h).ok()) {
        if home.starts_with(&path) {
            return Err(refused(
                target,
                "it is your home folder or holds it, which is never replaced (not even with \
                 --force); choose another --out",
            ));
        }
    }
    for input in inputs {
        let Ok(input) = std::fs::canonicalize(input) else {
            continue;
        };
        if input.starts_with(&path) {
            return Err(refused(
                target,
                format!(
                    "it holds {}, an input of this run, which is never replaced (not even \
                     with --force); choose an --out outside it",
                    input.display()
                ),
            ));
        }
        if path.starts_with(&input) {
            return Err(refused(
                target,
                format!(
                    "it is inside {}, an input of this run; choose an --out outside it",
                    input.display()
                ),
            ));
        }
    }
    Ok(place)
}
