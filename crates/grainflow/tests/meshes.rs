//! Triangle-mesh walls in the soft engine against closed forms: one contact where a sphere
//! presses on a shared edge or vertex, two in a concave corner, a sphere resting on a mesh
//! floor, and mesh motion.

mod common;

use common::*;
use glam::DVec3;
use grainflow::boundary::{Mesh, Plane, Wall};
use grainflow::{Domain, Engine, Particles};

const K: f64 = 1e4;
const R: f64 = 0.5;

/// A periodic box without face walls, holding `mesh`.
fn open_box(mesh: Mesh) -> Domain {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    d.meshes.push(mesh);
    d
}

/// One sphere of radius R at `x`, at rest.
fn sphere_at(x: DVec3) -> Particles {
    let mut p = Particles::default();
    p.push(x, DVec3::ZERO, R, UNIT_DENSITY, 0);
    p
}

/// The square [x0, x1] × [y0, y1] at height z as two triangles sharing the diagonal from
/// (x0, y0) to (x1, y1).
fn square(x0: f64, x1: f64, y0: f64, y1: f64, z: f64) -> Vec<[DVec3; 3]> {
    let v = |x, y| DVec3::new(x, y, z);
    vec![
        [v(x0, y0), v(x1, y0), v(x1, y1)],
        [v(x0, y0), v(x1, y1), v(x0, y1)],
    ]
}

/// The force on a sphere at `x` against `mesh` (the engine's initial evaluation), and the
/// number of contacts.
fn force_against(mesh: Mesh, x: DVec3) -> (DVec3, usize) {
    let eng = engine(
        sphere_at(x),
        open_box(mesh),
        linear_law(K, 0.5, 0.5),
        1e-4,
        0.1,
    );
    (eng.particles().force[0], eng.contact_count())
}

/// The force on a sphere at `x` against the plane z = 5 (normal +z).
fn plane_force(x: DVec3) -> DVec3 {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    d.walls
        .push(Wall::Plane(Plane::new(DVec3::splat(5.0), DVec3::Z, 0)));
    let eng = engine(sphere_at(x), d, linear_law(K, 0.5, 0.5), 1e-4, 0.1);
    eng.particles().force[0]
}

#[test]
fn a_sphere_on_the_shared_edge_of_two_coplanar_triangles_feels_one_plane() {
    let depth = 0.01;
    // Above the midpoint of the shared diagonal from (4, 4) to (6, 6).
    let x = DVec3::new(5.0, 5.0, 5.0 + R - depth);
    let (f, contacts) = force_against(Mesh::new(square(4.0, 6.0, 4.0, 6.0, 5.0), 0), x);
    let one_plane = plane_force(x);
    assert!((one_plane - K * depth * DVec3::Z).length() < 1e-12 * K * depth);
    assert_eq!(contacts, 1, "one contact on the edge");
    assert!(
        (f - one_plane).length() < 1e-12 * one_plane.length(),
        "{f} vs {one_plane}"
    );
}

#[test]
fn a_sphere_on_a_vertex_shared_by_six_coplanar_triangles_feels_one_plane() {
    let c = DVec3::splat(5.0);
    let rim = |k: usize| {
        let phi = std::f64::consts::PI / 3.0 * k as f64;
        c + 1.5 * DVec3::new(phi.cos(), phi.sin(), 0.0)
    };
    let fan: Vec<[DVec3; 3]> = (0..6).map(|k| [c, rim(k), rim(k + 1)]).collect();
    let depth = 0.02;
    let x = c + (R - depth) * DVec3::Z;
    let (f, contacts) = force_against(Mesh::new(fan, 0), x);
    assert_eq!(contacts, 1, "one contact on the vertex");
    let one_plane = plane_force(x);
    assert!(
        (f - one_plane).length() < 1e-12 * one_plane.length(),
        "{f} vs {one_plane}"
    );
}

