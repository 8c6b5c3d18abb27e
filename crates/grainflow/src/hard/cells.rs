//! Cell lists for the event engine: a regular grid of cells at least one largest diameter
//! wide, each sphere in exactly one cell, kept up to date by cell-crossing events (never
//! recomputed from positions, so round-off cannot make a sphere skip or flicker).
//!
//! Two spheres can only touch if their cells are neighbours, so a sphere is predicted
//! against the 27 cells around its own.
//!
//! **Sheared boxes: cells that deform with the flow.** In Lees–Edwards shear a sphere at
//! height y streams at γ̇ (y − y_c): in cells fixed in the laboratory it would cross
//! γ̇ |y − y_c| / w cells per unit time, a rate that grows with the box and, in a big box,
//! dwarfs the collisions. So in a sheared box the cells' x faces tilt with the flow: a
//! sphere's column is set by its flow coordinate s = x − ε(t) (y − y_c), with the tilt
//! ε(t) = ε₀ + γ̇ (t − t₀) rising with the strain about the box's middle height y_c (where
//! the mean flow γ̇ (y − y_c) is at rest), and a sphere crosses x faces only through its
//! motion relative to the mean flow (s is quadratic in time: ṡ = v_x − ε v_y −
//! γ̇ (y − y_c), s̈ = g_x − 2γ̇ v_y; gravity along y is refused). The tilt stays within
//! ±[`TILT_MAX`]: when it reaches the bound the grid *flips* to the other end, every sphere
//! is filed afresh and predicted again (once per unit strain). The x faces are at most
//! √(1 + ε²) closer than their spacing, so columns are that much wider than a diameter.
//!
//! The tilt is chosen at each flip so that across the sheared y faces the image of a
//! column is a whole number of columns away: the image of a sphere above the top face is
//! shifted by the Lees–Edwards offset δ(t) in x, so by δ − ε L_y in s, and δ and ε L_y grow
//! at the same rate γ̇ L_y. With δ − ε₀ L_y a multiple m of the column width at the flip,
//! it stays that multiple until the next: a sphere in the top row meets the bottom row's
//! columns shifted by m, through a 27-cell stencil like any other (see
//! [`Cells::for_each_neighbour_cell`]).

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::domain::Domain;

const NONE: u32 = u32::MAX;
/// Largest |tilt| of the x faces of a sheared grid (see the module doc).
pub const TILT_MAX: f64 = 0.5;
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
    /// How the x faces tilt with the flow (none without Lees–Edwards shear).
    tilt: Tilt,
    /// The height the tilt turns about: the box's middle, where the mean flow is at rest.
    pivot: f64,
    head: Vec<u32>,
    next: Vec<u32>,
    prev: Vec<u32>,
    /// Cell coordinates of every sphere.
    pub of: Vec<[u32; 3]>,
}

/// The tilt of a sheared grid's x faces: ε(t) = `at` + `rate` (t − `time`), and the
/// whole number of columns by which the image of a column across the top face is shifted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
struct Tilt {
    at: f64,
    time: f64,
    rate: f64,
    face_shift: u32,
}

impl Tilt {
    /// The tilt to start from at time `t` in `domain` (Lees–Edwards, or none), for
    /// columns `width` wide, `columns` of them: at the end of ±[`TILT_MAX`] it moves away
    /// from, with the image shift across the sheared face a whole number of columns.
    fn aligned(domain: &Domain, width: f64, columns: usize, t: f64) -> Self {
        let Some(le) = domain.lees_edwards else {
            return Tilt::default();
        };
        let ly = domain.lengths().y;
        // ε = (δ − m w) / L_y for a whole m, just inside the bound it starts from.
        let m = if le.shear_rate >= 0.0 {
            ((le.offset + TILT_MAX * ly) / width).floor()
        } else {
            ((le.offset - TILT_MAX * ly) / width).ceil()
        };
        let at = (le.offset - m * width) / ly;
        Tilt {
            at,
            time: t,
            rate: le.shear_rate,
            face_shift: (m as i64).rem_euclid(columns as i64) as u32,
        }
    }

    #[inline]
    fn at(&self, t: f64) -> f64 {
        self.at + self.rate * (t - self.time)
    }
}

