//! Contact forces, computed without atomics and independent of the thread count.
//!
//! Pass 1 runs over pairs (and over sphere–wall contacts) and writes each contact's force
//! and torques into its own slot. Pass 2 runs over spheres and gathers the slots of the
//! contacts it takes part in, in a fixed order. No sum ever depends on how work was split.
//!
//! Lever arms: the force of a contact acts at one point on the line of centres, at
//! l_a = R_a d/(R_a + R_b) from a and l_b = R_b d/(R_a + R_b) from b (d the distance), so the
//! torques of the pair cancel the moment of the pair of forces exactly and total angular
//! momentum is conserved. The same arms give the surface velocities:
//! v_rel = v_b − v_a − (l_a ω_a + l_b ω_b) × n̂.
//!
//! A law that exerts a couple (rolling or twisting resistance,
//! [`crate::contact::ContactForce::torque`]) adds it to b's torque and takes it from a's,
//! which conserves angular momentum too; laws without one leave the lever-arm torques
//! untouched, bit for bit.

use super::mesh_contacts::MeshCandidates;
use super::pair_contacts::{PairContacts, BLOCK};
use super::verlet::VerletList;
use super::PARTICLES_PER_TASK;
use crate::boundary::WallContact;
use crate::contact::{ContactHistory, ContactKinematics, PairTable};
use crate::domain::Images;
use crate::{Domain, Particles};
use glam::DVec3;
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// What one contact contributes: force on its second partner and the torques on both.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactSlot {
    /// Force on b (a receives −force). Zero when the pair is not touching.
    pub force: DVec3,
    /// Torque on a.
    pub torque_a: DVec3,
    /// Torque on b (walls: unused).
    pub torque_b: DVec3,
}

/// The spheres that have a touching pair at this evaluation: marked by the pair pass, read
/// by the force gather, which skips the listed pairs of every other sphere (most spheres
/// in a gas: gas-32k has 0.18 touching pairs per sphere and 3 listed, which the gather
/// visits from both ends). A flag per sphere,
/// only ever set (a plain store, atomic so that tasks may set the same flag), so the marks
/// are the same whichever task sets them first. Not part of an engine's state: every
/// gather follows the pair pass that marks.
#[derive(Debug, Default)]
pub(crate) struct TouchedSpheres {
    flags: Vec<AtomicBool>,
}

impl Clone for TouchedSpheres {
    /// An empty set: the next pair pass marks it afresh.
    fn clone(&self) -> Self {
        TouchedSpheres::default()
    }
}

impl TouchedSpheres {
    /// Unmarks every sphere of `n`.
    fn clear(&mut self, n: usize) {
        self.flags.resize_with(n, AtomicBool::default);
        self.flags.iter_mut().for_each(|f| *f.get_mut() = false);
    }

    fn mark(&self, i: usize) {
        self.flags[i].store(true, Ordering::Relaxed);
    }

    fn has(&self, i: usize) -> bool {
        self.flags[i].load(Ordering::Relaxed)
    }
}

/// Geometry and kinematics of a pair (a, b) at the current state, or `None` when apart
/// (or both frozen). `FROZEN` false promises that neither sphere is frozen, and leaves the
/// test out.
#[inline(always)]
pub fn pair_kinematics<const FROZEN: bool>(
    p: &Particles,
    images: &Images,
    a: usize,
    b: usize,
    dt: f64,
) -> Option<(ContactKinematics, f64, f64)> {
    let sep = images.separation(p.pos[a], p.pos[b]);
    let (ra, rb) = (p.radius[a], p.radius[b]);
    let d2 = sep.delta.length_squared();
    let sum = ra + rb;
    if d2 >= sum * sum {
        return None;
    }
    let d = d2.sqrt();
    let n = sep.delta / d;
    let (la, lb) = (ra * d / sum, rb * d / sum);
    let v_rel =
        p.vel[b] + sep.image_velocity - p.vel[a] - (la * p.omega[a] + lb * p.omega[b]).cross(n);
    let vn = v_rel.dot(n);
    let mass = reduced_mass::<FROZEN>(p, a, b)?;
    Some((
        ContactKinematics {
            overlap: sum - d,
            overlap_rate: -vn,
            normal: n,
            slip_velocity: v_rel - vn * n,
            relative_spin: p.omega[b] - p.omega[a],
            radius: ra * rb / sum,
            mass,
            dt,
        },
        la,
        lb,
    ))
}

