//! The contact network of the soft engine: contacts per sphere and the per-contact record
//! written as the LAMMPS local dump (`formats = ["contacts"]`, [`crate::io::contact_dump`]).
//! The event engine's spheres never stay in contact: no contacts, counts 0.

use crate::Simulation;
use glam::DVec3;

/// One sphere–sphere contact: the spheres (indices into [`crate::Particles`]), the branch
/// vector r_ab = x_b − x_a (nearest image) and the force F_b←a on b split into its part
/// along the branch (normal) and the rest (tangential), the decomposition of
/// docs/conventions.md §3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRecord {
    /// Sphere a.
    pub a: usize,
    /// Sphere b.
    pub b: usize,
    /// r_ab.
    pub branch: DVec3,
    /// (F · n) n with n = r_ab / |r_ab|.
    pub normal_force: DVec3,
    /// F − (F · n) n.
    pub tangential_force: DVec3,
}

/// The sphere–sphere contacts of `sim` now.
pub fn contact_records(sim: &Simulation) -> Vec<ContactRecord> {
    sim.contacts()
        .iter()
        .map(|c| {
            let n = c.delta.normalize_or_zero();
            let normal_force = c.force.dot(n) * n;
            ContactRecord {
                a: c.a,
                b: c.b,
                branch: c.delta,
                normal_force,
                tangential_force: c.force - normal_force,
            }
        })
        .collect()
}

/// Contacts of each sphere now: the spheres it touches and the walls it touches.
pub fn contact_counts(sim: &Simulation) -> Vec<u32> {
    let p = sim.particles();
    let mut counts = vec![0u32; p.len()];
    if sim.soft().is_none() {
        return counts;
    }
    for c in sim.contacts() {
        counts[c.a] += 1;
        counts[c.b] += 1;
    }
    for (i, count) in counts.iter_mut().enumerate() {
        for wall in &sim.domain().walls {
            if wall.contact(p.pos[i], p.radius[i]).distance < p.radius[i] {
                *count += 1;
            }
        }
    }
    counts
}
