//! The `wmr` program: run a scenario, show a built-in, list the plug-ins, Monte Carlo (whole,
//! or in shards merged afterwards), tuning, identification from a log.
//!
//! Exit status: 0 done; 1 the results are written but the run diverged or was degraded; 2 the
//! input (a file, a flag, an `--out` that may not be replaced) was refused, nothing is
//! written; 3 the results could not be written, the output folder is untouched.

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use wmr_batch::manifest::MANIFEST;
use wmr_batch::{Flags, Shard, Study};
use wmr_core::{MonteCarlo, Scenario};
use wmr_identify::log::ColumnMap;
use wmr_identify::{IdentifyError, ModelKind, Options};
use wmr_report::{output, ResultDir};
use wmr_scenarios::UnknownScenario;
use wmr_studies::cli::{self, complain, say};
use wmr_studies::montecarlo;
use wmr_studies::montecarlo::page::McEntry;
use wmr_studies::StudyError;
use wmr_tuner::{Evaluation, TuneObserver};

#[derive(Parser)]
#[command(
    name = "wmr",
    version,
    about = "Simulate and compare trajectory-tracking controllers of differential-drive robots"
)]
struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a built-in scenario or a scenario file; write DIR/trace.csv and DIR/metrics.json.
    Run {
        /// A built-in name (see `wmr list`) or a path to a TOML scenario file.
        scenario: String,
        /// Output folder [default: out/NAME, NAME the scenario's name].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the --out folder even if it holds files wmr did not write (never the
        /// current or home folder, nor one holding an input).
        #[arg(long)]
        force: bool,
        /// Write metrics.json only, no trace.csv.
        #[arg(long)]
        no_trace: bool,
    },
    /// Print a built-in scenario as TOML (that `wmr run` accepts back unchanged).
    Show {
        /// A built-in name.
        name: String,
    },
    /// Run a scenario many times over its `[montecarlo]` uncertainty set (or the default one);
    /// write DIR/runs.csv, DIR/summary.json and DIR/histogram.svg.
    Montecarlo {
        /// A built-in name or a path to a TOML scenario file.
        scenario: String,
        /// Number of runs, 1 to 1000000 [default: the file's, else 100].
        #[arg(long)]
        runs: Option<u64>,
        /// Seed of every draw [default: the file's, else 0].
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads, 1 to 256 [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Success threshold on the post-transient max position error, m [default: 0.01].
        #[arg(long)]
        threshold: Option<f64>,
        /// Start of the post-transient window, s [default: 15].
        #[arg(long)]
        transient: Option<f64>,
        /// Run only shard I of N (a contiguous block of the runs) and write a shard folder
        /// (DIR/runs.csv of its runs, DIR/shard.json) for `wmr merge`.
        #[arg(long, value_name = "I/N")]
        shard: Option<String>,
        /// Output folder [default: out/NAME-montecarlo, out/NAME-montecarlo-shard-I-of-N].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the --out folder even if it holds files wmr did not write (never the
        /// current or home folder, nor one holding an input).
        #[arg(long)]
        force: bool,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Merge the shard folders of `wmr montecarlo --shard I/N` (all N of them, any order) into
    /// DIR/runs.csv, DIR/summary.json and DIR/histogram.svg byte-identical to the unsharded run,
    /// and DIR/index.html.
    Merge {
        /// The shard folders.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Output folder [default: out/NAME-montecarlo].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the --out folder even if it holds files wmr did not write (never the
        /// current or home folder, nor one holding an input).
        #[arg(long)]
        force: bool,
    },
    /// Tune the scenario's `[tune]` parameters by CMA-ES over Monte Carlo draws; write
    /// DIR/tuned.toml, DIR/history.csv, DIR/report.json and DIR/convergence.svg.
    Tune {
        /// A built-in name or a path to a TOML scenario file with a `[tune]` table.
        scenario: String,
        /// Objective evaluations [default: the table's].
        #[arg(long)]
        budget: Option<u64>,
        /// Seed of the training draws and the optimizer [default: the table's].
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads, 1 to 256 [default: one per core]; results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Output folder [default: out/NAME-tune].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the --out folder even if it holds files wmr did not write (never the
        /// current or home folder, nor one holding an input).
        #[arg(long)]
        force: bool,
        /// No progress line.
        #[arg(long)]
        quiet: bool,
    },
    /// Identify a plant's parameters from a robot's log (a trace.csv, any CSV with
    /// --columns, an MCAP bag); write DIR/identified.toml (the base scenario with the
    /// estimates and a [montecarlo] set from their intervals), DIR/report.json, DIR/fit.svg,
    /// DIR/residuals.svg and DIR/index.html. See docs/identify.md.
    Identify {
        /// The log: a CSV file with a header, or an MCAP file.
        log: PathBuf,
        /// The base scenario whose plant is identified (geometry taken as known): a built-in
        /// name or a TOML path [default: paper-asmdc].
        #[arg(long, default_value = "paper-asmdc")]
        scenario: String,
        /// The model: rigid, dc_motor or slip [default: from the base's plant].
        #[arg(long)]
        model: Option<String>,
        /// Which of the log's columns (CSV) or topics (MCAP) hold which signal, e.g.
        /// `t=time,v=odom_v,w=odom_w,tau_r=effort_r,tau_l=effort_l` [default: wmr's trace
        /// names].
        #[arg(long, value_name = "MAP")]
        columns: Option<String>,
        /// Parameters held at the base's values instead of estimated, e.g.
        /// `coulomb_v,coulomb_w`.
        #[arg(long, value_name = "A,B")]
        fix: Option<String>,
        /// Confidence level of the intervals, in (0, 1).
        #[arg(long, default_value_t = 0.95)]
        confidence: f64,
        /// Output folder [default: out/LOG-identify, LOG the log's file name without its
        /// extension].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the --out folder even if it holds files wmr did not write (never the
        /// current or home folder, nor one holding an input).
        #[arg(long)]
        force: bool,
    },
    /// List every registered plug-in with its parameters and defaults, and the built-ins.
    List,
}

fn main() -> ExitCode {
    let code = match Args::parse().command {
        Command::Run {
            scenario,
            out,
            force,
            no_trace,
        } => run(&scenario, Out { dir: out, force }, no_trace),
        Command::Show { name } => match wmr_scenarios::builtin(&name) {
            Some(s) => say(&s.to_toml()).err().unwrap_or(cli::DONE),
            None => fail(&UnknownScenario::new(&name).into()),
        },
        Command::Montecarlo {
            scenario,
            runs,
            seed,
            threads,
            threshold,
            transient,
            shard,
            out,
            force,
            quiet,
        } => {
            let out = Out { dir: out, force };
            let flags = Flags {
                runs,
                seed,
                threshold,
                transient,
            };
            match shard.map(|s| s.parse::<Shard>()).transpose() {
                Ok(Some(shard)) => monte_carlo_shard(&scenario, &flags, shard, threads, out, quiet),
                Ok(None) => monte_carlo(&scenario, &flags, threads, out, quiet),
                Err(e) => fail(&e.into()),
            }
        }
        Command::Merge { shards, out, force } => merge(&shards, Out { dir: out, force }),
        Command::Tune {
            scenario,
            budget,
            seed,
            threads,
            out,
            force,
            quiet,
        } => {
            let progress = !quiet && std::io::IsTerminal::is_terminal(&std::io::stderr());
            let flags = TuneFlags {
                budget,
                seed,
                threads,
            };
            tune(&scenario, &flags, Out { dir: out, force }, progress)
        }
        Command::Identify {
            log,
            scenario,
            model,
            columns,
            fix,
            confidence,
            out,
            force,
        } => {
            let flags = IdentifyFlags {
                model,
                columns,
                fix,
                confidence,
            };
            identify(&log, &scenario, &flags, Out { dir: out, force })
        }
        Command::List => say(&cli::list()).err().unwrap_or(cli::DONE),
    };
    ExitCode::from(code)
}

/// `--out` and `--force` of a subcommand.
struct Out {
    dir: Option<PathBuf>,
    force: bool,
}

impl Out {
    /// Begins the output folder of `program` [default: `default`] that reads `inputs`.
    fn begin<P: AsRef<std::path::Path>>(
        self,
        program: &str,
        default: impl FnOnce() -> PathBuf,
        inputs: impl IntoIterator<Item = P>,
    ) -> Result<ResultDir, StudyError> {
        Ok(ResultDir::options(program)
            .inputs(inputs)
            .force(self.force)
            .begin(&self.dir.unwrap_or_else(default))?)
    }
}

fn fail(e: &StudyError) -> u8 {
    complain(&e.to_string());
    cli::exit_code(e)
}

fn run(scenario: &str, out: Out, no_trace: bool) -> u8 {
    let result = (|| {
        let s = wmr_scenarios::load(scenario)?;
        let dir = out.begin(
            "wmr run",
            || PathBuf::from("out").join(&s.name),
            wmr_scenarios::scenario_file(scenario),
        )?;
        let outcome = if no_trace {
            output::run(&s, false)
        } else {
            output::run_streaming(&dir, "", &s)?
        };
        output::write(&dir, "", &s, &outcome)?;
        let target = dir.commit()?;
        Ok::<_, StudyError>((s, outcome, target))
    })();
    let (s, outcome, target) = match result {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    if let Err(code) = say(&cli::summary(&s, &outcome, &target)) {
        return code;
    }
    match outcome.status() {
        Ok(status) if status.is_complete() => cli::DONE,
        Ok(status) => {
            let why = match &status {
                output::Status::Diverged(e) => e.to_string(),
                other => format!("the run is {}", other.name()),
            };
            complain(&format!(
                "{}: {why}; its results up to there are in {}",
                s.name,
                target.display()
            ));
            cli::NOT_COMPLETE
        }
        Err(e) => {
            complain(&e.to_string());
            cli::REFUSED
        }
    }
}

fn monte_carlo(scenario: &str, flags: &Flags, threads: Option<usize>, out: Out, quiet: bool) -> u8 {
    let result = (|| {
        let (s, spec, dir) = begin(scenario, flags, threads, out, "")?;
        let started = std::time::Instant::now();
        let study = montecarlo::run(&s, &spec, 0..spec.runs, threads, &cli::bar(!quiet))?;
        let target = write_study(dir, &s, &study, "wmr montecarlo", started)?;
        Ok::<_, StudyError>((study, target))
    })();
    written(result, "")
}

/// The scenario and its Monte Carlo specification, checked, and the output folder begun
/// [default: `out/NAME-montecarlo` + `suffix`].
fn begin(
    scenario: &str,
    flags: &Flags,
    threads: Option<usize>,
    out: Out,
    suffix: &str,
) -> Result<(Scenario, MonteCarlo, ResultDir), StudyError> {
    let s = wmr_scenarios::load(scenario)?;
    let spec = wmr_batch::spec_with(&s, flags)?;
    wmr_batch::check_threads(threads)?;
    let dir = out.begin(
        "wmr montecarlo",
        || PathBuf::from("out").join(format!("{}-montecarlo{suffix}", s.name)),
        wmr_scenarios::scenario_file(scenario),
    )?;
    Ok((s, spec, dir))
}

/// Stages a whole study's runs.csv, summary.json, histogram.svg and index.html into `dir` and
/// commits it.
fn write_study(
    dir: ResultDir,
    base: &Scenario,
    study: &Study,
    program: &str,
    started: std::time::Instant,
) -> Result<PathBuf, StudyError> {
    montecarlo::write(&dir, "", study)?;
    let entry = McEntry {
        scenario: base,
        study,
        subdir: "",
    };
    montecarlo::page::page(&dir, program, &[entry], None, started)?;
    Ok(dir.commit()?)
}

/// Prints the summary of a written study (after `what`) and gives the exit status.
fn written(result: Result<(Study, PathBuf), StudyError>, what: &str) -> u8 {
    match result {
        Ok((study, dir)) => {
            let text = format!(
                "{}{what}wrote runs.csv, summary.json, histogram.svg and index.html to {}\n",
                study.summary().text(),
                dir.display()
            );
            say(&text).err().unwrap_or(cli::DONE)
        }
        Err(e) => fail(&e),
    }
}

fn monte_carlo_shard(
    scenario: &str,
    flags: &Flags,
    shard: Shard,
    threads: Option<usize>,
    out: Out,
    quiet: bool,
) -> u8 {
    let result = (|| {
        let suffix = format!("-shard-{}-of-{}", shard.index, shard.count);
        let (s, spec, dir) = begin(scenario, flags, threads, out, &suffix)?;
        let study = montecarlo::run(
            &s,
            &spec,
            shard.range(spec.runs),
            threads,
            &cli::bar(!quiet),
        )?;
        montecarlo::folder::write(&dir, shard, &study)?;
        Ok::<_, StudyError>((study, dir.commit()?))
    })();
    match result {
        Ok((study, dir)) => {
            let text = format!(
                "{}: shard {shard}, runs {}..{} of {} (seed {}); wrote runs.csv and {} to {}\n",
                study.scenario,
                study.range.start,
                study.range.end,
                study.spec.runs,
                study.spec.seed,
                MANIFEST,
                dir.display()
            );
            say(&text).err().unwrap_or(cli::DONE)
        }
        Err(e) => fail(&e),
    }
}

fn merge(shards: &[PathBuf], out: Out) -> u8 {
    let result = (|| {
        let started = std::time::Instant::now();
        let study = montecarlo::folder::merge(shards)?;
        let base = study.base()?;
        let dir = out.begin(
            "wmr merge",
            || PathBuf::from("out").join(format!("{}-montecarlo", study.scenario)),
            shards,
        )?;
        let target = write_study(dir, &base, &study, "wmr merge", started)?;
        Ok::<_, StudyError>((study, target))
    })();
    written(result, &format!("merged {} shards; ", shards.len()))
}

/// The flags of `wmr tune` that change the search.
struct TuneFlags {
    budget: Option<u64>,
    seed: Option<u64>,
    threads: Option<usize>,
}

/// Shows the search on stderr, one line rewritten per evaluation.
struct TuneProgress;

impl TuneObserver for TuneProgress {
    fn evaluated(&mut self, e: &Evaluation, best: &Evaluation) {
        eprint!(
            "\rgeneration {:>4}, evaluation {:>5}: best objective {:.6e}{}   ",
            e.generation,
            e.index + 1,
            best.scores.objective,
            if best.scores.feasible() {
                ""
            } else {
                " (infeasible)"
            }
        );
    }
}

/// `wmr tune`: tunes, writes the four files and the page, prints the initial-vs-tuned table
/// on validation draws. `progress` shows the search on stderr. Ctrl-C stops after the
/// generation under way and still writes the best so far; the program then says the tuning
/// was interrupted and exits 1 (results written, not complete).
fn tune(scenario: &str, flags: &TuneFlags, out: Out, progress: bool) -> u8 {
    let started = std::time::Instant::now();
    // The first Ctrl-C stops after the generation under way (the best so far is still
    // written); a second one ends the program at once.
    let stop = Arc::new(AtomicBool::new(false));
    let result = (|| {
        wmr_batch::check_threads(flags.threads)?;
        let s = wmr_scenarios::load(scenario)?;
        let name = s.name.clone();
        let problem = wmr_studies::tune::problem(s, flags.budget, flags.seed)?;
        // The folder is checked and locked before the search, not after.
        let dir = out.begin(
            "wmr tune",
            || PathBuf::from("out").join(format!("{name}-tune")),
            wmr_scenarios::scenario_file(scenario),
        )?;
        let flag = Arc::clone(&stop);
        let _ = ctrlc::set_handler(move || {
            if flag.swap(true, Ordering::SeqCst) {
                std::process::exit(130);
            }
            eprintln!("\nstopping after this generation (Ctrl-C again to quit now)");
        });
        let mut bar = TuneProgress;
        let observer = progress.then_some(&mut bar as &mut dyn TuneObserver);
        let results = wmr_studies::tune::run(problem, flags.threads, &stop, observer)?;
        if progress {
            eprintln!();
        }
        wmr_studies::tune::write(&dir, &results)?;
        wmr_studies::tune::page(&dir, &results, started)?;
        let dir = dir.commit()?;
        Ok::<_, StudyError>(results.text(&dir))
    })();
    let mut text = match result {
        Ok(text) => text,
        Err(e) => return fail(&e),
    };
    let interrupted = stop.load(Ordering::SeqCst);
    if interrupted {
        text.push_str("stopped by Ctrl-C: the best so far is written, the budget was not spent\n");
    }
    say(&text).err().unwrap_or(if interrupted {
        cli::NOT_COMPLETE
    } else {
        cli::DONE
    })
}

/// The flags of `wmr identify` that change the identification.
struct IdentifyFlags {
    model: Option<String>,
    columns: Option<String>,
    fix: Option<String>,
    confidence: f64,
}

impl IdentifyFlags {
    /// The identification's options and the column map; refused naming the flag.
    fn parse(&self) -> Result<(Options, ColumnMap), IdentifyError> {
        let model = self
            .model
            .as_deref()
            .map(ModelKind::from_name)
            .transpose()?;
        let fixed = self
            .fix
            .as_deref()
            .map(|list| {
                list.split(',')
                    .map(str::trim)
                    .filter(|n| !n.is_empty())
                    .map(String::from)
                    .collect()
            })
            .unwrap_or_default();
        let options = Options {
            model,
            confidence: self.confidence,
            fixed,
            ..Options::default()
        };
        options.validate().map_err(|e| match e {
            IdentifyError::Option { message, .. } => IdentifyError::Option {
                option: "--confidence".into(),
                message,
            },
            other => other,
        })?;
        let columns = match &self.columns {
            Some(text) => ColumnMap::parse(text)?,
            None => ColumnMap::default(),
        };
        Ok((options, columns))
    }
}

/// `wmr identify`: every input is read and the identification done before the output folder
/// is begun, so a refusal (a flag, the scenario, the log, what the log cannot determine)
/// writes nothing; then the five files are staged and committed together.
fn identify(log: &std::path::Path, scenario: &str, flags: &IdentifyFlags, out: Out) -> u8 {
    let started = std::time::Instant::now();
    let result = (|| {
        let (options, columns) = flags.parse()?;
        let base = wmr_scenarios::load(scenario)?;
        let results = wmr_studies::identify::run(log, &columns, base, &options)?;
        let stem = log
            .file_stem()
            .map_or("log".into(), |s| s.to_string_lossy().into_owned());
        let inputs =
            std::iter::once(log.to_path_buf()).chain(wmr_scenarios::scenario_file(scenario));
        let dir = out.begin(
            "wmr identify",
            || PathBuf::from("out").join(format!("{stem}-identify")),
            inputs,
        )?;
        wmr_studies::identify::write(&dir, &results)?;
        wmr_studies::identify::page(&dir, &results, started)?;
        let dir = dir.commit()?;
        Ok::<_, StudyError>(results.text(&dir))
    })();
    match result {
        Ok(text) => say(&text).err().unwrap_or(cli::DONE),
        Err(e) => fail(&e),
    }
}
