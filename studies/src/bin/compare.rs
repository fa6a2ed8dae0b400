//! The comparison study: `cargo run --release --bin compare [-- --out DIR] [--quiet]`.
//!
//! Runs every kinematic x torque law pair of the catalog on six scenarios (nominal; the
//! paper's; 5 N m actuators; noisy sensors; 100 Hz control; the realistic robot), prints a markdown table per
//! scenario, and writes `DIR/compare.csv` and one SVG per scenario and kinematic law
//! (default `out/compare`). README.md explains how to read it.
//!
//! `--tuned [--budget N] [--runs R] [--validation-runs V] [--seed S] [--threads T]` instead
//! tunes every torque law (with backstepping) on the `paper` and `limited` scenarios with one
//! objective, budget and set of training draws, and compares default and tuned gains on
//! held-out draws (default `out/compare-tuned`).

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_report::ResultDir;
use wmr_studies::cli::{self, complain, say};
use wmr_studies::compare::tuned::{self, Settings};
use wmr_studies::{compare, StudyError};

#[derive(Parser)]
#[command(
    about = "Compare every law pair on nominal, uncertain, torque-limited, noisy and 100 Hz scenarios, or (--tuned) every torque law tuned"
)]
struct Args {
    /// Output folder [default: out/compare, or out/compare-tuned with --tuned].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace the --out folder even if it holds files wmr did not write (never the current or
    /// home folder).
    #[arg(long)]
    force: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Tune every torque law on the paper and limited scenarios, then compare default and
    /// tuned gains on held-out draws.
    #[arg(long)]
    tuned: bool,
    /// Objective evaluations per law and scenario, the default gains first [default: 100].
    #[arg(long, requires = "tuned")]
    budget: Option<u64>,
    /// Training draws, the same for every law [default: 16].
    #[arg(long, requires = "tuned")]
    runs: Option<u64>,
    /// Held-out validation draws [default: 32].
    #[arg(long, requires = "tuned")]
    validation_runs: Option<u64>,
    /// Seed of the training draws and the optimizer; validation uses seed + 1 [default: 1].
    #[arg(long, requires = "tuned")]
    seed: Option<u64>,
    /// Worker threads, 1 to 256 [default: one per core]; results do not depend on it.
    #[arg(long, requires = "tuned")]
    threads: Option<usize>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let result = if args.tuned {
        run_tuned(&args)
    } else {
        run(&args)
    };
    match result {
        Ok(text) => ExitCode::from(say(&text).err().unwrap_or(cli::DONE)),
        Err(e) => {
            complain(&e.to_string());
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

/// Begins the output folder of `program`: `--out` [default: `default`], `--force`.
fn begin(args: &Args, program: &str, default: &str) -> Result<ResultDir, StudyError> {
    Ok(ResultDir::options(program)
        .force(args.force)
        .begin(args.out.as_deref().unwrap_or(default.as_ref()))?)
}

fn run(args: &Args) -> Result<String, StudyError> {
    let started = std::time::Instant::now();
    // The folder is checked and locked before two minutes of work, not after.
    let dir = begin(args, "compare", "out/compare")?;
    let cases = compare::cases();
    let rows = compare::run(&cases, &cli::bar(!args.quiet))?;
    let mut text = format!(
        "# wmr comparison: errors after {} s, applied torques over the whole 30 s run\n",
        compare::AFTER
    );
    text += &compare::markdown(&cases, &rows);
    let mut f = dir.create("compare.csv")?;
    compare::write_csv(&rows, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let files = compare::plots(&cases, &rows, &dir)?;
    compare::page::page(&dir, &cases, &rows, &files, started)?;
    let out = dir.commit()?;
    text += &format!(
        "\nwrote {}/compare.csv, index.html and {} plots ({}, ...)\n",
        out.display(),
        files.len(),
        files.first().map(String::as_str).unwrap_or("none")
    );
    Ok(text)
}

fn run_tuned(args: &Args) -> Result<String, StudyError> {
    let started = std::time::Instant::now();
    let d = Settings::default();
    let settings = Settings {
        budget: args.budget.unwrap_or(d.budget),
        runs: args.runs.unwrap_or(d.runs),
        validation_runs: args.validation_runs.unwrap_or(d.validation_runs),
        seed: args.seed.unwrap_or(d.seed),
        threads: args.threads,
    };
    // Flags first, then the folder (checked and locked before the searches, not after).
    settings.check()?;
    let dir = begin(args, "compare --tuned", "out/compare-tuned")?;
    let cases = compare::cases();
    let (laws, skipped) = tuned::tunable(&compare::dynamic_laws()?);
    for name in skipped {
        eprintln!(
            "note: the torque law `{name}` registers no tunable ranges (`; tune [..]` in its \
             register_plugin!), so the tuned comparison skips it"
        );
    }
    let entries = tuned::run(&cases, &laws, &settings, &cli::bar(!args.quiet))?;
    let mut text = "# wmr comparison of tuned torque laws\n\n".to_string();
    text += &tuned::markdown(&cases, &entries, &settings);
    tuned::write(&dir, &cases, &entries, &settings)?;
    tuned::page::page(&dir, &cases, &entries, &settings, started)?;
    let out = dir.commit()?;
    text += &format!(
        "\nwrote {0}/tuned.csv, gains.csv, tuned.md, tuned.json, index.html, {1} scenario \
         files in {0}/scenarios and their searches in {0}/history\n",
        out.display(),
        entries.len()
    );
    Ok(text)
}
