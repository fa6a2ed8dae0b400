//! Monte Carlo in parts: `run_range` parts merge into exactly the study run whole and read
//! back bit for bit; parts of other studies, overlaps and gaps are refused naming the part,
//! and text that is not a part is refused saying why.

use wmr_batch::{run, run_range, Study};
use wmr_core::{MonteCarlo, Scenario, Spread};

mod sharded;
use sharded::*;

#[test]
fn run_range_parts_merge_into_the_whole_study_and_read_back_bit_for_bit() {
    let (base, spec) = (short(), spec());
    let whole = run(&base, &spec, Some(2), &|| ()).unwrap();
    assert_eq!(whole.range, 0..RUNS);
    assert!(whole
        .runs
        .iter()
        .any(|r| r.diverged.is_some() && r.post.samples == 0));
    for cuts in [
        vec![0, RUNS],
        vec![0, 3, 3, 4, 9, RUNS],
        vec![0, 1, 2, 5, 8, RUNS],
    ] {
        let mut parts: Vec<Study> = cuts
            .windows(2)
            .map(|w| run_range(&base, &spec, w[0]..w[1], Some(1), &|| ()).unwrap())
            .collect();
        parts.reverse();
        // Through text, as a distributed engine ships them.
        let parts: Vec<Study> = parts
            .iter()
            .map(|p| Study::decode(&p.encode()).unwrap())
            .collect();
        let merged = Study::merge(parts).unwrap();
        // Bit for bit (the encoding holds every bit of every number; NaN != NaN in `==`).
        assert_eq!(merged.encode(), whole.encode(), "{cuts:?}");
        assert_eq!(merged.definition, whole.definition);
        assert_eq!(
            (
                &merged.scenario,
                &merged.spec,
                &merged.columns,
                &merged.range
            ),
            (&whole.scenario, &whole.spec, &whole.columns, &whole.range)
        );
        assert_eq!(
            serde_json::to_string(&merged.summary()).unwrap(),
            serde_json::to_string(&whole.summary()).unwrap()
        );
    }
    // Each run independently of the others: run i of a part is run i of the whole.
    let part = run_range(&base, &spec, 4..7, Some(3), &|| ()).unwrap();
    for (r, w) in part.runs.iter().zip(&whole.runs[4..7]) {
        assert_eq!(r.run, w.run);
        assert_eq!(format!("{r:?}"), format!("{w:?}"));
    }
    for bad in [
        5..(RUNS + 1),
        RUNS + 1..RUNS + 2,
        std::ops::Range { start: 6, end: 5 },
    ] {
        let e = run_range(&base, &spec, bad.clone(), None, &|| ())
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("0..{RUNS}")), "{bad:?}: {e}");
    }
}

#[test]
fn merge_refuses_parts_of_other_studies_overlaps_and_gaps_naming_the_part() {
    let (base, spec) = (short(), spec());
    let part = |b: &Scenario, m: &MonteCarlo, r: std::ops::Range<u64>| {
        run_range(b, m, r, Some(2), &|| ()).unwrap()
    };
    let first = part(&base, &spec, 0..5);
    let rest = || part(&base, &spec, 5..RUNS);
    let with = |f: &dyn Fn(&mut MonteCarlo)| {
        let mut m = spec.clone();
        f(&mut m);
        part(&base, &m, 5..RUNS)
    };
    let edited = |f: &dyn Fn(&mut Scenario)| {
        let mut b = base.clone();
        f(&mut b);
        part(&b, &spec, 5..RUNS)
    };
    let cases: Vec<(&str, Vec<Study>, &str)> = vec![
        ("nothing", vec![], "no parts to merge"),
        (
            "another seed",
            vec![first.clone(), with(&|m| m.seed = 4)],
            "part 2 is not a part of the same study as part 1: seed 4 instead of 3",
        ),
        (
            "other runs",
            vec![first.clone(), with(&|m| m.runs = RUNS + 1)],
            "11 runs instead of 10",
        ),
        (
            "another threshold",
            vec![first.clone(), with(&|m| m.threshold = 0.02)],
            "threshold 0.02 m instead of 0.01",
        ),
        (
            "another transient",
            vec![first.clone(), with(&|m| m.transient = 3.0)],
            "transient 3 s instead of 4",
        ),
        (
            "other spreads",
            vec![
                first.clone(),
                with(&|m| m.initial.x = Spread::Uniform([-0.1, 0.1])),
            ],
            "other spreads",
        ),
        (
            "another scenario of the same name",
            vec![first.clone(), edited(&|b| b.sim.t_end = 5.5)],
            "scenario `paper-asmdc` with other contents",
        ),
        (
            "another scenario",
            vec![first.clone(), edited(&|b| b.name = "other".into())],
            "its scenario is `other`, not `paper-asmdc`",
        ),
        (
            "an overlap",
            vec![first.clone(), part(&base, &spec, 4..RUNS)],
            "part 2 (runs 4..10) overlaps part 1 (up to run 5)",
        ),
        (
            "a gap",
            vec![first.clone(), part(&base, &spec, 6..RUNS)],
            "runs 5..6 are in no part (the next part is part 2)",
        ),
        (
            "a missing end",
            vec![first.clone(), part(&base, &spec, 5..8)],
            "runs 8..10 of the study's 10 are in no part",
        ),
        ("a missing start", vec![rest()], "runs 0..5 are in no part"),
    ];
    for (what, parts, says) in cases {
        let e = Study::merge(parts).unwrap_err().to_string();
        assert!(e.contains(says), "{what}: {e}");
    }
    // Empty parts (more shards than runs) fit anywhere.
    let empty = part(&base, &spec, 5..5);
    let nothing = empty.summary();
    assert_eq!(
        (nothing.runs, nothing.ci95),
        (0, (0.0, 1.0)),
        "an empty part knows nothing"
    );
    assert_eq!(
        Study::merge(vec![rest(), empty, first]).unwrap().runs.len() as u64,
        RUNS
    );
}

#[test]
fn decode_refuses_text_that_is_not_a_part_saying_why() {
    let p = run_range(&short(), &spec(), 2..4, Some(1), &|| ()).unwrap();
    let text = p.encode();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let edit = |f: &dyn Fn(&mut serde_json::Value)| {
        let mut v = v.clone();
        f(&mut v);
        v.to_string()
    };
    let cases = [
        ("garbage".to_string(), "expected value"),
        (
            edit(&|v| v["format"] = "wmr-montecarlo-part/0".into()),
            "its format is `wmr-montecarlo-part/0`",
        ),
        (
            edit(&|v| v["range"] = serde_json::json!([2, 5])),
            "it should hold runs 2..5 in order, it holds 2 runs from 2 to 3",
        ),
        (
            edit(&|v| v["range"] = serde_json::json!([9, 11])),
            "its runs 9..11 are not a part of 0..10",
        ),
        (
            edit(&|v| v["runs"][0]["values"][0] = "1.5".into()),
            "is not a number in exact form",
        ),
        (
            edit(&|v| v["runs"][1]["values"] = serde_json::json!([])),
            "run 3 has 0 drawn values for 8 columns",
        ),
        (
            edit(&|v| v["scenario"] = "other".into()),
            "it names scenario `other` but holds `paper-asmdc`",
        ),
        (
            edit(&|v| v["definition"] = "name = 1".into()),
            "the part's scenario",
        ),
    ];
    for (text, says) in cases {
        let e = Study::decode(&text).unwrap_err().to_string();
        assert!(
            e.contains(says) && e.contains("not a Monte Carlo part"),
            "{says}: {e}"
        );
    }
}
