//! One binary collision, run by the soft engine itself.
//!
//! Two spheres (or a sphere and a plane wall) are placed just touching in a large closed
//! box without gravity, given the impact velocity of their contact point, and stepped by
//! [`SoftEngine`] — the same neighbour list, force passes and velocity-Verlet integrator as
//! any scenario — until the contact has ended.
//!
//! Frame: n̂ = x̂ points from partner a (sphere 0, or the wall at x = 0) to sphere b at
//! first contact; the incident slip is along ŷ. With v_c = v_b − v_a − (R_a ω_a + R_b ω_b) × n̂
//! the velocity of b's surface relative to a's at the contact point:
//!
//! * v_n = −v_c·n̂ before impact (approach speed, > 0), v_s = v_c·ŷ before (≥ 0);
//! * after separation, in the frame of the contact at its end (two spheres roll round each
//!   other during an oblique contact, so n̂' = (x_b − x_a)/|x_b − x_a| turns away from x̂
//!   by about v_s t_c / 2R, and t̂' = ẑ × n̂'): e = v_c'·n̂' / v_n and β = −v_c'·t̂' / v_s
//!   (chapter 25.16–25.17);
//! * tan ψ₁ = v_s/v_n (incidence) and tan ψ₂ = v_c'·ŷ / v_c'·n̂ = −β tan ψ₁ / e (recoil), the
//!   chapter's "−v_s'/v_n'" of Fig. 25-8 with which eqs. 25.28–25.29 hold as printed.

use crate::contact::{ContactLaw, NormalLaw, PairTable};
use crate::soft::{SoftEngine, SoftSettings};
use crate::{Domain, Engine, Particles};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// What sphere b collides with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Partner {
    /// An identical sphere (R* = R/2, m* = m/2).
    Sphere,
    /// A plane wall at rest (R* = R, m* = m).
    Wall,
}

/// A binary-collision experiment: the contact law, the spheres and the time resolution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Collider {
    /// Contact law of sphere–sphere and sphere–wall contacts.
    pub law: ContactLaw,
    /// Sphere radius R.
    pub radius: f64,
    /// Solid density.
    pub density: f64,
    /// Sphere or wall.
    pub partner: Partner,
    /// Time steps per (estimated) contact time: Δt = t_c / steps.
    pub steps_per_contact: f64,
}

/// One sample of a collision's time history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TracePoint {
    /// Time since first contact.
    pub time: f64,
    /// Overlap α.
    pub overlap: f64,
    /// Normal force N on b, along the current contact normal n̂.
    pub normal_force: f64,
    /// Tangential force on b along ẑ × n̂ (ŷ at first contact).
    pub tangential_force: f64,
}

/// The result of one collision.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Incident normal approach speed v_n of the contact point.
    pub normal_speed: f64,
    /// Incident slip speed v_s along ŷ.
    pub slip_speed: f64,
    /// Rebound normal velocity v_c'·n̂' (separating, > 0).
    pub rebound_normal: f64,
    /// Rebound slip velocity v_c'·t̂' (negative: the surface velocity reversed).
    pub rebound_slip: f64,
    /// Duration of the force-carrying contact.
    pub contact_time: f64,
    /// Largest overlap.
    pub max_overlap: f64,
    /// Time step used.
    pub dt: f64,
    /// Whether the contact ended within the step limit (50 estimated contact times).
    pub separated: bool,
    /// Time history, one point per step of contact.
    pub trace: Vec<TracePoint>,
}

impl Outcome {
    /// Normal restitution e = v_n'/v_n.
    pub fn restitution(&self) -> f64 {
        self.rebound_normal / self.normal_speed
    }

    /// Tangential (rotational) restitution β = −v_s'/v_s (NaN for a head-on impact).
    pub fn beta(&self) -> f64 {
        -self.rebound_slip / self.slip_speed
    }

    /// Tangent of the incidence angle, v_s/v_n.
    pub fn tan_incidence(&self) -> f64 {
        self.slip_speed / self.normal_speed
    }

    /// Tangent of the recoil angle, the chapter's −v_s'/v_n' (Fig. 25-8).
    pub fn tan_recoil(&self) -> f64 {
        self.rebound_slip / self.rebound_normal
    }
}

