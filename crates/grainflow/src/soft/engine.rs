//! The soft-sphere engine: state, the velocity-Verlet step, and what it reports.

use super::force_slots::ForceSlots;
use super::forces::{self, ContactSlot, PairSlots, SurfaceSlots, TouchedSpheres};
use super::mesh_contacts::{mesh_forces, MeshCandidates};
use super::pair_contacts::PairContacts;
use super::verlet::VerletList;
use super::PARTICLES_PER_TASK;
use crate::boundary::WallLoad;
use crate::contact::{ContactHistory, PairTable};
use crate::engine::{ContactVirial, EngineReport, Work};
use crate::error::{check_range, InvalidParameter, Range};
use crate::measure::stress::contact_sum;
use crate::particles::motion_of;
use crate::scenario::PERIODIC_CELLS;
use crate::{Domain, Engine, Particles};
use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The largest peculiar displacements since the last rebuild, after a step's drift (see
/// [`SoftEngine::needs_rebuild`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Drift {
    /// The largest |P|² after the drift.
    pub max_peculiar2: f64,
    /// The largest |P_y| before the drift.
    pub max_peculiar_y: f64,
}

/// Contact histories keyed by the ids of their spheres, which survive a change of sphere
/// indices: pairs by (id_a, id_b) in list order, sphere–wall contacts by (id, wall).
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct HistoriesById {
    /// Pair histories.
    pub pairs: HashMap<(u64, u64), ContactHistory>,
    /// Sphere–wall histories.
    pub walls: HashMap<(u64, usize), ContactHistory>,
}

/// Fixed settings of a soft-sphere run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoftSettings {
    /// Time step Δt.
    pub dt: f64,
    /// Verlet skin: pairs closer than R_a + R_b + skin are listed.
    pub skin: f64,
}

/// A contact between two spheres, as reported to measurement and to the laboratory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairContact {
    /// First sphere.
    pub a: usize,
    /// Second sphere.
    pub b: usize,
    /// x_b − x_a (nearest image).
    pub delta: DVec3,
    /// Overlap α.
    pub overlap: f64,
    /// Force on b from the last evaluation.
    pub force: DVec3,
    /// The contact's memory.
    pub history: ContactHistory,
}

/// One term r_ab ⊗ F_b←a of the contact sum of eq. 25.6 and the spheres that bear it
/// ([`SoftEngine::contact_terms`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactTerm {
    /// The spheres in contact.
    pub bearers: Bearers,
    /// r_ab: x_b − x_a for a pair; from the contact point on the surface to the sphere's
    /// centre for a wall or mesh contact.
    pub branch: DVec3,
    /// F_b←a: the force on b (on the sphere, for a wall or mesh contact).
    pub force: DVec3,
}

/// The spheres of a [`ContactTerm`], as indices into [`Particles`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Bearers {
    /// Spheres a and b.
    Pair(usize, usize),
    /// One sphere touching a wall or a mesh (partner a of the term).
    Sphere(usize),
}

/// Time-driven DEM of soft spheres (chapter §25.3–25.4).
///
/// Each step is velocity Verlet for translation and rotation: half kick with the old forces,
/// drift, forces at the new positions (with the half-step velocities, as LAMMPS
/// `fix nve/sphere` does), second half kick. The whole state, contact histories and the
/// neighbour list included, serialises into a checkpoint from which a run continues
/// bit for bit.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SoftEngine {
    particles: Particles,
    domain: Domain,
    laws: PairTable,
    settings: SoftSettings,
    step: u64,
    /// Σ over steps of the spheres present: the work done, for throughput.
    particle_steps: u64,
    list: VerletList,
    /// The touching pairs of the list: their histories and last force evaluations, kept in
    /// a checkpoint so a loaded engine continues and measures as the running one does.
    contacts: PairContacts,
    wall_history: Vec<ContactHistory>,
    /// Peculiar displacement of each sphere since the list was built: ∫ (v − u(x)) dt, u
    /// the streaming velocity (the plain displacement without shear). See
    /// [`SoftEngine::needs_rebuild`].
    peculiar_displacement: Vec<DVec3>,
    /// How much closer the streaming motion can have brought any pair since the list was
    /// built (zero without shear). See [`SoftEngine::needs_rebuild`].
    streaming_approach: f64,
    rebuilds: u64,
    rebuild_requested: bool,
    /// The last evaluation's sphere–wall forces, kept in a checkpoint (sparsely: the
    /// touching contacts' forces, see [`ForceSlots`]) so a loaded engine measures what the
    /// running one did.
    wall_slots: ForceSlots,
    /// Sphere–facet candidates of the meshes and their histories (see
    /// [`super::mesh_contacts`]), found at each rebuild.
    mesh_candidates: MeshCandidates,
    mesh_slots: ForceSlots,
    /// The largest speed of any mesh point, and Σ Δt times it since the list was built:
    /// how far a facet can have come towards a sphere. See [`SoftEngine::needs_rebuild`].
    mesh_speed: f64,
    mesh_travel: f64,
    /// The spheres of the touching pairs at the last pair pass, for the force gather.
    #[serde(skip)]
    touched: TouchedSpheres,
    /// The spheres this engine integrates and lists pairs for, when not all: a decomposed
    /// run's rank marks those it owns, the others being ghosts, whose state their owners
    /// send (see [`VerletList::build`], [`SoftEngine::drift`]). Not in a checkpoint: a
    /// rank's engine is gathered into a serial one to be saved.
    #[serde(skip)]
    own: Option<Vec<bool>>,
}

/// Work between progress reports, in particle-steps.
const PROGRESS_WORK: f64 = 2.0e5;

