//! The run driver: from a built scenario to a directory of outputs a person can open.
//!
//! It owns the output schedule (thermo rows, snapshots, checkpoints), the wall clock and
//! the interrupt flag; the engine only advances. Everything the driver needs to continue
//! — the engine state, the thermo table, the snapshot list — is one [`RunState`] value,
//! saved as the checkpoint, so `grainflow run SCENARIO --resume OUT` picks up exactly where
//! the last checkpoint left off and reaches the same state, bit for bit, as a straight run.
//!
//! Files in OUT/ (all written atomically): `summary.json`, `thermo.csv`, `checkpoint.bin`,
//! `snapshots.pvd` + `snapshot.*.vtu` + `box.vtu` (ParaView), `dump.*.lammpstrj` (OVITO).

use crate::error::{Error, Result};
use crate::hard::HardEngine;
use crate::io::vtk::PvdCollection;
use crate::io::{checkpoint, dump, numbered_file_name, summary, thermo::ThermoTable, vtk};
use crate::measure::{series, MeasurementSeries, Sample, SampleSum};
use crate::scenario::{Built, EngineSetup, Interval, SnapshotFormat};
use crate::soft::SoftEngine;
use crate::Engine;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// The engine of a run, whichever kind the scenario chose.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum AnyEngine {
    /// Time-driven soft spheres.
    Soft(Box<SoftEngine>),
    /// Event-driven hard spheres.
    Hard(Box<HardEngine>),
}

impl AnyEngine {
    /// Builds the engine the scenario asks for.
    pub fn from_built(built: &Built) -> Result<Self> {
        Ok(match &built.engine {
            EngineSetup::Soft { laws, settings } => AnyEngine::Soft(Box::new(SoftEngine::new(
                built.particles.clone(),
                built.domain.clone(),
                laws.clone(),
                *settings,
            ))),
            EngineSetup::Hard(config) => AnyEngine::Hard(Box::new(
                HardEngine::new(
                    built.particles.clone(),
                    built.domain.clone(),
                    config.clone(),
                )
                .map_err(|invalid| Error::Invalid {
                    path: built.source.clone(),
                    invalid,
                })?,
            )),
        })
    }

    /// The engine behind the common interface.
    pub fn engine(&self) -> &dyn Engine {
        match self {
            AnyEngine::Soft(e) => e.as_ref(),
            AnyEngine::Hard(e) => e.as_ref(),
        }
    }

    fn engine_mut(&mut self) -> &mut dyn Engine {
        match self {
            AnyEngine::Soft(e) => e.as_mut(),
            AnyEngine::Hard(e) => e.as_mut(),
        }
    }

    /// Simulated time between progress reports: about [`CHUNK_WORK`] particle-steps for
    /// the soft engine, a [`HARD_CHUNKS`]th of the run for the hard one.
    fn chunk_time(&self, end: f64) -> f64 {
        match self {
            AnyEngine::Soft(e) => {
                (CHUNK_WORK / e.particles().len().max(1) as f64).ceil() * e.settings().dt
            }
            AnyEngine::Hard(_) => end / HARD_CHUNKS,
        }
    }

    /// Pressure tensor and temperatures of the current state (soft engine; the hard engine
    /// samples its own, from collision impulses, between events).
    fn measure(&self) -> Option<Sample> {
        match self {
            AnyEngine::Soft(e) => Some(Sample::soft(e)),
            AnyEngine::Hard(_) => None,
        }
    }

    /// Work done so far in the engine's own unit: particle-steps (soft), collisions (hard).
    fn work(&self) -> f64 {
        match self {
            AnyEngine::Soft(e) => e.step_count() as f64 * e.particles().len() as f64,
            AnyEngine::Hard(e) => e.counters().collisions as f64,
        }
    }

    /// The unit of [`AnyEngine::work`] per second.
    fn work_unit(&self) -> &'static str {
        match self {
            AnyEngine::Soft(_) => "particle-steps/s",
            AnyEngine::Hard(_) => "collisions/s",
        }
    }

    /// Steps taken (soft) or snapshot-numbering events (hard: collisions so far).
    fn step_count(&self) -> u64 {
        match self {
            AnyEngine::Soft(e) => e.step_count(),
            AnyEngine::Hard(e) => e.counters().collisions,
        }
    }
}

