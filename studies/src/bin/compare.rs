//! The comparison study: `cargo run --release --bin compare [-- --out DIR] [--quiet]`.
//!
//! Runs every kinematic x torque law pair of the catalog on five scenarios (nominal; the
//! paper's; 5 N m actuators; noisy sensors; 100 Hz control), prints a markdown table per
//! scenario, and writes `DIR/compare.csv` and one SVG per scenario and kinematic law
//! (default `out/compare`). README.md explains how to read it.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_studies::cli::{self, complain, say};
use wmr_studies::results::ResultDir;
use wmr_studies::{compare, report, StudyError};

#[derive(Parser)]
#[command(
    about = "Compare every law pair on nominal, uncertain, torque-limited, noisy and 100 Hz scenarios"
)]
struct Args {
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(text) => ExitCode::from(say(&text).err().unwrap_or(cli::DONE)),
        Err(e) => {
            complain(&e.to_string());
            ExitCode::from(cli::exit_code(&e))
        }
    }
}

fn run(args: &Args) -> Result<String, StudyError> {
    let started = std::time::Instant::now();
    // The folder is checked and locked before two minutes of work, not after.
    let dir = ResultDir::begin(&args.out)?;
    let cases = compare::cases();
    let rows = compare::run(&cases, !args.quiet)?;
    let mut text = format!(
        "# wmr comparison: errors after {} s, applied torques over the whole 30 s run\n",
        compare::AFTER
    );
    text += &compare::markdown(&cases, &rows);
    let mut f = dir.create("compare.csv")?;
    compare::write_csv(&rows, &mut f).map_err(StudyError::io(f.path().to_path_buf()))?;
    f.finish()?;
    let files = compare::plots(&cases, &rows, &dir.staged(""))?;
    report::compare(&dir.staged(""), &cases, &rows, &files, started)?;
    let out = dir.commit()?;
    text += &format!(
        "\nwrote {}/compare.csv, index.html and {} plots ({}, ...)\n",
        out.display(),
        files.len(),
        files.first().map(String::as_str).unwrap_or("none")
    );
    Ok(text)
}
