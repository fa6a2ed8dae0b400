//! Linear time-varying model-predictive control of the tracking error (Klancar and Skrjanc
//! 2007, "Tracking-error model-based predictive control for mobile robots in real time").

mod prediction;
mod qp;
pub mod structured;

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
/// `w_j = w_r,j - u2_j`, condensed to a dense QP in `U`. The default solver, `structured`
/// ([`structured`]), condenses in O(N^2) and solves by a warm-started primal active set,
/// allocation-free, to a primal feasibility of 1e-9 (a few microseconds at N = 10); on
/// hitting its iteration cap (4N + 20) it keeps its best feasible plan, channel
/// `mpc_capped` is 1 and the run counts the sample as a fallback. `solver = "clarabel"` condenses with faer (O(N^3)) and solves with
/// clarabel's interior point at 1e-12, the reference option. The command is the plan's first
/// input; its derivative, which torque laws need, is the plan's first difference
/// `(nu_1 - nu_0) / T`. If the QP has no solution (bounds that cannot all hold), the command
/// falls back to the feedforward `(v_r cos e3, w_r)`; channel `mpc_fallback` is 1 on such
/// samples and the run counts them. Each weight times `8 N (1 + T)^2` must be finite (the
/// QP's sums stay finite).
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
    /// The QP solver: `structured` (our own, the default) or `clarabel` (the reference).
    #[serde(default)]
    pub solver: MpcSolver,
}

/// Which solver an [`LtvMpc`] uses for its QP.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MpcSolver {
    /// O(N^2) condensing and a warm-started primal active set ([`structured::Solver`]).
    #[default]
    Structured,
    /// faer condensing and clarabel's interior point, set up once per run.
    Clarabel,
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
            solver: MpcSolver::Structured,
        }
    }
}

/// The running LTV-MPC: the solver with its workspace, the reference velocities along the
/// horizon and the last command.
pub struct LtvMpcController {
    params: LtvMpc,
    /// Control period.
    h: f64,
    backend: Backend,
    vr: Vec<f64>,
    wr: Vec<f64>,
    last: Option<Vec2>,
    fallbacks: u64,
}

/// A solver and what it needs per step.
enum Backend {
    Structured(Box<structured::Solver>),
    Clarabel {
        condensed: Box<Condensed>,
        qp: Box<MpcQp>,
        b: Vec<f64>,
    },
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
    /// Refuses a weight so large that the QP's sums overflow: the condensed Hessian adds up
    /// to `N` stage weights times `(1 + T)^2`-sized factors, so each of `q` and `r` times
    /// `8 N (1 + T)^2` must stay finite. Weights only matter through their ratios, so the fix
    /// is to scale `Q` and `R` down together.
    fn check_weights(&self) -> Result<(), ConfigError> {
        let growth = 8.0 * self.horizon as f64 * (1.0 + self.step).powi(2);
        for (name, w) in [("q", &self.q[..]), ("r", &self.r[..])] {
            if let Some(i) = w.iter().position(|x| !(x * growth).is_finite()) {
                return Err(ConfigError::at_element(
                    name,
                    i,
                    format!(
                        "{:e} overflows the QP's arithmetic (times 8 N (1 + T)^2, its sums are \
                         not finite); the weights only matter through their ratios, so scale \
                         q and r down together",
                        w[i]
                    ),
                ));
            }
        }
        Ok(())
    }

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
        self.check_weights()?;
        let n = self.horizon;
        let backend = match self.solver {
            MpcSolver::Structured => {
                let settings = structured::Settings {
                    horizon: n,
                    step: self.step,
                    control_period: setup.control_period,
                    q: self.q,
                    r: self.r,
                    v_range: self.v_range,
                    w_range: self.w_range,
                    accel_max: self.accel_max,
                    max_iterations: 4 * n + 20,
                };
                let solver = structured::Solver::new(&settings)
                    .map_err(|e| ConfigError::whole(format!("the MPC solver refused: {e}")))?;
                Backend::Structured(Box::new(solver))
            }
            MpcSolver::Clarabel => {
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
                Backend::Clarabel {
                    condensed: Box::new(condensed),
                    qp: Box::new(qp),
                    b,
                }
            }
        };
        Ok(Box::new(LtvMpcController {
            params: self.clone(),
            h: setup.control_period,
            backend,
            vr: vec![0.0; n],
            wr: vec![0.0; n],
            last: None,
            fallbacks: 0,
        }))
    }
}

