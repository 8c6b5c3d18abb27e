//! `grainflow collide STUDY.toml [-o OUT]`: the binary-collision laboratory.
//!
//! Runs the single collisions (sphere–sphere or sphere–wall) or the quasi-static loops a
//! study file describes, with the soft engine's own integrator, and writes
//! `OUT/collisions.csv` (or `OUT/loop.csv`) and `OUT/<experiment>.png`. The study format is
//! documented in `grainflow::lab::study`; `examples/collide/` holds one file per chapter
//! figure. Parameters out of range are reported with their key, value and allowed range
//! (exit status 2).

use clap::Args;
use grainflow::lab::Study;
use std::path::PathBuf;

/// Arguments of `grainflow collide`.
#[derive(Args, Debug, Clone)]
pub struct CollideArgs {
    /// Study file (TOML): experiment, spheres, sweep and contact laws.
    pub study: PathBuf,
    /// Output folder (default: `out/<study file stem>`).
    #[arg(short, long)]
    pub out: Option<PathBuf>,
    /// Time steps per estimated contact time, overriding the file's `steps_per_contact`.
    #[arg(long)]
    pub steps_per_contact: Option<f64>,
}

/// Runs `grainflow collide`.
pub fn run(args: &CollideArgs) -> Result<(), grainflow::Error> {
    let mut study = Study::read(&args.study)?;
    if let Some(steps) = args.steps_per_contact {
        study.steps_per_contact = steps;
    }
    let prepared = study
        .prepare()
        .map_err(|invalid| grainflow::Error::Invalid {
            path: args.study.clone(),
            invalid,
        })?;
    let out = args.out.clone().unwrap_or_else(|| {
        let stem = args.study.file_stem().unwrap_or_default();
        PathBuf::from("out").join(stem)
    });
    let written = prepared.run(&out)?;
    for path in written {
        crate::say!("wrote {}", path.display());
    }
    Ok(())
}
