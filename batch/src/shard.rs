//! A shard: one of `N` contiguous slices of a study's run indices, as a batch scheduler's
//! array task runs it (`wmr montecarlo ... --shard I/N`).

use crate::error::BatchError;
use crate::spec::MAX_RUNS;
use std::fmt;
use std::ops::Range;
use std::str::FromStr;

/// Shard `index` of `count` (1-based: `1..=count`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Shard {
    /// `I`, from 1.
    pub index: u64,
    /// `N`, the number of shards.
    pub count: u64,
}

impl Shard {
    /// Shard `index` of `count`; refused (naming `--shard`) unless `1 <= index <= count <=`
    /// [`MAX_RUNS`].
    pub fn new(index: u64, count: u64) -> Result<Self, BatchError> {
        let refuse =
            |why: String| Err(BatchError::Parts(format!("--shard {index}/{count}: {why}")));
        if !(1..=MAX_RUNS).contains(&count) {
            return refuse(format!("give 1 to {MAX_RUNS} shards (the N of I/N)"));
        }
        if !(1..=count).contains(&index) {
            return refuse(format!(
                "the shard number I of I/N counts from 1 to N = {count}; give one of those"
            ));
        }
        Ok(Self { index, count })
    }

    /// The run indices of this shard among `runs`: the contiguous block
    /// `[floor((I-1) R / N), floor(I R / N))`. The blocks of shards `1..=N` cover `0..runs`
    /// once, in order; when `N > runs` some are empty.
    pub fn range(&self, runs: u64) -> Range<u64> {
        let at = |i: u64| (u128::from(i) * u128::from(runs) / u128::from(self.count)) as u64;
        at(self.index - 1)..at(self.index)
    }
}

impl FromStr for Shard {
    type Err = BatchError;

    /// Reads the flag text `I/N` (`3/8`).
    fn from_str(text: &str) -> Result<Self, BatchError> {
        let parsed = text
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) => Shard::new(index, count),
            None => Err(BatchError::Parts(format!(
                "--shard {text:?}: give I/N, shard I (from 1) of N, for example --shard 3/8"
            ))),
        }
    }
}

impl fmt::Display for Shard {
    /// `I/N`, as the flag reads it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blocks_of_all_shards_cover_every_run_once_in_order() {
        for runs in [1u64, 2, 7, 10, 100, 997] {
            for count in [1u64, 2, 3, 7, 13, 1000] {
                let mut next = 0;
                for index in 1..=count {
                    let r = Shard { index, count }.range(runs);
                    assert_eq!(r.start, next, "{index}/{count} of {runs}");
                    assert!(r.end >= r.start);
                    // Balanced: block sizes differ by at most one.
                    let size = r.end - r.start;
                    assert!(size == runs / count || size == runs / count + 1);
                    next = r.end;
                }
                assert_eq!(next, runs);
            }
        }
        assert_eq!(Shard { index: 2, count: 3 }.range(10), 3..6);
        let big = Shard {
            index: MAX_RUNS,
            count: MAX_RUNS,
        };
        assert_eq!(big.range(MAX_RUNS), MAX_RUNS - 1..MAX_RUNS);
    }

    #[test]
    fn the_flag_reads_i_of_n_and_refuses_the_rest_naming_it() {
        assert_eq!(
            "3/8".parse::<Shard>().unwrap(),
            Shard { index: 3, count: 8 }
        );
        assert_eq!("1/1".parse::<Shard>().unwrap().to_string(), "1/1");
        let cases = [
            ("0/4", "counts from 1"),
            ("5/4", "counts from 1"),
            ("1/0", "give 1 to 1000000 shards"),
            ("1/1000001", "give 1 to 1000000 shards"),
            ("3", "give I/N"),
            ("a/4", "give I/N"),
            ("-1/4", "give I/N"),
            ("1/4/2", "give I/N"),
        ];
        for (text, says) in cases {
            let e = text.parse::<Shard>().unwrap_err().to_string();
            assert!(e.starts_with("--shard") && e.contains(says), "{text}: {e}");
        }
    }
}
