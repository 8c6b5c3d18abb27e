//! A triangle-mesh wall: facets read from an STL file ([`super::stl`]), touched on either
//! side, on their faces, edges and vertices.

use super::motion::Motion;
use super::triangle::closest_point;
use super::{moving_contact, WallContact};
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A rigid surface of triangles (`facets`, each [a, b, c] at time 0), moving rigidly like
/// the other walls ([`Motion`]). It has no inside: a sphere touches a facet from either
/// side, at the facet's nearest point p (face, edge or vertex, [`closest_point`]) with
/// distance |p − x| and normal (p − x)/|p − x|. A sphere near a shared edge or vertex is
/// near several facets at once; the soft engine keeps one contact there (docs/boundaries.md).
///
/// Unlike [`super::Wall`] a mesh is not `Copy` (it owns its facets): the domain holds meshes
/// in their own list, `Domain::meshes`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mesh {
    /// The triangles at time 0.
    pub facets: Vec<[DVec3; 3]>,
    /// Material index (into the scenario's material table).
    pub material: u16,
    /// Translational velocity u.
    pub velocity: DVec3,
    /// Angular velocity ω.
    pub angular_velocity: DVec3,
    /// A point of the rotation axis at time 0, and the point its torque is taken about.
    pub pivot: DVec3,
}

impl Mesh {
    /// A mesh at rest with its pivot at the centroid of its vertices.
    pub fn new(facets: Vec<[DVec3; 3]>, material: u16) -> Self {
        let sum: DVec3 = facets.iter().flatten().copied().sum();
        let pivot = sum / (3 * facets.len()).max(1) as f64;
        Mesh {
            facets,
            material,
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
            pivot,
        }
    }

    /// The mesh's rigid motion.
    pub fn motion(&self) -> Motion {
        Motion {
            velocity: self.velocity,
            angular_velocity: self.angular_velocity,
            pivot: self.pivot,
        }
    }

    /// Contact geometry of a sphere at `x` with radius `r` and facet `facet` at time `t`
    /// (see [`super::Wall::contact_at`]; a mesh keeps its place only at rest).
    #[inline]
    pub fn contact_at(&self, facet: usize, x: DVec3, r: f64, t: f64) -> WallContact {
        let motion = self.motion();
        moving_contact(
            motion,
            || motion.is_rest(),
            x,
            r,
            t,
            |x| self.nearest(facet, x),
        )
    }

    /// Distance from `x` to facet `facet` at time 0 and the unit normal from `x` towards
    /// its nearest point (the facet's own normal for a point on it).
    pub(crate) fn nearest(&self, facet: usize, x: DVec3) -> (f64, DVec3) {
        let t = &self.facets[facet];
        let towards = closest_point(x, t).0 - x;
        let distance = towards.length();
        if distance > 0.0 {
            (distance, towards / distance)
        } else {
            (0.0, (t[1] - t[0]).cross(t[2] - t[0]).normalize())
        }
    }

    /// The largest speed |u| + |ω| max|p − a| of any point of the mesh (a bound on how fast
    /// a facet can approach a sphere).
    pub fn fastest_point_speed(&self) -> f64 {
        let m = self.motion();
        let reach = self
            .facets
            .iter()
            .flatten()
            .map(|v| (*v - m.pivot).length())
            .fold(0.0, f64::max);
        m.velocity.length() + m.angular_velocity.length() * reach
    }

    /// Lower and upper corners of the facets' bounding box at time 0.
    pub fn bounds(&self) -> (DVec3, DVec3) {
        self.facets
            .iter()
            .flatten()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            })
    }
}

impl fmt::Display for Mesh {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (lo, hi) = self.bounds();
        write!(f, "mesh of {} facets within {lo} … {hi}", self.facets.len())
    }
}
