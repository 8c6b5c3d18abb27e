//! A decomposed soft-sphere run behind the [`Engine`] seam, so that a [`crate::Simulation`]
//! — its thermo rows, stress samples, stop rules — and `grainflow run` drive one rank of it
//! as they drive a serial engine.
//!
//! Every rank runs the same simulation code on the same numbers, so every rank takes the
//! same decisions (when to sample, when to stop) and meets the collectives in the same
//! order. What a rank answers through [`Engine`] is the whole system's:
//!
//! - the spheres ([`Engine::particles`]): every rank's owned spheres in id order, gathered
//!   to every rank the first time they are asked for after a step (an all-gather, the one
//!   place a rank holds the whole system; docs/mpi.md);
//! - the sums over the spheres' motion (energies, kinetic stress, temperatures:
//!   [`Engine::motion_sums`]), those the summary reads ([`Engine::packing_sums`]) and the
//!   finiteness check: each rank's owned spheres, added
//!   over the ranks in rank order, so a thermo row reads no sphere from another rank;
//! - the contact sums (the virial of eq. 25.6, the elastic energy, contact counts and wall
//!   loads): each rank's terms of the contacts whose first sphere it owns (a pair's first
//!   sphere in the serial list, a wall's or mesh's sphere), combined over the ranks in rank
//!   order. Each serial contact is counted once, with the serial engine's force, so the
//!   sums are the serial ones up to the order of the additions (round-off).
//!
//! Outputs that need the contacts sphere by sphere (snapshots' per-sphere stress, contact
//! dumps, profiles) and checkpoints take [`RankedEngine::gather_engine`], the whole run as
//! one serial engine at rank 0.

use super::{Comm, DecomposedEngine};
use crate::boundary::WallLoad;
use crate::engine::{ContactVirial, EngineReport, Work};
use crate::error::InvalidParameter;
use crate::measure::stress::contact_sum;
use crate::measure::structure::PackingSums;
use crate::measure::MotionSums;
use crate::parallel::halo::SphereRecord;
use crate::soft::{Bearers, SoftEngine};
use crate::{Domain, Engine, Particles};
use glam::{DMat3, DVec3};
use std::sync::{Mutex, OnceLock};

/// The communicator of a run on several processes: any transport, owned by the engine.
pub type BoxedComm = Box<dyn Comm + Send>;

/// The communicator as the engine keeps it: behind a lock, so that the engine can be read
/// from several threads while the transport is called by one at a time.
pub type SharedComm = Mutex<BoxedComm>;

/// One rank of a decomposed soft-sphere run, as an [`Engine`].
pub struct RankedEngine {
    ranks: DecomposedEngine<SharedComm>,
    /// The whole system's spheres, gathered since the last step (see the module docs).
    whole: OnceLock<Particles>,
}

impl std::fmt::Debug for RankedEngine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RankedEngine")
            .field("rank", &self.ranks.comm().rank())
            .field("ranks", &self.ranks.comm().size())
            .field("grid", &self.ranks.decomposition().grid())
            .finish_non_exhaustive()
    }
}

impl RankedEngine {
    /// This rank's part of the serial engine `serial` (the same on every rank), over the
    /// process grid `grid` or one chosen from the box (collective; refused on every rank
    /// where [`DecomposedEngine::new`] refuses).
    pub fn new(
        comm: BoxedComm,
        serial: &SoftEngine,
        grid: Option<[usize; 3]>,
    ) -> Result<Self, InvalidParameter> {
        Ok(RankedEngine {
            ranks: DecomposedEngine::new(Mutex::new(comm), serial, grid)?,
            whole: OnceLock::new(),
        })
    }

    /// The decomposed engine of this rank.
    pub fn ranks(&self) -> &DecomposedEngine<SharedComm> {
        &self.ranks
    }

    /// The whole run as one serial engine at rank 0; `None` on the other ranks
    /// (collective).
    pub fn gather_engine(&self) -> Option<SoftEngine> {
        self.ranks.gather_engine()
    }

    /// Whether `flag` holds on any rank (collective): a decision taken from what only one
    /// process sees (a signal, its wall clock) made the same on all.
    pub fn any(&self, flag: bool) -> bool {
        self.ranks.comm().any(flag)
    }

    /// Whether this is the rank that writes the run's files.
    pub fn is_root(&self) -> bool {
        self.ranks.comm().rank() == 0
    }

    fn local(&self) -> &SoftEngine {
        self.ranks.local()
    }

    /// Whether local sphere `i` is owned here.
    fn owns(&self, i: usize) -> bool {
        self.ranks.owned()[i]
    }

    /// Whether this rank counts a contact term: a pair by its first sphere, a wall or mesh
    /// contact by its sphere.
    fn counts(&self, bearers: Bearers) -> bool {
        match bearers {
            Bearers::Pair(a, _) | Bearers::Sphere(a) => self.owns(a),
        }
    }

    /// Steps until step `target` (collective); the gathered spheres are then stale.
    fn steps_done(&mut self, target: u64) {
        if self.local().step_count() < target {
            self.whole = OnceLock::new();
        }
        while self.local().step_count() < target {
            self.ranks.step();
        }
    }