/// Reduced mass m* = m_a m_b/(m_a + m_b) of a touching pair; a frozen sphere has infinite
/// mass, so against it m* is the free partner's mass (as against a wall,
/// docs/conventions.md §1). Two frozen spheres exert no force on each other: `None`.
#[inline(always)]
fn reduced_mass<const FROZEN: bool>(p: &Particles, a: usize, b: usize) -> Option<f64> {
    let (ma, mb) = (p.mass[a], p.mass[b]);
    if !FROZEN {
        return Some(ma * mb / (ma + mb));
    }
    match (p.fixed[a], p.fixed[b]) {
        (false, false) => Some(ma * mb / (ma + mb)),
        (true, false) => Some(mb),
        (false, true) => Some(ma),
        (true, true) => None,
    }
}

/// Pass 1 over pairs: the contact of every touching pair gets its force and torques, and
/// its history advances; a pair that separates loses its contact (and so its history).
/// Most listed pairs are apart and stay so, and for them the pass writes nothing. The
/// spheres of the touching pairs are marked in `touched`.
pub(crate) fn pair_forces(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    list: &VerletList,
    dt: f64,
    contacts: &mut PairContacts,
    touched: &mut TouchedSpheres,
) {
    touched.clear(p.len());
    if p.has_fixed() {
        pair_forces_with::<true>(p, domain, laws, list, dt, contacts, touched);
    } else {
        pair_forces_with::<false>(p, domain, laws, list, dt, contacts, touched);
    }
}

/// [`pair_forces`], with the frozen-sphere tests compiled in only when `FROZEN`.
fn pair_forces_with<const FROZEN: bool>(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    list: &VerletList,
    dt: f64,
    contacts: &mut PairContacts,
    touched: &TouchedSpheres,
) {
    contacts.for_each_block(|block, contacts| {
        // Per task, so that the box periods stay in registers through the loop.
        let images = domain.images();
        let base = block * BLOCK;
        let end = (base + BLOCK).min(list.len());
        let pairs = list.first[base..end].iter().zip(&list.second[base..end]);
        for (pair, (&a, &b)) in pairs.enumerate() {
            let (a, b) = (a as usize, b as usize);
            match pair_kinematics::<FROZEN>(p, &images, a, b, dt) {
                None => contacts.apart(pair),
                Some((kin, la, lb)) => {
                    touched.mark(a);
                    touched.mark(b);
                    let law = laws.get(p.material[a], p.material[b]);
                    let contact = contacts.touching(pair);
                    let f = law.force(&kin, &mut contact.history);
                    let total = f.total(kin.normal);
                    let c = kin.normal.cross(total);
                    let slot = &mut contact.slot;
                    *slot = ContactSlot {
                        force: total,
                        torque_a: -la * c,
                        torque_b: -lb * c,
                    };
                    if let Some(couple) = f.torque {
                        slot.torque_a -= couple;
                        slot.torque_b += couple;
                    }
                }
            }
        }
    });
}

/// Kinematics of sphere `a` against wall `w` at time `t` (the wall is partner b: infinite
/// mass and radius, moving with its surface velocity, see [`crate::boundary`]; a wall whose
/// surface moves off itself is where its motion has carried it by `t`), with the lever arm
/// from the centre, or `None` when apart or when the sphere is frozen (a frozen sphere and a
/// wall, both of infinite mass, exert no force on each other).
#[inline]
pub fn wall_kinematics(
    p: &Particles,
    domain: &Domain,
    a: usize,
    w: usize,
    dt: f64,
    t: f64,
) -> Option<(ContactKinematics, f64)> {
    let c = domain.walls[w].contact_at(p.pos[a], p.radius[a], t);
    surface_kinematics(p, a, &c, dt)
}

