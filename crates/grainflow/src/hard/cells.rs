//! Cell lists for the event engine: a regular grid of cells at least one largest diameter
//! wide, each sphere in exactly one cell, kept up to date by cell-crossing events (never
//! recomputed from positions, so round-off cannot make a sphere skip or flicker).
//!
//! Two spheres can only touch if their cells are neighbours, so a sphere is predicted
//! against the 27 cells around its own. Across a Lees–Edwards face (the y faces of a
//! sheared box) the neighbour row is shifted by the moving offset; instead of following
//! the shift, a sphere in the top or bottom cell row is predicted against the whole x row
//! of the three z layers on the other side, which stays correct however far the offset
//! moves (see [`Cells::for_each_neighbour`]).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::domain::Domain;

const NONE: u32 = u32::MAX;
/// Cells whose list heads [`Cells::for_each_neighbour`] reads before walking their lists:
/// the 27 of a stencil at once.
const HEAD_BATCH: usize = 27;

/// An image of a neighbour cell: which periodic copy of it is adjacent.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Image {
    /// Multiples of the box lengths to add to the neighbour's position (x, y, z); the x entry
    /// is unused when `sheared` is true.
    pub shift: [i8; 3],
    /// The neighbour lies across a Lees–Edwards face: its x image is chosen by the caller.
    pub sheared: bool,
}

/// The grid and the per-cell doubly linked lists of spheres.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Cells {
    /// Number of cells per axis.
    pub n: [usize; 3],
    /// Edge length of a cell per axis.
    pub size: DVec3,
    lo: DVec3,
    periodic: [bool; 3],
    sheared: bool,
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    /// Cell coordinates of every sphere.
    pub of: Vec<[u32; 3]>,
}

impl Cells {
    /// A grid over `domain` with cells at least `min_size` wide, holding spheres at `pos`.
    /// Errors (as a message) when a periodic axis has room for fewer than 3 cells.
    pub fn new(domain: &Domain, min_size: f64, pos: &[DVec3]) -> Result<Self, String> {
        let l = domain.lengths();
        // At most about 16 cells per sphere: a dilute gas in a huge box gets wider cells.
        let cap = 16.0 * pos.len() as f64 + 1000.0;
        let volume_cells = (l.x / min_size) * (l.y / min_size) * (l.z / min_size);
        let widen = (volume_cells / cap).cbrt().max(1.0);
        let mut n = [1usize; 3];
        for a in 0..3 {
            if domain.periodic[a] && l[a] < 3.0 * min_size {
                return Err(format!(
                    "periodic length {} along axis {a} is below 3 sphere diameters ({min_size})",
                    l[a]
                ));
            }
            let floor = if domain.periodic[a] { 3 } else { 1 };
            n[a] = ((l[a] / (min_size * widen)).floor() as usize).max(floor);
        }
        let size = DVec3::new(l.x / n[0] as f64, l.y / n[1] as f64, l.z / n[2] as f64);
        let mut cells = Cells {
            n,
            size,
            lo: domain.lo,
            periodic: domain.periodic,
            sheared: domain.lees_edwards.is_some(),
            head: vec![NONE; n[0] * n[1] * n[2]],
            next: vec![NONE; pos.len()],
            prev: vec![NONE; pos.len()],
            of: vec![[0; 3]; pos.len()],
        };
        for (i, x) in pos.iter().enumerate() {
            let c = cells.locate(*x);
            cells.insert(i, c);
        }
        Ok(cells)
    }

