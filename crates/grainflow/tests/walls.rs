//! Wall types beyond the plane (rectangle, cylinder, cone), rigid wall motion and the
//! loads the spheres exert on walls, against closed-form geometry and statics.

mod common;

use common::*;
use glam::DVec3;
use grainflow::boundary::{Cone, Cylinder, Plane, Rectangle, Wall};
use grainflow::{Domain, Engine, Particles};

const EPS: f64 = 1e-12;

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < EPS * (1.0 + b.length())
}

#[test]
fn rectangle_contact_is_with_its_face_its_edges_and_its_corners() {
    // 4 × 2 in the plane z = 1, edges along x and y.
    let w = Wall::Rectangle(Rectangle::new(
        DVec3::new(5.0, 5.0, 1.0),
        DVec3::Z,
        DVec3::X,
        2.0,
        1.0,
        0,
    ));
    // Above the face, and below it (either side touches).
    let c = w.contact(DVec3::new(6.5, 5.5, 1.3), 0.5);
    assert!((c.distance - 0.3).abs() < EPS && close(c.normal, -DVec3::Z));
    assert!((c.overlap - 0.2).abs() < EPS);
    let c = w.contact(DVec3::new(4.0, 4.5, 0.6), 0.5);
    assert!((c.distance - 0.4).abs() < EPS && close(c.normal, DVec3::Z));
    // Beyond the edge x = 7: the nearest point is on the edge, 0.3 out and 0.4 up.
    let c = w.contact(DVec3::new(7.3, 5.2, 1.4), 0.5);
    assert!((c.distance - 0.5).abs() < EPS);
    assert!(close(c.normal, DVec3::new(-0.6, 0.0, -0.8)));
    // Beyond the corner (7, 6, 1): distance √(0.2² + 0.2² + 0.1²) = 0.3.
    let x = DVec3::new(7.2, 6.2, 0.9);
    let c = w.contact(x, 0.5);
    assert!((c.distance - 0.3).abs() < EPS);
    assert!(close(c.normal, (DVec3::new(7.0, 6.0, 1.0) - x) / 0.3));
}

#[test]
fn rectangle_face_pushes_like_the_plane_it_lies_in() {
    let k = 1e4;
    let overlap = 0.01;
    let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
    let centre = DVec3::new(5.0, 5.0, 5.0);
    let edge = n.any_orthonormal_vector();
    let mut p = Particles::default();
    p.push(
        centre + (0.5 - overlap) * n + 0.3 * edge,
        DVec3::ZERO,
        0.5,
        UNIT_DENSITY,
        0,
    );
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    d.walls.push(Wall::Rectangle(Rectangle::new(
        centre, n, edge, 1.0, 1.0, 0,
    )));
    let eng = engine(p, d, linear_law(k, 0.5, 0.5), 1e-4, 0.1);
    let expected = k * overlap * n;
    assert!((eng.particles().force[0] - expected).length() < 1e-9 * expected.length());
}

#[test]
fn cylinder_contact_inside_outside_and_at_the_rim() {
    let axis = DVec3::new(0.0, 0.6, 0.8);
    let point = DVec3::new(5.0, 5.0, 5.0);
    let radial = DVec3::X;
    let drum = Wall::Cylinder(Cylinder::new(point, axis, 3.0, Some((-1.0, 2.0)), true, 0));
    let core = Wall::Cylinder(Cylinder::new(point, axis, 1.0, None, false, 0));
    // 2.2 from the axis, 1.5 along it.
    let x = point + 1.5 * axis + 2.2 * radial;
    let c = drum.contact(x, 1.0);
    assert!((c.distance - 0.8).abs() < EPS && close(c.normal, radial));
    let c = core.contact(x, 1.5);
    assert!((c.distance - 1.2).abs() < EPS && close(c.normal, -radial));
    assert!((c.overlap - 0.3).abs() < EPS);
    // Beyond the end s = 2: the rim circle, 0.5 further along and 0.4 inside.
    let x = point + 2.5 * axis + 2.6 * radial;
    let c = drum.contact(x, 1.0);
    let to_rim = 0.4 * radial - 0.5 * axis;
    assert!((c.distance - to_rim.length()).abs() < EPS);
    assert!(close(c.normal, to_rim / to_rim.length()));
}

