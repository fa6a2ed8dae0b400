//! Every sensor and estimator typetag registers is in the catalog (registered at the foot of
//! its file), and every catalog example loads back from its TOML table.

use wmr_core::catalog::{examples, of_kind, Kind};
use wmr_core::sensing::{EstimatorSpec, Sensor};
use wmr_sensing as _;

/// The tags typetag knows for `T`, read off the refusal of an unknown one.
fn registered<T: serde::de::DeserializeOwned>() -> Vec<String> {
    let mut t = toml::Table::new();
    t.insert("type".into(), "no-such-plugin".into());
    let e = match toml::Value::Table(t).try_into::<T>() {
        Ok(_) => panic!("an unknown tag loaded"),
        Err(e) => e.to_string(),
    };
    let expected = e.split("expected").nth(1).unwrap_or_default();
    let mut tags: Vec<String> = expected
        .lines()
        .next()
        .unwrap_or_default()
        .split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect();
    tags.sort();
    tags
}

#[test]
fn sensors_and_estimators_are_in_the_catalog_and_their_examples_load() {
    let sensors = ["encoders", "gaussian", "gyro", "pose_fix"];
    let estimators = ["ekf", "odometry", "perfect"];
    for (kind, tags, want) in [
        (Kind::Sensor, registered::<Box<dyn Sensor>>(), &sensors[..]),
        (
            Kind::EstimatorSpec,
            registered::<Box<dyn EstimatorSpec>>(),
            &estimators[..],
        ),
    ] {
        let listed: Vec<String> = of_kind(kind).iter().map(|p| p.tag()).collect();
        assert_eq!(listed, tags, "{kind:?}: catalog vs typetag");
        assert_eq!(listed, want, "{kind:?}");
    }
    let s = examples::<Box<dyn Sensor>>(Kind::Sensor).unwrap();
    assert!(s.iter().all(|(_, s)| s.validate().is_ok()));
    let e = examples::<Box<dyn EstimatorSpec>>(Kind::EstimatorSpec).unwrap();
    assert_eq!(e.len(), 4, "perfect, odometry, odometry_gyro, ekf");
}
