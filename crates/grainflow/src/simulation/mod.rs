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
use crate::io::number::Exact;
use crate::io::thermo::ThermoTable;
use crate::measure::{series, Averages, MotionSums, Sample, SampleSum};
use crate::parallel::{BoxedComm, RankedEngine};
use crate::scenario::{Built, EngineSetup};
use crate::soft::{PairContact, SoftEngine};
use crate::{Domain, Engine, Particles};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The engine of a simulation, whichever kind: the one place that names both (for
/// serialisation); everything else goes through [`Engine`].
#[derive(Debug, Serialize, Deserialize)]
pub enum EngineState {
    /// Time-driven soft spheres.
    Soft(Box<SoftEngine>),
    /// Event-driven hard spheres.
    Hard(Box<HardEngine>),
    /// One rank of a soft-sphere run on several processes ([`Simulation::decompose`]).
    /// Never serialised: a checkpoint keeps the run gathered into one serial engine
    /// ([`Simulation::whole`]).
    #[serde(skip)]
    Ranked(Box<RankedEngine>),
}

impl EngineState {
    /// The engine behind the common interface.
    pub fn get(&self) -> &dyn Engine {
        match self {
            EngineState::Soft(e) => e.as_ref(),
            EngineState::Hard(e) => e.as_ref(),
            EngineState::Ranked(e) => e.as_ref(),
        }
    }

    /// The engine behind the common interface, mutably.
    pub fn get_mut(&mut self) -> &mut dyn Engine {
        match self {
            EngineState::Soft(e) => e.as_mut(),
            EngineState::Hard(e) => e.as_mut(),
            EngineState::Ranked(e) => e.as_mut(),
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

/// A whole simulation ([`Simulation::whole`]): the simulation itself, or a serial copy
/// gathered from the ranks of a run on several processes.
pub enum Whole<'a> {
    /// A simulation on one process.
    Itself(&'a Simulation),
    /// A run on several processes, gathered at rank 0.
    Gathered(Box<Simulation>),
}

impl std::ops::Deref for Whole<'_> {
    type Target = Simulation;

    fn deref(&self) -> &Simulation {
        match self {
            Whole::Itself(sim) => sim,
            Whole::Gathered(sim) => sim,
        }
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
    /// The schedule the scenario `built` gives its run.
    fn of(built: &Built) -> Self {
        let sampling = match &built.engine {
            EngineSetup::Soft { .. } => Sampling::ThermoRows {
                average_every: built.output.sample_every,
            },
            EngineSetup::Hard(config) => Sampling::Interval(config.sample_interval),
        };
        Schedule {
            end_time: built.run.end_time(),
            until_steady: built.run.until_steady,
            thermo: Trigger::every(built.output.thermo_every.time(built.run.timestep)),
            sampling,
            seed: built.run.seed,
        }
    }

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
#[derive(Debug, Serialize, Deserialize)]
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
    /// [`Simulation::failure`] as found by the last scan (recomputed, not stored, in a
    /// checkpoint).
    #[serde(skip)]
    failed: Option<String>,
    /// The engine's work (`Engine::work`) when the spheres were last scanned for a
    /// non-finite state; `None` before the first scan of this session.
    #[serde(skip)]
    scanned_at: Option<f64>,
}

/// Work of advancing, per sphere, between two scans of the spheres for a non-finite state
/// besides those at every thermo row and before every file is written: 64 time steps
/// (soft) or 64 collisions per sphere (hard). A scan reads every sphere, about a tenth of
/// a time step's cost; one per step would slow a 10⁶-sphere run, whose progress chunks
/// are one step long, by as much.
const SCAN_WORK_PER_SPHERE: f64 = 64.0;

impl Simulation {
    /// The simulation a scenario describes, at time 0, with its first thermo row.
    pub fn new(built: Built) -> Result<Self> {
        let schedule = Schedule::of(&built);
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
        Ok(Simulation::assemble(engine, schedule, built.flows))
    }

    /// Checks that this simulation (restored from a checkpoint) is a run of the scenario
    /// `built`: the same box and walls (the Lees–Edwards offset moves), the same spheres
    /// matched by id (radius, mass, inertia, material, frozen; sinks and sources may have
    /// removed or added some), the same engine with the same settings and laws, the same
    /// thermo and sampling schedule (the end time may change).
    /// A checkpoint edited into another run's physics would otherwise continue silently.
    pub(crate) fn check_scenario(&self, built: &Built) -> std::result::Result<(), String> {
        let mut domain = built.domain.clone();
        if let (Some(le), Some(now)) = (domain.lees_edwards.as_mut(), self.domain().lees_edwards) {
            le.offset = now.offset;
        }
        if domain != *self.domain() {
            return Err("the box, walls or gravity are not the scenario's".into());
        }
        self.same_spheres(built)?;
        let engine = match (&self.engine, &built.engine) {
            (EngineState::Soft(e), EngineSetup::Soft { laws, settings }) => {
                e.laws() == laws && e.settings() == settings
            }
            (EngineState::Hard(e), EngineSetup::Hard(config)) => e.is_built_from(config),
            _ => false,
        };
        if !engine {
            return Err(format!(
                "the {} engine's settings or laws are not the scenario's",
                self.engine().name()
            ));
        }
        let schedule = Schedule {
            end_time: self.schedule.end_time,
            ..Schedule::of(built)
        };
        if schedule != self.schedule {
            return Err(format!(
                "the thermo and sampling schedule {:?} is not the scenario's {schedule:?}",
                self.schedule
            ));
        }
        Ok(())
    }

    /// Checks that this simulation's spheres are those of the scenario `built`, matched by
    /// id: each sphere the scenario places has its radius, mass, inertia, material,
    /// frozen flag and carried set, and the motions are the scenario's. Where the scenario
    /// has sinks, some of its spheres may be gone; where it has sources, spheres with ids
    /// past the scenario's may be there, free, uncarried and of a source's material.
    fn same_spheres(&self, built: &Built) -> std::result::Result<(), String> {
        let (p, q) = (self.particles(), &built.particles);
        if p.motions != q.motions {
            return Err("the prescribed motions are not the scenario's".into());
        }
        let index: std::collections::HashMap<u64, usize> =
            q.id.iter().enumerate().map(|(k, &id)| (id, k)).collect();
        let sources: Vec<u16> = self.flows.sources.iter().map(|s| s.material).collect();
        let mut found = 0;
        for i in 0..p.len() {
            let id = p.id[i];
            let differs = match index.get(&id) {
                Some(&k) => {
                    found += 1;
                    [
                        (p.radius[i] != q.radius[k], "radius"),
                        (p.mass[i] != q.mass[k], "mass"),
                        (p.inertia[i] != q.inertia[k], "inertia"),
                        (p.material[i] != q.material[k], "material"),
                        (p.fixed[i] != q.fixed[k], "frozen flag"),
                        (p.carried[i] != q.carried[k], "carried set"),
                    ]
                    .into_iter()
                    .find(|d| d.0)
                    .map(|(_, what)| format!("its {what} is not the scenario's"))
                }
                None if id < q.next_id => {
                    Some("the scenario has no sphere of that id (sources add higher ones)".into())
                }
                None => (p.fixed[i] || p.carried[i] != 0 || !sources.contains(&p.material[i]))
                    .then(|| {
                        "added after the start, it is not free and of a source's material".into()
                    }),
            };
            if let Some(what) = differs {
                return Err(format!(
                    "the spheres (radii, masses, materials, frozen flags) are not the \
                     scenario's: sphere {id}: {what}"
                ));
            }
        }
        if found < q.len() && self.flows.sinks.is_empty() {
            return Err(format!(
                "{} of the scenario's {} spheres are missing, and it has no sink",
                q.len() - found,
                q.len()
            ));
        }
        Ok(())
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
            scanned_at: None,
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

    /// The engine by kind, mutably (tests corrupt a restored state through it).
    #[cfg(test)]
    pub(crate) fn engine_state_mut(&mut self) -> &mut EngineState {
        &mut self.engine
    }

    /// The soft engine, if that is what runs.
    pub fn soft(&self) -> Option<&SoftEngine> {
        match &self.engine {
            EngineState::Soft(e) => Some(e),
            EngineState::Hard(_) | EngineState::Ranked(_) => None,
        }
    }

    /// The event engine, if that is what runs.
    pub fn hard(&self) -> Option<&HardEngine> {
        match &self.engine {
            EngineState::Hard(e) => Some(e),
            EngineState::Soft(_) | EngineState::Ranked(_) => None,
        }
    }

    /// Continues this soft-sphere simulation decomposed over the ranks of `comm` (a run on
    /// several processes, docs/mpi.md), over the process grid `grid` or one chosen from
    /// the box; every rank calls it with the same simulation (collective). Refused, on every
    /// rank, for the event engine, for particle sources and sinks, and where
    /// [`RankedEngine::new`] refuses (a box too small for the ranks, meshes, carried sets).
    pub fn decompose(
        &mut self,
        comm: BoxedComm,
        grid: Option<[usize; 3]>,
    ) -> std::result::Result<(), InvalidParameter> {
        let processes = comm.size();
        let refuse = |key: &str, value: &str, what: &str| {
            InvalidParameter::new(
                key,
                value,
                format!("{what} run on one process only, not on {processes}"),
            )
        };
        let EngineState::Soft(serial) = &self.engine else {
            return Err(refuse(
                "run.engine",
                self.engine().name(),
                "the event engine and a decomposed run",
            ));
        };
        if !self.flows.is_empty() {
            return Err(refuse(
                "sources",
                "particle sources or sinks",
                "runs with sources or sinks",
            ));
        }
        let ranked = RankedEngine::new(comm, serial, grid)?;
        self.engine = EngineState::Ranked(Box::new(ranked));
        Ok(())
    }

    /// The whole simulation as one process holds it, for the outputs that need every
    /// sphere and contact: this one, or, for a rank of a run on several processes, a copy
    /// with the run gathered into one serial engine at rank 0 (its contact forces
    /// evaluated, [`SoftEngine::evaluate_contacts`]) and `None` on the other ranks
    /// (collective).
    pub fn whole(&self) -> Option<Whole<'_>> {
        let EngineState::Ranked(ranked) = &self.engine else {
            return Some(Whole::Itself(self));
        };
        let mut engine = ranked.gather_engine()?;
        engine.evaluate_contacts();
        Some(Whole::Gathered(Box::new(Simulation {
            engine: engine.into(),
            schedule: self.schedule,
            samples: self.samples.clone(),
            interval: self.interval.clone(),
            next_sample: self.next_sample,
            thermo: self.thermo.clone(),
            flows: self.flows.clone(),
            wall_seconds: self.wall_seconds,
            session: self.session,
            failed: self.failed.clone(),
            scanned_at: self.scanned_at,
        })))
    }

    /// Whether `flag` holds in any process of the run (collective on several processes;
    /// `flag` itself on one): for a decision taken from what one process alone sees — a
    /// signal, its wall clock — which every rank must take alike.
    pub fn in_any_process(&self, flag: bool) -> bool {
        match &self.engine {
            EngineState::Ranked(ranked) => ranked.any(flag),
            _ => flag,
        }
    }

    /// Whether this process writes the run's files: always on one process; rank 0 of a
    /// run on several.
    pub fn writes_files(&self) -> bool {
        match &self.engine {
            EngineState::Ranked(ranked) => ranked.is_root(),
            _ => true,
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

    /// Continues this simulation under the edited scenario `built`, taking over what a
    /// running state can honour (the keys [`crate::scenario::changes`] lists as
    /// honoured): gravity ([`Engine::set_gravity`]), the thermo grid, the steady-state
    /// stop and the end time. The spheres, their contact histories, the samples and
    /// thermo rows so far are kept. A scenario that describes another system — other
    /// spheres (matched by id, as [`Simulation::check_scenario`] does), box, periodicity,
    /// shear rate, walls, meshes, engine, contact laws or operators, time step or skin — is
    /// refused with an [`Error::Invalid`] naming the first difference, and nothing is
    /// changed.
    pub fn apply_changes(&mut self, built: &Built) -> Result<()> {
        let refuse = |key: &str, old: String, new: String| Error::Invalid {
            path: built.source.clone(),
            invalid: InvalidParameter::new(
                key,
                format!("{old} → {new}"),
                "cannot change in a continued run (it describes another system); start a new run",
            ),
        };
        let (d, n) = (self.domain(), &built.domain);
        let count = (self.particles().len(), built.particles.len());
        if count.0 != count.1 && self.flows.is_empty() {
            return Err(refuse(
                "particles",
                count.0.to_string(),
                count.1.to_string(),
            ));
        }
        for (key, old, new) in [("domain.lo", d.lo, n.lo), ("domain.hi", d.hi, n.hi)] {
            if old != new {
                return Err(refuse(key, format!("{old}"), format!("{new}")));
            }
        }
        if d.periodic != n.periodic {
            let show = |p: [bool; 3]| format!("{p:?}");
            return Err(refuse(
                "domain.periodic",
                show(d.periodic),
                show(n.periodic),
            ));
        }
        if d.shear_rate() != n.shear_rate() {
            let (old, new) = (d.shear_rate(), n.shear_rate());
            return Err(refuse(
                "domain.shear.rate",
                old.to_string(),
                new.to_string(),
            ));
        }
        if d.walls != n.walls || d.meshes.len() != n.meshes.len() {
            let walls = |d: &Domain| format!("{} walls, {} meshes", d.walls.len(), d.meshes.len());
            return Err(refuse("walls", walls(d), walls(n)));
        }
        if let Err(message) = self.same_spheres(built) {
            return Err(Error::Invalid {
                path: built.source.clone(),
                invalid: InvalidParameter::new(
                    "particles",
                    message,
                    "the checkpoint's spheres: they cannot change in a continued run (start a \
                     new run)",
                ),
            });
        }
        let same_engine = match (&self.engine, &built.engine) {
            (EngineState::Soft(e), EngineSetup::Soft { laws, settings }) => {
                if e.settings() != settings {
                    let show = |s: &crate::soft::SoftSettings| {
                        format!("timestep {:e}, skin {:e}", s.dt, s.skin)
                    };
                    return Err(refuse("run", show(e.settings()), show(settings)));
                }
                e.laws() == laws
            }
            (EngineState::Hard(e), EngineSetup::Hard(config)) => {
                // The resolved operator table is rebuilt on load (not stored): compare the
                // keys it is resolved from.
                let keys = |c: &crate::hard::HardConfig| crate::hard::HardConfig {
                    operators: None,
                    ..c.clone()
                };
                keys(e.config()) == keys(config)
            }
            (e, _) => {
                let other = if e.get().name() == "soft" {
                    "hard"
                } else {
                    "soft"
                };
                return Err(refuse("run.engine", e.get().name().into(), other.into()));
            }
        };
        if !same_engine {
            let key = if self.soft().is_some() {
                "interactions"
            } else {
                "hard"
            };
            return Err(refuse(key, "one set of laws".into(), "another".into()));
        }
        if self.domain().gravity != built.domain.gravity {
            self.engine
                .get_mut()
                .set_gravity(built.domain.gravity)
                .map_err(|invalid| Error::Invalid {
                    path: built.source.clone(),
                    invalid,
                })?;
        }
        self.schedule.thermo = Trigger::every(built.output.thermo_every.time(built.run.timestep));
        self.schedule.until_steady = built.run.until_steady;
        self.schedule.end_time = built.run.end_time();
        Ok(())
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
    /// engine; the event engine's spheres never stay in contact, so none; a rank of a run
    /// on several processes has them in [`Simulation::whole`]).
    pub fn contacts(&self) -> Vec<PairContact> {
        match &self.engine {
            EngineState::Soft(e) => e.pair_contacts(),
            EngineState::Hard(_) | EngineState::Ranked(_) => Vec::new(),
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

    /// One native step: a time step (soft) or a pair collision (hard); returns whether it
    /// was taken (see [`Simulation::advance_steps`]).
    pub fn step(&mut self) -> bool {
        self.advance_steps(1) == 1
    }

    /// Advances `count` native steps (time steps or pair collisions), measuring on the
    /// way, and returns how many were taken.
    ///
    /// A soft step always takes Δt, so all are taken (unless the state fails, see
    /// [`Simulation::failure`]). A collision may never come (spheres at rest, or moving in
    /// step), so the event engine stops short: at the schedule's end time (a scenario's
    /// `run.time`), where it has then advanced the clock to; with no end time (a schedule
    /// built in code) as soon as no event is pending, or after
    /// [`HardEngine::quiet_window`] events without a collision. Fewer steps than asked for
    /// say which happened: the time is then the end time, or the clock stopped.
    pub fn advance_steps(&mut self, count: u64) -> u64 {
        let start = self.engine().step_count();
        let target = start.saturating_add(count);
        let hard = self.hard().map(HardEngine::quiet_window);
        let end = if hard.is_some() {
            self.schedule.end_time
        } else {
            f64::INFINITY
        };
        self.timed(|sim| {
            // (steps, events) at the last step seen, for the quiet window without an end.
            let events = |sim: &Self| sim.hard().map_or(0, |h| h.counters().events());
            let mut last = (start, events(sim));
            let idle = |sim: &Self| sim.hard().is_some_and(|h| !h.has_pending_event());
            while sim.engine().step_count() < target && !(end.is_infinite() && idle(sim)) {
                let left = target - sim.engine().step_count();
                // Without an end, the event engine goes from sample to sample, each a
                // segment bounded in time, so a gas that never collides is noticed.
                let until = if end.is_infinite() && hard.is_some() {
                    sim.next_sample
                } else {
                    end
                };
                let before = (sim.time(), sim.engine().step_count());
                let more = sim.advance_segment(until, Some(left), false);
                let now = (sim.time(), sim.engine().step_count());
                if now.1 != last.0 {
                    last = (now.1, events(sim));
                }
                let quiet =
                    end.is_infinite() && hard.is_some_and(|window| events(sim) - last.1 >= window);
                if (!more && until == end) || now == before || quiet {
                    break;
                }
            }
        });
        self.engine().step_count() - start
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
        if self.engine().all_finite() {
            return None;
        }
        let p = self.particles();
        let bad = (0..p.len()).find(|&i| !p.is_finite(i))?;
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

    /// The simulation saved by [`Simulation::to_bytes`], checked
    /// ([`Simulation::validate_restored`]) before it is used.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self> {
        let mut sim: Self = checkpoint::decode(bytes, 0, "(bytes)".as_ref())?;
        sim.validate_restored(None)
            .map_err(|message| Error::Checkpoint {
                path: "(bytes)".into(),
                message,
            })?;
        Ok(sim)
    }

    /// Checks a simulation decoded from a checkpoint (whose checksum holds, but which may
    /// have been edited) before it is used: the spheres
    /// ([`checkpoint::check_particles`], `expected` of them when given), the engine's own
    /// state ([`Engine::validate_restored`]), and the schedule and sampling state — output
    /// intervals that advance the clock and give at most
    /// 10¹⁵ outputs (where the clock still resolves them), the next sample due within one interval
    /// from now, samples and the open averaging interval not after now, thermo rows as
    /// wide as their columns. The message names the first violation.
    pub fn validate_restored(
        &mut self,
        expected: Option<usize>,
    ) -> std::result::Result<(), String> {
        let engine = self.engine();
        checkpoint::check_particles(engine.particles(), engine.domain(), expected)?;
        self.engine.get_mut().validate_restored()?;
        let engine = self.engine();
        let (now, s) = (self.time(), &self.schedule);
        // Past 10¹⁵ periods the clock no longer resolves k·period: a trigger would spin
        // (scenarios allow at most `MAX_OUTPUTS`, which resume checks against the scenario).
        let most = 1e15;
        let period_ok = |every: f64| {
            every.is_finite()
                && engine.time_reached_by(every) > 0.0
                && (s.end_time.is_infinite() || s.end_time / every <= most)
                && now / every <= most
        };
        let steady_ok = s.until_steady.is_none_or(|t| t.is_finite() && t > 0.0);
        if s.end_time.is_nan() || s.end_time <= 0.0 || !steady_ok {
            return Err(format!(
                "schedule: end time {} and until_steady {:?}: must be > 0",
                Exact(s.end_time),
                s.until_steady
            ));
        }
        if let Some(every) = s.thermo.period().filter(|&e| !period_ok(e)) {
            return Err(format!(
                "schedule: a thermo row every {} does not advance the clock or gives more \
                 than 10¹⁵ rows",
                Exact(every)
            ));
        }
        let next_ok = match s.sampling {
            Sampling::ThermoRows { .. } => self.next_sample == f64::INFINITY,
            Sampling::Interval(every) => {
                period_ok(every) && self.next_sample >= now && self.next_sample <= now + every
            }
        };
        let averaging =
            matches!(s.sampling, Sampling::ThermoRows { average_every } if average_every > 0);
        let open_ok = self.interval.start.is_finite()
            && self.interval.start <= now
            && (self.interval.count == 0 || averaging);
        if !(next_ok && open_ok) {
            return Err(format!(
                "sampling: {:?} with the next sample at {} and the open interval from {} \
                 ({} samples) at t = {now}",
                s.sampling,
                Exact(self.next_sample),
                Exact(self.interval.start),
                self.interval.count
            ));
        }
        // Each sample's time, then now: the sequence must not decrease (nor be NaN).
        let times: Vec<f64> = self.samples.iter().map(|s| s.time).chain([now]).collect();
        if let Some(k) = times
            .windows(2)
            .position(|w| w[0].partial_cmp(&w[1]).is_none_or(|o| o.is_gt()))
        {
            return Err(format!(
                "sampling: sample {k} at t = {} is out of time order or after now ({now})",
                self.samples[k].time
            ));
        }
        let width = self.thermo.columns.len();
        if let Some(k) = self.thermo.rows.iter().position(|r| r.len() != width) {
            return Err(format!(
                "thermo row {k} has {} values for {width} columns",
                self.thermo.rows[k].len()
            ));
        }
        if !(self.wall_seconds.is_finite() && self.wall_seconds >= 0.0) {
            return Err(format!("wall time {} is not finite", self.wall_seconds));
        }
        Ok(())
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
        let scan_due = self.scanned_at.is_none_or(|at| {
            let since = self.engine().work().amount - at;
            since >= SCAN_WORK_PER_SPHERE * self.engine().sphere_count() as f64
        });
        if row_due || scan_due {
            self.check_failure();
        } else if let Some(stall) = self.hard().and_then(HardEngine::stalled) {
            self.failed = Some(stall.to_string());
        }
        self.failed.is_none() && left(self) > 0 && self.engine().time_reached_by(target) > now
    }

    /// The failure found by the last scan (what [`Simulation::failure`] said then, at
    /// the last thermo row or within [`SCAN_WORK_PER_SPHERE`] of work ago), without
    /// scanning the spheres again.
    pub(crate) fn failure_found(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// [`Simulation::failure`] of the state now, scanning the spheres unless they were
    /// scanned at this state already; what is written to files is checked by this first.
    pub(crate) fn check_failure(&mut self) -> Option<&str> {
        let work = self.engine().work().amount;
        if self.failed.is_none() && self.scanned_at != Some(work) {
            self.failed = self.failure();
            self.scanned_at = Some(work);
        }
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

    /// Appends a thermo row ([`thermo_columns`] of the row's sample — soft: this instant
    /// or the interval's mean, recorded; event engine: the latest interval sample, or the
    /// kinetic part alone before the first — then the wall loads).
    fn record_row(&mut self) {
        let time = self.time();
        let motion = self.engine().motion_sums();
        let sample = match self.schedule.sampling {
            Sampling::ThermoRows { .. } => {
                let sample = self
                    .interval
                    .take(time)
                    .unwrap_or_else(|| Sample::measure_with(self.engine.get_mut(), &motion));
                self.samples.push(sample);
                sample
            }
            Sampling::Interval(_) => self.samples.last().copied().unwrap_or_else(|| {
                let volume = self.engine().domain().volume();
                Sample::kinetic_only(&motion, volume, time)
            }),
        };
        let mut row = thermo_columns(self.engine(), &motion, Some(&sample));
        let mut named = wall_load_columns(self.engine());
        named.extend(self.flows.columns());
        row.extend(named.iter().map(|(name, value)| (name.as_str(), *value)));
        self.thermo.push(&row);
    }
}

/// The columns of a thermo row before the wall loads: first those both engines share,
/// with the same names, order and units (`time`, `kinetic_energy`, `rotational_energy`,
/// then `sample`'s pressure tensor `p_xx p_yy p_zz p_xy` of eq. 25.6 and granular
/// `temperature`), then the engine's own ([`Engine::thermo`]: the soft engine's `step`,
/// elastic energy, contacts and overlap; the event engine's collision and event counts).
/// `motion` is the engine's [`Engine::motion_sums`] now.
pub(crate) fn thermo_columns(
    engine: &dyn Engine,
    motion: &MotionSums,
    sample: Option<&Sample>,
) -> Vec<(&'static str, f64)> {
    let mut row = vec![
        ("time", engine.time()),
        ("kinetic_energy", motion.kinetic_energy),
        ("rotational_energy", motion.rotational_energy),
    ];
    row.extend(sample.map(Sample::thermo_columns).into_iter().flatten());
    row.extend(engine.thermo());
    row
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

#[cfg(test)]
mod restore_tests;