impl Collider {
    /// Effective mass m* and radius R* of the contact.
    pub fn effective(&self) -> (f64, f64) {
        let m = self.density * 4.0 / 3.0 * std::f64::consts::PI * self.radius.powi(3);
        match self.partner {
            Partner::Sphere => (0.5 * m, 0.5 * self.radius),
            Partner::Wall => (m, self.radius),
        }
    }

    /// Time step for an impact at normal speed `speed`.
    pub fn time_step(&self, speed: f64) -> f64 {
        let (m, r) = self.effective();
        self.law.normal.contact_time(m, r, speed) / self.steps_per_contact
    }

    /// Runs one collision with incident normal speed `normal_speed` and slip `slip_speed`
    /// (no initial spin).
    pub fn collide(&self, normal_speed: f64, slip_speed: f64) -> Outcome {
        let r = self.radius;
        let box_half = 20.0 * r;
        let centre = DVec3::splat(box_half);
        let v_c = DVec3::new(-normal_speed, slip_speed, 0.0);
        let mut particles = Particles::default();
        let b = match self.partner {
            Partner::Sphere => {
                // Equal masses: each sphere takes half the relative velocity.
                particles.push(centre - r * DVec3::X, -0.5 * v_c, r, self.density, 0);
                particles.push(centre + r * DVec3::X, 0.5 * v_c, r, self.density, 0);
                1
            }
            Partner::Wall => {
                particles.push(DVec3::new(r, box_half, box_half), v_c, r, self.density, 0);
                0
            }
        };
        let domain = Domain::new(DVec3::ZERO, 2.0 * centre, [false; 3], 0);
        let dt = self.time_step(normal_speed);
        let settings = SoftSettings { dt, skin: 0.2 * r };
        let mut engine =
            SoftEngine::new(particles, domain, PairTable::uniform(1, self.law), settings)
                .expect("the laboratory's closed box of one material holds its two spheres");

        let max_steps = (50.0 * self.steps_per_contact) as usize;
        let mut trace = Vec::new();
        let mut separated = false;
        for step in 1..=max_steps {
            engine.step();
            let (overlap, force) = self.contact_state(&engine, b);
            if force == DVec3::ZERO || overlap <= 0.0 {
                separated = true;
                break;
            }
            let n = contact_normal(engine.particles(), self.partner);
            trace.push(TracePoint {
                time: step as f64 * dt,
                overlap,
                normal_force: force.dot(n),
                tangential_force: force.dot(DVec3::Z.cross(n)),
            });
        }
        let (rebound_normal, rebound_slip) = contact_velocity(engine.particles(), self.partner);
        Outcome {
            normal_speed,
            slip_speed,
            rebound_normal,
            rebound_slip,
            // Contact began at t = 0 and ended between the last traced step and the next.
            contact_time: (trace.len() as f64 + 0.5) * dt,
            max_overlap: trace.iter().map(|p| p.overlap).fold(0.0, f64::max),
            dt,
            separated,
            trace,
        }
    }

    /// Overlap and force on sphere b after the last step.
    fn contact_state(&self, engine: &SoftEngine, b: usize) -> (f64, DVec3) {
        let p = engine.particles();
        match self.partner {
            Partner::Sphere => engine
                .pair_contacts()
                .first()
                .map_or((0.0, DVec3::ZERO), |c| (c.overlap, c.force)),
            Partner::Wall => {
                let overlap = p.radius[b] - p.pos[b].x;
                // The engine reports the force on the wall; b receives the opposite.
                (overlap, -engine.wall_forces()[0])
            }
        }
    }
}

/// The contact normal n̂ from a to b now (x̂ for the wall).
fn contact_normal(p: &Particles, partner: Partner) -> DVec3 {
    match partner {
        Partner::Sphere => (p.pos[1] - p.pos[0]).normalize(),
        Partner::Wall => DVec3::X,
    }
}

/// Normal and tangential parts of v_c = v_b − v_a − (R_a ω_a + R_b ω_b) × n̂ in the frame
/// (n̂, ẑ × n̂) of the contact now (see the module docs).
fn contact_velocity(p: &Particles, partner: Partner) -> (f64, f64) {
    let arm = |i: usize| p.radius[i] * p.omega[i];
    let n = contact_normal(p, partner);
    let v = match partner {
        Partner::Sphere => p.vel[1] - p.vel[0] - (arm(0) + arm(1)).cross(n),
        Partner::Wall => p.vel[0] - arm(0).cross(n),
    };
    (v.dot(n), v.dot(DVec3::Z.cross(n)))
}
