//! Shard folders: what `wmr montecarlo ... --shard I/N` writes (its slice of `runs.csv` and a
//! `shard.json` manifest holding the encoded part), and reading a set of them back into the
//! whole study for `wmr merge`. A set is refused, naming the folder, unless it is exactly the
//! `N` shards of one study.

use super::{Shard, Study};
use crate::error::StudyError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use wmr_core::error::printable;
use wmr_report::ResultDir;

/// The manifest's file name in a shard folder.
pub const MANIFEST: &str = "shard.json";

/// The manifest's format version; a change of its layout changes it.
pub const FORMAT: u32 = 1;

/// `shard.json`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Manifest {
    /// [`FORMAT`].
    format: u32,
    /// The version of the `wmr` that ran the shard.
    wmr: String,
    /// `I/N`.
    shard: String,
    /// The run indices of the shard, `[start, end)`.
    runs: [u64; 2],
    /// The part, as [`Study::encode`] writes it.
    part: serde_json::Value,
}

/// Stages the shard folder of `shard` into `dir`: `runs.csv` of its runs and `shard.json`.
/// `study` must be the shard's part (`run_range` over `shard.range(spec.runs)`).
pub fn write(dir: &ResultDir, shard: Shard, study: &Study) -> Result<(), StudyError> {
    let expected = shard.range(study.spec.runs);
    if study.range != expected {
        return Err(StudyError::Parts(format!(
            "shard {shard} of {} runs is runs {}..{}, not the part of runs {}..{} given",
            study.spec.runs, expected.start, expected.end, study.range.start, study.range.end
        )));
    }
    let mut f = dir.create("runs.csv")?;
    study
        .write_csv(&mut f)
        .map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let manifest = Manifest {
        format: FORMAT,
        wmr: env!("CARGO_PKG_VERSION").to_string(),
        shard: shard.to_string(),
        runs: [study.range.start, study.range.end],
        part: serde_json::from_str(&study.encode()).expect("a part is JSON"),
    };
    let json = serde_json::to_string(&manifest).expect("a manifest is plain data");
    Ok(dir.write(MANIFEST, (json + "\n").as_bytes())?)
}

/// One shard folder, read.
pub struct Folder {
    /// The folder, as the errors name it.
    pub label: String,
    /// The version of the `wmr` that ran the shard.
    pub wmr: String,
    pub shard: Shard,
    /// The shard's part of the study.
    pub study: Study,
}

/// Reads the shard folder `dir`; refused, naming it, unless it holds a complete manifest of
/// this format whose part is the shard's.
fn read(dir: &Path) -> Result<Folder, StudyError> {
    let label = dir.display().to_string();
    let text = std::fs::read_to_string(dir.join(MANIFEST)).map_err(|e| {
        StudyError::Parts(format!(
            "{label}: not a shard folder: cannot read {MANIFEST} ({e}); give the folders that \
             `wmr montecarlo ... --shard I/N` wrote"
        ))
    })?;
    parse(&text, label)
}

/// The manifest text `text` of the shard folder `label`; refused, naming the folder, unless
/// it is a complete manifest of this format whose part is the shard's.
pub fn parse(text: &str, label: String) -> Result<Folder, StudyError> {
    // `why` may quote the file (a parser's message): its control characters are escaped.
    let refuse = |why: String| StudyError::Parts(format!("{label}: {}", printable(&why)));
    let garbled = |why: String| {
        refuse(format!(
            "{MANIFEST} is damaged ({why}); run this shard again with `wmr montecarlo ... \
             --shard I/N`"
        ))
    };
    let format = serde_json::from_str::<serde_json::Value>(text)
        .map_err(|e| garbled(e.to_string()))?
        .get("format")
        .and_then(serde_json::Value::as_u64);
    if format != Some(u64::from(FORMAT)) {
        return Err(refuse(format!(
            "{MANIFEST} is of format {}, this wmr reads format {FORMAT}; run this shard again \
             with this wmr",
            format.map_or("(none)".to_string(), |f| f.to_string())
        )));
    }
    let m: Manifest = serde_json::from_str(text).map_err(|e| garbled(e.to_string()))?;
    let shard: Shard = m
        .shard
        .parse()
        .map_err(|e: StudyError| garbled(e.to_string()))?;
    let study = Study::decode(&m.part.to_string()).map_err(|e| garbled(e.to_string()))?;
    let expected = shard.range(study.spec.runs);
    if study.range != expected {
        return Err(garbled(format!(
            "its part holds runs {}..{}, but shard {shard} of {} runs is runs {}..{}",
            study.range.start, study.range.end, study.spec.runs, expected.start, expected.end
        )));
    }
    if m.runs != [expected.start, expected.end] {
        return Err(garbled(format!(
            "its `runs` field says [{}, {}], but shard {shard} of {} runs (the part it holds) \
             is runs [{}, {}]",
            m.runs[0], m.runs[1], study.spec.runs, expected.start, expected.end
        )));
    }
    Ok(Folder {
        label,
        wmr: m.wmr,
        shard,
        study,
    })
}

/// The whole study from the shard folders `dirs` (in any order). Refused, naming the folder
/// and what to do, when a folder is not a complete shard folder, when the shards are of
/// different studies (scenario, seed, runs, spreads) or wmr versions, or when a shard number
/// is missing or given twice.
pub fn merge(dirs: &[PathBuf]) -> Result<Study, StudyError> {
    if dirs.is_empty() {
        return Err(StudyError::Parts(
            "give the shard folders to merge (wmr merge SHARD_DIR... --out DIR)".into(),
        ));
    }
    let shards = dirs
        .iter()
        .map(|d| read(d))
        .collect::<Result<Vec<Folder>, _>>()?;
    let first = &shards[0];
    let named: Vec<(String, &Study)> = shards.iter().map(|r| (r.label.clone(), &r.study)).collect();
    Study::check_same(&named)?;
    let mut seen: BTreeMap<u64, &str> = BTreeMap::new();
    for r in &shards {
        if r.wmr != first.wmr {
            return Err(StudyError::Parts(format!(
                "{} was run by wmr {} but {} by wmr {}; run every shard with the same wmr",
                r.label, r.wmr, first.label, first.wmr
            )));
        }
        if r.shard.count != first.shard.count {
            return Err(StudyError::Parts(format!(
                "{} is shard {} but {} is shard {}: give the shards of one --shard I/N split",
                r.label, r.shard, first.label, first.shard
            )));
        }
        if let Some(other) = seen.insert(r.shard.index, &r.label) {
            return Err(StudyError::Parts(format!(
                "{other} and {} are both shard {}; give each shard once",
                r.label, r.shard
            )));
        }
    }
    let n = first.shard.count;
    let missing: Vec<u64> = (1..=n).filter(|i| !seen.contains_key(i)).collect();
    if let Some(&i) = missing.first() {
        let list: Vec<String> = missing
            .iter()
            .take(10)
            .map(|i| format!("{i}/{n}"))
            .collect();
        return Err(StudyError::Parts(format!(
            "shard{} {}{} {} missing: run `wmr montecarlo SCENARIO --shard {i}/{n}` with the \
             scenario (`{}`) and flags of the others, and give its folder too",
            if missing.len() > 1 { "s" } else { "" },
            list.join(", "),
            if missing.len() > 10 { ", ..." } else { "" },
            if missing.len() > 1 { "are" } else { "is" },
            first.study.scenario,
        )));
    }
    Study::merge_named(shards.into_iter().map(|r| (r.label, r.study)).collect())
}
