//! The estimators of `wmr-controllers` as `[estimator]` plug-ins: `perfect`, `odometry`,
//! `ekf`, each declaring the measurements it needs.

use serde::{Deserialize, Serialize};
use wmr_controllers::{Ekf, Geometry, Odometry, Perfect};
use wmr_core::error::ConfigError;
use wmr_core::sensing::{Estimator, EstimatorSetup, EstimatorSpec, SensorKind};

/// An estimator's parameters of `wmr-controllers` (`Perfect`, `Odometry`, `Ekf`) as the
/// plug-in a scenario's `[estimator]` names by its `type`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Spec<P>(pub P);

/// The nominal wheel geometry of the plant, or the refusal naming the estimator.
fn geometry(setup: &EstimatorSetup, name: &str) -> Result<Geometry, ConfigError> {
    setup.nominal.as_ref().map(Geometry::of).ok_or_else(|| {
        ConfigError::whole(format!(
            "the `{name}` estimator turns wheel angles into motion with the plant's nominal \
             wheel radius and half-track, but the plant has no nominal model; use a \
             wheeled plant such as `differential_drive`, or `type = \"perfect\"`"
        ))
    })
}

#[typetag::serde(name = "perfect")]
impl EstimatorSpec for Spec<Perfect> {
    fn needs(&self) -> &'static [SensorKind] {
        &[SensorKind::State]
    }

    fn build(&self, setup: &EstimatorSetup) -> Result<Box<dyn Estimator + Send>, ConfigError> {
        Ok(Box::new(self.0.build(setup.initial.pose, setup.initial.nu)))
    }
}

#[typetag::serde(name = "odometry")]
impl EstimatorSpec for Spec<Odometry> {
    fn needs(&self) -> &'static [SensorKind] {
        if self.0.use_gyro {
            &[SensorKind::WheelAngles, SensorKind::Gyro]
        } else {
            &[SensorKind::WheelAngles]
        }
    }

    fn build(&self, setup: &EstimatorSetup) -> Result<Box<dyn Estimator + Send>, ConfigError> {
        let g = geometry(setup, "odometry")?;
        let (x, h) = (setup.initial, setup.control_period);
        Ok(Box::new(self.0.build(h, g, x.pose, x.nu)?))
    }
}

#[typetag::serde(name = "ekf")]
impl EstimatorSpec for Spec<Ekf> {
    fn needs(&self) -> &'static [SensorKind] {
        &[
            SensorKind::WheelAngles,
            SensorKind::Gyro,
            SensorKind::PoseFix,
        ]
    }

    fn build(&self, setup: &EstimatorSetup) -> Result<Box<dyn Estimator + Send>, ConfigError> {
        self.0.check()?;
        let g = geometry(setup, "ekf")?;
        let (x, h) = (setup.initial, setup.control_period);
        Ok(Box::new(self.0.build(h, g, x.pose, x.nu)?))
    }
}

wmr_core::register_plugin!(EstimatorSpec,
    "the full-state measurement as it is (today's loop); needs a `gaussian` sensor",
    "perfect" => Spec(Perfect {}));
wmr_core::register_plugin!(EstimatorSpec,
    "dead reckoning from encoder increments by exact circular arcs, the heading from the gyro with use_gyro; needs `encoders` (and `gyro`)",
    "odometry" => Spec(Odometry { use_gyro: false }),
    "odometry_gyro" => Spec(Odometry { use_gyro: true }));
wmr_core::register_plugin!(EstimatorSpec,
    "EKF over (x, y, phi, v, w, gyro bias): unicycle prediction, encoder (v, w), gyro and late pose-fix updates (re-propagated); needs `encoders`, `gyro`, `pose_fix`",
    "ekf" => Spec(Ekf::default()));

#[cfg(test)]
mod tests {
    use super::*;
    use wmr_controllers::NominalModel;
    use wmr_core::PlantState;

    fn setup(nominal: Option<NominalModel>) -> EstimatorSetup {
        EstimatorSetup {
            control_period: 1e-3,
            nominal,
            initial: PlantState::default(),
        }
    }

    #[test]
    fn needs_and_refusals_name_what_is_missing() {
        assert_eq!(Spec(Perfect {}).needs(), [SensorKind::State]);
        assert_eq!(Spec(Odometry { use_gyro: true }).needs().len(), 2);
        let e = Spec(Odometry::default()).build(&setup(None)).err().unwrap();
        assert!(e.to_string().contains("no nominal model"), "{e}");
        let paper = NominalModel::differential_drive(4.0, 3.75, 0.03, 0.15);
        let bad = Ekf {
            pose_std: [0.01, 0.0, 0.01],
            ..Ekf::default()
        };
        let e = Spec(bad).build(&setup(Some(paper))).err().unwrap();
        assert_eq!(e.field(), "pose_std[1]");
        assert!(Spec(Ekf::default()).build(&setup(Some(paper))).is_ok());
    }
}
