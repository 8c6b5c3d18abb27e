//! Sphere–mesh contacts of the soft engine, kept sparse: the (sphere, mesh, facet)
//! candidates within reach, found at each neighbour-list rebuild, their contact histories,
//! and the rule that gives a sphere one contact where it touches several facets at a shared
//! edge or vertex.
//!
//! **Candidates.** At a rebuild every facet is binned, in its mesh's own frame at time 0,
//! into a grid of cubes, over its bounding box grown by R_max + skin. A sphere (taken into
//! the mesh's frame by undoing the mesh's motion) looks up its cube and lists each facet
//! there nearer than R + skin. A facet not listed was at least R + skin away; it cannot
//! touch the sphere before the sphere has moved by skin/2 (which the engine's rebuild
//! criterion already bounds) plus the facet by skin/2: the engine also rebuilds when
//! Σ Δt max|u + ω × (p − a)| over the steps since the build exceeds skin/2. A sphere
//! within skin of a periodic face may be wrapped to the opposite face before the next
//! rebuild, so its images one period across are looked up too. Meshes are not repeated
//! across periodic faces (as the other walls are not), and Lees–Edwards shear is refused.
//!
//! **One contact per touch.** A sphere's touching candidates are taken in order of distance
//! (then mesh and facet); one whose contact point lies on a facet taken earlier (to 10⁻⁹
//! of the larger of R and the point's coordinates), accepted or not, is dropped. The rule
//! keeps exactly the contacts whose point is a local minimum of the distance over the
//! surface: if facet k's nearest point p lies on facet j and j's own nearest point is
//! nearer, p is not the nearest point of j, and the distance, convex over j, has no local
//! minimum at p; if both are equally near, they are the same point and the first keeps
//! it. So on the shared edge or vertex of coplanar facets the sphere keeps one contact,
//! near a convex edge the farther facet (whose nearest point is the edge) gives none, and
//! in a concave corner the nearest points lie inside each face and both contacts stay. A
//! dropped contact hands its history to the accepted contact it belongs to (through the
//! facet it lies on) when that one has none yet, so a sphere rolling from one facet onto
//! the next keeps its tangential spring.

use super::forces::{surface_kinematics, ContactSlot};
use crate::boundary::{Mesh, WallContact};
use crate::contact::{ContactHistory, PairTable};
use crate::{Domain, Particles};
use glam::DVec3;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The sphere–facet pairs within reach at the last rebuild, in compressed-row form by sphere
/// (each row sorted by mesh, then facet), with one contact history each.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub(crate) struct MeshCandidates {
    /// `row[a]..row[a + 1]`: the candidates of sphere a; empty when the domain has no mesh.
    pub row: Vec<u32>,
    /// Index into `Domain::meshes` of each candidate.
    pub mesh: Vec<u32>,
    /// Facet of that mesh.
    pub facet: Vec<u32>,
    /// Contact history of each candidate.
    pub history: Vec<ContactHistory>,
}

/// A mesh's facets binned into cubes of its own frame at time 0.
struct FacetGrid {
    side: f64,
    cells: HashMap<[i64; 3], Vec<u32>>,
}

impl FacetGrid {
    fn new(mesh: &Mesh, reach: f64) -> Self {
        let (lo, hi) = mesh.bounds();
        // Cubes of twice the reach, but no more than about 64 along the mesh's longest side.
        let side = (2.0 * reach).max((hi - lo).max_element() / 64.0);
        let mut cells: HashMap<[i64; 3], Vec<u32>> = HashMap::new();
        for (f, t) in mesh.facets.iter().enumerate() {
            let (a, b) = t
                .iter()
                .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                });
            let (c0, c1) = (cell(a - reach, side), cell(b + reach, side));
            for i in c0[0]..=c1[0] {
                for j in c0[1]..=c1[1] {
                    for k in c0[2]..=c1[2] {
                        cells.entry([i, j, k]).or_default().push(f as u32);
                    }
                }
            }
        }
        FacetGrid { side, cells }
    }

    fn near(&self, x: DVec3) -> &[u32] {
        self.cells.get(&cell(x, self.side)).map_or(&[], |v| v)
    }
}

