//! The estimation methods the models share: a state-variable filter applied to both sides of
//! a linear regression, least squares with excitation diagnostics, an output-error
//! Levenberg-Marquardt refinement, and an autocorrelation-consistent (sandwich) covariance.
//! docs/model.md, "Identification", gives the equations (I1-I7).
//!
//! A model uses them in order: [`filter::StateVariableFilter`] on each signal of its
//! equation, [`regression::least_squares`] on the filtered columns for a first estimate (a
//! [`regression::Deficient`] names what the log does not determine),
//! [`output_error::refine`] from it on an [`output_error::OutputErrorModel`], and
//! [`covariance::sandwich`] on the refined Jacobian and residuals for the intervals
//! ([`covariance::Covariance::interval`]).

pub mod covariance;
pub mod filter;
pub mod output_error;
pub mod quantile;
pub mod regression;

pub use covariance::{sandwich, Covariance};
pub use filter::{Filtered, Hold, StateVariableFilter};
pub use output_error::{refine, simulate, Failure, Output, OutputErrorModel, Refined, Settings};
pub use regression::{least_squares, rms, Deficient, LinearFit, Regressor, MAX_CONDITION};