#[test]
fn cone_contact_on_its_inner_surface_and_at_its_rims() {
    // Radius 1 at s = 0 opening to 3 at s = 2: the wall rises at 45°.
    let point = DVec3::new(5.0, 5.0, 2.0);
    let w = Wall::Cone(Cone::new(point, DVec3::Z, (1.0, 3.0), (0.0, 2.0), 0));
    let h = std::f64::consts::FRAC_1_SQRT_2;
    // At s = 1, ρ = 0.5: the surface ρ = 1 + s is (1 + 1 − 0.5)/√2 away, normal (−ŝ + ρ̂)/√2.
    let x = point + DVec3::new(0.0, 0.5, 1.0);
    let c = w.contact(x, 1.0);
    assert!((c.distance - 1.5 * h).abs() < EPS, "{}", c.distance);
    assert!(close(c.normal, DVec3::new(0.0, h, -h)));
    // Below the lower rim (s = −0.5, ρ = 0.9): nearest is the rim circle at (0, 1).
    let x = point + DVec3::new(0.9, 0.0, -0.5);
    let c = w.contact(x, 1.0);
    let to_rim = DVec3::new(0.1, 0.0, 0.5);
    assert!((c.distance - to_rim.length()).abs() < EPS);
    assert!(close(c.normal, to_rim / to_rim.length()));
}

#[test]
fn a_piston_moves_its_geometry_and_a_turning_drum_its_surface() {
    // A plane moving along its normal at u: the gap closes by u t.
    let mut piston = Plane::new(DVec3::new(0.0, 0.0, 8.0), -DVec3::Z, 0);
    piston.velocity = DVec3::new(0.0, 0.0, -0.5);
    let piston = Wall::Plane(piston);
    assert!(!piston.keeps_its_place());
    let x = DVec3::new(1.0, 2.0, 5.0);
    for t in [0.0, 1.0, 2.5] {
        let c = piston.contact_at(x, 0.5, t);
        assert!((c.distance - (3.0 - 0.5 * t)).abs() < EPS);
        assert_eq!(c.velocity, DVec3::new(0.0, 0.0, -0.5));
    }
    // A rectangle turning about its own x edge axis: after a quarter turn its normal ẑ
    // points along −ŷ... measured at a point in front of it.
    let mut flap = Rectangle::new(DVec3::ZERO, DVec3::Z, DVec3::X, 1.0, 1.0, 0);
    flap.angular_velocity = DVec3::new(std::f64::consts::PI, 0.0, 0.0);
    let flap = Wall::Rectangle(flap);
    let c = flap.contact_at(DVec3::new(0.2, -0.7, 0.3), 0.5, 0.5);
    // At t = 0.5 the rectangle lies in the x–z plane (y = 0): distance 0.7 along ŷ.
    assert!((c.distance - 0.7).abs() < 1e-9, "{}", c.distance);
    assert!(close(c.normal, DVec3::Y) || (c.normal - DVec3::Y).length() < 1e-9);
    // Its surface velocity at the contact point (0.2, 0, 0.3): ω × p.
    let expected = DVec3::new(std::f64::consts::PI, 0.0, 0.0).cross(DVec3::new(0.2, 0.0, 0.3));
    assert!((c.velocity - expected).length() < 1e-9);
    // A drum turning about its axis keeps its place; its surface moves at ω × (p − a).
    let mut drum = Cylinder::new(DVec3::new(5.0, 5.0, 5.0), DVec3::X, 4.0, None, true, 0);
    drum.angular_velocity = DVec3::new(2.0, 0.0, 0.0);
    let drum = Wall::Cylinder(drum);
    assert!(drum.keeps_its_place());
    let c = drum.contact_at(DVec3::new(6.0, 5.0, 2.0), 0.5, 7.0);
    assert!((c.distance - 1.0).abs() < EPS && close(c.normal, -DVec3::Z));
    assert!(close(c.velocity, DVec3::new(0.0, 8.0, 0.0)));
}

#[test]
fn a_settled_bed_weighs_on_its_floor() {
    // Sixteen columns of three spheres each (radii 0.3 … 0.45, a different one in every
    // column) dropped onto the floor of a box periodic in x and y, damped by a low
    // restitution: once they rest, the floor carries the whole weight Σ m g.
    let g = 10.0;
    let mut p = Particles::default();
    for i in 0..4 {
        for j in 0..4 {
            let r = 0.3 + 0.01 * (4 * i + j) as f64;
            for k in 0..3 {
                let x = DVec3::new(0.75 + 1.5 * i as f64, 0.75 + 1.5 * j as f64, 0.0);
                let z = r + 0.05 + k as f64 * (2.0 * r + 0.1);
                p.push(x + z * DVec3::Z, DVec3::ZERO, r, UNIT_DENSITY, 0);
            }
        }
    }
    let weight = p.total_mass() * g;
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(6.0, 6.0, 8.0),
        [true, true, false],
        0,
    );
    d.gravity = DVec3::new(0.0, 0.0, -g);
    let mut eng = engine(p, d, linear_law(1e4, 0.2, 0.5), 2e-4, 0.1);
    eng.advance_to(6.0);
    let ke = eng.particles().kinetic_energy();
    assert!(ke < 1e-12 * weight, "still moving: kinetic energy {ke}");
    let floor = eng.wall_loads()[0];
    assert!(
        (floor.force.z + weight).abs() < 1e-9 * weight,
        "floor load {} vs weight {weight}",
        floor.force
    );
    assert!(floor.force.truncate().length() < 1e-9 * weight);
    // The lid carries nothing.
    assert_eq!(eng.wall_loads()[1].force, DVec3::ZERO);
}