/// Kinematics of sphere `a` against a wall surface whose contact geometry is `c` (see
/// [`wall_kinematics`]; meshes use it for each facet), with the lever arm from the centre.
#[inline]
pub(crate) fn surface_kinematics(
    p: &Particles,
    a: usize,
    c: &WallContact,
    dt: f64,
) -> Option<(ContactKinematics, f64)> {
    let (gap, overlap) = (c.distance, c.overlap);
    if overlap <= 0.0 || p.fixed[a] {
        return None;
    }
    let n = c.normal;
    let v_rel = -(p.vel[a] - c.velocity) - (gap * p.omega[a]).cross(n);
    let vn = v_rel.dot(n);
    Some((
        ContactKinematics {
            overlap,
            overlap_rate: -vn,
            normal: n,
            slip_velocity: v_rel - vn * n,
            relative_spin: -p.omega[a],
            radius: p.radius[a],
            mass: p.mass[a],
            dt,
        },
        gap,
    ))
}

/// Pass 1 over sphere–wall contacts at time `t`: slot `a * walls + w` for sphere a and
/// wall w.
pub fn wall_forces(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    dt: f64,
    t: f64,
    history: &mut [ContactHistory],
    slots: &mut [ContactSlot],
) {
    let nw = domain.walls.len();
    if nw == 0 {
        return;
    }
    slots
        .par_chunks_mut(nw)
        .zip(history.par_chunks_mut(nw))
        .enumerate()
        .with_min_len(PARTICLES_PER_TASK)
        .for_each(|(a, (slots, history))| {
            for (w, (slot, hist)) in slots.iter_mut().zip(history.iter_mut()).enumerate() {
                match wall_kinematics(p, domain, a, w, dt, t) {
                    None => {
                        *hist = ContactHistory::default();
                        *slot = ContactSlot::default();
                    }
                    Some((kin, lever)) => {
                        let law = laws.get(p.material[a], domain.walls[w].material());
                        let f = law.force(&kin, hist);
                        let total = f.total(kin.normal);
                        *slot = ContactSlot {
                            force: total,
                            torque_a: -lever * kin.normal.cross(total),
                            torque_b: DVec3::ZERO,
                        };
                        if let Some(couple) = f.torque {
                            slot.torque_a -= couple;
                        }
                    }
                }
            }
        });
}

/// The listed pairs, their touching contacts and the spheres of those, for
/// [`gather_and_kick`].
pub(crate) struct PairSlots<'a> {
    /// The neighbour list (its rows and reverse index).
    pub list: &'a VerletList,
    /// The touching pairs' slots.
    pub contacts: &'a PairContacts,
    /// The spheres with a touching pair.
    pub touched: &'a TouchedSpheres,
}

/// The slots of the sphere–wall contacts (`a * walls + w`) and of the sphere–mesh
/// candidates (in [`MeshCandidates`] order), for [`gather_and_kick`].
pub(crate) struct SurfaceSlots<'a> {
    /// One per (sphere, wall).
    pub walls: &'a [ContactSlot],
    /// The mesh candidates, whose `row` says which slots are whose.
    pub meshes: &'a MeshCandidates,
    /// One per mesh candidate.
    pub mesh_slots: &'a [ContactSlot],
}

/// Pass 2: total force (contacts plus gravity) and torque on every sphere, gathered from
/// the slots in a fixed order (pairs, walls, meshes), followed by the half kick
/// v += F h/m, ω += τ h/I (h = Δt/2, 0 when the forces are only being evaluated) in the
/// same pass. Only the touching pairs' contacts are read (most listed pairs are apart),
/// and only the listed pairs of the spheres the pair pass marked in `touched`.
/// Runs over chunks of [`PARTICLES_PER_TASK`] spheres with a plain loop inside. Frozen
/// spheres get their force and torque but no kick; spheres outside `own` (a rank's ghosts,
/// whose owners gather their forces) neither.
pub(crate) fn gather_and_kick(
    p: &mut Particles,
    domain: &Domain,
    pairs: PairSlots,
    surfaces: SurfaceSlots,
    h: f64,
    own: Option<&[bool]>,
) {
    let with_surfaces = !domain.walls.is_empty() || !surfaces.meshes.row.is_empty();
    match (p.has_fixed(), with_surfaces) {
        (false, false) => gather_and_kick_with::<false, false>(p, domain, pairs, surfaces, h, own),
        (false, true) => gather_and_kick_with::<false, true>(p, domain, pairs, surfaces, h, own),
        (true, false) => gather_and_kick_with::<true, false>(p, domain, pairs, surfaces, h, own),
        (true, true) => gather_and_kick_with::<true, true>(p, domain, pairs, surfaces, h, own),
    }
}

