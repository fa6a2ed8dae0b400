//! Proptest strategies over physically bounded sets (feature `proptest`): reference
//! trajectories of every family with bounded speed and curvature, disturbances, and initial
//! pose errors. Plant parameters are in `wmr_plants::proptest`.
//!
//! A property over every reference family, here that each one's speed stays in [`SPEED`]
//! (a test of yours would run a law on it; `tests/properties.rs` does):
//!
//! ```
//! use proptest::prelude::*;
//! use wmr_core::proptest::{reference, SPEED};
//!
//! proptest!(|(r in reference(), t in 0.0..30.0)| {
//!     let v_r = r.sample(t).nu[0];
//!     prop_assert!(SPEED.0 - 1e-9 <= v_r && v_r <= SPEED.1 + 1e-9, "v_r = {v_r} at t = {t}");
//! });
//! ```

use crate::disturbance::{Disturbance, Harmonic, Level};
use crate::plant::Initial;
use crate::reference::{Circle, Lemniscate, Line, Reference, Sinusoid};
use ::proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

/// Reference speeds drawn by these strategies (m/s).
pub const SPEED: (f64, f64) = (0.1, 0.5);
/// Largest reference curvature these strategies draw (1/m).
pub const MAX_CURVATURE: f64 = 2.0;

fn speed() -> impl Strategy<Value = f64> {
    SPEED.0..=SPEED.1
}

fn point(half: f64) -> impl Strategy<Value = [f64; 2]> {
    [-half..=half, -half..=half]
}

/// A straight line at a speed in [`SPEED`], any heading.
pub fn line() -> impl Strategy<Value = Line> {
    (point(1.0), -PI..PI, speed()).prop_map(|(start, heading, speed)| Line {
        start,
        heading,
        speed,
    })
}

/// A circle of radius 0.5 to 3 m (curvature at most [`MAX_CURVATURE`]) at a speed in
/// [`SPEED`], either direction.
pub fn circle() -> impl Strategy<Value = Circle> {
    (
        point(1.0),
        (1.0 / MAX_CURVATURE)..=3.0,
        speed(),
        any::<bool>(),
        -PI..PI,
    )
        .prop_map(|(center, radius, v, ccw, phase)| Circle {
            center,
            radius,
            omega: if ccw { v / radius } else { -v / radius },
            phase,
        })
}

/// A figure-eight of half-width 0.5 to 2 m (largest curvature `1/a` at its tips) whose
/// speed stays within [`SPEED`]: it ranges over `[sqrt(7/16), sqrt(2)] a omega`.
pub fn lemniscate() -> impl Strategy<Value = Lemniscate> {
    (point(1.0), (1.0 / MAX_CURVATURE)..=2.0, 0.0..=1.0f64).prop_map(|(center, a, u)| {
        let lo = SPEED.0 / (7.0f64 / 16.0).sqrt() / a;
        let hi = SPEED.1 / 2.0f64.sqrt() / a;
        Lemniscate {
            center,
            half_width: a,
            omega: lo + u * (hi - lo),
        }
    })
}

/// The paper's family `y = y0 + A sin(omega t + phase)` along x: speed 0.1 to 0.3 m/s,
/// amplitude up to 0.3 m, omega up to 1 rad/s (curvature `A omega^2 / speed^2`, kept at
/// most [`MAX_CURVATURE`], and speed at most [`SPEED`]'s top).
pub fn sinusoid() -> impl Strategy<Value = Sinusoid> {
    (
        point(1.0),
        0.1..=0.3f64,
        0.0..=0.3f64,
        0.0..=1.0f64,
        -PI..PI,
    )
        .prop_map(|(p, speed, amplitude, omega, phase)| {
            // Cap the curvature and the peak speed sqrt(speed^2 + (A omega)^2).
            let omega = omega
                .min((MAX_CURVATURE * speed * speed / amplitude.max(1e-9)).sqrt())
                .min((SPEED.1 * SPEED.1 - speed * speed).sqrt() / amplitude.max(1e-9));
            Sinusoid {
                x0: p[0],
                speed,
                y0: p[1],
                amplitude,
                omega,
                phase,
            }
        })
}

/// Any of the four families.
pub fn reference() -> BoxedStrategy<Box<dyn Reference>> {
    prop_oneof![
        line().prop_map(|r| Box::new(r) as Box<dyn Reference>),
        circle().prop_map(|r| Box::new(r) as Box<dyn Reference>),
        lemniscate().prop_map(|r| Box::new(r) as Box<dyn Reference>),
        sinusoid().prop_map(|r| Box::new(r) as Box<dyn Reference>),
    ]
    .boxed()
}

/// A harmonic acceleration disturbance (eq 19): per channel amplitude up to
/// `max_amplitude` (m/s^2, rad/s^2) split between sine and cosine, frequency up to
/// `max_omega` (rad/s), onset uniform in `onset`.
pub fn harmonic(
    max_amplitude: f64,
    max_omega: f64,
    onset: std::ops::Range<f64>,
) -> impl Strategy<Value = Harmonic> {
    (
        onset,
        [0.0..=max_omega, 0.0..=max_omega],
        [0.0..=max_amplitude, 0.0..=max_amplitude],
        [-PI..PI, -PI..PI],
    )
        .prop_map(|(onset, omega, amp, angle)| Harmonic {
            level: Level::Acceleration,
            onset,
            omega,
            sin: [amp[0] * angle[0].cos(), amp[1] * angle[1].cos()],
            cos: [amp[0] * angle[0].sin(), amp[1] * angle[1].sin()],
            bias: [0.0; 2],
        })
}

/// Up to two harmonic disturbances of the robustness set: amplitude up to 3 m/s^2, frequency
/// up to 5 rad/s, onset in [0, 10) s. Their sum can reach twice the amplitude.
pub fn disturbances() -> impl Strategy<Value = Vec<Box<dyn Disturbance>>> {
    prop::collection::vec(harmonic(3.0, 5.0, 0.0..10.0), 0..=2).prop_map(|v| {
        v.into_iter()
            .map(|h| Box::new(h) as Box<dyn Disturbance>)
            .collect()
    })
}

/// An initial pose error: the robot starts `distance` away from the reference's start
/// point in direction `bearing`, with heading `phi_r(0) + heading` and at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseOffset {
    /// How far from the reference's start point (m).
    pub distance: f64,
    /// In which direction from it, in the world frame (rad).
    pub bearing: f64,
    /// The heading offset from `phi_r(0)` (rad).
    pub heading: f64,
}

impl PoseOffset {
    /// The initial state this offset gives from `reference`'s pose at t = 0.
    pub fn initial(&self, reference: &dyn Reference) -> Initial {
        let p = reference.sample(0.0).pose;
        Initial {
            x: p.x + self.distance * self.bearing.cos(),
            y: p.y + self.distance * self.bearing.sin(),
            phi: p.phi + self.heading,
            v: 0.0,
            w: 0.0,
        }
    }
}

/// Position errors up to `max_distance` (m) in any direction, heading errors up to
/// `max_heading` (rad) either way. The robustness set is `pose_offset(0.5, pi/2)`.
pub fn pose_offset(max_distance: f64, max_heading: f64) -> impl Strategy<Value = PoseOffset> {
    (0.0..=max_distance, -PI..PI, -max_heading..=max_heading).prop_map(
        |(distance, bearing, heading)| PoseOffset {
            distance,
            bearing,
            heading,
        },
    )
}

/// [`pose_offset`] over the robustness set: up to 0.5 m and pi/2 rad.
pub fn initial_error() -> impl Strategy<Value = PoseOffset> {
    pose_offset(0.5, FRAC_PI_2)
}
