//! The paper's four claims (section 4 of the paper; docs/model.md) on the built-in scenarios, and
//! the shape of the trace docs/model.md pins.

use wmr::studies::builtin;
use wmr::studies::paper::{claims, LawRun};

#[test]
fn the_four_claims_hold_on_the_built_in_scenarios() {
    let smdc = LawRun::new("paper-smdc").unwrap();
    let asmdc = LawRun::new("paper-asmdc").unwrap();
    let checked = claims(&smdc, &asmdc);
    assert_eq!(checked.len(), 4);
    for c in &checked {
        assert!(
            c.pass,
            "claim {} ({}) fails: {}",
            c.number, c.statement, c.detail
        );
    }
}

#[test]
fn the_boundary_layer_removes_chattering_but_not_the_bias() {
    // eq 23 with SMDC's fixed K: smooth torques like ASMDC's, yet K = 2 still cannot reject the
    // disturbance (on the heavier plant only 2 * 4/6 of it reaches nu'), so it degrades too.
    let sgn = LawRun::new("paper-smdc").unwrap();
    let atan = LawRun::new("paper-smdc-atan").unwrap();
    let asmdc = LawRun::new("paper-asmdc").unwrap();
    assert!(atan.all().commanded.tv < 0.01 * sgn.all().commanded.tv);
    assert!(atan.post().position.rms > 10.0 * asmdc.post().position.rms);
}

#[test]
fn trace_has_one_row_per_sample_and_the_pinned_columns() {
    let out = wmr::report::output::run(&builtin::builtin("paper-asmdc").unwrap(), true);
    out.result.unwrap();
    let t = out.trace.as_ref().unwrap();
    assert_eq!(t.len(), 30_001);
    let expected = "t,x,y,phi,xr,yr,phir,e1,e2,e3,v,w,vc,wc,tau_r,tau_l,s1,s2,gamma1,gamma2,L1";
    assert_eq!(t.columns().join(","), expected);
    let smdc = wmr::report::output::run(&builtin::builtin("paper-smdc").unwrap(), true);
    assert_eq!(
        smdc.trace.unwrap().columns().join(","),
        "t,x,y,phi,xr,yr,phir,e1,e2,e3,v,w,vc,wc,tau_r,tau_l,s1,s2,L1"
    );
    // Row 0: the state at t = 0 (robot at rest at the origin), reference at (0.3, 0.5).
    let r0 = t.row(0);
    assert_eq!(&r0[..6], &[0.0, 0.0, 0.0, 0.0, 0.3, 0.5]);
    assert_eq!(t.row(30_000)[0], 30.0);
}
