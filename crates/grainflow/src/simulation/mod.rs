//! A simulation in memory: one engine, its measurements and its thermo history.
//!
//! [`Simulation`] is what a script, a notebook or the `grainflow run` command drives. It
//! is built from a validated scenario ([`Simulation::new`]) or from an engine built in
//! code ([`Simulation::from_engine`]), owns that engine, and advances it while taking the
//! measurements the scenario asks for: a thermo row every `thermo_every`, a stress sample
//! with every row (soft engine: the state at the row, or the mean of the states every
//! `sample_every` steps since the last row) or every `sample_interval` (event engine,
//! whose contact stress needs an interval of collisions), and stopping the engine at the
//! events of its particle sources and sinks ([`Flows`]) to insert and remove spheres.
//! Files are not its business:
//! [`crate::run::execute`] is a thin wrapper that writes its state to a directory.
//!
//! The whole value serialises (postcard), so [`Simulation::to_bytes`] and
//! [`Simulation::from_bytes`] round-trip a run bit for bit.

mod flows;
mod summary;
mod trigger;

pub use flows::{
    Cadence, Flows, Rate, Shape, Sink, Sizes, Source, SOURCE_STREAM, TRIES_PER_INSERTION,
};
pub use summary::{Summary, Throughput, UntilSteadyReport};
pub use trigger::Trigger;

use crate::engine::EngineReport;
use crate::error::{Error, InvalidParameter, Result};
use crate::hard::HardEngine;
use crate::io::checkpoint;
use crate::io::thermo::ThermoTable;
use crate::measure::{series, Averages, Sample, SampleSum};
use crate::scenario::{Built, EngineSetup};
use crate::soft::{PairContact, SoftEngine};
use crate::{Domain, Engine, Particles};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The engine of a simulation, whichever kind: the one place that names both (for
/// serialisation); everything else goes through [`Engine`].
#[derive(Clone, Debug, Serialize, Deserialize)]
pub enum EngineState {
    /// Time-driven soft spheres.
    Soft(Box<SoftEngine>),
    /// Event-driven hard spheres.
    Hard(Box<HardEngine>),
}

impl EngineState {
    /// The engine behind the common interface.
    pub fn get(&self) -> &dyn Engine {
        match self {
            EngineState::Soft(e) => e.as_ref(),
            EngineState::Hard(e) => e.as_ref(),
        }
    }

    /// The engine behind the common interface, mutably.
    pub fn get_mut(&mut self) -> &mut dyn Engine {
        match self {
            EngineState::Soft(e) => e.as_mut(),
            EngineState::Hard(e) => e.as_mut(),
        }
    }
}

impl From<SoftEngine> for EngineState {
    fn from(e: SoftEngine) -> Self {
        EngineState::Soft(Box::new(e))
    }
}

impl From<HardEngine> for EngineState {
    fn from(e: HardEngine) -> Self {
        EngineState::Hard(Box::new(e))
    }
}

/// When the stress and temperature are sampled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Sampling {
    /// With every thermo row: the state at the row's instant, or (`average_every` > 0)
    /// the mean of the states every `average_every` native steps since the last row.
    ThermoRows {
        /// Native steps between the states averaged into a row (0: the row's instant).
        average_every: u64,
    },
    /// Every `interval` of simulated time (the event engine: its contact stress is the
    /// collision impulses over an interval).
    Interval(f64),
}

/// What a simulation does over its run: length, stop rule, measurement schedule.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Schedule {
    /// Simulated time at the end of the run ([`Simulation::run`]).
    pub end_time: f64,
    /// Stop earlier, once the detected steady part spans this much simulated time.
    pub until_steady: Option<f64>,
    /// Thermo rows.
    pub thermo: Trigger,
    /// Stress samples.
    pub sampling: Sampling,
    /// Seed the initial state was drawn with (provenance, reported in the summary).
    pub seed: u64,
}

impl Default for Schedule {
    /// No thermo rows, no samples, no end: a simulation driven step by step.
    fn default() -> Self {
        Schedule {
            end_time: f64::INFINITY,
            until_steady: None,
            thermo: Trigger::every(None),
            sampling: Sampling::ThermoRows { average_every: 0 },
            seed: 0,
        }
    }
}

