//! The proptest configuration of this workspace's property tests: `default_cases` cases
//! unless `PROPTEST_CASES` says otherwise, and a FIXED seed unless `PROPTEST_RNG_SEED` says
//! otherwise, so that CI runs the same cases every time (set the variable to explore). No
//! regression files: a failing case prints itself (as TOML where it is a scenario).

use proptest::test_runner::{Config, RngSeed};

pub fn config(default_cases: u32) -> Config {
    let env = |name: &str| std::env::var(name).ok().and_then(|v| v.parse::<u64>().ok());
    Config {
        cases: env("PROPTEST_CASES").map_or(default_cases, |c| c as u32),
        rng_seed: RngSeed::Fixed(env("PROPTEST_RNG_SEED").unwrap_or(20_261_214)),
        failure_persistence: None,
        ..Config::default()
    }
}
