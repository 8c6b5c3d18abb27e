//! `grainflow bench NAME`: the standard cases of docs/benchmarks.md §3, embedded in the binary.

use clap::Args;
use grainflow::engine::EngineReport;
use grainflow::io::checkpoint::fingerprint;
use grainflow::parallel::BoxedComm;
use grainflow::run::{execute, RunOptions};
use grainflow::scenario::Scenario;
use std::path::Path;
use std::process::ExitCode;

/// The benchmark scenarios shipped under `examples/bench/`.
const CASES: &[(&str, &str)] = &[
    (
        "gas-32k",
        include_str!("../../../examples/bench/gas-32k.toml"),
    ),
    (
        "gas-32k-hertz",
        include_str!("../../../examples/bench/gas-32k-hertz.toml"),
    ),
    (
        "gas-32k-walton",
        include_str!("../../../examples/bench/gas-32k-walton.toml"),
    ),
    (
        "shear-32k",
        include_str!("../../../examples/bench/shear-32k.toml"),
    ),
    (
        "shear-1m",
        include_str!("../../../examples/bench/shear-1m.toml"),
    ),
];

/// The event-driven cases, run by collision count (`hard::bench`).
const HARD_CASES: &[&str] = &["hard-gas-1m", "hard-shear-110k"];

/// One line on each case, for `grainflow bench --list`.
const DESCRIPTIONS: &[(&str, &str)] = &[
    (
        "gas-32k",
        "soft: 32,768 spheres, periodic homogeneous cooling gas, 2000 steps",
    ),
    (
        "gas-32k-hertz",
        "soft: gas-32k with Hertz normal and Mindlin tangential laws",
    ),
    (
        "gas-32k-walton",
        "soft: gas-32k with Walton–Braun normal and Walton's incremental-slip friction",
    ),
    (
        "shear-32k",
        "soft: 32,768 spheres, Lees–Edwards simple shear at ν = 0.5",
    ),
    (
        "shear-1m",
        "soft: 10⁶ spheres, Lees–Edwards simple shear at ν = 0.5",
    ),
    (
        "hard-gas-1m",
        "hard: 10⁶ elastic smooth spheres at ν = 0.3, 2·10⁷ collisions (--side, --collisions)",
    ),
    (
        "hard-shear-110k",
        "hard: 110,592 spheres in simple shear, Walton's operator (--side, --collisions)",
    ),
];

/// Prints every case with its line.
fn list() {
    println!("benchmark cases (docs/benchmarks.md §3), run with `grainflow bench NAME`:");
    for (name, line) in DESCRIPTIONS {
        println!("  {name:<16} {line}");
    }
}

/// Arguments of `grainflow bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Benchmark name (e.g. gas-32k, hard-gas-1m); without one the cases are listed.
    name: Option<String>,
    /// List the cases, one line each.
    #[arg(long)]
    list: bool,
    /// Runs to take the median of (at least 1).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    repeat: u64,
    /// Hard cases only: lattice side instead of the standard one (scaling studies).
    #[arg(long)]
    side: Option<usize>,
    /// Hard cases only: collisions instead of the standard count.
    #[arg(long)]
    collisions: Option<u64>,
}

