//! (d) `Solver::solve` allocates nothing: a counting global allocator (per thread, so the
//! test harness's other threads do not interfere).
#[path = "mpc/common/mod.rs"]
mod common;

use common::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use wmr_laws::mpc::structured::{Outcome, Settings, Solver};

struct Counting;

thread_local! {
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn bump() {
    // try_with: the allocator may run during thread teardown.
    let _ = COUNT.try_with(|c| c.set(c.get() + 1));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc(l) }
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        bump();
        unsafe { System.alloc_zeroed(l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        bump();
        unsafe { System.realloc(p, l, n) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = COUNT.with(|c| c.get());
    let r = f();
    (COUNT.with(|c| c.get()) - before, r)
}

#[test]
fn solve_does_not_allocate() {
    // The counter works.
    let (n, v) = allocations(|| vec![1u8; 10]);
    assert!(n >= 1);
    drop(v);

    let mut rng = rng(11);
    let mut outcomes = [0usize; 4];
    for _ in 0..40 {
        let mut s = random_settings(&mut rng);
        if rng_bool(&mut rng) {
            s.max_iterations = 2; // exercise the iteration cap too
        }
        let mut solver = Solver::new(&s).unwrap();
        let mut smp = random_sample(&mut rng, &s, 0.2);
        for step in 0..10 {
            let (n, st) =
                allocations(|| solver.solve(smp.e0, &smp.vr, &smp.wr, smp.cos_e3, smp.last));
            assert_eq!(n, 0, "{n} allocations in solve ({st:?}, step {step})");
            outcomes[st.outcome as usize] += 1;
            let (n, _) = allocations(|| {
                (
                    solver.command(),
                    solver.command_rate(),
                    solver.objective(),
                    solver.plan()[0],
                )
            });
            assert_eq!(n, 0);
            if step == 5 {
                solver.reset_warm_start();
            }
            smp = next_sample(&mut rng, &s, &smp, solver.command(), 0.2);
        }
        // Invalid input.
        let (n, st) =
            allocations(|| solver.solve([f64::NAN, 0.0, 0.0], &smp.vr, &smp.wr, 1.0, [0.0; 2]));
        assert_eq!((n, st.outcome), (0, Outcome::InvalidInput));
    }
    eprintln!("outcomes (Solved, IterationCap, Infeasible, InvalidInput): {outcomes:?}");
    assert!(
        outcomes[0] > 50 && outcomes[1] > 5 && outcomes[2] > 5,
        "{outcomes:?}"
    );
    let _ = Settings::default();
}

fn rng_bool(rng: &mut rand::rngs::ChaCha8Rng) -> bool {
    use rand::RngExt;
    rng.random_bool(0.3)
}
