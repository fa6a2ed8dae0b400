//! The identify study: the design loop log -> identify -> tune on the paper's robot (see
//! `wmr_studies::identify_study`).
//!
//! `cargo run --release --bin identify [-- --budget N --runs N --validation-runs N --seed S
//! --log-seconds T --out DIR]` writes `DIR/{identify.json, log.csv, identified.toml,
//! report.json, tuned-identified.toml, tuned-truth.toml, index.html}` (default
//! `out/identify`).

use clap::Parser;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;
use wmr_report::ResultDir;
use wmr_studies::cli;
use wmr_studies::compare::tuned::Settings as TuneSettings;
use wmr_studies::identify_study::{self, Settings};
use wmr_studies::StudyError;

#[derive(Parser)]
#[command(
    about = "The design loop on the paper's robot: simulate a noisy log, identify mass and inertia, tune ASMDC on the identified model and on the true one, compare both on the true robot"
)]
struct Args {
    /// Objective evaluations of each tuning (the paper's gains first).
    #[arg(long, default_value_t = 100)]
    budget: u64,
    /// Training draws of each tuning.
    #[arg(long, default_value_t = 16)]
    runs: u64,
    /// Held-out validation draws of each tuning.
    #[arg(long, default_value_t = 32)]
    validation_runs: u64,
    /// Seed of the training draws and of the optimizer (the validation draws use seed + 1).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Length of the robot's log (s).
    #[arg(long, default_value_t = 20.0)]
    log_seconds: f64,
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, default_value = "out/identify")]
    out: PathBuf,
    /// Replace the --out folder even if it holds files wmr did not write (never the current or
    /// home folder).
    #[arg(long)]
    force: bool,
}

fn main() -> ExitCode {
    cli::finish(run(&Args::parse()))
}

fn run(a: &Args) -> Result<String, StudyError> {
    let started = Instant::now();
    let settings = Settings {
        log_seconds: a.log_seconds,
        tune: TuneSettings {
            budget: a.budget,
            runs: a.runs,
            seed: a.seed,
            validation_runs: a.validation_runs,
            threads: a.threads,
        },
    };
    let dir = ResultDir::options("identify")
        .force(a.force)
        .begin(&a.out)?;
    let r = identify_study::run(&settings)?;
    let total = started.elapsed().as_secs_f64();
    identify_study::write(&dir, &r, total)?;
    identify_study::page(&dir, &r, started)?;
    let out = dir.commit()?;
    let mut text = String::new();
    for e in &r.identification.estimates {
        let truth = r.true_value(&e.name).unwrap_or(f64::NAN);
        let _ = writeln!(
            text,
            "{:>10} = {:.4} {} [{:.4}, {:.4}] (truth {truth})",
            e.name, e.value, e.unit, e.interval[0], e.interval[1]
        );
    }
    for c in &r.comparison {
        let _ = writeln!(
            text,
            "{:<40} RMS e_p {}: {:.4} mm",
            c.law,
            identify_study::WINDOW.0,
            1e3 * c.rms_position
        );
    }
    let _ = writeln!(
        text,
        "tuned on the identified / on the true model: {:.3}; identify {:.3} s, tune {:.1} + {:.1} s, total {total:.1} s\nwrote to {}",
        r.ratio(),
        r.identify_seconds,
        r.tune_seconds[0],
        r.tune_seconds[1],
        out.display()
    );
    Ok(text)
}
