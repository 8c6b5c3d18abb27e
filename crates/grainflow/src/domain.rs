//! The simulation box: periodic axes, walls and meshes ([`crate::boundary`]), gravity and Lees–Edwards
//! shear.
//!
//! The boundary condition is a value handed to whoever needs distances (after jax-md's
//! `displacement`/`wrap` pair): both engines ask the [`Domain`] for the nearest-image
//! separation of two spheres and for the wrapped position of a sphere that left the box.
//!
//! Shear convention (docs/conventions.md §2): flow along x, gradient along y, u_x = γ̇ (y − y_c).
//! The image box above (+y) is shifted by +[`LeesEdwards::offset`] in x and moves with
//! +γ̇ L_y; a sphere leaving through the top face re-enters at the bottom with x reduced by
//! the offset and v_x reduced by γ̇ L_y.

use crate::boundary::{Mesh, Plane, Wall};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Lees–Edwards sliding-brick images for simple shear in the x–y plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LeesEdwards {
    /// Shear rate γ̇.
    pub shear_rate: f64,
    /// Current x shift of the image box above, in [0, L_x).
    pub offset: f64,
}

/// The nearest-image separation of two spheres.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Separation {
    /// x_b − x_a for the nearest image of b.
    pub delta: DVec3,
    /// Velocity to add to v_b for the image used (non-zero only across a sheared face).
    pub image_velocity: DVec3,
}

/// The nearest-image rule of a [`Domain`] in the form a force loop wants: periods
/// precomputed, infinite along closed axes (so no axis needs a branch on `periodic`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Images {
    period: DVec3,
    half: DVec3,
    offset: f64,
    jump: f64,
    sheared: bool,
}

impl Images {
    /// Nearest-image separation x_b − x_a and the velocity of the image used (see
    /// [`Domain::separation`]). Comparisons rather than `round`, which is a library call
    /// on baseline x86-64 and was a sixth of the force loop's time.
    #[inline(always)]
    pub fn separation(&self, xa: DVec3, xb: DVec3) -> Separation {
        let mut d = xb - xa;
        let mut image_velocity = DVec3::ZERO;
        let k = nearest_image(&mut d.y, self.period.y, self.half.y);
        if k != 0.0 && self.sheared {
            // The shift can take d.x up to two lengths out: bring it back once here.
            d.x -= k * self.offset;
            nearest_image(&mut d.x, self.period.x, self.half.x);
            image_velocity.x = -k * self.jump;
        }
        nearest_image(&mut d.x, self.period.x, self.half.x);
        nearest_image(&mut d.z, self.period.z, self.half.z);
        Separation {
            delta: d,
            image_velocity,
        }
    }

    /// The event engine's candidates for a neighbour across a sheared y face, `wy` = ±1
    /// image rows up: its separation `d` (y and z images already added) shifted by
    /// wy × offset in x and rounded to the nearest x image, with the x repeats one period
    /// either side, and the relative velocity `dv` plus the image's wy γ̇ L_y in x
    /// (docs/conventions.md §2). Needs x periodic, as Lees–Edwards shear does.
    #[inline]
    pub fn sheared_repeats(&self, mut d: DVec3, mut dv: DVec3, wy: f64) -> ([DVec3; 3], DVec3) {
        let lx = self.period.x;
        d.x += wy * self.offset;
        d.x -= (d.x / lx).round() * lx;
        dv.x += wy * self.jump;
        (
            [-1.0, 0.0, 1.0].map(|k| d + DVec3::new(k * lx, 0.0, 0.0)),
            dv,
        )
    }
}

/// The wrap rule of a [`Domain`] as a value a hot loop keeps in registers (see
/// [`Domain::wrap`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrapping {
    lo: DVec3,
    hi: DVec3,
    length: DVec3,
    periodic: [bool; 3],
    lees_edwards: Option<LeesEdwards>,
}

impl Wrapping {
    /// See [`Domain::wrap`].
    #[inline(always)]
    pub fn wrap(&self, x: &mut DVec3, v: &mut DVec3) {
        let (lo, hi, l) = (self.lo, self.hi, self.length);
        if self.periodic[1] {
            let k = into_interval(&mut x.y, lo.y, hi.y, l.y);
            if k != 0.0 {
                if let Some(le) = self.lees_edwards {
                    x.x -= k * le.offset;
                    v.x -= k * le.shear_rate * l.y;
                    into_interval(&mut x.x, lo.x, hi.x, l.x);
                }
            }
        }
        if self.periodic[0] {
            into_interval(&mut x.x, lo.x, hi.x, l.x);
        }
        if self.periodic[2] {
            into_interval(&mut x.z, lo.z, hi.z, l.z);
        }
    }
}

