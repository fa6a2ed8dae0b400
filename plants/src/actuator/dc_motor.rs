//! A geared, brushed DC motor per wheel, with its armature circuit and an inner current loop
//! (or none: the law commands volts). See docs/model.md, "Actuators".

use super::Command;
use serde::{Deserialize, Serialize};
use wmr_core::error::{non_negative, positive, ConfigError, Field};
use wmr_core::plant::unknown_parameter;
use wmr_core::{Actuator, CommandPath, InputKind, UncertainParameters, Vec2};

/// How the law's command becomes the armature voltage.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Control {
    /// The law commands torque; the current follows `i = tau / (N k_t)` instantly (no
    /// inductance), within what the voltage limit allows at the wheel's speed,
    /// `(-V - k_e N omega) / R <= i <= (V - k_e N omega) / R`. No internal states.
    #[default]
    Ideal,
    /// The law commands torque; a current PI `u = kp (i* - i) + ki xi`, `xi' = i* - i`
    /// (`i* = tau / (N k_t)`), saturates at the voltage limit; its integrator stops while
    /// the voltage is saturated and the error would drive it further (conditional
    /// integration). States `i_r, i_l, xi_r, xi_l`.
    Pi,
    /// The law commands the armature voltage (`InputKind::Voltage`), clamped each sample to
    /// the voltage limit. States `i_r, i_l`.
    Voltage,
}

/// The current loop's default bandwidth (rad/s): `kp = L w_i`, `ki = R w_i` cancel the
/// armature pole `-R/L` and leave the closed loop `i / i* = w_i / (s + w_i)`.
pub const DEFAULT_CURRENT_BANDWIDTH: f64 = 1000.0;

/// A geared DC motor on each wheel (SI units; the defaults a small 12 V robot motor):
///
/// ```text
/// L i' = u - R i - k_e N omega                     (armature; omega the wheel speed)
/// tau  = N k_t i - b omega - c tanh(omega / omega_c)   (on the wheel)
/// ```
///
/// with the rotor's inertia `J_m` reflected through the gear onto the wheel's axle as
/// `N^2 J_m`. The applied voltage never exceeds `voltage_limit`. Explicit RK4 is stable on
/// the armature only while `dt R / L` (and `dt w_i` with the PI) stays below about 2.8:
/// take `dt` well under `L / R`. Every field has the default of [`DcMotor::default`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DcMotor {
    /// `R`, armature resistance (ohm), > 0.
    pub resistance: f64,
    /// `L`, armature inductance (H), > 0.
    pub inductance: f64,
    /// `k_t`, torque constant (N m / A), > 0.
    pub torque_constant: f64,
    /// `k_e`, back-EMF constant (V s / rad), > 0 (equal to `k_t` in SI for an ideal motor).
    pub back_emf_constant: f64,
    /// `N`, gear ratio (motor turns per wheel turn), > 0.
    pub gear_ratio: f64,
    /// `J_m`, rotor inertia (kg m^2), >= 0; the wheel sees `N^2 J_m`.
    pub rotor_inertia: f64,
    /// `b`, viscous friction at the wheel (N m s / rad), >= 0.
    pub viscous_friction: f64,
    /// `c`, Coulomb friction at the wheel (N m), >= 0.
    pub coulomb_friction: f64,
    /// `omega_c`, the wheel speed over which Coulomb friction turns on (rad/s), > 0.
    pub coulomb_speed: f64,
    /// `V`, the largest armature voltage (V), > 0.
    pub voltage_limit: f64,
    /// What the law commands and how the current follows.
    #[serde(default)]
    pub control: Control,
    /// The current PI's proportional gain (V / A), `control = "pi"` only; default `L w_i`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kp: Option<f64>,
    /// The current PI's integral gain (V / (A s)), `control = "pi"` only; default `R w_i`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ki: Option<f64>,
    /// Transport delay and rate limit on the command.
    #[serde(default, skip_serializing_if = "super::passes")]
    pub command: Command,
}

impl Default for DcMotor {
    /// A small robot motor: 12 V, R = 1.5 ohm, L = 1 mH, k_t = k_e = 0.03, N = 20, J_m =
    /// 2e-6 kg m^2 (stall 4.8 N m, no-load 20 rad/s at the wheel), b = 1e-3 N m s, c = 0.01
    /// N m over 0.1 rad/s, ideal current control.
    fn default() -> Self {
        Self {
            resistance: 1.5,
            inductance: 1e-3,
            torque_constant: 0.03,
            back_emf_constant: 0.03,
            gear_ratio: 20.0,
            rotor_inertia: 2e-6,
            viscous_friction: 1e-3,
            coulomb_friction: 0.01,
            coulomb_speed: 0.1,
            voltage_limit: 12.0,
            control: Control::Ideal,
            kp: None,
            ki: None,
            command: Command::default(),
        }
    }
}

