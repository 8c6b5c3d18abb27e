//! The file-writing run: a [`Simulation`] advanced to its end, with its outputs in a
//! directory a person can open.
//!
//! The simulation takes its own measurements (thermo rows, stress samples); this module
//! adds the outputs, each written when its [`Trigger`] fires: snapshots (VTK and LAMMPS
//! dumps), checkpoints, thermo.csv, and summary.json at the end. Everything a run needs to
//! continue — the simulation and the snapshot list — is one [`RunState`] value, saved as
//! the checkpoint, so `grainflow run SCENARIO --resume OUT` picks up exactly where the last
//! checkpoint left off and reaches the same state, bit for bit, as a straight run.
//!
//! Files in OUT/ (all written atomically): `summary.json`, `thermo.csv` with its sidecar
//! `thermo.columns.csv` (each column's dimension), `checkpoint.bin`,
//! `snapshots.pvd` + `snapshot.*.vtu` + `box.vtu` (ParaView; sheared, also `box.pvd` +
//! `box.*.vtu`, the moving cell), `dump.*.lammpstrj` (OVITO), `contacts.*.lammpstrj` (the contact network),
//! `final.data` (the state of the latest checkpoint — at the end, the final state — as a
//! LAMMPS data file),
//! `profile.csv` + `profile.png` + `profile.svg` (along an axis) or `profile.vtu` (on a grid)
//! with `[output.profile]` (its frames are kept in memory
//! only: a resumed run averages the frames taken since it resumed).

use crate::error::{Error, Result};
use crate::io::atomic::write_atomic;
use crate::io::lammps_data::{write_lammps_data, FINAL_DATA_FILE};
use crate::io::vtk::PvdCollection;
use crate::io::{checkpoint, contact_dump, dump, numbered_file_name, profile, summary, vtk};
use crate::material::Material;
use crate::measure::network::contact_records;
use crate::measure::per_sphere::SphereFields;
use crate::measure::profile::{Grid, ProfileSeries};
use crate::parallel::BoxedComm;
use crate::scenario::{Built, OutputSettings, ProfileCells, SnapshotFormat};
use crate::simulation::{Simulation, Summary, Trigger, Whole};
use crate::Domain;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Everything a run needs to continue after an interruption.
#[derive(Debug, Serialize, Deserialize)]
pub struct RunState {
    /// The simulation, with its engine, samples and thermo rows.
    pub simulation: Simulation,
    /// Snapshots written so far.
    pub snapshots: PvdCollection,
}

impl RunState {
    /// The run state of the checkpoint at `path` ([`checkpoint::load`]: this format,
    /// written for `fingerprint`, undamaged), checked and completed by
    /// [`Simulation::validate_restored`] (`spheres` of them when given) before it is used.
    pub fn load(path: &Path, fingerprint: u64, spheres: Option<usize>) -> Result<Self> {
        let mut state = checkpoint::load::<RunState>(path, fingerprint)?;
        state
            .simulation
            .validate_restored(spheres)
            .map_err(|message| Error::Checkpoint {
                path: path.to_path_buf(),
                message,
            })?;
        Ok(state)
    }
}

/// Where the run is, for a progress display.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time now.
    pub time: f64,
    /// Simulated time at the end.
    pub end_time: f64,
    /// Native steps so far: time steps (soft engine) or collisions (hard engine).
    pub step: u64,
    /// Work per wall second in this part of the run, in [`Progress::unit`] per second.
    pub throughput: f64,
    /// "particle-steps" (soft) or "collisions" (hard).
    pub unit: &'static str,
}

/// How a run is carried out.
pub struct RunOptions<'a> {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Continue from `out_dir/checkpoint.bin` instead of starting afresh.
    pub resume: bool,
    /// With `resume`: continue a checkpoint written under another scenario, taking over
    /// the changes a running state can honour ([`Simulation::apply_changes`]; the rest is
    /// refused). Without it a checkpoint continues only under a scenario with its physics
    /// ([`crate::scenario::changes::physics_fingerprint`]).
    pub allow_changes: bool,
    /// Set from outside (Ctrl-C) to stop after the current chunk, writing a checkpoint.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called after every chunk of work.
    pub on_progress: Option<&'a mut dyn FnMut(&Progress)>,
    /// The scenario's text, kept as `out_dir/scenario.toml` ([`SCENARIO_COPY_FILE`]) once
    /// the run's state is ready — after a resumed checkpoint has been accepted, so that a
    /// refused `--resume` leaves the copy of the run the checkpoint belongs to.
    pub scenario_text: Option<&'a str>,
    /// The processes of a run on several (under `mpirun`, docs/mpi.md): the soft engine is
    /// decomposed over them ([`Simulation::decompose`], the process grid `[run] ranks` or
    /// one chosen from the box), every process reads the scenario and the checkpoint, and
    /// rank 0 alone writes the files. `None` (or one process): the run is serial.
    pub comm: Option<BoxedComm>,
}