/// Everything a run needs to continue after an interruption.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunState {
    /// The engine, with its complete state.
    pub engine: AnyEngine,
    /// Thermo rows so far.
    pub thermo: ThermoTable,
    /// Stress and temperature sampled with every thermo row (soft engine; the event
    /// engine keeps its own samples, see [`RunState::measurements`]).
    pub measurements: MeasurementSeries,
    /// Soft-engine samples since the last thermo row (`[output] sample_every`).
    pub interval: SampleSum,
    /// Snapshots written so far.
    pub snapshots: PvdCollection,
    /// Wall-clock seconds spent in earlier parts of the run.
    pub wall_seconds: f64,
}

impl RunState {
    /// The run's measurement samples, whichever engine took them.
    pub fn measurements(&self) -> &[Sample] {
        match &self.engine {
            AnyEngine::Soft(_) => &self.measurements.samples,
            AnyEngine::Hard(h) => h.samples(),
        }
    }
}

/// Where the run is, for a progress display.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Simulated time now.
    pub time: f64,
    /// Simulated time at the end.
    pub end_time: f64,
    /// Steps taken (soft engine) or collisions (hard engine).
    pub step: u64,
    /// Work per wall second in this part of the run, in [`Progress::unit`].
    pub throughput: f64,
    /// "particle-steps/s" (soft) or "collisions/s" (hard).
    pub unit: &'static str,
}

/// How a run is carried out.
pub struct RunOptions<'a> {
    /// Output directory (created if missing).
    pub out_dir: PathBuf,
    /// Continue from `out_dir/checkpoint.bin` instead of starting afresh.
    pub resume: bool,
    /// Set from outside (Ctrl-C) to stop after the current chunk, writing a checkpoint.
    pub interrupt: Option<&'a AtomicBool>,
    /// Called after every chunk of work.
    pub on_progress: Option<&'a mut dyn FnMut(&Progress)>,
}

/// What a finished (or interrupted) run reports.
#[derive(Clone, Debug)]
pub struct RunReport {
    /// The contents of `summary.json`.
    pub summary: serde_json::Value,
    /// True when the run stopped on the interrupt flag before its end.
    pub interrupted: bool,
}

/// Name of the checkpoint file in the output directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.bin";

/// Name of the thermo table in the output directory.
pub const THERMO_FILE: &str = "thermo.csv";

/// Wall seconds between rewrites of thermo.csv during a run (it is always written with a
/// checkpoint and at the end). Rewriting it at every row made small, finely sampled runs
/// quadratic in their row count.
const THERMO_WRITE_SECONDS: f64 = 2.0;

/// Work between progress reports of the soft engine, in particle-steps.
const CHUNK_WORK: f64 = 2.0e5;

/// Progress reports over a hard-sphere run.
const HARD_CHUNKS: f64 = 200.0;

fn interval_time(interval: Interval, dt: f64) -> Option<f64> {
    match interval {
        Interval::Off => None,
        Interval::Steps(n) => Some(n as f64 * dt),
        Interval::Time(t) => Some(t),
    }
}