impl DcMotor {
    /// The back-EMF `k_e N omega` (V) at wheel speed `omega`.
    #[inline]
    fn emf(&self, omega: f64) -> f64 {
        self.back_emf_constant * self.gear_ratio * omega
    }

    /// The wheel torque `N k_t i - b omega - c tanh(omega / omega_c)` (N m).
    #[inline]
    fn wheel_torque(&self, i: f64, omega: f64) -> f64 {
        self.gear_ratio * self.torque_constant * i
            - self.viscous_friction * omega
            - self.coulomb_friction * (omega / self.coulomb_speed).tanh()
    }

    /// The current the torque `tau` asks for, `tau / (N k_t)` (A).
    #[inline]
    fn current_for(&self, tau: f64) -> f64 {
        tau / (self.gear_ratio * self.torque_constant)
    }

    /// The PI gains `(kp, ki)`, given or the default bandwidth's.
    fn gains(&self) -> (f64, f64) {
        let w = DEFAULT_CURRENT_BANDWIDTH;
        (
            self.kp.unwrap_or(self.inductance * w),
            self.ki.unwrap_or(self.resistance * w),
        )
    }

    /// For wheel `k`: the armature voltage and current, writing the states' derivatives.
    #[inline]
    fn wheel(&self, k: usize, u: f64, omega: f64, z: &[f64], dz: &mut [f64]) -> (f64, f64) {
        let (r, v_max) = (self.resistance, self.voltage_limit);
        let e = self.emf(omega);
        match self.control {
            Control::Ideal => {
                let (lo, hi) = ((-v_max - e) / r, (v_max - e) / r);
                // Comparisons rather than clamp: a non-finite speed gives NaN, not a panic.
                let i = self.current_for(u).max(lo).min(hi);
                (r * i + e, i)
            }
            Control::Voltage => {
                let i = z[k];
                dz[k] = (u - r * i - e) / self.inductance;
                (u, i)
            }
            Control::Pi => {
                let (kp, ki) = self.gains();
                let (i, xi) = (z[k], z[2 + k]);
                let error = self.current_for(u) - i;
                let wanted = kp * error + ki * xi;
                let v = wanted.max(-v_max).min(v_max);
                let winding = (wanted > v_max && error > 0.0) || (wanted < -v_max && error < 0.0);
                dz[2 + k] = if winding { 0.0 } else { error };
                dz[k] = (v - r * i - e) / self.inductance;
                (v, i)
            }
        }
    }
}

#[typetag::serde(name = "dc_motor")]
impl Actuator for DcMotor {
    #[inline]
    fn torque(&self, _t: f64, u: &Vec2, omega: &Vec2, z: &[f64], dz: &mut [f64]) -> Vec2 {
        Vec2::from_fn(|k, _| {
            let (_, i) = self.wheel(k, u[k], omega[k], z, dz);
            self.wheel_torque(i, omega[k])
        })
    }

    fn input_kind(&self) -> InputKind {
        match self.control {
            Control::Voltage => InputKind::Voltage,
            Control::Ideal | Control::Pi => InputKind::Torque,
        }
    }

