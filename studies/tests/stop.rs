//! Stopping a Monte Carlo study with a flag (what Ctrl-C sets in the Python package):
//! `run_range_until` ends after the chunk under way with the runs done, a prefix of whole
//! chunks that is exactly the part `run_range` gives for it; a flag never set changes nothing.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;
use wmr_core::{MonteCarlo, Scenario};
use wmr_studies::builtin;
use wmr_studies::montecarlo::{run_range, run_range_until, CHUNK_PER_THREAD};
use wmr_studies::progress::Silent;

/// The paper's SMDC (atan) cut to 1 s: a run takes about a millisecond.
fn short(runs: u64) -> (Scenario, MonteCarlo) {
    let mut s = builtin::builtin("paper-smdc-atan").unwrap();
    s.sim.t_end = 1.0;
    s.windows.clear();
    let spec = MonteCarlo {
        runs,
        seed: 11,
        transient: 0.5,
        ..MonteCarlo::default()
    };
    s.montecarlo = Some(spec.clone());
    (s, spec)
}

#[test]
fn a_flag_set_before_the_start_runs_nothing() {
    let (s, spec) = short(100);
    let study =
        run_range_until(&s, &spec, 10..90, Some(2), &Silent, &AtomicBool::new(true)).unwrap();
    assert_eq!(study.range, 10..10);
    assert!(study.runs.is_empty());
}

#[test]
fn a_flag_never_set_runs_every_run_as_run_range() {
    let (s, spec) = short(150);
    let whole = run_range(&s, &spec, 3..150, Some(2), &Silent).unwrap();
    let until = run_range_until(&s, &spec, 3..150, Some(2), &Silent, &AtomicBool::new(false));
    assert_eq!(until.unwrap(), whole);
    assert_eq!(whole.runs.len(), 147);
}

#[test]
fn a_flag_set_during_the_study_ends_it_after_whole_chunks_with_the_runs_done() {
    let (s, spec) = short(200_000);
    let threads = 2;
    let stop = AtomicBool::new(false);
    let started = std::time::Instant::now();
    let study = std::thread::scope(|scope| {
        scope.spawn(|| {
            std::thread::sleep(Duration::from_millis(300));
            stop.store(true, Ordering::Relaxed);
        });
        run_range_until(&s, &spec, 0..200_000, Some(threads), &Silent, &stop).unwrap()
    });
    // 200 000 runs take minutes: the stop ended it within a chunk of the flag.
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "{:?}",
        started.elapsed()
    );
    let k = study.range.end;
    let chunk = CHUNK_PER_THREAD * threads as u64;
    assert!(k > 0 && k < 200_000 && k % chunk == 0, "stopped at {k}");
    assert_eq!(study.range, 0..k);
    let runs: Vec<u64> = study.runs.iter().map(|r| r.run).collect();
    assert_eq!(runs, (0..k).collect::<Vec<_>>());
    // Run i depends only on (seed, i): the runs done are the part 0..k.
    assert_eq!(study, run_range(&s, &spec, 0..k, Some(1), &Silent).unwrap());
}
