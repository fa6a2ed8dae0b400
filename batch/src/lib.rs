//! # wmr-batch
//!
//! Batch studies of a `wmr` scenario: the Monte Carlo runner ([`run`], [`run_range`],
//! [`run_range_until`]) that draws every run of a scenario's `[montecarlo]` uncertainty set
//! ([`spec_with`]) and spreads the runs over worker threads; the results ([`Study`],
//! [`RunResult`]) and their statistics ([`Summary`], [`stats`]: quantiles and the
//! Clopper-Pearson interval); shards ([`Shard`]) with their lossless encoding
//! ([`Study::encode`], [`manifest`]) and merging ([`Study::merge`], [`manifest::merge`]).
//!
//! Run `i` of a study depends only on `(seed, i)`, so a study cut into parts, run on any
//! machines and thread counts, merges into exactly the study run whole. This crate writes no
//! files and owns no terminal: progress is a callback and stopping a flag passed in; the
//! folders (`runs.csv`, `summary.json`, shard folders) are written by `wmr-studies`.
//!
//! ```
//! use wmr_batch::{run, spec_with, Flags, Study};
//! use wmr_core::Scenario;
//! use wmr_plants as _; // links the unicycle
//! use wmr_laws as _; // links backstepping and the passthrough
//!
//! // A short run of the paper's kinematic law on a unicycle.
//! let text = r#"
//! name = "doc"
//! [sim]
//! t_end = 2.0
//! dt = 0.001
//! control_every = 1
//! max_position_error = 2.0
//! [initial]
//! x = 0.0
//! y = 0.0
//! phi = 0.0
//! v = 0.0
//! w = 0.0
//! [plant]
//! type = "unicycle"
//! [reference]
//! type = "circle"
//! center = [0.0, 1.0]
//! radius = 1.0
//! omega = 0.2
//! phase = -1.5707963267948966
//! [kinematic]
//! type = "backstepping"
//! k1 = 10.0
//! k2 = 25.0
//! k3 = 10.0
//! [dynamic]
//! type = "passthrough"
//! [montecarlo]
//! runs = 4
//! seed = 7
//! transient = 1.0
//! "#;
//! let scenario = Scenario::from_toml(text, "doc.toml")?;
//! let spec = spec_with(&scenario, &Flags::default())?;
//! let whole = run(&scenario, &spec, Some(2), &|| ())?;
//! assert_eq!(whole.runs.len(), 4);
//! // Two parts, run apart, merge into the same study, bit for bit.
//! let a = wmr_batch::run_range(&scenario, &spec, 0..1, Some(1), &|| ())?;
//! let b = wmr_batch::run_range(&scenario, &spec, 1..4, Some(1), &|| ())?;
//! let b = Study::decode(&b.encode())?;
//! assert_eq!(Study::merge(vec![b, a])?, whole);
//! println!("{}", whole.summary().text());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod encode;
mod error;
pub mod exact;
pub mod manifest;
mod merge;
mod run;
mod shard;
mod spec;
pub mod stats;
mod study;
mod summary;
mod table;

pub use error::BatchError;
pub use run::{run, run_range, run_range_until, CHUNK_PER_THREAD, POST};
pub use shard::Shard;
pub use spec::{check_threads, spec_with, Flags, MAX_RUNS, MAX_THREADS};
pub use study::{RunResult, Study};
pub use summary::Summary;
