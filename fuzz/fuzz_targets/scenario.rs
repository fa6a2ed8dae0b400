//! Scenario parsing never panics: any bytes either load as a valid scenario, which then
//! validates and writes itself back, or are refused with an error naming the file and a
//! field or a line (`../check.rs`).
//!
//! `RUSTC_BOOTSTRAP=1 cargo fuzz run -s none scenario` on a stable toolchain; CI runs it for
//! 40 s from the seed corpus `fuzz/corpus/scenario/`, which `cargo test` also replays.

#![no_main]

use libfuzzer_sys::fuzz_target;

// Each target runs one of the checks (the corpus test, `tests/fuzz_corpus.rs`, runs both).
#[allow(dead_code)]
#[path = "../check.rs"]
mod check;

fuzz_target!(|data: &[u8]| check::scenario(data));
