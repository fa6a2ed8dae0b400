//! The estimation methods the models share: a state-variable filter applied to both sides of
//! a linear regression, least squares with excitation diagnostics, an output-error
//! Levenberg-Marquardt refinement, and an autocorrelation-consistent (sandwich) covariance.
