//! `grainflow run [SCENARIO] [-o DIR] [--resume] [--force]`.

use crate::physics::{changes, physics, physics_fingerprint};
use crate::progress::Reporter;
use crate::{outdir, signals};
use clap::Args;
use grainflow::io::checkpoint::read_fingerprint;
use grainflow::io::write_atomic;
use grainflow::run::{execute, RunOptions, CHECKPOINT_FILE};
use grainflow::scenario::{Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `grainflow run`.
#[derive(Args)]
pub struct RunArgs {
    /// Scenario file (TOML). Without one, the embedded settling-bed scenario runs.
    scenario: Option<PathBuf>,
    /// Output directory.
    #[arg(short, long, default_value = "grainflow-out")]
    out: PathBuf,
    /// Continue the run whose checkpoint is in the output directory. The scenario may
    /// differ from the one that wrote it in comments, outputs and end time only.
    #[arg(long)]
    resume: bool,
    /// Replace the files of another run in the output directory (files a run does not
    /// own are kept).
    #[arg(long, conflicts_with = "resume")]
    force: bool,
    /// No progress display.
    #[arg(long, short)]
    quiet: bool,
}

/// Loads the scenario (or the embedded default) and its text.
pub fn load(path: Option<&PathBuf>) -> grainflow::Result<(Scenario, String)> {
    match path {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| grainflow::Error::io(path, e))?;
            Ok((Scenario::parse(&text, path)?, text))
        }
        None => Ok((
            Scenario::parse(DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME.as_ref())?,
            DEFAULT_SCENARIO.to_string(),
        )),
    }
}

/// Name of the copy of the scenario text kept in the output directory.
const SCENARIO_COPY: &str = "scenario.toml";

/// Why `--resume` with `scenario` cannot continue the checkpoint in `out`: the physical
/// keys that changed since the run that wrote it (from its `scenario.toml`).
fn resume_refusal(scenario: &Scenario, fingerprint: u64, out: &Path) -> Option<String> {
    let written = read_fingerprint(&out.join(CHECKPOINT_FILE))?;
    if written == fingerprint {
        return None;
    }
    let copy = out.join(SCENARIO_COPY);
    let listed = std::fs::read_to_string(&copy)
        .ok()
        .and_then(|text| Scenario::parse(&text, &copy).ok())
        .map(|old| changes(&physics(&old), &physics(scenario)))
        .filter(|c| !c.is_empty());
    Some(match listed {
        Some(list) => format!(
            "{}: the checkpoint was written by a scenario with other physics; changed:\n  {}\n\
             only comments, outputs (snapshot_*, checkpoint_*, formats) and the end time \
             (run.time, run.steps) may change for --resume",
            out.join(CHECKPOINT_FILE).display(),
            list.join("\n  ")
        ),
        None => format!(
            "{}: the checkpoint was written by a scenario with other physics (no {} to list \
             the changes)",
            out.join(CHECKPOINT_FILE).display(),
            SCENARIO_COPY
        ),
    })
}

/// Runs `grainflow run`.
pub fn run(args: &RunArgs) -> grainflow::Result<ExitCode> {
    let (scenario, text) = load(args.scenario.as_ref())?;
    let fingerprint = physics_fingerprint(&scenario);
    let built = scenario.build()?;
    let refuse = |message: String| {
        say!("error: {message}");
        Ok(ExitCode::from(2))
    };
    let _lock = match outdir::lock(&args.out) {
        Ok(lock) => lock,
        Err(message) => return refuse(message),
    };
    if args.resume {
        if let Some(message) = resume_refusal(&scenario, fingerprint, &args.out) {
            return refuse(message);
        }
    } else if let Err(message) = outdir::prepare_fresh(&args.out, fingerprint, args.force) {
        return refuse(message);
    }
    write_atomic(&args.out.join(SCENARIO_COPY), text.as_bytes())?;
    let interrupt = signals::interrupt_flag();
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
        say!(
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
                say!(
                    "note: no steady state detected ({}); the averages in summary.json may \
                     include the start-up transient: run longer",
                    steady.reason.as_deref().unwrap_or("unknown")
                );
            }
        }
        say_what_to_open(&args.out);
        if outcome.interrupted {
            say!(
                "continue with: grainflow run {} --resume --out {}",
                args.scenario
                    .as_ref()
                    .map_or(String::new(), |p| p.display().to_string()),
                args.out.display()
            );
        }
    }
    Ok(signals::exit_code(outcome.interrupted))
}

/// Tells which files of `out` to open with what.
fn say_what_to_open(out: &Path) {
    let has = |pred: &dyn Fn(&str) -> bool| {
        std::fs::read_dir(out)
            .is_ok_and(|d| d.flatten().any(|e| pred(&e.file_name().to_string_lossy())))
    };
    let d = out.display();
    say!("open:");
    if has(&|n| n == "snapshots.pvd") {
        say!("  ParaView: {d}/snapshots.pvd (and {d}/box.vtu for the box)");
    }
    if has(&|n| n.starts_with("dump.") && n.ends_with(".lammpstrj")) {
        say!("  OVITO:    {d}/dump.*.lammpstrj");
    }
    say!("  table:    {d}/thermo.csv (one row per thermo interval), {d}/summary.json");
}
