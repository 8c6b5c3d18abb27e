//! The seam between a simulation and the way it advances in time.
//!
//! [`crate::Simulation`], measurement and every output see an engine only through
//! [`Engine`]: they never know whether spheres overlap softly under forces (the soft
//! engine) or jump from collision to collision (the event engine). An engine reports its
//! own progress ([`Engine::work`]), its own clock ([`Engine::time_reached_by`]) and the
//! contact part of the stress ([`Engine::contact_virial`]); measurement turns these into
//! the one [`crate::measure::Sample`] type of both engines.

use crate::error::InvalidParameter;
use crate::measure::structure::PackingSums;
use crate::measure::MotionSums;
use crate::{Domain, Particles};
use glam::DMat3;
use serde::Serialize;

/// The contact (collisional) sum of eq. 25.6 as an engine knows it, before division by
/// the volume.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactVirial {
    /// Σ r_ab ⊗ F_b←a over the contacts carrying a force at this instant (soft spheres),
    /// and how many sphere pairs touch.
    Instant {
        /// The sum of branch vector ⊗ force.
        sum: DMat3,
        /// Sphere–sphere pairs in contact (walls not counted).
        touching_pairs: usize,
    },
    /// Σ r_ab ⊗ J_b over the collisions since the previous call (hard spheres): the
    /// momentum transmitted over `span`, so the contact pressure is sum / (V span).
    Impulses {
        /// The sum of branch vector ⊗ impulse.
        sum: DMat3,
        /// Simulated time since the previous call.
        span: f64,
        /// Pair collisions in that time.
        collisions: u64,
    },
}

/// What an engine did, in its own unit, for throughput and progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Work {
    /// Amount so far: particle-steps (soft) or pair collisions (hard).
    pub amount: f64,
    /// "particle-steps" or "collisions".
    pub unit: &'static str,
}

/// The engine-specific part of a run's summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum EngineReport {
    /// Soft-sphere counters.
    Soft {
        /// Time steps taken.
        steps: u64,
        /// The time step Δt.
        timestep: f64,
        /// Neighbour-list builds.
        neighbour_rebuilds: u64,
    },
    /// Event-engine counters.
    Hard {
        /// Pair collisions.
        collisions: u64,
        /// All events processed.
        events: u64,
        /// Collisions made elastic by the inelastic-collapse guard.
        guarded_collisions: u64,
        /// Sample intervals whose collision rate jumped (collapse diagnostic).
        collapse_alarms: u64,
    },
}

/// A simulation engine advancing a set of spheres in a domain.
pub trait Engine {
    /// Short name written into outputs ("soft" or "hard").
    fn name(&self) -> &'static str;
    /// Current simulated time.
    fn time(&self) -> f64;
    /// Read-only view of the spheres.
    fn particles(&self) -> &Particles;
    /// Number of spheres, without reading them (a decomposed run's
    /// [`Engine::particles`] gathers them from every rank).
    fn sphere_count(&self) -> usize {
        self.particles().len()
    }
    /// The sums over the spheres' motion that thermo rows and samples read (energies, the
    /// kinetic stress, the temperatures), without reading the spheres one by one where
    /// they live on several processes.
    fn motion_sums(&self) -> MotionSums {
        MotionSums::of(self.particles(), self.domain())
    }
    /// The sums over the spheres that the summary reads (number, mass, volume, span).
    fn packing_sums(&self) -> PackingSums {
        PackingSums::of(self.particles())
    }
    /// Whether every sphere's position, velocity and spin are finite (the check before a
    /// row or a file is written; see [`crate::Simulation::failure`]).
    fn all_finite(&self) -> bool {
        let p = self.particles();
        (0..p.len()).all(|i| p.is_finite(i))
    }
    /// Read-only view of the domain (box, walls, shear offset).
    fn domain(&self) -> &Domain;
    /// Advances the state to simulated time `t` (the soft engine to the nearest whole step).
    fn advance_to(&mut self, t: f64);
    /// Advances until `count` more native steps are done — time steps (soft) or pair
    /// collisions (hard), see [`Engine::step_count`] — or time `t_max` is reached,
    /// whichever comes first. The event engine, whose collisions may never come, also
    /// stops with `t_max` = ∞ when nothing more can happen or nothing collides for a long
    /// while ([`crate::hard::HardEngine::run_collisions`]).
    fn advance_steps(&mut self, count: u64, t_max: f64);
    /// The time [`Engine::advance_to`]`(t)` would stop at: `t`, or the soft engine's nearest
    /// whole step.
    fn time_reached_by(&self, t: f64) -> f64 {
        t
    }
    /// Checks the engine's own state as decoded from a checkpoint, beyond the spheres
    /// (`io::checkpoint::check_particles`): every index into the spheres, walls and
    /// meshes in range, every list as long as the spheres need, the orderings the engine
    /// relies on, every stored number finite. A checkpoint whose checksum holds may still
    /// have been edited: this is what keeps it from an index panic, a hang or a silently
    /// different run. It also finishes the restore where the engine keeps a decoded part
    /// aside until it is checked (the soft engine's stored contact forces). The message
    /// names the first violation.
    fn validate_restored(&mut self) -> Result<(), String>;
    /// Native steps so far: time steps (soft) or pair collisions (hard). Numbers the
    /// LAMMPS dump frames.
    fn step_count(&self) -> u64;
    /// Work done so far, for throughput.
    fn work(&self) -> Work;
    /// Simulated time between progress reports of a run ending at `end`.
    fn progress_interval(&self, end: f64) -> f64;
    /// The contact sum of eq. 25.6: at this instant (soft) or accumulated since the
    /// previous call (hard, which then starts a new interval).
    fn contact_virial(&mut self) -> ContactVirial;
    /// Engine-specific columns of a thermo row (counters, contact energies), as (column
    /// name, value) pairs; the set and order of columns never changes during a run. They
    /// follow the columns both engines share (time, kinetic energies, the measured stress
    /// and temperature), which the caller writes first.
    fn thermo(&self) -> Vec<(&'static str, f64)>;
    /// The engine's counters for the summary.
    fn report(&self) -> EngineReport;
    /// Force and torque the spheres exert on each wall now, in `Domain::walls` order
    /// (soft engine; an engine without instantaneous contact forces gives none).
    fn wall_loads(&self) -> Vec<crate::boundary::WallLoad> {
        Vec::new()
    }
    /// Applies `edit` to the spheres (positions, velocities, spins; spheres added or
    /// removed), then brings every derived structure — neighbour lists, cells, event
    /// calendars, forces — up to date, keeping the contact histories of the pairs that
    /// still exist (matched by [`Particles::id`]). A sphere moved into overlap is in contact
    /// from the next step on. An edit that leaves an invalid state (a material outside the
    /// table, a radius ≤ 0, overlapping hard spheres) is undone and refused.
    fn edit_particles(
        &mut self,
        edit: &mut dyn FnMut(&mut Particles),
    ) -> Result<(), InvalidParameter>;
    /// Sets the gravitational acceleration from now on (a run continued under an edited
    /// scenario): the soft engine's forces of this instant and the event engine's
    /// predicted flights (parabolas) are brought up to date; positions, velocities and
    /// contact histories stay as they are. The event engine refuses gravity along the
    /// gradient axis of a sheared box (and keeps the gravity it had).
    fn set_gravity(&mut self, gravity: glam::DVec3) -> Result<(), InvalidParameter>;
}
