//! Coarse-grained profiles along one axis of the box (`[output.profile]`, `profile.csv`).
//!
//! The box is cut into `bins` slabs of equal width normal to `axis`. Each frame
//! ([`ProfileFrame::measure`]) gives per slab, of volume V_b:
//!
//! - the solid fraction: every sphere's volume split exactly between the slabs it spans
//!   (the spherical segment between two planes, π ∫ (R² − (s − s_i)²) ds);
//! - the mean velocity u_b = Σ m v / Σ m over the spheres whose centre lies in the slab;
//! - the granular temperature about that local mean, T_b = Σ m |v − u_b|² / (3 Σ m)
//!   (the fluctuation of measure::MeanFlow, but about the slab's own mean);
//! - the pressure tensor of eq. 25.6 (docs/conventions.md §3) restricted to the slab:
//!   kinetic (1/V_b) Σ m c ⊗ c with c = v − u_b over the spheres centred in it, and
//!   contact (1/V_b) Σ f_b r_ab ⊗ F_b←a, each contact's dyad split between the slabs its
//!   branch vector crosses in proportion to the length of the branch in each (the
//!   Irving–Kirkwood line split). A branch lying in one plane normal to the axis goes
//!   wholly to its slab. Summed over the slabs, V_b-weighted, the contact part is the
//!   box's contact part exactly.
//!
//! Along a periodic axis slabs and branches wrap; along a walled axis a sphere or branch
//! beyond the box is clipped to the end slabs. Frames are averaged over time
//! ([`ProfileSeries::averages`]) with Flyvbjerg–Petersen block-averaged standard errors
//! ([`super::block_average`]). The contact part needs the contacts at an instant: the
//! soft engine's ([`contact_segments`]); the event engine's collisions are instantaneous,
//! so its profiles carry the kinetic part only (contact part 0).

use super::stress::outer;
use super::Estimate;
use crate::soft::Bearers;
use crate::{Domain, Particles, Simulation};
use glam::{DMat3, DVec3};
use std::f64::consts::PI;

/// One contact for the line split: the branch vector from `start` (sphere a's centre, or
/// the wall plane for a wall contact) to `start + branch`, and the force on the far end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactSegment {
    /// Where the branch vector starts.
    pub start: DVec3,
    /// r_ab = x_b − x_a (nearest image), or wall plane → sphere centre.
    pub branch: DVec3,
    /// F_b←a.
    pub force: DVec3,
}

/// The slabs of a profile: `bins` equal slabs of the box along `axis`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slabs {
    /// 0, 1, 2 for x, y, z.
    pub axis: usize,
    /// Number of slabs (≥ 1).
    pub bins: usize,
    /// Lower face of the box along the axis.
    pub lo: f64,
    /// Width of one slab.
    pub width: f64,
    /// Whether the axis is periodic (slabs and branches wrap).
    pub periodic: bool,
}

impl Slabs {
    /// `bins` slabs of `domain` along `axis`.
    pub fn of(domain: &Domain, axis: usize, bins: usize) -> Self {
        let bins = bins.max(1);
        Slabs {
            axis,
            bins,
            lo: domain.lo[axis],
            width: domain.lengths()[axis] / bins as f64,
            periodic: domain.periodic[axis],
        }
    }

    /// Centre of slab `b` along the axis.
    pub fn centre(&self, b: usize) -> f64 {
        self.lo + (b as f64 + 0.5) * self.width
    }

    /// The slab holding coordinate `s` (wrapped or clipped).
    pub fn index(&self, s: f64) -> usize {
        let k = ((s - self.lo) / self.width).floor() as i64;
        self.wrap(k)
    }

    fn wrap(&self, k: i64) -> usize {
        let n = self.bins as i64;
        if self.periodic {
            k.rem_euclid(n) as usize
        } else {
            k.clamp(0, n - 1) as usize
        }
    }

    /// Calls `f(slab, w)` for the parts of the interval [s0, s1] (either order), w being
    /// `g(u0, u1)` of the part [u0, u1] in the slab's own coordinates (unwrapped).
    fn split(&self, s0: f64, s1: f64, mut g: impl FnMut(usize, f64, f64)) {
        let (a, b) = if s0 <= s1 { (s0, s1) } else { (s1, s0) };
        let k0 = ((a - self.lo) / self.width).floor() as i64;
        let k1 = ((b - self.lo) / self.width).floor() as i64;
        for k in k0..=k1 {
            let (lo, hi) = (
                self.lo + k as f64 * self.width,
                self.lo + (k + 1) as f64 * self.width,
            );
            let (u0, u1) = (a.max(lo), b.min(hi));
            if u1 > u0 {
                g(self.wrap(k), u0, u1);
            }
        }
    }
}

