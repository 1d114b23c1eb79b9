//! The fuzz driver's command line: a bounded fuzz run (the default), replays of kept inputs,
//! and the seed corpus's writer. See the crate's README.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use clap::{Args, Parser, Subcommand};
use fuzz_targets::driver::{self, ChildArgs, RunArgs};
use fuzz_targets::{corpus, seeds, target_names};

#[derive(Parser)]
#[command(
    about = "Fuzzes the workspace's loaders and algorithms",
    args_conflicts_with_subcommands = true
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Cmd>,
    #[command(flatten)]
    run: RunOptions,
}

#[derive(Args)]
struct RunOptions {
    /// Time budget of each target (s).
    #[arg(long, default_value_t = 120.0)]
    seconds: f64,
    /// Input budget of each target.
    #[arg(long, default_value_t = 100_000)]
    inputs: u64,
    /// Seed of the mutations (the same seed gives the same inputs).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Targets run at once, each in its own child process.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Per-input time limit (s): a slower input is a failure. Generous against the load of a
    /// shared machine (the largest inputs, 1 MiB URDFs, take about 1 s on an idle core),
    /// tight against a blow-up in an input's size.
    #[arg(long, default_value_t = 10.0)]
    time_limit: f64,
    /// A child that starts no new input for this long (s) is killed as hung.
    #[arg(long, default_value_t = 30.0)]
    hang_limit: f64,
    /// The corpus folder (default: this crate's `corpus/`).
    #[arg(long)]
    corpus: Option<PathBuf>,
    /// Targets to run (default: all).
    targets: Vec<String>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Lists the targets.
    List,
    /// Replays files through a target's checks; exits non-zero if one fails.
    Replay {
        /// The target.
        target: String,
        /// The files.
        files: Vec<PathBuf>,
        /// Per-input time limit (s), as in a fuzz run.
        #[arg(long, default_value_t = 10.0)]
        time_limit: f64,
    },
    /// Writes the seed corpus through the crates' APIs.
    SeedCorpus {
        /// The corpus folder (default: this crate's `corpus/`).
        #[arg(long)]
        corpus: Option<PathBuf>,
    },
    /// Internal: the child process of one target.
    #[command(hide = true)]
    Child(ChildOptions),
}

#[derive(Args)]
struct ChildOptions {
    #[arg(long)]
    target: String,
    #[arg(long)]
    corpus: PathBuf,
    #[arg(long)]
    seed: u64,
    #[arg(long)]
    start: u64,
    #[arg(long)]
    inputs: u64,
    #[arg(long)]
    seconds: f64,
    #[arg(long)]
    time_limit: f64,
}

fn seconds(s: f64) -> Duration {
    Duration::try_from_secs_f64(s.max(0.0)).unwrap_or(Duration::MAX)
}

fn run(o: RunOptions) -> Result<ExitCode, String> {
    let targets = if o.targets.is_empty() {
        target_names().iter().map(|s| (*s).to_owned()).collect()
    } else {
        o.targets
    };
    let args = RunArgs {
        targets,
        duration: seconds(o.seconds),
        inputs: o.inputs,
        seed: o.seed,
        jobs: o.jobs,
        time_limit: seconds(o.time_limit),
        hang_limit: seconds(o.hang_limit),
        corpus: o.corpus.unwrap_or_else(corpus::default_dir),
        exe: driver::current_exe()?,
    };
    let findings = driver::run(&args)?;
    if findings.is_empty() {
        println!("no failure found");
        return Ok(ExitCode::SUCCESS);
    }
    println!("{} distinct failures:", findings.len());
    for f in &findings {
        println!("  {} {}: {}", f.target, f.path.display(), f.message);
    }
    Ok(ExitCode::FAILURE)
}

fn replay(target: &str, files: &[PathBuf], time_limit: f64) -> Result<ExitCode, String> {
    let outcomes = driver::replay_files(target, files, seconds(time_limit))?;
    let mut failed = 0;
    for o in &outcomes {
        if let Some(f) = &o.failure {
            failed += 1;
            println!("FAIL {} {}: {f}", target, o.path.display());
        }
    }
    println!(
        "replay {target}: {} passed, {failed} failed",
        outcomes.len() - failed
    );
    Ok(if failed == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}

fn child(o: ChildOptions) -> Result<ExitCode, String> {
    driver::run_child(&ChildArgs {
        target: o.target,
        corpus: o.corpus,
        seed: o.seed,
        start: o.start,
        inputs: o.inputs,
        duration: seconds(o.seconds),
        time_limit: seconds(o.time_limit),
    })?;
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        None => run(cli.run),
        Some(Cmd::List) => {
            target_names().iter().for_each(|t| println!("{t}"));
            Ok(ExitCode::SUCCESS)
        }
        Some(Cmd::Replay {
            target,
            files,
            time_limit,
        }) => replay(&target, &files, time_limit),
        Some(Cmd::SeedCorpus { corpus: dir }) => {
            seeds::write_seed_corpus(&dir.unwrap_or_else(corpus::default_dir))
                .map(|()| ExitCode::SUCCESS)
        }
        Some(Cmd::Child(o)) => child(o),
    };
    outcome.unwrap_or_else(|e| {
        eprintln!("fuzz-targets: {e}");
        ExitCode::from(2)
    })
}
