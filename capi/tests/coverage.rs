//! The list of built-in laws (`wmr_controllers::builtin_laws!`), the catalog and the C ABI
//! agree: every built-in law the catalog registers is in the list (or is one of the std-only
//! laws of wmr-laws named here), every law of the list is in the catalog, and every law of the
//! list has its constructor in the committed header (or is named here, with the reason it has
//! no C handle); the header has no constructor the list does not give. Likewise every
//! `[estimator]` plug-in of the catalog has its `wmr_<type>_new` in the header (the estimator
//! tests run each example through it), and the header no other.

use std::collections::BTreeSet;
use wmr_core::catalog::{self, Kind};

/// Laws of wmr-laws that are not in the list of wmr-controllers: they need std.
const STD_ONLY: [(Kind, &str); 1] = [
    // A QP over the horizon, solved with faer or clarabel.
    (Kind::KinematicLaw, "ltv_mpc"),
];

/// Laws of the list without a C handle.
const NO_C_HANDLE: [&str; 1] = [
    // Drives a velocity-input plant: the C ABI's setups are torque-driven robots.
    "passthrough",
];

/// (kind, tag, C constructor) of every law of the list.
macro_rules! listed {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident, c { $($kc:ident $(: $kr:ident(C))?, $kf:ident, $kw:literal)? },
                   $ks:literal, $ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident, c { $($dc:ident $(: $dr:ident(C))?, $df:ident, $dw:literal)? },
                 $ds:literal, $de:tt;)* }) => {
        vec![
            $((Kind::KinematicLaw, $kt, [$(stringify!($kf))?].first().copied()),)*
            $((Kind::DynamicLaw, $dt, [$(stringify!($df))?].first().copied()),)*
        ]
    };
}

fn list() -> Vec<(Kind, &'static str, Option<&'static str>)> {
    wmr_controllers::builtin_laws!(listed)
}

/// The `wmr_<law>_new` functions the committed header declares.
fn header_constructors() -> BTreeSet<String> {
    include_str!("../include/wmr.h")
        .split("wmr_")
        .skip(1)
        .filter_map(|rest| {
            let name = &rest[..rest.find('(')?];
            let plain = name.chars().all(|c| c.is_ascii_lowercase() || c == '_');
            (plain && name.ends_with("_new")).then(|| format!("wmr_{name}"))
        })
        .collect()
}

#[test]
fn the_catalog_is_the_list_and_the_std_only_laws() {
    // Linked for its registrations.
    let _ = wmr_laws::cascade::fuse;
    let catalog: BTreeSet<(Kind, String)> = catalog::plugins()
        .iter()
        .filter(|p| matches!(p.kind, Kind::KinematicLaw | Kind::DynamicLaw))
        .map(|p| (p.kind, p.tag()))
        .collect();
    let mut expected: BTreeSet<(Kind, String)> =
        list().iter().map(|&(k, t, _)| (k, t.to_string())).collect();
    assert_eq!(expected.len(), list().len(), "a tag is listed twice");
    expected.extend(STD_ONLY.map(|(k, t)| (k, t.to_string())));
    assert_eq!(
        catalog, expected,
        "a law registered in the catalog must be in wmr-controllers' builtin_laws! (or be one \
         of STD_ONLY here), and every law of the list must be registered"
    );
}

/// `wmr_<type>_new` of every estimator plug-in of the catalog.
fn estimator_constructors() -> BTreeSet<String> {
    // Linked for its registrations.
    let _ = wmr_sensing::quantize;
    catalog::of_kind(Kind::EstimatorSpec)
        .iter()
        .map(|p| format!("wmr_{}_new", p.tag()))
        .collect()
}

#[test]
fn every_estimator_of_the_catalog_has_its_c_constructor() {
    let estimators = estimator_constructors();
    assert!(estimators.contains("wmr_ekf_new"), "{estimators:?}");
    let header = header_constructors();
    let missing: Vec<&String> = estimators.difference(&header).collect();
    assert!(
        missing.is_empty(),
        "an estimator of the catalog needs its C constructor (capi/src/estimator.rs, its \
         parameter struct in estimator_io.rs, its case in tests/support/estimators.rs): \
         {missing:?}"
    );
}

#[test]
fn every_law_of_the_list_has_its_c_constructor() {
    let mut constructors: BTreeSet<String> = list()
        .iter()
        .filter_map(|&(_, _, f)| f.map(String::from))
        .collect();
    constructors.extend(estimator_constructors());
    assert_eq!(
        header_constructors(),
        constructors,
        "capi/include/wmr.h and the list's `c {{ .. }}` entries disagree (regenerate the header)"
    );
    let without: BTreeSet<&str> = list()
        .iter()
        .filter(|(_, _, f)| f.is_none())
        .map(|&(_, t, _)| t)
        .collect();
    assert_eq!(
        without,
        NO_C_HANDLE.into_iter().collect(),
        "a law of the list without `c {{ WmrFooParams, wmr_foo_new, \"..\" }}` must be named in \
         NO_C_HANDLE with its reason (and only such a law)"
    );
    for (_, tag, f) in list() {
        if let Some(f) = f {
            assert_eq!(f, format!("wmr_{tag}_new"), "the C constructor of `{tag}`");
        }
    }
}
