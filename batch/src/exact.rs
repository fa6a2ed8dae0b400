//! Lossless text of `f64` values, for results shipped between processes and machines (shard
//! folders, Dask workers): each value is the 16 hexadecimal digits of its IEEE 754 bits, so
//! every value (negative zero, subnormals, infinities, NaN with its sign and payload) reads
//! back bit for bit. JSON numbers cannot hold NaN or infinities, and decimal text is only as
//! exact as the parser reading it.

use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize, Serializer};

/// An `f64` that serializes as the hexadecimal string of its bits (`"3ff0000000000000"` for
/// 1.0).
#[derive(Clone, Copy, Debug)]
pub struct Exact(pub f64);

impl Serialize for Exact {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{:016x}", self.0.to_bits()))
    }
}

impl<'de> Deserialize<'de> for Exact {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        parse(&s).map(Exact).ok_or_else(|| {
            de::Error::custom(format!(
                "`{s}` is not a number in exact form (16 hexadecimal digits of its bits)"
            ))
        })
    }
}

/// The value of 16 hexadecimal digits of bits, if `s` is exactly that.
fn parse(s: &str) -> Option<f64> {
    if s.len() != 16 || !s.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    u64::from_str_radix(s, 16).ok().map(f64::from_bits)
}

/// The values of `v` in exact form.
pub fn all(v: &[f64]) -> Vec<Exact> {
    v.iter().copied().map(Exact).collect()
}

/// The values of exact-form `v`.
pub fn values(v: &[Exact]) -> Vec<f64> {
    v.iter().map(|e| e.0).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_kind_of_value_reads_back_bit_for_bit() {
        let negative_nan = f64::from_bits(f64::NAN.to_bits() | (1 << 63));
        let payload_nan = f64::from_bits(0x7ff0_0000_0000_0001);
        let values = [
            0.0,
            -0.0,
            1.0,
            0.1 + 0.2,
            f64::MIN_POSITIVE / 3.0,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            negative_nan,
            payload_nan,
        ];
        let text = serde_json::to_string(&all(&values)).unwrap();
        assert!(text.contains("\"3ff0000000000000\""), "{text}");
        let back: Vec<Exact> = serde_json::from_str(&text).unwrap();
        for (a, b) in values.iter().zip(super::values(&back)) {
            assert_eq!(a.to_bits(), b.to_bits(), "{a:?}");
        }
    }

    #[test]
    fn anything_but_sixteen_hex_digits_is_refused() {
        for bad in [
            "\"3ff\"",
            "\"3ff000000000000g\"",
            "\"+ff0000000000000\"",
            "1.0",
        ] {
            assert!(serde_json::from_str::<Exact>(bad).is_err(), "{bad}");
        }
    }
}
