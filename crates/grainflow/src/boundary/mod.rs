//! Walls as objects: contact partners of infinite mass and infinite radius (a wall counts as
//! infinite, so R* = R and m* = m against it; docs/conventions.md §1), each using the contact
//! law of its material.
//!
//! A [`Wall`] is an enum over wall types, one file each: an infinite [`Plane`], a finite
//! [`Rectangle`] (touched on either side, on its face, edges and corners), a [`Cylinder`]
//! (spheres inside a drum or outside a core, optionally of finite length) and a [`Cone`]
//! (the inner surface of a frustum, a hopper's funnel). [`Domain::new`](crate::Domain::new)
//! closes every non-periodic face of the box with a plane; a scenario's `[[walls]]` come
//! after those. Every wall moves rigidly ([`Motion`]: a translation u and a rotation ω about
//! an axis through a pivot a). The engines see a wall only through these methods:
//!
//! - [`Wall::contact_at`] (soft engine) and [`Wall::contact`] (time 0; the event engine):
//!   the [`WallContact`] of a sphere at x with radius R — distance from the centre to the
//!   nearest point of the surface, overlap, unit normal from the sphere towards the wall,
//!   and the wall's velocity u + ω × (p − a − u t) at the contact point p. The soft engine
//!   builds the contact kinematics from it for the normal and tangential laws
//!   (eq. 25.9–25.14, docs/contact-models.md) with the wall as partner b; the hard engine
//!   takes the normal and the wall's velocity for the collision operator (eq. 25.18–25.27,
//!   corrected as in docs/conventions.md §5) with the wall as a body of infinite mass.
//! - [`Wall::time_to_contact`]: when a sphere in flight under gravity first touches the wall,
//!   for the hard engine's wall events (docs/hard-engine.md). Planes only: the scenario
//!   builder gives the event engine no other wall type and no wall whose geometry or surface
//!   velocity changes with time.
//!
//! Sphere–wall contact histories stay dense, one slot per (sphere, wall) pair, in
//! `Domain::walls` order.
//!
//! # Meshes
//!
//! A [`Mesh`] (triangles read from an STL file by [`stl::read`]) is a wall of many facets
//! and not `Copy`, so the domain keeps meshes in their own list (`Domain::meshes`). Its
//! contacts are sparse: the soft engine lists the (sphere, facet) pairs within reach at each
//! neighbour-list rebuild and keeps one contact where a sphere touches several facets at a
//! shared edge or vertex (docs/boundaries.md). The event engine takes no meshes.
//!
//! # Moving walls
//!
//! A wall whose motion carries its surface onto itself ([`Wall::keeps_its_place`]: a
//! plane sliding along itself or turning about its normal, a cylinder or cone turning about
//! its own axis, an infinite cylinder sliding along it) is measured where it is, and only
//! its surface velocity depends on time. Any other (a plane moving along its normal — a
//! piston —, a turning rectangle) is measured at time t by undoing its motion on the
//! sphere's centre, x₀ = R(−ω t)(x − a − u t) + a, taking the contact there and turning the
//! normal back with R(ω t); the soft engine passes the time of the positions to every
//! contact call.
//!
//! # Adding a wall type
//!
//! 1. A new file here with a struct holding its
//!    geometry, its motion (velocity, angular velocity, pivot) and its material, and the
//!    methods of [`Cylinder`]: `nearest` (distance from a point to the surface at time 0,
//!    signed where the surface has a spheres' side, and the unit normal towards it),
//!    `motion` and `keeps_its_place`. For the event engine it also needs a
//!    `time_to_contact`: the first root of distance(τ) = R along the flight
//!    x + v τ + ½ g τ² (a quadratic for planes, a quartic for cylinders and cones).
//! 2. A variant of [`Wall`] wrapping it, one arm in each `match` below, and its keys in
//!    `scenario/walls.rs`.
//!
//! The face walls are also the cell grids' outer faces (both engines bin spheres into the
//! box): other walls must keep spheres inside the box, and they are not repeated across
//! periodic faces.

mod cone;
pub(crate) mod cylinder;
mod mesh;
mod motion;
mod plane;
mod rectangle;
pub mod stl;
pub(crate) mod triangle;

pub use cone::Cone;
pub use cylinder::Cylinder;
pub use mesh::Mesh;
pub use motion::Motion;
pub use plane::Plane;
pub use rectangle::Rectangle;

use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A sphere's contact geometry with a wall, from [`Wall::contact`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContact {
    /// Distance from the sphere centre to the wall surface, positive on the domain side.
    pub distance: f64,
    /// Radius minus distance: positive when the sphere presses into the wall.
    pub overlap: f64,
    /// Unit normal from the sphere towards the wall (the pair's n̂ with the wall as b).
    pub normal: DVec3,
    /// Velocity of the wall surface at the contact point.
    pub velocity: DVec3,
}

impl WallContact {
    /// Speed at which a sphere with velocity `v` approaches the wall (positive when closing).
    #[inline]
    pub fn approach_speed(&self, v: DVec3) -> f64 {
        (v - self.velocity).dot(self.normal)
    }

    /// The contact point on the wall surface, x + distance n̂ for a sphere centre at `x`.
    #[inline]
    pub fn point(&self, x: DVec3) -> DVec3 {
        x + self.distance * self.normal
    }
}

/// What the spheres exert on a wall: the total force and the torque about the wall's pivot
/// (its rotation axis point, [`Motion::pivot`], where it is at the time of measurement).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallLoad {
    /// Σ F over the wall's contacts (force on the wall).
    pub force: DVec3,
    /// Σ (p − a) × F over the contacts, p the contact point on the surface, a the pivot.
    pub torque: DVec3,
}