/// Right-hand sides of [`rows`]: `c_j = (v_r,j cos e3, w_r,j)` are the inputs' offsets
/// (`nu_j = c_j - u_j`), `last` the previous command.
fn bounds(p: &LtvMpc, h: f64, vr: &[f64], wr: &[f64], b: &mut [f64], cos_e3: f64, last: Vec2) {
    let lim = [p.v_range, p.w_range];
    let mut prev = [0.0; 2];
    let mut k = 0;
    for j in 0..p.horizon {
        let c = [vr[j] * cos_e3, wr[j]];
        for ch in 0..2 {
            // lo <= c - u <= hi  <=>  c - hi <= u <= c - lo.
            b[k] = c[ch] - lim[ch][0];
            b[k + 1] = -(c[ch] - lim[ch][1]);
            // |nu_j - nu_{j-1}| <= step with nu_j = c_j - u_j:
            // u_j - u_{j-1} <= d + step and -(u_j - u_{j-1}) <= step - d,
            // d = c_j - c_{j-1} (for j = 0: c_0 - last, with u_{-1} = 0).
            let (d, step) = if j == 0 {
                (c[ch] - last[ch], p.accel_max[ch] * h)
            } else {
                (c[ch] - prev[ch], p.accel_max[ch] * p.step)
            };
            b[k + 2] = d + step;
            b[k + 3] = step - d;
            k += 4;
        }
        prev = c;
    }
}

const CHANNELS: [&str; 2] = ["mpc_fallback", "mpc_capped"];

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
        let last = self.last.unwrap_or(input.nu);
        // The plan's first two inputs; without a solution (infeasible bounds, say) zeros,
        // i.e. the feedforward.
        let mut u = [0.0; 4];
        let (solved, capped) = match &mut self.backend {
            Backend::Structured(solver) => {
                let status = solver.solve(
                    [e.e1, e.e2, e.e3],
                    &self.vr,
                    &self.wr,
                    c3,
                    [last[0], last[1]],
                );
                match status.outcome {
                    structured::Outcome::Solved | structured::Outcome::IterationCap => {
                        let plan = solver.plan();
                        let k = plan.len().min(4);
                        u[..k].copy_from_slice(&plan[..k]);
                        (true, status.outcome == structured::Outcome::IterationCap)
                    }
                    _ => (false, false),
                }
            }
            Backend::Clarabel { condensed, qp, b } => {
                condensed.update(
                    [e.e1, e.e2, e.e3],
                    &Horizon {
                        vr: &self.vr,
                        wr: &self.wr,
                    },
                );
                bounds(&self.params, self.h, &self.vr, &self.wr, b, c3, last);
                match qp.solve(&condensed.p, &condensed.lin, b) {
                    Some(x) => {
                        let k = x.len().min(4);
                        u[..k].copy_from_slice(&x[..k]);
                        (true, false)
                    }
                    None => (false, false),
                }
            }
        };
        // A plan cut by the iteration cap is not the optimum: counted like an infeasible QP,
        // so a run that caps at most samples is `degraded`.
        if !solved || capped {
            self.fallbacks += 1;
        }
        let nu = |j: usize| Vec2::new(self.vr[j] * c3 - u[2 * j], self.wr[j] - u[2 * j + 1]);
        let nu0 = nu(0);
        let nu_c_dot = if n > 1 {
            (nu(1) - nu0) / step
        } else {
            Vec2::new(r.nu_dot[0] * c3, r.nu_dot[1])
        };
        self.last = Some(nu0);
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        KinematicOutput {
            command: VelocityCommand {
                nu_c: nu0,
                nu_c_dot,
            },
            channels: Channels::new(&CHANNELS, [flag(!solved), flag(capped)]),
        }
    }

    fn fallbacks(&self) -> u64 {
        self.fallbacks
    }
}

wmr_core::register_plugin!(KinematicLaw,
    "LTV model-predictive control of the tracking error (Klancar and Skrjanc 2007): horizon N, weights Q, R, bounds on v, w and their rates; our structured active-set solver or clarabel; channels mpc_fallback, mpc_capped",
    "ltv_mpc" => LtvMpc::default());