fn cell(x: DVec3, side: f64) -> [i64; 3] {
    (x / side).floor().as_i64vec3().to_array()
}

impl MeshCandidates {
    /// The candidates of the spheres at their current positions and the meshes at time `t`.
    pub fn build(p: &Particles, domain: &Domain, skin: f64, t: f64) -> Self {
        if domain.meshes.is_empty() {
            return MeshCandidates::default();
        }
        let reach = p.max_radius() + skin;
        let grids: Vec<FacetGrid> = domain
            .meshes
            .iter()
            .map(|m| FacetGrid::new(m, reach))
            .collect();
        let rows: Vec<Vec<(u32, u32)>> = (0..p.len())
            .into_par_iter()
            .with_min_len(super::PARTICLES_PER_TASK)
            .map(|a| {
                let (r, mut found) = (p.radius[a], Vec::new());
                for x in images_near_faces(domain, p.pos[a], skin) {
                    for (m, (mesh, grid)) in domain.meshes.iter().zip(&grids).enumerate() {
                        let motion = mesh.motion();
                        let x0 = if t == 0.0 || motion.is_rest() {
                            x
                        } else {
                            motion.undo(x, t)
                        };
                        for &f in grid.near(x0) {
                            if mesh.nearest(f as usize, x0).0 < r + skin {
                                found.push((m as u32, f));
                            }
                        }
                    }
                }
                found.sort_unstable();
                found.dedup();
                found
            })
            .collect();
        let mut c = MeshCandidates {
            row: Vec::with_capacity(p.len() + 1),
            ..Default::default()
        };
        c.row.push(0);
        for row in rows {
            for (m, f) in row {
                c.mesh.push(m);
                c.facet.push(f);
            }
            c.row.push(c.mesh.len() as u32);
        }
        c.history = vec![ContactHistory::default(); c.mesh.len()];
        c
    }

    /// Number of candidates.
    pub fn len(&self) -> usize {
        self.mesh.len()
    }

    /// Checks candidates restored from a checkpoint for `n` spheres and the domain's
    /// `meshes`: none without meshes, else n + 1 monotone row offsets over as many
    /// candidates as histories, every (mesh, facet) in range, strictly ascending within a
    /// row (the order [`MeshCandidates::carry_history`] merges by), every history finite.
    pub(crate) fn validate(&self, n: usize, meshes: &[Mesh]) -> Result<(), String> {
        let count = self.mesh.len();
        if self.facet.len() != count || self.history.len() != count {
            return Err(format!(
                "mesh candidates: {count} meshes, {} facets and {} histories",
                self.facet.len(),
                self.history.len()
            ));
        }
        if meshes.is_empty() {
            return match (self.row.is_empty(), count) {
                (true, 0) => Ok(()),
                _ => Err(format!(
                    "mesh candidates: {count} candidates in a domain without meshes"
                )),
            };
        }
        if self.row.len() != n + 1 || self.row[0] != 0 || self.row[n] as usize != count {
            return Err(format!(
                "mesh candidates: {} row offsets ending at {:?} for {n} spheres and {count} candidates",
                self.row.len(),
                self.row.last()
            ));
        }
        for a in 0..n {
            if self.row[a] > self.row[a + 1] {
                return Err(format!("mesh candidates: row {a} ends before it starts"));
            }
            let mut last = None;
            for k in self.row_of(a) {
                let key = (self.mesh[k], self.facet[k]);
                let facets = meshes.get(key.0 as usize).map_or(0, |m| m.facets.len());
                if key.1 as usize >= facets || last.is_some_and(|l| l >= key) {
                    return Err(format!(
                        "mesh candidates: candidate {k} of sphere {a} is facet {} of mesh {}: \
                         must name a facet of one of the {} meshes, each row ascending",
                        key.1,
                        key.0,
                        meshes.len()
                    ));
                }
                last = Some(key);
            }
        }
        if let Some(k) = self.history.iter().position(|h| !h.is_finite()) {
            return Err(format!("mesh candidates: history {k} is not finite"));
        }
        Ok(())
    }