/// [`gather_and_kick`], with the frozen-sphere test compiled in only when `FROZEN` and the
/// wall and mesh slots read only when `SURFACES` (the system has walls or meshes): a
/// periodic gas runs a loop with neither.
fn gather_and_kick_with<const FROZEN: bool, const SURFACES: bool>(
    p: &mut Particles,
    domain: &Domain,
    pairs: PairSlots,
    surfaces: SurfaceSlots,
    h: f64,
    own: Option<&[bool]>,
) {
    let PairSlots {
        list,
        contacts,
        touched,
    } = pairs;
    let nw = domain.walls.len();
    let wall_slots = surfaces.walls;
    let mesh_rows = &surfaces.meshes.row;
    let g = domain.gravity;
    let c = PARTICLES_PER_TASK;
    (
        p.force.par_chunks_mut(c),
        p.torque.par_chunks_mut(c),
        p.vel.par_chunks_mut(c),
        p.omega.par_chunks_mut(c),
        p.mass.par_chunks(c),
        p.inertia.par_chunks(c),
        p.fixed.par_chunks(c),
    )
        .into_par_iter()
        .enumerate()
        .for_each(
            |(chunk, (force, torque, vel, omega, mass, inertia, fixed))| {
                let (base, n) = (chunk * c, force.len());
                let (torque, vel, omega) = (&mut torque[..n], &mut vel[..n], &mut omega[..n]);
                let (mass, inertia, fixed) = (&mass[..n], &inertia[..n], &fixed[..n]);
                let rows = list.row[base..=base + n].windows(2);
                let reverse = list.rev_row[base..=base + n].windows(2);
                let own = own.map(|o| &o[base..base + n]);
                for (k, (row, rev)) in rows.zip(reverse).enumerate() {
                    if own.is_some_and(|o| !o[k]) {
                        continue;
                    }
                    let mut fi = mass[k] * g;
                    let mut ti = DVec3::ZERO;
                    if touched.has(base + k) {
                        for k in row[0] as usize..row[1] as usize {
                            if let Some(s) = contacts.slot(k) {
                                fi -= s.force;
                                ti += s.torque_a;
                            }
                        }
                        for &j in &list.rev_pair[rev[0] as usize..rev[1] as usize] {
                            if let Some(s) = contacts.slot(j as usize) {
                                fi += s.force;
                                ti += s.torque_b;
                            }
                        }
                    }
                    if SURFACES {
                        let i = base + k;
                        for s in &wall_slots[i * nw..(i + 1) * nw] {
                            fi -= s.force;
                            ti += s.torque_a;
                        }
                        if !mesh_rows.is_empty() {
                            let row = mesh_rows[i] as usize..mesh_rows[i + 1] as usize;
                            for s in &surfaces.mesh_slots[row] {
                                fi -= s.force;
                                ti += s.torque_a;
                            }
                        }
                    }
                    force[k] = fi;
                    torque[k] = ti;
                    if h != 0.0 && !(FROZEN && fixed[k]) {
                        vel[k] += fi * (h / mass[k]);
                        omega[k] += ti * (h / inertia[k]);
                    }
                }
            },
        );
}

#[cfg(test)]
mod tests {
    use crate::contact::normal::linear::{Damping, LinearSpringDashpot};
    use crate::contact::tangential::TestCouple;
    use crate::contact::{ContactLaw, NormalModel, PairTable, TangentialModel};
    use crate::soft::{SoftEngine, SoftSettings};
    use crate::{Domain, Engine, Particles};
    use glam::DVec3;

