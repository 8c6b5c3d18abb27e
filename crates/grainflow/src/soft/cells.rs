//! A uniform cell grid over the box, with stencils that follow periodic and Lees–Edwards
//! images. Used to build the Verlet lists in O(N).

use crate::Domain;
use glam::DVec3;

/// Most cells per sphere of a grid (above [`MIN_CELLS`]), see [`CellGrid::build`].
pub const CELLS_PER_SPHERE: f64 = 8.0;
/// Cells any grid may have, whatever its sphere count.
pub const MIN_CELLS: f64 = 4096.0;
/// Most cells along one axis.
const MAX_DIM: f64 = 1024.0;

/// Particles binned into cells no smaller than the interaction range.
pub struct CellGrid {
    /// Cells per axis.
    dims: [usize; 3],
    /// Cell edge per axis.
    width: DVec3,
    /// `start[c]..start[c + 1]` indexes `particles` for cell `c`.
    start: Vec<u32>,
    /// Particle numbers, grouped by cell.
    particles: Vec<u32>,
    /// Cell of each particle.
    cell_of: Vec<u32>,
}

impl CellGrid {
    /// Bins `positions` into cells of edge at least `range`.
    pub fn build(domain: &Domain, positions: &[DVec3], range: f64) -> Self {
        let l = domain.lengths();
        // Memory follows the sphere count, not the box volume: a dilute gas in a huge box
        // gets wider cells, so the grid holds at most about CELLS_PER_SPHERE cells per
        // sphere (plus a floor). Wider cells only add candidates: the lists are the same.
        let cap = CELLS_PER_SPHERE * positions.len() as f64 + MIN_CELLS;
        let per_axis = |width: f64| {
            l.to_array()
                .map(|l| (l / width).floor().clamp(1.0, MAX_DIM))
        };
        let mut width = range;
        let volume_cells: f64 = per_axis(width).iter().product();
        if volume_cells > cap {
            width *= (volume_cells / cap).cbrt();
            while per_axis(width).iter().product::<f64>() > cap {
                width *= 1.01;
            }
        }
        let dims = per_axis(width).map(|n| n as usize);
        let width = DVec3::new(
            l.x / dims[0] as f64,
            l.y / dims[1] as f64,
            l.z / dims[2] as f64,
        );
        let ncell = dims[0] * dims[1] * dims[2];
        let mut grid = CellGrid {
            dims,
            width,
            start: vec![0; ncell + 1],
            particles: Vec::new(),
            cell_of: Vec::new(),
        };
        grid.cell_of = positions
            .iter()
            .map(|&x| grid.cell_index(domain, x) as u32)
            .collect();
        // Counting sort: particles keep ascending order within a cell.
        for &c in &grid.cell_of {
            grid.start[c as usize + 1] += 1;
        }
        for c in 0..ncell {
            grid.start[c + 1] += grid.start[c];
        }
        let mut fill = grid.start.clone();
        grid.particles = vec![0; positions.len()];
        for (i, &c) in grid.cell_of.iter().enumerate() {
            grid.particles[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        grid
    }

    fn coords(&self, domain: &Domain, x: DVec3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for axis in 0..3 {
            let f = ((x[axis] - domain.lo[axis]) / self.width[axis]).floor();
            c[axis] = (f.max(0.0) as usize).min(self.dims[axis] - 1);
        }
        c
    }

    fn cell_index(&self, domain: &Domain, x: DVec3) -> usize {
        let [i, j, k] = self.coords(domain, x);
        (k * self.dims[1] + j) * self.dims[0] + i
    }

    /// Particles in cell `c`.
    pub fn members(&self, c: usize) -> &[u32] {
        &self.particles[self.start[c] as usize..self.start[c + 1] as usize]
    }

    /// Cell of particle `i`.
    pub fn cell_of(&self, i: usize) -> usize {
        self.cell_of[i] as usize
    }

    /// The cells whose particles may be within range of a particle in cell `c`, each listed
    /// once, in ascending order, written into `cells` (cleared first, so that a caller
    /// visiting many cells reuses one buffer). Across a sheared y face the x window widens
    /// by one cell and slides with the Lees–Edwards offset.
    pub fn stencil(&self, domain: &Domain, c: usize, cells: &mut Vec<usize>) {
        let [nx, ny, nz] = self.dims;
        let (ci, cj, ck) = (c % nx, (c / nx) % ny, c / (nx * ny));
        cells.clear();
        for dk in -1i64..=1 {
            let Some(k) = wrap_index(ck as i64 + dk, nz, domain.periodic[2]) else {
                continue;
            };
            for dj in -1i64..=1 {
                let raw_j = cj as i64 + dj;
                let Some(j) = wrap_index(raw_j, ny, domain.periodic[1]) else {
                    continue;
                };
                // Which image row of y we reached: +1 above the top, −1 below the bottom.
                let crossing = if raw_j >= ny as i64 {
                    1.0
                } else if raw_j < 0 {
                    -1.0
                } else {
                    0.0
                };
                let (lo_i, hi_i) = domain.stencil_columns(ci, crossing, self.width.x);
                for raw_i in lo_i..=hi_i {
                    let Some(i) = wrap_index(raw_i, nx, domain.periodic[0]) else {
                        continue;
                    };
                    cells.push((k * ny + j) * nx + i);
                }
            }
        }
        cells.sort_unstable();
        cells.dedup();
    }
}

fn wrap_index(i: i64, n: usize, periodic: bool) -> Option<usize> {
    let n = n as i64;
    if periodic {
        Some(i.rem_euclid(n) as usize)
    } else if (0..n).contains(&i) {
        Some(i as usize)
    } else {
        None
    }
}
