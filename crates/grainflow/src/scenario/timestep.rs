//! The time-step check of the soft engine (docs/conventions.md §4): dt ≤ t_c / 10, and the
//! automatic step of `timestep = "auto"`: dt = t_c / 50.
//!
//! t_c is the shortest binary contact time over every pair of materials in use, each
//! taken with the smallest and the largest sphere of its material (m* = m_a m_b/(m_a+m_b),
//! R* = R_a R_b/(R_a+R_b)), and over sphere–wall contacts (m* = m, R* = R) when the box has
//! walls. The impact speed is estimated as
//! v = 2 max|v_0| + √(2 |g| L_max) + |γ̇| L_y, floored at [`MIN_SPEED_PER_STEP`] × d_max / dt
//! (a thousandth of the largest diameter per step), since a Hertz contact lasts longer the
//! slower the impact and an estimate of zero would pass any step.

use crate::contact::PairTable;
use crate::domain::Domain;
use crate::error::InvalidParameter;
use crate::material::Material;
use crate::particles::Particles;

/// Floor of the impact-speed estimate, in largest diameters per time step.
pub const MIN_SPEED_PER_STEP: f64 = 1e-3;

/// Steps per shortest contact time that the check asks for.
pub const STEPS_PER_CONTACT: f64 = 10.0;

/// Steps per shortest contact time of `timestep = "auto"`.
pub const AUTO_STEPS_PER_CONTACT: f64 = 50.0;

/// The estimated impact speed of the check.
pub fn impact_speed(particles: &Particles, domain: &Domain, dt: f64) -> f64 {
    let v0 = particles.vel.iter().map(|v| v.length()).fold(0.0, f64::max);
    let l = domain.lengths();
    let v = 2.0 * v0
        + (2.0 * domain.gravity.length() * l.max_element()).sqrt()
        + domain.shear_rate().abs() * l.y;
    v.max(MIN_SPEED_PER_STEP * 2.0 * particles.max_radius() / dt)
}

/// The shortest contact time t_c and the contact it belongs to, in words.
pub fn shortest_contact_time(
    particles: &Particles,
    domain: &Domain,
    laws: &PairTable,
    materials: &[Material],
    speed: f64,
) -> (f64, String) {
    // (radius, mass) of the smallest and the largest sphere of each material in use.
    let mut extremes: Vec<Option<[(f64, f64); 2]>> = vec![None; materials.len()];
    for i in 0..particles.len() {
        let s = (particles.radius[i], particles.mass[i]);
        let e = extremes[particles.material[i] as usize].get_or_insert([s, s]);
        if s.0 < e[0].0 {
            e[0] = s;
        }
        if s.0 > e[1].0 {
            e[1] = s;
        }
    }
    let used: Vec<(usize, [(f64, f64); 2])> = extremes
        .iter()
        .enumerate()
        .filter_map(|(i, e)| e.map(|e| (i, e)))
        .collect();
    let mut best = (f64::INFINITY, String::new());
    let mut consider = |t: f64, what: String| {
        if t < best.0 {
            best = (t, what);
        }
    };
    for (n, &(a, ea)) in used.iter().enumerate() {
        for &(b, eb) in &used[n..] {
            let pairs: Vec<(f64, f64)> = ea
                .iter()
                .flat_map(|&(ra, ma)| {
                    eb.iter()
                        .map(move |&(rb, mb)| (ma * mb / (ma + mb), ra * rb / (ra + rb)))
                })
                .collect();
            let t = laws
                .get(a as u16, b as u16)
                .shortest_contact_time(&pairs, speed);
            consider(
                t,
                format!("{}–{} spheres", materials[a].name, materials[b].name),
            );
        }
        if let Some(wall) = domain.walls.first() {
            let pairs: Vec<(f64, f64)> = ea.iter().map(|&(r, m)| (m, r)).collect();
            let t = laws
                .get(a as u16, wall.material())
                .shortest_contact_time(&pairs, speed);
            consider(
                t,
                format!(
                    "{} sphere on a {} wall",
                    materials[a].name,
                    materials[wall.material() as usize].name
                ),
            );
        }
    }
    best
}

/// The step of `timestep = "auto"`: t_c / [`AUTO_STEPS_PER_CONTACT`], t_c taken at the
/// impact speed estimate without its per-step floor (key `timestep`, relative to `[run]`).
pub fn automatic(
    particles: &Particles,
    domain: &Domain,
    laws: &PairTable,
    materials: &[Material],
) -> Result<f64, InvalidParameter> {
    let speed = impact_speed(particles, domain, f64::INFINITY);
    let (tc, what) = shortest_contact_time(particles, domain, laws, materials, speed);
    if !(tc.is_finite() && tc > 0.0) {
        return Err(InvalidParameter::new(
            "timestep",
            "\"auto\"",
            format!(
                "cannot be chosen: the contact time of {what} depends on the impact speed, and \
                 the scenario sets none (no velocities, gravity or shear); give a number > 0"
            ),
        ));
    }
    Ok(tc / AUTO_STEPS_PER_CONTACT)
}

/// Refuses `dt` above t_c / 10 (key `timestep`, relative to `[run]`).
pub fn check(
    dt: f64,
    particles: &Particles,
    domain: &Domain,
    laws: &PairTable,
    materials: &[Material],
) -> Result<(), InvalidParameter> {
    let speed = impact_speed(particles, domain, dt);
    let (tc, what) = shortest_contact_time(particles, domain, laws, materials, speed);
    let dt_max = tc / STEPS_PER_CONTACT;
    if dt > dt_max {
        return Err(InvalidParameter::new(
            "timestep",
            dt,
            format!(
                "must be ≤ {dt_max:.4e}, a tenth of the shortest contact time t_c = {tc:.4e} \
                 ({what}, impact speed {speed:.4e}); set `run.force_timestep = true` to run anyway"
            ),
        ));
    }
    Ok(())
}
