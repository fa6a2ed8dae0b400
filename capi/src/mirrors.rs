//! The C parameter structs of the built-in laws, each tied to the parameter type of
//! `wmr-controllers` it mirrors by a `From` (or `TryFrom`, where a C kind field can hold a
//! value out of range) conversion and the [`Mirror`] trait the constructors use, and back by a
//! `From` conversion (parameters to C struct, which the ABI tests use on the catalog's
//! examples). A law of the list marked `repr(C)` (plain `f64` and `[f64; 2]` fields) has no
//! mirror: its C struct is its parameter type itself, under the list's C name.

use crate::codes::*;
use wmr_controllers::{
    Asmdc, Backstepping, Build, BuildError, ComputedTorque, Field, PurePursuit, Rule, Smdc,
    SuperTwisting, Switching,
};

/// A C parameter struct: the law of `wmr-controllers` it mirrors, and the conversion (with the
/// checks only the C side needs: its kind fields).
pub(crate) trait Mirror {
    /// The parameters it converts to, which build the controller.
    type Law: Build;
    /// The parameters, or the refusal of a kind field (naming it).
    fn law(&self) -> Result<Self::Law, BuildError>;
}

/// For each C struct, its `From` conversion to the parameters, field by field (the names are
/// the same on both sides), and its [`Mirror`] through it.
macro_rules! mirror_from {
    ($($c:ty => $law:ident { $($field:ident),+ }),+ $(,)?) => {$(
        impl From<&$c> for $law {
            fn from(p: &$c) -> Self {
                $law { $($field: p.$field),+ }
            }
        }

        impl From<$law> for $c {
            fn from(p: $law) -> Self {
                Self { $($field: p.$field),+ }
            }
        }

        impl Mirror for $c {
            type Law = $law;
            fn law(&self) -> Result<$law, BuildError> {
                Ok(self.into())
            }
        }
    )+};
}

mirror_from!(
    WmrBacksteppingParams => Backstepping { k1, k2, k3 },
    WmrPurePursuitParams => PurePursuit { lookahead, k_s },
    WmrAsmdcParams => Asmdc { beta, eps, rho, gamma0, sigma, dead_zone },
    WmrSuperTwistingParams => SuperTwisting { beta, k1, k2 },
    WmrComputedTorqueParams => ComputedTorque { kp, ki },
);

/// The laws of the list marked `repr(C)`: the C name of each is its parameter type, which is
/// its own [`Mirror`]; and the C names and parameter types of them all, for the header.
macro_rules! direct {
    (kinematic { $($kt:literal : $kp:ty, $kplugin:ident,
                   c { $($kc:ident $(: $kr:ident(C))?, $kf:ident, $kw:literal)? }, $ks:literal, $ke:tt;)* }
     dynamic { $($dt:literal : $dp:ty, $dplugin:ident,
                 c { $($dc:ident $(: $dr:ident(C))?, $df:ident, $dw:literal)? }, $ds:literal, $de:tt;)* }) => {
        $($($(direct!(@one $kr, $kc, $kp, $kt);)?)?)*
        $($($(direct!(@one $dr, $dc, $dp, $dt);)?)?)*

        /// (C name, Rust parameter type) of every law exposed directly.
        pub(crate) const DIRECT: &[(&str, &str)] = &[
            $($($((stringify!($kc), direct!(@name $kr, $kp)),)?)?)*
            $($($((stringify!($dc), direct!(@name $dr, $dp)),)?)?)*
        ];
    };
    (@one repr, $c:ident, $p:ty, $tag:literal) => {
        #[doc = concat!("The parameters of `", $tag, "` as C sees them: their own `#[repr(C)]` type.")]
        pub type $c = $p;

        impl Mirror for $c {
            type Law = $c;
            fn law(&self) -> Result<$c, BuildError> {
                Ok(*self)
            }
        }
    };
    (@name repr, $p:ty) => {
        stringify!($p)
    };
}

wmr_controllers::builtin_laws!(direct);

impl Mirror for WmrSmdcParams {
    type Law = Smdc;
    fn law(&self) -> Result<Smdc, BuildError> {
        self.try_into()
    }
}

