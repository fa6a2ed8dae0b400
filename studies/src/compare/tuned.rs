//! The tuned comparison (`compare --tuned`): every torque law of the catalog, with the
//! paper's backstepping, tuned by [`wmr_tuner::Tuner`] on the `paper` and `limited` scenarios with one
//! objective, one budget and the same training draws for every law, then its default and
//! tuned gains scored on held-out validation draws.
//!
//! The objective, the same for every law: over the post-transient window (15-30 s), the mean
//! over the draws of `1000 rms_position + 1e-4 torque_tv` (RMS position error in mm, plus
//! 1 mm per 10 000 N m of applied-torque total variation). The penalty is small for a smooth
//! law (~100 N m, 0.01 mm) and about the size of the error for a chattering `sgn` law
//! (~15 000 N m, 1.5 mm), so no law can buy micrometres with ever larger switching gains. A
//! draw that diverges (2 m off the path) makes the candidate infeasible.

pub mod page;
mod run;
mod write;

pub use run::{parameters, problem, run, tunable, Entry, Settings, SCENARIOS, WEIGHTS};
pub use write::{gains_text, json, markdown, write, write_csv, write_gains, COLUMNS};
