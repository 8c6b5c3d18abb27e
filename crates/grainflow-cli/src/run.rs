//! `grainflow run [SCENARIO] [--out DIR] [--resume]`.

use crate::progress::Reporter;
use clap::Args;
use grainflow::io::checkpoint::fingerprint;
use grainflow::run::{execute, RunOptions};
use grainflow::scenario::{Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `grainflow run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scenario file (TOML). Without one, the embedded settling-bed scenario runs.
    scenario: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "grainflow-out")]
    out: PathBuf,
    /// Continue the run whose checkpoint is in the output directory.
    #[arg(long)]
    resume: bool,
    /// No progress display.
    #[arg(long, short)]
    quiet: bool,
}

/// Loads the scenario (or the embedded default) and its fingerprint.
pub fn load(path: Option<&PathBuf>) -> grainflow::Result<(Scenario, u64)> {
    match path {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| grainflow::Error::io(path, e))?;
            Ok((Scenario::parse(&text, path)?, fingerprint(&text)))
        }
        None => Ok((
            Scenario::parse(DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME.as_ref())?,
            fingerprint(DEFAULT_SCENARIO),
        )),
    }
}

/// Runs `grainflow run`.
pub fn run(args: &RunArgs) -> grainflow::Result<ExitCode> {
    let (scenario, fingerprint) = load(args.scenario.as_ref())?;
    let built = scenario.build()?;
    let interrupt = Arc::new(AtomicBool::new(false));
    {
        let flag = Arc::clone(&interrupt);
        // A second Ctrl-C while the checkpoint is written falls through to the default.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::Relaxed));
    }
    let mut reporter = Reporter::new(args.quiet);
    let mut report = |p: &grainflow::run::Progress| reporter.report(p);
    let outcome = execute(
        built,
        fingerprint,
        RunOptions {
            out_dir: args.out.clone(),
            resume: args.resume,
            interrupt: Some(&interrupt),
            on_progress: Some(&mut report),
        },
    )?;
    reporter.finish();
    if !args.quiet {
        let s = &outcome.summary;
        eprintln!(
            "{} {} spheres, t = {:.4e}, {:.1} s wall, {:.3e} {}/s → {}",
            if outcome.interrupted {
                "interrupted:"
            } else {
                "done:"
            },
            s.particles,
            s.simulated_time,
            s.wall_seconds,
            s.throughput.per_second,
            s.throughput.unit,
            args.out.display()
        );
        if let Some(steady) = s.measured.as_ref().map(|m| &m.steady_state) {
            if s.shear_rate != 0.0 && !steady.detected {
                eprintln!(
                    "note: no steady state detected ({}); the averages in summary.json may \
                     include the start-up transient: run longer",
                    steady.reason.as_deref().unwrap_or("unknown")
                );
            }
        }
        if outcome.interrupted {
            eprintln!(
                "continue with: grainflow run {} --resume --out {}",
                args.scenario
                    .as_ref()
                    .map_or(String::new(), |p| p.display().to_string()),
                args.out.display()
            );
        }
    }
    Ok(if outcome.interrupted {
        ExitCode::from(130)
    } else {
        ExitCode::SUCCESS
    })
}
