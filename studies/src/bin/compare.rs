//! The comparison study: `cargo run --release --bin compare [-- --out DIR]`.
//!
//! Runs every kinematic x torque law pair of the library on five scenarios (nominal; the
//! paper's; 5 N m actuators; noisy sensors; 100 Hz control), prints a markdown table per
//! scenario, and writes `DIR/compare.csv` and one SVG per scenario and kinematic law
//! (default `out/compare`). README.md explains how to read it.

use clap::Parser;
use std::path::PathBuf;
use std::process::ExitCode;
use wmr_studies::{compare, report, StudyError};

#[derive(Parser)]
#[command(
    about = "Compare every law pair on nominal, uncertain, torque-limited, noisy and 100 Hz scenarios"
)]
struct Args {
    #[arg(long, default_value = "out/compare")]
    out: PathBuf,
}

fn main() -> ExitCode {
    let started = std::time::Instant::now();
    let args = Args::parse();
    let cases = compare::cases();
    let rows = match compare::run(&cases) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    println!(
        "# wmr comparison: errors after {} s, torques over the whole 30 s run",
        compare::AFTER
    );
    print!("{}", compare::markdown(&cases, &rows));
    let csv = args.out.join("compare.csv");
    let result = std::fs::create_dir_all(&args.out)
        .and_then(|_| std::fs::File::create(&csv))
        .and_then(|f| compare::write_csv(&rows, std::io::BufWriter::new(f)))
        .map_err(StudyError::io(&csv))
        .and_then(|_| compare::plots(&cases, &rows, &args.out))
        .and_then(|files| {
            report::compare(&args.out, &cases, &rows, &files, started).map(|_| files)
        });
    match result {
        Ok(files) => {
            println!(
                "\nwrote {}/compare.csv, index.html and {} plots ({}, ...)",
                args.out.display(),
                files.len(),
                files[0]
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