impl SoftEngine {
    /// A new engine at time 0; evaluates the initial forces (without advancing any history).
    ///
    /// Refuses what would give wrong physics or a panic later: Δt or skin out of range,
    /// spheres whose arrays disagree in length, a radius or mass that is not finite and
    /// positive, a material (of a sphere or a wall) outside the law table, a periodic length
    /// shorter than [`PERIODIC_CELLS`] interaction ranges.
    pub fn new(
        particles: Particles,
        domain: Domain,
        laws: PairTable,
        settings: SoftSettings,
    ) -> Result<Self, InvalidParameter> {
        let mut engine = SoftEngine::listed(particles, domain, laws, settings, None)?;
        engine.compute_forces(0.0, 0.0);
        Ok(engine)
    }

    /// An engine at time 0 with its neighbour list built and no contact history, its
    /// spheres' forces as they came (not evaluated): [`SoftEngine::new`] without the
    /// forces, refused where it refuses.
    fn listed(
        particles: Particles,
        domain: Domain,
        laws: PairTable,
        settings: SoftSettings,
        own: Option<Vec<bool>>,
    ) -> Result<Self, InvalidParameter> {
        check_range("run.timestep", settings.dt, Range::Positive)?;
        check_range("run.skin", settings.skin, Range::NonNegative)?;
        check_spheres(&particles, &domain, &laws, settings.skin)?;
        if let (Some(_), Some(m)) = (domain.lees_edwards, domain.meshes.first()) {
            return Err(InvalidParameter::new(
                "domain.meshes",
                m,
                "meshes are not supported with Lees–Edwards shear",
            ));
        }
        let n = particles.len();
        let list = VerletList::build(&particles, &domain, settings.skin, own.as_deref());
        let mesh_candidates = MeshCandidates::build(&particles, &domain, settings.skin, 0.0);
        let mesh_speed = domain
            .meshes
            .iter()
            .map(|m| m.fastest_point_speed())
            .fold(0.0, f64::max);
        Ok(SoftEngine {
            contacts: PairContacts::apart(list.len()),
            wall_history: vec![ContactHistory::default(); n * domain.walls.len()],
            peculiar_displacement: vec![DVec3::ZERO; n],
            particles,
            domain,
            laws,
            settings,
            step: 0,
            particle_steps: 0,
            list,
            streaming_approach: 0.0,
            rebuilds: 0,
            rebuild_requested: false,
            wall_slots: ForceSlots::default(),
            mesh_candidates,
            mesh_slots: ForceSlots::default(),
            mesh_speed,
            mesh_travel: 0.0,
            touched: TouchedSpheres::default(),
            own,
        })
    }

    /// An engine that continues a run at step `step` (with `particle_steps` of work done
    /// and `rebuilds` neighbour-list builds) from `particles` (their forces those of the last evaluation), `domain` (its shear
    /// offset where the run left it) and the contact histories `carried` by id: the list is
    /// built afresh, as at a rebuild, which never changes a force. A decomposed run's
    /// spheres are gathered into one and handed out again through this (`crate::parallel`),
    /// so a run continues on any number of ranks; a rank's engine lists only the pairs
    /// of the spheres marked in `own` (see [`VerletList::build`]).
    pub(crate) fn resumed(
        particles: Particles,
        domain: Domain,
        laws: PairTable,
        settings: SoftSettings,
        (step, particle_steps, rebuilds): (u64, u64, u64),
        carried: &HistoriesById,
        own: Option<Vec<bool>>,
    ) -> Result<Self, InvalidParameter> {
        let mut engine = SoftEngine::listed(particles, domain, laws, settings, own)?;
        engine.carry_histories(carried);
        (engine.step, engine.particle_steps, engine.rebuilds) = (step, particle_steps, rebuilds);
        Ok(engine)
    }

    /// Simulated time between progress reports of a run of `spheres` spheres at time step
    /// `dt`: whole steps worth about [`PROGRESS_WORK`] particle-steps.
    pub(crate) fn progress_interval_of(spheres: usize, dt: f64) -> f64 {
        (PROGRESS_WORK / spheres.max(1) as f64).ceil() * dt
    }

    /// Widens the listing distance that the streaming bound of
    /// [`SoftEngine::needs_rebuild`] reads to `range`, the whole system's 2 R_max + skin
    /// (until the next rebuild): the ranks of a decomposed run, whose lists hold a part of
    /// the spheres, then accumulate the serial engine's bound and decide alike.
    pub(crate) fn widen_listing_range(&mut self, range: f64) {
        self.list.range = self.list.range.max(range);
    }

    /// Which spheres this engine integrates (a decomposed run's rank: those it owns), or
    /// `None` for all.
    pub(crate) fn own(&self) -> Option<&[bool]> {
        self.own.as_deref()
    }

    /// The neighbour list, for tests of what a rank lists.
    #[cfg(test)]
    pub(crate) fn neighbour_list(&self) -> &VerletList {
        &self.list
    }

    /// The spheres, for a decomposed run's ghost refresh (`crate::parallel::halo`), which
    /// overwrites the state of ghost spheres with their owners' (never their number or
    /// order).
    pub(crate) fn particles_mut(&mut self) -> &mut Particles {
        &mut self.particles
    }

    /// The run's settings.
    pub fn settings(&self) -> &SoftSettings {
        &self.settings
    }

    /// The contact laws.
    pub fn laws(&self) -> &PairTable {
        &self.laws
    }

    /// Number of neighbour-list builds since the start.
    pub fn rebuild_count(&self) -> u64 {
        self.rebuilds
    }

    /// Rebuilds the neighbour list at the next step even if no sphere moved far (tests use
    /// it to show rebuilds never change a force).
    pub fn force_rebuild(&mut self) {
        self.rebuild_requested = true;
    }

    /// Advances one time step: [`SoftEngine::drift`], the rebuild decision of
    /// [`SoftEngine::list_expired`], [`SoftEngine::finish_step`]. A decomposed run
    /// (`crate::parallel`) calls the three itself, with the maxima of all ranks and its own
    /// rebuild between them.
    pub fn step(&mut self) {
        let drift = self.drift();
        if self.list_expired(drift) {
            // The positions are those of the end of the step, and so are the walls.
            self.rebuild((self.step + 1) as f64 * self.settings.dt);
        }
        self.finish_step();
    }

