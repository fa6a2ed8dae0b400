//! The `ekf` estimator: an extended Kalman filter over the pose, the body velocity, the
//! gyro's bias and the wheels' odometer, fusing encoders, gyro and late pose fixes (Thrun et
//! al. 2005, ch 3.3; the measurement set of robot_localization's `ekf_node`; latency by
//! re-propagation from a fixed history).

use super::history::{Ring, HISTORY};
use super::{arc_along, check_period, Estimate, Estimator, Geometry, Measurements, PoseFix};
use crate::error::{non_negative, non_negative_each, positive, positive_each, BuildError, Field};
use crate::signal::{wrap_angle, Pose, Vec2};
#[cfg(feature = "serde")]
use serde::{Deserialize, Serialize};

/// The filter's state length: `s = (x, y, phi, v, w, b_g, s_o, psi_o)`.
pub const STATES: usize = 8;
const X: usize = 0;
const Y: usize = 1;
const PHI: usize = 2;
const V: usize = 3;
const W: usize = 4;
const B: usize = 5;
/// The odometer: the distance `s_o` and the turn `psi_o` the wheels report.
const S: usize = 6;
const PSI: usize = 7;

type Vector = [f64; STATES];
type Matrix = [[f64; STATES]; STATES];

/// Parameters of the EKF over `s = (x, y, phi, v, w, b_g, s_o, psi_o)`: pose, body velocity,
/// gyro bias, and the odometer's distance and turn.
///
/// ```text
/// predict:  pose_k = arc(pose_{k-1}, v h, w h),  s_o += v h,  psi_o += w h,
///           v, w, b_g, s_o, psi_o random walks:
///           P = F P F^T + h diag(0, 0, 0, a_v^2, a_w^2, q_b^2, slip_s^2, slip_psi^2)
/// encoders: z = (r (th_r + th_l) / 2, r (th_r - th_l) / (2 b)) = (s_o, psi_o) + n,
///           R = diag(r^2 e^2 / 2, r^2 e^2 / (2 b^2))
/// gyro:     z = w + b_g + n,  R = g^2
/// pose fix: z = (x, y, phi) + n at the sample it was taken,  R = diag(p^2),
///           the heading innovation wrapped to (-pi, pi]
/// ```
///
/// The encoders' absolute readings are fused, not their increments: a reading's error is
/// (nearly) white from sample to sample, while the velocity of two readings' difference has
/// errors that cancel along the run, which a white-noise model would overstate. The odometer
/// starts at the first reading, with the reading's variance.
///
/// Each update is a sequence of scalar updates (exact, the noises being independent) with
/// the symmetric form `P - u u^T / s`, `u = P h^T`, evaluated on one triangle and mirrored.
/// A fix `age` seconds old is fused into the state of the sample `round(age / h)` periods
/// back, kept in a ring of the last [`HISTORY`] samples, which are then re-propagated with
/// their own measurements; an older fix is dropped (and counted). Fixes arrive in the order
/// they were taken (a later one never reaches back past an earlier one).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(Serialize, Deserialize),
    serde(deny_unknown_fields, default)
)]
pub struct Ekf {
    /// Standard deviation `e` of a wheel-angle reading's error (rad), > 0: `q / sqrt(12)` for
    /// the quantization step `q = 2 pi / counts_per_revolution`.
    pub encoder_std: f64,
    /// Standard deviation `g` of the gyro's white noise per sample (rad/s), > 0.
    pub gyro_std: f64,
    /// The gyro bias's random walk `q_b` (rad/s per sqrt(s)), >= 0.
    pub gyro_bias_walk: f64,
    /// Standard deviation `p` of a pose fix's noise: x, y (m), phi (rad), each > 0.
    pub pose_std: [f64; 3],
    /// White-noise accelerations `a_v` (m/s^2 per sqrt(Hz)) and `a_w` (rad/s^2 per
    /// sqrt(Hz)) driving the velocity random walk, each > 0.
    pub acceleration_std: [f64; 2],
    /// Initial standard deviations of `x, y` (m), `phi` (rad), `v` (m/s), `w` (rad/s) and
    /// `b_g` (rad/s), each >= 0.
    pub initial_std: [f64; 6],
    /// How far the wheels' odometer may drift from the body's motion, as random walks on
    /// `s_o` (m per sqrt(s)) and `psi_o` (rad per sqrt(s)), each >= 0: wheel slip. Zero
    /// ties the odometer rigidly to `v` and `w` (rolling wheels).
    pub slip_std: [f64; 2],
}

