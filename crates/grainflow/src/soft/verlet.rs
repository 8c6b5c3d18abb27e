//! Verlet neighbour lists with a skin, built from a [`CellGrid`] in O(N).
//!
//! The list holds every pair (i, j), i < j, closer than R_i + R_j + skin when it was built;
//! it stays valid until some pair could have closed the skin, which the engine detects from
//! the largest peculiar displacement since the build and a bound on what the streaming
//! motion of simple shear can have added (`SoftEngine::needs_rebuild`). Pairs are stored
//! in canonical order (by i, then j), so the list, and every sum over it, is the same
//! whatever the thread count.

use super::cells::CellGrid;
use crate::{Domain, Particles};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Particles per parallel work unit when building.
const CHUNK: usize = 1024;

/// Pairs within range, in compressed-row form, with the reverse index for gathering.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct VerletList {
    /// First particle of each pair.
    pub first: Vec<u32>,
    /// Second particle of each pair (`first < second`).
    pub second: Vec<u32>,
    /// `row[i]..row[i + 1]`: pairs whose first particle is i.
    pub row: Vec<u32>,
    /// `rev_row[j]..rev_row[j + 1]` indexes `rev_pair`: pairs whose second particle is j.
    pub rev_row: Vec<u32>,
    /// Pair numbers grouped by second particle, ascending.
    pub rev_pair: Vec<u32>,
    /// The largest listing distance, 2 R_max + skin.
    pub range: f64,
}

impl VerletList {
    /// Builds the list for the current positions with the given skin: every pair within
    /// range, or with `own`, only those with at least one sphere marked in it (a
    /// decomposed run's rank marks the spheres it owns: its pairs of two ghosts, whose
    /// forces the ghost refresh overwrites, are then neither listed nor computed).
    pub fn build(particles: &Particles, domain: &Domain, skin: f64, own: Option<&[bool]>) -> Self {
        let n = particles.len();
        let range = 2.0 * particles.max_radius() + skin;
        let grid = CellGrid::build(domain, &particles.pos, range);
        // Each sphere's stencil is made when it is visited, not kept per cell: at 10⁶
        // spheres the kept stencils were 140 bytes per sphere at the build's peak, and
        // making them again costs under 0.1% of the steps between two builds.
        let chunks: Vec<(Vec<u32>, Vec<u32>)> = (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .map(|chunk| {
                let mut counts = Vec::with_capacity(CHUNK);
                let mut partners = Vec::new();
                let mut row = Vec::new();
                let mut stencil = Vec::with_capacity(36);
                for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(n) {
                    row.clear();
                    let (xi, ri) = (particles.pos[i], particles.radius[i]);
                    let with_any = own.is_none_or(|own| own[i]);
                    grid.stencil(domain, grid.cell_of(i), &mut stencil);
                    for &c in &stencil {
                        for &j in grid.members(c) {
                            let j = j as usize;
                            if j <= i || !(with_any || own.is_some_and(|own| own[j])) {
                                continue;
                            }
                            let cut = ri + particles.radius[j] + skin;
                            if domain
                                .separation(xi, particles.pos[j])
                                .delta
                                .length_squared()
                                < cut * cut
                            {
                                row.push(j as u32);
                            }
                        }
                    }
                    row.sort_unstable();
                    counts.push(row.len() as u32);
                    partners.extend_from_slice(&row);
                }
                (counts, partners)
            })
            .collect();
        let mut list = VerletList {
            row: Vec::with_capacity(n + 1),
            range,
            ..Default::default()
        };
        list.row.push(0);
        let mut i = 0u32;
        for (counts, partners) in chunks {
            for c in counts {
                let last = *list.row.last().unwrap();
                list.row.push(last + c);
                list.first.extend(std::iter::repeat_n(i, c as usize));
                i += 1;
            }
            list.second.extend_from_slice(&partners);
        }
        list.build_reverse(n);
        list
    }

    fn build_reverse(&mut self, n: usize) {
        self.rev_row = vec![0; n + 1];
        for &j in &self.second {
            self.rev_row[j as usize + 1] += 1;
        }
        for j in 0..n {
            self.rev_row[j + 1] += self.rev_row[j];
        }
        let mut fill = self.rev_row.clone();
        self.rev_pair = vec![0; self.second.len()];
        for (k, &j) in self.second.iter().enumerate() {
            self.rev_pair[fill[j as usize] as usize] = k as u32;
            fill[j as usize] += 1;
        }
    }

    /// Checks a list restored from a checkpoint against the invariants the force loops
    /// index by, for `n` spheres and listing distance `range`: `row` the n + 1 monotone
    /// offsets of `first`, every pair i < j < n, each row's partners strictly ascending
    /// (the order [`super::pair_contacts::PairContacts::carried`] searches by), and the
    /// reverse index exactly the one [`VerletList::build`] derives. The message names the
    /// first violation.
    pub(crate) fn validate(&self, n: usize, range: f64) -> Result<(), String> {
        let pairs = self.second.len();
        if self.row.len() != n + 1 || self.first.len() != pairs {
            return Err(format!(
                "neighbour list: {} row offsets and {} first spheres for {n} spheres and {pairs} pairs",
                self.row.len(),
                self.first.len()
            ));
        }
        if self.row[0] != 0 || self.row[n] as usize != pairs {
            return Err(format!(
                "neighbour list: row offsets run from {} to {}, not 0 to the {pairs} pairs",
                self.row[0], self.row[n]
            ));
        }
        for i in 0..n {
            let (start, end) = (self.row[i] as usize, self.row[i + 1] as usize);
            if start > end {
                return Err(format!("neighbour list: row {i} ends before it starts"));
            }
            let mut last = i as u32;
            for k in start..end {
                let (a, b) = (self.first[k], self.second[k]);
                if a as usize != i || b <= last || b as usize >= n {
                    return Err(format!(
                        "neighbour list: pair {k} is ({a}, {b}) in row {i}: pairs must be \
                         (i, j) with i < j < {n}, each row's j ascending"
                    ));
                }
                last = b;
            }
        }
        let mut reverse = VerletList {
            second: self.second.clone(),
            ..Default::default()
        };
        reverse.build_reverse(n);
        if reverse.rev_row != self.rev_row || reverse.rev_pair != self.rev_pair {
            return Err("neighbour list: the reverse index does not match the pairs".into());
        }
        if self.range.to_bits() != range.to_bits() {
            return Err(format!(
                "neighbour list: listing distance {} where the spheres and skin give {range}",
                self.range
            ));
        }
        Ok(())
    }

    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.second.len()
    }

