//! Coarse-grained profiles along one axis of the box, or on a grid of cells
//! (`[output.profile]`, `profile.csv`).
//!
//! The box is cut into equal slabs normal to each axis ([`Slabs`]; one slab where an axis
//! is not split), and the cells of the [`Grid`] are their intersections: `bins` slabs
//! along one axis for a profile, nx × ny × nz boxes for a grid. Each frame
//! ([`ProfileFrame::measure`]) gives per cell, of volume V_b:
//!
//! - the solid fraction: every sphere's volume split between the cells it spans. Along
//!   one split axis the split is exact (the spherical segment between two planes,
//!   π ∫ (R² − (s − s_i)²) ds); with more, the volume in a cell is the product of the
//!   sphere's fractions along each axis — exact for every sphere's total and for a sphere
//!   that crosses planes of one axis only, an approximation for one that straddles an edge
//!   of the grid (there a corner cell gets a product of segment fractions, not the true
//!   sphere–box volume);
//! - the mean velocity u_b = Σ m v / Σ m over the spheres whose centre lies in the cell;
//! - the granular temperature about that local mean, T_b = Σ m |v − u_b|² / (3 Σ m)
//!   (the fluctuation of measure::MeanFlow, but about the cell's own mean);
//! - the pressure tensor of eq. 25.6 (docs/conventions.md §3) restricted to the cell:
//!   kinetic (1/V_b) Σ m c ⊗ c with c = v − u_b over the spheres centred in it, and
//!   contact (1/V_b) Σ f_b r_ab ⊗ F_b←a, each contact's dyad split between the cells its
//!   branch vector crosses in proportion to the length of the branch in each (the
//!   Irving–Kirkwood line split, exact on any grid). A branch lying in a cell face goes
//!   wholly to one of the cells beside it. Summed over the cells, V_b-weighted, the
//!   contact part is the box's contact part exactly.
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

/// The cells of a profile: the slabs along x, y and z crossed, cell (i, j, k) at index
/// (i n_y + j) n_z + k.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// The slabs along each axis (one where the axis is not split).
    pub slabs: [Slabs; 3],
    /// For a profile along one axis, that axis (its outputs are laid out by position
    /// along it); `None` for a grid.
    pub line: Option<usize>,
}

impl Grid {
    /// A profile of `bins` slabs of `domain` along `axis`.
    pub fn along(domain: &Domain, axis: usize, bins: usize) -> Self {
        let mut counts = [1; 3];
        counts[axis] = bins;
        Grid {
            line: Some(axis),
            ..Self::of(domain, counts)
        }
    }

    /// A grid of `bins[0] × bins[1] × bins[2]` cells of `domain`.
    pub fn of(domain: &Domain, bins: [usize; 3]) -> Self {
        Grid {
            slabs: [0, 1, 2].map(|a| Slabs::of(domain, a, bins[a])),
            line: None,
        }
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.slabs.iter().map(|s| s.bins).product()
    }

