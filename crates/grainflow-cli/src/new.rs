//! `grainflow new CASE [FILE]`: a commented starter scenario that runs as written.

use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// The starter scenarios.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Case {
    /// Soft spheres: 1500 glass beads falling onto a steel floor and coming to rest.
    SettlingBed,
    /// Soft spheres: Lees–Edwards simple shear of a periodic assembly.
    SimpleShear,
    /// Hard spheres: an inelastic, event-driven gas cooling in a periodic box.
    HardGas,
}

/// Arguments of `grainflow new`.
#[derive(Args)]
pub struct NewArgs {
    /// Which starter.
    case: Case,
    /// File to write (default: CASE.toml); an existing file is never overwritten.
    file: Option<PathBuf>,
}

const HARD_GAS: &str = r#"# Hard gas: 4096 smooth inelastic hard spheres (16³ simple cubic lattice at solid
# fraction ν = 0.2) in a fully periodic box, advanced collision by collision by the
# event-driven engine (docs/conventions.md §1). With restitution e < 1 the gas cools
# (Haff's law: T(t) = T0 / (1 + t/τ)²); thermo.csv shows the temperature fall.
# Lengths in sphere diameters, masses in sphere masses (density 6/π gives m = 1).

[run]
engine = "hard"
time = 2.0                 # simulated time (the event engine has no time step)
seed = 1                   # every random choice of the build

[output]
thermo_interval = 0.05     # a thermo.csv row every so much time
snapshot_interval = 0.5    # VTK + LAMMPS dump frames (0 = off)

[domain]
lo = [0.0, 0.0, 0.0]
hi = [21.8837, 21.8837, 21.8837]   # 16 × (π/(6·0.2))^{1/3}
periodic = [true, true, true]

[[materials]]
name = "grain"
density = 1.909859317102744        # 6/π, so that m = 1

[[particles]]
kind = "lattice"
lattice = "sc"
solid_fraction = 0.2
diameter = 1.0
material = "grain"
velocity = { distribution = "gaussian", std = 1.0, zero_momentum = true }

[hard]
operator = "smooth"        # no friction: only the normal restitution acts
restitution = 0.9
collapse = "tc"            # inelastic-collapse guard (§25.2): a sphere that collided less
collapse_time = 1e-5       # than this ago collides elastically (the TC model)
sample_interval = 0.1      # stress and temperature samples for summary.json
"#;

/// The text of a starter scenario.
pub fn text(case: Case) -> &'static str {
    match case {
        Case::SettlingBed => include_str!("../../../examples/settling-bed.toml"),
        Case::SimpleShear => include_str!("../../../examples/simple-shear.toml"),
        Case::HardGas => HARD_GAS,
    }
}

/// Runs `grainflow new`.
pub fn run(args: &NewArgs) -> ExitCode {
    let name = args.case.to_possible_value().expect("no skipped case");
    let path = args
        .file
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.toml", name.get_name())));
    let written = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&path)
        .and_then(|mut f| std::io::Write::write_all(&mut f, text(args.case).as_bytes()));
    match written {
        Ok(()) => {
            say!(
                "wrote {0}; run it with: grainflow run {0} -o {1}-out",
                path.display(),
                name.get_name()
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            say!("error: {}: {e}", path.display());
            ExitCode::from(2)
        }
    }
}
