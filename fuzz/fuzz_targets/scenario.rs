//! Scenario parsing never panics: any bytes either load as a valid scenario, which then
//! validates and writes itself back, or are refused with an error naming the file.
//!
//! `cargo fuzz run scenario` (needs cargo-fuzz; on a stable toolchain
//! `RUSTC_BOOTSTRAP=1 cargo fuzz run -s none scenario`). Not part of CI.

#![no_main]

use libfuzzer_sys::fuzz_target;
use wmr::Scenario;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match Scenario::from_toml(text, "fuzz.toml") {
        Ok(s) => {
            assert!(s.validate().is_ok());
            let back = Scenario::from_toml(&s.to_toml(), "back.toml").expect("own TOML loads");
            assert_eq!(back.to_toml(), s.to_toml());
        }
        Err(e) => assert!(e.to_string().starts_with("fuzz.toml")),
    }
});