/// The box, its boundaries and the body force.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Lower corner.
    pub lo: DVec3,
    /// Upper corner.
    pub hi: DVec3,
    /// Which axes wrap around.
    pub periodic: [bool; 3],
    /// Walls: [`Domain::new`] puts a [`Plane`] on both faces of every non-periodic axis; a
    /// scenario's `[[walls]]` follow.
    pub walls: Vec<Wall>,
    /// Triangle-mesh walls (soft engine only), after `walls` in the loads' order.
    pub meshes: Vec<Mesh>,
    /// Gravitational acceleration.
    pub gravity: DVec3,
    /// Simple shear through sliding images (requires x and y periodic).
    pub lees_edwards: Option<LeesEdwards>,
    /// The walls whose loads are reported as thermo columns: (index into the wall loads,
    /// which list `walls` and then `meshes`; column prefix), e.g. `(4, "drum")` gives
    /// `drum_fx` … `drum_tz`. The scenario's `[[walls]]`, not the box's face planes.
    pub reported_walls: Vec<(usize, String)>,
}

impl Domain {
    /// A box with the given periodic axes and a wall of material `wall_material` on both
    /// faces of every other axis.
    pub fn new(lo: DVec3, hi: DVec3, periodic: [bool; 3], wall_material: u16) -> Self {
        let mut walls = Vec::new();
        for axis in 0..3 {
            if !periodic[axis] {
                for (side, point) in [(-1.0, lo), (1.0, hi)] {
                    // The normal into the box is minus the outward axis direction `side`.
                    let mut outward = DVec3::ZERO;
                    outward[axis] = side;
                    walls.push(Wall::Plane(Plane::new(point, -outward, wall_material)));
                }
            }
        }
        Domain {
            lo,
            hi,
            periodic,
            walls,
            meshes: Vec::new(),
            gravity: DVec3::ZERO,
            lees_edwards: None,
            reported_walls: Vec::new(),
        }
    }

    /// Edge lengths of the box.
    pub fn lengths(&self) -> DVec3 {
        self.hi - self.lo
    }

    /// Volume of the box.
    pub fn volume(&self) -> f64 {
        let l = self.lengths();
        l.x * l.y * l.z
    }

    /// Centre of the box.
    pub fn centre(&self) -> DVec3 {
        0.5 * (self.lo + self.hi)
    }

    /// Shear rate γ̇ (0 without Lees–Edwards images).
    pub fn shear_rate(&self) -> f64 {
        self.lees_edwards.map_or(0.0, |le| le.shear_rate)
    }

    /// Streaming velocity u(x) = γ̇ (y − y_c) x̂ of simple shear (zero without shear).
    pub fn streaming_velocity(&self, x: DVec3) -> DVec3 {
        DVec3::new(self.shear_rate() * (x.y - self.centre().y), 0.0, 0.0)
    }

    /// Nearest-image separation x_b − x_a. Valid for positions inside the box (as the
    /// engines keep them) when every periodic length exceeds twice the largest interaction
    /// range, which the scenario builder checks. Hot loops take [`Domain::images`] once
    /// and call [`Images::separation`] instead.
    #[inline]
    pub fn separation(&self, xa: DVec3, xb: DVec3) -> Separation {
        self.images().separation(xa, xb)
    }

    /// The periodic images with the box lengths precomputed, for a hot loop.
    #[inline]
    pub fn images(&self) -> Images {
        let l = self.lengths();
        let mut period = DVec3::INFINITY;
        for axis in 0..3 {
            if self.periodic[axis] {
                period[axis] = l[axis];
            }
        }
        let (offset, jump) = self
            .lees_edwards
            .map_or((0.0, 0.0), |le| (le.offset, le.shear_rate * l.y));
        Images {
            period,
            half: 0.5 * period,
            offset,
            jump,
            sheared: self.lees_edwards.is_some(),
        }
    }

    /// Brings a position back into the box along periodic axes, applying the Lees–Edwards
    /// shift and velocity jump when it crosses a sheared face. The sphere must have moved
    /// less than a box length since it was last inside (far more than a step allows). Hot
    /// loops take [`Domain::wrapping`] once and call [`Wrapping::wrap`] instead.
    #[inline]
    pub fn wrap(&self, x: &mut DVec3, v: &mut DVec3) {
        self.wrapping().wrap(x, v);
    }

    /// The wrap rule with the box lengths precomputed, for a hot loop.
    #[inline]
    pub fn wrapping(&self) -> Wrapping {
        Wrapping {
            lo: self.lo,
            hi: self.hi,
            length: self.lengths(),
            periodic: self.periodic,
            lees_edwards: self.lees_edwards,
        }
    }

    /// Moves a sphere that leaves the box through the upper (`up`) or lower face of periodic
    /// `axis` to the opposite face: x[axis] ∓= L. Through a sheared y face it also re-enters
    /// shifted by ∓offset in x (brought back into [lo.x, hi.x)) with v_x ∓= γ̇ L_y
    /// (docs/conventions.md §2), and the result is true (x.x changed).
    pub fn wrap_through_face(&self, x: &mut DVec3, v: &mut DVec3, axis: usize, up: bool) -> bool {
        let l = self.lengths();
        let sign = if up { -1.0 } else { 1.0 };
        x[axis] += sign * l[axis];
        let (1, Some(le)) = (axis, self.lees_edwards) else {
            return false;
        };
        x.x += sign * le.offset;
        x.x -= ((x.x - self.lo.x) / l.x).floor() * l.x;
        v.x += sign * le.shear_rate * l.y;
        true
    }

