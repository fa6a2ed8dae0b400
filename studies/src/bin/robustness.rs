//! The robustness study: the paper's two torque laws (SMDC with sgn, ASMDC) over the same
//! Monte Carlo uncertainty set (the same draws run for run), and which is more robust.
//!
//! `cargo run --release --bin robustness [-- --runs N --seed S --threshold M --out DIR]`
//! writes `DIR/<law>/{runs.csv, summary.json, histogram.svg}` (default `out/robustness`).

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_batch::Flags;
use wmr_report::ResultDir;
use wmr_studies::cli::{self, complain, say};

use wmr_studies::{robustness, StudyError};

#[derive(Parser)]
#[command(about = "Monte Carlo robustness of the paper's SMDC and ASMDC")]
struct Args {
    #[arg(long, default_value_t = 200)]
    runs: u64,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Success threshold on the max position error after 15 s (m).
    #[arg(long, default_value_t = 0.01)]
    threshold: f64,
    #[arg(long)]
    threads: Option<usize>,
    #[arg(long, default_value = "out/robustness")]
    out: PathBuf,
    /// Replace the --out folder even if it holds files wmr did not write (never the current or
    /// home folder).
    #[arg(long)]
    force: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let a = Args::parse();
    match run(&a) {
        Ok(text) => ExitCode::from(say(&text).err().unwrap_or(cli::DONE)),
        Err(e) => {
            complain(&e.to_string());
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

fn run(a: &Args) -> Result<String, StudyError> {
    let started = std::time::Instant::now();
    wmr_batch::check_threads(a.threads)?;
    let dir = ResultDir::options("robustness")
        .force(a.force)
        .begin(&a.out)?;
    let flags = Flags {
        runs: Some(a.runs),
        seed: Some(a.seed),
        threshold: Some(a.threshold),
        transient: None,
    };
    let results = robustness::run(&flags, a.threads, &cli::bar(!a.quiet))?;
    robustness::write(&dir, &results)?;
    robustness::page(&dir, &results, started)?;
    let out = dir.commit()?;
    Ok(format!("{}wrote to {}\n", results.text(), out.display()))
}
