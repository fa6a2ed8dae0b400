//! The lossless text of a candidate's [`Scores`], for scores computed in another process (a
//! cluster worker) and told to a [`Search`](crate::Search) here: JSON with every `f64` in
//! exact form ([`wmr_batch::exact`]), so NaN and infinities read back bit for bit.

use crate::error::TuneError;
use crate::scores::Scores;
use serde::{Deserialize, Serialize};
use wmr_batch::exact::{self, Exact};

/// The format tag of the text; a change of the layout changes it.
const FORMAT: &str = "wmr-scores/1";

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScoresText {
    format: String,
    objective: Exact,
    metrics: Vec<Exact>,
    constraints: Vec<Exact>,
    diverged: u64,
    refused: Option<String>,
    violation: Exact,
}

impl Scores {
    /// The scores as text that [`Scores::decode`] reads back to the same scores, bit for bit.
    pub fn encode(&self) -> String {
        serde_json::to_string(&ScoresText {
            format: FORMAT.to_string(),
            objective: Exact(self.objective),
            metrics: exact::all(&self.metrics),
            constraints: exact::all(&self.constraints),
            diverged: self.diverged,
            refused: self.refused.clone(),
            violation: Exact(self.violation),
        })
        .expect("scores are plain strings and integers")
    }

    /// Reads scores back from [`Scores::encode`]'s text; refused, saying why, when the text is
    /// not such scores (or of another format version).
    pub fn decode(text: &str) -> Result<Scores, TuneError> {
        let t: ScoresText =
            serde_json::from_str(text).map_err(|e| TuneError::Unreadable(e.to_string()))?;
        if t.format != FORMAT {
            return Err(TuneError::Format {
                found: t.format,
                expected: FORMAT,
            });
        }
        Ok(Scores {
            objective: t.objective.0,
            metrics: exact::values(&t.metrics),
            constraints: exact::values(&t.constraints),
            diverged: t.diverged,
            refused: t.refused,
            violation: t.violation.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scores_read_back_bit_for_bit_and_other_text_is_refused() {
        let negative_nan = f64::from_bits(f64::NAN.to_bits() | (1 << 63));
        let s = Scores {
            objective: negative_nan,
            metrics: vec![0.1 + 0.2, -0.0, f64::INFINITY],
            constraints: vec![f64::MIN_POSITIVE / 7.0],
            diverged: 3,
            refused: Some("`kinematic.k1`: must be > 0".into()),
            violation: f64::NEG_INFINITY,
        };
        let back = Scores::decode(&s.encode()).unwrap();
        let bits = |s: &Scores| {
            let mut v = vec![s.objective.to_bits(), s.violation.to_bits(), s.diverged];
            v.extend(s.metrics.iter().chain(&s.constraints).map(|x| x.to_bits()));
            (v, s.refused.clone())
        };
        assert_eq!(bits(&back), bits(&s));
        assert_eq!(back.metrics.len(), 3);
        for bad in [
            "",
            "{}",
            "[1.0]",
            &s.encode().replace("wmr-scores/1", "wmr-scores/9"),
        ] {
            let e = Scores::decode(bad).unwrap_err().to_string();
            assert!(e.contains("score the candidate again"), "{bad}: {e}");
        }
    }
}