    /// The first half of a step: the shear offset advances, then the first half kick and
    /// the drift of the spheres the engine integrates (all but a rank's ghosts, which are
    /// given their owners' state instead). Returns their largest peculiar displacements,
    /// which the rebuild decision reads.
    pub(crate) fn drift(&mut self) -> Drift {
        let dt = self.settings.dt;
        self.particle_steps += self.particles.len() as u64;
        // The Lees–Edwards offset moves on first: a sphere wrapped through a sheared face
        // must land on the image at the new time, or it jumps by γ̇ L_y Δt in x.
        self.domain.advance(dt);
        let (max_peculiar2, max_peculiar_y) = self.kick_and_drift(dt, self.step as f64 * dt);
        Drift {
            max_peculiar2,
            max_peculiar_y,
        }
    }

    /// Accumulates the streaming and mesh bounds of this step (`drift` as
    /// [`SoftEngine::drift`] returned it, or its maxima over all ranks) and says whether the
    /// neighbour list must be rebuilt before the forces (see [`SoftEngine::needs_rebuild`]).
    pub(crate) fn list_expired(&mut self, drift: Drift) -> bool {
        let dt = self.settings.dt;
        self.streaming_approach += self.domain.shear_rate().abs()
            * dt
            * (0.5 * self.list.range + 2.0 * drift.max_peculiar_y);
        self.mesh_travel += self.mesh_speed * dt;
        self.rebuild_requested || self.needs_rebuild(drift.max_peculiar2)
    }

    /// The second half of a step: forces at the new positions, and the force gather and
    /// second half kick of the spheres the engine integrates (a rank's ghosts keep their
    /// state, which their owners' replaces at the next drift).
    pub(crate) fn finish_step(&mut self) {
        let dt = self.settings.dt;
        self.compute_forces(dt, (self.step + 1) as f64 * dt);
        self.step += 1;
    }

    fn resize_slots(&mut self) {
        self.wall_slots.resize(
            self.particles.len() * self.domain.walls.len(),
            ContactSlot::default(),
        );
        self.mesh_slots
            .resize(self.mesh_candidates.len(), ContactSlot::default());
    }

    /// First half kick and drift, fused into one pass over the spheres, with the peculiar
    /// displacements P advanced by (v − u(x)) Δt at the positions before the drift. Returns
    /// the largest |P|² after the drift and the largest |P_y| before it. Runs over chunks
    /// of [`PARTICLES_PER_TASK`] spheres with a plain loop inside, which the compiler keeps
    /// free of bounds checks and closure calls. Frozen spheres do not kick: a glued one
    /// stays, a carried one moves with its prescribed motion from `t` to `t + dt`. Spheres
    /// outside [`SoftEngine::own`] (a rank's ghosts) are left as they are.
    fn kick_and_drift(&mut self, dt: f64, t: f64) -> (f64, f64) {
        match (self.particles.has_fixed(), self.own.is_some()) {
            (true, false) => self.kick_and_drift_with::<true, false>(dt, t),
            (false, false) => self.kick_and_drift_with::<false, false>(dt, t),
            (true, true) => self.kick_and_drift_with::<true, true>(dt, t),
            (false, true) => self.kick_and_drift_with::<false, true>(dt, t),
        }
    }