/// Volume of the part of a sphere of radius `r` centred at 0 between planes `u0 < u1`.
fn segment_volume(r: f64, u0: f64, u1: f64) -> f64 {
    let (a, b) = (u0.max(-r), u1.min(r));
    if b <= a {
        return 0.0;
    }
    PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0)
}

/// One instant's profile (see the module documentation).
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileFrame {
    /// Solid fraction per slab.
    pub solid_fraction: Vec<f64>,
    /// Mass-weighted mean velocity per slab (0 in an empty slab).
    pub velocity: Vec<DVec3>,
    /// Granular temperature about the slab's mean velocity (0 in an empty slab).
    pub temperature: Vec<f64>,
    /// Kinetic part of the pressure tensor per slab.
    pub kinetic: Vec<DMat3>,
    /// Contact part of the pressure tensor per slab (line split).
    pub contact: Vec<DMat3>,
}

impl ProfileFrame {
    /// The profile of `particles` in `domain` over `slabs`, with the contacts `contacts`.
    /// Frozen spheres count in the solid fraction (they fill space) but not in the mean
    /// velocity, the temperature or the kinetic stress.
    pub fn measure(
        particles: &Particles,
        domain: &Domain,
        slabs: &Slabs,
        contacts: &[ContactSegment],
    ) -> Self {
        let (n, ax) = (slabs.bins, slabs.axis);
        let l = domain.lengths();
        let slab_volume = l.x * l.y * l.z / n as f64;
        let p = particles;
        let mut solid = vec![0.0; n];
        let mut mass = vec![0.0; n];
        let mut momentum = vec![DVec3::ZERO; n];
        let home: Vec<usize> = p.pos.iter().map(|x| slabs.index(x[ax])).collect();
        for i in 0..p.len() {
            let (s, r) = (p.pos[i][ax], p.radius[i]);
            slabs.split(s - r, s + r, |b, u0, u1| {
                solid[b] += segment_volume(r, u0 - s, u1 - s);
            });
            if !p.fixed[i] {
                mass[home[i]] += p.mass[i];
                momentum[home[i]] += p.mass[i] * p.vel[i];
            }
        }
        let velocity: Vec<DVec3> = (0..n)
            .map(|b| {
                if mass[b] > 0.0 {
                    momentum[b] / mass[b]
                } else {
                    DVec3::ZERO
                }
            })
            .collect();
        let mut fluctuation = vec![0.0; n];
        let mut kinetic = vec![DMat3::ZERO; n];
        for (i, &b) in home.iter().enumerate().filter(|&(i, _)| !p.fixed[i]) {
            let c = p.vel[i] - velocity[b];
            fluctuation[b] += p.mass[i] * c.length_squared();
            kinetic[b] += outer(c, p.mass[i] * c);
        }
        let mut contact = vec![DMat3::ZERO; n];
        for seg in contacts {
            let dyad = outer(seg.branch, seg.force);
            let (s0, ds) = (seg.start[ax], seg.branch[ax]);
            if ds == 0.0 {
                contact[slabs.index(s0)] += dyad;
            } else {
                slabs.split(s0, s0 + ds, |b, u0, u1| {
                    contact[b] += dyad * ((u1 - u0) / ds.abs());
                });
            }
        }
        let per_volume = 1.0 / slab_volume;
        ProfileFrame {
            solid_fraction: solid.iter().map(|v| v * per_volume).collect(),
            temperature: (0..n)
                .map(|b| {
                    if mass[b] > 0.0 {
                        fluctuation[b] / (3.0 * mass[b])
                    } else {
                        0.0
                    }
                })
                .collect(),
            velocity,
            kinetic: kinetic.iter().map(|m| *m * per_volume).collect(),
            contact: contact.iter().map(|m| *m * per_volume).collect(),
        }
    }

    /// The profile of a simulation's state now ([`contact_segments`] for the contacts).
    pub fn of(sim: &Simulation, slabs: &Slabs) -> Self {
        Self::measure(sim.particles(), sim.domain(), slabs, &contact_segments(sim))
    }
}