    fn internal_names(&self) -> Vec<&'static str> {
        match self.control {
            Control::Ideal => Vec::new(),
            Control::Voltage => vec!["i_r", "i_l"],
            Control::Pi => vec!["i_r", "i_l", "xi_r", "xi_l"],
        }
    }

    fn command_path(&self) -> CommandPath {
        self.command.path()
    }

    /// A commanded voltage is clamped to the voltage limit; a torque passes.
    #[inline]
    fn actuate(&self, u: &Vec2) -> Vec2 {
        match self.control {
            Control::Voltage => {
                let v = self.voltage_limit;
                Vec2::new(u[0].clamp(-v, v), u[1].clamp(-v, v))
            }
            Control::Ideal | Control::Pi => *u,
        }
    }

    fn rotor_inertia(&self) -> f64 {
        self.gear_ratio * self.gear_ratio * self.rotor_inertia
    }

    /// The armature voltages `u_r, u_l` (V), the wheel torques, and with ideal control (no
    /// current states) the currents `i_r, i_l` (A).
    fn output_names(&self) -> Vec<&'static str> {
        let mut names = vec!["voltage_r", "voltage_l", "wheel_torque_r", "wheel_torque_l"];
        if self.control == Control::Ideal {
            names.extend(["i_r", "i_l"]);
        }
        names
    }

    fn outputs(&self, _t: f64, u: &Vec2, omega: &Vec2, z: &[f64], out: &mut [f64]) {
        let mut dz = [0.0; 4];
        for k in 0..2 {
            let (v, i) = self.wheel(k, u[k], omega[k], z, &mut dz);
            out[k] = v;
            out[2 + k] = self.wheel_torque(i, omega[k]);
            if self.control == Control::Ideal {
                out[4 + k] = i;
            }
        }
    }

    fn validate(&self) -> Result<(), ConfigError> {
        let k = Field::key;
        positive(
            k("resistance"),
            self.resistance,
            "the armature resistance (ohm)",
        )?;
        positive(
            k("inductance"),
            self.inductance,
            "the armature inductance (H)",
        )?;
        positive(
            k("torque_constant"),
            self.torque_constant,
            "the torque constant (N m/A)",
        )?;
        positive(
            k("back_emf_constant"),
            self.back_emf_constant,
            "the back-EMF constant (V s/rad)",
        )?;
        positive(k("gear_ratio"), self.gear_ratio, "the gear ratio")?;
        non_negative(
            k("rotor_inertia"),
            self.rotor_inertia,
            "the rotor inertia (kg m^2)",
        )?;
        non_negative(
            k("viscous_friction"),
            self.viscous_friction,
            "the viscous friction (N m s/rad)",
        )?;
        non_negative(
            k("coulomb_friction"),
            self.coulomb_friction,
            "the Coulomb friction (N m)",
        )?;
        positive(
            k("coulomb_speed"),
            self.coulomb_speed,
            "the Coulomb friction's speed scale (rad/s)",
        )?;
        positive(
            k("voltage_limit"),
            self.voltage_limit,
            "the voltage limit (V)",
        )?;
        for (name, gain) in [("kp", self.kp), ("ki", self.ki)] {
            let Some(g) = gain else { continue };
            if self.control != Control::Pi {
                return Err(ConfigError::at(
                    name,
                    "a current-loop gain is used only with control = \"pi\"; remove it or set \
                     control = \"pi\"",
                ));
            }
            positive(k(name), g, "the current-loop gain")?;
        }
        self.command.validate().map_err(|e| e.within("command"))
    }

    fn uncertain(&mut self) -> Option<&mut dyn UncertainParameters> {
        Some(self)
    }
}

impl UncertainParameters for DcMotor {
    /// The electrical and friction constants (the rotor inertia is put on the wheels once,
    /// when the plant is built, so it is not among them).
    fn names(&self) -> &'static [&'static str] {
        &[
            "resistance",
            "inductance",
            "torque_constant",
            "back_emf_constant",
            "viscous_friction",
            "coulomb_friction",
            "voltage_limit",
            "delay",
        ]
    }

    /// The PI's default gains stay those of the configured motor: the controller is tuned
    /// once, the motor then varies.
    fn scale(&mut self, name: &str, factor: f64) -> Result<(), ConfigError> {
        if self.control == Control::Pi {
            let (kp, ki) = self.gains();
            (self.kp, self.ki) = (Some(kp), Some(ki));
        }
        let p = match name {
            "resistance" => &mut self.resistance,
            "inductance" => &mut self.inductance,
            "torque_constant" => &mut self.torque_constant,
            "back_emf_constant" => &mut self.back_emf_constant,
            "viscous_friction" => &mut self.viscous_friction,
            "coulomb_friction" => &mut self.coulomb_friction,
            "voltage_limit" => &mut self.voltage_limit,
            "delay" => return self.command.scale_delay(factor),
            _ => return Err(unknown_parameter(name, self.names())),
        };
        *p *= factor;
        Ok(())
    }
}

wmr_core::register_plugin!(Actuator,
    "a geared DC motor per wheel: L i' = u - R i - k_e N omega, tau = N k_t i - b omega - c tanh(omega/omega_c), a voltage limit, ideal or PI current control or voltage input",
    "dc_motor" => DcMotor::default(),
    "dc_motor_pi" => DcMotor { control: Control::Pi, ..DcMotor::default() },
    "dc_motor_voltage" => DcMotor { control: Control::Voltage, ..DcMotor::default() });
