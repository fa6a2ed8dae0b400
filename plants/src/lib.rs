#![warn(missing_docs)]
//! # wmr-plants
//!
//! Plants for `wmr`: [`DifferentialDrive`], the dynamic model of eqs 1, 10, 11 and 19 with
//! nominal (controller) and actual (possibly scheduled) parameters, and [`Unicycle`], the pure
//! kinematic model of eq 1 for kinematic-only studies.

mod differential_drive;
#[cfg(feature = "proptest")]
pub mod proptest;
mod unicycle;

pub use differential_drive::{ActualParameters, DifferentialDrive, NominalParameters};
pub use unicycle::Unicycle;