    /// Two spinning spheres pressed together along x under a law whose only non-central
    /// part is a viscous couple −c (ω_b − ω_a) on b.
    fn spinning_pair() -> SoftEngine {
        let mut p = Particles::default();
        p.push(DVec3::new(4.0, 5.0, 5.0), DVec3::X, 0.5, 1.0, 0);
        p.push(DVec3::new(4.99, 5.0, 5.0), -DVec3::X, 0.6, 1.0, 0);
        p.omega[0] = DVec3::new(3.0, -1.0, 2.0);
        p.omega[1] = DVec3::new(-2.0, 4.0, 0.5);
        let law = ContactLaw {
            normal: NormalModel::Linear(LinearSpringDashpot {
                stiffness: 1e4,
                damping: Damping::Coefficient(0.0),
            }),
            tangential: TangentialModel::TestCouple(TestCouple { coefficient: 0.05 }),
        };
        let domain = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        let settings = SoftSettings {
            dt: 1e-4,
            skin: 0.1,
        };
        SoftEngine::new(p, domain, PairTable::uniform(1, law), settings).expect("a valid pair")
    }

    #[test]
    fn a_couple_reaches_both_spheres_with_opposite_signs() {
        let engine = spinning_pair();
        let p = engine.particles();
        // Head-on along x: the lever-arm torques vanish, what remains is the couple.
        let couple = -0.05 * (p.omega[1] - p.omega[0]);
        assert_eq!(p.torque[1], couple);
        assert_eq!(p.torque[0], -couple);
    }

    #[test]
    fn a_couple_conserves_angular_momentum() {
        let mut engine = spinning_pair();
        let spin = |e: &SoftEngine| e.particles().omega[1] - e.particles().omega[0];
        let (l0, s0) = (engine.particles().angular_momentum(), spin(&engine));
        let mut touching = 0;
        for _ in 0..200 {
            engine.step();
            touching += usize::from(!engine.pair_contacts().is_empty());
        }
        let l = engine.particles().angular_momentum();
        assert!(
            touching > 50,
            "the spheres must stay in contact: {touching} steps"
        );
        assert!((l - l0).length() < 1e-12 * l0.length(), "L: {l0} → {l}");
        assert!(
            spin(&engine).length() < 0.99 * s0.length(),
            "the couple must act"
        );
    }

    #[test]
    fn both_spheres_of_a_touching_pair_gather_it_and_the_others_only_gravity() {
        let mut p = Particles::default();
        // 0 and 1 touch (the second sphere of the pair is the one the reverse index
        // reaches); 2 and 3 are listed (0.05 apart, within the skin) but apart.
        for x in [
            [4.0, 5.0, 5.0],
            [4.95, 5.0, 5.0],
            [1.0, 1.0, 1.0],
            [2.05, 1.0, 1.0],
        ] {
            p.push(DVec3::from_array(x), DVec3::ZERO, 0.5, 1.0, 0);
        }
        let law = ContactLaw {
            normal: NormalModel::Linear(LinearSpringDashpot {
                stiffness: 1e4,
                damping: Damping::Coefficient(0.0),
            }),
            tangential: TangentialModel::TestCouple(TestCouple { coefficient: 0.0 }),
        };
        let mut domain = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        domain.gravity = DVec3::new(0.0, 0.0, -9.81);
        let settings = SoftSettings {
            dt: 1e-4,
            skin: 0.1,
        };
        let mut engine = SoftEngine::new(p, domain, PairTable::uniform(1, law), settings).unwrap();
        engine.step();
        let p = engine.particles();
        let weight = |i: usize| p.mass[i] * DVec3::new(0.0, 0.0, -9.81);
        let push = p.force[1] - weight(1);
        assert!(push.x > 0.0, "1 is pushed away from 0: {push}");
        assert_eq!(p.force[0] - weight(0), -push);
        assert_eq!((p.force[2], p.force[3]), (weight(2), weight(3)));
        assert_eq!(engine.touching_pair_count(), 1);
    }
}
