//! The soft engine decomposed over ranks: each rank a [`SoftEngine`] of the spheres it owns
//! and their ghosts, stepped in lock-step with the others.
//!
//! A step is the serial step with two collectives in it, both after the drift, which each
//! rank applies to the spheres it owns: the largest peculiar displacements of all ranks (a
//! maximum, exact in any order) feed every rank's rebuild decision, the serial engine's
//! (each rank's bound reads the whole system's listing distance), so the ranks rebuild
//! together; then either every ghost receives its owner's position, velocity and spin
//! ([`HaloPlan`]), or, where the list expired, the spheres that left their sub-box migrate
//! with their wall histories and the histories of their pairs, and new ghosts are sent.
//! A ghost is never integrated: its forces are gathered, and its kicks applied, by its
//! owner.
//!
//! A pair of an owned sphere and a ghost is computed on both ranks, with the same
//! operations on the same numbers as in the serial engine: a rank's spheres are kept in id
//! order, as the serial engine's are, so each pair has the same first and second sphere,
//! and each sphere gathers its contacts in the same order. The histories of such a pair
//! stay equal on both ranks; at a rebuild each rank trusts only the histories of pairs with
//! a sphere it owns (docs/mpi.md).

use super::comm::Flat;
use super::halo::{reaches, HaloPlan, SphereRecord};
use super::{Comm, Decomposition};
use crate::contact::ContactHistory;
use crate::error::InvalidParameter;
use crate::soft::engine::{Drift, HistoriesById};
use crate::soft::SoftEngine;
use crate::{Domain, Engine, Particles};
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::time::{Duration, Instant};

/// A pair's history by the ids of its spheres.
pub type PairHistory = ((u64, u64), ContactHistory);

/// One rank of a decomposed soft-sphere run.
pub struct DecomposedEngine<C: Comm> {
    comm: C,
    decomposition: Decomposition,
    /// The rank's spheres, owned and ghosts; it integrates the owned ones
    /// ([`SoftEngine::own`]).
    engine: SoftEngine,
    plan: HaloPlan,
    /// The per-step refresh's buffers, kept from step to step: what this rank sends, by
    /// receiver, and what it receives, by sender.
    refresh_out: Vec<u8>,
    refresh_in: Vec<u8>,
    ghost_width: f64,
    /// The id the next sphere of the whole system would get.
    next_id: u64,
    /// Spheres in the whole system, and Σ over steps of them (the serial engine's work).
    spheres: u64,
    particle_steps: u64,
    bytes_sent: u64,
    migrations: u64,
    times: StepTimes,
}

/// Where a rank's steps spent their wall time since the engine was made (what
/// `examples/mpi_ranks.rs` reports, rank by rank): its own work, and the two exchanges,
/// in which a rank also waits for the slowest one.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepTimes {
    /// First half kick and drift of the owned spheres.
    pub drift: Duration,
    /// The maximum of the displacements over the ranks (collective).
    pub agree: Duration,
    /// Migrations, new ghosts and list rebuilds (in place of a refresh).
    pub rebuild: Duration,
    /// Forces, and the owned spheres' force gather and second half kick.
    pub forces: Duration,
    /// Writing the refresh of the ghosts this rank owns.
    pub pack: Duration,
    /// The refresh's exchange (collective).
    pub exchange: Duration,
    /// Writing the received refresh into the ghosts.
    pub unpack: Duration,
}

impl StepTimes {
    /// The whole of the steps.
    pub fn total(&self) -> Duration {
        self.drift
            + self.agree
            + self.rebuild
            + self.forces
            + self.pack
            + self.exchange
            + self.unpack
    }
}

/// The state of the whole system in id order, as rank 0 gathers it (or as a serial engine
/// has it): every sphere, and the non-empty pair histories by (id_a, id_b).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GatheredState {
    /// The spheres, by ascending id (without wall histories).
    pub spheres: Vec<SphereRecord>,
    /// Pair histories, by ascending (id_a, id_b).
    pub pairs: Vec<PairHistory>,
}