/// Runs the scenario `built` (whose file text hashes to `fingerprint`) into `options.out_dir`.
pub fn execute(built: &Built, fingerprint: u64, options: RunOptions) -> Result<RunReport> {
    let out = options.out_dir.as_path();
    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let checkpoint_path = out.join(CHECKPOINT_FILE);
    let mut state = if options.resume {
        checkpoint::load::<RunState>(&checkpoint_path, fingerprint)?
    } else {
        let engine = AnyEngine::from_built(built)?;
        RunState {
            engine,
            thermo: ThermoTable::new(),
            measurements: MeasurementSeries::default(),
            interval: SampleSum::default(),
            snapshots: PvdCollection::new(),
            wall_seconds: 0.0,
        }
    };
    // Throughput counts only the work of this part of the run.
    let work_before = state.engine.work();
    let dt = built.run.timestep;
    let end = built.run.end_time();
    let thermo_dt = interval_time(built.output.thermo_every, dt);
    let snapshot_dt = interval_time(built.output.snapshot_every, dt);
    let checkpoint_dt = interval_time(built.output.checkpoint_every, dt);
    let chunk = state.engine.chunk_time(end);
    let wall_before = state.wall_seconds;
    if state.thermo.rows.is_empty() {
        record(
            &mut state,
            out,
            built,
            thermo_dt.is_some(),
            snapshot_dt.is_some(),
        )?;
    }
    let started = Instant::now();
    let wall = || wall_before + started.elapsed().as_secs_f64();
    let mut on_progress = options.on_progress;
    let mut thermo_written = Instant::now();
    let mut interrupted = false;
    // The first output time after `t` that advancing actually reaches: a multiple of
    // `every` whose nearest step is still `t`'s would never be passed.
    let next = |engine: &AnyEngine, t: f64, every: Option<f64>| {
        every.map_or(f64::INFINITY, |e| {
            let mut k = (t / e + 1e-9).floor() + 1.0;
            while engine.engine().time_reached_by(k * e) <= t {
                k += 1.0;
            }
            k * e
        })
    };
    loop {
        let t = state.engine.engine().time();
        if t >= end * (1.0 - 1e-12) || steady_long_enough(&state, built.run.until_steady) {
            break;
        }
        let target = [
            next(&state.engine, t, thermo_dt),
            next(&state.engine, t, snapshot_dt),
            next(&state.engine, t, checkpoint_dt),
            t + chunk,
            end,
        ]
        .into_iter()
        .fold(f64::INFINITY, f64::min);
        advance(&mut state, target, built.output.sample_every);
        let now = state.engine.engine().time();
        let hit = |every: Option<f64>| {
            every.is_some_and(|e| {
                let due = next(&state.engine, t, Some(e));
                state.engine.engine().time_reached_by(due) <= now * (1.0 + 1e-12)
            })
        };
        let (thermo, snapshot, checkpoint) = (hit(thermo_dt), hit(snapshot_dt), hit(checkpoint_dt));
        if thermo || snapshot {
            record(&mut state, out, built, thermo, snapshot)?;
        }
        if checkpoint {
            save(&mut state, out, wall(), fingerprint)?;
            thermo_written = Instant::now();
        } else if thermo && thermo_written.elapsed().as_secs_f64() >= THERMO_WRITE_SECONDS {
            state.thermo.write(&out.join(THERMO_FILE))?;
            thermo_written = Instant::now();
        }
        if let Some(report) = on_progress.as_deref_mut() {
            report(&progress(&state, end, started, work_before));
        }
        if options
            .interrupt
            .is_some_and(|flag| flag.load(Ordering::Relaxed))
        {
            interrupted = now < end * (1.0 - 1e-12);
            break;
        }
    }
    save(&mut state, out, wall(), fingerprint)?;
    let summary = summarise(
        &state,
        built,
        started.elapsed().as_secs_f64(),
        work_before,
        interrupted,
    );
    summary::write_json(&out.join("summary.json"), &summary)?;
    Ok(RunReport {
        summary,
        interrupted,
    })
}

/// Advances the engine to `target`; a soft engine stops at every multiple of `every` steps
/// (0: none) on the way and adds its state to the interval's samples.
fn advance(state: &mut RunState, target: f64, every: u64) {
    match &mut state.engine {
        AnyEngine::Soft(e) if every > 0 => {
            let dt = e.settings().dt;
            let last = (target / dt).round() as u64;
            while e.step_count() < last {
                let stop = ((e.step_count() / every + 1) * every).min(last);
                e.advance_to(stop as f64 * dt);
                if e.step_count() % every == 0 {
                    state.interval.add(&Sample::soft(e));
                }
            }
        }
        engine => engine.engine_mut().advance_to(target),
    }
}

/// True when `until_steady` asks for a steady part of `average_time` and the samples so far
/// hold one: detected, and spanning that long up to the last sample. A function of the
/// samples alone, so a resumed run stops where a straight one does.
fn steady_long_enough(state: &RunState, average_time: Option<f64>) -> bool {
    let Some(average_time) = average_time else {
        return false;
    };
    let samples = state.measurements();
    let steady = series::steady_state(samples);
    let (Some(first), Some(last)) = (samples.get(steady.start), samples.last()) else {
        return false;
    };
    steady.detected && last.time - (first.time - first.span) >= average_time * (1.0 - 1e-12)
}

