//! The `grainflow` command: run a scenario, run a benchmark, run binary collisions, run a
//! parameter study, write a starter scenario, print shell completions.
//!
//! Every user error (a bad scenario file, a missing file, a checkpoint from another
//! scenario, a bad flag) is printed as one message and exits with status 2; a run or study
//! stopped by Ctrl-C, SIGTERM or SIGHUP exits with status 130 after writing its
//! checkpoint and summary. Messages go to stderr with `write!`, never `eprintln!`: a
//! closed stderr (`grainflow run X 2>&1 | head -1`) loses the messages, not the run.

/// `eprintln!` that ignores a failed write (a closed pipe) instead of panicking.
#[macro_export]
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        if !$crate::processes::silent() {
            let _ = writeln!(std::io::stderr(), $($arg)*);
        }
    }};
}

mod bench;
mod collide;
mod new;
mod outdir;
mod processes;
mod progress;
mod run;
mod signals;
mod sweep;

use clap::{CommandFactory, Parser, Subcommand};
use std::process::ExitCode;

/// Discrete-element simulation of inelastic, frictional granular flows.
#[derive(Parser)]
#[command(
    name = "grainflow",
    version,
    about,
    after_help = "Examples:\n  grainflow new settling-bed && grainflow run settling-bed.toml -o bed\n  \
                  grainflow run examples/simple-shear.toml -o shear --threads 4\n  \
                  grainflow sweep examples/studies/restitution.toml\n  \
                  grainflow bench --list"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Worker threads (default: all cores, shared among the processes of an `mpirun` on
    /// this machine; at most the number of cores, more is capped there with a warning;
    /// results do not depend on it).
    #[arg(long, global = true)]
    threads: Option<usize>,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario (the embedded settling bed when none is given).
    #[command(
        after_help = "Examples:\n  grainflow run examples/settling-bed.toml -o bed\n  \
                            grainflow run examples/settling-bed.toml -o bed --resume   \
                            # after Ctrl-C, SIGTERM or a kill\n  \
                            grainflow run tilted.toml -o bed --resume --allow-changes   \
                            # continue under new gravity\n  \
                            grainflow run other.toml -o bed --force   # replace bed's files\n\n\
                            Exit status: 0 done, 2 user error, 130 stopped by SIGINT/SIGTERM/SIGHUP \
                            (checkpoint and summary written)."
    )]
    Run(run::RunArgs),
    /// Run a standard benchmark case and print its throughput (no case: list them).
    #[command(after_help = "Examples:\n  grainflow bench --list\n  \
                            grainflow bench gas-32k --repeat 3\n  \
                            grainflow bench hard-gas-1m --side 50 --collisions 1000000")]
    Bench(bench::BenchArgs),
    /// Binary-collision laboratory: sweep impact speed and angle, write CSV and PNG plots.
    #[command(
        after_help = "Example:\n  grainflow collide examples/collide/fig25-3_restitution.toml -o fig25-3"
    )]
    Collide(collide::CollideArgs),
    /// Parameter study: run a scenario over a grid of values, write a CSV table and plots.
    #[command(
        after_help = "Example:\n  grainflow sweep examples/studies/restitution.toml -o restitution\n  \
                            (Ctrl-C or SIGTERM stops it; the same command continues it)"
    )]
    Sweep(sweep::SweepArgs),
    /// Write a commented starter scenario that runs as written.
    #[command(after_help = "Examples:\n  grainflow new settling-bed\n  \
                            grainflow new hard-gas gas.toml && grainflow run gas.toml -o gas")]
    New(new::NewArgs),
    /// Print the JSON Schema of the scenario format (for editors; docs/scenario.schema.json).
    #[command(after_help = "Example:\n  grainflow schema > scenario.schema.json   \
                            # then '#:schema ./scenario.schema.json' as a scenario's first line \
                            (Taplo, Even Better TOML)")]
    Schema,
    /// Print a shell completion script.
    #[command(
        after_help = "Examples:\n  grainflow completions bash > ~/.local/share/bash-completion/completions/grainflow\n  \
                            grainflow completions zsh > ~/.zfunc/_grainflow\n  \
                            grainflow completions fish > ~/.config/fish/completions/grainflow.fish"
    )]
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
}

