//! The `perfect` estimator: the laws see the full-state measurement as it is (today's loop,
//! where the `gaussian` sensor gives the true state, optionally noisy and delayed).

use super::{Estimate, Estimator, Measurements};
use crate::signal::{Pose, Vec2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// Parameters of the pass-through estimator: none. It needs a full-state measurement
/// ([`Measurements::state`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields)
)]
pub struct Perfect {}

impl Perfect {
    /// The estimator, starting from `pose` and `nu` (what it gives until a measurement comes).
    pub fn build(&self, pose: Pose, nu: Vec2) -> PerfectEstimator {
        let initial = Estimate {
            pose,
            nu,
            pose_covariance: None,
        };
        PerfectEstimator {
            initial,
            last: initial,
        }
    }
}

/// The running pass-through estimator: the last full-state measurement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PerfectEstimator {
    initial: Estimate,
    last: Estimate,
}

impl Estimator for PerfectEstimator {
    #[inline]
    fn estimate(&mut self, _t: f64, measured: &Measurements) -> Estimate {
        if let Some((pose, nu)) = measured.state {
            self.last.pose = pose;
            self.last.nu = nu;
        }
        self.last
    }

    fn reset(&mut self) {
        self.last = self.initial;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_the_state_through_and_holds_it_between_measurements() {
        let mut e = Perfect {}.build(Pose::new(1.0, 2.0, 3.0), Vec2::new(0.1, 0.2));
        let none = Measurements::default();
        assert_eq!(e.estimate(0.0, &none).pose, Pose::new(1.0, 2.0, 3.0));
        let m = Measurements {
            state: Some((Pose::new(4.0, 5.0, 6.0), Vec2::new(0.7, 0.8))),
            ..Measurements::default()
        };
        let got = e.estimate(0.1, &m);
        assert_eq!(
            (got.pose, got.nu),
            (Pose::new(4.0, 5.0, 6.0), Vec2::new(0.7, 0.8))
        );
        assert_eq!(e.estimate(0.2, &none).pose.x, 4.0, "held");
        e.reset();
        assert_eq!(e.estimate(0.3, &none).pose.x, 1.0, "reset to the start");
    }
}