fn progress(state: &RunState, end_time: f64, started: Instant, work_before: f64) -> Progress {
    let e = state.engine.engine();
    let step = state.engine.step_count();
    let elapsed = started.elapsed().as_secs_f64().max(1e-9);
    Progress {
        time: e.time(),
        end_time,
        step,
        throughput: (state.engine.work() - work_before) / elapsed,
        unit: state.engine.work_unit(),
    }
}

/// Appends a thermo row and/or writes a snapshot of the current state.
fn record(
    state: &mut RunState,
    out: &Path,
    built: &Built,
    thermo: bool,
    snapshot: bool,
) -> Result<()> {
    let e = state.engine.engine();
    if thermo {
        let mut row = e.thermo();
        // The interval's mean when states were sampled since the last row, else this
        // instant (soft engine; the event engine keeps its own samples).
        let averaged = state.interval.take(e.time());
        if let Some(sample) = averaged.or_else(|| state.engine.measure()) {
            row.extend(sample.thermo_columns());
            state.measurements.push(sample);
        }
        state.thermo.push(&row);
    }
    if snapshot {
        let index = state.snapshots.entries().len() as u64;
        for format in &built.output.formats {
            match format {
                SnapshotFormat::Vtk => {
                    if index == 0 {
                        vtk::write_box_vtu(&out.join("box.vtu"), e.domain())?;
                    }
                    let name = numbered_file_name("snapshot", index, "vtu");
                    vtk::write_vtu(&out.join(&name), e.particles(), e.domain(), e.time())?;
                    state
                        .snapshots
                        .add(&out.join("snapshots.pvd"), e.time(), &name)?;
                }
                SnapshotFormat::Dump => {
                    let step = state.engine.step_count();
                    let name = numbered_file_name("dump", step, "lammpstrj");
                    dump::write_lammps_dump(&out.join(name), e.particles(), e.domain(), step)?;
                }
            }
        }
    }
    Ok(())
}

/// Writes thermo.csv and the checkpoint, so the two always agree.
fn save(state: &mut RunState, out: &Path, wall_seconds: f64, fingerprint: u64) -> Result<()> {
    state.thermo.write(&out.join(THERMO_FILE))?;
    state.wall_seconds = wall_seconds;
    checkpoint::save(&out.join(CHECKPOINT_FILE), state, fingerprint)
}

fn summarise(
    state: &RunState,
    built: &Built,
    wall: f64,
    work_before: f64,
    interrupted: bool,
) -> serde_json::Value {
    let e = state.engine.engine();
    let p = e.particles();
    let mut summary = serde_json::json!({
        "engine": e.name(),
        "particles": p.len(),
        "simulated_time": e.time(),
        "wall_seconds": state.wall_seconds,
        "interrupted": interrupted,
        "threads": rayon::current_num_threads(),
        "solid_fraction": p.solid_volume() / e.domain().volume(),
        "shear_rate": e.domain().shear_rate(),
        "kinetic_energy": p.kinetic_energy(),
        "rotational_energy": p.rotational_energy(),
        "seed": built.run.seed,
    });
    let map = summary.as_object_mut().expect("summary is an object");
    let throughput = (state.engine.work() - work_before) / wall.max(1e-9);
    match &state.engine {
        AnyEngine::Soft(s) => {
            map.insert("steps".into(), s.step_count().into());
            map.insert("timestep".into(), s.settings().dt.into());
            map.insert("neighbour_rebuilds".into(), s.rebuild_count().into());
            map.insert("particle_steps_per_second".into(), throughput.into());
        }
        AnyEngine::Hard(h) => {
            let c = h.counters();
            map.insert("collisions".into(), c.collisions.into());
            map.insert("events".into(), c.events().into());
            map.insert("collisions_per_second".into(), throughput.into());
            map.insert("guarded_collisions".into(), c.guarded.into());
            map.insert("collapse_alarms".into(), c.collapse_alarms.into());
        }
    }
    map.extend(series::summary(
        state.measurements(),
        p,
        e.domain().shear_rate(),
    ));
    if let Some(average_time) = built.run.until_steady {
        map.insert(
            "until_steady".into(),
            serde_json::json!({
                "average_time": average_time,
                "reached": steady_long_enough(state, Some(average_time)),
            }),
        );
    }
    let last: serde_json::Map<String, serde_json::Value> = e
        .thermo()
        .into_iter()
        .map(|(k, v)| (k.to_string(), v.into()))
        .collect();
    map.insert("final".into(), last.into());
    summary
}