    /// The spheres of every rank, in id order (collective).
    fn gather_whole(&self) -> Particles {
        let p = self.local().particles();
        let owned: Vec<SphereRecord> = (0..p.len())
            .filter(|&i| self.owns(i))
            .map(|i| SphereRecord::of(p, i))
            .collect();
        let comm = self.ranks.comm();
        let bytes = postcard::to_allocvec(&owned).expect("records serialise");
        let mut all: Vec<SphereRecord> = comm
            .exchange(vec![bytes; comm.size()])
            .iter()
            .flat_map(|b| {
                postcard::from_bytes::<Vec<SphereRecord>>(b).expect("a rank's records decode")
            })
            .collect();
        all.sort_by_key(|s| s.id);
        let mut whole = Particles {
            next_id: p.next_id,
            ..Default::default()
        };
        for s in &all {
            s.push_into(&mut whole);
        }
        whole
    }
}

impl Engine for RankedEngine {
    fn name(&self) -> &'static str {
        "soft"
    }

    fn time(&self) -> f64 {
        self.local().time()
    }

    fn particles(&self) -> &Particles {
        self.whole.get_or_init(|| self.gather_whole())
    }

    fn sphere_count(&self) -> usize {
        self.ranks.sphere_count()
    }

    /// Each rank's sums over the spheres it owns, added over the ranks (collective).
    fn motion_sums(&self) -> MotionSums {
        let local = self.local();
        let comm = self.ranks.comm();
        let owned = |i| self.owns(i);
        MotionSums::of_counted(local.particles(), local.domain(), owned, |v| comm.sum(v))
    }

    /// Each rank's sums over the spheres it owns, combined over the ranks (collective).
    fn packing_sums(&self) -> PackingSums {
        let comm = self.ranks.comm();
        let (sum, most) = (|v: &[f64]| comm.sum(v), |v: &[f64]| comm.max(v));
        PackingSums::of_counted(self.local().particles(), |i| self.owns(i), sum, most)
    }

    /// Whether the spheres of every rank are finite (collective).
    fn all_finite(&self) -> bool {
        let p = self.local().particles();
        let bad = (0..p.len()).any(|i| self.owns(i) && !p.is_finite(i));
        !self.ranks.comm().any(bad)
    }

    fn domain(&self) -> &Domain {
        self.local().domain()
    }

    fn advance_to(&mut self, t: f64) {
        let dt = self.local().settings().dt;
        self.steps_done((t / dt).round() as u64);
    }

    fn advance_steps(&mut self, count: u64, t_max: f64) {
        let (dt, now) = (self.local().settings().dt, self.local().step_count());
        self.steps_done(((t_max / dt).round() as u64).min(now.saturating_add(count)));
    }

    fn time_reached_by(&self, t: f64) -> f64 {
        self.local().time_reached_by(t)
    }

    /// A decomposed engine is made from a serial one that was checked when it was loaded.
    fn validate_restored(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn step_count(&self) -> u64 {
        self.local().step_count()
    }

    fn work(&self) -> Work {
        Work {
            amount: self.ranks.particle_steps() as f64,
            unit: "particle-steps",
        }
    }

    fn progress_interval(&self, _end: f64) -> f64 {
        SoftEngine::progress_interval_of(self.ranks.sphere_count(), self.local().settings().dt)
    }

    fn contact_virial(&mut self) -> ContactVirial {
        let local = self.local();
        let terms = local
            .contact_terms()
            .filter(|t| self.counts(t.bearers))
            .map(|t| (t.branch, t.force));
        let sum = contact_sum(terms);
        let touching = local
            .touching_pairs()
            .filter(|&(a, _)| self.owns(a))
            .count();
        let mut values: Vec<f64> = sum.to_cols_array().to_vec();
        values.push(touching as f64);
        let total = self.ranks.comm().sum(&values);
        ContactVirial::Instant {
            sum: DMat3::from_cols_slice(&total[..9]),
            touching_pairs: total[9] as usize,
        }
    }

    fn thermo(&self) -> Vec<(&'static str, f64)> {
        let local = self.local();
        let owned = self.ranks.owned();
        let (elastic, overlap) = local.contact_energy_and_overlap(|i| owned[i]);
        let contacts = local
            .contact_terms()
            .filter(|t| self.counts(t.bearers))
            .count();
        let comm = self.ranks.comm();
        let sums = comm.sum(&[elastic, contacts as f64]);
        let most = comm.max(&[overlap]);
        vec![
            ("step", local.step_count() as f64),
            ("elastic_energy", sums[0]),
            ("contacts", sums[1]),
            ("max_overlap_ratio", most[0]),
        ]
    }

    fn report(&self) -> EngineReport {
        self.local().report()
    }

    fn wall_loads(&self) -> Vec<WallLoad> {
        let loads = self.local().wall_loads_of(|i| self.owns(i));
        let values: Vec<f64> = loads
            .iter()
            .flat_map(|l| l.force.to_array().into_iter().chain(l.torque.to_array()))
            .collect();
        let total = self.ranks.comm().sum(&values);
        total
            .chunks_exact(6)
            .map(|c| WallLoad {
                force: DVec3::new(c[0], c[1], c[2]),
                torque: DVec3::new(c[3], c[4], c[5]),
            })
            .collect()
    }

    fn edit_particles(
        &mut self,
        _edit: &mut dyn FnMut(&mut Particles),
    ) -> Result<(), InvalidParameter> {
        Err(InvalidParameter::new(
            "particles",
            format!("a run on {} processes", self.ranks.comm().size()),
            "spheres are edited, inserted and removed only in a run on one process",
        ))
    }

    fn set_gravity(&mut self, gravity: DVec3) -> Result<(), InvalidParameter> {
        // Every rank's engine, owned spheres and ghosts alike, takes the same gravity: the
        // forces of this instant are re-evaluated as a serial engine's are.
        self.ranks.set_gravity(gravity);
        self.whole = OnceLock::new();
        Ok(())
    }
}
