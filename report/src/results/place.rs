//! Where an output folder may be: the checks on the path given as `--out` that no `--force`
//! lifts. It must name a folder (not `/`, `.`, `..`, a file or a path under a file), and may
//! be neither the current folder nor one holding it, nor the user's home or one holding it,
//! nor a folder holding one of the program's inputs or inside an input folder. Paths are
//! compared canonicalized, so `../cwd`, `$PWD` or a symlink to the home folder are caught.

use crate::error::OutputError;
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

fn refused(target: &Path, why: impl Into<String>) -> OutputError {
    OutputError::Refused {
        path: target.to_path_buf(),
        why: why.into(),
    }
}

/// The canonical form of `path`, which need not exist: its longest existing ancestor
/// canonicalized (symlinks resolved), then the rest. Refused when an existing ancestor is
/// not a folder, or the rest goes up (`..`) through a folder that does not exist.
fn canonical(target: &Path, path: &Path) -> Result<PathBuf, OutputError> {
    let mut rest = Vec::new();
    let mut base = path;
    let found = loop {
        match std::fs::canonicalize(base) {
            Ok(c) => break c,
            Err(e) if e.kind() == io::ErrorKind::NotFound => {}
            Err(e) if e.raw_os_error() == Some(libc::ENOTDIR) => {}
            Err(e) => return Err(OutputError::io(base)(e)),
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
pub fn check(target: &Path, inputs: &[PathBuf]) -> Result<Place, OutputError> {
    if target.file_name().is_none() || target.as_os_str().is_empty() {
        return Err(refused(
            target,
            "an output folder needs a name (not `.`, `..` or `/`); choose another --out",
        ));
    }
    let cwd = std::env::current_dir().map_err(OutputError::io("the current folder"))?;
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
    // `$HOME` and the home folder the password database gives (which an unset or edited
    // `$HOME` does not hide).
    let homes = [std::env::var_os("HOME").map(PathBuf::from), account_home()];
    for home in homes
        .into_iter()
        .flatten()
        .filter_map(|h| std::fs::canonicalize(h).ok())
    {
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

/// The home folder of the account running the program, from the password database.
fn account_home() -> Option<PathBuf> {
    use std::os::unix::ffi::OsStrExt;
    let mut record: libc::passwd = unsafe { std::mem::zeroed() };
    let mut buffer = vec![0 as libc::c_char; 16 * 1024];
    let mut found: *mut libc::passwd = std::ptr::null_mut();
    // SAFETY: every pointer is valid for the call: `record` and `found` are ours, `buffer`
    // holds `buffer.len()` bytes that `getpwuid_r` may fill; `getuid` cannot fail.
    let r = unsafe {
        libc::getpwuid_r(
            libc::getuid(),
            &mut record,
            buffer.as_mut_ptr(),
            buffer.len(),
            &mut found,
        )
    };
    if r != 0 || found.is_null() || record.pw_dir.is_null() {
        return None;
    }
    // SAFETY: `pw_dir` points into `buffer`, NUL-terminated by `getpwuid_r`.
    let dir = unsafe { std::ffi::CStr::from_ptr(record.pw_dir) };
    Some(PathBuf::from(std::ffi::OsStr::from_bytes(dir.to_bytes())))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_account_home_is_the_password_database_s_whatever_home_says() {
        // An independent reading: `getent passwd UID`, sixth field.
        let uid = unsafe { libc::getuid() }.to_string();
        let out = std::process::Command::new("getent")
            .args(["passwd", &uid])
            .output()
            .unwrap();
        let line = String::from_utf8(out.stdout).unwrap();
        let home = line.trim_end().split(':').nth(5).map(PathBuf::from);
        assert!(home.is_some(), "getent found no account {uid}: {line:?}");
        assert_eq!(account_home(), home);
        // And it is refused as an --out whatever `$HOME` says (it is not read here).
        let home = home.unwrap();
        if let Ok(canonical) = std::fs::canonicalize(&home) {
            let e = check(&canonical, &[]).unwrap_err().to_string();
            assert!(
                e.contains("home folder") || e.contains("current folder"),
                "{e}"
            );
        }
    }
}