impl GatheredState {
    /// The state of a serial engine.
    pub fn of(engine: &SoftEngine) -> Self {
        let p = engine.particles();
        let spheres = (0..p.len()).map(|i| SphereRecord::of(p, i)).collect();
        let pairs = engine.histories_by_id(&p.id, |_| true).pairs;
        GatheredState::sorted(spheres, pairs.into_iter().collect())
    }

    fn sorted(mut spheres: Vec<SphereRecord>, mut pairs: Vec<PairHistory>) -> Self {
        spheres.sort_by_key(|s| s.id);
        pairs.sort_by_key(|(ids, _)| *ids);
        GatheredState { spheres, pairs }
    }
}

impl<C: Comm> DecomposedEngine<C> {
    /// This rank's part of the run `serial` (the same on every rank: a new engine, or one
    /// loaded from a checkpoint), over the process grid `grid` (or one chosen from the
    /// box). Refused where [`Decomposition::new`] or [`SoftEngine::new`] refuses (on any
    /// rank: every rank then returns the first rank's error), with triangle meshes and
    /// with frozen spheres carried by a prescribed motion, which a decomposed run does not
    /// carry.
    pub fn new(
        comm: C,
        serial: &SoftEngine,
        grid: Option<[usize; 3]>,
    ) -> Result<Self, InvalidParameter> {
        let (particles, domain) = (serial.particles(), serial.domain());
        if let Some(m) = domain.meshes.first() {
            return Err(InvalidParameter::new(
                "domain.meshes",
                m,
                "meshes are not supported by a run on several processes",
            ));
        }
        let carried = |i: &usize| particles.motion(*i).is_some_and(|m| !m.is_rest());
        if let Some(i) = (0..particles.len()).find(carried) {
            return Err(InvalidParameter::new(
                "particles.motion",
                format!("sphere {} is carried", particles.id[i]),
                "carried frozen sets are not supported by a run on several processes",
            ));
        }
        let settings = *serial.settings();
        let ghost_width = 2.0 * particles.max_radius() + settings.skin;
        let decomposition = Decomposition::new(domain, comm.size(), grid, ghost_width)?;
        let me = comm.rank();
        let owned: Vec<SphereRecord> = (0..particles.len())
            .filter(|&i| decomposition.owner(particles.pos[i]) == me)
            .map(|i| SphereRecord::of(particles, i))
            .collect();
        let mut bytes_sent = 0;
        let (local, flags, plan) = exchange_ghosts(
            &comm,
            &decomposition,
            domain,
            ghost_width,
            owned,
            particles.next_id,
            &mut bytes_sent,
        );
        let particle_steps = serial.work().amount as u64;
        let clock = (serial.step_count(), particle_steps, serial.rebuild_count());
        let carried = serial.histories_by_id(&particles.id, |_| true);
        let laws = serial.laws().clone();
        let own = Some(flags);
        let engine =
            SoftEngine::resumed(local, domain.clone(), laws, settings, clock, &carried, own);
        let mut engine = agree(&comm, engine)?;
        engine.widen_listing_range(ghost_width);
        Ok(DecomposedEngine {
            engine,
            comm,
            decomposition,
            plan,
            refresh_out: Vec::new(),
            refresh_in: Vec::new(),
            ghost_width,
            next_id: particles.next_id,
            spheres: particles.len() as u64,
            particle_steps,
            bytes_sent,
            migrations: 0,
            times: StepTimes::default(),
        })
    }

    /// Advances one time step (collective): the owned spheres' first half kick and drift,
    /// the maxima of their displacements over the ranks, then either the ghosts' refresh
    /// or, where the list expired, the redistribution; last the forces, and the owned
    /// spheres' second half kick.
    pub fn step(&mut self) {
        let start = Instant::now();
        let drift = self.engine.drift();
        let drifted = Instant::now();
        let most = self.comm.max(&[drift.max_peculiar2, drift.max_peculiar_y]);
        self.bytes_sent += 16 * (self.comm.size() as u64 - 1);
        let agreed = Instant::now();
        // Every rank has the system's maxima and listing distance: all decide alike.
        let expired = self.engine.list_expired(Drift {
            max_peculiar2: most[0],
            max_peculiar_y: most[1],
        });
        if expired {
            // New ghosts, with the state after this drift.
            self.redistribute();
        } else {
            self.refresh_ghosts();
        }
        let rebuilt = Instant::now();
        self.engine.finish_step();
        self.particle_steps += self.spheres;
        let t = &mut self.times;
        t.drift += drifted - start;
        t.agree += agreed - drifted;
        if expired {
            t.rebuild += rebuilt - agreed;
        }
        t.forces += rebuilt.elapsed();
    }