#[test]
fn a_sphere_on_a_turning_drum_bottom_feels_coulomb_friction() {
    // A sphere resting on the bottom of a drum (axis x) that turns at ω: while it slides,
    // the friction on it is μ N along the surface velocity, and its moment about the drum
    // axis is R_drum μ N (the normal force points through the axis).
    let (k, mu, g, big_r, omega) = (1e5, 0.3, 10.0, 4.0, 3.0);
    let centre = DVec3::new(5.0, 5.0, 5.0);
    let mut p = Particles::default();
    let m_over_k = UNIT_DENSITY * std::f64::consts::PI / 6.0 * g / k;
    p.push(
        centre - DVec3::new(0.0, 0.0, big_r - 0.5 + m_over_k),
        DVec3::ZERO,
        0.5,
        UNIT_DENSITY,
        0,
    );
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    d.gravity = DVec3::new(0.0, 0.0, -g);
    let mut drum = Cylinder::new(centre, DVec3::X, big_r, None, true, 0);
    drum.angular_velocity = DVec3::new(omega, 0.0, 0.0);
    d.walls.push(Wall::Cylinder(drum));
    let mut eng = engine(p, d, linear_law(k, 0.5, mu), 1e-4, 0.1);
    let mut sliding = 0;
    for _ in 0..2000 {
        eng.step();
        let load = eng.wall_loads()[0];
        let p = eng.particles();
        let n_hat = (p.pos[0] - centre).normalize();
        // On the wall: normal part along the outward radius, tangential part the rest.
        let normal = load.force.dot(n_hat);
        let tangential = load.force - normal * n_hat;
        assert!(normal > 0.0, "the sphere left the drum");
        // Surface velocity at the bottom: ω x̂ × (−R ẑ) = ω R ŷ; the slip speed of the
        // sphere's contact point relative to it.
        let contact_point = centre + big_r * n_hat;
        let surface = drum.angular_velocity.cross(contact_point - centre);
        let slip = p.vel[0] + p.omega[0].cross(contact_point - p.pos[0]) - surface;
        if slip.length() > 1e-3 {
            sliding += 1;
            assert!(
                (tangential.length() - mu * normal).abs() < 1e-6 * mu * normal,
                "|F_t| {} vs μN {}",
                tangential.length(),
                mu * normal
            );
            // The wall feels the friction along the sphere's slip (opposite its own surface
            // motion), the sphere along the surface velocity.
            assert!(tangential.dot(surface) < 0.0);
            assert!(
                (load.torque.x.abs() - big_r * tangential.length()).abs()
                    < 1e-6 * big_r * tangential.length(),
                "torque {} vs R μ N {}",
                load.torque,
                big_r * tangential.length()
            );
        }
    }
    assert!(
        sliding > 100,
        "the sphere must slide a while: {sliding} steps"
    );
}

#[test]
fn a_piston_strikes_a_resting_sphere_at_the_right_time_and_speed() {
    // A plane at z = 8 moving down at 1 towards a sphere of radius 0.5 resting at z = 5,
    // no gravity: contact starts when the plane reaches z = 5.5, at t = 2.5, and the sphere
    // leaves with −(1 + e) (the wall's infinite mass: the relative speed 1 reverses to e).
    let (k, e, dt) = (1e4, 0.6, 1e-4);
    let mut p = Particles::default();
    p.push(DVec3::new(5.0, 5.0, 5.0), DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(10.0, 10.0, 10.0),
        [true, true, false],
        0,
    );
    let mut piston = Plane::new(DVec3::new(0.0, 0.0, 8.0), -DVec3::Z, 0);
    piston.velocity = DVec3::new(0.0, 0.0, -1.0);
    d.walls.push(Wall::Plane(piston));
    let mut eng = engine(p, d, linear_law(k, e, 0.0), dt, 0.1);
    let mut first = None;
    while eng.time() < 2.9 {
        eng.step();
        if first.is_none() && eng.wall_loads()[2].force != DVec3::ZERO {
            first = Some(eng.time());
        }
    }
    let first = first.expect("the piston must reach the sphere");
    assert!(
        first > 2.5 && first <= 2.5 + dt + 1e-9,
        "first contact at {first}"
    );
    let v = eng.particles().vel[0];
    assert_eq!(
        eng.wall_loads()[2].force,
        DVec3::ZERO,
        "contact over by t = 2.9"
    );
    assert!(
        (v.z + 1.0 + e).abs() < 2e-3 * (1.0 + e),
        "v = {v}, expected −(1 + {e})"
    );
}
