//! What the scenario fuzz target checks on every input, shared with the ordinary test that
//! replays the committed corpus (`tests/fuzz_corpus.rs`).

use wmr::Scenario;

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
        }
    }
}