/// A wall of the domain: one variant per wall type.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Wall {
    /// An infinite plane.
    Plane(Plane),
    /// A finite plane: a rectangle touched on either side.
    Rectangle(Rectangle),
    /// The lateral surface of a circular cylinder, spheres inside or outside.
    Cylinder(Cylinder),
    /// The inner surface of a truncated cone.
    Cone(Cone),
}

impl Wall {
    /// Contact geometry of a sphere at `x` with radius `r` at time 0 (computed whether or
    /// not it touches); for a wall that [keeps its place](Wall::keeps_its_place), at any
    /// time apart from the surface velocity of a turning and translating wall. The event
    /// engine uses this; the soft engine [`Wall::contact_at`].
    #[inline]
    pub fn contact(&self, x: DVec3, r: f64) -> WallContact {
        match self {
            Wall::Plane(p) => p.contact(x, r),
            _ => self.contact_at(x, r, 0.0),
        }
    }

    /// Contact geometry of a sphere at `x` with radius `r` at time `t`, the wall having
    /// moved rigidly ([`Wall::motion`]) since time 0. A wall that keeps its place is
    /// measured where it is and only its surface velocity u + ω × (p − a − u t) at the
    /// contact point p depends on t; any other is measured by undoing its motion on `x`
    /// (x₀ = R(−ω t)(x − a − u t) + a), taking the contact at time 0 there and turning the
    /// normal back with R(ω t).
    #[inline]
    pub fn contact_at(&self, x: DVec3, r: f64, t: f64) -> WallContact {
        if let Wall::Plane(p) = self {
            if p.angular_velocity == DVec3::ZERO && p.velocity.dot(p.normal) == 0.0 {
                // A plane at rest or sliding along itself (the face walls): as at time 0.
                return p.contact(x, r);
            }
        }
        moving_contact(
            self.motion(),
            || self.keeps_its_place(),
            x,
            r,
            t,
            |x| self.nearest(x),
        )
    }

    /// Distance (positive on the spheres' side) and unit normal from `x` towards the
    /// surface at time 0.
    #[inline]
    fn nearest(&self, x: DVec3) -> (f64, DVec3) {
        match self {
            Wall::Plane(p) => p.nearest(x),
            Wall::Rectangle(w) => w.nearest(x),
            Wall::Cylinder(w) => w.nearest(x),
            Wall::Cone(w) => w.nearest(x),
        }
    }

    /// The wall's rigid motion.
    #[inline]
    pub fn motion(&self) -> Motion {
        match self {
            Wall::Plane(p) => p.motion(),
            Wall::Rectangle(w) => w.motion(),
            Wall::Cylinder(w) => w.motion(),
            Wall::Cone(w) => w.motion(),
        }
    }

    /// Whether the wall's motion carries its surface onto itself (a plane sliding along
    /// itself or turning about its normal, a cylinder or cone turning about its axis, any
    /// wall at rest), so that its geometry does not change with time.
    #[inline]
    pub fn keeps_its_place(&self) -> bool {
        match self {
            Wall::Plane(p) => p.keeps_its_place(),
            Wall::Rectangle(w) => w.keeps_its_place(),
            Wall::Cylinder(w) => w.keeps_its_place(),
            Wall::Cone(w) => w.keeps_its_place(),
        }
    }

    /// Time from now until a sphere at `x` with velocity `v`, radius `r` and acceleration
    /// `g` first touches the wall while approaching it, or `None` if it never does; 0 when it
    /// already touches and approaches. Planes only: the event engine supports no other
    /// wall type (a scenario giving it one is refused), and this is `None` for them.
    #[inline]
    pub fn time_to_contact(&self, x: DVec3, v: DVec3, r: f64, g: DVec3) -> Option<f64> {
        match self {
            Wall::Plane(p) => p.time_to_contact(x, v, r, g),
            _ => None,
        }
    }

    /// Distance from point `x` to the wall surface at time 0, positive on the domain side.
    #[inline]
    pub fn gap(&self, x: DVec3) -> f64 {
        self.contact(x, 0.0).distance
    }

    /// Material index (into the scenario's material table).
    #[inline]
    pub fn material(&self) -> u16 {
        match self {
            Wall::Plane(p) => p.material,
            Wall::Rectangle(w) => w.material,
            Wall::Cylinder(w) => w.material,
            Wall::Cone(w) => w.material,
        }
    }
}

/// The contact of a sphere at `x` with radius `r` at time `t` with a surface moving rigidly
/// with `motion`, whose distance and normal at time 0 are `nearest` (see
/// [`Wall::contact_at`]): measured where it is when it keeps its place (or at time 0),
/// otherwise at x₀ = R(−ω t)(x − a − u t) + a with the normal turned back by R(ω t).
#[inline]
pub(crate) fn moving_contact(
    motion: Motion,
    keeps_its_place: impl FnOnce() -> bool,
    x: DVec3,
    r: f64,
    t: f64,
    nearest: impl Fn(DVec3) -> (f64, DVec3),
) -> WallContact {
    let (distance, normal) = if t == 0.0 || motion.is_rest() || keeps_its_place() {
        nearest(x)
    } else {
        let (distance, normal) = nearest(motion.undo(x, t));
        (distance, motion.turn(normal, t))
    };
    WallContact {
        distance,
        overlap: r - distance,
        normal,
        velocity: motion.velocity_at(x + distance * normal, t),
    }
}

/// Where the wall is, for messages: "z = 0" for a face plane.
impl fmt::Display for Wall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Wall::Plane(p) => p.fmt(f),
            Wall::Rectangle(w) => w.fmt(f),
            Wall::Cylinder(w) => w.fmt(f),
            Wall::Cone(w) => w.fmt(f),
        }
    }
}
