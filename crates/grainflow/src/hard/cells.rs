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

/// An image of a neighbour cell: which periodic copy of it is adjacent.
#[derive(Clone, Copy, Debug, PartialEq)]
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
    /// cell included), with the periodic image of j's cell that is adjacent to `c`. With
    /// `layer = Some((axis, d))` only the cells at offset d along `axis` are visited (the
    /// layer a sphere gains by crossing into `c`; a whole sheared row is still visited whole).
    #[inline]
    pub fn for_each_neighbour(
        &self,
        c: [u32; 3],
        layer: Option<(usize, i64)>,
        mut f: impl FnMut(usize, Image),
    ) {
        let skip = |axis: usize, d: i64| layer.is_some_and(|(a, dl)| a == axis && d != dl);
        let n = self.n;
        let step = |a: usize, d: i64| -> Option<(u32, i8)> {
            let k = c[a] as i64 + d;
            if k < 0 {
                self.periodic[a].then_some(((k + n[a] as i64) as u32, -1))
            } else if k >= n[a] as i64 {
                self.periodic[a].then_some(((k - n[a] as i64) as u32, 1))
            } else {
                Some((k as u32, 0))
            }
        };
        for dz in -1..=1 {
            if skip(2, dz) {
                continue;
            }
            let Some((cz, wz)) = step(2, dz) else {
                continue;
            };
            for dy in -1..=1 {
                if skip(1, dy) {
                    continue;
                }
                let Some((cy, wy)) = step(1, dy) else {
                    continue;
                };
                let sheared = self.sheared && wy != 0;
                let mut visit = |cx: u32, wx: i8| {
                    let image = Image {
                        shift: [wx, wy, wz],
                        sheared,
                    };
                    let mut j = self.head[self.index([cx, cy, cz])];
                    while j != NONE {
                        f(j as usize, image);
                        j = self.next[j as usize];
                    }
                };
                if sheared {
                    for cx in 0..n[0] as u32 {
                        visit(cx, 0);
                    }
                } else {
                    for dx in -1..=1 {
                        if skip(0, dx) {
                            continue;
                        }
                        if let Some((cx, wx)) = step(0, dx) {
                            visit(cx, wx);
                        }
                    }
                }
            }
        }
    }
}