    /// Candidates of sphere `a`.
    pub fn row_of(&self, a: usize) -> std::ops::Range<usize> {
        self.row[a] as usize..self.row[a + 1] as usize
    }

    /// Takes the history of every candidate also present in `old` (same sphere, mesh and
    /// facet), so a rebuild never changes a force.
    pub fn carry_history(&mut self, old: &MeshCandidates) {
        if old.row.len() != self.row.len() {
            return;
        }
        for a in 0..self.row.len().saturating_sub(1) {
            let old_row = old.row_of(a);
            let mut o = old_row.start;
            for k in self.row_of(a) {
                let key = (self.mesh[k], self.facet[k]);
                while o < old_row.end && (old.mesh[o], old.facet[o]) < key {
                    o += 1;
                }
                if o < old_row.end && (old.mesh[o], old.facet[o]) == key {
                    self.history[k] = old.history[o];
                }
            }
        }
    }

    /// The candidates' (sphere, mesh, facet) and histories keyed by the spheres' ids
    /// (`id`), for carrying histories through an edit of the spheres.
    pub fn histories_by_id(&self, id: &[u64]) -> HashMap<(u64, u32, u32), ContactHistory> {
        let mut map = HashMap::new();
        for (a, &id) in id.iter().enumerate().take(self.row.len().saturating_sub(1)) {
            for k in self.row_of(a) {
                if self.history[k] != ContactHistory::default() {
                    map.insert((id, self.mesh[k], self.facet[k]), self.history[k]);
                }
            }
        }
        map
    }

    /// Sets each candidate's history from `by_id` (see [`MeshCandidates::histories_by_id`]).
    pub fn take_histories(&mut self, id: &[u64], by_id: &HashMap<(u64, u32, u32), ContactHistory>) {
        for (a, &id) in id.iter().enumerate().take(self.row.len().saturating_sub(1)) {
            for k in self.row_of(a) {
                let key = (id, self.mesh[k], self.facet[k]);
                self.history[k] = by_id.get(&key).copied().unwrap_or_default();
            }
        }
    }

    /// Contact geometry of candidate `k` (of sphere `a`) at time `t`.
    pub fn contact(
        &self,
        domain: &Domain,
        p: &Particles,
        a: usize,
        k: usize,
        t: f64,
    ) -> WallContact {
        domain.meshes[self.mesh[k] as usize].contact_at(
            self.facet[k] as usize,
            p.pos[a],
            p.radius[a],
            t,
        )
    }
}

/// `x` and, for a sphere within `skin` of a periodic face, its images one period across
/// that face (and across the corners those faces make).
fn images_near_faces(domain: &Domain, x: DVec3, skin: f64) -> Vec<DVec3> {
    let mut images = vec![x];
    let l = domain.lengths();
    for axis in 0..3 {
        if !domain.periodic[axis] {
            continue;
        }
        let shift = if x[axis] - domain.lo[axis] < skin {
            l[axis]
        } else if domain.hi[axis] - x[axis] < skin {
            -l[axis]
        } else {
            continue;
        };
        for k in 0..images.len() {
            let mut y = images[k];
            y[axis] += shift;
            images.push(y);
        }
    }
    images
}