impl Schedule {
    /// No thermo rows, no end: samples every `interval` of simulated time (for scripts
    /// and tests that drive the simulation step by step).
    pub fn sampled_every(interval: f64) -> Self {
        Schedule {
            sampling: Sampling::Interval(interval),
            ..Schedule::default()
        }
    }
}

/// Wall-clock time and work of the present session (since the simulation was built or
/// loaded), for throughput; not part of the state.
#[derive(Clone, Copy, Debug)]
struct Session {
    work_at_start: f64,
    wall_at_start: f64,
}

/// One simulation in memory: an engine, its schedule, its samples and thermo rows (the
/// crate's quickstart shows it in use).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Simulation {
    engine: EngineState,
    schedule: Schedule,
    samples: Vec<Sample>,
    /// States sampled since the last thermo row (`Sampling::ThermoRows` with averaging).
    interval: SampleSum,
    /// Next sampling time (`Sampling::Interval`).
    next_sample: f64,
    thermo: ThermoTable,
    /// Particle sources and sinks.
    flows: Flows,
    /// Wall-clock seconds spent advancing, over all sessions.
    wall_seconds: f64,
    #[serde(skip)]
    session: Option<Session>,
    /// [`Simulation::failure`] as found at the end of the last segment of advancing (one
    /// scan of the spheres per segment; recomputed, not stored, in a checkpoint).
    #[serde(skip)]
    failed: Option<String>,
}

impl Simulation {
    /// The simulation a scenario describes, at time 0, with its first thermo row.
    pub fn new(built: Built) -> Result<Self> {
        let dt = built.run.timestep;
        let thermo = built.output.thermo_every.time(dt);
        let fail = |invalid: InvalidParameter| Error::Invalid {
            path: built.source.clone(),
            invalid,
        };
        let engine: EngineState = match built.engine {
            EngineSetup::Soft { laws, settings } => {
                SoftEngine::new(built.particles, built.domain, laws, settings)
                    .map_err(fail)?
                    .into()
            }
            EngineSetup::Hard(config) => HardEngine::new(built.particles, built.domain, config)
                .map_err(fail)?
                .into(),
        };
        let sampling = match &engine {
            EngineState::Soft(_) => Sampling::ThermoRows {
                average_every: built.output.sample_every,
            },
            EngineState::Hard(h) => Sampling::Interval(h.config().sample_interval),
        };
        let schedule = Schedule {
            end_time: built.run.end_time(),
            until_steady: built.run.until_steady,
            thermo: Trigger::every(thermo),
            sampling,
            seed: built.run.seed,
        };
        Ok(Simulation::assemble(engine, schedule, built.flows))
    }

    /// A simulation of an engine built in code (its constructor validated it), with its
    /// first thermo row when `schedule` has rows.
    pub fn from_engine(engine: impl Into<EngineState>, schedule: Schedule) -> Self {
        Simulation::assemble(engine.into(), schedule, Flows::default())
    }

    fn assemble(engine: EngineState, schedule: Schedule, flows: Flows) -> Self {
        let time = engine.get().time();
        let next_sample = match schedule.sampling {
            Sampling::Interval(every) => time + every,
            Sampling::ThermoRows { .. } => f64::INFINITY,
        };
        let mut sim = Simulation {
            interval: SampleSum::starting_at(time),
            next_sample,
            samples: Vec::new(),
            thermo: ThermoTable::new(),
            flows,
            wall_seconds: 0.0,
            session: None,
            failed: None,
            schedule,
            engine,
        };
        if sim.schedule.thermo.is_on() {
            sim.record_row();
        }
        sim
    }

    /// The engine behind the common interface.
    pub fn engine(&self) -> &dyn Engine {
        self.engine.get()
    }

    /// The engine behind the common interface, mutably. Advancing it directly bypasses
    /// the simulation's thermo rows and samples.
    pub fn engine_mut(&mut self) -> &mut dyn Engine {
        self.engine.get_mut()
    }

