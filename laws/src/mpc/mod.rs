//! Linear time-varying model-predictive control of the tracking error (Klancar and Skrjanc
//! 2007, "Tracking-error model-based predictive control for mobile robots in real time").

mod prediction;
mod qp;

pub use prediction::{Condensed, Horizon};

use qp::MpcQp;
use serde::{Deserialize, Serialize};
use wmr_controllers::error::{
    finite_each, non_negative_each, positive, positive_each, Field, Rule,
};
use wmr_controllers::{BuildError, Channels, KinematicOutput, Vec2, VelocityCommand};
use wmr_core::{ConfigError, KinematicController, KinematicInput, KinematicLaw, Setup};

/// The longest horizon accepted (steps).
pub const MAX_HORIZON: usize = 60;

/// Parameters of LTV-MPC on the tracking-error model linearized about the reference. With the
/// errors of eq 5 and the inputs `u = (v_r cos e3 - v, w_r - w)`, eq 6 linearizes to
///
/// ```text
/// e' = [[0, w_r, 0], [-w_r, 0, v_r], [0, 0, 0]] e + [[1, 0], [0, 0], [0, 1]] u
/// ```
///
/// discretized by Euler at the prediction step `T` (as in the paper; `T` is a parameter,
/// since a 1 ms control period would make any useful horizon hundreds of steps long) and
/// predicted over `N` steps with the reference velocities extrapolated to first order from
/// `(nu_r, nu_r')` at the sample (the laws see the reference only at `t_k`). Each control
/// sample (period `h`) solves
///
/// ```text
/// min sum_{j=1..N} e_j' Q e_j + sum_{j=0..N-1} u_j' R u_j
/// s.t. v_min <= v_j <= v_max, w_min <= w_j <= w_max,
///      |v_j - v_{j-1}| <= a_max T, |w_j - w_{j-1}| <= alpha_max T
///      |v_0 - v_last| <= a_max h, |w_0 - w_last| <= alpha_max h    (last: previous command)
/// ```
///
/// with `v_j = v_r,j cos e3 - u1_j` (the heading error frozen at its current value) and
/// `w_j = w_r,j - u2_j`, condensed to a dense QP in `U` (faer) and solved by clarabel, set
/// up once per run and updated per step. The command is the plan's first input; its
/// derivative, which torque laws need, is the plan's first difference `(nu_1 - nu_0) / T`.
/// Per-step cost: O(N^3) to condense plus the interior-point solve (see PERFORMANCE.md).
/// If the QP has no solution (bounds that cannot all hold), the command falls back to the
/// feedforward `(v_r cos e3, w_r)`; channel `mpc_fallback` is 1 on such samples.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LtvMpc {
    /// Horizon `N` (steps), 1..=60.
    pub horizon: usize,
    /// Prediction step `T` (s), > 0 (the horizon spans `N T`).
    pub step: f64,
    /// `Q = diag(q)` on `(e1, e2, e3)`, >= 0.
    pub q: [f64; 3],
    /// `R = diag(r)` on `u`, > 0.
    pub r: [f64; 2],
    /// Bounds on the commanded `v` (m/s).
    pub v_range: [f64; 2],
    /// Bounds on the commanded `w` (rad/s).
    pub w_range: [f64; 2],
    /// Largest `|v'|` (m/s^2) and `|w'|` (rad/s^2) of the command.
    pub accel_max: [f64; 2],
}

impl Default for LtvMpc {
    /// `N = 10` steps of `T = 0.1 s`, `Q = diag(10, 10, 1)`, `R = diag(0.1, 0.1)`, `v` in
    /// [-1, 1] m/s, `w` in [-4, 4] rad/s, `|v'| <= 5 m/s^2`, `|w'| <= 20 rad/s^2`.
    fn default() -> Self {
        Self {
            horizon: 10,
            step: 0.1,
            q: [10.0, 10.0, 1.0],
            r: [0.1, 0.1],
            v_range: [-1.0, 1.0],
            w_range: [-4.0, 4.0],
            accel_max: [5.0, 20.0],
        }
    }
}

/// The running LTV-MPC: the condensed workspace, the solver, bounds and the last command.
pub struct LtvMpcController {
    params: LtvMpc,
    /// Control period.
    h: f64,
    condensed: Condensed,
    qp: MpcQp,
    vr: Vec<f64>,
    wr: Vec<f64>,
    b: Vec<f64>,
    last: Option<Vec2>,
}

/// Constraint rows over `U = (u1_0, u2_0, u1_1, ...)`, in the order [`bounds`] fills them:
/// per step j and channel c, `u_c,j <= .`, `-u_c,j <= .`, then the rate rows
/// `u_c,j - u_c,j-1 <= .`, `-(u_c,j - u_c,j-1) <= .` (for j = 0, `u_c,0` alone).
fn rows(n: usize) -> Vec<Vec<(usize, f64)>> {
    let mut g = Vec::with_capacity(8 * n);
    for j in 0..n {
        for c in 0..2 {
            let k = 2 * j + c;
            g.push(vec![(k, 1.0)]);
            g.push(vec![(k, -1.0)]);
            if j == 0 {
                g.push(vec![(k, 1.0)]);
                g.push(vec![(k, -1.0)]);
            } else {
                g.push(vec![(k, 1.0), (k - 2, -1.0)]);
                g.push(vec![(k, -1.0), (k - 2, 1.0)]);
            }
        }
    }
    g
}

