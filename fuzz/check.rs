//! What the fuzz targets check on every input, shared with the ordinary test that replays the
//! committed corpora (`tests/fuzz_corpus.rs`): scenario files (their `[tune]` tables too) and
//! shard manifests.

use wmr::batch::{manifest, Study};
use wmr::core::error::is_control;
use wmr::tuner::Candidates;
use wmr::Scenario;

/// Panics when `message` holds a control character other than a line feed or a tab: text
/// a user wrote is escaped before it is printed.
fn printable(message: &str) {
    assert!(
        !message
            .chars()
            .any(|c| is_control(c) && !matches!(c, '\n' | '\t')),
        "a raw control character in the message: {message:?}"
    );
}

/// Any bytes either load as a scenario that validates and writes itself back to the same
/// TOML, or are refused with an error that names the file and a field or a line. Panics
/// (which libFuzzer reports as a crash) otherwise.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::from_toml(text, "fuzz.toml") {
        Ok(s) => {
            if let Err(e) = s.validate() {
                panic!("a loaded scenario does not validate: {e}");
            }
            let own = s.to_toml();
            let back = Scenario::from_toml(&own, "back.toml")
                .unwrap_or_else(|e| panic!("its own TOML does not load: {e}\n{own}"));
            assert_eq!(
                back.to_toml(),
                own,
                "its own TOML does not read back the same"
            );
            if let Some(t) = &s.tune {
                // The tuning starts at the scenario's own values, which give it back.
                let initial = t
                    .initial(&s)
                    .unwrap_or_else(|e| panic!("a validated [tune] has no start: {e}"));
                let same = t
                    .apply(&s, &initial, true)
                    .unwrap_or_else(|e| panic!("its own values are refused: {e}"));
                assert_eq!(same.to_toml(), own, "its own values change the scenario");
            }
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("fuzz.toml"),
                "the error does not name the file: {message}"
            );
            assert!(
                message.contains("line ") || message.contains('`'),
                "the error names neither a line nor a field: {message}"
            );
            printable(&message);
        }
    }
}

/// Any bytes as a shard folder's `shard.json` either read as a shard whose part encodes and
/// decodes back to the same text, or are refused with an error that names the folder.
/// Panics otherwise.
pub fn shard(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match manifest::parse(text, "fuzz-shard".into()) {
        Ok(f) => {
            let own = f.study.encode();
            let back =
                Study::decode(&own).unwrap_or_else(|e| panic!("its own part does not decode: {e}"));
            assert_eq!(
                back.encode(),
                own,
                "its own part does not read back the same"
            );
            assert_eq!(f.shard.range(f.study.spec.runs), f.study.range);
        }
        Err(e) => {
            let message = e.to_string();
            assert!(
                message.starts_with("fuzz-shard: "),
                "the error does not name the folder: {message}"
            );
            printable(&message);
        }
    }
}
