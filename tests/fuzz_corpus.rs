//! The fuzz targets' seed corpora (`fuzz/corpus/scenario/`, `fuzz/corpus/shard/`), replayed
//! by the ordinary test command: every input passes its target's own check (`fuzz/check.rs`:
//! no panic, a refusal names the file or folder (and a field or a line), an accepted input
//! writes itself back), so a regression fails `cargo test` without libFuzzer.

#[path = "../fuzz/check.rs"]
mod check;

use std::path::Path;

#[test]
fn every_corpus_input_passes_the_fuzz_check() {
    let inputs = corpus("scenario");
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
    replay(&inputs, check::scenario);
}

#[test]
fn every_shard_corpus_input_passes_the_fuzz_check() {
    let inputs = corpus("shard");
    let reads = |p: &Path| {
        let text = std::fs::read_to_string(p).unwrap_or_default();
        wmr::batch::manifest::parse(&text, String::new()).is_ok()
    };
    assert!(
        inputs.iter().filter(|p| reads(p)).count() >= 2,
        "{inputs:?}"
    );
    assert!(
        inputs.iter().filter(|p| !reads(p)).count() >= 4,
        "{inputs:?}"
    );
    replay(&inputs, check::shard);
}

/// The inputs of the corpus `fuzz/corpus/NAME/`, in name order.
fn corpus(name: &str) -> Vec<std::path::PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("fuzz/corpus")
        .join(name);
    let mut inputs: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    inputs.sort();
    inputs
}

/// Runs `check` on every input, failing with the input's path and the check's panic.
fn replay(inputs: &[std::path::PathBuf], check: fn(&[u8])) {
    for p in inputs {
        let bytes = std::fs::read(p).unwrap();
        if let Err(panic) = std::panic::catch_unwind(|| check(&bytes)) {
            let why = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            panic!("{}: {why}", p.display());
        }
    }
}
