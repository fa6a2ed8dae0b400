//! The CSV text of trace rows: every number in the shortest form that reads back to the same
//! `f64` (`zmij`), a non-finite value as `NaN`, `inf` or `-inf`.
//!
//! Formatting is most of what `wmr run` costs (a 30 s run at 1 kHz has some 630 000
//! numbers), so a row is assembled in a scratch buffer with fixed-size copies (no call per
//! number) and appended to the output in one copy.

/// The longest text `zmij` writes for an `f64` (`-2.2250738585072014e-308` is 24 bytes).
const MAX_NUMBER: usize = 24;

/// Appends the CSV text of the rows of `n` values in `data` (row-major) to `out`: numbers
/// separated by `,`, each row ended by `\n`. `data.len()` must be a multiple of `n`; a
/// trailing partial row is ignored.
pub(crate) fn format_rows_into(data: &[f64], n: usize, out: &mut Vec<u8>) {
    if n == 0 {
        return;
    }
    let mut row_text = vec![0u8; n * (MAX_NUMBER + 1)];
    let mut fmt = [zmij::Buffer::new(), zmij::Buffer::new()];
    out.reserve(data.len() * 20);
    for row in data.chunks_exact(n) {
        let at = format_row(row, &mut fmt, &mut row_text);
        out.extend_from_slice(&row_text[..at]);
    }
}

/// Writes one row's text (its numbers, `,` between them, `\n` at the end) to the start of
/// `text`; returns its length.
///
/// Software-pipelined: a number's digits are copied out only after the next number is
/// formatted (into the other buffer), by when the stores that wrote them have reached the
/// cache. Copied at once, they would be read back while still in the store buffer, which
/// costs more than formatting them.
fn format_row(row: &[f64], fmt: &mut [zmij::Buffer; 2], text: &mut [u8]) -> usize {
    let [a, b] = fmt;
    let last = row.len() - 1;
    let mut at = 0;
    let mut ready = number(a, row[0]);
    let mut i = 0;
    loop {
        if i == last {
            return emit(text, at, ready, b'\n');
        }
        let next = number(b, row[i + 1]);
        at = emit(text, at, ready, b',');
        i += 1;
        if i == last {
            return emit(text, at, next, b'\n');
        }
        ready = number(a, row[i + 1]);
        at = emit(text, at, next, b',');
        i += 1;
    }
}

/// The text of one number, in `buffer` when it is finite.
#[inline(always)]
fn number(buffer: &mut zmij::Buffer, v: f64) -> &str {
    if v.is_finite() {
        buffer.format_finite(v)
    } else {
        non_finite(v)
    }
}

/// Writes `number` then `end` at `text[at..]`; returns the position after them.
#[inline(always)]
fn emit(text: &mut [u8], at: usize, number: &str, end: u8) -> usize {
    let at = at + put(&mut text[at..], number.as_bytes());
    text[at] = end;
    at + 1
}

/// `NaN`, `inf` or `-inf`, as Rust's `Display` writes them (and `str::parse::<f64>` reads).
fn non_finite(v: f64) -> &'static str {
    if v.is_nan() {
        "NaN"
    } else if v > 0.0 {
        "inf"
    } else {
        "-inf"
    }
}

/// Copies `text` (at most [`MAX_NUMBER`] bytes) to the start of `dst` (at least
/// [`MAX_NUMBER`] bytes) with two fixed-size, possibly overlapping copies; returns its length.
/// The copies go through integers of a different width per branch, so that the compiler
/// cannot merge the branches back into one variable-length `memcpy` call.
#[inline(always)]
fn put(dst: &mut [u8], text: &[u8]) -> usize {
    /// `text[..W]` and `text[len - W..]` to the same places of `dst`, as two `$int`s.
    macro_rules! two_copies {
        ($int:ty, $w:literal, $len:expr) => {{
            let head = <$int>::from_le_bytes(text[..$w].try_into().unwrap());
            let tail = <$int>::from_le_bytes(text[$len - $w..$len].try_into().unwrap());
            dst[..$w].copy_from_slice(&head.to_le_bytes());
            dst[$len - $w..$len].copy_from_slice(&tail.to_le_bytes());
        }};
    }
    let len = text.len();
    let dst = &mut dst[..MAX_NUMBER];
    if len >= 16 {
        two_copies!(u128, 16, len);
    } else if len >= 8 {
        two_copies!(u64, 8, len);
    } else if len >= 4 {
        two_copies!(u32, 4, len);
    } else {
        for (d, t) in dst.iter_mut().zip(text) {
            *d = *t;
        }
    }
    len
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The plain way: one `Display`-like formatting per number, joined.
    fn joined(data: &[f64], n: usize) -> String {
        let mut fmt = zmij::Buffer::new();
        data.chunks_exact(n)
            .map(|row| {
                let texts: Vec<String> = row
                    .iter()
                    .map(|v| match v.is_finite() {
                        true => fmt.format_finite(*v).to_string(),
                        false => format!("{v}"),
                    })
                    .collect();
                texts.join(",") + "\n"
            })
            .collect()
    }

    fn formatted(data: &[f64], n: usize) -> String {
        let mut out = Vec::new();
        format_rows_into(data, n, &mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn every_length_and_kind_of_number() {
        // Every branch of `put` (lengths 3 to 24), both signs, subnormals, extremes, integers,
        // non-finite values.
        let values = [
            0.0,
            -0.0,
            1.0,
            -2.5,
            0.001,
            12.345,
            0.1 + 0.2,
            -1.0 / 3.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -2.2250738585072014e-308,
            5e-324,
            -5e-324,
            1e21,
            1e-7,
            123456789012345680.0,
            0.123456,
            1234.5678,
            -123456789.0,
            0.1234567890123,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let lengths: std::collections::BTreeSet<usize> = values
            .iter()
            .map(|v| formatted(&[*v], 1).len() - 1)
            .collect();
        for bucket in [3..4, 4..8, 8..16, 16..25] {
            let n = lengths.iter().filter(|l| bucket.contains(*l)).count();
            assert!(n >= 1, "lengths {lengths:?}: none in {bucket:?}");
        }
        assert!(lengths.contains(&24), "{lengths:?}");
        for n in [1, 3, 4, 5] {
            let data: Vec<f64> = values.iter().cycle().take(n * 8).copied().collect();
            assert_eq!(formatted(&data, n), joined(&data, n), "n = {n}");
        }
        assert_eq!(
            formatted(&[f64::NAN, f64::INFINITY, -f64::INFINITY], 3),
            "NaN,inf,-inf\n"
        );
    }

    #[test]
    fn no_columns_and_partial_rows_write_nothing_more() {
        assert_eq!(formatted(&[1.0, 2.0], 0), "");
        assert_eq!(formatted(&[1.0, 2.0, 3.0], 2), "1.0,2.0\n");
    }

    proptest! {
        #[test]
        fn every_number_reads_back_to_the_same_bits(
            bits in proptest::collection::vec(any::<u64>(), 1..64),
            n in 1usize..8,
        ) {
            let data: Vec<f64> = bits.iter().map(|b| f64::from_bits(*b)).collect();
            let text = formatted(&data, n);
            prop_assert_eq!(&text, &joined(&data, n));
            let back: Vec<f64> = text
                .lines()
                .flat_map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()))
                .collect();
            prop_assert_eq!(back.len(), data.len() / n * n);
            for (b, d) in back.iter().zip(&data) {
                prop_assert!(b.to_bits() == d.to_bits() || (b.is_nan() && d.is_nan()));
            }
        }
    }
}
