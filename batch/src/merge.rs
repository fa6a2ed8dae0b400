//! Merging the parts of a study ([`run_range`](crate::run_range) results, shards) back into
//! the whole study: the same scenario and specification, and runs that cover `0..runs` once.

use crate::error::BatchError;
use crate::study::Study;
use wmr_core::MonteCarlo;

impl Study {
    /// The whole study from its parts, in any order: equal (every field) to the study
    /// [`run`](crate::run) gives. Refused, naming the part (`part 2` for the second) and what
    /// to do, when parts come from different scenarios (the complete scenario is compared, not
    /// only its name) or specifications (seed, runs, threshold, transient, spreads), overlap,
    /// or leave runs out.
    pub fn merge(parts: Vec<Study>) -> Result<Study, BatchError> {
        Self::merge_named(
            parts
                .into_iter()
                .enumerate()
                .map(|(i, p)| (format!("part {}", i + 1), p))
                .collect(),
        )
    }

    /// [`Study::merge`] of parts named by `label` in the errors (a shard folder's path).
    pub fn merge_named(parts: Vec<(String, Study)>) -> Result<Study, BatchError> {
        let refuse = |m: String| Err(BatchError::Parts(m));
        Self::check_same(
            &parts
                .iter()
                .map(|(l, p)| (l.clone(), p))
                .collect::<Vec<_>>(),
        )?;
        let mut parts = parts;
        parts.sort_by_key(|(_, p)| p.range.start);
        let total = parts[0].1.spec.runs;
        let mut next = 0;
        let mut previous: Option<&str> = None;
        for (label, p) in parts.iter().filter(|(_, p)| !p.range.is_empty()) {
            let r = &p.range;
            if r.start < next {
                return refuse(format!(
                    "{label} (runs {}..{}) overlaps {} (up to run {next}); give each part once",
                    r.start,
                    r.end,
                    previous.unwrap_or("another part")
                ));
            }
            if r.start > next {
                return refuse(format!(
                    "runs {next}..{} are in no part (the next part is {label}); add the part \
                     holding them",
                    r.start
                ));
            }
            next = r.end;
            previous = Some(label);
        }
        if next != total {
            return refuse(format!(
                "runs {next}..{total} of the study's {total} are in no part; add the part \
                 holding them"
            ));
        }
        let mut runs = Vec::with_capacity(total as usize);
        let mut pieces = parts.into_iter().map(|(_, p)| p);
        let head = pieces.next().expect("checked: at least one part");
        let Study {
            scenario,
            spec,
            columns,
            definition,
            runs: head_runs,
            ..
        } = head;
        runs.extend(head_runs);
        for p in pieces {
            runs.extend(p.runs);
        }
        Ok(Study {
            scenario,
            spec,
            columns,
            definition,
            range: 0..total,
            runs,
        })
    }
}

impl Study {
    /// Refuses, naming the part, parts that are not all of one study (scenario and
    /// specification); refuses an empty list.
    pub(crate) fn check_same(parts: &[(String, &Study)]) -> Result<(), BatchError> {
        let Some((first_label, first)) = parts.first() else {
            return Err(BatchError::Parts(
                "no parts to merge; give the parts of one study".into(),
            ));
        };
        for (label, p) in &parts[1..] {
            if let Some(why) = difference(first, p) {
                return Err(BatchError::Parts(format!(
                    "{label} is not a part of the same study as {first_label}: {why}; merge only \
                     the parts of one run of one scenario (same file, seed and flags)"
                )));
            }
        }
        Ok(())
    }
}

/// What makes `b` a part of another study than `a`, in words, if anything.
fn difference(a: &Study, b: &Study) -> Option<String> {
    if a.scenario != b.scenario {
        return Some(format!(
            "its scenario is `{}`, not `{}`",
            b.scenario, a.scenario
        ));
    }
    let (x, y): (&MonteCarlo, &MonteCarlo) = (&a.spec, &b.spec);
    let field = if x.seed != y.seed {
        Some(format!("seed {} instead of {}", y.seed, x.seed))
    } else if x.runs != y.runs {
        Some(format!("{} runs instead of {}", y.runs, x.runs))
    } else if x.threshold.to_bits() != y.threshold.to_bits() {
        Some(format!(
            "threshold {} m instead of {}",
            y.threshold, x.threshold
        ))
    } else if x.transient.to_bits() != y.transient.to_bits() {
        Some(format!(
            "transient {} s instead of {}",
            y.transient, x.transient
        ))
    } else if x != y {
        Some("other spreads in its [montecarlo] table".into())
    } else if a.definition != b.definition {
        Some(format!(
            "scenario `{}` with other contents (another file of the same name, or edited)",
            b.scenario
        ))
    } else {
        None
    };
    field.or_else(|| (a.columns != b.columns).then(|| "other drawn columns".to_string()))
}
