//! Walls as objects (`grainflow::boundary`): plane geometry, the soft engine's forces against
//! a tilted and a moving plane, and the Lees–Edwards image helpers of `Domain`.

mod common;

use common::*;
use glam::DVec3;
use grainflow::boundary::{Plane, Wall};
use grainflow::{Domain, Engine, Particles};

/// A periodic box (no face walls) holding one unit sphere at `x` with velocity `v`.
fn one_sphere(x: DVec3, v: DVec3) -> (Particles, Domain) {
    let mut p = Particles::default();
    p.push(x, v, 0.5, UNIT_DENSITY, 0);
    (
        p,
        Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0),
    )
}

#[test]
fn plane_from_point_and_normal_equals_the_face_wall() {
    let d = Domain::new(
        DVec3::ZERO,
        DVec3::new(2.0, 3.0, 4.0),
        [true, true, false],
        0,
    );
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
        assert!(
            tangential.length() <= mu * normal * (1.0 + 1e-12),
            "step {step}"
        );
        assert!(
            tangential.dot(u) > 0.0,
            "step {step}: friction {tangential} against u {u}"
        );
    }
    let v = eng.particles().vel[0];
    assert!(
        v.dot(u) > 0.0 && v.cross(u).length() < 1e-9 * u.length(),
        "{v}"
    );
}

mod lees_edwards_helpers {
    //! The image arithmetic moved into `Domain` gives, bit for bit, what the engines
    //! computed in place before (the previous in-place formulas are the references here).
    use glam::DVec3;
    use grainflow::domain::LeesEdwards;
    use grainflow::Domain;
    use proptest::prelude::*;

    fn bits(x: DVec3) -> [u64; 3] {
        x.to_array().map(f64::to_bits)
    }

    /// A sheared periodic box with corner `lo`, lengths `l` and offset `f` × L_x.
    fn sheared(lo: DVec3, l: DVec3, shear_rate: f64, f: f64) -> Domain {
        let mut d = Domain::new(lo, lo + l, [true; 3], 0);
        let offset = f * l.x;
        d.lees_edwards = Some(LeesEdwards { shear_rate, offset });
        d
    }

    fn corner() -> impl Strategy<Value = DVec3> {
        (-5.0..5.0, -5.0..5.0, -5.0..5.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    fn lengths() -> impl Strategy<Value = DVec3> {
        (3.0..30.0, 3.0..30.0, 3.0..30.0).prop_map(|(x, y, z)| DVec3::new(x, y, z))
    }

    proptest! {
        #[test]
        fn wrap_through_face_is_the_engines_cross(
            lo in corner(), l in lengths(), rate in -2.0..2.0, f in 0.0..1.0,
            u in (0.0..1.0, 0.0..1.0, 0.0..1.0), v in (-3.0..3.0, -3.0..3.0, -3.0..3.0),
            axis in 0usize..3, up: bool,
        ) {
            let d = sheared(lo, l, rate, f);
            // The engines use hi − lo, which need not be `l` to the last bit.
            let l = d.lengths();
            let x0 = lo + DVec3::new(u.0, u.1, u.2) * l;
            let v0 = DVec3::new(v.0, v.1, v.2);
            let (mut x, mut v) = (x0, v0);
            let moved = d.wrap_through_face(&mut x, &mut v, axis, up);
            // Before: hard/engine.rs `cross`.
            let (mut xr, mut vr, le) = (x0, v0, d.lees_edwards.unwrap());
            let sign = if up { -1.0 } else { 1.0 };
            xr[axis] += sign * l[axis];
            if axis == 1 {
                xr.x += sign * le.offset;
                xr.x -= ((xr.x - d.lo.x) / l.x).floor() * l.x;
                vr.x += sign * le.shear_rate * l.y;
            }
            prop_assert_eq!(moved, axis == 1);
            prop_assert_eq!((bits(x), bits(v)), (bits(xr), bits(vr)));
        }

        #[test]
        fn sheared_repeats_are_the_engines_image_shift(
            lo in corner(), l in lengths(), rate in -2.0..2.0, f in 0.0..1.0,
            s in (-1.5..1.5, -1.0..1.0, -1.0..1.0), w in (-3.0..3.0, -3.0..3.0, -3.0..3.0),
            up: bool,
        ) {
            let d = sheared(lo, l, rate, f);
            // The engines use hi − lo, which need not be `l` to the last bit.
            let l = d.lengths();
            let wy = if up { 1.0 } else { -1.0 };
            let (r0, w0) = (DVec3::new(s.0, s.1, s.2) * l, DVec3::new(w.0, w.1, w.2));
            let (repeats, dv) = d.images().sheared_repeats(r0, w0, wy);
            // Before: the sheared branch of hard/engine.rs `predict_scan`.
            let le = d.lees_edwards.unwrap();
            let (mut r, mut w) = (r0, w0);
            r.x += wy * le.offset;
            r.x -= (r.x / l.x).round() * l.x;
            w.x += wy * (le.shear_rate * l.y);
            prop_assert_eq!(bits(dv), bits(w));
            for (k, repeat) in [-1.0, 0.0, 1.0].into_iter().zip(repeats) {
                prop_assert_eq!(bits(repeat), bits(r + DVec3::new(k * l.x, 0.0, 0.0)));
            }
        }

        #[test]
        fn stencil_columns_are_the_soft_grids_window(
            l in lengths(), f in 0.0..1.0, ci in 0usize..40, crossing in -1i8..=1, cells in 1usize..40,
            shear: bool,
        ) {
            let mut d = sheared(DVec3::ZERO, l, 1.0, f);
            if !shear {
                d.lees_edwards = None;
            }
            let (width, crossing) = (l.x / cells as f64, f64::from(crossing));
            // Before: soft/cells.rs `CellGrid::stencil`.
            let offset_cells = d.lees_edwards.map_or(0.0, |le| le.offset / width);
            let shift = crossing * offset_cells;
            let expected = if crossing != 0.0 && shear {
                ((ci as f64 - 1.0 - shift).floor() as i64, (ci as f64 + 1.0 - shift).floor() as i64 + 1)
            } else {
                (ci as i64 - 1, ci as i64 + 1)
            };
            prop_assert_eq!(d.stencil_columns(ci, crossing, width), expected);
        }
    }
}
