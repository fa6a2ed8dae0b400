//! The full `u64` range in scenario files (seeds, and counts a flag may set). TOML integers
//! are `i64`, so a value above `i64::MAX` is written as a string of digits
//! (`seed = "9223372036854775808"`); a seed reads from either form. Negative numbers,
//! fractions and strings that are not digits are refused with the range.

use serde::de::{Deserializer, Error, Unexpected, Visitor};
use serde::Serializer;
use std::fmt;

/// What a seed may be, for error messages.
const EXPECTED: &str = "a seed: a whole number from 0 to 18446744073709551615 (above \
                        9223372036854775807 write it as a string of digits, \"18446744073709551615\")";

/// Serializes a `u64` (a seed or a count): an integer when it fits in `i64`, else a string of its digits.
pub fn serialize<S: Serializer>(seed: &u64, s: S) -> Result<S::Ok, S::Error> {
    match i64::try_from(*seed) {
        Ok(v) => s.serialize_i64(v),
        Err(_) => s.serialize_str(&seed.to_string()),
    }
}

/// Deserializes a seed from a non-negative integer or a string of decimal digits.
pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u64, D::Error> {
    d.deserialize_any(SeedVisitor)
}

struct SeedVisitor;

impl<'de> Visitor<'de> for SeedVisitor {
    type Value = u64;
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(EXPECTED)
    }
    fn visit_u64<E: Error>(self, v: u64) -> Result<u64, E> {
        Ok(v)
    }
    fn visit_i64<E: Error>(self, v: i64) -> Result<u64, E> {
        u64::try_from(v).map_err(|_| E::invalid_value(Unexpected::Signed(v), &self))
    }
    fn visit_str<E: Error>(self, v: &str) -> Result<u64, E> {
        if v.is_empty() || !v.bytes().all(|b| b.is_ascii_digit()) {
            return Err(E::invalid_value(Unexpected::Str(v), &self));
        }
        v.parse()
            .map_err(|_| E::invalid_value(Unexpected::Str(v), &self))
    }
}

#[cfg(test)]
mod tests {
    use serde::{Deserialize, Serialize};

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct S {
        #[serde(with = "super")]
        seed: u64,
    }

    fn read(text: &str) -> Result<u64, String> {
        toml::from_str::<S>(text)
            .map(|s| s.seed)
            .map_err(|e| e.message().to_string())
    }

    #[test]
    fn every_u64_round_trips_through_toml() {
        for seed in [0, 1, i64::MAX as u64, 1 << 63, u64::MAX] {
            let text = toml::to_string(&S { seed }).unwrap();
            assert_eq!(read(&text), Ok(seed), "{text}");
        }
        assert_eq!(toml::to_string(&S { seed: 7 }).unwrap().trim(), "seed = 7");
        assert_eq!(
            toml::to_string(&S { seed: 1 << 63 }).unwrap().trim(),
            "seed = \"9223372036854775808\""
        );
    }

    #[test]
    fn negatives_fractions_and_non_digits_are_refused_with_the_range() {
        for bad in [
            "-1",
            "1.5",
            "\"12a\"",
            "\"\"",
            "\"-3\"",
            "\"18446744073709551616\"",
            "true",
        ] {
            let e = read(&format!("seed = {bad}")).unwrap_err();
            assert!(e.contains("0 to 18446744073709551615"), "{bad}: {e}");
        }
    }
}
