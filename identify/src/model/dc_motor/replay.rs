//! The body replayed on a log's inputs with the identified parameters, for the fit of `v`
//! and `w` (docs/model.md, "Identification of DC motors and slip", eqs D3 and S3): driven by
//! the measured motor currents (the DC-motor model, the body rolling without slip) or by the
//! measured wheel speeds through the floor's linear traction (the slip model), simulated by
//! [`crate::method::output_error::simulate`].

use crate::identification::OutputFit;
use crate::method::output_error::{simulate, Output, OutputErrorModel};
use crate::signal::Signal;
use wmr_plants::Friction;

/// What drives the body.
pub enum Body<'a> {
    /// Motor torques `N k_t i - b omega - c tanh(omega / omega_c)` on wheels rolling at
    /// `omega = (v +- b w) / r`, against the body's own friction; parameters `(m, I, b, c)`.
    Motors {
        /// `N k_t` (N m/A).
        torque_per_amp: f64,
        /// The measured currents (A), held over each step.
        current: [&'a [f64]; 2],
        /// `omega_c` (rad/s).
        coulomb_speed: f64,
        /// The body's friction (the base's).
        friction: &'a Friction,
    },
    /// The floor's pull `C_x (r omega - v -+ b w)` at each wheel, the wheel speeds measured;
    /// parameters `(C_x, m, I)`.
    Traction {
        /// The measured wheel speeds (rad/s), held over each step.
        omega: [&'a [f64]; 2],
    },
}

/// The replay: the drive, the geometry `(r, b, J)`, and the measured velocities (whose first
/// samples start it).
pub struct Replay<'a> {
    /// What drives the body.
    pub body: Body<'a>,
    /// `(r, b, J)`: wheel radius, half-track (m), drive-train inertia (kg m^2).
    pub geometry: (f64, f64, f64),
    /// The measured forward velocity (m/s).
    pub v: &'a [f64],
    /// The measured yaw rate (rad/s).
    pub w: &'a [f64],
    /// The log's step (s).
    pub dt: f64,
}

impl Replay<'_> {
    /// The fits of `v` and `w` at `theta` (the body's parameters in [`Body`]'s order).
    pub fn fits(&self, theta: &[f64]) -> Vec<OutputFit> {
        let sim = simulate(self, theta);
        [Signal::V, Signal::W]
            .into_iter()
            .zip([self.v, self.w])
            .zip(sim.outputs)
            .map(|((signal, measured), simulated)| {
                super::stage::output_fit(signal, measured, simulated)
            })
            .collect()
    }
}