    /// The engine, by kind (for what only one engine offers).
    pub fn engine_state(&self) -> &EngineState {
        &self.engine
    }

    /// The soft engine, if that is what runs.
    pub fn soft(&self) -> Option<&SoftEngine> {
        match &self.engine {
            EngineState::Soft(e) => Some(e),
            EngineState::Hard(_) => None,
        }
    }

    /// The event engine, if that is what runs.
    pub fn hard(&self) -> Option<&HardEngine> {
        match &self.engine {
            EngineState::Hard(e) => Some(e),
            EngineState::Soft(_) => None,
        }
    }

    /// The schedule.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    /// Moves the end of the run (a continued run whose scenario asks for a longer or
    /// shorter one); nothing else changes.
    pub fn set_end_time(&mut self, end_time: f64) {
        self.schedule.end_time = end_time;
    }

    /// Simulated time now.
    pub fn time(&self) -> f64 {
        self.engine().time()
    }

    /// The spheres now.
    pub fn particles(&self) -> &Particles {
        self.engine().particles()
    }

    /// The box now (with the Lees–Edwards offset of now).
    pub fn domain(&self) -> &Domain {
        self.engine().domain()
    }

    /// Sphere–sphere contacts now touching, with their forces and histories (soft
    /// engine; the event engine's spheres never stay in contact, so none).
    pub fn contacts(&self) -> Vec<PairContact> {
        match &self.engine {
            EngineState::Soft(e) => e.pair_contacts(),
            EngineState::Hard(_) => Vec::new(),
        }
    }

    /// The particle sources and sinks, with their counts so far.
    pub fn flows(&self) -> &Flows {
        &self.flows
    }

    /// The stress samples taken so far, in time order.
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Forgets the samples taken so far (after an equilibration) and, for the event
    /// engine, zeroes its counters; the state is untouched.
    pub fn reset_measurements(&mut self) {
        self.samples.clear();
        let time = self.time();
        self.interval = SampleSum::starting_at(time);
        if let EngineState::Hard(h) = &mut self.engine {
            h.reset_counters();
        }
        if let Sampling::Interval(every) = self.schedule.sampling {
            self.next_sample = time + every;
        }
    }

    /// Block averages of all samples taken so far.
    pub fn averages(&self) -> Averages {
        Averages::of(&self.samples)
    }

    /// Block averages of the samples whose spans start at or after time `from`.
    pub fn averages_since(&self, from: f64) -> Averages {
        let k = self.samples.partition_point(|s| s.time - s.span < from);
        Averages::of(&self.samples[k..])
    }

    /// The thermo rows so far.
    pub fn thermo(&self) -> &ThermoTable {
        &self.thermo
    }

    /// Measures the state now (see [`Sample::measure`]) without recording it. For the
    /// event engine this closes the current sampling interval.
    pub fn sample(&mut self) -> Sample {
        Sample::measure(self.engine.get_mut())
    }

    /// One native step: a time step (soft) or a pair collision (hard).
    pub fn step(&mut self) {
        self.advance_steps(1);
    }

    /// Advances `count` native steps (time steps or pair collisions), measuring on the way.
    pub fn advance_steps(&mut self, count: u64) {
        let target = self.engine().step_count().saturating_add(count);
        self.timed(|sim| {
            while sim.engine().step_count() < target {
                let left = target - sim.engine().step_count();
                if !sim.advance_segment(f64::INFINITY, Some(left), false) {
                    break;
                }
            }
        });
    }

    /// Advances to simulated time `t` (the soft engine to its nearest whole step),
    /// measuring on the way.
    pub fn advance_to(&mut self, t: f64) {
        self.timed(|sim| while sim.advance_segment(t, None, false) {});
    }

    /// Runs to the end of the schedule, or until the steady part spans the schedule's
    /// `until_steady` time; returns whether it stopped on a steady state.
    pub fn run(&mut self) -> bool {
        let end = self.schedule.end_time;
        self.timed(|sim| while sim.advance_segment(end, None, true) {});
        self.steady_long_enough()
    }

