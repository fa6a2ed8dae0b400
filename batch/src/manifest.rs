//! The shard manifest, `shard.json`: what a shard folder of `wmr montecarlo ... --shard I/N`
//! holds besides its slice of `runs.csv` (the shard, the `wmr` version, and the encoded
//! part), as text ([`text`], [`parse`]); and the whole study from the manifests of the `N`
//! shards of one study ([`merge`]). A set is refused, naming the shard, unless it is exactly
//! the `N` shards of one study. Reading and writing the folders is the caller's.

use crate::error::BatchError;
use crate::shard::Shard;
use crate::study::Study;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use wmr_core::error::printable;

/// The manifest's file name in a shard folder.
pub const MANIFEST: &str = "shard.json";

/// The manifest's format version; a change of its layout changes it.
pub const FORMAT: u32 = 1;

/// `shard.json`.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ManifestText {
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

/// The manifest of `shard` holding `study`, with a final line feed. `study` must be the
/// shard's part (`run_range` over `shard.range(spec.runs)`): another part is refused.
pub fn text(shard: Shard, study: &Study) -> Result<String, BatchError> {
    let expected = shard.range(study.spec.runs);
    if study.range != expected {
        return Err(BatchError::Parts(format!(
            "shard {shard} of {} runs is runs {}..{}, not the part of runs {}..{} given",
            study.spec.runs, expected.start, expected.end, study.range.start, study.range.end
        )));
    }
    let manifest = ManifestText {
        format: FORMAT,
        wmr: env!("CARGO_PKG_VERSION").to_string(),
        shard: shard.to_string(),
        runs: [study.range.start, study.range.end],
        part: serde_json::from_str(&study.encode()).expect("a part is JSON"),
    };
    Ok(serde_json::to_string(&manifest).expect("a manifest is plain data") + "\n")
}

/// One shard's manifest, read.
pub struct ShardPart {
    /// Where the manifest came from (its folder), as the errors name it.
    pub label: String,
    /// The version of the `wmr` that ran the shard.
    pub wmr: String,
    /// Which shard it is.
    pub shard: Shard,
    /// The shard's part of the study.
    pub study: Study,
}

/// The manifest text `text` of the shard `label` (its folder); refused, naming it, unless it
/// is a complete manifest of this format whose part is the shard's.
pub fn parse(text: &str, label: String) -> Result<ShardPart, BatchError> {
    // `why` may quote the file (a parser's message): its control characters are escaped.
    let refuse = |why: String| BatchError::Parts(format!("{label}: {}", printable(&why)));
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
    let m: ManifestText = serde_json::from_str(text).map_err(|e| garbled(e.to_string()))?;
    let shard: Shard = m
        .shard
        .parse()
        .map_err(|e: BatchError| garbled(e.to_string()))?;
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
    Ok(ShardPart {
        label,
        wmr: m.wmr,
        shard,
        study,
    })
}

/// The whole study from the manifests of its shards (in any order). Refused, naming the
/// shard and what to do, when the shards are of different studies (scenario, seed, runs,
/// spreads) or wmr versions, or when a shard number is missing or given twice.
pub fn merge(shards: Vec<ShardPart>) -> Result<Study, BatchError> {
    let named: Vec<(String, &Study)> = shards.iter().map(|r| (r.label.clone(), &r.study)).collect();
    Study::check_same(&named)?;
    let first = &shards[0];
    let mut seen: BTreeMap<u64, &str> = BTreeMap::new();
    for r in &shards {
        if r.wmr != first.wmr {
            return Err(BatchError::Parts(format!(
                "{} was run by wmr {} but {} by wmr {}; run every shard with the same wmr",
                r.label, r.wmr, first.label, first.wmr
            )));
        }
        if r.shard.count != first.shard.count {
            return Err(BatchError::Parts(format!(
                "{} is shard {} but {} is shard {}: give the shards of one --shard I/N split",
                r.label, r.shard, first.label, first.shard
            )));
        }
        if let Some(other) = seen.insert(r.shard.index, &r.label) {
            return Err(BatchError::Parts(format!(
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
        return Err(BatchError::Parts(format!(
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
