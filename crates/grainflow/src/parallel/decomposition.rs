//! The process grid of a decomposed soft-sphere run: the box cut into px × py × pz equal
//! sub-boxes, one per rank, and which rank owns a position.
//!
//! The grid is given (`[run] ranks = [px, py, pz]`) or chosen from the box shape: of the
//! factorisations of the rank count, the one whose sub-boxes have the least surface on the
//! cut faces, which is what the ghost layers grow with (docs/mpi.md). Every cut axis must
//! leave sub-boxes at least one ghost width (largest diameter + skin) thick, so that a
//! sphere's ghosts come only from the ranks beside it.

use crate::error::InvalidParameter;
use crate::Domain;
use glam::DVec3;

/// The box cut into a grid of equal sub-boxes, rank r = (k py + j) px + i at grid cell
/// (i, j, k).
#[derive(Clone, Debug, PartialEq)]
pub struct Decomposition {
    grid: [usize; 3],
    lo: DVec3,
    hi: DVec3,
    width: DVec3,
}

impl Decomposition {
    /// The grid for `ranks` processes over `domain`, `given` by the scenario or chosen,
    /// refused when a rank would have no sub-box (a given grid of another size), when a
    /// sub-box would be thinner than `ghost_width` along a cut axis, or when there are more
    /// ranks than cells of the ghost width in the box.
    pub fn new(
        domain: &Domain,
        ranks: usize,
        given: Option<[usize; 3]>,
        ghost_width: f64,
    ) -> Result<Self, InvalidParameter> {
        let l = domain.lengths();
        let grid = match given {
            Some(grid) => check_given(grid, ranks, l, ghost_width)?,
            None => choose(ranks, l, ghost_width)?,
        };
        Ok(Decomposition {
            grid,
            lo: domain.lo,
            hi: domain.hi,
            width: l / DVec3::new(grid[0] as f64, grid[1] as f64, grid[2] as f64),
        })
    }

    /// Sub-boxes along x, y and z.
    pub fn grid(&self) -> [usize; 3] {
        self.grid
    }

    /// Number of ranks (sub-boxes).
    pub fn ranks(&self) -> usize {
        self.grid.iter().product()
    }

    /// The grid cell (i, j, k) of `rank`.
    fn cell(&self, rank: usize) -> [usize; 3] {
        let [px, py, _] = self.grid;
        [rank % px, (rank / px) % py, rank / (px * py)]
    }

    /// Lower and upper corner of `rank`'s sub-box (the last sub-box along an axis ends
    /// exactly at the box's upper face).
    pub fn sub_box(&self, rank: usize) -> (DVec3, DVec3) {
        let c = self.cell(rank);
        let (mut lo, mut hi) = (DVec3::ZERO, DVec3::ZERO);
        for axis in 0..3 {
            lo[axis] = self.lo[axis] + c[axis] as f64 * self.width[axis];
            hi[axis] = if c[axis] + 1 == self.grid[axis] {
                self.hi[axis]
            } else {
                self.lo[axis] + (c[axis] + 1) as f64 * self.width[axis]
            };
        }
        (lo, hi)
    }

