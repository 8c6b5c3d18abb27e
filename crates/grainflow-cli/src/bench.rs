//! `grainflow bench NAME`: the standard cases of BENCHMARKS.md, embedded in the binary.

use clap::Args;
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

/// Arguments of `grainflow bench`.
#[derive(Args)]
pub struct BenchArgs {
    /// Benchmark name (e.g. gas-32k).
    name: String,
    /// Runs to take the median of.
    #[arg(long, default_value_t = 1)]
    repeat: usize,
}

/// Runs `grainflow bench`.
pub fn run(args: &BenchArgs) -> grainflow::Result<ExitCode> {
    let Some((name, text)) = CASES.iter().find(|(n, _)| *n == args.name) else {
        let names: Vec<&str> = CASES.iter().map(|(n, _)| *n).collect();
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
            &built,
            fingerprint(text),
            RunOptions {
                out_dir: out.clone(),
                resume: false,
                interrupt: None,
                on_progress: None,
            },
        )?;
        let wall = started.elapsed().as_secs_f64();
        let work = report.summary["particles"].as_f64().unwrap_or(0.0)
            * report.summary["steps"].as_f64().unwrap_or(0.0);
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
