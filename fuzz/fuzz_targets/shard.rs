//! Shard manifests never panic `wmr merge`: any bytes as a `shard.json` either read as a
//! shard whose part writes itself back, or are refused with an error naming the folder
//! (`../check.rs`).
//!
//! `RUSTC_BOOTSTRAP=1 cargo fuzz run -s none shard` on a stable toolchain; CI runs it for
//! 20 s from the seed corpus `fuzz/corpus/shard/`, which `cargo test` also replays.

#![no_main]

use libfuzzer_sys::fuzz_target;

// Each target runs one of the checks (the corpus test, `tests/fuzz_corpus.rs`, runs both).
#[allow(dead_code)]
#[path = "../check.rs"]
mod check;

fuzz_target!(|data: &[u8]| check::shard(data));
