#![warn(missing_docs)]
//! # wmr-plants
//!
//! Plants for `wmr`: [`DifferentialDrive`], the dynamic model of eqs 1, 10, 11 and 19 with
//! nominal (controller) and actual (possibly scheduled) parameters; [`Unicycle`], the pure
//! kinematic model of eq 1 for kinematic-only studies; [`SlipDrive`], the differential drive
//! whose wheels slip by the [`traction`] model; [`SkidSteer`], a four-wheel skid-steer robot;
//! and [`Actuated`], any torque plant with wheels driven through an [`actuator`] on each
//! wheel (DC motor, lag, saturation).

mod actuated;
pub mod actuator;
mod chassis;
mod differential_drive;
mod friction;
#[cfg(feature = "proptest")]
pub mod proptest;
mod skid_steer;
mod slip_drive;
pub mod traction;
mod unicycle;

pub use actuated::{Actuated, ActuatedSpec, ACTUATOR_PREFIX};
pub use differential_drive::{ActualParameters, DifferentialDrive, NominalParameters};
pub use friction::Friction;
pub use skid_steer::SkidSteer;
pub use slip_drive::SlipDrive;
pub use traction::Traction;
pub use unicycle::Unicycle;