    /// Where this rank's steps spent their time so far.
    pub fn step_times(&self) -> StepTimes {
        self.times
    }

    /// The communicator.
    pub fn comm(&self) -> &C {
        &self.comm
    }

    /// Whether each local sphere (in [`DecomposedEngine::local`]'s order) is owned here;
    /// the others are ghosts.
    pub fn owned(&self) -> &[bool] {
        self.engine
            .own()
            .expect("a rank's engine marks the spheres it owns")
    }

    /// Spheres in the whole system.
    pub fn sphere_count(&self) -> usize {
        self.spheres as usize
    }

    /// Particle-steps of the whole system so far (the serial engine's work).
    pub fn particle_steps(&self) -> u64 {
        self.particle_steps
    }

    /// Sets the gravitational acceleration from now on, as [`Engine::set_gravity`] does
    /// for a serial engine (collective). That re-evaluates the forces with the velocities
    /// at the end of the step, which the ghosts, holding their owners' state after the
    /// drift, are given first.
    pub fn set_gravity(&mut self, gravity: glam::DVec3) {
        self.refresh_ghosts();
        self.engine
            .set_gravity(gravity)
            .expect("the soft engine takes any gravity");
        self.engine.widen_listing_range(self.ghost_width);
    }

    /// The process grid.
    pub fn decomposition(&self) -> &Decomposition {
        &self.decomposition
    }

    /// This rank's soft engine: the spheres it owns and its ghosts, in id order.
    pub fn local(&self) -> &SoftEngine {
        &self.engine
    }

    /// Number of spheres this rank owns.
    pub fn owned_count(&self) -> usize {
        self.owned().iter().filter(|&&o| o).count()
    }

    /// Bytes this rank has sent to the others since it was made.
    pub fn bytes_sent(&self) -> u64 {
        self.bytes_sent
    }

    /// Spheres this rank has handed to another since it was made.
    pub fn migrations(&self) -> u64 {
        self.migrations
    }

    /// The whole system at rank 0 (collective; `None` on the other ranks).
    pub fn gather(&self) -> Option<GatheredState> {
        let (spheres, pairs) = self.gather_parts()?;
        let spheres = spheres
            .into_iter()
            .map(|s| SphereRecord {
                walls: Vec::new(),
                ..s
            })
            .collect();
        Some(GatheredState::sorted(spheres, pairs))
    }

    /// The whole run as one serial engine at rank 0, from which a run continues on any
    /// number of ranks (through [`DecomposedEngine::new`]) or on one, and which a checkpoint
    /// keeps (collective; `None` on the other ranks).
    pub fn gather_engine(&self) -> Option<SoftEngine> {
        let (spheres, pairs) = self.gather_parts()?;
        let mut particles = Particles {
            next_id: self.next_id,
            ..Default::default()
        };
        let mut carried = HistoriesById::default();
        let mut spheres = spheres;
        spheres.sort_by_key(|s| s.id);
        for s in &spheres {
            s.push_into(&mut particles);
            carried
                .walls
                .extend(s.walls.iter().map(|&(w, h)| ((s.id, w), h)));
        }
        carried.pairs.extend(pairs);
        let e = &self.engine;
        let clock = (e.step_count(), self.particle_steps, e.rebuild_count());
        let (domain, laws) = (e.domain().clone(), e.laws().clone());
        let settings = *e.settings();
        let engine = SoftEngine::resumed(particles, domain, laws, settings, clock, &carried, None);
        Some(engine.expect("the gathered spheres passed the same checks on their ranks"))
    }