    /// Checks cells restored from a checkpoint against `fresh`, the grid
    /// [`Cells::new`] builds for the same domain and spheres: the same geometry, every
    /// sphere `i < n` in exactly one cell list (walked at most n steps, so a corrupted
    /// link cannot hang it) with consistent back links, the cell its `of` entry names, and
    /// its position `pos[i]` inside that cell (to 10⁻⁶ of a cell; beyond the outer faces
    /// of a closed axis, where the outer cells reach). The message names the first
    /// violation.
    pub(crate) fn validate(&self, fresh: &Cells, pos: &[DVec3]) -> Result<(), String> {
        let n = pos.len();
        let same_grid = self.n == fresh.n
            && self.size.to_array().map(f64::to_bits) == fresh.size.to_array().map(f64::to_bits)
            && self.lo.to_array().map(f64::to_bits) == fresh.lo.to_array().map(f64::to_bits)
            && self.periodic == fresh.periodic
            && self.sheared == fresh.sheared
            && self.head.len() == fresh.head.len();
        if !same_grid {
            return Err(format!(
                "cells: a grid of {:?} cells of {} where the box and spheres give {:?} of {}",
                self.n, self.size, fresh.n, fresh.size
            ));
        }
        if self.next.len() != n || self.prev.len() != n || self.of.len() != n {
            return Err(format!(
                "cells: {} next, {} previous links and {} cells for {n} spheres",
                self.next.len(),
                self.prev.len(),
                self.of.len()
            ));
        }
        let mut seen = vec![false; n];
        for (k, &first) in self.head.iter().enumerate() {
            let (mut j, mut prev, mut steps) = (first, NONE, 0);
            while j != NONE {
                let i = j as usize;
                steps += 1;
                if i >= n || seen[i] || steps > n {
                    return Err(format!(
                        "cells: cell {k} lists sphere {i} twice or out of range"
                    ));
                }
                let c = self.of[i];
                let named = (0..3).all(|a| (c[a] as usize) < self.n[a]) && self.index(c) == k;
                if !named || self.prev[i] != prev {
                    return Err(format!(
                        "cells: sphere {i} is listed in cell {k}, its record says {c:?}"
                    ));
                }
                let inside = (0..3).all(|a| {
                    let (lo, hi) = self.faces(c[a], a);
                    let tol = 1e-6 * self.size[a];
                    let outer_lo = !self.periodic[a] && c[a] == 0;
                    let outer_hi = !self.periodic[a] && c[a] as usize + 1 == self.n[a];
                    (outer_lo || pos[i][a] >= lo - tol) && (outer_hi || pos[i][a] <= hi + tol)
                });
                if !inside {
                    return Err(format!(
                        "cells: sphere {i} at {} is not in its cell {c:?}",
                        pos[i]
                    ));
                }
                seen[i] = true;
                (prev, j) = (j, self.next[i]);
            }
        }
        match seen.iter().position(|s| !s) {
            Some(i) => Err(format!("cells: sphere {i} is in no cell")),
            None => Ok(()),
        }
    }

    /// Cell coordinate of position `x` along `axis`, clamped into the grid.
    #[inline]
    pub fn coordinate(&self, x: f64, axis: usize) -> u32 {
        let k = ((x - self.lo[axis]) / self.size[axis]).floor();
        k.clamp(0.0, (self.n[axis] - 1) as f64) as u32
    }

    /// Cell of position `x`, clamped into the grid.
    pub fn locate(&self, x: DVec3) -> [u32; 3] {
        [
            self.coordinate(x.x, 0),
            self.coordinate(x.y, 1),
            self.coordinate(x.z, 2),
        ]
    }

    #[inline]
    fn index(&self, c: [u32; 3]) -> usize {
        (c[2] as usize * self.n[1] + c[1] as usize) * self.n[0] + c[0] as usize
    }

    /// Puts sphere `i` into cell `c`.
    pub fn insert(&mut self, i: usize, c: [u32; 3]) {
        let k = self.index(c);
        let h = self.head[k];
        self.next[i] = h;
        self.prev[i] = NONE;
        if h != NONE {
            self.prev[h as usize] = i as u32;
        }
        self.head[k] = i as u32;
        self.of[i] = c;
    }

    /// Takes sphere `i` out of its cell.
    pub fn remove(&mut self, i: usize) {
        let (p, nx) = (self.prev[i], self.next[i]);
        if p == NONE {
            let k = self.index(self.of[i]);
            self.head[k] = nx;
        } else {
            self.next[p as usize] = nx;
        }
        if nx != NONE {
            self.prev[nx as usize] = p;
        }
    }

    /// Lower and upper face of cell coordinate `c` along `axis`.
    #[inline]
    pub fn faces(&self, c: u32, axis: usize) -> (f64, f64) {
        let lo = self.lo[axis] + c as f64 * self.size[axis];
        (lo, lo + self.size[axis])
    }