    /// [`SoftEngine::kick_and_drift`], with the test for frozen spheres compiled in only
    /// when `FROZEN` (the system has some) and the test for ghosts only when `GHOSTS` (the
    /// engine is a rank's; a test per sphere of an `Option` here costs a quarter of the
    /// pass's instructions).
    fn kick_and_drift_with<const FROZEN: bool, const GHOSTS: bool>(
        &mut self,
        dt: f64,
        t: f64,
    ) -> (f64, f64) {
        let h = 0.5 * dt;
        let wrapping = self.domain.wrapping();
        let (rate, y_c) = (self.domain.shear_rate(), self.domain.centre().y);
        let own = self.own.as_deref().unwrap_or_default();
        let p = &mut self.particles;
        let motions = &p.motions;
        let c = PARTICLES_PER_TASK;
        (
            p.pos.par_chunks_mut(c),
            p.vel.par_chunks_mut(c),
            p.omega.par_chunks_mut(c),
            self.peculiar_displacement.par_chunks_mut(c),
            p.force.par_chunks(c),
            p.torque.par_chunks(c),
            p.mass.par_chunks(c),
            p.inertia.par_chunks(c),
            p.fixed.par_chunks(c),
            p.carried.par_chunks(c),
        )
            .into_par_iter()
            .enumerate()
            .map(
                move |(
                    chunk,
                    (pos, vel, omega, pec, force, torque, mass, inertia, fixed, carried),
                )| {
                    let n = pos.len();
                    let own = if GHOSTS {
                        &own[chunk * c..chunk * c + n]
                    } else {
                        own
                    };
                    let (vel, omega, pec) = (&mut vel[..n], &mut omega[..n], &mut pec[..n]);
                    let (force, torque) = (&force[..n], &torque[..n]);
                    let (mass, inertia, fixed) = (&mass[..n], &inertia[..n], &fixed[..n]);
                    let carried = &carried[..n];
                    let (mut most, mut most_y) = (0.0f64, 0.0f64);
                    for k in 0..n {
                        if GHOSTS && !own[k] {
                            continue;
                        }
                        // The sphere's state in locals, written back once: reading an
                        // element back after storing it in parts stalls the load.
                        let (mut x, mut v, mut pk) = (pos[k], vel[k], pec[k]);
                        let before_y = pk.y.abs();
                        if FROZEN && fixed[k] {
                            // Frozen: glued where it was given, with the velocity and spin
                            // it was given, or carried by its rigid motion.
                            let Some(m) = motion_of(motions, carried[k]).filter(|m| !m.is_rest())
                            else {
                                continue;
                            };
                            let to = m.carry(x, t, dt);
                            pk += to - x - DVec3::new(rate * (x.y - y_c) * dt, 0.0, 0.0);
                            x = to;
                            v = m.velocity_at(to, t + dt);
                            omega[k] = m.angular_velocity;
                        } else {
                            v += force[k] * (h / mass[k]);
                            omega[k] += torque[k] * (h / inertia[k]);
                            // v − u(x) is the same in every Lees–Edwards image, so P needs
                            // no correction when the wrap below moves the sphere to another.
                            pk += (v - DVec3::new(rate * (x.y - y_c), 0.0, 0.0)) * dt;
                            x += v * dt;
                        }
                        // (Comparisons rather than f64::max, which also handles NaN.)
                        if before_y > most_y {
                            most_y = before_y;
                        }
                        wrapping.wrap(&mut x, &mut v);
                        (pos[k], vel[k], pec[k]) = (x, v, pk);
                        let after = pk.length_squared();
                        if after > most {
                            most = after;
                        }
                    }
                    (most, most_y)
                },
            )
            .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)))
    }

    /// Whether the neighbour list could be missing a contact, given the largest |P|² now.
    ///
    /// Take any pair (a, b) and any one of b's images, r = x_b − x_a (Lees–Edwards shift
    /// included), r⁰ its value when the list was built τ = KΔt ago, P_i the peculiar
    /// displacements (P_i advances by (v_i − u(x_i)) Δt each step, u = γ̇ (y − y_c) x̂, with
    /// x_i before the drift) and ΔP = P_b − P_a. The image's x shift grows by γ̇ L_y Δt per
    /// step, exactly the streaming velocity difference across the face, so with r_y^k the
    /// y separation before step k
    ///
    ///   r − r⁰ = ΔP + γ̇ Δt Σ_k r_y^k x̂,   r_y^k = r⁰_y + ΔP_y^k,
    ///
    /// that is r = S r⁰ + E with S the simple shear by g = γ̇ τ (x += g y) and
    /// E = ΔP + γ̇ Δt Σ_k ΔP_y^k x̂, |E| ≤ 2 max|P| + 2 γ̇ Δt Σ_k max_i |P_{i,y}^k|.
    /// The smallest singular value of S is √(1 + g²/4) − g/2 ≥ 1 − g/2 (shear shortens no
    /// vector faster than at γ̇|r|/2, at 45° to the flow), so |r| ≥ (1 − g/2)|r⁰| − |E|.
    /// A pair missing from the list had |r⁰| ≥ R_a + R_b + skin for every image, and so
    /// cannot touch (|r| < R_a + R_b) while
    ///
    ///   2 max|P| + γ̇ τ (2 R_max + skin)/2 + 2 γ̇ Δt Σ_k max_i |P_{i,y}^k| ≤ skin;
    ///
    /// `streaming_approach` accumulates the last two terms. Large x separations do not
    /// escape the bound: streaming moves a pair together only at γ̇|r_y|, and r_y changes
    /// only by ΔP_y. Without shear this is the usual 2 max|displacement| ≤ skin. The
    /// identity is exact in real arithmetic; in floating point the positions and P differ
    /// by round-off, about 10⁻¹² of the box per build.
    ///
    /// Mesh facets are listed within R + skin of a sphere (no shear with meshes): a facet
    /// not listed cannot touch while the sphere has moved less than skin/2 (above) and the
    /// facet less than skin/2, which `mesh_travel` bounds (zero without meshes).
    fn needs_rebuild(&self, max_peculiar2: f64) -> bool {
        2.0 * max_peculiar2.sqrt() + self.streaming_approach > self.settings.skin
            || 2.0 * self.mesh_travel > self.settings.skin
    }

    /// Rebuilds the neighbour list and the mesh candidates, the meshes being where they are
    /// at time `t`.
    fn rebuild(&mut self, t: f64) {
        let own = self.own.as_deref();
        let list = VerletList::build(&self.particles, &self.domain, self.settings.skin, own);
        self.contacts = PairContacts::carried(&list, &self.list, &self.contacts);
        self.list = list;
        let mut candidates =
            MeshCandidates::build(&self.particles, &self.domain, self.settings.skin, t);
        candidates.carry_history(&self.mesh_candidates);
        self.mesh_candidates = candidates;
        self.mesh_travel = 0.0;
        self.peculiar_displacement
            .iter_mut()
            .for_each(|d| *d = DVec3::ZERO);
        self.streaming_approach = 0.0;
        self.rebuilds += 1;
        self.rebuild_requested = false;
    }

    /// Rebuilds the neighbour list after the spheres were edited (`before` the state
    /// before the edit), carrying each surviving pair's and sphere–wall contact's history
    /// by the spheres' ids, and evaluates the forces of the new state without advancing
    /// any history.
    fn rebuild_after_edit(&mut self, before: &Particles) {
        let carried = self.histories_by_id(&before.id, |_| true);
        let meshes = self.mesh_candidates.histories_by_id(&before.id);
        self.relist_by_id(&carried);
        self.mesh_candidates
            .take_histories(&self.particles.id, &meshes);
        self.forces_keeping_histories();
    }

    /// The forces of the present state, evaluated on copies of the histories: an
    /// evaluation without time passing still rounds a history (a spring re-projected onto
    /// its tangent plane), and an edit or a measurement must leave every history exactly
    /// as it was.
    fn forces_keeping_histories(&mut self) {
        let (pairs, walls) = (self.contacts.clone(), self.wall_history.clone());
        let meshes = self.mesh_candidates.history.clone();
        self.compute_forces(0.0, self.time());
        self.contacts.keep_histories_of(&pairs);
        self.wall_history = walls;
        self.mesh_candidates.history = meshes;
    }

    /// Evaluates the contact forces of the present state for the measurements that read
    /// them contact by contact ([`SoftEngine::contact_terms`]), leaving every history and
    /// every sphere's state as it was: for an engine whose list was built afresh
    /// ([`SoftEngine::resumed`], a decomposed run gathered for its outputs), whose contacts
    /// hold no forces until its next step. A step evaluates the forces with the half-step
    /// velocities, so these are taken back from the step's end by the half kick the step
    /// ended with, v − (Δt/2) F/m and ω − (Δt/2) T/I: the damping and friction forces are
    /// the step's to round-off.
    pub(crate) fn evaluate_contacts(&mut self) {
        let p = &mut self.particles;
        let saved = (
            p.vel.clone(),
            p.omega.clone(),
            p.force.clone(),
            p.torque.clone(),
        );
        let half = 0.5 * self.settings.dt;
        for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
            p.vel[i] -= half * p.force[i] / p.mass[i];
            p.omega[i] -= half * p.torque[i] / p.inertia[i];
        }
        self.forces_keeping_histories();
        let p = &mut self.particles;
        (p.vel, p.omega, p.force, p.torque) = saved;
    }

    /// The non-empty histories of the listed pairs and sphere–wall contacts, keyed by the
    /// ids `id` of the spheres (indexed as the list is), of the contacts that involve a
    /// sphere for which `trusted(index)` holds.
    pub(crate) fn histories_by_id(
        &self,
        id: &[u64],
        trusted: impl Fn(usize) -> bool,
    ) -> HistoriesById {
        let nw = self.domain.walls.len();
        let mut carried = HistoriesById::default();
        for (k, c) in self.contacts.iter() {
            let (a, b) = (self.list.first[k] as usize, self.list.second[k] as usize);
            if c.history != ContactHistory::default() && (trusted(a) || trusted(b)) {
                carried.pairs.insert((id[a], id[b]), c.history);
            }
        }
        for (k, h) in self.wall_history.iter().enumerate() {
            if *h != ContactHistory::default() && trusted(k / nw) {
                carried.walls.insert((id[k / nw], k % nw), *h);
            }
        }
        carried
    }

    /// Replaces the spheres by `particles` in the middle of a step (after
    /// [`SoftEngine::list_expired`], before [`SoftEngine::finish_step`]) and rebuilds the
    /// list as [`SoftEngine::step`]'s rebuild does, the histories taken from `carried` by
    /// id: a decomposed run's rebuild, whose spheres change with migration and ghosts; the
    /// engine integrates, and lists the pairs of, only the spheres marked in `own` (see
    /// [`SoftEngine::own`]).
    pub(crate) fn replace_spheres(
        &mut self,
        particles: Particles,
        carried: &HistoriesById,
        own: Vec<bool>,
    ) {
        self.particles = particles;
        self.own = Some(own);
        self.relist_by_id(carried);
    }

    /// Rebuilds the neighbour list and the mesh candidates of the current spheres, their
    /// pair and wall histories taken from `carried` by id (the mesh histories start empty),
    /// and resets what a rebuild resets.
    fn relist_by_id(&mut self, carried: &HistoriesById) {
        let own = self.own.as_deref();
        self.list = VerletList::build(&self.particles, &self.domain, self.settings.skin, own);
        self.mesh_candidates = MeshCandidates::build(
            &self.particles,
            &self.domain,
            self.settings.skin,
            self.time(),
        );
        self.carry_histories(carried);
    }

    /// Takes the pair and wall histories of the listed contacts from `carried` by id (the
    /// mesh histories start empty), and resets what a rebuild resets.
    fn carry_histories(&mut self, carried: &HistoriesById) {
        let nw = self.domain.walls.len();
        let id = &self.particles.id;
        self.mesh_travel = 0.0;
        let list = &self.list;
        self.contacts = PairContacts::from_histories(list.len(), |k| {
            let (a, b) = (list.first[k] as usize, list.second[k] as usize);
            carried.pairs.get(&(id[a], id[b])).copied()
        });
        self.wall_history = (0..id.len() * nw)
            .map(|k| {
                carried
                    .walls
                    .get(&(id[k / nw], k % nw))
                    .copied()
                    .unwrap_or_default()
            })
            .collect();
        self.wall_slots.clear();
        self.mesh_slots.clear();
        self.peculiar_displacement = vec![DVec3::ZERO; id.len()];
        self.streaming_approach = 0.0;
        self.rebuilds += 1;
        self.rebuild_requested = false;
    }

    /// Evaluates all contact forces at time `t` (where the moving walls are); `dt` is the
    /// step over which histories advance, and the second half kick (by dt/2) is applied as
    /// the forces are gathered.
    fn compute_forces(&mut self, dt: f64, t: f64) {
        self.resize_slots();
        let p = &self.particles;
        forces::pair_forces(
            p,
            &self.domain,
            &self.laws,
            &self.list,
            dt,
            &mut self.contacts,
            &mut self.touched,
        );
        forces::wall_forces(
            p,
            &self.domain,
            &self.laws,
            dt,
            t,
            &mut self.wall_history,
            &mut self.wall_slots,
        );
        mesh_forces(
            p,
            &self.domain,
            &self.laws,
            dt,
            t,
            &mut self.mesh_candidates,
            &mut self.mesh_slots,
        );
        forces::gather_and_kick(
            &mut self.particles,
            &self.domain,
            PairSlots {
                list: &self.list,
                contacts: &self.contacts,
                touched: &self.touched,
            },
            SurfaceSlots {
                walls: &self.wall_slots,
                meshes: &self.mesh_candidates,
                mesh_slots: &self.mesh_slots,
            },
            0.5 * dt,
            self.own.as_deref(),
        );
    }

    /// Number of sphere–sphere pairs now touching (those [`SoftEngine::pair_contacts`]
    /// lists), counted without collecting them.
    pub fn touching_pair_count(&self) -> usize {
        self.touching_pairs().count()
    }

    /// The sphere–sphere pairs now touching, (first, second) in neighbour-list order.
    pub fn touching_pairs(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.pair_contacts_with_slot().map(|(c, _)| (c.a, c.b))
    }

    /// Sphere–sphere contacts now touching, in canonical order.
    pub fn pair_contacts(&self) -> Vec<PairContact> {
        self.pair_contacts_with_slot().map(|(c, _)| c).collect()
    }

    /// The touching pairs of the last force pass (which every step and every edit ends
    /// with) that touch now, in list order, with their list numbers.
    fn pair_contacts_with_slot(&self) -> impl Iterator<Item = (PairContact, usize)> + '_ {
        let images = self.domain.images();
        self.contacts.iter().filter_map(move |(k, c)| {
            let (a, b) = (self.list.first[k] as usize, self.list.second[k] as usize);
            let (kin, _, _) = forces::pair_kinematics::<true>(&self.particles, &images, a, b, 0.0)?;
            let contact = PairContact {
                a,
                b,
                delta: self
                    .domain
                    .separation(self.particles.pos[a], self.particles.pos[b])
                    .delta,
                overlap: kin.overlap,
                force: c.slot.force,
                history: c.history,
            };
            Some((contact, k))
        })
    }

    /// Branch vector r_ab and force F_b←a on b of every contact carrying a force, for the
    /// contact sum of eq. 25.6 (docs/conventions.md §3) without collecting them: the
    /// [`ContactTerm`]s of [`SoftEngine::contact_terms`] without their spheres.
    pub fn branch_forces(&self) -> impl Iterator<Item = (DVec3, DVec3)> + '_ {
        self.contact_terms().map(|t| (t.branch, t.force))
    }

    /// Every contact carrying a force now, as its term r_ab ⊗ F_b←a of the contact sum of
    /// eq. 25.6 and the spheres that bear it: sphere pairs first, in neighbour-list order,
    /// with r_ab = x_b − x_a (nearest image); then sphere–wall contacts, sphere by sphere
    /// and wall by wall in `Domain::walls` order; then mesh contacts. A wall or mesh is
    /// partner a, at the contact point on its surface, so r_ab runs from there to the
    /// sphere's centre along the wall normal and F_b←a is the force on the sphere.
    pub fn contact_terms(&self) -> impl Iterator<Item = ContactTerm> + '_ {
        let images = self.domain.images();
        let pos = &self.particles.pos;
        let pairs = self
            .contacts
            .iter()
            .filter(|(_, c)| c.slot.force != DVec3::ZERO)
            .map(move |(k, c)| {
                let (a, b) = (self.list.first[k] as usize, self.list.second[k] as usize);
                ContactTerm {
                    bearers: Bearers::Pair(a, b),
                    branch: images.separation(pos[a], pos[b]).delta,
                    force: c.slot.force,
                }
            });
        let nw = self.domain.walls.len();
        let (radius, time) = (&self.particles.radius, self.time());
        let walls = self
            .wall_slots
            .iter()
            .enumerate()
            .filter(|(_, s)| s.force != DVec3::ZERO)
            .map(move |(k, s)| {
                let a = k / nw;
                let c = self.domain.walls[k % nw].contact_at(pos[a], radius[a], time);
                // The slot holds the force on the wall; the sphere feels the opposite.
                ContactTerm {
                    bearers: Bearers::Sphere(a),
                    branch: -c.distance * c.normal,
                    force: -s.force,
                }
            });
        let meshes = self.touching_mesh_candidates().map(move |(a, k, force)| {
            let c = self
                .mesh_candidates
                .contact(&self.domain, &self.particles, a, k, time);
            ContactTerm {
                bearers: Bearers::Sphere(a),
                branch: -c.distance * c.normal,
                force: -force,
            }
        });
        pairs.chain(walls).chain(meshes)
    }

    /// The mesh contacts carrying a force now: sphere, candidate, contact geometry and
    /// the force on the mesh.
    fn touching_mesh_candidates(&self) -> impl Iterator<Item = (usize, usize, DVec3)> + '_ {
        let c = &self.mesh_candidates;
        (0..c.row.len().saturating_sub(1)).flat_map(move |a| {
            c.row_of(a).filter_map(move |k| {
                let force = self.mesh_slots.get(k).map_or(DVec3::ZERO, |s| s.force);
                (force != DVec3::ZERO).then_some((a, k, force))
            })
        })
    }

    /// Total force exerted by the spheres on each wall (in `Domain::walls` order).
    pub fn wall_forces(&self) -> Vec<DVec3> {
        let nw = self.domain.walls.len();
        let mut totals = vec![DVec3::ZERO; nw];
        for (k, s) in self.wall_slots.iter().enumerate() {
            totals[k % nw] += s.force;
        }
        totals
    }

    /// Force and torque the spheres exert on each wall now (in `Domain::walls` order, then
    /// `Domain::meshes`): Σ F
    /// and Σ (p − a) × F over its contacts, F the contact's force on the wall, p the contact
    /// point on the surface, a the wall's pivot at the current time. The couples of
    /// rolling-resistance laws are not included.
    pub fn wall_loads(&self) -> Vec<WallLoad> {
        self.wall_loads_of(|_| true)
    }

    /// [`SoftEngine::wall_loads`] of the contacts of the spheres `counted` (a rank of a
    /// decomposed run counts those it owns).
    pub(crate) fn wall_loads_of(&self, counted: impl Fn(usize) -> bool) -> Vec<WallLoad> {
        let nw = self.domain.walls.len();
        let mut loads = vec![WallLoad::default(); nw];
        let (p, t) = (&self.particles, self.time());
        for (k, s) in self.wall_slots.iter().enumerate() {
            let (a, w) = (k / nw, k % nw);
            if s.force == DVec3::ZERO || !counted(a) {
                continue;
            }
            let wall = &self.domain.walls[w];
            let contact = wall.contact_at(p.pos[a], p.radius[a], t);
            let arm = contact.point(p.pos[a]) - wall.motion().pivot_at(t);
            loads[w].force += s.force;
            loads[w].torque += arm.cross(s.force);
        }
        let mut mesh_loads = vec![WallLoad::default(); self.domain.meshes.len()];
        for (a, k, force) in self
            .touching_mesh_candidates()
            .filter(|&(a, ..)| counted(a))
        {
            let m = self.mesh_candidates.mesh[k] as usize;
            let contact = self.mesh_candidates.contact(&self.domain, p, a, k, t);
            let arm = contact.point(p.pos[a]) - self.domain.meshes[m].motion().pivot_at(t);
            mesh_loads[m].force += force;
            mesh_loads[m].torque += arm.cross(force);
        }
        loads.extend(mesh_loads);
        loads
    }

    /// Number of touching sphere–sphere and sphere–wall contacts.
    pub fn contact_count(&self) -> usize {
        let pairs = self.contacts.iter().map(|(_, c)| &c.slot);
        pairs
            .chain(self.wall_slots.iter())
            .chain(self.mesh_slots.iter())
            .filter(|s| s.force != DVec3::ZERO)
            .count()
    }

    /// Elastic energy stored in the contacts of the spheres `counted` (a pair by its first
    /// sphere; a rank of a decomposed run counts those it owns), and the largest overlap
    /// relative to the smaller diameter of its pair.
    pub(crate) fn contact_energy_and_overlap(&self, counted: impl Fn(usize) -> bool) -> (f64, f64) {
        let p = &self.particles;
        let images = self.domain.images();
        // Only the touching pairs of the last pass, in list order: the pairs apart add
        // nothing, and a vector over all listed pairs would be 16 bytes each.
        let per_pair = self.contacts.iter().filter_map(|(k, c)| {
            let (a, b) = (self.list.first[k] as usize, self.list.second[k] as usize);
            if !counted(a) {
                return None;
            }
            let (kin, _, _) = forces::pair_kinematics::<true>(p, &images, a, b, 0.0)?;
            let law = self.laws.get(p.material[a], p.material[b]);
            Some((
                law.elastic_energy(&kin, &c.history),
                kin.overlap / (2.0 * p.radius[a].min(p.radius[b])),
            ))
        });
        let nw = self.domain.walls.len();
        let per_wall = (0..p.len() * nw).filter_map(|k| {
            let (a, w) = (k / nw, k % nw);
            if !counted(a) {
                return None;
            }
            let (kin, _) = forces::wall_kinematics(p, &self.domain, a, w, 0.0, self.time())?;
            let law = self
                .laws
                .get(p.material[a], self.domain.walls[w].material());
            Some((
                law.elastic_energy(&kin, &self.wall_history[k]),
                kin.overlap / (2.0 * p.radius[a]),
            ))
        });
        let t = self.time();
        let per_mesh = self.touching_mesh_candidates().filter_map(|(a, k, _)| {
            if !counted(a) {
                return None;
            }
            let c = self.mesh_candidates.contact(&self.domain, p, a, k, t);
            let (kin, _) = forces::surface_kinematics(p, a, &c, 0.0)?;
            let m = self.mesh_candidates.mesh[k] as usize;
            let law = self.laws.get(p.material[a], self.domain.meshes[m].material);
            Some((
                law.elastic_energy(&kin, &self.mesh_candidates.history[k]),
                kin.overlap / (2.0 * p.radius[a]),
            ))
        });
        per_pair
            .chain(per_wall)
            .chain(per_mesh)
            .fold((0.0, 0.0), |(e, m), (de, o)| (e + de, m.max(o)))
    }
}

