//! Walls as objects (`grainflow::boundary`): plane geometry and the soft engine's forces against
//! a tilted and a moving plane.

mod common;

use common::*;
use glam::DVec3;
use grainflow::boundary::{Plane, Wall};
use grainflow::{Domain, Engine, Particles};

/// A periodic box (no face walls) holding one unit sphere at `x` with velocity `v`.
fn one_sphere(x: DVec3, v: DVec3) -> (Particles, Domain) {
    let mut p = Particles::default();
    p.push(x, v, 0.5, UNIT_DENSITY, 0);
    (p, Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0))
}

#[test]
fn plane_from_point_and_normal_equals_the_face_wall() {
    let d = Domain::new(DVec3::ZERO, DVec3::new(2.0, 3.0, 4.0), [true, true, false], 0);
    // Any point of the face plane, any length of normal.
    let floor = Wall::Plane(Plane::new(DVec3::new(0.7, 1.1, 0.0), DVec3::Z * 2.5, 0));
    let lid = Wall::Plane(Plane::new(DVec3::new(5.0, -2.0, 4.0), -3.0 * DVec3::Z, 0));
    for k in 0..50 {
        let f = k as f64 / 49.0;
        let x = DVec3::new(2.0 * f, 3.0 * (1.0 - f), 4.0 * f * f);
        for (face, wall) in d.walls.iter().zip([floor, lid]) {
            assert_eq!(face.contact(x, 0.3), wall.contact(x, 0.3), "at {x}");
        }
    }
    assert_eq!(floor.to_string(), "z = 0");
}

#[test]
fn tilted_plane_pushes_along_its_normal_with_the_linear_spring_force() {
    let k = 1e4;
    let n = DVec3::new(1.0, -2.0, 2.0) / 3.0;
    let point = DVec3::new(4.0, 5.0, 3.0);
    let overlap = 0.01;
    // At rest: no dashpot or tangential force, only k δ along the plane's normal.
    let (p, mut d) = one_sphere(point + (0.5 - overlap) * n, DVec3::ZERO);
    d.walls.push(Wall::Plane(Plane::new(point, 3.0 * n, 0)));
    let eng = engine(p, d, linear_law(k, 0.5, 0.5), 1e-4, 0.1);
    let expected = k * overlap * n;
    let on_sphere = eng.particles().force[0];
    assert!(
        (on_sphere - expected).length() < 1e-9 * expected.length(),
        "{on_sphere} vs {expected}"
    );
    assert_eq!(eng.wall_forces()[0], -on_sphere);
}

#[test]
fn wall_sliding_along_itself_drags_a_resting_sphere_by_friction() {
    let (k, mu, g) = (1e4, 0.3, 1.0);
    let u = DVec3::new(0.3, -0.4, 0.0);
    let (p, mut d) = one_sphere(DVec3::new(5.0, 5.0, 2.0 + 0.5 - g / k), DVec3::ZERO);
    d.gravity = DVec3::new(0.0, 0.0, -g);
    let mut floor = Plane::new(DVec3::new(0.0, 0.0, 2.0), DVec3::Z, 0);
    floor.velocity = u;
    d.walls.push(Wall::Plane(floor));
    let mut eng = engine(p, d, linear_law(k, 0.5, mu), 1e-3, 0.1);
    for step in 1..=200 {
        eng.advance_to(step as f64 * 1e-3);
        // The slot holds the force on the wall; the sphere feels the opposite.
        let on_sphere = -eng.wall_forces()[0];
        let normal = on_sphere.z;
        let tangential = DVec3::new(on_sphere.x, on_sphere.y, 0.0);
        assert!(normal > 0.0, "step {step}: sphere left the wall");
        assert!(tangential.length() <= mu * normal * (1.0 + 1e-12), "step {step}");
        assert!(tangential.dot(u) > 0.0, "step {step}: friction {tangential} against u {u}");
    }
    let v = eng.particles().vel[0];
    assert!(v.dot(u) > 0.0 && v.cross(u).length() < 1e-9 * u.length(), "{v}");
}