impl OutputErrorModel for Replay<'_> {
    fn states(&self) -> usize {
        2
    }

    fn parameters(&self) -> Vec<String> {
        let names: &[&str] = match self.body {
            Body::Motors { .. } => &["mass", "inertia", "viscous_friction", "coulomb_friction"],
            Body::Traction { .. } => &["slip_stiffness", "mass", "inertia"],
        };
        names.iter().map(|n| n.to_string()).collect()
    }

    fn samples(&self) -> usize {
        self.v.len()
    }

    fn dt(&self) -> f64 {
        self.dt
    }

    fn rates(
        &self,
        theta: &[f64],
        x: &[f64],
        k: usize,
        dx: &mut [f64],
        fx: &mut [f64],
        ft: &mut [f64],
    ) {
        let (r, b, j) = self.geometry;
        let (v, w) = (x[0], x[1]);
        ft.fill(0.0);
        match &self.body {
            Body::Motors {
                torque_per_amp,
                current,
                coulomb_speed,
                friction,
            } => {
                // (r m + 2 J / r) v' = N k_t (i_r + i_l) - b_m (omega_r + omega_l)
                //   - c (T_r + T_l) - r F_f(v), and the difference likewise (eq D3).
                let [m, inertia, b_m, c] = [theta[0], theta[1], theta[2], theta[3]];
                let (m_v, m_w) = (r * m + 2.0 * j / r, r * inertia + 2.0 * j * b * b / r);
                let (o_r, o_l) = ((v + b * w) / r, (v - b * w) / r);
                let (t_r, t_l) = ((o_r / coulomb_speed).tanh(), (o_l / coulomb_speed).tanh());
                let (d_r, d_l) = (
                    (1.0 - t_r * t_r) / coulomb_speed,
                    (1.0 - t_l * t_l) / coulomb_speed,
                );
                let (f_v, f_w) = friction.resist(v, w);
                let slope = |d: f64, c: f64, speed: f64, x: f64| {
                    d + c * (1.0 - (x / speed).tanh().powi(2)) / speed
                };
                let df_v = slope(
                    friction.viscous_v,
                    friction.coulomb_v,
                    friction.coulomb_speed_v,
                    v,
                );
                let df_w = slope(
                    friction.viscous_w,
                    friction.coulomb_w,
                    friction.coulomb_speed_w,
                    w,
                );
                let (i_r, i_l) = (current[0][k], current[1][k]);
                let sum =
                    torque_per_amp * (i_r + i_l) - b_m * (o_r + o_l) - c * (t_r + t_l) - r * f_v;
                let diff = torque_per_amp * (i_r - i_l) - b_m * (o_r - o_l) - c * (t_r - t_l);
                let (a_v, a_w) = (sum / m_v, (b * diff - r * f_w) / m_w);
                dx[0] = a_v;
                dx[1] = a_w;
                fx[0] = (-2.0 * b_m / r - c * (d_r + d_l) / r - r * df_v) / m_v;
                fx[1] = -c * (d_r - d_l) * b / r / m_v;
                fx[2] = -b * c * (d_r - d_l) / r / m_w;
                fx[3] = (-2.0 * b * b * b_m / r - b * b * c * (d_r + d_l) / r - r * df_w) / m_w;
                // ft rows: v' then w', columns (m, I, b_m, c).
                ft[0] = -a_v * r / m_v;
                ft[2] = -(o_r + o_l) / m_v;
                ft[3] = -(t_r + t_l) / m_v;
                ft[5] = -a_w * r / m_w;
                ft[6] = -b * (o_r - o_l) / m_w;
                ft[7] = -b * (t_r - t_l) / m_w;
            }
            Body::Traction { omega } => {
                // m v' = C_x (r (omega_r + omega_l) - 2 v), I w' = b C_x (r (omega_r -
                // omega_l) - 2 b w) (eq S3, the lateral velocity neglected).
                let [c_x, m, inertia] = [theta[0], theta[1], theta[2]];
                let (s_v, s_w) = (
                    r * (omega[0][k] + omega[1][k]) - 2.0 * v,
                    r * (omega[0][k] - omega[1][k]) - 2.0 * b * w,
                );
                let (a_v, a_w) = (c_x * s_v / m, b * c_x * s_w / inertia);
                dx[0] = a_v;
                dx[1] = a_w;
                fx[0] = -2.0 * c_x / m;
                fx[1] = 0.0;
                fx[2] = 0.0;
                fx[3] = -2.0 * b * b * c_x / inertia;
                // ft rows: v' then w', columns (C_x, m, I).
                ft[0] = s_v / m;
                ft[1] = -a_v / m;
                ft[3] = b * s_w / inertia;
                ft[5] = -a_w / inertia;
            }
        }
    }

    fn initial(&self, _theta: &[f64], x0: &mut [f64], s0: &mut [f64]) {
        x0[0] = self.v.first().copied().unwrap_or(0.0);
        x0[1] = self.w.first().copied().unwrap_or(0.0);
        s0.fill(0.0);
    }

    fn outputs(&self) -> Vec<Output<'_>> {
        vec![
            Output {
                state: 0,
                measured: self.v,
                weight: 1.0,
            },
            Output {
                state: 1,
                measured: self.w,
                weight: 1.0,
            },
        ]
    }
}