impl Default for Ekf {
    /// A 1024-count encoder, a consumer MEMS gyro, centimetre pose fixes, a start known to a
    /// centimetre.
    fn default() -> Self {
        Self {
            encoder_std: core::f64::consts::TAU / 1024.0 / crate::math::sqrt(12.0),
            gyro_std: 0.01,
            gyro_bias_walk: 1e-3,
            pose_std: [0.01, 0.01, 0.02],
            acceleration_std: [1.0, 2.0],
            initial_std: [0.01, 0.01, 0.01, 0.05, 0.05, 0.01],
            slip_std: [0.005, 0.01],
        }
    }
}

impl Ekf {
    /// Checks every parameter; the error names the field.
    pub fn check(&self) -> Result<(), BuildError> {
        let noise = "a noise standard deviation";
        positive(Field::key("encoder_std"), self.encoder_std, noise)?;
        positive(Field::key("gyro_std"), self.gyro_std, noise)?;
        non_negative(
            Field::key("gyro_bias_walk"),
            self.gyro_bias_walk,
            "a random walk (rad/s per sqrt(s))",
        )?;
        positive_each("pose_std", &self.pose_std, noise)?;
        positive_each(
            "acceleration_std",
            &self.acceleration_std,
            "a white-noise acceleration",
        )?;
        non_negative_each(
            "initial_std",
            &self.initial_std,
            "an initial standard deviation",
        )?;
        non_negative_each("slip_std", &self.slip_std, "a random walk (per sqrt(s))")
    }

    /// The filter for control period `h` (s) and the nominal `geometry`, starting at `pose`
    /// and `nu` with zero bias and covariance `diag(initial_std^2)`.
    pub fn build(
        &self,
        h: f64,
        geometry: Geometry,
        pose: Pose,
        nu: Vec2,
    ) -> Result<EkfEstimator, BuildError> {
        self.check()?;
        check_period(h)?;
        geometry.check()?;
        let mut covariance = [[0.0; STATES]; STATES];
        for (i, s) in self.initial_std.iter().enumerate() {
            covariance[i][i] = s * s;
        }
        let (r, b, e) = (geometry.wheel_radius, geometry.half_track, self.encoder_std);
        let [a_v, a_w] = self.acceleration_std;
        let initial = Belief {
            state: [pose.x, pose.y, pose.phi, nu[0], nu[1], 0.0, 0.0, 0.0],
            covariance,
            odometer: false,
        };
        let [p_x, p_y, p_phi] = self.pose_std;
        Ok(EkfEstimator {
            model: Model {
                h,
                geometry,
                q: [
                    sq(a_v) * h,
                    sq(a_w) * h,
                    sq(self.gyro_bias_walk) * h,
                    sq(self.slip_std[0]) * h,
                    sq(self.slip_std[1]) * h,
                ],
                r_odometer: [0.5 * sq(r * e), 0.5 * sq(r * e / b)],
                r_gyro: sq(self.gyro_std),
                r_pose: [sq(p_x), sq(p_y), sq(p_phi)],
            },
            initial,
            now: initial,
            history: Ring::new(),
            dropped: 0,
        })
    }
}

/// `x^2`.
#[inline]
fn sq(x: f64) -> f64 {
    x * x
}

/// A state estimate and its covariance.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Belief {
    state: Vector,
    covariance: Matrix,
    /// Whether the odometer states hold a reading yet.
    odometer: bool,
}

/// A sample as the history keeps it, to replay it after a late fix.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Sample {
    /// The belief after the sample's corrections.
    belief: Belief,
    /// The encoders' odometer reading `(s_o, psi_o)`.
    odometer: Option<Vec2>,
    /// The gyro's reading.
    gyro: Option<f64>,
}

