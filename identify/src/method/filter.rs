//! The state-variable filter (docs/model.md, "Identification", eq I2): a second-order
//! low-pass `F(s) = w_f^2 / (s^2 + 2 zeta w_f s + w_f^2)` whose two states are `F x` and
//! `s F x`, the filtered signal and its filtered derivative, so a regression can use
//! derivatives of noisy signals without differentiating the noise (Young, "Parameter
//! estimation for continuous-time models: a survey", Automatica 17(1), 1981; Garnier, Mensler,
//! Richard, "Continuous-time model identification from sampled data", IJC 76(13), 2003).
//!
//! The filter is discretised exactly on the log's step (the matrix exponential of its state
//! matrix), for the hold the signal has between samples: a command is held (zero-order), a
//! measurement is interpolated linearly (first-order hold), as [`crate::log::Log`] resamples
//! them.

use crate::signal::Signal;
use nalgebra::{Matrix2, Matrix4, Vector2};

/// How a sampled signal behaves between its samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Hold {
    /// Held constant until the next sample (a command).
    Zero,
    /// Linear between samples (a measurement).
    Linear,
}

impl Hold {
    /// The hold of a log's signal: zero-order for a command, linear for a measurement.
    pub fn of(signal: Signal) -> Hold {
        if signal.is_command() {
            Hold::Zero
        } else {
            Hold::Linear
        }
    }
}

/// A signal through the filter: `value[k] = (F x)(t_k)`, `derivative[k] = (s F x)(t_k)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Filtered {
    /// `F x` at each sample.
    pub value: Vec<f64>,
    /// `s F x`, the filtered derivative, at each sample.
    pub derivative: Vec<f64>,
}

/// The filter `F(s) = w_f^2 / (s^2 + 2 zeta w_f s + w_f^2)` discretised on one step `dt`.
#[derive(Clone, Debug, PartialEq)]
pub struct StateVariableFilter {
    /// `w_f`, the corner (rad/s).
    bandwidth: f64,
    /// `zeta`, the damping.
    damping: f64,
    /// The sample step the matrices below are for (s).
    dt: f64,
    /// `Phi = exp(A dt)`, the state's step.
    phi: Matrix2<f64>,
    /// The response over one step to a unit input held from the step's start.
    gamma0: Vector2<f64>,
    /// The response over one step to an input ramping from 0 to 1 across the step.
    gamma1: Vector2<f64>,
}

impl StateVariableFilter {
    /// The filter of corner `bandwidth` (rad/s, > 0) and damping `damping` (> 0) on the step
    /// `dt` (s, > 0). With `A = [[0, 1], [-w_f^2, -2 zeta w_f]]`, `B = [0, w_f^2]'`, the
    /// exponential of `[[A dt, B dt, 0], [0, 0, 1], [0, 0, 0]]` holds `Phi`, `Gamma0` and
    /// `Gamma1` (Franklin, Powell, Workman, "Digital control of dynamic systems", 3rd ed.,
    /// sec. 6.3.2: the triangle-hold equivalent).
    pub fn new(bandwidth: f64, damping: f64, dt: f64) -> StateVariableFilter {
        let (w, z) = (bandwidth, damping);
        #[rustfmt::skip]
        let m = Matrix4::new(
            0.0,          dt,                 0.0,          0.0,
            -w * w * dt,  -2.0 * z * w * dt,  w * w * dt,   0.0,
            0.0,          0.0,                0.0,          1.0,
            0.0,          0.0,                0.0,          0.0,
        );
        let e = m.exp();
        StateVariableFilter {
            bandwidth,
            damping,
            dt,
            phi: e.fixed_view::<2, 2>(0, 0).into_owned(),
            gamma0: e.fixed_view::<2, 1>(0, 2).into_owned(),
            gamma1: e.fixed_view::<2, 1>(0, 3).into_owned(),
        }
    }

    /// The corner `w_f` (rad/s).
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }

    /// The samples after which the response to the filter's start (its states set to the
    /// first sample at rest) has decayed below `1e-6` of it: the envelope `(1 + a t) e^(-a t)`
    /// with `a = zeta w_f` (critical damping's; slower for `zeta < 1`) falls below `1e-6` by
    /// `a t = 17`.
    pub fn start_up(&self) -> usize {
        let decay = self.damping.min(1.0) * self.bandwidth;
        (17.0 / (decay * self.dt)).ceil() as usize
    }

    /// `F x` and `s F x` for the samples `x` with `hold` between them, the filter started at
    /// rest on `x[0]` (so a constant signal passes unchanged from the first sample).
    pub fn apply(&self, x: &[f64], hold: Hold) -> Filtered {
        let mut value = Vec::with_capacity(x.len());
        let mut derivative = Vec::with_capacity(x.len());
        let mut state = Vector2::new(x.first().copied().unwrap_or(0.0), 0.0);
        for (k, &xk) in x.iter().enumerate() {
            value.push(state[0]);
            derivative.push(state[1]);
            let ramp = match (hold, x.get(k + 1)) {
                (Hold::Linear, Some(&next)) => next - xk,
                _ => 0.0,
            };
            state = self.phi * state + self.gamma0 * xk + self.gamma1 * ramp;
        }
        Filtered { value, derivative }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sine_passes_with_the_filters_gain_and_phase() {
        // x = sin(w t): F x -> |F(jw)| sin(w t + arg F(jw)), s F x its time derivative.
        let (wf, zeta, dt, w) = (2.0 * std::f64::consts::PI * 5.0, 0.9, 1e-3, 7.0);
        let f = StateVariableFilter::new(wf, zeta, dt);
        let x: Vec<f64> = (0..20_000).map(|k| (w * k as f64 * dt).sin()).collect();
        let out = f.apply(&x, Hold::Linear);
        // F(jw) = wf^2 / (wf^2 - w^2 + 2 j zeta wf w).
        let (re, im) = (wf * wf - w * w, 2.0 * zeta * wf * w);
        let gain = wf * wf / (re * re + im * im).sqrt();
        let phase = -im.atan2(re);
        for k in (f.start_up()..x.len()).step_by(997) {
            let t = k as f64 * dt;
            let expect = gain * (w * t + phase).sin();
            let slope = gain * w * (w * t + phase).cos();
            // The linear hold between samples errs by O(dt^2 w^2) of the amplitude.
            assert!((out.value[k] - expect).abs() < 1e-5, "{k}");
            assert!((out.derivative[k] - slope).abs() < 1e-4 * w, "{k}");
        }
    }

    #[test]
    fn a_held_step_gives_the_closed_form_step_response() {
        // Critical damping: y = 1 - (1 + wf t) e^(-wf t) for a unit step held from t = 0.
        let (wf, dt) = (20.0, 0.01);
        let f = StateVariableFilter::new(wf, 1.0, dt);
        let mut x = vec![1.0; 300];
        x[0] = 0.0;
        let out = f.apply(&x, Hold::Zero);
        for k in [0usize, 1, 5, 30, 299] {
            // The step is held from the first sample's end: it starts at t = dt.
            let t = (k as f64 - 1.0).max(0.0) * dt;
            let y = 1.0 - (1.0 + wf * t) * (-wf * t).exp();
            let dy = wf * wf * t * (-wf * t).exp();
            assert!((out.value[k] - y).abs() < 1e-12, "{k}");
            assert!((out.derivative[k] - dy).abs() < 1e-10, "{k}");
        }
        assert_eq!(Hold::of(Signal::TauR), Hold::Zero);
        assert_eq!(Hold::of(Signal::V), Hold::Linear);
    }
}