impl Engine for SoftEngine {
    fn name(&self) -> &'static str {
        "soft"
    }

    fn time(&self) -> f64 {
        self.step as f64 * self.settings.dt
    }

    fn particles(&self) -> &Particles {
        &self.particles
    }

    fn domain(&self) -> &Domain {
        &self.domain
    }

    fn advance_to(&mut self, t: f64) {
        let target = (t / self.settings.dt).round() as u64;
        while self.step < target {
            self.step();
        }
    }

    fn advance_steps(&mut self, count: u64, t_max: f64) {
        let last = ((t_max / self.settings.dt).round() as u64).min(self.step + count);
        while self.step < last {
            self.step();
        }
    }

    fn step_count(&self) -> u64 {
        self.step
    }

    fn work(&self) -> Work {
        Work {
            amount: self.particle_steps as f64,
            unit: "particle-steps",
        }
    }

    fn progress_interval(&self, _end: f64) -> f64 {
        SoftEngine::progress_interval_of(self.particles.len(), self.settings.dt)
    }

    fn contact_virial(&mut self) -> ContactVirial {
        ContactVirial::Instant {
            sum: contact_sum(self.branch_forces()),
            touching_pairs: self.touching_pair_count(),
        }
    }

    fn wall_loads(&self) -> Vec<WallLoad> {
        SoftEngine::wall_loads(self)
    }

    fn report(&self) -> EngineReport {
        EngineReport::Soft {
            steps: self.step,
            timestep: self.settings.dt,
            neighbour_rebuilds: self.rebuilds,
        }
    }

    fn edit_particles(
        &mut self,
        edit: &mut dyn FnMut(&mut Particles),
    ) -> Result<(), InvalidParameter> {
        let before = self.particles.clone();
        edit(&mut self.particles);
        if let Err(e) = check_spheres(
            &self.particles,
            &self.domain,
            &self.laws,
            self.settings.skin,
        ) {
            self.particles = before;
            return Err(e);
        }
        self.rebuild_after_edit(&before);
        Ok(())
    }

    fn set_gravity(&mut self, gravity: DVec3) -> Result<(), InvalidParameter> {
        // The forces of this instant carry m g: re-evaluated as an edit does, histories
        // untouched.
        self.domain.gravity = gravity;
        let now = self.particles.clone();
        self.rebuild_after_edit(&now);
        Ok(())
    }

    fn time_reached_by(&self, t: f64) -> f64 {
        (t / self.settings.dt).round() * self.settings.dt
    }

    /// The spheres as [`SoftEngine::new`] checks them, the neighbour list
    /// ([`VerletList::validate`]) and mesh candidates for these spheres, touching pairs
    /// among the listed ones ([`PairContacts::place_restored`]), one history per
    /// sphere–wall pair and per mesh candidate, no more force slots than contacts, and
    /// every history, displacement, force and rebuild bound finite.
    fn validate_restored(&mut self) -> Result<(), String> {
        let (p, s) = (&self.particles, self.settings);
        let (n, nw) = (p.len(), self.domain.walls.len());
        if !(s.dt.is_finite() && s.dt > 0.0 && s.skin.is_finite() && s.skin >= 0.0) {
            return Err(format!(
                "time step {} and skin {}: must be finite, Δt > 0 and skin ≥ 0",
                s.dt, s.skin
            ));
        }
        check_spheres(p, &self.domain, &self.laws, s.skin).map_err(|e| e.to_string())?;
        self.list.validate(n, 2.0 * p.max_radius() + s.skin)?;
        self.mesh_candidates.validate(n, &self.domain.meshes)?;
        let lengths = [
            ("wall histories", self.wall_history.len(), n * nw),
            (
                "peculiar displacements",
                self.peculiar_displacement.len(),
                n,
            ),
        ];
        if let Some((what, len, want)) = lengths.iter().find(|(_, len, want)| len != want) {
            return Err(format!("{len} {what} where the state needs {want}"));
        }
        self.contacts.place_restored(self.list.len())?;
        self.wall_slots.place_restored(n * nw, "wall")?;
        self.mesh_slots
            .place_restored(self.mesh_candidates.len(), "mesh")?;
        if let Some(k) = self.wall_history.iter().position(|h| !h.is_finite()) {
            return Err(format!(
                "the history of sphere {} at wall {} is not finite",
                k / nw,
                k % nw
            ));
        }
        if let Some(i) = self
            .peculiar_displacement
            .iter()
            .position(|d| !d.is_finite())
        {
            return Err(format!(
                "the displacement of sphere {i} since the last rebuild is not finite"
            ));
        }
        let forces = self.wall_slots.iter().chain(self.mesh_slots.iter());
        if forces.into_iter().any(|slot| !slot.force.is_finite()) {
            return Err("a stored contact force is not finite".into());
        }
        let mesh_speed = self
            .domain
            .meshes
            .iter()
            .map(|m| m.fastest_point_speed())
            .fold(0.0, f64::max);
        let bounds = [self.streaming_approach, self.mesh_travel];
        if !bounds.iter().all(|b| b.is_finite() && *b >= 0.0)
            || mesh_speed.to_bits() != self.mesh_speed.to_bits()
        {
            return Err(format!(
                "rebuild bounds {bounds:?} and mesh speed {} (the meshes give {mesh_speed}): \
                 must be finite and ≥ 0",
                self.mesh_speed
            ));
        }
        Ok(())
    }

    fn thermo(&self) -> Vec<(&'static str, f64)> {
        let (elastic, max_overlap) = self.contact_energy_and_overlap(|_| true);
        vec![
            ("step", self.step as f64),
            ("elastic_energy", elastic),
            ("contacts", self.contact_count() as f64),
            ("max_overlap_ratio", max_overlap),
        ]
    }
}

