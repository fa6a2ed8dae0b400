//! Fixed-length arrays read exactly: `[f64; N]` from a TOML array of exactly `N` numbers.
//! (Outside the plug-in sections, TOML's reader would otherwise keep the first `N` elements
//! of a longer array and silently drop the rest.)

use serde::de::{Deserializer, Error, SeqAccess, Visitor};
use std::fmt;

/// Deserializes `[f64; N]`, refusing a shorter or a longer array with its length.
pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    struct Exact<const N: usize>;
    impl<'de, const N: usize> Visitor<'de> for Exact<N> {
        type Value = [f64; N];
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "an array of exactly {N} numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
            let mut out = [0.0; N];
            let mut n = 0;
            while let Some(v) = seq.next_element::<f64>()? {
                if n < N {
                    out[n] = v;
                }
                n += 1;
            }
            if n == N {
                Ok(out)
            } else {
                Err(A::Error::invalid_length(n, &self))
            }
        }
    }
    d.deserialize_seq(Exact::<N>)
}