/// Pass 1 over the mesh candidates at time `t`: the accepted contacts' forces in `slots`
/// (one per candidate; zero for the others) and their histories advanced over `dt`.
pub(crate) fn mesh_forces(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    dt: f64,
    t: f64,
    candidates: &mut MeshCandidates,
    slots: &mut [ContactSlot],
) {
    if candidates.len() == 0 {
        return;
    }
    let MeshCandidates {
        row,
        mesh,
        facet,
        history,
    } = candidates;
    let (row, mesh, facet) = (&*row, &*mesh, &*facet);
    let mut rows: Vec<(usize, &mut [ContactHistory], &mut [ContactSlot])> = Vec::new();
    let (mut hist, mut rest) = (history.as_mut_slice(), slots);
    for a in 0..row.len() - 1 {
        let n = (row[a + 1] - row[a]) as usize;
        let (h, h_tail) = hist.split_at_mut(n);
        let (s, s_tail) = rest.split_at_mut(n);
        (hist, rest) = (h_tail, s_tail);
        if n != 0 {
            rows.push((a, h, s));
        }
    }
    rows.into_par_iter().for_each(|(a, hist, slots)| {
        let start = row[a] as usize;
        let keys = (
            &mesh[start..start + hist.len()],
            &facet[start..start + hist.len()],
        );
        sphere_contacts(p, domain, laws, dt, t, a, keys, hist, slots);
    });
}

/// The contacts of sphere `a` with its candidates `keys` (mesh, facet): the one-contact
/// rule of the module documentation, then the accepted contacts' forces.
#[allow(clippy::too_many_arguments)]
fn sphere_contacts(
    p: &Particles,
    domain: &Domain,
    laws: &PairTable,
    dt: f64,
    t: f64,
    a: usize,
    (mesh, facet): (&[u32], &[u32]),
    hist: &mut [ContactHistory],
    slots: &mut [ContactSlot],
) {
    let (x, r) = (p.pos[a], p.radius[a]);
    let contact = |k: usize| domain.meshes[mesh[k] as usize].contact_at(facet[k] as usize, x, r, t);
    let mut touching: Vec<(usize, WallContact)> = (0..hist.len())
        .map(|k| (k, contact(k)))
        .filter(|(_, c)| c.overlap > 0.0 && !p.fixed[a])
        .collect();
    touching.sort_by(|(i, c), (j, d)| c.distance.total_cmp(&d.distance).then(i.cmp(j)));
    // Each touching candidate, in order, with the accepted contact it belongs to.
    let mut seen: Vec<(usize, usize)> = Vec::with_capacity(touching.len());
    let mut accepted: Vec<(usize, WallContact)> = Vec::with_capacity(touching.len());
    let mut keep = vec![false; hist.len()];
    for (k, c) in touching {
        let point = c.point(x);
        let tolerance = 1e-9 * r.max(point.abs().max_element());
        let on = seen.iter().find(|(j, _)| {
            let m = &domain.meshes[mesh[*j] as usize];
            let motion = m.motion();
            let p0 = if t == 0.0 || motion.is_rest() {
                point
            } else {
                motion.undo(point, t)
            };
            m.nearest(facet[*j] as usize, p0).0 <= tolerance
        });
        match on {
            Some(&(_, owner)) => {
                if hist[owner] == ContactHistory::default() {
                    hist[owner] = hist[k];
                }
                seen.push((k, owner));
            }
            None => {
                accepted.push((k, c));
                keep[k] = true;
                seen.push((k, k));
            }
        }
    }
    for k in 0..hist.len() {
        if !keep[k] {
            hist[k] = ContactHistory::default();
            slots[k] = ContactSlot::default();
        }
    }
    for (k, c) in accepted {
        let Some((kin, lever)) = surface_kinematics(p, a, &c, dt) else {
            continue;
        };
        let law = laws.get(p.material[a], domain.meshes[mesh[k] as usize].material);
        let f = law.force(&kin, &mut hist[k]);
        let total = f.total(kin.normal);
        slots[k] = ContactSlot {
            force: total,
            torque_a: -lever * kin.normal.cross(total),
            torque_b: DVec3::ZERO,
        };
        if let Some(couple) = f.torque {
            slots[k].torque_a -= couple;
        }
    }
}