    /// [`Simulation::run`] with the chunk of work between two calls bounded by `target`:
    /// advances to `target` or until the run is finished, whichever comes first.
    pub fn run_to(&mut self, target: f64) {
        self.timed(|sim| while sim.advance_segment(target, None, true) {});
    }

    /// Whether the run is over: the end time reached or the steady state long enough.
    pub fn finished(&self) -> bool {
        self.time() >= self.schedule.end_time * (1.0 - 1e-12) || self.steady_long_enough()
    }

    /// True when `until_steady` asks for a steady part of `average_time` and the samples
    /// so far hold one: detected, and spanning that long up to the last sample. A function
    /// of the samples alone, so a resumed run stops where a straight one does.
    pub fn steady_long_enough(&self) -> bool {
        let Some(average_time) = self.schedule.until_steady else {
            return false;
        };
        let steady = series::steady_state(&self.samples);
        let (Some(first), Some(last)) = (self.samples.get(steady.start), self.samples.last())
        else {
            return false;
        };
        steady.detected && last.time - (first.time - first.span) >= average_time * (1.0 - 1e-12)
    }

    /// Applies `edit` to the spheres and brings the engine up to date (see
    /// [`Engine::edit_particles`]); an invalid result is undone and refused.
    pub fn edit_particles(
        &mut self,
        mut edit: impl FnMut(&mut Particles),
    ) -> std::result::Result<(), InvalidParameter> {
        self.engine.get_mut().edit_particles(&mut edit)
    }

    /// Sets every sphere's position (one per sphere, in index order).
    pub fn set_positions(&mut self, pos: &[DVec3]) -> std::result::Result<(), InvalidParameter> {
        self.set_vectors("positions", pos, |p| &mut p.pos)
    }

    /// Sets every sphere's velocity (one per sphere, in index order).
    pub fn set_velocities(&mut self, vel: &[DVec3]) -> std::result::Result<(), InvalidParameter> {
        self.set_vectors("velocities", vel, |p| &mut p.vel)
    }

    /// Sets every sphere's angular velocity (one per sphere, in index order).
    pub fn set_angular_velocities(
        &mut self,
        omega: &[DVec3],
    ) -> std::result::Result<(), InvalidParameter> {
        self.set_vectors("angular velocities", omega, |p| &mut p.omega)
    }

    fn set_vectors(
        &mut self,
        what: &str,
        values: &[DVec3],
        field: fn(&mut Particles) -> &mut Vec<DVec3>,
    ) -> std::result::Result<(), InvalidParameter> {
        let n = self.particles().len();
        if values.len() != n {
            return Err(InvalidParameter::new(
                what,
                format!("{} vectors", values.len()),
                format!("one per sphere: {n}"),
            ));
        }
        if values.iter().any(|v| !v.is_finite()) {
            return Err(InvalidParameter::new(
                what,
                "a non-finite component",
                "every component must be finite",
            ));
        }
        self.edit_particles(|p| field(p).copy_from_slice(values))
    }

    /// Adds a sphere of `radius` and `density` (material index `material`) at `pos` with
    /// velocity `vel`; returns its id.
    pub fn insert(
        &mut self,
        pos: DVec3,
        vel: DVec3,
        radius: f64,
        density: f64,
        material: u16,
    ) -> std::result::Result<u64, InvalidParameter> {
        let id = self.particles().next_id;
        self.edit_particles(|p| p.push(pos, vel, radius, density, material))?;
        Ok(id)
    }

    /// Removes the spheres with the given ids (unknown ids are ignored); returns how many
    /// were removed.
    pub fn remove(&mut self, ids: &[u64]) -> std::result::Result<usize, InvalidParameter> {
        let before = self.particles().len();
        self.edit_particles(|p| {
            let keep: Vec<bool> = p.id.iter().map(|id| !ids.contains(id)).collect();
            p.retain(|i| keep[i]);
        })?;
        Ok(before - self.particles().len())
    }