/// The thread count to use for `--threads requested`, or the message refusing it.
fn threads(requested: usize) -> Result<usize, String> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    match requested {
        0 => Err(
            "--threads 0: give at least 1 worker thread (or leave --threads out for all cores)"
                .into(),
        ),
        n if n > cores => {
            say!("warning: --threads {n} is more than the {cores} cores here; using {cores}");
            Ok(cores)
        }
        n => Ok(n),
    }
}

/// Stack of each worker thread; the command runs on one of them.
const WORKER_STACK_BYTES: usize = 16 << 20;

fn main() -> ExitCode {
    let cli = Cli::parse();
    let launch = processes::launch();
    if launch.is_some() && !matches!(cli.command, Command::Run(_) | Command::Bench(_)) {
        say!(
            "error: started as one of several processes (mpirun): only `grainflow run` and \
             `grainflow bench` run on several; start this command as one process"
        );
        return ExitCode::from(2);
    }
    #[cfg(feature = "mpi")]
    let session = match launch.map(|_| grainflow::parallel::MpiSession::init()) {
        Some(Err(e)) => {
            say!("error: cannot start MPI: {e}");
            return ExitCode::from(2);
        }
        Some(Ok(session)) => Some(session),
        None => None,
    };
    #[cfg(feature = "mpi")]
    let comm = match (&session, launch) {
        (Some(session), Some(l)) => {
            use grainflow::parallel::Comm as _;
            let world = session.world();
            if world.size() != l.size {
                say!(
                    "error: started as one of {} processes, but MPI sees {}: this grainflow \
                     is linked to another MPI than the launcher's (mpirun) — use the mpirun \
                     of the MPI it was built with (docs/mpi.md)",
                    l.size,
                    world.size()
                );
                return ExitCode::from(2);
            }
            Some(Box::new(world) as grainflow::parallel::BoxedComm)
        }
        _ => None,
    };
    #[cfg(not(feature = "mpi"))]
    let comm = match launch {
        Some(l) => {
            say!(
                "error: started as one of {} processes (mpirun), but this grainflow was built \
                 without MPI: build it with `cargo build --release -p grainflow-cli --features \
                 mpi` (docs/mpi.md), or run it as one process",
                l.size
            );
            return ExitCode::from(2);
        }
        None => None,
    };
    let mut pool = rayon::ThreadPoolBuilder::new().stack_size(WORKER_STACK_BYTES);
    if let (None, Some(l)) = (cli.threads, launch) {
        // The processes on one machine share its cores.
        let cores = std::thread::available_parallelism().map_or(1, usize::from);
        pool = pool.num_threads((cores / l.local_size).max(1));
    }
    if let Some(requested) = cli.threads {
        match threads(requested) {
            Ok(n) => pool = pool.num_threads(n),
            Err(message) => {
                say!("error: {message}");
                return ExitCode::from(2);
            }
        }
    }
    let pool = match pool.build() {
        Ok(pool) => pool,
        Err(e) => {
            say!("error: cannot start the worker threads: {e}");
            return ExitCode::from(2);
        }
    };
    // The whole command runs on a worker of the pool, so a parallel loop starts its work
    // there instead of handing it over from the main thread and sleeping until it is done:
    // with one thread a loop then runs inline, without waking or parking any thread.
    let outcome = pool.install(move || match &cli.command {
        Command::Run(args) => run::run(args, comm),
        Command::Bench(args) => bench::run(args, comm),
        Command::Collide(args) => collide::run(args).map(|()| ExitCode::SUCCESS),
        Command::Sweep(args) => sweep::run(args),
        Command::New(args) => Ok(new::run(args)),
        Command::Schema => {
            print!(
                "{}",
                grainflow::scenario::json_schema::scenario_json_schema_text()
            );
            Ok(ExitCode::SUCCESS)
        }
        Command::Completions { shell } => {
            clap_complete::generate(
                *shell,
                &mut Cli::command(),
                "grainflow",
                &mut std::io::stdout(),
            );
            Ok(ExitCode::SUCCESS)
        }
    });
    match outcome {
        Ok(code) => code,
        Err(e) => {
            say!("error: {e}");
            // Every process meets the same scenario, checkpoint, refusal or failure; a file
            // error is rank 0's alone, while the others may wait in a collective for it:
            // MPI_Abort ends them all.
            #[cfg(feature = "mpi")]
            if let (Some(session), grainflow::Error::Io { .. }) = (&session, &e) {
                session.world().abort(2);
            }
            ExitCode::from(2)
        }
    }
}