/// The filter's models: the period, the geometry and the noises.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Model {
    h: f64,
    geometry: Geometry,
    /// Process noise added per period to `v`, `w`, `b_g`, `s_o`, `psi_o`.
    q: [f64; 5],
    r_odometer: [f64; 2],
    r_gyro: f64,
    r_pose: [f64; 3],
}

impl Model {
    /// `P = F P F^T + Q` and the state moved along its arc over one period. `F` is the
    /// Jacobian of the midpoint form `x += v h cos(phi + w h / 2)` (the arc's chord factor
    /// `sinc(w h / 2)` differs from 1 by `O(h^2)`), applied by its few non-zero entries.
    #[inline]
    // A column of P is read and written across its rows, by index.
    #[allow(clippy::needless_range_loop)]
    fn predict(&self, b: &mut Belief) {
        let h = self.h;
        let s = &mut b.state;
        let (v, w) = (s[V], s[W]);
        let (sn, cs) = crate::math::sin_cos(s[PHI] + 0.5 * w * h);
        let moved = arc_along(&Pose::new(s[X], s[Y], s[PHI]), v * h, w * h, (sn, cs));
        (s[X], s[Y], s[PHI]) = (moved.x, moved.y, moved.phi);
        s[S] += v * h;
        s[PSI] += w * h;
        let vh = v * h;
        let fx = [-vh * sn, h * cs, -0.5 * vh * h * sn];
        let fy = [vh * cs, h * sn, 0.5 * vh * h * cs];
        let p = &mut b.covariance;
        // A = F P on rows x, y, phi, s_o, psi_o; column j is read across rows.
        for j in 0..STATES {
            let (p2, p3, p4) = (p[PHI][j], p[V][j], p[W][j]);
            p[X][j] += fx[0] * p2 + fx[1] * p3 + fx[2] * p4;
            p[Y][j] += fy[0] * p2 + fy[1] * p3 + fy[2] * p4;
            p[PHI][j] += h * p4;
            p[S][j] += h * p3;
            p[PSI][j] += h * p4;
        }
        // P = A F^T on the same columns.
        for row in p.iter_mut() {
            let (a2, a3, a4) = (row[PHI], row[V], row[W]);
            row[X] += fx[0] * a2 + fx[1] * a3 + fx[2] * a4;
            row[Y] += fy[0] * a2 + fy[1] * a3 + fy[2] * a4;
            row[PHI] += h * a4;
            row[S] += h * a3;
            row[PSI] += h * a4;
        }
        p[V][V] += self.q[0];
        p[W][W] += self.q[1];
        p[B][B] += self.q[2];
        p[S][S] += self.q[3];
        p[PSI][PSI] += self.q[4];
        // F P F^T is symmetric but its two triangles round apart: the upper one mirrored.
        for i in 1..STATES {
            for j in 0..i {
                p[i][j] = p[j][i];
            }
        }
    }

    /// The sample's encoder and gyro updates; the first reading starts the odometer.
    #[inline]
    fn correct(&self, b: &mut Belief, odometer: Option<Vec2>, gyro: Option<f64>) {
        if let Some(z) = odometer {
            if b.odometer {
                scalar_update(b, [S], z[0] - b.state[S], self.r_odometer[0]);
                scalar_update(b, [PSI], z[1] - b.state[PSI], self.r_odometer[1]);
            } else {
                for (i, r) in [(S, self.r_odometer[0]), (PSI, self.r_odometer[1])] {
                    b.covariance[i] = [0.0; STATES];
                    for row in b.covariance.iter_mut() {
                        row[i] = 0.0;
                    }
                    b.covariance[i][i] = r;
                }
                (b.state[S], b.state[PSI], b.odometer) = (z[0], z[1], true);
            }
        }
        if let Some(g) = gyro {
            scalar_update(b, [W, B], g - b.state[W] - b.state[B], self.r_gyro);
        }
    }
}

/// The running EKF: the belief and the history of samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfEstimator {
    model: Model,
    initial: Belief,
    now: Belief,
    history: Ring<Sample>,
    dropped: u64,
}