/// Runs `grainflow bench`.
/// Runs `grainflow bench`; a soft case on the processes of `comm` when there are several
/// (under `mpirun`, one run: each run takes the processes for itself).
pub fn run(args: &BenchArgs, comm: Option<BoxedComm>) -> grainflow::Result<ExitCode> {
    let Some(wanted) = args.name.as_deref().filter(|_| !args.list) else {
        list();
        return Ok(ExitCode::SUCCESS);
    };
    if HARD_CASES.contains(&wanted) && comm.is_some() {
        crate::say!(
            "error: the hard cases ({}) run on one process",
            HARD_CASES.join(", ")
        );
        return Ok(ExitCode::from(2));
    }
    if HARD_CASES.contains(&wanted) {
        return Ok(run_hard(args, wanted));
    }
    if comm.is_some() && args.repeat > 1 {
        crate::say!(
            "error: --repeat {}: on several processes a benchmark runs once; repeat the \
             mpirun instead",
            args.repeat
        );
        return Ok(ExitCode::from(2));
    }
    let Some((name, text)) = CASES.iter().find(|(n, _)| *n == wanted) else {
        let names: Vec<&str> = CASES
            .iter()
            .map(|(n, _)| *n)
            .chain(HARD_CASES.iter().copied())
            .collect();
        crate::say!(
            "error: unknown benchmark `{wanted}`; available: {} (`grainflow bench --list`)",
            names.join(", ")
        );
        return Ok(ExitCode::from(2));
    };
    for (flag, given) in [
        ("--side", args.side.is_some()),
        ("--collisions", args.collisions.is_some()),
    ] {
        if given {
            crate::say!(
                "error: {flag} is for the hard cases ({}) only; `{name}` is a soft case \
                 with a fixed size",
                HARD_CASES.join(", ")
            );
            return Ok(ExitCode::from(2));
        }
    }
    let label = format!("<embedded examples/bench/{name}.toml>");
    let scenario = Scenario::parse(text, Path::new(&label))?;
    let out = std::env::temp_dir().join(format!("grainflow-bench-{name}-{}", std::process::id()));
    let processes = comm.as_ref().map_or(1, |c| c.size());
    let mut comm = comm;
    let mut rates = Vec::new();
    for run in 0..args.repeat {
        // Startup (building the state, the first neighbour list) is part of the timed run.
        let started = std::time::Instant::now();
        let built = scenario.build()?;
        let report = execute(
            built,
            fingerprint(text),
            RunOptions {
                out_dir: out.clone(),
                resume: false,
                allow_changes: false,
                interrupt: None,
                on_progress: None,
                comm: comm.take(),
                scenario_text: Some(text),
            },
        )?;
        let wall = started.elapsed().as_secs_f64();
        let work = match report.summary.counters {
            EngineReport::Soft { steps, .. } => report.summary.particles as f64 * steps as f64,
            EngineReport::Hard { .. } => 0.0,
        };
        let rate = work / wall;
        say_out(&format!(
            "{name} run {}: {:.3e} particle-steps/s ({wall:.2} s, {processes} process{}, {} \
             threads each)",
            run + 1,
            rate,
            if processes == 1 { "" } else { "es" },
            rayon::current_num_threads()
        ));
        rates.push(rate);
    }
    rates.sort_by(f64::total_cmp);
    say_out(&format!(
        "{name}: median {:.3e} particle-steps/s over {} runs",
        rates[rates.len() / 2],
        rates.len()
    ));
    let _ = std::fs::remove_dir_all(&out);
    Ok(ExitCode::SUCCESS)
}

/// Prints a result line on stdout (rank 0 alone of several processes).
fn say_out(line: &str) {
    if !crate::processes::silent() {
        println!("{line}");
    }
}

/// Runs a hard-sphere case `repeat` times and prints collisions/s and events/s.
fn run_hard(args: &BenchArgs, name: &str) -> ExitCode {
    let mut rates = Vec::new();
    for run in 0..args.repeat {
        match grainflow::hard::bench::run_benchmark(name, args.side, args.collisions) {
            Ok(r) => {
                println!(
                    "{} run {}: {} spheres, {} collisions, {:.3e} collisions/s, {:.3e} events/s ({:.2} s, 1 thread)",
                    name,
                    run + 1,
                    r.spheres,
                    r.collisions,
                    r.collisions_per_second,
                    r.events_per_second,
                    r.wall_seconds
                );
                rates.push(r.collisions_per_second);
            }
            Err(message) => {
                crate::say!("error: {message}");
                return ExitCode::from(2);
            }
        }
    }
    rates.sort_by(f64::total_cmp);
    println!(
        "{}: median {:.3e} collisions/s over {} runs",
        name,
        rates[rates.len() / 2],
        rates.len()
    );
    ExitCode::SUCCESS
}
