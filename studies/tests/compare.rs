//! The comparison study on a subset of its laws: every case runs, the table and CSV have a
//! row per pair and case, and the saturation finding holds (plain ASMDC diverges on the
//! torque-limited robot; the QP-limited ASMDC does not).

use wmr_core::{DynamicLaw, KinematicLaw};
use wmr_core::{RunError, SimError};
use wmr_laws::{Asmdc, Backstepping, Inner, Law, TorqueQp};
use wmr_studies::compare::{self, TAU_LIMIT};

#[test]
fn the_study_flags_the_wound_up_asmdc_and_not_the_limited_one() {
    let cases = compare::cases();
    assert_eq!(cases.len(), 6);
    let kin: Vec<(&'static str, Box<dyn KinematicLaw>)> =
        vec![("backstepping", Box::new(Law(Backstepping::PAPER)))];
    let dynamic: Vec<(&'static str, Box<dyn DynamicLaw>)> = vec![
        ("asmdc", Box::new(Law(Asmdc::PAPER))),
        (
            "torque_qp_asmdc",
            Box::new(Law(TorqueQp::new(Inner::Asmdc(Asmdc::PAPER), TAU_LIMIT))),
        ),
    ];
    let rows = compare::run_pairs(&cases, &kin, &dynamic);
    assert_eq!(rows.len(), 12);
    let row = |case: &str, law: &str| {
        rows.iter()
            .find(|r| r.case == case && r.dynamic == law)
            .unwrap()
    };
    let wound = row("limited", "asmdc");
    assert!(
        matches!(
            wound.diverged,
            Some(RunError::Diverged(SimError::ErrorBound { .. }))
        ),
        "{:?}",
        wound.diverged
    );
    let limited = row("limited", "torque_qp_asmdc");
    assert!(
        limited.diverged.is_none() && limited.max_after < 2e-3,
        "{limited:?}"
    );
    assert!(limited.peak_torque <= TAU_LIMIT + 1e-9);
    // On the unlimited paper robot both run the paper's law: the table's numbers are the
    // paper study's (RMS 0.271 mm after 15 s).
    assert!((row("paper", "asmdc").rms_after - 0.271e-3).abs() < 0.001e-3);
    let md = compare::markdown(&cases, &rows);
    assert_eq!(md.matches("| backstepping |").count(), 12);
    assert!(md.contains("YES: diverged at t = "));
    let mut csv = Vec::new();
    compare::write_csv(&rows, &mut csv).unwrap();
    assert_eq!(String::from_utf8(csv).unwrap().lines().count(), 11);
}
