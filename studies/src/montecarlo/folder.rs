//! Shard folders: what `wmr montecarlo ... --shard I/N` writes (its slice of `runs.csv` and
//! the `shard.json` manifest of [`wmr_batch::manifest`]), and reading a set of them back into
//! the whole study for `wmr merge`.

use crate::error::StudyError;
use std::path::{Path, PathBuf};
use wmr_batch::manifest::{self, ShardPart, MANIFEST};
use wmr_batch::{Shard, Study};
use wmr_report::ResultDir;

/// Stages the shard folder of `shard` into `dir`: `runs.csv` of its runs and `shard.json`.
/// `study` must be the shard's part (`run_range` over `shard.range(spec.runs)`).
pub fn write(dir: &ResultDir, shard: Shard, study: &Study) -> Result<(), StudyError> {
    let text = manifest::text(shard, study)?;
    let mut f = dir.create("runs.csv")?;
    study
        .write_csv(&mut f)
        .map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    Ok(dir.write(MANIFEST, text.as_bytes())?)
}

/// Reads the shard folder `dir`; refused, naming it, unless it holds a complete manifest of
/// this format whose part is the shard's.
fn read(dir: &Path) -> Result<ShardPart, StudyError> {
    let label = dir.display().to_string();
    let text = std::fs::read_to_string(dir.join(MANIFEST)).map_err(|e| {
        StudyError::Parts(format!(
            "{label}: not a shard folder: cannot read {MANIFEST} ({e}); give the folders that \
             `wmr montecarlo ... --shard I/N` wrote"
        ))
    })?;
    Ok(manifest::parse(&text, label)?)
}

/// The whole study from the shard folders `dirs` (in any order). Refused, naming the folder
/// and what to do, when a folder is not a complete shard folder, or the shards are not
/// exactly the `N` shards of one study ([`manifest::merge`]).
pub fn merge(dirs: &[PathBuf]) -> Result<Study, StudyError> {
    if dirs.is_empty() {
        return Err(StudyError::Parts(
            "give the shard folders to merge (wmr merge SHARD_DIR... --out DIR)".into(),
        ));
    }
    let shards = dirs
        .iter()
        .map(|d| read(d))
        .collect::<Result<Vec<ShardPart>, _>>()?;
    Ok(manifest::merge(shards)?)
}
