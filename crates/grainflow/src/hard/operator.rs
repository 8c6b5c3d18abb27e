//! Instantaneous collision operators for rigid spheres (chapter §25.5), as pure functions.
//!
//! Conventions of §25.5.1: `n` = r̂_ab is the unit vector from sphere a to sphere b,
//! v_ab = v_b − v_a, v_n = v_ab·r̂ (negative when approaching), and the relative surface
//! velocity at the contact point is
//! v_s = v_t + R_a r̂×ω_a + R_b r̂×ω_b  (R = σ/2, v_t = v_ab − v_n r̂).
//!
//! Every operator is a choice of two numbers, the normal restitution e ≡ −v_n'/v_n and the
//! tangential restitution β ≡ −v_s'/v_s; [`Contact::impulse`] then gives the one impulse J
//! (acting on b; −J on a, both at the contact point) that produces them:
//!
//! * J_n = −(1 + e) m_n v_n r̂ with the reduced mass 1/m_n = 1/m_a + 1/m_b — this is
//!   25.18–25.19;
//! * J_t = −(1 + β) m_t v_s with 1/m_t = 1/m_a + 1/m_b + R_a²/I_a + R_b²/I_b — this solves
//!   25.20–25.22 for general masses and sizes. The chapter's 25.21 has a sign slip (docs/conventions.md
//!   §5): the torque of −J at −R_b r̂ equals that of J at +R_a r̂, so
//!   Δω_b = (2/(K σ_b)) (m_a/m_b) r̂ × Δv_ta, which is what [`apply`] does.
//!
//! For spheres with I = K m σ²/4, m_n/m_t = 1 + 1/K, and equal spheres reduce to 25.25–25.27
//! ([`equal_sphere_changes`], with the corrected 25.27: Δω = (1 + β)/(σ (K + 1)) r̂ × v_s).
//!
//! | operator | e | β |
//! |---|---|---|
//! | smooth inelastic | e | −1 (no tangential impulse) |
//! | Lun–Savage (25.15–25.17) | e | fixed β |
//! | Walton (25.23–25.24) | e | min(β*, β0), β* = −1 + μ (1 + e)(m_n/m_t) \|v_n\|/\|v_s\| |
//!
//! In Walton's operator β* is the sliding solution (tangential impulse = μ × normal impulse);
//! when it exceeds β0 the contact ends rolling with β = β0. The printed 25.23 lacks the
//! absolute value on v_n (docs/conventions.md §5). v_s = 0 gives β = −1. A wall is a [`Body`] of
//! infinite mass and inertia ([`Body::wall`]).
//!
//! Energy: the normal and tangential parts decouple, ΔE = (m_n/2)(e² − 1) v_n² +
//! (m_t/2)(β² − 1) |v_s|², so e ≤ 1, |β| ≤ 1 never raise it and e = 1, β = ±1 conserve it.
//!
//! ```
//! use glam::DVec3;
//! use grainflow::hard::operator::{apply, Body, Contact, Operator};
//! let op = Operator::Walton { e: 0.8, mu: 0.5, beta0: 0.3.into() };
//! let mut a = Body::sphere(DVec3::new(1.0, 0.2, 0.0), DVec3::ZERO, 1.0, 0.5);
//! let mut b = Body::sphere(DVec3::ZERO, DVec3::ZERO, 1.0, 0.5);
//! let n = DVec3::X;
//! let c = Contact::new(&a, &b, n);
//! let (e, beta) = op.coefficients(&c);
//! let j = c.impulse(e, beta);
//! apply(&mut a, &mut b, n, j);
//! let after = Contact::new(&a, &b, n);
//! assert!((after.v_n + e * c.v_n).abs() < 1e-12);
//! assert!((after.v_s + beta * c.v_s).length() < 1e-12);
//! ```

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::particles::SPHERE_INERTIA_FACTOR;

