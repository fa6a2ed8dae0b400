//! Disturbances, at either entry point of the plant (docs/model.md): the lumped acceleration `delta` of eq 19
//! (`nu' = E tau + delta`) or a wheel torque `tau_d` (`nu' = E (tau + tau_d)`).

use crate::error::{finite, finite_each, ConfigError, Field};
use dyn_clone::DynClone;
use serde::{Deserialize, Serialize};
use std::fmt::Debug;
use wmr_controllers::Vec2;

/// Where a disturbance enters the plant.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Level {
    /// `delta = (d_v, d_w)` added to `nu'` (m/s^2, rad/s^2): eq 19, the paper's choice.
    #[default]
    Acceleration,
    /// `tau_d = (tau_dr, tau_dl)` added to the wheel torques (N m).
    Torque,
}

impl Level {
    /// The name used in scenario files.
    pub fn name(self) -> &'static str {
        match self {
            Level::Acceleration => "acceleration",
            Level::Torque => "torque",
        }
    }
}

/// The sum of all disturbances at one time, per entry point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Perturbation {
    /// `delta` of eq 19 (m/s^2, rad/s^2).
    pub accel: Vec2,
    /// `tau_d`, wheel torques (N m).
    pub torque: Vec2,
}

impl Perturbation {
    /// Sums every disturbance at time `t` (the plant integrator calls this at each RK4 stage).
    #[inline]
    pub fn at(disturbances: &[Box<dyn Disturbance>], t: f64) -> Self {
        let mut p = Perturbation::default();
        for d in disturbances {
            let v = d.value(t);
            match d.level() {
                Level::Acceleration => p.accel += v,
                Level::Torque => p.torque += v,
            }
        }
        p
    }
}

/// An exogenous signal acting on the plant. Only [`Disturbance::value`] and
/// [`Disturbance::level`] are required.
#[typetag::serde(tag = "type")]
pub trait Disturbance: DynClone + Debug + Send + Sync {
    /// Entry point of the signal.
    fn level(&self) -> Level;
    /// The signal at time `t` (s), in the units of its [`Level`].
    fn value(&self, t: f64) -> Vec2;
    /// Checks every parameter; the error names the field.
    fn validate(&self) -> Result<(), ConfigError> {
        Ok(())
    }

    /// Opt-in capability for uncertainty studies: how a Monte Carlo study varies this
    /// signal. `None` (the default): the disturbance cannot be varied, and a study that
    /// asks to vary it is refused.
    fn variable(&mut self) -> Option<&mut dyn Variable> {
        None
    }
}

dyn_clone::clone_trait_object!(Disturbance);

/// A disturbance whose amplitude, frequency and onset an uncertainty study may vary. See
/// [`Disturbance::variable`].
pub trait Variable {
    /// Applies one variation to the signal's parameters.
    fn vary(&mut self, variation: &Variation);
}

/// One Monte Carlo variation of a disturbance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variation {
    /// Factor on every amplitude (and bias).
    pub amplitude: f64,
    /// Factor on every frequency.
    pub frequency: f64,
    /// Added to the onset time (s).
    pub onset_shift: f64,
}

/// Per channel `i`: `bias_i + sin_i sin(omega_i t) + cos_i cos(omega_i t)` for `t > onset`,
/// 0 before. The paper's disturbance (section 4) is `onset = 10`, `omega = (3, 3)`,
/// `sin = (2, 0)`, `cos = (0, 2)` at acceleration level: `delta = (2 sin 3t, 2 cos 3t)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    #[serde(default)]
    /// Where the signal enters ([`Level`]): the torques or the velocities.
    pub level: Level,
    /// The signal is zero for `t <= onset` (s).
    #[serde(default)]
    pub onset: f64,
    /// Angular frequency per channel (rad/s).
    #[serde(default)]
    pub omega: [f64; 2],
    /// Sine amplitude per channel.
    #[serde(default)]
    pub sin: [f64; 2],
    /// Cosine amplitude per channel.
    #[serde(default)]
    pub cos: [f64; 2],
    /// Constant offset per channel.
    #[serde(default)]
    pub bias: [f64; 2],
}

impl Default for Harmonic {
    fn default() -> Self {
        Self {
            level: Level::Acceleration,
            onset: 10.0,
            omega: [3.0, 3.0],
            sin: [2.0, 0.0],
            cos: [0.0, 2.0],
            bias: [0.0, 0.0],
        }
    }
}

#[typetag::serde(name = "harmonic")]
impl Disturbance for Harmonic {
    fn level(&self) -> Level {
        self.level
    }

    #[inline]
    fn value(&self, t: f64) -> Vec2 {
        if t <= self.onset {
            return Vec2::zeros();
        }
        let sc0 = (self.omega[0] * t).sin_cos();
        // One sine-cosine pair serves both channels when they share a frequency (the paper's).
        let sc1 = if self.omega[1] == self.omega[0] {
            sc0
        } else {
            (self.omega[1] * t).sin_cos()
        };
        let ch = |i: usize, (s, c): (f64, f64)| self.bias[i] + self.sin[i] * s + self.cos[i] * c;
        Vec2::new(ch(0, sc0), ch(1, sc1))
    }

    fn validate(&self) -> Result<(), ConfigError> {
        finite(Field::key("onset"), self.onset)?;
        finite_each("omega", &self.omega)?;
        finite_each("sin", &self.sin)?;
        finite_each("cos", &self.cos)?;
        finite_each("bias", &self.bias)?;
        Ok(())
    }

    fn variable(&mut self) -> Option<&mut dyn Variable> {
        Some(self)
    }
}

impl Variable for Harmonic {
    /// Amplitudes and bias times `amplitude`, frequencies times `frequency`, onset moved by
    /// `onset_shift`.
    fn vary(&mut self, v: &Variation) {
        for i in 0..2 {
            self.sin[i] *= v.amplitude;
            self.cos[i] *= v.amplitude;
            self.bias[i] *= v.amplitude;
            self.omega[i] *= v.frequency;
        }
        self.onset += v.onset_shift;
    }
}

crate::register_plugin!(Disturbance, "per channel bias + sin sin(omega t) + cos cos(omega t) after an onset, at acceleration (eq 19) or torque level",
    "harmonic" => Harmonic::default());

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_disturbance_values() {
        let d: Vec<Box<dyn Disturbance>> = vec![Box::new(Harmonic::default())];
        assert_eq!(Perturbation::at(&d, 10.0).accel, Vec2::zeros());
        let t = 12.3;
        let p = Perturbation::at(&d, t);
        assert!((p.accel[0] - 2.0 * (3.0 * t).sin()).abs() < 1e-15);
        assert!((p.accel[1] - 2.0 * (3.0 * t).cos()).abs() < 1e-15);
        assert_eq!(p.torque, Vec2::zeros());
    }

    #[test]
    fn levels_are_summed_separately() {
        let d: Vec<Box<dyn Disturbance>> = vec![
            Box::new(Harmonic {
                level: Level::Torque,
                onset: 0.0,
                bias: [1.0, -1.0],
                ..Default::default()
            }),
            Box::new(Harmonic {
                level: Level::Torque,
                onset: 0.0,
                omega: [0.0; 2],
                sin: [0.0; 2],
                cos: [0.5, 0.5],
                bias: [0.0; 2],
            }),
        ];
        let p = Perturbation::at(&d, 1.0);
        assert_eq!(p.accel, Vec2::zeros());
        let expect = Vec2::new(1.0 + 2.0 * 3f64.sin() + 0.5, -1.0 + 2.0 * 3f64.cos() + 0.5);
        assert!((p.torque - expect).norm() < 1e-14);
    }
}
