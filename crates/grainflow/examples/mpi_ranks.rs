//! A soft-sphere scenario on the ranks of `mpirun`, compared with the serial engine.
//!
//! ```text
//! mpirun -np 2 target/release/examples/mpi_ranks SCENARIO [--steps N] [--time-only]
//! ```
//!
//! Runs the scenario's steps decomposed over the ranks (docs/mpi.md; the process grid is
//! `[run] ranks` or chosen from the box), gathers the state at
//! rank 0 and, unless `--time-only`, runs the serial engine there and compares: exit 0 when
//! the states are bit-identical, 1 when they differ. Rank 0 prints the wall time of the
//! decomposed steps, the machine's load, the bytes each rank sent per step and where its steps
//! spent their time (`StepTimes`: its own work, and the exchanges, waiting included). A bad
//! configuration prints one line on rank 0 and every rank exits with status 2.

use grainflow::parallel::{Comm, DecomposedEngine, GatheredState, MpiComm, MpiSession};
use grainflow::scenario::{EngineSetup, RunLength, Scenario};
use grainflow::soft::SoftEngine;
use grainflow::Engine;
use std::process::ExitCode;
use std::time::Instant;

struct Args {
    scenario: String,
    steps: Option<u64>,
    time_only: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let mut parsed = Args {
        scenario: String::new(),
        steps: None,
        time_only: false,
    };
    while let Some(a) = args.next() {
        match a.as_str() {
            "--steps" => {
                let v = args.next().unwrap_or_default();
                let steps = v
                    .parse()
                    .map_err(|_| format!("--steps {v}: a number of steps"))?;
                parsed.steps = Some(steps);
            }
            "--time-only" => parsed.time_only = true,
            _ => parsed.scenario = a,
        }
    }
    if parsed.scenario.is_empty() {
        return Err("usage: mpi_ranks SCENARIO [--steps N] [--time-only]".into());
    }
    Ok(parsed)
}

fn main() -> ExitCode {
    let session = match MpiSession::init() {
        Ok(session) => session,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let comm = session.world();
    let rank = comm.rank();
    // Every rank parses and builds the same scenario, so every rank finds the same error.
    let setup = parse_args().and_then(|args| {
        let built = Scenario::load(args.scenario.as_ref())
            .and_then(|s| s.build())
            .map_err(|e| e.to_string())?;
        let steps = match (args.steps, built.run.length) {
            (Some(n), _) | (None, RunLength::Steps(n)) => n,
            (None, _) => return Err(format!("{}: give [run] steps or --steps", args.scenario)),
        };
        Ok((args, built, steps))
    });
    let (args, built, steps) = match setup {
        Ok(s) => s,
        Err(e) => return refuse(&comm, &e),
    };
    let EngineSetup::Soft { laws, settings } = built.engine else {
        return refuse(
            &comm,
            &format!("{}: not a soft-sphere scenario", args.scenario),
        );
    };
    let size = comm.size();
    let serial = match SoftEngine::new(built.particles, built.domain, laws, settings) {
        Ok(e) => e,
        Err(e) => return refuse(&comm, &format!("{}: {e}", args.scenario)),
    };
    let engine = DecomposedEngine::new(&comm, &serial, built.run.ranks);
    let mut engine = match engine {
        Ok(e) => e,
        Err(e) => return refuse(&comm, &format!("{}: {e}", args.scenario)),
    };
    let start = Instant::now();
    for _ in 0..steps {
        engine.step();
    }
    let seconds = start.elapsed().as_secs_f64();
    let bytes = engine.bytes_sent() as f64 / steps.max(1) as f64;
    let grid = engine.decomposition().grid();
    let owned = engine.owned_count();
    let ghosts = engine.local().particles().len() - owned;
    let migrations = engine.migrations();
    let gathered = engine.gather();
    let t = engine.step_times();
    let ms = |d: std::time::Duration| d.as_secs_f64() * 1e3 / steps.max(1) as f64;
    println!(
        "rank {rank}: {owned} owned, {ghosts} ghosts, {migrations} migrated out, {bytes:.0} bytes sent per step; \
         ms per step: drift {:.3}, agree {:.3}, rebuild {:.3}, forces {:.3}, pack {:.3}, exchange {:.3}, unpack {:.3}, total {:.3}",
        ms(t.drift), ms(t.agree), ms(t.rebuild), ms(t.forces), ms(t.pack), ms(t.exchange), ms(t.unpack), ms(t.total())
    );
    let Some(state) = gathered else {
        return ExitCode::SUCCESS;
    };
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "{} spheres, {steps} steps on {size} ranks {grid:?}: {seconds:.3} s, {:.3e} particle-steps/s (load {})",
        state.spheres.len(),
        state.spheres.len() as f64 * steps as f64 / seconds,
        load.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
    );
    if args.time_only {
        return ExitCode::SUCCESS;
    }
    let mut serial = serial;
    for _ in 0..steps {
        serial.step();
    }
    let reference = GatheredState::of(&serial);
    if state == reference {
        println!(
            "bit-identical to the serial engine: {} spheres, {} pair histories",
            state.spheres.len(),
            state.pairs.len()
        );
        ExitCode::SUCCESS
    } else {
        println!("the states differ from the serial engine's");
        ExitCode::FAILURE
    }
}

/// Rank 0 prints `message`; every rank waits for it (mpirun stops the others as soon as
/// one exits with an error) and exits with status 2.
fn refuse(comm: &MpiComm, message: &str) -> ExitCode {
    if comm.rank() == 0 {
        eprintln!("error: {message}");
    }
    comm.any(true);
    ExitCode::from(2)
}