    /// Whether a face crossing of cell coordinate `c` along `axis` leads anywhere (false
    /// at the outer faces of a closed axis: walls are there).
    #[inline]
    pub fn can_cross(&self, c: u32, axis: usize, up: bool) -> bool {
        self.periodic[axis]
            || if up {
                (c as usize) + 1 < self.n[axis]
            } else {
                c > 0
            }
    }

    /// True when sphere cell row `cy` borders a Lees–Edwards face.
    #[inline]
    pub fn on_sheared_face(&self, cy: u32) -> bool {
        self.sheared && (cy == 0 || cy as usize + 1 == self.n[1])
    }

    /// Calls `f(j, image)` for every sphere j in the neighbour cells of cell `c` (its own
    /// cell included), with the periodic image of j's cell that is adjacent to `c`; see
    /// [`Cells::for_each_neighbour_cell`] for `layer` and the order.
    pub fn for_each_neighbour(
        &self,
        c: [u32; 3],
        layer: Option<(usize, i64)>,
        mut f: impl FnMut(usize, Image),
    ) {
        // Two passes over the stencil, HEAD_BATCH cells at a time: the first reads the cells'
        // list heads one after another, so their cache misses (a 27-cell stencil touches 9
        // rows of the grid, far apart in memory once the grid outgrows the caches) are in
        // flight together; the second walks the lists. One pass would wait for each head in
        // turn before the walk that depends on it.
        let mut batch = [(NONE, Image::default()); HEAD_BATCH];
        let mut filled = 0;
        let mut walk = |batch: &[(u32, Image)]| {
            for &(head, image) in batch {
                let mut j = head;
                while j != NONE {
                    f(j as usize, image);
                    j = self.next[j as usize];
                }
            }
        };
        self.for_each_neighbour_cell(c, layer, |cell, image| {
            batch[filled] = (self.head[cell], image);
            filled += 1;
            if filled == HEAD_BATCH {
                walk(&batch);
                filled = 0;
            }
        });
        walk(&batch[..filled]);
    }

    #[inline(always)]
    pub fn for_each_neighbour_cell(
        &self,
        c: [u32; 3],
        layer: Option<(usize, i64)>,
        mut f: impl FnMut(usize, Image),
    ) {
        let [xs, ys, zs] = [0, 1, 2].map(|axis| self.stencil_axis(c[axis], axis, layer));
        let (nx, ny) = (self.n[0], self.n[1]);
        for &(cz, wz) in zs.as_slice() {
            for &(cy, wy) in ys.as_slice() {
                let row = (cz as usize * ny + cy as usize) * nx;
                let sheared = self.sheared && wy != 0;
                // One call site for `f`, so that the compiler inlines it.
                let cells_in_row = if sheared { nx } else { xs.len };
                for k in 0..cells_in_row {
                    let (cx, wx) = if sheared {
                        (k as u32, 0)
                    } else {
                        xs.entries[k]
                    };
                    let image = Image {
                        shift: [wx, wy, wz],
                        sheared,
                    };
                    f(row + cx as usize, image);
                }
            }
        }
    }

    /// The neighbour coordinates of cell coordinate `c` along `axis` (offsets −1, 0, +1 in
    /// that order, those outside a closed axis left out, only the layer's offset when
    /// `layer` names this axis), each with the image shift (−1, 0, +1 box lengths) that
    /// makes it adjacent.
    #[inline]
    fn stencil_axis(&self, c: u32, axis: usize, layer: Option<(usize, i64)>) -> AxisStencil {
        let n = self.n[axis] as i64;
        let mut s = AxisStencil::default();
        for d in -1..=1 {
            if layer.is_some_and(|(a, dl)| a == axis && d != dl) {
                continue;
            }
            let k = c as i64 + d;
            let (k, w) = if k < 0 {
                (k + n, -1)
            } else if k >= n {
                (k - n, 1)
            } else {
                (k, 0)
            };
            if w == 0 || self.periodic[axis] {
                s.entries[s.len] = (k as u32, w);
                s.len += 1;
            }
        }
        s
    }
}

/// Up to three (cell coordinate, image shift) entries of one axis of a stencil.
#[derive(Clone, Copy, Default)]
struct AxisStencil {
    entries: [(u32, i8); 3],
    len: usize,
}

impl AxisStencil {
    #[inline]
    fn as_slice(&self) -> &[(u32, i8)] {
        &self.entries[..self.len]
    }
}
