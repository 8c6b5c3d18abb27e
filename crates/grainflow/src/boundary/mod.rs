//! Walls as objects: contact partners of infinite mass and infinite radius (a wall counts as
//! infinite, so R* = R and m* = m against it; docs/conventions.md §1), each using the contact
//! law of its material.
//!
//! A [`Wall`] is an enum over wall types, one file each; today the only type is an infinite
//! [`Plane`], and [`Domain::new`](crate::Domain::new) closes every non-periodic face of the box
//! with one. The engines see a wall only through two methods:
//!
//! - [`Wall::contact`]: the [`WallContact`] of a sphere at x with radius R — distance from the
//!   centre to the surface, overlap, unit normal from the sphere towards the wall, and the
//!   wall's velocity at the contact point. The soft engine builds the contact kinematics from
//!   it for the normal and tangential laws (eq. 25.9–25.14, docs/contact-models.md) with the
//!   wall as partner b; the hard engine takes the normal and the wall's velocity for the
//!   collision operator (eq. 25.18–25.27, corrected as in docs/conventions.md §5) with the
//!   wall as a body of infinite mass.
//! - [`Wall::time_to_contact`]: when a sphere in flight under gravity first touches the wall,
//!   for the hard engine's wall events (docs/hard-engine.md).
//!
//! Sphere–wall contact histories stay dense, one slot per (sphere, wall) pair, in
//! `Domain::walls` order.
//!
//! # Adding a wall type
//!
//! 1. A new file here (`rectangle.rs`, `cylinder.rs`, `cone.rs`, `mesh.rs` for triangles read
//!    from STL, …) with a struct holding its geometry, its velocity (or motion) and its
//!    material, and two methods with the signatures of [`Plane::contact`] and
//!    [`Plane::time_to_contact`]: the nearest point of the surface to the sphere centre gives
//!    the distance and the normal (for a mesh, the nearest triangle, edge or vertex); the event
//!    time is the first root of distance(τ) = R along the flight x + v τ + ½ g τ² (a
//!    quadratic for planes, a quartic for cylinders and cones: solve it or bound it with a
//!    safe lower estimate and let the engine predict again).
//! 2. A variant of [`Wall`] wrapping it, and one arm in each `match` below.
//!
//! Moving walls: a wall that moves within its own surface (a plane translating along
//! itself, a cylinder or cone rotating about its axis) only reports its surface velocity in
//! [`WallContact::velocity`] — u for a translation, u + ω × (p − a) for a rotation ω about
//! an axis through a, at the contact point p — and both engines already put it into the
//! relative velocity. A wall whose surface itself moves (a plane translating along its
//! normal, a rotating rectangle) must also move its geometry with time: that needs a
//! per-step hook in `Domain::advance` for the soft engine and the current time in the hard
//! engine's prediction, which do not exist yet.
//!
//! The face walls are also the cell grids' outer faces (both engines bin spheres into the
//! box): other wall types must keep spheres inside the box.

mod plane;

pub use plane::Plane;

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
}

/// A wall of the domain: one variant per wall type.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Wall {
    /// An infinite plane.
    Plane(Plane),
}

impl Wall {
    /// Contact geometry of a sphere at `x` with radius `r` (computed whether or not it
    /// touches).
    #[inline]
    pub fn contact(&self, x: DVec3, r: f64) -> WallContact {
        match self {
            Wall::Plane(p) => p.contact(x, r),
        }
    }

    /// Time from now until a sphere at `x` with velocity `v`, radius `r` and acceleration
    /// `g` first touches the wall while approaching it, or `None` if it never does; 0 when it
    /// already touches and approaches.
    #[inline]
    pub fn time_to_contact(&self, x: DVec3, v: DVec3, r: f64, g: DVec3) -> Option<f64> {
        match self {
            Wall::Plane(p) => p.time_to_contact(x, v, r, g),
        }
    }

    /// Distance from point `x` to the wall surface, positive on the domain side.
    #[inline]
    pub fn gap(&self, x: DVec3) -> f64 {
        self.contact(x, 0.0).distance
    }

    /// Material index (into the scenario's material table).
    #[inline]
    pub fn material(&self) -> u16 {
        match self {
            Wall::Plane(p) => p.material,
        }
    }
}

/// Where the wall is, for messages: "z = 0" for a face plane.
impl fmt::Display for Wall {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Wall::Plane(p) => p.fmt(f),
        }
    }
}