/// What a finished (or interrupted) run reports.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// The contents of `summary.json`.
    pub summary: Summary,
    /// True when the run stopped on the interrupt flag before its end.
    pub interrupted: bool,
}

/// Name of the checkpoint file in the output directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// Name of the thermo table in the output directory.
pub const THERMO_FILE: &str = "thermo.csv";

/// The copy of the scenario a run keeps in its output directory
/// ([`RunOptions::scenario_text`]).
pub const SCENARIO_COPY_FILE: &str = "scenario.toml";

/// Name of the sidecar naming each thermo column's dimension and meaning.
pub const THERMO_COLUMNS_FILE: &str = "thermo.columns.csv";

/// Wall seconds between rewrites of thermo.csv during a run (it is always written with a
/// checkpoint and at the end). Rewriting it at every row made small, finely sampled runs
/// quadratic in their row count.
const THERMO_WRITE_SECONDS: f64 = 2.0;

/// The file outputs of a run and when each is due. On several processes every rank
/// keeps the schedule and gathers with the others; rank 0 alone writes.
struct Outputs<'a> {
    dir: &'a Path,
    /// Whether this process writes the files.
    writes: bool,
    settings: &'a OutputSettings,
    materials: &'a [Material],
    snapshot: Trigger,
    checkpoint: Trigger,
    profile: Trigger,
    profiles: Option<ProfileSeries>,
    fingerprint: u64,
    thermo_written: Instant,
    thermo_columns_written: bool,
    checkpoint_written: Instant,
}

/// The cells of `[output.profile]` in `domain`.
fn profile_grid(domain: &Domain, cells: ProfileCells) -> Grid {
    match cells {
        ProfileCells::Along { axis, bins } => Grid::along(domain, axis, bins),
        ProfileCells::Grid(bins) => Grid::of(domain, bins),
    }
}

impl Outputs<'_> {
    /// Writes a snapshot of the simulation in every format asked for (collective on
    /// several processes).
    fn snapshot(&self, state: &mut RunState) -> Result<()> {
        let Some(whole) = state.simulation.whole() else {
            return Ok(());
        };
        let e = whole.engine();
        let index = state.snapshots.entries().len() as u64;
        // The per-sphere fields, computed once for the formats that carry them.
        let fields = std::cell::OnceCell::new();
        let fields = || fields.get_or_init(|| SphereFields::of(&whole));
        for format in &self.settings.formats {
            match format {
                SnapshotFormat::Vtk | SnapshotFormat::VtkBinary => {
                    let encoding = if *format == SnapshotFormat::VtkBinary {
                        vtk::VtkEncoding::Raw
                    } else {
                        vtk::VtkEncoding::Ascii
                    };
                    let sheared = e.domain().lees_edwards.is_some();
                    if index == 0 || sheared {
                        vtk::write_box_vtu(&self.dir.join("box.vtu"), e.domain())?;
                    }
                    let name = numbered_file_name("snapshot", index, "vtu");
                    vtk::write_vtu_encoded(
                        &self.dir.join(&name),
                        e.particles(),
                        e.domain(),
                        e.time(),
                        fields(),
                        encoding,
                    )?;
                    state
                        .snapshots
                        .add(&self.dir.join("snapshots.pvd"), e.time(), &name)?;
                    if sheared {
                        // The sheared cell moves: one outline per snapshot, as a series.
                        let box_name = numbered_file_name("box", index, "vtu");
                        vtk::write_box_vtu(&self.dir.join(&box_name), e.domain())?;
                        state
                            .snapshots
                            .renamed(|f| f.replacen("snapshot.", "box.", 1))
                            .write(&self.dir.join("box.pvd"))?;
                    }
                }
                SnapshotFormat::Dump => {
                    let step = e.step_count();
                    // The event engine's step is its collision count, which can stay the
                    // same over several snapshots: its dumps are numbered by frame.
                    let number = match (whole.hard(), self.snapshot.period()) {
                        (Some(_), Some(every)) => (e.time() / every).round() as u64,
                        _ => step,
                    };
                    let name = numbered_file_name("dump", number, "lammpstrj");
                    dump::write_lammps_dump(
                        &self.dir.join(name),
                        e.particles(),
                        e.domain(),
                        step,
                        fields(),
                    )?;
                }
                SnapshotFormat::Contacts => {
                    let step = e.step_count();
                    let name = numbered_file_name("contacts", step, "lammpstrj");
                    let records = contact_records(&whole);
                    contact_dump::write_contact_dump(
                        &self.dir.join(name),
                        &records,
                        e.domain(),
                        step,
                    )?;
                }
            }
        }
        Ok(())
    }

    /// Writes thermo.csv, the checkpoint and final.data (its state as a LAMMPS data file),
    /// so the three always agree (collective on several processes: the checkpoint keeps
    /// the run gathered into one serial engine, which continues on any number).
    fn checkpoint(&mut self, state: &RunState) -> Result<()> {
        let Some(whole) = state.simulation.whole() else {
            return Ok(());
        };
        self.thermo(state)?;
        let e = whole.engine();
        write_lammps_data(
            &self.dir.join(FINAL_DATA_FILE),
            e.particles(),
            e.domain(),
            self.materials,
            e.time(),
        )?;
        let path = self.dir.join(CHECKPOINT_FILE);
        match whole {
            Whole::Itself(_) => checkpoint::save(&path, state, self.fingerprint)?,
            Whole::Gathered(simulation) => {
                let gathered = RunState {
                    simulation: *simulation,
                    snapshots: state.snapshots.clone(),
                };
                checkpoint::save(&path, &gathered, self.fingerprint)?;
            }
        }
        self.checkpoint_written = Instant::now();
        Ok(())
    }

    /// Whether a wall-clock checkpoint (`[output] checkpoint_wall_seconds`) is due. It is
    /// taken where a chunk ended anyway, so it never moves a stop of the engine.
    fn wall_checkpoint_due(&self) -> bool {
        let every = self.settings.checkpoint_wall_seconds;
        every > 0.0 && self.checkpoint_written.elapsed().as_secs_f64() >= every
    }

    /// Writes thermo.csv, and its sidecar thermo.columns.csv the first time (rank 0 of
    /// several processes: every rank has the same rows).
    fn thermo(&mut self, state: &RunState) -> Result<()> {
        self.thermo_written = Instant::now();
        if !self.writes {
            return Ok(());
        }
        let table = state.simulation.thermo();
        if !self.thermo_columns_written && !table.columns.is_empty() {
            let path = self.dir.join(THERMO_COLUMNS_FILE);
            write_atomic(&path, table.columns_csv().as_bytes())?;
            self.thermo_columns_written = true;
        }
        table.write(&self.dir.join(THERMO_FILE))
    }
}