    /// Why the simulation cannot go on, if it cannot: the first sphere (index order) whose
    /// position, velocity or angular velocity is no longer finite, or the event engine's
    /// stall ([`HardEngine::stalled`]). Looked for at the end of every segment of
    /// advancing, so an advancing method stops at the first thermo row (or call) after it
    /// happens, and `run::execute` returns it as [`Error::Stopped`] without writing the
    /// bad state. This method scans the present state (after [`Simulation::engine_mut`]
    /// too).
    pub fn failure(&self) -> Option<String> {
        if let Some(stall) = self.hard().and_then(HardEngine::stalled) {
            return Some(stall.to_string());
        }
        let p = self.particles();
        let finite = |((x, v), w): ((&DVec3, &DVec3), &DVec3)| {
            x.is_finite() && v.is_finite() && w.is_finite()
        };
        let bad = p
            .pos
            .iter()
            .zip(&p.vel)
            .zip(&p.omega)
            .position(|s| !finite(s))?;
        Some(format!(
            "the state became non-finite by t = {} (step {}): sphere {} (id {}) has position {}, \
             velocity {}, angular velocity {}; the time step or the inputs are out of range \
             (docs/limits.md)",
            crate::io::number::Exact(self.time()),
            self.engine().step_count(),
            bad,
            p.id[bad],
            p.pos[bad],
            p.vel[bad],
            p.omega[bad]
        ))
    }

    /// The summary of the run so far (throughput over the present session).
    pub fn summary(&self) -> Summary {
        Summary::of(self)
    }

    /// The complete state as bytes (the checkpoint encoding, without a scenario
    /// fingerprint); [`Simulation::from_bytes`] continues from it bit for bit.
    pub fn to_bytes(&self) -> Result<Vec<u8>> {
        checkpoint::encode(self, 0)
    }

