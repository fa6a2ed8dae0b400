//! The sensing of one run: its sensors and estimator, checked against the plant and each
//! other once, then stepped at every control sample.

use super::{EstimatorSetup, EstimatorSpec, Sensor, SensorRun, Truth};
use crate::disturbance::Perturbation;
use crate::error::ConfigError;
use crate::plant::{Dynamics, Plant, PlantState};
use wmr_controllers::{Estimate, Estimator, Measurements, Vec2};

/// A scenario's sensing, borrowed: the `[[sensors]]` and the `[estimator]`. Both empty (the
/// default) leaves the laws on the `[sim.sensor]` measurement.
#[derive(Clone, Copy, Debug, Default)]
pub struct Sensing<'a> {
    /// The sensors, in the scenario's order.
    pub sensors: &'a [Box<dyn Sensor>],
    /// The estimator that turns their measurements into what the laws see.
    pub estimator: Option<&'a dyn EstimatorSpec>,
}

impl Sensing<'_> {
    /// Whether the scenario configures sensing (else the laws see `[sim.sensor]`'s state).
    pub fn is_configured(&self) -> bool {
        !self.sensors.is_empty() || self.estimator.is_some()
    }

    /// Whether a sensor reads the wheels, so that the simulator integrates their angles.
    pub fn needs_wheels(&self) -> bool {
        self.sensors.iter().any(|s| s.needs_wheels())
    }

    /// Checks the sensors and the estimator for control period `h` (s) (`legacy_ideal`:
    /// whether `[sim.sensor]` is off), each within its section, and that they fit
    /// together and fit the plant: an estimator is given, every measurement it needs has a
    /// sensor, a sensor that reads the wheels has a plant with wheels, every sensor can run at
    /// the control period, and the estimator builds for the plant.
    pub fn check<P: Plant + ?Sized>(
        &self,
        plant: &P,
        h: f64,
        legacy_ideal: bool,
    ) -> Result<(), ConfigError> {
        if !self.is_configured() {
            return Ok(());
        }
        if !legacy_ideal {
            return Err(ConfigError::at(
                "sim.sensor",
                "a scenario with [[sensors]] or an [estimator] measures through them; remove \
                 [sim.sensor] (its noise and delay are the `gaussian` sensor's)",
            ));
        }
        let wheels = plant
            .wheel_speeds(
                0.0,
                &PlantState::default(),
                &vec![0.0; plant.internal_names().len()],
            )
            .is_some();
        for (i, s) in self.sensors.iter().enumerate() {
            let within = |e: ConfigError| e.within(&format!("sensors[{i}]"));
            s.validate().map_err(within)?;
            s.check_period(h).map_err(within)?;
            if s.needs_wheels() && !wheels {
                return Err(ConfigError::at(
                    "type",
                    format!(
                        "this sensor reads the wheels, and the plant has none it can read; use \
                         a plant with wheels (`differential_drive`, `slip_drive`, ...) or \
                         remove the sensor ({})",
                        s.kind().describe()
                    ),
                )
                .within(&format!("sensors[{i}]")));
            }
        }
        let Some(estimator) = self.estimator else {
            return Err(ConfigError::at(
                "estimator",
                "[[sensors]] need an [estimator] to turn their measurements into the state the \
                 laws see; add one (`type = \"perfect\"`, `\"odometry\"` or `\"ekf\"`)",
            ));
        };
        for need in estimator.needs() {
            if !self.sensors.iter().any(|s| s.kind() == *need) {
                return Err(ConfigError::at(
                    "type",
                    format!(
                        "this estimator needs {}, and no sensor of the scenario gives it; add \
                         that sensor or choose another estimator",
                        need.describe()
                    ),
                )
                .within("estimator"));
            }
        }
        estimator
            .build(&EstimatorSetup {
                control_period: h,
                nominal: plant.nominal_model(),
                initial: PlantState::default(),
            })
            .map(|_| ())
            .map_err(|e| e.within("estimator"))
    }

    /// Starts the sensors and builds the estimator for a run (allocated here, once). `None`
    /// when the scenario configures no sensing. Call after [`Sensing::check`].
    pub fn start(&self, setup: &EstimatorSetup) -> Result<Option<SensingRun>, ConfigError> {
        let Some(spec) = self.estimator else {
            return Ok(None);
        };
        Ok(Some(SensingRun {
            sensors: self
                .sensors
                .iter()
                .map(|s| s.start(setup.control_period))
                .collect(),
            estimator: spec.build(setup).map_err(|e| e.within("estimator"))?,
        }))
    }
}

/// The running sensors and estimator of one run.
pub struct SensingRun {
    sensors: Vec<Box<dyn SensorRun>>,
    estimator: Box<dyn Estimator + Send>,
}

impl SensingRun {
    /// Every sensor measures `truth`; the estimator makes the state the laws see of it.
    #[inline]
    pub fn step(&mut self, truth: &Truth) -> Estimate {
        let mut m = Measurements::default();
        for s in &mut self.sensors {
            s.measure(truth, &mut m);
        }
        self.estimator.estimate(truth.t, &m)
    }
}

/// The truth at a sample for a plant whose wheel angles, when integrated, follow its `n`
/// internal states in `z`.
#[inline]
pub fn truth<P: Plant + ?Sized>(
    plant: &P,
    k: u64,
    t: f64,
    x: &PlantState,
    z: &[f64],
    n: usize,
) -> Truth {
    let (wheel_angles, wheel_speeds) = if z.len() >= n + 2 {
        (
            Vec2::new(z[n], z[n + 1]),
            plant.wheel_speeds(t, x, &z[..n]).unwrap_or_default(),
        )
    } else {
        (Vec2::zeros(), Vec2::zeros())
    };
    Truth {
        k,
        t,
        pose: x.pose,
        nu: x.nu,
        wheel_angles,
        wheel_speeds,
    }
}

/// A plant whose wheels' angles the simulator integrates after its own `n` internal states
/// (`theta' = omega`, from [`Plant::wheel_speeds`]), for sensors that read them.
pub struct WithWheelAngles<'a, P: ?Sized> {
    /// The plant.
    pub plant: &'a P,
    /// How many internal states it has itself.
    pub n: usize,
}

impl<P: Plant + ?Sized> Dynamics for WithWheelAngles<'_, P> {
    #[inline]
    fn rates(
        &self,
        t: f64,
        x: &PlantState,
        z: &[f64],
        u: &Vec2,
        d: &Perturbation,
        dz: &mut [f64],
    ) -> PlantState {
        let n = self.n;
        let f = self.plant.derivative(t, x, &z[..n], u, d, &mut dz[..n]);
        let w = self.plant.wheel_speeds(t, x, &z[..n]).unwrap_or_default();
        dz[n] = w[0];
        dz[n + 1] = w[1];
        f
    }
}
