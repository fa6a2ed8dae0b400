//! The framework's `paper-asmdc` trace against a straight-line implementation of docs/model.md
//! (`support/straight_line.rs`), row by row.

#[path = "support/straight_line.rs"]
mod straight_line;

use wmr::studies::builtin;
use wmr::{Scenario, Trace};

fn trace_of(s: &Scenario) -> Trace {
    let mut t = Trace::new();
    s.run(&mut t).expect("the paper scenario completes");
    t
}

#[test]
fn paper_asmdc_matches_a_straight_line_implementation_row_by_row() {
    let trace = trace_of(&builtin::builtin("paper-asmdc").unwrap());
    let rows = straight_line::run();
    assert_eq!(trace.len(), rows.len(), "one row per sample k = 0..N");
    let cols = [
        "t", "x", "y", "phi", "e1", "e2", "e3", "v", "w", "vc", "wc", "tau_r", "tau_l", "s1", "s2",
        "gamma1", "gamma2", "L1",
    ];
    let idx: Vec<usize> = cols
        .iter()
        .map(|c| trace.index(c).unwrap_or_else(|| panic!("column {c}")))
        .collect();
    let mut worst = (0.0f64, "", 0usize);
    for (k, r) in rows.iter().enumerate() {
        let expect = [
            r.t, r.q[0], r.q[1], r.q[2], r.e[0], r.e[1], r.e[2], r.q[3], r.q[4], r.vc, r.wc,
            r.tau[0], r.tau[1], r.s[0], r.s[1], r.g[0], r.g[1], r.l1,
        ];
        let got = trace.row(k);
        for (j, (&i, &e)) in idx.iter().zip(&expect).enumerate() {
            let d = (got[i] - e).abs() / (1.0 + e.abs());
            if d > worst.0 {
                worst = (d, cols[j], k);
            }
        }
    }
    // Both follow the same arithmetic up to the order of a few additions: agreement is at
    // rounding level, far inside the 1e-6 m that an outside comparison asks for.
    assert!(
        worst.0 < 1e-9,
        "largest relative difference {:e} in `{}` at row {}",
        worst.0,
        worst.1,
        worst.2
    );
}
