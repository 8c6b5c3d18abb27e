//! Frozen particle sets carried by a prescribed rigid motion (`motion` on a set,
//! docs/boundaries.md, "Carried frozen spheres"): the checks of the key, and each sphere's
//! motion, velocity u + ω × (x − a) and spin ω at time 0.

use super::schema::SetMotion;
use super::validate::vector;
use super::velocity::VelocitySpec;
use crate::boundary::Motion;
use crate::domain::Domain;
use crate::error::InvalidParameter;
use crate::particles::Particles;
use glam::DVec3;

/// Checks the `motion` of set `key`: only on a frozen set, without a `velocity` of its
/// own, and turning only about an axis along every periodic axis of the box (a
/// sphere wrapped across a periodic face must stay at the same distance from the axis).
pub(super) fn check(
    key: &str,
    motion: &SetMotion,
    fixed: bool,
    velocity: Option<&VelocitySpec>,
    domain: &Domain,
) -> Result<(), InvalidParameter> {
    let sub = |k: &str| format!("{key}.motion{k}");
    if !fixed {
        return Err(InvalidParameter::new(
            sub(""),
            "(a table)",
            "only a frozen set (`fixed = true`) can be carried by a prescribed motion",
        ));
    }
    if velocity.is_some_and(|v| *v != VelocitySpec::Rest) {
        return Err(InvalidParameter::new(
            format!("{key}.velocity"),
            "(a distribution)",
            "a carried set takes its velocities from `motion`: leave `velocity` out",
        ));
    }
    let w = motion.angular_velocity;
    for (axis, _) in domain.periodic.iter().enumerate().filter(|(_, &p)| p) {
        if w.cross(DVec3::AXES[axis]) != DVec3::ZERO {
            return Err(InvalidParameter::new(
                sub(".angular_velocity"),
                vector(w),
                format!(
                    "a carried set turns only about an axis along the periodic axes; axis {} \
                     is periodic",
                    ["x", "y", "z"][axis]
                ),
            ));
        }
    }
    Ok(())
}

/// Gives the spheres `start..` of `particles` (one set `key`, just placed) the motion
/// `spec` (pivot by default the centroid of their centres), its velocity at each centre
/// at time 0 and its spin; refused past the 65,535 carried sets that
/// [`Particles::carried`] can number.
pub(super) fn apply(
    key: &str,
    spec: &SetMotion,
    particles: &mut Particles,
    start: usize,
) -> Result<(), InvalidParameter> {
    let centres = &particles.pos[start..];
    let centroid = centres.iter().sum::<DVec3>() / centres.len().max(1) as f64;
    let motion = Motion {
        velocity: spec.velocity,
        angular_velocity: spec.angular_velocity,
        pivot: spec.pivot.unwrap_or(centroid),
    };
    let sets = particles.motions.len();
    let set = particles.add_motion(motion).ok_or_else(|| {
        InvalidParameter::new(
            format!("{key}.motion"),
            format!("carried set {}", sets + 1),
            "at most 65535 sets can be carried",
        )
    })?;
    for i in start..particles.len() {
        particles.carried[i] = set;
        particles.vel[i] = motion.velocity_at(particles.pos[i], 0.0);
        particles.omega[i] = motion.angular_velocity;
    }
    Ok(())
}
