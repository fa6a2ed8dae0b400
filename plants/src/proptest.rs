//! Proptest strategies over physically bounded differential-drive robots (feature
//! `proptest`): nominal parameters of small indoor robots, and actual plants that differ
//! from them by a bounded relative mismatch.

use crate::{ActualParameters, DifferentialDrive, NominalParameters};
use ::proptest::prelude::*;

/// `m` in [2, 10] kg, `I` in [1, 8] kg m^2, `r` in [0.02, 0.1] m, `b` in [0.1, 0.4] m.
pub fn nominal_parameters() -> impl Strategy<Value = NominalParameters> {
    (2.0..=10.0, 1.0..=8.0, 0.02..=0.1, 0.1..=0.4).prop_map(
        |(mass, inertia, wheel_radius, half_track)| NominalParameters {
            mass,
            inertia,
            wheel_radius,
            half_track,
        },
    )
}

/// A robot whose actual mass and inertia differ from the nominal ones by a factor in
/// `[1 - max_relative, 1 + max_relative]` each (constant in time); `r` and `b` are known
/// exactly. The robustness set is `mismatched(0.5)`.
pub fn mismatched(max_relative: f64) -> impl Strategy<Value = DifferentialDrive> {
    let f = (1.0 - max_relative)..=(1.0 + max_relative);
    (nominal_parameters(), f.clone(), f).prop_map(|(nominal, fm, fi)| {
        let mut actual = ActualParameters::from(nominal);
        actual.mass = (nominal.mass * fm).into();
        actual.inertia = (nominal.inertia * fi).into();
        DifferentialDrive {
            nominal,
            actual,
            torque_limit: None,
            wheel_inertia: 0.0,
            friction: None,
        }
    })
}
