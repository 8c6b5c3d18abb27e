//! `grainflow bench NAME`: the standard cases of docs/benchmarks.md §3, embedded in the binary.

use clap::Args;
use grainflow::engine::EngineReport;
use grainflow::io::checkpoint::fingerprint;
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

/// Arguments of `grainflow bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Benchmark name (e.g. gas-32k, hard-gas-1m).
    name: String,
    /// Runs to take the median of.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Hard cases only: lattice side instead of the standard one (scaling studies).
    #[arg(long)]
    side: Option<usize>,
    /// Hard cases only: collisions instead of the standard count.
    #[arg(long)]
    collisions: Option<u64>,
}

/// Runs `grainflow bench`.
pub fn run(args: &BenchArgs) -> grainflow::Result<ExitCode> {
    if HARD_CASES.contains(&args.name.as_str()) {
        return Ok(run_hard(args));
    }
    let Some((name, text)) = CASES.iter().find(|(n, _)| *n == args.name) else {
        let names: Vec<&str> = CASES
            .iter()
            .map(|(n, _)| *n)
            .chain(HARD_CASES.iter().copied())
            .collect();
        eprintln!(
            "error: unknown benchmark `{}`; available: {}",
            args.name,
            names.join(", ")
        );
        return Ok(ExitCode::from(2));
    };
    let label = format!("<embedded examples/bench/{name}.toml>");
    let scenario = Scenario::parse(text, Path::new(&label))?;
    let out = std::env::temp_dir().join(format!("grainflow-bench-{name}-{}", std::process::id()));
    let mut rates = Vec::new();
    for run in 0..args.repeat.max(1) {
        // Startup (building the state, the first neighbour list) is part of the timed run.
        let started = std::time::Instant::now();
        let built = scenario.build()?;
        let report = execute(
            built,
            fingerprint(text),
            RunOptions {
                out_dir: out.clone(),
                resume: false,
                interrupt: None,
                on_progress: None,
            },
        )?;
        let wall = started.elapsed().as_secs_f64();
        let work = match report.summary.counters {
            EngineReport::Soft { steps, .. } => report.summary.particles as f64 * steps as f64,
            EngineReport::Hard { .. } => 0.0,
        };
        let rate = work / wall;
        println!(
            "{name} run {}: {:.3e} particle-steps/s ({wall:.2} s, {} threads)",
            run + 1,
            rate,
            rayon::current_num_threads()
        );
        rates.push(rate);
    }
    rates.sort_by(f64::total_cmp);
    println!(
        "{name}: median {:.3e} particle-steps/s over {} runs",
        rates[rates.len() / 2],
        rates.len()
    );
    let _ = std::fs::remove_dir_all(&out);
    Ok(ExitCode::SUCCESS)
}

/// Runs a hard-sphere case `repeat` times and prints collisions/s and events/s.
fn run_hard(args: &BenchArgs) -> ExitCode {
    let mut rates = Vec::new();
    for run in 0..args.repeat.max(1) {
        match grainflow::hard::bench::run_benchmark(&args.name, args.side, args.collisions) {
            Ok(r) => {
                println!(
                    "{} run {}: {} spheres, {} collisions, {:.3e} collisions/s, {:.3e} events/s ({:.2} s, 1 thread)",
                    args.name,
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
                eprintln!("error: {message}");
                return ExitCode::from(2);
            }
        }
    }
    rates.sort_by(f64::total_cmp);
    println!(
        "{}: median {:.3e} collisions/s over {} runs",
        args.name,
        rates[rates.len() / 2],
        rates.len()
    );
    ExitCode::SUCCESS
}
