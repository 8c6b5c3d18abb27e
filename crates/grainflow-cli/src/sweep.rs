//! `grainflow sweep STUDY.toml [--out DIR]`: parameter studies.
//!
//! Runs every grid point of the study (a base scenario and the values of some of its keys,
//! format in `grainflow::sweep`) into `OUT/points/NNN/`, in parallel, and writes
//! `OUT/results.csv` and `OUT/<y>_vs_<x>.png`. Points finished by an earlier run of the
//! same scenario text are skipped. Ctrl-C, SIGTERM or SIGHUP stop the study cleanly (exit
//! status 130): points in flight write their checkpoints and are resumed by the next
//! `grainflow sweep`, finished points are kept. A bad study (unknown key, a key path
//! missing from the base, a result missing from the summaries) is reported with the file,
//! key, value and what is allowed (exit status 2).

use crate::signals;
use clap::Args;
use grainflow::sweep::Study;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grainflow sweep`.
#[derive(Args, Debug, Clone)]
pub struct SweepArgs {
    /// Study file (TOML): base scenario, varied keys, results and plots.
    pub study: PathBuf,
    /// Output folder (default: `out/<study file stem>`).
    #[arg(short, long)]
    pub out: Option<PathBuf>,
}

/// Runs `grainflow sweep`.
pub fn run(args: &SweepArgs) -> Result<ExitCode, grainflow::Error> {
    let study = Study::load(&args.study)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args.study.file_stem().unwrap_or_default();
        PathBuf::from("out").join(stem)
    });
    say!("{} points → {}/points/", study.points(), out.display());
    let interrupt = signals::interrupt_flag();
    let report = study.run_until(&out, Some(&interrupt))?;
    say!(
        "{} points: {} run, {} already finished",
        report.points,
        report.ran,
        report.skipped
    );
    for path in &report.written {
        say!("wrote {}", path.display());
    }
    if report.interrupted {
        say!(
            "interrupted: finished points are kept; continue with: grainflow sweep {} --out {}",
            args.study.display(),
            out.display()
        );
    }
    Ok(signals::exit_code(report.interrupted))
}
