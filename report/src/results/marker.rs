//! The marker of a result folder, `.wmr-result.json`: the program and version that wrote the
//! folder and every file and subfolder it wrote. A folder may be replaced without `--force`
//! only when it is empty or holds such a marker and nothing it does not list; [`foreign`]
//! says what else is there.

use super::dir::{Dir, Kind};
use serde::{Deserialize, Serialize};
use std::collections::BTreeSet;
use std::ffi::OsStr;
use std::io::Read;

/// The marker's file name in a result folder.
pub const MARKER: &str = ".wmr-result.json";

/// A marker larger than this is not one wmr wrote.
const MAX_BYTES: u64 = 64 << 20;

/// A listed path deeper than this is not one wmr wrote.
const MAX_DEPTH: usize = 32;

/// How many foreign entries a refusal names.
const NAMED: usize = 5;

/// `.wmr-result.json`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Marker {
    /// The program that wrote the folder (`wmr run`, `paper`, ...).
    pub program: String,
    /// Its version.
    pub version: String,
    /// Every file (`a/b.csv`) and subfolder (`a/`, with a slash) it wrote, the marker aside.
    pub written: BTreeSet<String>,
}

impl Marker {
    /// The marker's text.
    pub fn json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a marker is plain strings") + "\n"
    }

    /// Reads the marker of the folder `dir`; `None` if there is none or it is not a marker
    /// wmr wrote (not a regular file, too large, not its JSON).
    fn read(dir: &Dir) -> Option<Marker> {
        let file = dir.read(OsStr::new(MARKER)).ok()?;
        let mut text = String::new();
        file.take(MAX_BYTES).read_to_string(&mut text).ok()?;
        let m: Marker = serde_json::from_str(&text).ok()?;
        let sane = m.written.iter().all(|p| {
            let body = p.strip_suffix('/').unwrap_or(p);
            body.split('/').count() <= MAX_DEPTH
                && body
                    .split('/')
                    .all(|c| !c.is_empty() && c != "." && c != "..")
        });
        sane.then_some(m)
    }
}

/// Up to [`NAMED`] + 1 entries of the folder `dir` (paths relative to it, folders with a
/// slash) that its marker does not list: every entry when it has no marker. Empty when wmr
/// wrote everything there (or the folder is empty). Only folders the marker lists are
/// entered, so a deep or hostile tree costs no more than the marker's own paths.
pub fn foreign(dir: &Dir) -> std::io::Result<Vec<String>> {
    let marker = Marker::read(dir);
    let has_marker = marker.is_some();
    let written = marker.map(|m| m.written).unwrap_or_default();
    let mut found = Vec::new();
    // Folders to list, as `a/b/` prefixes (opened from `dir` when listed: few handles open).
    let mut pending = vec![String::new()];
    while let Some(prefix) = pending.pop() {
        let mut here = None;
        for c in prefix.split_terminator('/') {
            here = Some(here.as_ref().unwrap_or(dir).sub(OsStr::new(c))?);
        }
        let here = here.as_ref().unwrap_or(dir);
        for (name, kind) in here.entries()? {
            // wmr writes UTF-8 names only: any other name is not one it wrote.
            let Some(utf8) = name.to_str() else {
                found.push(format!("{prefix}{}", name.to_string_lossy()));
                continue;
            };
            let path = format!("{prefix}{utf8}");
            match kind {
                Kind::File if prefix.is_empty() && path == MARKER && has_marker => {}
                Kind::File if written.contains(&path) => {}
                Kind::Folder if written.contains(&format!("{path}/")) => {
                    pending.push(format!("{path}/"));
                }
                Kind::Folder => found.push(format!("{path}/")),
                _ => found.push(path),
            }
            if found.len() > NAMED {
                return Ok(found);
            }
        }
    }
    Ok(found)
}

/// The refusal of a folder holding `found` (entries wmr did not write).
pub fn foreign_message(found: &[String]) -> String {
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