    /// Whether the grid has no cell (never: every axis has at least one slab).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn index(&self, [i, j, k]: [usize; 3]) -> usize {
        (i * self.slabs[1].bins + j) * self.slabs[2].bins + k
    }

    /// The cell holding point `x` (wrapped or clipped along each axis).
    pub fn cell(&self, x: DVec3) -> usize {
        self.index([0, 1, 2].map(|a| self.slabs[a].index(x[a])))
    }

    /// Centre of cell `c`.
    pub fn centre(&self, c: usize) -> DVec3 {
        let (ny, nz) = (self.slabs[1].bins, self.slabs[2].bins);
        let (i, j, k) = (c / (ny * nz), (c / nz) % ny, c % nz);
        DVec3::new(
            self.slabs[0].centre(i),
            self.slabs[1].centre(j),
            self.slabs[2].centre(k),
        )
    }

    /// Calls `f(cell, weight)` for the pieces of the segment from `start` along `branch`
    /// between the planes of the grid, `weight` the piece's fraction of the segment's
    /// length (all of it to the start's cell for a zero segment).
    fn split_segment(
        &self,
        start: DVec3,
        branch: DVec3,
        buffers: &mut SplitBuffers,
        mut f: impl FnMut(usize, f64),
    ) {
        let cuts = &mut buffers.cuts;
        cuts.clear();
        cuts.extend([0.0, 1.0]);
        for (a, slabs) in self.slabs.iter().enumerate() {
            let d = branch[a];
            if slabs.bins == 1 || d == 0.0 {
                continue;
            }
            let (s0, s1) = (start[a], start[a] + d);
            let (lo, hi) = (s0.min(s1), s0.max(s1));
            let k0 = ((lo - slabs.lo) / slabs.width).floor() as i64 + 1;
            let k1 = ((hi - slabs.lo) / slabs.width).ceil() as i64 - 1;
            for k in k0..=k1 {
                let t = (slabs.lo + k as f64 * slabs.width - s0) / d;
                if t > 0.0 && t < 1.0 {
                    cuts.push(t);
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        for w in cuts.windows(2) {
            let (t0, t1) = (w[0], w[1]);
            if t1 > t0 {
                f(self.cell(start + branch * (0.5 * (t0 + t1))), t1 - t0);
            }
        }
        if branch == DVec3::ZERO {
            f(self.cell(start), 1.0);
        }
    }

    /// Calls `f(cell, volume)` for the parts of a sphere of radius `r` at `x` in each cell
    /// (see the module documentation for the split).
    fn split_sphere(
        &self,
        x: DVec3,
        r: f64,
        buffers: &mut SplitBuffers,
        mut f: impl FnMut(usize, f64),
    ) {
        let whole = 4.0 / 3.0 * PI * r * r * r;
        // Per axis: (slab, share), the first split axis in volumes, the others in fractions.
        let parts = &mut buffers.parts;
        parts.iter_mut().for_each(Vec::clear);
        let mut first = true;
        for (a, slabs) in self.slabs.iter().enumerate() {
            if slabs.bins == 1 {
                parts[a].push((0, 1.0));
                continue;
            }
            let s = x[a];
            slabs.split(s - r, s + r, |b, u0, u1| {
                parts[a].push((b, segment_volume(r, u0 - s, u1 - s)));
            });
            if !first {
                parts[a].iter_mut().for_each(|(_, v)| *v /= whole);
            }
            first = false;
        }
        if first {
            // No axis is split: one cell holds the whole box.
            f(0, whole);
            return;
        }
        for &(i, wi) in &parts[0] {
            for &(j, wj) in &parts[1] {
                for &(k, wk) in &parts[2] {
                    f(self.index([i, j, k]), wi * wj * wk);
                }
            }
        }
    }
}

/// Working space of [`Grid`]'s splits, kept across the spheres and contacts of a frame.
#[derive(Default)]
struct SplitBuffers {
    /// A segment's cut parameters.
    cuts: Vec<f64>,
    /// A sphere's (slab, share) along each axis.
    parts: [Vec<(usize, f64)>; 3],
}

/// Volume of the part of a sphere of radius `r` centred at 0 between planes `u0 < u1`.
fn segment_volume(r: f64, u0: f64, u1: f64) -> f64 {
    let (a, b) = (u0.max(-r), u1.min(r));
    if b <= a {
        return 0.0;
    }
    PI * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0)
}

/// One instant's profile (see the module documentation), one entry per cell of its grid.
#[derive(Clone, Debug, PartialEq)]
pub struct ProfileFrame {
    /// Solid fraction per cell.
    pub solid_fraction: Vec<f64>,
    /// Mass-weighted mean velocity per cell (0 in an empty cell).
    pub velocity: Vec<DVec3>,
    /// Granular temperature about the cell's mean velocity (0 in an empty cell).
    pub temperature: Vec<f64>,
    /// Kinetic part of the pressure tensor per cell.
    pub kinetic: Vec<DMat3>,
    /// Contact part of the pressure tensor per cell (line split).
    pub contact: Vec<DMat3>,
}

impl ProfileFrame {
    /// The profile of `particles` in `domain` over the cells of `grid`, with the contacts
    /// `contacts`. Frozen spheres count in the solid fraction (they fill space) but not in
    /// the mean velocity, the temperature or the kinetic stress.
    pub fn measure(
        particles: &Particles,
        domain: &Domain,
        grid: &Grid,
        contacts: &[ContactSegment],
    ) -> Self {
        let n = grid.len();
        let l = domain.lengths();
        let slab_volume = l.x * l.y * l.z / n as f64;
        let p = particles;
        let mut solid = vec![0.0; n];
        let mut mass = vec![0.0; n];
        let mut momentum = vec![DVec3::ZERO; n];
        let home: Vec<usize> = p.pos.iter().map(|x| grid.cell(*x)).collect();
        let mut buffers = SplitBuffers::default();
        for i in 0..p.len() {
            grid.split_sphere(p.pos[i], p.radius[i], &mut buffers, |b, v| solid[b] += v);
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
            grid.split_segment(seg.start, seg.branch, &mut buffers, |b, w| {
                contact[b] += dyad * w
            });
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
    pub fn of(sim: &Simulation, grid: &Grid) -> Self {
        Self::measure(sim.particles(), sim.domain(), grid, &contact_segments(sim))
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
    /// The cells every frame uses.
    pub grid: Grid,
    /// Simulated time of each frame.
    pub times: Vec<f64>,
    /// The frames, in time order.
    pub frames: Vec<ProfileFrame>,
}

/// One cell's time averages with block-averaged standard errors.
#[derive(Clone, Debug, PartialEq)]
pub struct CellAverage {
    /// Centre of the cell.
    pub centre: DVec3,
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
    /// An empty series over `grid`.
    pub fn new(grid: Grid) -> Self {
        ProfileSeries {
            grid,
            times: Vec::new(),
            frames: Vec::new(),
        }
    }

    /// Adds the profile of `sim` now.
    pub fn sample(&mut self, sim: &Simulation) {
        self.times.push(sim.time());
        self.frames.push(ProfileFrame::of(sim, &self.grid));
    }

    /// Time averages per cell (NaN everywhere without frames).
    pub fn averages(&self) -> Vec<CellAverage> {
        let f = &self.frames;
        (0..self.grid.len())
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
                CellAverage {
                    centre: self.grid.centre(b),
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
    fn a_branch_is_split_between_the_cells_it_crosses_by_length() {
        let d = Domain::new(DVec3::ZERO, DVec3::ONE, [false; 3], 0);
        let grid = Grid::of(&d, [2, 2, 1]);
        let mut pieces = Vec::new();
        // Crosses x = 0.5 at t = 0.5 and y = 0.5 at t = 0.75.
        grid.split_segment(
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(0.8, 0.4, 0.0),
            &mut SplitBuffers::default(),
            |c, w| pieces.push((c, w)),
        );
        let cell = |i: usize, j: usize| grid.index([i, j, 0]);
        assert_eq!(pieces.len(), 3);
        for ((c, w), (want_c, want_w)) in
            pieces
                .iter()
                .zip([(cell(0, 0), 0.5), (cell(1, 0), 0.25), (cell(1, 1), 0.25)])
        {
            assert_eq!(*c, want_c);
            assert!((w - want_w).abs() < 1e-15, "{w} vs {want_w}");
        }
    }

    #[test]
    fn a_sphere_on_a_grid_keeps_its_volume_and_its_one_axis_split() {
        let d = Domain::new(
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 2.0),
            [true, true, false],
            0,
        );
        let (x, r) = (DVec3::new(0.45, 0.5, 0.9), 0.3);
        let whole = 4.0 / 3.0 * PI * r * r * r;
        let grid = Grid::of(&d, [2, 3, 4]);
        let mut cells = vec![0.0; grid.len()];
        grid.split_sphere(x, r, &mut SplitBuffers::default(), |c, v| cells[c] += v);
        assert!((cells.iter().sum::<f64>() - whole).abs() < 1e-14 * whole);
        // Summed over the x and y cells, each z slab holds its exact spherical segment.
        let line = Grid::along(&d, 2, 4);
        let mut slabs = [0.0; 4];
        line.split_sphere(x, r, &mut SplitBuffers::default(), |c, v| slabs[c] += v);
        for (k, want) in slabs.iter().enumerate() {
            let got: f64 = (0..grid.len())
                .filter(|&c| c % 4 == k)
                .map(|c| cells[c])
                .sum();
            assert!(
                (got - want).abs() < 1e-14 * whole,
                "slab {k}: {got} vs {want}"
            );
        }
    }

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