    /// The x cell columns `lo..=hi` (unwrapped) that a cell stencil around column `ci`
    /// reaches in the image row `crossing` rows away (+1 above the top face, −1 below the
    /// bottom, 0 inside the box), for cells `width` wide in x: ci ± 1, except across a
    /// sheared face, where the image of column m sits at m + crossing × offset/width and the
    /// window widens by one column.
    pub fn stencil_columns(&self, ci: usize, crossing: f64, width: f64) -> (i64, i64) {
        match self.lees_edwards {
            Some(le) if crossing != 0.0 => {
                let shift = crossing * (le.offset / width);
                (
                    (ci as f64 - 1.0 - shift).floor() as i64,
                    (ci as f64 + 1.0 - shift).floor() as i64 + 1,
                )
            }
            _ => (ci as i64 - 1, ci as i64 + 1),
        }
    }

    /// Advances the Lees–Edwards offset by a time `dt`.
    pub fn advance(&mut self, dt: f64) {
        let lx = self.lengths().x;
        let ly = self.lengths().y;
        if let Some(le) = self.lees_edwards.as_mut() {
            le.offset = (le.offset + le.shear_rate * ly * dt).rem_euclid(lx);
        }
    }
}

/// Replaces `d` by its nearest periodic image for a period `l`, given |d| < 1.5 l (true
/// for two positions inside the box), and returns how many periods were removed (+1 when
/// `d` was above +l/2). One compare-and-branch on |d| for the common case (no image) keeps
/// the force loop cheap.
#[inline(always)]
fn nearest_image(d: &mut f64, l: f64, half: f64) -> f64 {
    if d.abs() <= half {
        0.0
    } else if *d > 0.0 {
        *d -= l;
        1.0
    } else {
        *d += l;
        -1.0
    }
}

/// Moves `x` into [lo, hi) by one period `l` if it is out (it moved less than a box length
/// since it was last inside), returning how many periods were removed.
#[inline(always)]
fn into_interval(x: &mut f64, lo: f64, hi: f64, l: f64) -> f64 {
    let k = if *x >= hi {
        *x -= l;
        1.0
    } else if *x < lo {
        *x += l;
        -1.0
    } else {
        return 0.0;
    };
    // Round-off can leave lo − tiny + l == hi; keep the half-open interval.
    if *x >= hi {
        *x = lo;
    }
    k
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheared_box() -> Domain {
        let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        d.lees_edwards = Some(LeesEdwards {
            shear_rate: 0.5,
            offset: 3.0,
        });
        d
    }

    #[test]
    fn separation_across_sheared_face_uses_shifted_image() {
        let d = sheared_box();
        // b near the top, a near the bottom: b's image below is at x − offset.
        let s = d.separation(DVec3::new(5.0, 0.5, 5.0), DVec3::new(8.0, 9.5, 5.0));
        assert!((s.delta - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-12);
        assert_eq!(s.image_velocity, DVec3::new(-5.0, 0.0, 0.0));
    }

    #[test]
    fn wrap_applies_shift_and_velocity_jump() {
        let d = sheared_box();
        let mut x = DVec3::new(1.0, 10.2, 5.0);
        let mut v = DVec3::new(2.5, 0.1, 0.0);
        d.wrap(&mut x, &mut v);
        assert!((x - DVec3::new(8.0, 0.2, 5.0)).length() < 1e-12);
        assert!((v - DVec3::new(-2.5, 0.1, 0.0)).length() < 1e-12);
    }

    #[test]
    fn wrapped_image_keeps_the_same_separation() {
        let d = sheared_box();
        let a = DVec3::new(4.0, 0.4, 2.0);
        let mut b = DVec3::new(6.0, 10.3, 2.0);
        let before = d.separation(a, b).delta;
        let mut v = DVec3::ZERO;
        d.wrap(&mut b, &mut v);
        let after = d.separation(a, b).delta;
        assert!((before - after).length() < 1e-12);
    }

    #[test]
    fn walls_on_closed_axes_only() {
        let d = Domain::new(DVec3::ZERO, DVec3::ONE, [true, true, false], 1);
        assert_eq!(d.walls.len(), 2);
        let c = d.walls[0].contact(DVec3::new(0.5, 0.5, 0.2), 0.25);
        assert_eq!(c.normal, DVec3::new(0.0, 0.0, -1.0));
        assert!((c.overlap - 0.05).abs() < 1e-12);
        assert!((d.walls[1].gap(DVec3::new(0.5, 0.5, 0.9)) - 0.1).abs() < 1e-12);
    }
}
