//! `grainflow sweep STUDY.toml [--out DIR]`: parameter studies.
//!
//! Runs every grid point of the study (a base scenario and the values of some of its keys,
//! format in `grainflow::sweep`) into `OUT/points/NNN/`, in parallel, and writes
//! `OUT/results.csv` and `OUT/<y>_vs_<x>.png`. Points finished by an earlier run of the
//! same scenario text are skipped. A bad study (unknown key, a key path missing from the
//! base, a result missing from the summaries) is reported with the file, key, value and
//! what is allowed (exit status 2).

use clap::Args;
use grainflow::sweep::Study;
use std::path::PathBuf;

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
pub fn run(args: &SweepArgs) -> Result<(), grainflow::Error> {
    let study = Study::load(&args.study)?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args.study.file_stem().unwrap_or_default();
        PathBuf::from("out").join(stem)
    });
    eprintln!("{} points → {}/points/", study.points(), out.display());
    let report = study.run(&out)?;
    eprintln!(
        "{} points: {} run, {} already finished",
        report.points, report.ran, report.skipped
    );
    for path in report.written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