    /// The owned spheres of every rank with their wall histories, and the pair histories
    /// (each reported by the owner of its first sphere), at rank 0 (collective).
    fn gather_parts(&self) -> Option<(Vec<SphereRecord>, Vec<PairHistory>)> {
        let p = self.engine.particles();
        let nw = self.engine.domain().walls.len();
        let owned = self.owned();
        let histories = self.engine.histories_by_id(&p.id, |i| owned[i]);
        let spheres: Vec<SphereRecord> = (0..p.len())
            .filter(|&i| owned[i])
            .map(|i| SphereRecord {
                walls: (0..nw)
                    .filter_map(|w| histories.walls.get(&(p.id[i], w)).map(|h| (w, *h)))
                    .collect(),
                ..SphereRecord::of(p, i)
            })
            .collect();
        let index: HashMap<u64, usize> = p.id.iter().enumerate().map(|(i, &d)| (d, i)).collect();
        let pairs: Vec<PairHistory> = histories
            .pairs
            .into_iter()
            .filter(|((a, _), _)| owned[index[a]])
            .collect();
        let bytes = postcard::to_allocvec(&(spheres, pairs)).expect("records serialise");
        let parts = self.comm.gather(bytes)?;
        let (mut spheres, mut pairs) = (Vec::new(), Vec::new());
        for part in parts {
            let (s, h): (Vec<SphereRecord>, Vec<PairHistory>) =
                postcard::from_bytes(&part).expect("a rank's records decode");
            spheres.extend(s);
            pairs.extend(h);
        }
        Some((spheres, pairs))
    }

    /// Gives every ghost its owner's position, velocity and spin (collective).
    fn refresh_ghosts(&mut self) {
        let start = Instant::now();
        self.plan
            .pack(self.engine.particles(), &mut self.refresh_out);
        let packed = Instant::now();
        let (send, receive) = (self.plan.send_counts(), self.plan.receive_counts());
        self.refresh_in.resize(receive.iter().sum(), 0);
        let out = Flat::new(&self.refresh_out[..], &send);
        let into = Flat::new(&mut self.refresh_in[..], &receive);
        self.comm.exchange_flat(out, into);
        self.bytes_sent += (self.refresh_out.len() - send[self.comm.rank()]) as u64;
        let exchanged = Instant::now();
        self.plan
            .unpack(self.engine.particles_mut(), &self.refresh_in);
        let t = &mut self.times;
        t.pack += packed - start;
        t.exchange += exchanged - packed;
        t.unpack += exchanged.elapsed();
    }

    /// The rebuild of a decomposed run: spheres that left the sub-box go to their new
    /// owners with their wall histories, the trusted pair histories go to the new owners
    /// of their spheres, new ghosts are exchanged and the list is rebuilt.
    fn redistribute(&mut self) {
        let (me, size) = (self.comm.rank(), self.comm.size());
        let p = self.engine.particles();
        let owned = self.owned();
        let mut carried = self.engine.histories_by_id(&p.id, |i| owned[i]);
        let nw = self.engine.domain().walls.len();
        let mut staying = Vec::new();
        let mut moving: Vec<Vec<SphereRecord>> = vec![Vec::new(); size];
        let mut new_owner = HashMap::new();
        for i in (0..p.len()).filter(|&i| owned[i]) {
            let dest = self.decomposition.owner(p.pos[i]);
            new_owner.insert(p.id[i], dest);
            let mut record = SphereRecord::of(p, i);
            if dest == me {
                staying.push(record);
            } else {
                record.walls = (0..nw)
                    .filter_map(|w| carried.walls.get(&(p.id[i], w)).map(|h| (w, *h)))
                    .collect();
                moving[dest].push(record);
            }
        }
        let mut histories: Vec<Vec<PairHistory>> = vec![Vec::new(); size];
        for (&(a, b), &h) in &carried.pairs {
            let mut dests: Vec<usize> = [a, b]
                .iter()
                .filter_map(|id| new_owner.get(id).copied())
                .filter(|&d| d != me)
                .collect();
            // A pair whose spheres both move to the same rank is sent there once.
            dests.dedup();
            for dest in dests {
                histories[dest].push(((a, b), h));
            }
        }
        self.migrations += moving.iter().map(|m| m.len() as u64).sum::<u64>();
        let out: Vec<Vec<u8>> = moving
            .iter()
            .zip(&histories)
            .map(|m| postcard::to_allocvec(&m).expect("records serialise"))
            .collect();
        self.bytes_sent += sent_elsewhere(&out, me);
        for bytes in self.comm.exchange(out) {
            let (spheres, pairs): (Vec<SphereRecord>, Vec<PairHistory>) =
                postcard::from_bytes(&bytes).expect("a rank's records decode");
            for s in spheres {
                for &(w, h) in &s.walls {
                    carried.walls.insert((s.id, w), h);
                }
                staying.push(s);
            }
            carried.pairs.extend(pairs);
        }
        let (local, flags, plan) = exchange_ghosts(
            &self.comm,
            &self.decomposition,
            self.engine.domain(),
            self.ghost_width,
            staying,
            self.next_id,
            &mut self.bytes_sent,
        );
        self.engine.replace_spheres(local, &carried, flags);
        self.engine.widen_listing_range(self.ghost_width);
        self.plan = plan;
    }
}

