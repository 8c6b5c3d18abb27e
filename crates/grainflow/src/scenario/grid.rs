//! A hashed cell grid of the spheres placed so far, to refuse overlaps while building.
//!
//! Cells have a fixed edge; a query for a sphere of radius r searches every cell within
//! r + (largest radius stored) of its centre, so spheres of any size mix. Distances are
//! nearest-image distances of the [`Domain`] (periodic axes wrap). The cell keys are hashed
//! with FxHash: placing 10⁶ spheres does millions of lookups, and the keys are our own
//! integers, so the standard library's attack-resistant SipHash buys nothing here.
//!
//! The spheres of a cell are a chain through one array rather than a `Vec` per cell: with
//! about one sphere per cell, per-cell vectors (four entries at least, each its own
//! allocation) cost about 270 bytes per sphere, and the grid lives beside the whole sphere
//! state while a scenario is built; the chains cost about 100.

use crate::domain::Domain;
use glam::DVec3;
use rustc_hash::FxHashMap;

/// Relative tolerance on contact: spheres that just touch do not overlap.
const TOUCH_TOLERANCE: f64 = 1e-9;

/// The end of a cell's chain.
const NONE: usize = usize::MAX;

/// Spheres placed so far, hashed by cell.
#[derive(Clone, Debug)]
pub struct OverlapGrid {
    cell: f64,
    counts: [i64; 3],
    periodic: [bool; 3],
    lo: DVec3,
    max_radius: f64,
    /// The last sphere stored in each non-empty cell.
    cells: FxHashMap<[i64; 3], usize>,
    /// Centre and radius of every stored sphere.
    spheres: Vec<(DVec3, f64)>,
    /// For each stored sphere, the one stored before it in its cell ([`NONE`] for the
    /// first).
    previous: Vec<usize>,
    /// Lowest and highest cell key stored along each axis (an empty range when none).
    stored: [(i64, i64); 3],
}

impl OverlapGrid {
    /// An empty grid over `domain` with cells of about `cell` edge.
    pub fn new(domain: &Domain, cell: f64) -> Self {
        let l = domain.lengths();
        let counts = l.to_array().map(|l| ((l / cell).floor() as i64).max(1));
        OverlapGrid {
            cell,
            counts,
            periodic: domain.periodic,
            lo: domain.lo,
            max_radius: 0.0,
            cells: FxHashMap::default(),
            spheres: Vec::new(),
            previous: Vec::new(),
            stored: [(i64::MAX, i64::MIN); 3],
        }
    }

    fn index(&self, x: DVec3) -> [i64; 3] {
        let mut c = [0; 3];
        for (axis, c) in c.iter_mut().enumerate() {
            let i = ((x[axis] - self.lo[axis]) / self.cell).floor() as i64;
            *c = if self.periodic[axis] {
                i.rem_euclid(self.counts[axis])
            } else {
                i
            };
        }
        c
    }

    /// Adds a sphere.
    pub fn insert(&mut self, x: DVec3, radius: f64) {
        self.max_radius = self.max_radius.max(radius);
        let key = self.index(x);
        for (axis, range) in self.stored.iter_mut().enumerate() {
            *range = (range.0.min(key[axis]), range.1.max(key[axis]));
        }
        let index = self.spheres.len();
        self.previous
            .push(self.cells.insert(key, index).unwrap_or(NONE));
        self.spheres.push((x, radius));
    }

    /// True when a sphere at `x` of radius `radius` would overlap a stored one.
    pub fn overlaps(&self, domain: &Domain, x: DVec3, radius: f64) -> bool {
        let reach = radius + self.max_radius;
        // (A huge reach saturates rather than overflows; the ranges are then cut to the
        // cells that hold spheres.)
        let span = (reach / self.cell).ceil() as i64;
        let centre = self.index(x);
        let mut ranges = [(0, 0); 3];
        for axis in 0..3 {
            let (lo, hi) = (
                centre[axis].saturating_sub(span),
                centre[axis].saturating_add(span),
            );
            ranges[axis] = if self.periodic[axis] {
                if span.saturating_mul(2).saturating_add(1) >= self.counts[axis] {
                    (0, self.counts[axis] - 1)
                } else {
                    (lo, hi)
                }
            } else {
                (lo.max(self.stored[axis].0), hi.min(self.stored[axis].1))
            };
        }
        for i in ranges[0].0..=ranges[0].1 {
            for j in ranges[1].0..=ranges[1].1 {
                for k in ranges[2].0..=ranges[2].1 {
                    let key = self.wrap_key([i, j, k]);
                    let mut at = self.cells.get(&key).copied().unwrap_or(NONE);
                    while at != NONE {
                        let (y, r) = self.spheres[at];
                        let contact = (radius + r) * (1.0 - TOUCH_TOLERANCE);
                        if domain.separation(x, y).delta.length_squared() < contact * contact {
                            return true;
                        }
                        at = self.previous[at];
                    }
                }
            }
        }
        false
    }

    fn wrap_key(&self, mut key: [i64; 3]) -> [i64; 3] {
        for (axis, k) in key.iter_mut().enumerate() {
            if self.periodic[axis] {
                *k = k.rem_euclid(self.counts[axis]);
            }
        }
        key
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_overlaps_across_a_periodic_face_but_not_touching_spheres() {
        let domain = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        let mut grid = OverlapGrid::new(&domain, 1.0);
        grid.insert(DVec3::new(0.2, 5.0, 5.0), 0.5);
        assert!(grid.overlaps(&domain, DVec3::new(9.5, 5.0, 5.0), 0.5));
        assert!(!grid.overlaps(&domain, DVec3::new(9.2, 5.0, 5.0), 0.5));
        assert!(!grid.overlaps(&domain, DVec3::new(2.2, 5.0, 5.0), 1.5));
        assert!(grid.overlaps(&domain, DVec3::new(2.1, 5.0, 5.0), 1.5));
    }
}