impl LtvMpc {
    /// Checks every parameter; the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        if self.horizon == 0 || self.horizon > MAX_HORIZON {
            return Err(BuildError::Parameter {
                field: Field::key("horizon"),
                rule: Rule::Count {
                    what: "the horizon (steps)",
                    value: self.horizon as u64,
                    min: 1,
                    max: MAX_HORIZON as u64,
                },
            });
        }
        non_negative_each("q", &self.q, "a state weight")?;
        positive_each(
            "r",
            &self.r,
            "an input weight (R must be positive definite)",
        )?;
        for (name, [lo, hi]) in [("v_range", self.v_range), ("w_range", self.w_range)] {
            finite_each(name, &[lo, hi])?;
            if lo >= hi {
                return Err(BuildError::Parameter {
                    field: Field::key(name),
                    rule: Rule::Interval {
                        what: "a command range",
                        low: lo,
                        high: hi,
                    },
                });
            }
        }
        positive_each("accel_max", &self.accel_max, "a command rate limit")?;
        positive(Field::key("step"), self.step, "the prediction step (s)").map(|_| ())
    }
}

#[typetag::serde(name = "ltv_mpc")]
impl KinematicLaw for LtvMpc {
    fn build(&self, setup: &Setup) -> Result<Box<dyn KinematicController>, ConfigError> {
        self.check()?;
        let n = self.horizon;
        let mut condensed = Condensed::new(n, self.step, self.q, self.r);
        let zeros = vec![0.0; n];
        condensed.update(
            [0.0; 3],
            &Horizon {
                vr: &zeros,
                wr: &zeros,
            },
        );
        let g = rows(n);
        let b = vec![1.0; g.len()];
        let qp = MpcQp::build(&condensed.p, &g, &b)
            .map_err(|e| ConfigError::whole(format!("clarabel setup failed: {e}")))?;
        Ok(Box::new(LtvMpcController {
            params: self.clone(),
            h: setup.control_period,
            condensed,
            qp,
            vr: vec![0.0; n],
            wr: vec![0.0; n],
            b,
            last: None,
        }))
    }
}

impl LtvMpcController {
    /// Right-hand sides of [`rows`]: `c_j = (v_r,j cos e3, w_r,j)` are the inputs' offsets
    /// (`nu_j = c_j - u_j`), `last` the previous command.
    fn bounds(&mut self, cos_e3: f64, last: Vec2) {
        let p = &self.params;
        let lim = [p.v_range, p.w_range];
        let mut prev = [0.0; 2];
        let mut k = 0;
        for j in 0..p.horizon {
            let c = [self.vr[j] * cos_e3, self.wr[j]];
            for ch in 0..2 {
                // lo <= c - u <= hi  <=>  c - hi <= u <= c - lo.
                self.b[k] = c[ch] - lim[ch][0];
                self.b[k + 1] = -(c[ch] - lim[ch][1]);
                // |nu_j - nu_{j-1}| <= step with nu_j = c_j - u_j:
                // u_j - u_{j-1} <= d + step and -(u_j - u_{j-1}) <= step - d,
                // d = c_j - c_{j-1} (for j = 0: c_0 - last, with u_{-1} = 0).
                let (d, step) = if j == 0 {
                    (c[ch] - last[ch], p.accel_max[ch] * self.h)
                } else {
                    (c[ch] - prev[ch], p.accel_max[ch] * p.step)
                };
                self.b[k + 2] = d + step;
                self.b[k + 3] = step - d;
                k += 4;
            }
            prev = c;
        }
    }
}

const CHANNELS: [&str; 1] = ["mpc_fallback"];

impl KinematicController for LtvMpcController {
    fn command(&mut self, input: &KinematicInput) -> KinematicOutput {
        let r = input.reference;
        let e = input.error;
        let c3 = e.e3.cos();
        let (n, step) = (self.params.horizon, self.params.step);
        for j in 0..n {
            let t = j as f64 * step;
            self.vr[j] = r.nu[0] + t * r.nu_dot[0];
            self.wr[j] = r.nu[1] + t * r.nu_dot[1];
        }
        self.condensed.update(
            [e.e1, e.e2, e.e3],
            &Horizon {
                vr: &self.vr,
                wr: &self.wr,
            },
        );
        let last = self.last.unwrap_or(input.nu);
        self.bounds(c3, last);
        // The plan's first two inputs; without a solution (infeasible bounds, say) zeros,
        // i.e. the feedforward.
        let mut u = [0.0; 4];
        let solved = match self
            .qp
            .solve(&self.condensed.p, &self.condensed.lin, &self.b)
        {
            Some(x) => {
                let k = x.len().min(4);
                u[..k].copy_from_slice(&x[..k]);
                true
            }
            None => false,
        };
        let nu = |j: usize| Vec2::new(self.vr[j] * c3 - u[2 * j], self.wr[j] - u[2 * j + 1]);
        let nu0 = nu(0);
        let nu_c_dot = if n > 1 {
            (nu(1) - nu0) / step
        } else {
            Vec2::new(r.nu_dot[0] * c3, r.nu_dot[1])
        };
        self.last = Some(nu0);
        KinematicOutput {
            command: VelocityCommand {
                nu_c: nu0,
                nu_c_dot,
            },
            channels: Channels::new(&CHANNELS, [if solved { 0.0 } else { 1.0 }]),
        }
    }
}

wmr_core::register_plugin!(KinematicLaw,
    "LTV model-predictive control of the tracking error (Klancar and Skrjanc 2007): horizon N, weights Q, R, bounds on v, w and their rates; condensed with faer, solved by clarabel; channel mpc_fallback",
    "ltv_mpc" => LtvMpc::default());