/// Bytes of `out` addressed to ranks other than `me`.
fn sent_elsewhere(out: &[Vec<u8>], me: usize) -> u64 {
    out.iter()
        .enumerate()
        .filter(|(r, _)| *r != me)
        .map(|(_, b)| b.len() as u64)
        .sum()
}

/// Sends each owned sphere to the ranks whose sub-box it reaches, and returns the local
/// spheres (owned and ghosts, by id), which of them are owned, and the halo plan.
fn exchange_ghosts<C: Comm>(
    comm: &C,
    decomposition: &Decomposition,
    domain: &Domain,
    ghost_width: f64,
    mut owned: Vec<SphereRecord>,
    next_id: u64,
    bytes_sent: &mut u64,
) -> (Particles, Vec<bool>, HaloPlan) {
    let (me, size) = (comm.rank(), comm.size());
    owned.sort_by_key(|s| s.id);
    let boxes: Vec<_> = (0..size).map(|r| decomposition.sub_box(r)).collect();
    let mut out: Vec<Vec<SphereRecord>> = vec![Vec::new(); size];
    for s in &owned {
        for (r, &(lo, hi)) in boxes.iter().enumerate() {
            if r != me && reaches(domain, s.pos, lo, hi, ghost_width) {
                let mut ghost = s.clone();
                ghost.walls.clear();
                out[r].push(ghost);
            }
        }
    }
    let bytes: Vec<Vec<u8>> = out
        .iter()
        .map(|g| postcard::to_allocvec(g).expect("records serialise"))
        .collect();
    *bytes_sent += sent_elsewhere(&bytes, me);
    let received: Vec<Vec<SphereRecord>> = comm
        .exchange(bytes)
        .iter()
        .map(|b| postcard::from_bytes(b).expect("a rank's ghosts decode"))
        .collect();
    let mut all: Vec<(&SphereRecord, bool)> = owned.iter().map(|s| (s, true)).collect();
    all.extend(received.iter().flatten().map(|s| (s, false)));
    all.sort_by_key(|(s, _)| s.id);
    let mut local = Particles {
        next_id,
        ..Default::default()
    };
    for (s, _) in &all {
        s.push_into(&mut local);
    }
    let index: HashMap<u64, usize> = all
        .iter()
        .enumerate()
        .map(|(i, (s, _))| (s.id, i))
        .collect();
    let ids = |list: &[SphereRecord]| list.iter().map(|s| index[&s.id]).collect();
    let plan = HaloPlan {
        send: out.iter().map(|l| ids(l)).collect(),
        receive: received.iter().map(|l| ids(l)).collect(),
    };
    (local, all.iter().map(|(_, o)| *o).collect(), plan)
}

/// `result` where it is `Ok` on every rank; otherwise, on every rank, the error of the
/// first rank that has one (collective).
fn agree<C: Comm, T>(comm: &C, result: Result<T, InvalidParameter>) -> Result<T, InvalidParameter> {
    let mine = match &result {
        Ok(_) => Vec::new(),
        Err(e) => postcard::to_allocvec(&(&e.key, &e.value, &e.allowed)).expect("strings"),
    };
    let all = comm.exchange(vec![mine; comm.size()]);
    match all.iter().find(|b| !b.is_empty()) {
        None => result,
        Some(bytes) => {
            let (key, value, allowed): (String, String, String) =
                postcard::from_bytes(bytes).expect("an error decodes");
            Err(InvalidParameter {
                key,
                value,
                allowed,
            })
        }
    }
}
