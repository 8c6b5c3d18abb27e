//! Random sequential insertion of non-overlapping spheres into a region.
//!
//! Diameters are drawn first and placed largest first; each sphere tries up to
//! [`TRIES_PER_SPHERE`] uniformly random centres in the region (on closed axes only
//! centres at least one radius from the walls) and takes the first that overlaps no sphere
//! placed so far, of this set or an earlier one; overlaps are sought across periodic faces. Random sequential
//! insertion jams near a solid fraction of 0.38; above about 0.3 it slows down sharply.

use super::grid::OverlapGrid;
use super::schema::Region;
use crate::domain::Domain;
use glam::DVec3;
use rand::Rng;

/// Random centres tried for one sphere before insertion gives up.
pub const TRIES_PER_SPHERE: usize = 10_000;

/// Why a random set could not be placed.
#[derive(Clone, Debug, PartialEq)]
pub enum InsertFailure {
    /// A sphere does not fit between the walls inside the region at all.
    TooLarge {
        /// Its diameter.
        diameter: f64,
    },
    /// The region filled up.
    Full {
        /// Spheres placed before the failure.
        placed: usize,
    },
}

/// Places spheres of the given diameters in `region`, recording them in `grid`; returns
/// (centre, radius) pairs, largest first.
pub fn insert_random(
    domain: &Domain,
    grid: &mut OverlapGrid,
    region: &Region,
    mut diameters: Vec<f64>,
    rng: &mut impl Rng,
) -> Result<Vec<(DVec3, f64)>, InsertFailure> {
    diameters.sort_by(|a, b| b.total_cmp(a));
    let mut placed = Vec::with_capacity(diameters.len());
    for d in diameters {
        let r = 0.5 * d;
        let mut lo = region.lo;
        let mut hi = region.hi;
        for axis in 0..3 {
            if !domain.periodic[axis] {
                lo[axis] = lo[axis].max(domain.lo[axis] + r);
                hi[axis] = hi[axis].min(domain.hi[axis] - r);
            }
        }
        if (0..3).any(|axis| hi[axis] < lo[axis]) {
            return Err(InsertFailure::TooLarge { diameter: d });
        }
        let centre = (0..TRIES_PER_SPHERE)
            .map(|_| lo + (hi - lo) * DVec3::new(rng.gen(), rng.gen(), rng.gen()))
            .find(|x| !grid.overlaps(domain, *x, r))
            .ok_or(InsertFailure::Full {
                placed: placed.len(),
            })?;
        grid.insert(centre, r);
        placed.push((centre, r));
    }
    Ok(placed)
}
