//! The `grainflow` command: run a scenario, run a benchmark, run binary collisions, run a
//! parameter study.
//!
//! Every user error (a bad scenario file, a missing file, a checkpoint from another
//! scenario) is printed as one message and exits with status 2; an interrupted run exits
//! with status 130 after writing its checkpoint.

mod bench;
mod collide;
mod progress;
mod run;
mod sweep;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Discrete-element simulation of inelastic, frictional granular flows.
#[derive(Parser)]
#[command(name = "grainflow", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Worker threads (default: all cores).
    #[arg(long, global = true)]
    threads: Option<usize>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (the embedded settling bed when none is given).
    Run(run::RunArgs),
    /// Run a standard benchmark case and print its throughput.
    Bench(bench::BenchArgs),
    /// Binary-collision laboratory: sweep impact speed and angle, write CSV and PNG plots.
    Collide(collide::CollideArgs),
    /// Parameter study: run a scenario over a grid of values, write a CSV table and plots.
    Sweep(sweep::SweepArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if let Some(n) = cli.threads {
        if let Err(e) = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global()
        {
            eprintln!("error: cannot start {n} threads: {e}");
            return ExitCode::from(2);
        }
    }
    let outcome = match &cli.command {
        Command::Run(args) => run::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Collide(args) => collide::run(args).map(|()| ExitCode::SUCCESS),
        Command::Sweep(args) => sweep::run(args).map(|()| ExitCode::SUCCESS),
    };
    match outcome {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
