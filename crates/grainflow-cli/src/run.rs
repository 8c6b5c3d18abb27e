//! `grainflow run [SCENARIO] [-o DIR] [--resume [--allow-changes]] [--force]`.

use crate::progress::Reporter;
use crate::{outdir, signals};
use clap::Args;
use grainflow::io::checkpoint::read_fingerprint;
use grainflow::parallel::BoxedComm;
use grainflow::run::{execute, RunOptions, CHECKPOINT_FILE, SCENARIO_COPY_FILE};
use grainflow::scenario::changes::{compare, physics_fingerprint, Change};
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
    /// differ from the one that wrote it in comments, outputs and end time (the run
    /// continues bit for bit), and with --allow-changes in gravity, the thermo grid and
    /// the steady-state stop.
    #[arg(long)]
    resume: bool,
    /// With --resume: continue the checkpoint under an edited scenario whose physical
    /// changes a running state can honour (`domain.gravity`, `output.thermo_*`,
    /// `run.until_steady`), the spheres and their contact histories carried over.
    #[arg(long, requires = "resume")]
    allow_changes: bool,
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

/// Whether `--resume` with `scenario` can continue the checkpoint in `out`: `Ok(false)`
/// when its physics is the checkpoint's (bit-exact), `Ok(true)` when it changed in
/// honoured keys only and `allow` is given, otherwise the refusal listing the changed
/// keys (compared against the run's `scenario.toml`) with their old and new values.
fn resume_check(
    scenario: &Scenario,
    fingerprint: u64,
    out: &Path,
    allow: bool,
) -> Result<bool, String> {
    let checkpoint = out.join(CHECKPOINT_FILE);
    let Some(written) = read_fingerprint(&checkpoint) else {
        // No readable checkpoint: the run itself says what is wrong with it.
        return Ok(false);
    };
    if written == fingerprint {
        return Ok(false);
    }
    // The copy is read as if it stood where the scenario does, so that the files both
    // name are the same files.
    let copy = out.join(SCENARIO_COPY_FILE);
    let old = std::fs::read_to_string(&copy)
        .ok()
        .and_then(|text| Scenario::parse(&text, &scenario.path).ok());
    let Some(old) = old else {
        return Err(format!(
            "{}: the checkpoint was written by a scenario with other physics (no readable {} \
             to list the changes)",
            checkpoint.display(),
            SCENARIO_COPY_FILE
        ));
    };
    let changed = compare(&old, scenario);
    if changed.is_empty() {
        return Err(format!(
            "{}: the checkpoint was written by a scenario with other physics; its keys are \
             those of {}, so a file it reads (a particle set's or a mesh wall's `file`) \
             has other contents now than when the run began: restore the file, or start a \
             new run",
            checkpoint.display(),
            copy.display()
        ));
    }
    let list = |c: &[&Change]| c.iter().map(|c| format!("\n  {c}")).collect::<String>();
    let (honoured, refused): (Vec<&Change>, Vec<&Change>) =
        changed.iter().partition(|c| c.honoured);
    if !refused.is_empty() {
        return Err(format!(
            "{}: the checkpoint was written by a scenario with other physics; these changes \
             cannot be honoured by a continued run:{}{}\n\
             only comments, outputs (snapshot_*, checkpoint_*, formats, profile) and the end \
             time (run.time, run.steps) may change for --resume, and with --allow-changes \
             domain.gravity, output.thermo_* and run.until_steady; start a new run otherwise",
            checkpoint.display(),
            list(&refused),
            if honoured.is_empty() {
                String::new()
            } else {
                format!("\n(these could be:{})", list(&honoured))
            }
        ));
    }
    if !allow {
        return Err(format!(
            "{}: the checkpoint was written by a scenario with other physics; changed:{}\n\
             a continued run can honour these: add --allow-changes to continue under them \
             (the state is carried over; the result is no longer that of one straight run)",
            checkpoint.display(),
            list(&honoured)
        ));
    }
    Ok(true)
}

/// The output directory taken for a run (rank 0 of several processes: the others leave it
/// to rank 0): its lock, and whether a resumed run continues under allowed changes.
fn take_out_dir(
    args: &RunArgs,
    scenario: &Scenario,
    fingerprint: u64,
) -> Result<(outdir::Lock, bool), String> {
    let lock = outdir::lock(&args.out)?;
    let mut allow_changes = false;
    if args.resume {
        allow_changes = resume_check(scenario, fingerprint, &args.out, args.allow_changes)?;
    } else {
        outdir::prepare_fresh(&args.out, fingerprint, args.force)?;
    }
    Ok((lock, allow_changes))
}

/// Runs `grainflow run`, on the processes of `comm` when there are several (under
/// `mpirun`): every process reads the scenario, rank 0 takes the output directory and
/// writes the files.
pub fn run(args: &RunArgs, comm: Option<BoxedComm>) -> grainflow::Result<ExitCode> {
    let (scenario, text) = load(args.scenario.as_ref())?;
    let fingerprint = physics_fingerprint(&scenario);
    let built = scenario.build()?;
    let root = comm.as_ref().is_none_or(|c| c.rank() == 0);
    let taken = if root {
        take_out_dir(args, &scenario, fingerprint).map(|(lock, allow)| (Some(lock), allow))
    } else {
        Ok((None, false))
    };
    // Every process learns rank 0's outcome.
    let (refused, allow_changes) = match &comm {
        Some(c) => (
            c.any(taken.is_err()),
            c.any(taken.as_ref().is_ok_and(|t| t.1)),
        ),
        None => (taken.is_err(), taken.as_ref().is_ok_and(|t| t.1)),
    };
    if refused {
        if let Err(message) = &taken {
            say!("error: {message}");
        }
        return Ok(ExitCode::from(2));
    }
    let _lock = taken.ok().and_then(|t| t.0);
    let interrupt = signals::interrupt_flag();
    let mut reporter = Reporter::new(args.quiet || !root);
    let mut report = |p: &grainflow::run::Progress| reporter.report(p);
    let outcome = execute(
        built,
        fingerprint,
        RunOptions {
            out_dir: args.out.clone(),
            resume: args.resume,
            allow_changes,
            interrupt: Some(&interrupt),
            on_progress: Some(&mut report),
            comm,
            scenario_text: Some(&text),
        },
    )?;
    reporter.finish();
    if !args.quiet && root {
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