/// One partner of a collision: its velocities and inverse inertia.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// Velocity of the centre.
    pub vel: DVec3,
    /// Angular velocity.
    pub omega: DVec3,
    /// 1/m (0 for a wall).
    pub inv_mass: f64,
    /// 1/I (0 for a wall).
    pub inv_inertia: f64,
    /// Radius R = σ/2 (the lever arm of the contact point).
    pub radius: f64,
}

impl Body {
    /// A uniform solid sphere of mass `mass` and radius `radius` (I = (2/5) m R²).
    pub fn sphere(vel: DVec3, omega: DVec3, mass: f64, radius: f64) -> Self {
        Body::with_inertia(
            vel,
            omega,
            mass,
            SPHERE_INERTIA_FACTOR * mass * radius * radius,
            radius,
        )
    }

    /// A sphere with an explicit moment of inertia.
    pub fn with_inertia(vel: DVec3, omega: DVec3, mass: f64, inertia: f64, radius: f64) -> Self {
        Body {
            vel,
            omega,
            inv_mass: 1.0 / mass,
            inv_inertia: 1.0 / inertia,
            radius,
        }
    }

    /// A resting wall: infinite mass and moment of inertia.
    pub fn wall() -> Self {
        Body {
            vel: DVec3::ZERO,
            omega: DVec3::ZERO,
            inv_mass: 0.0,
            inv_inertia: 0.0,
            radius: 0.0,
        }
    }
}

/// The pre-collision kinematics of a pair at contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Unit normal r̂_ab, from a to b.
    pub n: DVec3,
    /// Normal relative velocity v_n = (v_b − v_a)·r̂ (negative when approaching).
    pub v_n: f64,
    /// Relative surface velocity v_s at the contact point (tangential).
    pub v_s: DVec3,
    /// Normal reduced mass m_n, 1/m_n = 1/m_a + 1/m_b.
    pub m_n: f64,
    /// Tangential effective mass m_t, 1/m_t = 1/m_a + 1/m_b + R_a²/I_a + R_b²/I_b.
    pub m_t: f64,
}

impl Contact {
    /// Kinematics of a and b touching along the unit normal `n` (from a to b).
    #[inline]
    pub fn new(a: &Body, b: &Body, n: DVec3) -> Self {
        let v_ab = b.vel - a.vel;
        let v_n = v_ab.dot(n);
        let v_t = v_ab - v_n * n;
        let v_s = v_t + n.cross(a.radius * a.omega + b.radius * b.omega);
        let inv_mn = a.inv_mass + b.inv_mass;
        let inv_mt =
            inv_mn + a.radius * a.radius * a.inv_inertia + b.radius * b.radius * b.inv_inertia;
        Contact {
            n,
            v_n,
            v_s,
            m_n: 1.0 / inv_mn,
            m_t: 1.0 / inv_mt,
        }
    }

    /// The impulse on b giving v_n' = −e v_n and v_s' = −β v_s (−impulse acts on a).
    #[inline]
    pub fn impulse(&self, e: f64, beta: f64) -> DVec3 {
        -(1.0 + e) * self.m_n * self.v_n * self.n - (1.0 + beta) * self.m_t * self.v_s
    }
}

/// Applies the impulse `j` on b (and −`j` on a) at the contact point, normal `n` from a to b.
#[inline]
pub fn apply(a: &mut Body, b: &mut Body, n: DVec3, j: DVec3) {
    let arm = n.cross(j);
    a.vel -= a.inv_mass * j;
    b.vel += b.inv_mass * j;
    a.omega -= a.radius * a.inv_inertia * arm;
    b.omega -= b.radius * b.inv_inertia * arm;
}

/// β0 of Walton's operator: a constant, or a table over the incidence angle.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Beta0 {
    /// The same β0 for every collision (the chapter's three-parameter model).
    Constant(f64),
    /// Points (incidence angle ψ = atan(|v_s|/|v_n|) in radians, β0), increasing in ψ,
    /// interpolated linearly and held constant beyond the ends (§25.5.1's extension).
    Table(Vec<(f64, f64)>),
}

