//! The pressure tensor of eq. 25.6 and the granular temperature against closed forms:
//! the kinetic part of a known velocity set in a sheared box, the contact part of one
//! overlapping pair (across the sheared face) and of a sphere on a wall, r ⊗ F by hand.

mod common;

use common::*;
use glam::{DMat3, DVec3};
use grainflow::domain::LeesEdwards;
use grainflow::measure::stress::{entry, outer};
use grainflow::measure::{PressureTensor, Temperature};
use grainflow::{Domain, Particles};

fn sheared_box(l: f64, rate: f64, offset: f64) -> Domain {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: rate,
        offset,
    });
    d
}

fn assert_close(got: &DMat3, want: &DMat3, tol: f64) {
    for i in 0..3 {
        for j in 0..3 {
            let (g, w) = (entry(got, i, j), entry(want, i, j));
            assert!((g - w).abs() <= tol, "entry ({i},{j}): {g} vs {w}");
        }
    }
}

#[test]
fn kinetic_part_and_temperature_match_the_closed_form() {
    let (l, rate) = (10.0, 2.0);
    let d = sheared_box(l, rate, 3.0);
    // Three spheres of different masses; peculiar velocities chosen, streaming added.
    let y = [1.0, 5.0, 8.5];
    let c = [
        DVec3::new(0.3, -0.2, 0.1),
        DVec3::new(-0.5, 0.4, 0.0),
        DVec3::new(0.1, 0.1, -0.7),
    ];
    let radius = [0.5, 0.4, 0.6];
    let mut p = Particles::default();
    for k in 0..3 {
        let x = DVec3::new(2.0 + k as f64, y[k], 4.0);
        let u = DVec3::new(rate * (y[k] - 0.5 * l), 0.0, 0.0);
        p.push(x, u + c[k], radius[k], UNIT_DENSITY, 0);
        p.omega[k] = DVec3::new(1.0, -2.0, 0.5 * k as f64);
    }
    let v = l.powi(3);
    // By hand: P_kin_ij = (1/V) Σ m c_i c_j.
    let mut want = DMat3::ZERO;
    for (m, c) in p.mass.iter().zip(&c) {
        for i in 0..3 {
            for j in 0..3 {
                want.col_mut(j)[i] += m * c[i] * c[j] / v;
            }
        }
    }
    let got = PressureTensor::kinetic_part(&p, &d);
    assert_close(&got, &want, 1e-15);
    let t = Temperature::measure(&p, &d);
    let m: f64 = p.mass.iter().sum();
    let t_want = (0..3)
        .map(|k| p.mass[k] * c[k].length_squared())
        .sum::<f64>()
        / (3.0 * m);
    let r_want = (0..3)
        .map(|k| p.inertia[k] * p.omega[k].length_squared())
        .sum::<f64>()
        / (3.0 * m);
    assert!((t.translational - t_want).abs() < 1e-14 * t_want);
    assert!((t.rotational - r_want).abs() < 1e-14 * r_want);
    println!(
        "P_kin_xy {:.6e}, T {:.6e}",
        entry(&got, 0, 1),
        t.translational
    );
}

#[test]
fn contact_part_of_an_overlapping_pair_across_the_sheared_face_is_r_times_f() {
    let (l, k) = (10.0, 1e4);
    let d = sheared_box(l, 1.0, 3.0);
    // a near the bottom; b's image below (x − offset, y − L) overlaps it.
    let delta = DVec3::new(0.3, -0.85, 0.2); // x_b(image) − x_a, |delta| < 1
    let xa = DVec3::new(5.0, 0.4, 5.0);
    let xb = xa + delta + DVec3::new(3.0, l, 0.0);
    let mut p = Particles::default();
    p.push(xa, DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    p.push(xb, DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    // Streaming velocities: the image of b then moves with a's profile continued, so the
    // pair's relative velocity is γ̇ Δy x̂; e = 1 (no dashpot), no friction: F = k α r̂.
    for i in 0..2 {
        let u = d.streaming_velocity(p.pos[i]);
        p.vel[i] = u;
    }
    let mut eng = engine(p, d, linear_law(k, 1.0, 0.0), 1e-4, 0.2);
    let alpha = 1.0 - delta.length();
    let force_on_b = k * alpha * delta.normalize();
    let want = outer(delta, force_on_b) * (1.0 / l.powi(3));
    let got = PressureTensor::of(&mut eng);
    assert_close(&got.contact, &want, 1e-12 * entry(&want, 1, 1).abs());
    // Streaming velocities carry no kinetic stress.
    assert_close(&got.kinetic, &DMat3::ZERO, 1e-15);
    println!(
        "contact P_yy {:.6e} (by hand {:.6e})",
        entry(&got.contact, 1, 1),
        entry(&want, 1, 1)
    );
}

#[test]
fn contact_part_of_a_sphere_pressed_on_a_wall_is_r_times_f() {
    let (l, k) = (4.0, 1e4);
    let d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true, true, false], 0);
    let mut p = Particles::default();
    let gap = 0.47; // centre to the z = 0 wall
    p.push(DVec3::new(2.0, 2.0, gap), DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    let mut eng = engine(p, d, linear_law(k, 1.0, 0.0), 1e-4, 0.2);
    // Wall as a, sphere as b: r = gap ẑ, F_b = k α ẑ.
    let alpha = 0.5 - gap;
    let mut want = DMat3::ZERO;
    want.col_mut(2)[2] = gap * k * alpha / l.powi(3);
    let got = PressureTensor::of(&mut eng);
    assert_close(&got.contact, &want, 1e-12 * entry(&want, 2, 2));
}

#[test]
fn frictional_contact_keeps_the_asymmetric_part() {
    // Two spheres pressed together and sliding past each other along x: the tangential
    // force makes r ⊗ F asymmetric, and eq. 25.6 keeps the full tensor.
    let l = 10.0;
    let d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    let mut p = Particles::default();
    p.push(
        DVec3::new(5.0, 5.0, 5.0),
        DVec3::new(-0.2, 0.0, 0.0),
        0.5,
        UNIT_DENSITY,
        0,
    );
    p.push(
        DVec3::new(5.0, 5.95, 5.0),
        DVec3::new(0.2, 0.0, 0.0),
        0.5,
        UNIT_DENSITY,
        0,
    );
    let mut eng = engine(p, d, linear_law(1e4, 0.9, 0.5), 1e-4, 0.2);
    for _ in 0..20 {
        eng.step();
    }
    let contacts = eng.pair_contacts();
    assert_eq!(contacts.len(), 1);
    let c = contacts[0];
    let want = outer(c.delta, c.force) * (1.0 / l.powi(3));
    let got = PressureTensor::of(&mut eng).contact;
    assert_close(&got, &want, 1e-12 * entry(&want, 1, 1).abs());
    let (xy, yx) = (entry(&got, 0, 1), entry(&got, 1, 0));
    println!("contact P_xy {xy:.4e}, P_yx {yx:.4e}");
    assert!(
        (xy - yx).abs() > 0.1 * xy.abs().max(yx.abs()),
        "{xy} vs {yx}"
    );
}