/// Gains of the backstepping kinematic law of eq 7:
/// `v_c = v_r cos e3 + k1 e1`, `w_c = w_r + k2 v_r e2 + k3 v_r sin e3`.
/// The paper's: k1 = 10, k2 = 25, k3 = 10. Channel: `L1` (eq 28).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrBacksteppingParams {
    /// Gain on the longitudinal error `e1` (1/s), > 0.
    pub k1: f64,
    /// Gain on the lateral error `e2` (1/m^2), > 0.
    pub k2: f64,
    /// Gain on the heading error `e3` (1/m), > 0.
    pub k3: f64,
}

/// Parameters of pure pursuit: steer along the arc through a goal point `lookahead` ahead of
/// the reference robot. Channel: `kappa`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrPurePursuitParams {
    /// Look-ahead distance `L` (m), > 0.
    pub lookahead: f64,
    /// Along-track gain `k_s` (1/s), >= 0.
    pub k_s: f64,
}

/// Parameters of sliding-mode dynamic control, eq 22 (sgn) or eq 23 (atan boundary layer):
/// `s = e_c + beta int e_c`, `tau = E0^-1 [nu_c' + beta e_c + K o(s)]`.
/// The paper's Fig. 3: beta = 5, k = (2, 2), sgn. Channels: `s1`, `s2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrSmdcParams {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Switching gain `K = diag(k[0], k[1])` (m/s^2, rad/s^2), > 0.
    pub k: [f64; 2],
    /// `WMR_SWITCHING_SGN` or `WMR_SWITCHING_ATAN` (error field `switching`).
    pub switching: u32,
    /// Boundary-layer width per channel (m/s, rad/s), > 0, read with `WMR_SWITCHING_ATAN`
    /// only (error field `switching.eps[i]`).
    pub eps: [f64; 2],
}

/// Parameters of adaptive sliding-mode dynamic control, eqs 24-25 (the paper's proposal):
/// `tau = E0^-1 [nu_c' + beta e_c + gamma_hat o(s)]`, `gamma_hat_i' = rho_i s_i o_i`.
/// The paper's Fig. 4: beta = 5, eps = 0.05, rho = 50, gamma0 = 0, sigma = dead_zone = 0.
/// Channels: `s1`, `s2`, `gamma1`, `gamma2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrAsmdcParams {
    /// Sliding-surface gain `beta` of eq 14 (1/s), > 0.
    pub beta: f64,
    /// Boundary-layer width `eps_i` (m/s, rad/s), > 0.
    pub eps: [f64; 2],
    /// Adaptation gain `rho_i` of eq 24, > 0.
    pub rho: [f64; 2],
    /// Initial adaptive gain `gamma_hat(0)` (m/s^2, rad/s^2), >= 0.
    pub gamma0: [f64; 2],
    /// Leakage rate `sigma_i` (1/s), >= 0; 0 (the paper) disables it.
    pub sigma: [f64; 2],
    /// Dead-zone half-width on `|s_i|`, >= 0; 0 (the paper) disables it.
    pub dead_zone: [f64; 2],
}

/// Parameters of super-twisting control on the PI surface of eq 14:
/// `tau = E0^-1 [nu_c' + beta e_c + k1 |s|^(1/2) sgn(s) + v]`, `v' = k2 sgn(s)`.
/// Channels: `s1`, `s2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrSuperTwistingParams {
    /// Sliding-surface gain `beta` (1/s), > 0.
    pub beta: f64,
    /// Gain of the square-root term per channel, > sqrt(k2).
    pub k1: [f64; 2],
    /// Gain of the integrated sign per channel, > 0.
    pub k2: [f64; 2],
}

/// Parameters of computed-torque control with PI velocity feedback:
/// `tau = E0^-1 (nu_c' + Kp e_c + Ki int e_c)`. Channels: `ec1`, `ec2`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrComputedTorqueParams {
    /// Proportional gain per channel (1/s), > 0.
    pub kp: [f64; 2],
    /// Integral gain per channel (1/s^2), >= 0.
    pub ki: [f64; 2],
}

