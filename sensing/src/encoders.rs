//! The `encoders` sensor: each wheel's cumulative angle as an incremental encoder reads it,
//! the whole counts below the true angle.

use serde::{Deserialize, Serialize};
use std::f64::consts::TAU;
use wmr_core::error::ConfigError;
use wmr_core::sensing::{Measurements, Sensor, SensorKind, SensorRun, Truth};
use wmr_core::Vec2;

/// The largest counts per revolution accepted (a 24-bit absolute encoder on the wheel).
pub const MAX_COUNTS: u32 = 1 << 24;

/// Wheel encoders: `[[sensors]] type = "encoders"`. The reading of a wheel at true angle
/// `theta` (rad) is `floor(theta / q) q` with `q = 2 pi / counts_per_revolution`, so that
/// `0 <= theta - reading < q`; noise-free (an encoder miscounts only by slip of its own,
/// which the wheel-ground slip of the plant already covers).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Encoders {
    /// Counts per wheel revolution (after any quadrature decoding and gear), 1 to 2^24.
    pub counts_per_revolution: u32,
}

/// The angle (rad) of the whole counts below `theta`, with `2 pi / counts` per count:
/// `0 <= theta - quantize(theta, counts) < 2 pi / counts` (the product `n q` rounded, the
/// count corrected by one where rounding crossed a count).
#[inline]
pub fn quantize(theta: f64, counts: u32) -> f64 {
    let q = TAU / f64::from(counts);
    let mut n = (theta / q).floor();
    if n * q > theta {
        n -= 1.0;
    }
    if (n + 1.0) * q <= theta {
        n += 1.0;
    }
    n * q
}

#[typetag::serde(name = "encoders")]
impl Sensor for Encoders {
    fn kind(&self) -> SensorKind {
        SensorKind::WheelAngles
    }

    fn needs_wheels(&self) -> bool {
        true
    }

    fn validate(&self) -> Result<(), ConfigError> {
        if (1..=MAX_COUNTS).contains(&self.counts_per_revolution) {
            Ok(())
        } else {
            Err(ConfigError::at(
                "counts_per_revolution",
                format!(
                    "must be 1..={MAX_COUNTS}, got {}; give the encoder's counts per wheel \
                     revolution",
                    self.counts_per_revolution
                ),
            ))
        }
    }

    fn start(&self, _h: f64) -> Box<dyn SensorRun> {
        Box::new(*self)
    }

    /// Noise-free: nothing to seed.
    fn reseed(&mut self, _seed: u64) {}
}

impl SensorRun for Encoders {
    #[inline]
    fn measure(&mut self, truth: &Truth, out: &mut Measurements) {
        let (a, n) = (truth.wheel_angles, self.counts_per_revolution);
        out.wheel_angles = Some(Vec2::new(quantize(a[0], n), quantize(a[1], n)));
    }
}

wmr_core::register_plugin!(Sensor,
    "wheel encoders: each wheel's angle floored to whole counts, 2 pi / counts_per_revolution rad each",
    "encoders" => Encoders { counts_per_revolution: 1024 });

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn the_reading_is_within_one_count_below_the_truth(
            theta in -1e5f64..1e5, counts in 1u32..=MAX_COUNTS,
        ) {
            let q = TAU / f64::from(counts);
            let m = quantize(theta, counts);
            prop_assert!(theta - m >= 0.0 && theta - m < q, "{theta} -> {m}, q = {q}");
            // A whole number of counts.
            let n = m / q;
            prop_assert!((n - n.round()).abs() <= 1e-9 * n.abs().max(1.0));
        }
    }

    #[test]
    fn exact_multiples_and_wheels() {
        // 4 counts: q = pi / 2. pi / 2 reads pi / 2 (not one below), just under reads 0.
        assert_eq!(quantize(TAU / 4.0, 4), TAU / 4.0);
        assert_eq!(quantize(TAU / 4.0 - 1e-12, 4), 0.0);
        assert_eq!(quantize(-0.1, 4), -TAU / 4.0);
        let mut e = Encoders {
            counts_per_revolution: 4,
        };
        let mut out = Measurements::default();
        let truth = Truth {
            wheel_angles: Vec2::new(3.2, -0.1),
            ..Truth::default()
        };
        e.measure(&truth, &mut out);
        assert_eq!(out.wheel_angles, Some(Vec2::new(TAU / 2.0, -TAU / 4.0)));
        assert!(e.needs_wheels());
        e.counts_per_revolution = 0;
        assert_eq!(e.validate().unwrap_err().field(), "counts_per_revolution");
    }
}
