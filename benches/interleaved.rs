//! The paper pair's step as ratios that a shared host cannot blur: the scenario's cascade
//! (fused, one trait object), the two laws as two trait objects, the static cascade and the
//! hand-inlined loop, each timed over the recorded stretch in turn, round after round, so that
//! the four passes of a round (about 0.2 ms) see the same host speed. Criterion's benches run
//! one after the other, seconds apart, and on a VM whose speed moves by 2x within a minute
//! their ratios move with it; the per-round ratios here do not.
//!
//! `cargo bench --bench interleaved` (3000 rounds; `-- 10000` for more). Prints min, p10 and
//! median ns a step for each, and the per-round ratios' p10, median and p90 (PERFORMANCE.md).

#[path = "support/recorded.rs"]
mod recorded;
#[path = "../tests/support/straight_line.rs"]
mod straight_line;

use recorded::{hand_step, kinematic_input, recording};
use std::hint::black_box;
use std::time::Instant;
use wmr::controllers::{Asmdc, Backstepping, Build};
use wmr::core::cascade;
use wmr::laws::Law;
use wmr::studies::builtin;
use wmr::{Cascade, CascadeController, Sample};

/// ns a step of one pass of `step` over `samples`, the state fresh from `fresh`.
#[inline(never)]
fn pass<S, T>(
    samples: &[Sample],
    fresh: impl FnOnce() -> S,
    step: impl Fn(&mut S, &Sample) -> T,
) -> f64 {
    let mut state = fresh();
    let start = Instant::now();
    for s in samples {
        let out = step(&mut state, black_box(s));
        black_box(&out);
    }
    start.elapsed().as_secs_f64() * 1e9 / samples.len() as f64
}

/// The value at quantile `p` of `v` (sorted in place).
fn quantile(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() - 1) as f64 * p).round() as usize]
}

fn main() {
    // `cargo bench` passes `--bench` and any filter: a number is the round count.
    let rounds = std::env::args()
        .skip(1)
        .find_map(|a| a.parse::<usize>().ok())
        .unwrap_or(3000);
    let samples = recording();
    let paper = builtin::builtin("paper-asmdc").unwrap();
    let setup = paper.setup();
    let (k, d) = (Law(Backstepping::PAPER), Law(Asmdc::PAPER));
    let names = ["fused (scenario)", "boxed pair", "static", "hand-inlined"];
    let mut ns = vec![Vec::with_capacity(rounds); names.len()];
    for round in 0..rounds {
        // The order rotates, so that no variant always follows the same one.
        for j in 0..names.len() {
            let v = (round + j) % names.len();
            ns[v].push(match v {
                0 => pass(
                    &samples,
                    || paper.controller().unwrap(),
                    |c, s| c.control(&kinematic_input(s)),
                ),
                1 => pass(
                    &samples,
                    || cascade::pair(&k, &d, &setup).unwrap(),
                    |c, s| c.control(&kinematic_input(s)),
                ),
                2 => pass(
                    &samples,
                    || Cascade {
                        kinematic: Backstepping::PAPER.build(&setup).unwrap(),
                        dynamic: Asmdc::PAPER.build(&setup).unwrap(),
                    },
                    |c, s| c.control(&kinematic_input(s)),
                ),
                _ => pass(&samples, straight_line::Loop::default, hand_step),
            });
        }
    }
    println!(
        "step/pair interleaved, {rounds} rounds of {} samples",
        samples.len()
    );
    for (name, v) in names.iter().zip(&ns) {
        let mut v = v.clone();
        println!(
            "  {name:17} min {:6.1}  p10 {:6.1}  median {:6.1} ns",
            quantile(&mut v, 0.0),
            quantile(&mut v, 0.1),
            quantile(&mut v, 0.5)
        );
    }
    let hand = &ns[names.len() - 1];
    for (name, v) in names.iter().zip(&ns).take(names.len() - 1) {
        let mut r: Vec<f64> = v.iter().zip(hand).map(|(a, h)| a / h).collect();
        println!(
            "  {name:17} / hand-inlined per round: p10 {:.3}  median {:.3}  p90 {:.3}",
            quantile(&mut r, 0.1),
            quantile(&mut r, 0.5),
            quantile(&mut r, 0.9)
        );
    }
}