/// The optional speed-dependent motor limit of the torque QP:
/// `|tau_i| <= stall_torque (1 - |omega_i| / free_speed)`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrMotorParams {
    /// Non-zero: the motor line applies; 0: only `tau_max` limits the torque.
    pub enabled: i32,
    /// Torque at zero speed (N m), in [`WMR_TORQUE_MIN`, `WMR_TORQUE_MAX`] = [1e-6, 1e7] when
    /// enabled (error field `motor.stall_torque`).
    pub stall_torque: f64,
    /// No-load wheel speed (rad/s), in [`WMR_FREE_SPEED_MIN`, `WMR_FREE_SPEED_MAX`] =
    /// [1e-3, 1e6] when enabled (error field `motor.free_speed`).
    pub free_speed: f64,
}

/// Parameters of the torque-limited sliding law: the inner law's desired acceleration
/// `a_des`, shaped by the exact box QP
/// `min ||E0 tau - a_des||^2_W + lambda ||tau||^2` s.t. `|tau_i| <= l_i`, with anti-windup
/// (the inner law's integrators freeze while a limit is active). Channels: the inner law's
/// then `saturated`. Errors in the inner law's parameters name them under `law.`
/// (`law.rho[1]`).
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WmrTorqueQpParams {
    /// `WMR_INNER_SMDC` or `WMR_INNER_ASMDC` (error field `inner`).
    pub inner: u32,
    /// The inner SMDC, read when `inner == WMR_INNER_SMDC`.
    pub smdc: WmrSmdcParams,
    /// The inner ASMDC, read when `inner == WMR_INNER_ASMDC`.
    pub asmdc: WmrAsmdcParams,
    /// Torque limit per wheel (N m), in [`WMR_TORQUE_MIN`, `WMR_TORQUE_MAX`] = [1e-6, 1e7].
    pub tau_max: f64,
    /// Optional motor torque-speed line.
    pub motor: WmrMotorParams,
    /// `W = diag(weights)` on the acceleration error, each in [`WMR_WEIGHT_MIN`,
    /// `WMR_WEIGHT_MAX`] = [1e-6, 1e6] (1, 1 is the usual choice).
    pub weights: [f64; 2],
    /// Torque regularization `lambda`, in [0, `WMR_LAMBDA_MAX`] = [0, 1e6]; 0 keeps the law
    /// exact while no limit is active.
    pub lambda: f64,
    /// `WMR_QP_SOLVER_EXACT` (error field `solver`).
    pub solver: u32,
}

impl TryFrom<&WmrSmdcParams> for Smdc {
    type Error = BuildError;
    fn try_from(p: &WmrSmdcParams) -> Result<Smdc, BuildError> {
        let switching = match p.switching {
            WMR_SWITCHING_SGN => Switching::Sgn,
            WMR_SWITCHING_ATAN => Switching::Atan { eps: p.eps },
            other => {
                return Err(unknown_kind(
                    Field::key("switching"),
                    "the switching kind (WMR_SWITCHING_SGN = 0, WMR_SWITCHING_ATAN = 1)",
                    other,
                    1,
                ))
            }
        };
        Ok(Smdc {
            beta: p.beta,
            k: p.k,
            switching,
        })
    }
}

impl From<Smdc> for WmrSmdcParams {
    fn from(p: Smdc) -> Self {
        let (switching, eps) = match p.switching {
            Switching::Sgn => (WMR_SWITCHING_SGN, [0.0; 2]),
            Switching::Atan { eps } => (WMR_SWITCHING_ATAN, eps),
        };
        Self {
            beta: p.beta,
            k: p.k,
            switching,
            eps,
        }
    }
}

/// A kind value outside `0..=max`, refused like a parameter.
pub(crate) fn unknown_kind(field: Field, what: &'static str, value: u32, max: u64) -> BuildError {
    BuildError::Parameter {
        field,
        rule: Rule::Count {
            what,
            value: u64::from(value),
            min: 0,
            max,
        },
    }
}