    /// The simulation saved by [`Simulation::to_bytes`].
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let sim: Self = checkpoint::decode(bytes, 0, "(bytes)".as_ref())?;
        checkpoint::check_particles(sim.particles(), sim.domain(), None).map_err(|message| {
            Error::Checkpoint {
                path: "(bytes)".into(),
                message,
            }
        })?;
        Ok(sim)
    }

    /// Wall-clock seconds spent advancing, over all sessions.
    pub fn wall_seconds(&self) -> f64 {
        self.wall_seconds
    }

    /// Work per wall second in the present session.
    pub fn throughput(&self) -> Throughput {
        let work = self.engine().work();
        let (done, wall) = self.session.map_or((0.0, 0.0), |s| {
            (
                work.amount - s.work_at_start,
                self.wall_seconds - s.wall_at_start,
            )
        });
        Throughput {
            per_second: if done > 0.0 {
                done / wall.max(1e-9)
            } else {
                0.0
            },
            unit: work.unit,
        }
    }

    /// The engine's counters.
    pub fn report(&self) -> EngineReport {
        self.engine().report()
    }

    fn timed(&mut self, advance: impl FnOnce(&mut Self)) {
        if self.session.is_none() {
            self.session = Some(Session {
                work_at_start: self.engine().work().amount,
                wall_at_start: self.wall_seconds,
            });
        }
        let started = Instant::now();
        advance(self);
        self.wall_seconds += started.elapsed().as_secs_f64();
    }

    /// Advances towards `target` (and at most `steps` native steps) up to the next thermo
    /// row, taking the interval samples due on the way, records the row, and says whether
    /// to go on: false once `target` (or the step count) is reached, or, with
    /// `stop_when_steady`, the run is finished.
    fn advance_segment(&mut self, target: f64, steps: Option<u64>, stop_when_steady: bool) -> bool {
        if self.failed.is_some() {
            return false;
        }
        let t = self.time();
        if self.engine().time_reached_by(target) <= t || (stop_when_steady && self.finished()) {
            return false;
        }
        let row = self.schedule.thermo.next_after(self.engine(), t);
        let flow = self.flows.next_time();
        let stop = row.min(target).min(flow);
        let limit = steps.map_or(u64::MAX, |n| self.engine().step_count().saturating_add(n));
        let left = |sim: &Self| limit - sim.engine().step_count().min(limit);
        while self.next_sample <= stop && left(self) > 0 {
            let due = self.next_sample;
            self.advance_engine(due, left(self));
            let now = self.time();
            if self.engine().time_reached_by(due) > now {
                break;
            }
            let sample = Sample::measure(self.engine.get_mut());
            self.samples.push(sample);
            if let Sampling::Interval(every) = self.schedule.sampling {
                self.next_sample = now + every;
            }
        }
        if left(self) > 0 {
            self.advance_engine(stop, left(self));
        }
        let now = self.time();
        if self.engine().time_reached_by(flow) <= now {
            if let Err(e) = self.flows.apply(self.engine.get_mut()) {
                self.failed = Some(format!(
                    "a source or sink could not edit the spheres at t = {now}: {e}"
                ));
                return false;
            }
        }
        // At the caller's target the soft engine's whole steps may reach the row early.
        let row_due = if stop == target {
            self.schedule.thermo.fired_since(self.engine(), t)
        } else {
            self.engine().time_reached_by(row) <= now
        };
        if row_due {
            self.record_row();
        }
        self.failed = self.failure();
        self.failed.is_none() && left(self) > 0 && self.engine().time_reached_by(target) > now
    }

    /// The failure found at the end of the last segment of advancing (what
    /// [`Simulation::failure`] said then), without scanning the spheres again.
    pub(crate) fn failure_found(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// Advances the engine to `target` (at most `steps` native steps), adding the state to
    /// the averaged samples every `average_every` native steps on the way.
    fn advance_engine(&mut self, target: f64, steps: u64) {
        let engine = self.engine.get_mut();
        match self.schedule.sampling {
            Sampling::ThermoRows { average_every } if average_every > 0 => {
                let limit = engine.step_count().saturating_add(steps);
                let last_time = engine.time_reached_by(target);
                while engine.step_count() < limit && engine.time() < last_time {
                    let count = engine.step_count();
                    let stop = ((count / average_every + 1) * average_every).min(limit);
                    engine.advance_steps(stop - count, target);
                    if engine.step_count() % average_every == 0 {
                        self.interval.add(&Sample::measure(engine));
                    }
                }
            }
            _ if steps == u64::MAX => engine.advance_to(target),
            _ => engine.advance_steps(steps, target),
        }
    }

    /// Appends a thermo row: the engine's columns, then the stress and temperature of the
    /// row's sample (soft: this instant or the interval's mean, recorded; event engine:
    /// the latest interval sample, or the kinetic part alone before the first).
    fn record_row(&mut self) {
        let time = self.time();
        let mut row: Vec<(&str, f64)> = self.engine().thermo();
        let sample = match self.schedule.sampling {
            Sampling::ThermoRows { .. } => {
                let sample = self
                    .interval
                    .take(time)
                    .unwrap_or_else(|| Sample::measure(self.engine.get_mut()));
                self.samples.push(sample);
                sample
            }
            Sampling::Interval(_) => self.samples.last().copied().unwrap_or_else(|| {
                Sample::kinetic_only(self.engine().particles(), self.engine().domain(), time)
            }),
        };
        row.extend(sample.thermo_columns());
        let mut named = wall_load_columns(self.engine());
        named.extend(self.flows.columns());
        row.extend(named.iter().map(|(name, value)| (name.as_str(), *value)));
        self.thermo.push(&row);
    }
}

/// Thermo columns `NAME_fx`, `NAME_fy`, `NAME_fz`, `NAME_tx`, `NAME_ty`, `NAME_tz` of the
/// load on each of the domain's reported walls (`Domain::reported_walls`), for an engine
/// that measures wall loads (none otherwise).
fn wall_load_columns(engine: &dyn Engine) -> Vec<(String, f64)> {
    let loads = engine.wall_loads();
    if loads.is_empty() {
        return Vec::new();
    }
    let mut columns = Vec::new();
    for (w, name) in &engine.domain().reported_walls {
        let load = loads[*w];
        for (part, v) in [("f", load.force), ("t", load.torque)] {
            for (axis, value) in ["x", "y", "z"].iter().zip(v.to_array()) {
                columns.push((format!("{name}_{part}{axis}"), value));
            }
        }
    }
    columns
}
