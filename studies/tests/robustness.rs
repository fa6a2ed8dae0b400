//! The robustness study as a library: both laws see the same draws, the paired count and the
//! verdict follow from the runs and their intervals, and `write` stages each law's folder.

use wmr_batch::stats::clopper_pearson;
use wmr_batch::Flags;
use wmr_report::ResultDir;
use wmr_studies::progress::Silent;
use wmr_studies::robustness::{self, LAWS};

fn flags(runs: u64, threshold: f64) -> Flags {
    Flags {
        runs: Some(runs),
        seed: Some(11),
        threshold: Some(threshold),
        transient: None,
    }
}

#[test]
fn both_laws_run_the_same_draws_and_the_verdict_follows_their_intervals() {
    let r = robustness::run(&flags(6, 0.01), Some(2), &Silent).unwrap();
    let [smdc, asmdc] = &r.studies;
    assert_eq!(r.scenarios.each_ref().map(|s| s.name.as_str()), LAWS);
    assert_eq!(smdc.runs.len(), 6);
    for (a, b) in smdc.runs.iter().zip(&asmdc.runs) {
        assert_eq!(
            a.values, b.values,
            "run {}: the same draw for both laws",
            a.run
        );
    }
    // The paired count, counted again from the per-run errors.
    let mut better = 0;
    for i in 0..6 {
        let (a, b) = (&smdc.runs[i], &asmdc.runs[i]);
        if b.diverged.is_none() && b.post.position.max < a.post.position.max {
            better += 1;
        }
    }
    assert_eq!(r.asmdc_better(), better);
    // The intervals from the success counts, and the verdict they give.
    let count = |s: &wmr_batch::Study| s.runs.iter().filter(|x| x.success(0.01)).count() as u64;
    let (s, t) = (
        clopper_pearson(count(smdc), 6, 0.95),
        clopper_pearson(count(asmdc), 6, 0.95),
    );
    let expected = if t.0 > s.1 {
        "ASMDC is more robust"
    } else if s.0 > t.1 {
        "SMDC is more robust"
    } else {
        "the success intervals overlap"
    };
    assert!(r.verdict().starts_with(expected), "{}", r.verdict());
    let text = r.text();
    assert!(text.starts_with("paper-smdc: 6 runs (seed 11)"), "{text}");
    assert!(text.contains("\npaper-asmdc: 6 runs (seed 11)"), "{text}");
    assert!(
        text.contains(&format!(
            "paired: ASMDC has the smaller post-transient max error in {better} of 6 identical draws"
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("verdict: {}", r.verdict())),
        "{text}"
    );
}

#[test]
fn a_threshold_no_run_meets_overlaps_and_the_folders_hold_each_law() {
    // A 1 nm threshold: no run of either law succeeds, both intervals start at 0.
    let r = robustness::run(&flags(3, 1e-9), Some(1), &Silent).unwrap();
    assert!(r.verdict().starts_with("the success intervals overlap"));
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("rob");
    let dir = ResultDir::options("robustness").begin(&out).unwrap();
    robustness::write(&dir, &r).unwrap();
    let out = dir.commit().unwrap();
    for (name, study) in LAWS.iter().zip(&r.studies) {
        let summary = std::fs::read_to_string(out.join(name).join("summary.json")).unwrap();
        assert_eq!(summary, study.summary().json());
        assert!(summary.contains("\"successes\": 0"), "{summary}");
        assert!(out.join(name).join("runs.csv").is_file());
        assert!(out.join(name).join("histogram.svg").is_file());
    }
}

#[test]
fn a_refused_flag_names_itself() {
    let e = robustness::run(&flags(0, 0.01), None, &Silent)
        .err()
        .unwrap();
    assert!(e.to_string().contains("--runs 0"), "{e}");
    let e = robustness::run(&flags(3, 0.01), Some(0), &Silent)
        .err()
        .unwrap();
    assert!(e.to_string().contains("--threads 0"), "{e}");
}