    /// The rank whose sub-box holds `x` (positions outside the box, a sphere pressed into
    /// a wall, belong to the nearest sub-box).
    pub fn owner(&self, x: DVec3) -> usize {
        let mut c = [0usize; 3];
        for axis in 0..3 {
            let f = ((x[axis] - self.lo[axis]) / self.width[axis]).floor();
            c[axis] = (f.max(0.0) as usize).min(self.grid[axis] - 1);
        }
        (c[2] * self.grid[1] + c[1]) * self.grid[0] + c[0]
    }
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn check_given(
    grid: [usize; 3],
    ranks: usize,
    l: DVec3,
    ghost_width: f64,
) -> Result<[usize; 3], InvalidParameter> {
    let cells: usize = grid.iter().product();
    if grid.contains(&0) || cells != ranks {
        return Err(InvalidParameter::new(
            "run.ranks",
            format!("{grid:?}"),
            format!(
                "the grid has {cells} sub-boxes for {ranks} processes: every process needs \
                 exactly one (px × py × pz = {ranks}, each ≥ 1)"
            ),
        ));
    }
    if let Some(axis) = (0..3).find(|&a| grid[a] > 1 && l[a] / (grid[a] as f64) < ghost_width) {
        return Err(InvalidParameter::new(
            "run.ranks",
            format!("{grid:?}"),
            format!(
                "the sub-boxes would be {} thick along {}, thinner than the ghost width \
                 {ghost_width} (largest diameter + skin): at most {} along {}",
                l[axis] / grid[axis] as f64,
                AXES[axis],
                cells_along(l[axis], ghost_width),
                AXES[axis],
            ),
        ));
    }
    Ok(grid)
}

/// How many sub-boxes at least `ghost_width` thick fit along a length `l`.
fn cells_along(l: f64, ghost_width: f64) -> usize {
    ((l / ghost_width).floor() as usize).max(1)
}

/// The factorisation px py pz = `ranks` whose sub-boxes are all at least `ghost_width` thick
/// along cut axes and have the smallest ghost layer: the volume within `ghost_width` of a
/// sub-box across its cut faces, Π (w_a + 2 g [a cut]) − Π w_a for sub-box edges w and
/// ghost width g (ties: the first in the order px, then py, ascending).
fn choose(ranks: usize, l: DVec3, ghost_width: f64) -> Result<[usize; 3], InvalidParameter> {
    let fits = |p: usize, axis: usize| p == 1 || p <= cells_along(l[axis], ghost_width);
    let ghost_volume = |g: [usize; 3]| {
        let w = l / DVec3::new(g[0] as f64, g[1] as f64, g[2] as f64);
        let grown = (0..3)
            .map(|a| w[a] + if g[a] > 1 { 2.0 * ghost_width } else { 0.0 })
            .product::<f64>();
        grown - w.x * w.y * w.z
    };
    let mut best: Option<([usize; 3], f64)> = None;
    for px in (1..=ranks).filter(|p| ranks % p == 0) {
        for py in (1..=ranks / px).filter(|p| (ranks / px) % p == 0) {
            let g = [px, py, ranks / (px * py)];
            if (0..3).all(|a| fits(g[a], a)) {
                let s = ghost_volume(g);
                if best.is_none_or(|(_, b)| s < b) {
                    best = Some((g, s));
                }
            }
        }
    }
    if let Some((grid, _)) = best {
        return Ok(grid);
    }
    let cells: usize = (0..3).map(|a| cells_along(l[a], ghost_width)).product();
    let allowed = if ranks > cells {
        format!(
            "more processes than the {cells} cells of the ghost width {ghost_width} (largest \
             diameter + skin) the box {:?} holds",
            l.to_array()
        )
    } else {
        format!(
            "no grid of {ranks} sub-boxes each at least the ghost width {ghost_width} thick \
             fits the box {:?}; run on another number of processes or give [run] ranks",
            l.to_array()
        )
    };
    Err(InvalidParameter::new("processes", ranks, allowed))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn domain(l: [f64; 3]) -> Domain {
        Domain::new(DVec3::ZERO, DVec3::from_array(l), [true; 3], 0)
    }

    #[test]
    fn the_chosen_grid_has_the_thinnest_ghost_layer() {
        let choose = |l: [f64; 3], ranks| {
            Decomposition::new(&domain(l), ranks, None, 1.2)
                .unwrap()
                .grid()
        };
        assert_eq!(choose([40.0, 10.0, 10.0], 4), [4, 1, 1]);
        assert_eq!(choose([10.0, 40.0, 10.0], 4), [1, 4, 1]);
        assert_eq!(choose([10.0; 3], 1), [1, 1, 1]);
        // Slabs one wide would be thinner than the ghost width: 4 × 4 columns (ghost volume
        // 6.4² × 4 − 64 ≈ 100 per sub-box, against 119 for 8 × 2).
        assert_eq!(choose([16.0, 16.0, 4.0], 16), [4, 4, 1]);
    }

    #[test]
    fn sub_boxes_tile_the_box_and_own_their_points() {
        let d = Decomposition::new(&domain([9.0, 6.0, 3.0]), 6, Some([3, 2, 1]), 1.0).unwrap();
        let mut volume = 0.0;
        for r in 0..d.ranks() {
            let (lo, hi) = d.sub_box(r);
            volume += (hi - lo).x * (hi - lo).y * (hi - lo).z;
            assert_eq!(d.owner(0.5 * (lo + hi)), r);
            assert_eq!(d.owner(lo), r, "the lower faces belong to the sub-box");
        }
        assert!((volume - 162.0).abs() < 1e-12);
        assert_eq!(d.sub_box(5).1, DVec3::new(9.0, 6.0, 3.0));
        // Outside the box (a sphere pressed into a wall): the nearest sub-box.
        assert_eq!(d.owner(DVec3::new(-0.1, 7.0, 1.0)), 3);
    }

    #[test]
    fn bad_grids_are_refused_with_their_reason() {
        let d = domain([10.0; 3]);
        let e = Decomposition::new(&d, 4, Some([2, 1, 1]), 1.2).unwrap_err();
        assert!(e.to_string().contains("2 sub-boxes for 4 processes"), "{e}");
        let e = Decomposition::new(&d, 2, Some([2, 1, 0]), 1.2).unwrap_err();
        assert!(e.to_string().contains("run.ranks"), "{e}");
        let e = Decomposition::new(&d, 10, Some([10, 1, 1]), 1.2).unwrap_err();
        assert!(
            e.to_string().contains("thinner than the ghost width"),
            "{e}"
        );
        // 8 cells of width 4.5 in a 10³ box: 9 processes are more than cells.
        let e = Decomposition::new(&d, 9, None, 4.5).unwrap_err();
        assert!(
            e.to_string().contains("more processes than the 8 cells"),
            "{e}"
        );
        // 7 is prime and 7 sub-boxes of 10/7 < 1.5 do not fit along any axis.
        let e = Decomposition::new(&d, 7, None, 1.5).unwrap_err();
        assert!(e.to_string().contains("no grid of 7 sub-boxes"), "{e}");
    }
}