    /// Pairs whose first particle is `i`.
    pub fn row_of(&self, i: usize) -> std::ops::Range<usize> {
        self.row[i] as usize..self.row[i + 1] as usize
    }

    /// Pair numbers whose second particle is `j`.
    #[cfg(test)]
    pub fn reverse_of(&self, j: usize) -> &[u32] {
        &self.rev_pair[self.rev_row[j] as usize..self.rev_row[j + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;
    use rand::{Rng, SeedableRng};

    fn brute_force(p: &Particles, d: &Domain, skin: f64) -> Vec<(u32, u32)> {
        let mut pairs = Vec::new();
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let cut = p.radius[i] + p.radius[j] + skin;
                if d.separation(p.pos[i], p.pos[j]).delta.length_squared() < cut * cut {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        pairs
    }

    fn random_gas(domain: &Domain, n: usize) -> Particles {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut p = Particles::default();
        let l = domain.lengths();
        for _ in 0..n {
            let x = domain.lo + DVec3::new(rng.gen(), rng.gen(), rng.gen()) * l;
            p.push(x, DVec3::ZERO, rng.gen_range(0.3..0.5), 1.0, 0);
        }
        p
    }

    fn pairs(list: &VerletList) -> Vec<(u32, u32)> {
        list.first
            .iter()
            .copied()
            .zip(list.second.iter().copied())
            .collect()
    }

    #[test]
    fn cell_list_finds_exactly_the_brute_force_pairs() {
        let mut periodic = Domain::new(
            DVec3::ZERO,
            DVec3::new(6.0, 7.0, 5.0),
            [true, true, false],
            0,
        );
        let p = random_gas(&periodic, 400);
        let list = VerletList::build(&p, &periodic, 0.3, None);
        assert_eq!(pairs(&list), brute_force(&p, &periodic, 0.3));
        // Lees–Edwards images at an awkward offset.
        periodic.periodic = [true; 3];
        periodic.walls.clear();
        periodic.lees_edwards = Some(crate::domain::LeesEdwards {
            shear_rate: 1.0,
            offset: 2.37,
        });
        let list = VerletList::build(&p, &periodic, 0.3, None);
        assert_eq!(pairs(&list), brute_force(&p, &periodic, 0.3));
    }

    #[test]
    fn reverse_index_lists_every_pair_once() {
        let d = Domain::new(DVec3::ZERO, DVec3::splat(5.0), [true; 3], 0);
        let p = random_gas(&d, 200);
        let list = VerletList::build(&p, &d, 0.2, None);
        let mut seen = vec![0; list.len()];
        for j in 0..p.len() {
            for &k in list.reverse_of(j) {
                assert_eq!(list.second[k as usize] as usize, j);
                seen[k as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
    }
}