#[test]
fn a_sphere_in_a_concave_corner_feels_both_planes() {
    // A floor z = 4 (x ≥ 4) and a wall x = 4 (z ≥ 4), two triangles each, meeting at the
    // line x = 4, z = 4: a 90° concave corner.
    let mut facets = square(4.0, 7.0, 3.0, 7.0, 4.0);
    let w = |y, z| DVec3::new(4.0, y, z);
    facets.push([w(3.0, 4.0), w(7.0, 4.0), w(7.0, 7.0)]);
    facets.push([w(3.0, 4.0), w(7.0, 7.0), w(3.0, 7.0)]);
    let (into_wall, into_floor) = (0.01, 0.02);
    let x = DVec3::new(4.0 + R - into_wall, 5.2, 4.0 + R - into_floor);
    let (f, contacts) = force_against(Mesh::new(facets, 0), x);
    assert_eq!(contacts, 2, "one contact with each face");
    let expected = K * (into_wall * DVec3::X + into_floor * DVec3::Z);
    assert!(
        (f - expected).length() < 1e-12 * expected.length(),
        "{f} vs {expected}"
    );
}

#[test]
fn a_sphere_near_a_convex_edge_touches_only_the_nearer_facet() {
    // A roof: two facets rising to the ridge y = 5, z = 5 at 45°; a sphere above the left
    // facet near the ridge touches it, and the right facet's nearest point is the ridge,
    // which lies on the left one.
    let v = DVec3::new;
    let facets = vec![
        [v(3.0, 3.0, 3.0), v(7.0, 3.0, 3.0), v(7.0, 5.0, 5.0)],
        [v(3.0, 3.0, 3.0), v(7.0, 5.0, 5.0), v(3.0, 5.0, 5.0)],
        [v(3.0, 5.0, 5.0), v(7.0, 5.0, 5.0), v(7.0, 7.0, 3.0)],
        [v(3.0, 5.0, 5.0), v(7.0, 7.0, 3.0), v(3.0, 7.0, 3.0)],
    ];
    let n = DVec3::new(0.0, -1.0, 1.0) / 2f64.sqrt();
    let depth = 0.03;
    // The foot of the centre on the left facet, 0.1 from the ridge.
    let foot = DVec3::new(5.2, 5.0 - 0.1 / 2f64.sqrt(), 5.0 - 0.1 / 2f64.sqrt());
    let (f, contacts) = force_against(Mesh::new(facets, 0), foot + (R - depth) * n);
    assert_eq!(contacts, 1);
    let expected = K * depth * n;
    assert!(
        (f - expected).length() < 1e-12 * expected.length(),
        "{f} vs {expected}"
    );
}

/// A sphere dropped onto a mesh floor z = 1 of 6 × 6 unit squares (two triangles each)
/// spanning a box periodic in x and y (closed in z by the face planes), above a diagonal.
fn mesh_floor(vel: DVec3, mu: f64) -> grainflow::soft::SoftEngine {
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(6.0, 6.0, 6.0),
        [true, true, false],
        0,
    );
    let tiles = (0..36).flat_map(|k| {
        let (x, y) = ((k % 6) as f64, (k / 6) as f64);
        square(x, x + 1.0, y, y + 1.0, 1.0)
    });
    d.meshes.push(Mesh::new(tiles.collect(), 0));
    d.gravity = DVec3::new(0.0, 0.0, -10.0);
    let mut p = Particles::default();
    p.push(
        DVec3::new(2.5, 2.5, 1.0 + R + 0.05),
        vel,
        R,
        UNIT_DENSITY,
        0,
    );
    engine(p, d, linear_law(K, 0.2, mu), 2e-4, 0.1)
}

