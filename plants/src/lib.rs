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

wmr_core::register_plugin!(Plant, DifferentialDrive, "differential-drive robot nu' = E(t) (tau + tau_d) + delta (eqs 1, 10, 11, 19), nominal and scheduled actual parameters");
wmr_core::register_plugin!(
    Plant,
    Unicycle,
    "kinematic unicycle q' = S(q) u (eq 1): the velocity input is applied exactly"
);