impl Cells {
    /// An empty grid over `domain` for `spheres` spheres with cells at least `min_size`
    /// wide (x columns of a sheared box √(1 + [`TILT_MAX`]²) times that), its tilt set at
    /// time `t`; [`Cells::refill`] files the spheres. Errors (as a message) when a periodic
    /// axis has room for fewer than 3 cells.
    pub fn new(domain: &Domain, min_size: f64, spheres: usize, t: f64) -> Result<Self, String> {
        let l = domain.lengths();
        let sheared = domain.lees_edwards.is_some();
        // At most about 16 cells per sphere: a dilute gas in a huge box gets wider cells.
        let cap = 16.0 * spheres as f64 + 1000.0;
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
            let tilted = if sheared && a == 0 {
                (1.0 + TILT_MAX * TILT_MAX).sqrt()
            } else {
                1.0
            };
            n[a] = ((l[a] / (min_size * widen * tilted)).floor() as usize).max(floor);
        }
        let size = DVec3::new(l.x / n[0] as f64, l.y / n[1] as f64, l.z / n[2] as f64);
        Ok(Cells {
            n,
            size,
            lo: domain.lo,
            periodic: domain.periodic,
            sheared,
            tilt: Tilt::aligned(domain, size.x, n[0], t),
            pivot: domain.centre().y,
            head: vec![NONE; n[0] * n[1] * n[2]],
            next: vec![NONE; spheres],
            prev: vec![NONE; spheres],
            of: vec![[0; 3]; spheres],
        })
    }

    /// Empties the cells and files the spheres at positions `pos` (sphere i the i-th)
    /// afresh at time `t`, by their flow coordinate (see the module doc): a caller that
    /// keeps its own positions moves each to [`Cells::nearest_image`] of its cell.
    pub fn refill(&mut self, pos: impl IntoIterator<Item = DVec3>, t: f64) {
        self.head.fill(NONE);
        for (i, x) in pos.into_iter().enumerate() {
            let c = self.locate(x, t);
            self.insert(i, c);
        }
    }

    /// The period along x (the flow coordinate's too).
    #[inline]
    fn period_x(&self) -> f64 {
        self.size.x * self.n[0] as f64
    }

    /// The flow coordinate s of position `x` at time `t` (x itself without shear).
    #[inline]
    fn flow_position(&self, x: DVec3, t: f64) -> f64 {
        self.flow_coordinate(x, DVec3::ZERO, DVec3::ZERO, t).0
    }

    /// Flips a sheared grid's tilt to the end it moves away from, at time `t` in `domain`
    /// (where the tilt reached [`Cells::next_flip`]); the caller refills the cells.
    pub fn flip(&mut self, domain: &Domain, t: f64) {
        self.tilt = Tilt::aligned(domain, self.size.x, self.n[0], t);
    }

    /// When the tilt reaches its bound (∞ without shear).
    pub fn next_flip(&self) -> f64 {
        let Tilt { at, time, rate, .. } = self.tilt;
        if rate > 0.0 {
            time + (TILT_MAX - at) / rate
        } else if rate < 0.0 {
            time + (-TILT_MAX - at) / rate
        } else {
            f64::INFINITY
        }
    }

    /// The flow coordinate s of position `x` at time `t`, and its first and second time
    /// derivatives for velocity `v` under gravity `g` (no y component): what the x faces
    /// are measured in. Without shear, x itself.
    #[inline]
    pub fn flow_coordinate(&self, x: DVec3, v: DVec3, g: DVec3, t: f64) -> (f64, f64, f64) {
        if !self.sheared {
            return (x.x, v.x, g.x);
        }
        let (eps, rate) = (self.tilt.at(t), self.tilt.rate);
        let h = x.y - self.pivot;
        (
            x.x - eps * h,
            v.x - eps * v.y - rate * h,
            g.x - 2.0 * rate * v.y,
        )
    }

    /// `x` moved by whole box lengths along x so that its flow coordinate at time `t` is
    /// nearest the middle of column `c[0]` (unchanged without shear, where positions stay in
    /// the box).
    pub fn nearest_image(&self, mut x: DVec3, c: [u32; 3], t: f64) -> DVec3 {
        if self.sheared {
            let (lx, s) = (self.period_x(), self.flow_position(x, t));
            let middle = self.lo.x + (f64::from(c[0]) + 0.5) * self.size.x;
            x.x += ((middle - s) / lx).round() * lx;
        }
        x
    }

    /// The column that a sphere in column `cx` enters when it passes through the sheared
    /// top face (`up`) or bottom face: m columns back or forward (see the module doc).
    pub fn column_through_sheared_face(&self, cx: u32, up: bool) -> u32 {
        let (n, m) = (self.n[0] as i64, i64::from(self.tilt.face_shift));
        let shift = if up { -m } else { m };
        (i64::from(cx) + shift).rem_euclid(n) as u32
    }

    /// Checks cells restored from a checkpoint against `fresh`, the grid
    /// [`Cells::new`] builds for the same domain and spheres: the same geometry, every
    /// sphere `i < n` in exactly one cell list (walked at most n steps, so a corrupted
    /// link cannot hang it) with consistent back links, the cell its `of` entry names, and
    /// its position `pos[i]` at time `t` inside that cell (to 10⁻⁶ of a cell; beyond the
    /// outer faces of a closed axis, where the outer cells reach); in a sheared `domain`,
    /// the tilt within ±[`TILT_MAX`] at the shear rate, set no later than `t`, with the
    /// image across the sheared face a whole number of columns away (to 10⁻⁶ of a column).
    /// The message names the first violation.
    pub(crate) fn validate(
        &self,
        fresh: &Cells,
        domain: &Domain,
        pos: &[DVec3],
        t: f64,
    ) -> Result<(), String> {
        let n = pos.len();
        let same_grid = self.n == fresh.n
            && self.size.to_array().map(f64::to_bits) == fresh.size.to_array().map(f64::to_bits)
            && self.lo.to_array().map(f64::to_bits) == fresh.lo.to_array().map(f64::to_bits)
            && self.periodic == fresh.periodic
            && self.sheared == fresh.sheared
            && self.pivot.to_bits() == fresh.pivot.to_bits()
            && self.head.len() == fresh.head.len();
        if !same_grid {
            return Err(format!(
                "cells: a grid of {:?} cells of {} where the box and spheres give {:?} of {}",
                self.n, self.size, fresh.n, fresh.size
            ));
        }
        if let Some(le) = domain.lees_edwards {
            let Tilt {
                time, face_shift, ..
            } = self.tilt;
            let (eps, w) = (self.tilt.at(t), self.size.x);
            let lx = self.period_x();
            let misfit =
                (le.offset - eps * domain.lengths().y - f64::from(face_shift) * w).rem_euclid(lx);
            let aligned = misfit.min(lx - misfit) <= 1e-6 * w;
            if !(eps.abs() <= TILT_MAX * (1.0 + 1e-12)
                && time <= t
                && self.tilt.rate.to_bits() == le.shear_rate.to_bits()
                && (face_shift as usize) < self.n[0]
                && aligned)
            {
                return Err(format!(
                    "cells: a tilt {eps} (set at t = {time}, rate {}, image shift {face_shift} \
                     columns) that the shear and the offset {} do not give",
                    self.tilt.rate, le.offset
                ));
            }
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
                let s = self.flow_position(pos[i], t);
                let inside = (0..3).all(|a| {
                    let (lo, hi) = self.faces(c[a], a);
                    let tol = 1e-6 * self.size[a];
                    let outer_lo = !self.periodic[a] && c[a] == 0;
                    let outer_hi = !self.periodic[a] && c[a] as usize + 1 == self.n[a];
                    let x = if a == 0 { s } else { pos[i][a] };
                    (outer_lo || x >= lo - tol) && (outer_hi || x <= hi + tol)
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
    fn coordinate(&self, x: f64, axis: usize) -> u32 {
        self.coordinate_from_lo(x - self.lo[axis], axis)
    }

    /// Cell coordinate at distance `from_lo` above the grid's lower face along `axis`,
    /// clamped into the grid.
    #[inline]
    fn coordinate_from_lo(&self, from_lo: f64, axis: usize) -> u32 {
        let k = (from_lo / self.size[axis]).floor();
        k.clamp(0.0, (self.n[axis] - 1) as f64) as u32
    }

    /// Cell of position `x` at time `t`, clamped into the grid; in a sheared box the
    /// column of its flow coordinate, taken round the periodic x axis.
    pub fn locate(&self, x: DVec3, t: f64) -> [u32; 3] {
        let column = if self.sheared {
            let (lx, s) = (self.period_x(), self.flow_position(x, t));
            self.coordinate_from_lo((s - self.lo.x).rem_euclid(lx), 0)
        } else {
            self.coordinate(x.x, 0)
        };
        [column, self.coordinate(x.y, 1), self.coordinate(x.z, 2)]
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

    /// Lower and upper face of cell coordinate `c` along `axis` (along x in the flow
    /// coordinate, [`Cells::flow_coordinate`]).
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

    /// Calls `f(cell, image)` for every neighbour cell of cell `c` (its own included), by
    /// index, with the periodic image of it that is adjacent to `c`: z outermost, then y,
    /// then x, each from −1 to +1. With `layer = Some((axis, d))` only the cells at offset d
    /// along `axis` are visited (the layer a sphere gains by crossing into `c`). A
    /// neighbour row across a sheared face is visited in the columns its image puts beside
    /// `c` (m columns along, see the module doc), marked `sheared`.
    ///
    /// The stencil is built per axis (at most three coordinates with their image shift), so
    /// a cell costs one index computation: this runs once per prediction, the members'
    /// loop of the caller once per neighbour sphere.
    #[inline(always)]
    pub fn for_each_neighbour_cell(
        &self,
        c: [u32; 3],
        layer: Option<(usize, i64)>,
        mut f: impl FnMut(usize, Image),
    ) {
        let [xs, ys, zs] = [0, 1, 2].map(|axis| self.stencil_axis(c[axis], axis, layer));
        // Across a sheared face the image columns are m columns along (see the module doc);
        // their x image is chosen by the caller, so the shift entry is unused there.
        let [xs_above, xs_below] = [true, false].map(|up| {
            if self.sheared {
                self.stencil_axis(self.column_through_sheared_face(c[0], up), 0, layer)
            } else {
                xs
            }
        });
        let (nx, ny) = (self.n[0], self.n[1]);
        for &(cz, wz) in zs.as_slice() {
            for &(cy, wy) in ys.as_slice() {
                let row = (cz as usize * ny + cy as usize) * nx;
                let sheared = self.sheared && wy != 0;
                let columns = match (sheared, wy > 0) {
                    (false, _) => &xs,
                    (true, true) => &xs_above,
                    (true, false) => &xs_below,
                };
                for &(cx, wx) in columns.as_slice() {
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
