//! The scenario fuzz target's seed corpus (`fuzz/corpus/scenario/`), replayed by the ordinary
//! test command: every input passes the target's own check (`fuzz/check.rs`: no panic, a
//! refusal names the file and a field or a line, an accepted scenario writes itself back),
//! so a regression fails `cargo test` without libFuzzer.

#[path = "../fuzz/check.rs"]
mod check;

use std::path::Path;

#[test]
fn every_corpus_input_passes_the_fuzz_check() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/scenario");
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    inputs.sort();
    // Both sides of the check are exercised: scenarios that load and inputs that are refused.
    let loads = |p: &Path| wmr::Scenario::from_file(p).is_ok();
    assert!(
        inputs.iter().filter(|p| loads(p)).count() >= 5,
        "{inputs:?}"
    );
    assert!(
        inputs.iter().filter(|p| !loads(p)).count() >= 5,
        "{inputs:?}"
    );
    for p in &inputs {
        let bytes = std::fs::read(p).unwrap();
        if let Err(panic) = std::panic::catch_unwind(|| check::scenario(&bytes)) {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{}: {why}", p.display());
        }
    }
}