#[test]
fn a_sphere_settles_on_a_mesh_floor_at_r_minus_the_static_overlap() {
    let mut eng = mesh_floor(DVec3::ZERO, 0.5);
    eng.advance_to(3.0);
    let p = eng.particles();
    let weight = p.mass[0] * 10.0;
    assert!(p.kinetic_energy() < 1e-12 * weight, "still moving");
    // At rest k δ = m g: the centre at 1 + R − m g/k (one contact, not two, on the diagonal).
    let height = 1.0 + R - weight / K;
    assert!(
        (p.pos[0].z - height).abs() < 1e-9,
        "z = {} vs {height}",
        p.pos[0].z
    );
    // Loads: the two face planes, then the mesh.
    let loads = eng.wall_loads();
    assert_eq!(loads.len(), 3);
    let floor = loads[2];
    assert!(
        (floor.force.z + weight).abs() < 1e-9 * weight,
        "floor load {} vs weight {weight}",
        floor.force
    );
    assert!(floor.force.truncate().length() < 1e-9 * weight);
    // The torque about the floor's pivot (its centroid (3, 3, 1)) is (p − a) × F.
    let arm = DVec3::new(p.pos[0].x, p.pos[0].y, 1.0) - DVec3::new(3.0, 3.0, 1.0);
    let torque = arm.cross(floor.force);
    assert!((floor.torque - torque).length() < 1e-9 * weight);
}

#[test]
fn a_sphere_sliding_across_the_periodic_faces_stays_on_the_mesh_floor() {
    // Without friction it slides on at (6, 4.3), crossing the x face (6 long) three times
    // and the y face twice in 3 time units: the contact is found on the far side of every
    // crossing, from the images looked up at the rebuilds.
    let mut eng = mesh_floor(DVec3::new(6.0, 4.3, 0.0), 0.0);
    let weight = eng.particles().mass[0] * 10.0;
    eng.advance_to(1.0);
    let (mut lowest, mut crossings) = (f64::INFINITY, 0);
    for _ in 0..600 {
        let x = eng.particles().pos[0].x;
        eng.advance_steps(25, f64::INFINITY);
        crossings += usize::from(eng.particles().pos[0].x < x);
        lowest = lowest.min(eng.particles().pos[0].z);
    }
    let rest = 1.0 + R - weight / K;
    assert_eq!(crossings, 3);
    // Settled before it slides, it stays at rest height (a contact missed for the steps
    // until the next rebuild would let it fall by ½ g t², over 10⁻⁴ here).
    assert!(
        (lowest - rest).abs() < 1e-6,
        "fell to z = {lowest} (rest {rest})"
    );
}

#[test]
fn a_rebuild_never_changes_a_mesh_force() {
    let mut plain = mesh_floor(DVec3::new(0.7, 0.2, 0.0), 0.5);
    let mut rebuilt = mesh_floor(DVec3::new(0.7, 0.2, 0.0), 0.5);
    for _ in 0..3000 {
        plain.step();
        rebuilt.force_rebuild();
        rebuilt.step();
    }
    assert!(rebuilt.rebuild_count() > plain.rebuild_count() + 2000);
    assert_eq!(plain.particles().pos, rebuilt.particles().pos);
    assert_eq!(plain.particles().omega, rebuilt.particles().omega);
}

#[test]
fn a_moving_mesh_moves_its_facets_and_their_surface_velocity() {
    let mut m = Mesh::new(square(4.0, 6.0, 4.0, 6.0, 5.0), 0);
    // Rising at 0.1 and turning at 0.5 about the vertical axis through (5, 5, 5).
    m.velocity = DVec3::new(0.0, 0.0, 0.1);
    m.angular_velocity = DVec3::new(0.0, 0.0, 0.5);
    assert_eq!(m.pivot, DVec3::splat(5.0));
    let t = 2.0;
    // The facet rose by 0.2; the point above (5.5, 5.0) is 0.5 from the axis.
    let x = DVec3::new(5.5, 5.0, 6.0);
    let c = (0..2)
        .map(|f| m.contact_at(f, x, R, t))
        .min_by(|a, b| a.distance.total_cmp(&b.distance))
        .unwrap();
    assert!((c.distance - 0.8).abs() < 1e-12, "{}", c.distance);
    assert!((c.normal + DVec3::Z).length() < 1e-12);
    let expected = DVec3::new(0.0, 0.5 * 0.5, 0.1);
    assert!((c.velocity - expected).length() < 1e-12, "{}", c.velocity);
    // A square of side 2 turning about its centre: its corners (√2 away) are fastest.
    assert!((m.fastest_point_speed() - (0.1 + 0.5 * 2f64.sqrt())).abs() < 1e-12);
}