impl From<f64> for Beta0 {
    fn from(b: f64) -> Self {
        Beta0::Constant(b)
    }
}

impl Beta0 {
    /// A table from (angle in radians, β0) points in increasing angle.
    pub fn table(points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Beta0::Table(points.into_iter().collect())
    }

    /// β0 at incidence angle `psi` (radians).
    pub fn at(&self, psi: f64) -> f64 {
        match self {
            Beta0::Constant(b) => *b,
            Beta0::Table(t) => {
                let k = t.partition_point(|p| p.0 <= psi);
                if k == 0 {
                    t[0].1
                } else if k == t.len() {
                    t[k - 1].1
                } else {
                    let (p0, p1) = (t[k - 1], t[k]);
                    p0.1 + (p1.1 - p0.1) * (psi - p0.0) / (p1.0 - p0.0)
                }
            }
        }
    }
}

/// A collision operator: the rule that picks (e, β) for each collision.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Operator {
    /// Fixed e and β (Lun–Savage, 25.15–25.17); β = −1 is the smooth inelastic sphere.
    LunSavage {
        /// Normal restitution e.
        e: f64,
        /// Tangential restitution β.
        beta: f64,
    },
    /// Walton's three-parameter operator (25.18–25.24).
    Walton {
        /// Normal restitution e.
        e: f64,
        /// Sliding friction μ.
        mu: f64,
        /// Maximum tangential restitution β0.
        beta0: Beta0,
    },
}

impl Operator {
    /// Smooth inelastic spheres.
    pub fn smooth(e: f64) -> Self {
        Operator::LunSavage { e, beta: -1.0 }
    }

    /// The normal restitution e.
    pub fn restitution(&self) -> f64 {
        match self {
            Operator::LunSavage { e, .. } | Operator::Walton { e, .. } => *e,
        }
    }

    /// (e, β) for this collision.
    #[inline]
    pub fn coefficients(&self, c: &Contact) -> (f64, f64) {
        match self {
            Operator::LunSavage { e, beta } => (*e, *beta),
            Operator::Walton { e, mu, beta0 } => {
                let vs = c.v_s.length();
                (
                    *e,
                    walton_beta(*e, *mu, beta0, c.m_n / c.m_t, c.v_n.abs(), vs),
                )
            }
        }
    }
}

/// Walton's β for impact speeds |v_n|, |v_s| and mass ratio m_n/m_t (= 1 + 1/K for uniform
/// spheres): the sliding solution β* = −1 + μ (1 + e)(m_n/m_t)|v_n|/|v_s| (25.23, with |v_n|)
/// if β* ≤ β0(ψ), else the rolling solution β0 (25.24); −1 when |v_s| = 0.
#[inline]
pub fn walton_beta(e: f64, mu: f64, beta0: &Beta0, mass_ratio: f64, vn: f64, vs: f64) -> f64 {
    if vs == 0.0 {
        return -1.0;
    }
    let beta_star = -1.0 + mu * (1.0 + e) * mass_ratio * vn / vs;
    let b0 = beta0.at(vs.atan2(vn));
    beta_star.min(b0)
}

/// Changes of sphere a in a collision of equal spheres (diameter σ, inertia factor K),
/// 25.25–25.27 with 25.27 corrected to σ(K + 1): returns (Δv_na, Δv_ta, Δω_a); sphere b gets
/// (−Δv_na, −Δv_ta, +Δω_a). `v_n` and `v_s` as in [`Contact`].
pub fn equal_sphere_changes(
    n: DVec3,
    v_n: f64,
    v_s: DVec3,
    sigma: f64,
    k: f64,
    e: f64,
    beta: f64,
) -> (DVec3, DVec3, DVec3) {
    (
        0.5 * (1.0 + e) * v_n * n,
        k * (1.0 + beta) / (2.0 * (k + 1.0)) * v_s,
        (1.0 + beta) / (sigma * (k + 1.0)) * n.cross(v_s),
    )
}
