//! The structured MPC solver (`wmr_laws::mpc::structured`) against a dense condensing
//! reference, against clarabel and the KKT conditions on random instances, with and without
//! warm starts, at its iteration cap, and on the paper's tracking scenario.

#[path = "mpc/common/mod.rs"]
mod common;

#[path = "mpc/against_clarabel.rs"]
mod against_clarabel;
#[path = "mpc/api.rs"]
mod api;
#[path = "mpc/condense.rs"]
mod condense;
#[path = "mpc/iterations.rs"]
mod iterations;
#[path = "mpc/scenario.rs"]
mod scenario;
#[path = "mpc/warm_start.rs"]
mod warm_start;
