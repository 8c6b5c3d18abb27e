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
            crate::io::number::Exact(dt),
            format!(
                "must be ≤ {dt_max:.4e}, a tenth of the shortest contact time t_c = {tc:.4e} \
                 ({what}, impact speed {speed:.4e}); set `run.force_timestep = true` to run anyway"
            ),
        ));
    }
    Ok(())
}

/// Refuses a scenario whose estimated impact speed (see [`impact_speed`]) is not finite or
/// gives a contact time that is not a positive number, blaming the input that sets it: the
/// fastest sphere (`particles`), `domain.gravity` or `domain.shear.rate`, whichever term
/// is largest. Keys are full paths. No time step can resolve such a contact, and the
/// time-step check would otherwise blame `run.timestep`.
pub fn check_impact_speed(
    particles: &Particles,
    domain: &Domain,
    laws: &PairTable,
    materials: &[Material],
) -> Result<(), InvalidParameter> {
    let speed = impact_speed(particles, domain, f64::INFINITY);
    let (tc, what) = shortest_contact_time(particles, domain, laws, materials, speed);
    if speed.is_finite() && (tc > 0.0 || speed == 0.0) {
        return Ok(());
    }
    let l = domain.lengths();
    // Each term scaled down first, so that none overflows while being compared.
    let fastest = (0..particles.len())
        .map(|i| (i, (particles.vel[i] * 1e-150).length()))
        .fold((0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    let gravity = ((domain.gravity * 1e-150).length() * l.max_element() * 1e-150).sqrt();
    let shear = (domain.shear_rate() * 1e-150).abs() * l.y;
    let (key, value) = if fastest.1 >= gravity && fastest.1 >= shear {
        (
            format!(
                "particles (sphere {} with id {})",
                fastest.0, particles.id[fastest.0]
            ),
            format!(
                "velocity {}",
                super::validate::vector(particles.vel[fastest.0])
            ),
        )
    } else if gravity >= shear {
        (
            "domain.gravity".to_string(),
            super::validate::vector(domain.gravity),
        )
    } else {
        (
            "domain.shear.rate".to_string(),
            crate::io::number::Exact(domain.shear_rate()).to_string(),
        )
    };
    Err(InvalidParameter::new(
        key,
        value,
        format!(
            "gives an impact speed of {} and a contact time of {} ({what}): no time step can \
             resolve such a contact (docs/limits.md)",
            crate::io::number::Exact(speed),
            crate::io::number::Exact(tc)
        ),
    ))
}