/// The contacts of `sim` now, for the line split: each sphere pair from sphere a's centre
/// along r_ab = x_b − x_a, each sphere–wall or sphere–mesh contact from the contact point on
/// the surface to the sphere's centre — the same (r_ab, F_b←a) as the box's contact sum of
/// eq. 25.6 ([`crate::soft::SoftEngine::contact_terms`]). Empty for the event engine (see
/// the module documentation).
pub fn contact_segments(sim: &Simulation) -> Vec<ContactSegment> {
    let Some(soft) = sim.soft() else {
        return Vec::new();
    };
    let pos = &sim.particles().pos;
    soft.contact_terms()
        .map(|t| ContactSegment {
            start: match t.bearers {
                Bearers::Pair(a, _) => pos[a],
                Bearers::Sphere(a) => pos[a] - t.branch,
            },
            branch: t.branch,
            force: t.force,
        })
        .collect()
}

/// Frames of a run, for their time average.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileSeries {
    /// The slabs every frame uses.
    pub slabs: Slabs,
    /// Simulated time of each frame.
    pub times: Vec<f64>,
    /// The frames, in time order.
    pub frames: Vec<ProfileFrame>,
}

/// One slab's time averages with block-averaged standard errors.
#[derive(Clone, Debug, PartialEq)]
pub struct SlabAverage {
    /// Centre of the slab along the axis.
    pub centre: f64,
    /// Solid fraction.
    pub solid_fraction: Estimate,
    /// Mean velocity, x, y, z.
    pub velocity: [Estimate; 3],
    /// Granular temperature about the local mean.
    pub temperature: Estimate,
    /// Kinetic + contact pressure tensor, [row][column].
    pub stress: [[Estimate; 3]; 3],
    /// Contact part alone, [row][column].
    pub contact_stress: [[Estimate; 3]; 3],
}

impl ProfileSeries {
    /// An empty series over `slabs`.
    pub fn new(slabs: Slabs) -> Self {
        ProfileSeries {
            slabs,
            times: Vec::new(),
            frames: Vec::new(),
        }
    }

    /// Adds the profile of `sim` now.
    pub fn sample(&mut self, sim: &Simulation) {
        self.times.push(sim.time());
        self.frames.push(ProfileFrame::of(sim, &self.slabs));
    }

    /// Time averages per slab (NaN everywhere without frames).
    pub fn averages(&self) -> Vec<SlabAverage> {
        let f = &self.frames;
        (0..self.slabs.bins)
            .map(|b| {
                let est = |g: &dyn Fn(&ProfileFrame) -> f64| {
                    Estimate::of(&f.iter().map(g).collect::<Vec<_>>())
                };
                let tensor = |g: &dyn Fn(&ProfileFrame) -> DMat3| {
                    let mut out = [[Estimate::default(); 3]; 3];
                    for (i, row) in out.iter_mut().enumerate() {
                        for (j, x) in row.iter_mut().enumerate() {
                            *x = est(&|fr| g(fr).col(j)[i]);
                        }
                    }
                    out
                };
                SlabAverage {
                    centre: self.slabs.centre(b),
                    solid_fraction: est(&|fr| fr.solid_fraction[b]),
                    velocity: [0, 1, 2].map(|k| est(&|fr| fr.velocity[b][k])),
                    temperature: est(&|fr| fr.temperature[b]),
                    stress: tensor(&|fr| fr.kinetic[b] + fr.contact[b]),
                    contact_stress: tensor(&|fr| fr.contact[b]),
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_split_between_slabs_keeps_its_volume() {
        let r = 0.7;
        let whole = 4.0 / 3.0 * PI * r * r * r;
        let d = Domain::new(DVec3::ZERO, DVec3::new(1.0, 1.0, 2.0), [false; 3], 0);
        let slabs = Slabs::of(&d, 2, 4);
        let mut sum = 0.0;
        let mut parts = 0;
        slabs.split(0.9 - r, 0.9 + r, |_, u0, u1| {
            sum += segment_volume(r, u0 - 0.9, u1 - 0.9);
            parts += 1;
        });
        assert_eq!(parts, 4);
        assert!((sum - whole).abs() < 1e-14 * whole);
        // Half a sphere below its centre.
        assert!((segment_volume(r, -r, 0.0) - whole / 2.0).abs() < 1e-15);
    }
}