impl EkfEstimator {
    /// The gyro bias estimate `b_g` (rad/s).
    pub fn gyro_bias(&self) -> f64 {
        self.now.state[B]
    }

    /// The full covariance of `(x, y, phi, v, w, b_g, s_o, psi_o)`.
    pub fn covariance(&self) -> [[f64; STATES]; STATES] {
        self.now.covariance
    }

    /// How many pose fixes were older than the history ([`HISTORY`] samples) and dropped.
    pub fn dropped_fixes(&self) -> u64 {
        self.dropped
    }

    /// Fuses `fix` into the sample it was taken at and re-propagates to the newest.
    fn fuse_late(&mut self, fix: &PoseFix) {
        // The nearest whole number of periods (ages are whole periods, up to rounding).
        let back = crate::math::ceil(fix.age / self.model.h - 0.5);
        let back = if (0.0..HISTORY as f64).contains(&back) {
            back as usize
        } else {
            HISTORY
        };
        let Some(sample) = self.history.back(back) else {
            self.dropped += 1;
            return;
        };
        let (b, r) = (&mut sample.belief, self.model.r_pose);
        scalar_update(b, [X], fix.pose.x - b.state[X], r[0]);
        scalar_update(b, [Y], fix.pose.y - b.state[Y], r[1]);
        scalar_update(b, [PHI], wrap_angle(fix.pose.phi - b.state[PHI]), r[2]);
        let mut belief = *b;
        for d in (0..back).rev() {
            let Some(&mut Sample { odometer, gyro, .. }) = self.history.back(d) else {
                break;
            };
            self.model.predict(&mut belief);
            self.model.correct(&mut belief, odometer, gyro);
            if let Some(sample) = self.history.back(d) {
                sample.belief = belief;
            }
        }
        self.now = belief;
    }

    fn estimate_of(&self) -> Estimate {
        let (s, p) = (&self.now.state, &self.now.covariance);
        Estimate {
            pose: Pose::new(s[X], s[Y], s[PHI]),
            nu: Vec2::new(s[V], s[W]),
            pose_covariance: Some([
                [p[0][0], p[0][1], p[0][2]],
                [p[1][0], p[1][1], p[1][2]],
                [p[2][0], p[2][1], p[2][2]],
            ]),
        }
    }
}

/// A scalar update with `h = sum of the unit vectors at idx`, innovation `y` and noise
/// variance `r`: `u = P h^T`, `s = h u + r`, `x += u y / s`, `P -= u u^T / s`, each entry as
/// `(u_i u_j) / s`, the same for `(i, j)` and `(j, i)`: a symmetric `P` stays exactly
/// symmetric.
#[inline]
fn scalar_update<const N: usize>(b: &mut Belief, idx: [usize; N], y: f64, r: f64) {
    let p = &mut b.covariance;
    let mut u = [0.0; STATES];
    for (ui, row) in u.iter_mut().zip(p.iter()) {
        *ui = idx.iter().map(|&j| row[j]).sum();
    }
    let inv = 1.0 / (idx.iter().map(|&j| u[j]).sum::<f64>() + r);
    for ((row, ui), x) in p.iter_mut().zip(&u).zip(b.state.iter_mut()) {
        *x += ui * inv * y;
        for (pij, uj) in row.iter_mut().zip(&u) {
            *pij -= ui * uj * inv;
        }
    }
}

impl Estimator for EkfEstimator {
    #[inline]
    fn estimate(&mut self, _t: f64, measured: &Measurements) -> Estimate {
        let model = &self.model;
        if self.history.len() > 0 {
            model.predict(&mut self.now);
        }
        let odometer = measured.wheel_angles.map(|theta| {
            let (s, psi) = model.geometry.increment(&theta);
            Vec2::new(s, psi)
        });
        model.correct(&mut self.now, odometer, measured.gyro);
        self.history.push(Sample {
            belief: self.now,
            odometer,
            gyro: measured.gyro,
        });
        if let Some(fix) = &measured.pose_fix {
            self.fuse_late(fix);
        }
        self.estimate_of()
    }

    fn reset(&mut self) {
        self.now = self.initial;
        self.history.clear();
        self.dropped = 0;
    }
}