/// The checks of [`SoftEngine::new`] on the spheres (also after every edit).
fn check_spheres(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    skin: f64,
) -> Result<(), InvalidParameter> {
    if !p.is_consistent() {
        return Err(InvalidParameter::new(
            "particles",
            format!("{} positions", p.len()),
            "every per-sphere array needs one entry per sphere, every carried set a motion, \
             and ids must be unique",
        ));
    }
    let bad = |i: usize, what: &str, value: String, allowed: &str| {
        Err(InvalidParameter::new(
            format!("particles[{i}].{what}"),
            value,
            allowed,
        ))
    };
    for i in 0..p.len() {
        if !(p.radius[i].is_finite() && p.radius[i] > 0.0) {
            return bad(
                i,
                "radius",
                p.radius[i].to_string(),
                "must be finite and > 0",
            );
        }
        if !(p.mass[i].is_finite() && p.mass[i] > 0.0) {
            return bad(i, "mass", p.mass[i].to_string(), "must be finite and > 0");
        }
        if usize::from(p.material[i]) >= laws.materials() {
            return bad(
                i,
                "material",
                p.material[i].to_string(),
                &format!(
                    "must index the {} materials of the law table",
                    laws.materials()
                ),
            );
        }
    }
    let wall_materials = domain.walls.iter().map(|w| w.material());
    let mesh_materials = domain.meshes.iter().map(|m| m.material);
    if let Some(material) = wall_materials
        .chain(mesh_materials)
        .find(|&m| usize::from(m) >= laws.materials())
    {
        return Err(InvalidParameter::new(
            "domain.wall_material",
            material,
            format!(
                "must index the {} materials of the law table",
                laws.materials()
            ),
        ));
    }
    let range = 2.0 * p.max_radius() + skin;
    let l = domain.lengths();
    for axis in 0..3 {
        if domain.periodic[axis] && l[axis] < PERIODIC_CELLS * range {
            return Err(InvalidParameter::new(
                "domain.hi",
                format!("{:?}", domain.hi.to_array()),
                format!(
                    "the periodic length along {} is {}; it must be ≥ {PERIODIC_CELLS} × the interaction range (largest diameter + skin) {range}",
                    ["x", "y", "z"][axis],
                    l[axis],
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
#[path = "engine_restore_tests.rs"]
mod restore_tests;