/// Runs the scenario `built` (whose physics hashes to `fingerprint`,
/// [`crate::scenario::changes::physics_fingerprint`]) into `options.out_dir`.
pub fn execute(built: Built, fingerprint: u64, options: RunOptions) -> Result<RunReport> {
    let out = options.out_dir.as_path();
    let processes = options.comm.as_ref().map_or(1, |c| c.size());
    let writes = options.comm.as_ref().is_none_or(|c| c.rank() == 0);
    if writes {
        std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    }
    let (grid, source) = (built.run.ranks, built.source.clone());
    let dt = built.run.timestep;
    let settings = built.output.clone();
    let materials = built.materials.clone();
    let mut outputs = Outputs {
        dir: out,
        writes,
        settings: &settings,
        materials: &materials,
        snapshot: Trigger::every(settings.snapshot_every.time(dt)),
        checkpoint: Trigger::every(settings.checkpoint_every.time(dt)),
        profile: Trigger::every(settings.profile.and_then(|p| p.every.time(dt))),
        profiles: None,
        fingerprint,
        thermo_written: Instant::now(),
        thermo_columns_written: false,
        checkpoint_written: Instant::now(),
    };
    let end_time = built.run.end_time();
    let mut state = if options.resume {
        let path = out.join(CHECKPOINT_FILE);
        let written = options
            .allow_changes
            .then(|| checkpoint::read_fingerprint(&path))
            .flatten()
            .unwrap_or(fingerprint);
        // Sources and sinks change the sphere count; the spheres are matched by id below.
        let count = built.flows.is_empty().then_some(built.particles.len());
        let mut state = RunState::load(&path, written, count)?;
        // Under the same physics the state must be the scenario's; under allowed changes
        // `apply_changes` below checks that it is the same system.
        if written == fingerprint {
            state
                .simulation
                .check_scenario(&built)
                .map_err(|message| Error::Checkpoint { path, message })?;
            // The scenario may ask for a longer (or shorter) run than the one checkpointed.
            state.simulation.set_end_time(end_time);
        } else {
            state.simulation.apply_changes(&built)?;
        }
        state
    } else {
        let mut state = RunState {
            simulation: Simulation::new(built)?,
            snapshots: PvdCollection::new(),
        };
        if outputs.snapshot.is_on() && writes {
            outputs.snapshot(&mut state)?;
        }
        state
    };
    if let Some(comm) = options.comm.filter(|_| processes > 1) {
        state
            .simulation
            .decompose(comm, grid)
            .map_err(|invalid| Error::Invalid {
                path: source.clone(),
                invalid,
            })?;
    }
    if let (Some(text), true) = (options.scenario_text, writes) {
        let path = out.join(SCENARIO_COPY_FILE);
        write_atomic(&path, text.as_bytes())?;
    }
    outputs.profiles = settings
        .profile
        .map(|p| ProfileSeries::new(profile_grid(state.simulation.domain(), p.cells)));
    // A resumed run that had already finished keeps the summary.json it finished with:
    // a summary taken now would count no contacts (forces are recomputed by a step) and
    // no throughput (no work in this session).
    let finished_before = options.resume && state.simulation.finished();
    let keep_summary = state
        .simulation
        .in_any_process(finished_before && out.join("summary.json").exists());
    let end = state.simulation.schedule().end_time;
    let chunk = state.simulation.engine().progress_interval(end);
    let mut on_progress = options.on_progress;
    let mut interrupted = false;
    while !state.simulation.finished() {
        let sim = &mut state.simulation;
        let t = sim.time();
        let rows = sim.thermo().rows.len();
        // Chunks end at thermo rows too: the event engine's round-off depends on where it
        // is stopped, and this grid is the one its results were validated with.
        let target = sim
            .schedule()
            .thermo
            .next_after(sim.engine(), t)
            .min(outputs.snapshot.next_after(sim.engine(), t))
            .min(outputs.checkpoint.next_after(sim.engine(), t))
            .min(outputs.profile.next_after(sim.engine(), t))
            .min(t + chunk)
            .min(end);
        sim.run_to(target);
        let engine = sim.engine();
        let new_rows = sim.thermo().rows.len() > rows;
        let (snapshot, checkpoint) = (
            outputs.snapshot.fired_since(engine, t),
            outputs.checkpoint.fired_since(engine, t),
        );
        // Nothing non-finite reaches a file: the state is scanned before a snapshot or a
        // checkpoint (a new thermo row was scanned when it was taken, and the periodic
        // scans of the simulation stop a run in between).
        let wall_checkpoint = sim.in_any_process(outputs.wall_checkpoint_due());
        let failure = if snapshot || checkpoint || wall_checkpoint {
            sim.check_failure()
        } else {
            sim.failure_found()
        };
        if let Some(message) = failure {
            return Err(Error::Stopped {
                path: out.to_path_buf(),
                message: message.to_string(),
            });
        }
        let engine = sim.engine();
        if outputs.profile.fired_since(engine, t) && outputs.profiles.is_some() {
            if let (Some(whole), Some(series)) = (sim.whole(), outputs.profiles.as_mut()) {
                series.sample(&whole);
            }
        }
        if snapshot {
            outputs.snapshot(&mut state)?;
        }
        if checkpoint || wall_checkpoint {
            outputs.checkpoint(&state)?;
        } else if new_rows && outputs.thermo_written.elapsed().as_secs_f64() >= THERMO_WRITE_SECONDS
        {
            outputs.thermo(&state)?;
        }
        if let Some(report) = on_progress.as_deref_mut() {
            report(&progress(&state.simulation, end));
        }
        let interrupt = options
            .interrupt
            .is_some_and(|flag| flag.load(Ordering::Relaxed));
        if state.simulation.in_any_process(interrupt) {
            interrupted = !state.simulation.finished();
            break;
        }
    }
    if let Some(message) = state.simulation.check_failure() {
        return Err(Error::Stopped {
            path: out.to_path_buf(),
            message: message.to_string(),
        });
    }
    let mut summary = state.simulation.summary();
    summary.interrupted = interrupted;
    if !keep_summary {
        outputs.checkpoint(&state)?;
        if writes {
            summary::write_json(&out.join("summary.json"), &summary)?;
        }
        if let Some(series) = outputs.profiles.as_ref().filter(|_| writes) {
            let rows = series.averages();
            profile::write_profile_csv(&out.join("profile.csv"), &series.grid, &rows)?;
            profile::write_profile_png(&out.join("profile.png"), &series.grid, &rows)?;
            if series.grid.line.is_none() {
                vtk::write_profile_vtu(&out.join("profile.vtu"), &rows)?;
            }
        }
    }
    Ok(RunReport {
        summary,
        interrupted,
    })
}

fn progress(sim: &Simulation, end_time: f64) -> Progress {
    let throughput = sim.throughput();
    Progress {
        time: sim.time(),
        end_time,
        step: sim.engine().step_count(),
        throughput: throughput.per_second,
        unit: throughput.unit,
    }
}
