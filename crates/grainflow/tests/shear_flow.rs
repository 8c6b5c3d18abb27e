//! Lees–Edwards simple shear of soft, inelastic, frictional spheres (docs/conventions.md §2):
//! conserved peculiar momentum, a linear mean velocity profile of slope γ̇, the sign of
//! the shear stress, and which part of eq. 25.6 dominates in dilute and dense flow.

mod common;

use common::*;
use glam::{DMat3, DVec3};
use grainflow::domain::LeesEdwards;
use grainflow::measure::stress::entry;
use grainflow::measure::{peculiar_velocity, PressureTensor};
use grainflow::soft::SoftEngine;
use grainflow::Engine;

const RATE: f64 = 1.0;

/// n³ unit spheres on a simple cubic lattice at solid fraction `nu`, random velocities of
/// scale 0.5 γ̇ d on top of the streaming profile, e = 0.7, μ = 0.5, k = 2·10⁴.
fn sheared_gas(n: usize, nu: f64, seed: u64) -> SoftEngine {
    let a = (std::f64::consts::PI / (6.0 * nu)).cbrt();
    let (mut p, mut d) = lattice_gas(n, a, 0.5 * RATE, seed);
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: RATE,
        offset: 0.0,
    });
    for i in 0..p.len() {
        p.vel[i] += d.streaming_velocity(p.pos[i]);
    }
    engine(p, d, linear_law(2e4, 0.7, 0.5), 2e-4, 0.2)
}

/// Σ m c, the momentum of the peculiar velocities.
fn peculiar_momentum(eng: &SoftEngine) -> DVec3 {
    let (p, d) = (eng.particles(), eng.domain());
    (0..p.len())
        .map(|i| p.mass[i] * peculiar_velocity(d, p.pos[i], p.vel[i]))
        .sum()
}

#[test]
fn peculiar_momentum_is_conserved_across_the_sheared_faces() {
    // Σ m v_x itself jumps by m γ̇ L_y whenever a sphere crosses a sheared face; what the
    // images conserve is Σ m c (with Σ m v_y = 0, Σ m y only changes at crossings).
    let mut eng = sheared_gas(7, 0.3, 3);
    let scale: f64 = eng.particles().mass.iter().sum::<f64>() * RATE;
    // What one sphere crossing the top face changes Σ m v_x by.
    let jump = eng.particles().mass[0] * RATE * eng.domain().lengths().y;
    let c0 = peculiar_momentum(&eng);
    let v0 = eng.particles().momentum();
    let mut lab_change: f64 = 0.0;
    for _ in 0..40 {
        eng.advance_to(eng.time() + 0.05);
        lab_change = lab_change.max((eng.particles().momentum().x - v0.x).abs());
    }
    let drift = (peculiar_momentum(&eng) - c0).length() / scale;
    println!(
        "peculiar momentum drift {drift:.3e} (per total mass × γ̇); lab Σ m v_x moved by up to {:.2} m γ̇ L_y",
        lab_change / jump
    );
    assert!(drift < 1e-12, "peculiar momentum drift {drift}");
    assert!(
        lab_change > 0.5 * jump,
        "spheres must cross the sheared faces for the test to mean anything"
    );
    let p = eng.particles().momentum();
    assert!(p.y.abs() < 1e-12 * scale && p.z.abs() < 1e-12 * scale);
}

#[test]
fn mean_velocity_profile_is_linear_with_slope_of_the_shear_rate() {
    // 512 spheres at ν = 0.4 sheared to a strain of 6, profile averaged over strain 2–6.
    let mut eng = sheared_gas(8, 0.4, 5);
    let l = eng.domain().lengths().y;
    let bins = 8;
    let mut sum = vec![0.0; bins];
    let mut count = vec![0.0; bins];
    let mut pressure = DMat3::ZERO;
    let mut samples = 0.0;
    eng.advance_to(2.0 / RATE);
    while eng.time() < 6.0 / RATE - 1e-9 {
        eng.advance_to(eng.time() + 0.02 / RATE);
        let p = eng.particles();
        for (x, v) in p.pos.iter().zip(&p.vel) {
            let b = (((x.y - eng.domain().lo.y) / l * bins as f64) as usize).min(bins - 1);
            sum[b] += v.x;
            count[b] += 1.0;
        }
        pressure += PressureTensor::of(&mut eng).total();
        samples += 1.0;
    }
    // Least-squares line through the bin means at the bin centres.
    let yc = eng.domain().centre().y;
    let pts: Vec<(f64, f64)> = (0..bins)
        .map(|b| {
            let y = eng.domain().lo.y + (b as f64 + 0.5) * l / bins as f64;
            (y - yc, sum[b] / count[b])
        })
        .collect();
    let n = bins as f64;
    let (my, mu) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), (y, u)| (a + y / n, b + u / n));
    let slope = pts.iter().map(|(y, u)| (y - my) * (u - mu)).sum::<f64>()
        / pts.iter().map(|(y, _)| (y - my).powi(2)).sum::<f64>();
    let worst = pts
        .iter()
        .map(|(y, u)| (u - RATE * y).abs())
        .fold(0.0, f64::max);
    let pxy = entry(&pressure, 0, 1) / samples;
    println!(
        "slope {slope:.5} (γ̇ = {RATE}), intercept {mu:.2e}, largest bin deviation {:.2e} γ̇ L_y, P_xy {pxy:.4e}",
        worst / (RATE * l)
    );
    assert!((slope / RATE - 1.0).abs() < 0.02, "slope {slope}");
    assert!(
        mu.abs() < 0.02 * RATE * l,
        "mean velocity at the centre {mu}"
    );
    // Forward shear: P_xy < 0 (docs/conventions.md §3).
    assert!(pxy < 0.0, "P_xy = {pxy}");
}

fn trace(m: &DMat3) -> f64 {
    (0..3).map(|i| entry(m, i, i)).sum()
}

/// Time-averaged kinetic and contact traces over strain 1–3.
fn traces(nu: f64) -> (f64, f64) {
    let mut eng = sheared_gas(6, nu, 9);
    eng.advance_to(1.0 / RATE);
    let (mut kin, mut con, mut n) = (0.0, 0.0, 0.0);
    while eng.time() < 3.0 / RATE - 1e-9 {
        eng.advance_to(eng.time() + 0.02 / RATE);
        let p = PressureTensor::of(&mut eng);
        kin += trace(&p.kinetic);
        con += trace(&p.contact);
        n += 1.0;
    }
    (kin / n, con / n)
}

#[test]
fn dilute_flow_is_kinetic_and_dense_flow_collisional() {
    // Kinetic theory: P_contact / P_kinetic ≈ 2 (1 + e) ν g₀(ν), about 0.2 at ν = 0.05 and
    // about 10 at ν = 0.5.
    let (kin, con) = traces(0.05);
    println!(
        "ν = 0.05: kinetic {kin:.4e}, contact {con:.4e}, ratio {:.3}",
        con / kin
    );
    assert!(con < 0.5 * kin);
    let (kin, con) = traces(0.5);
    println!(
        "ν = 0.5: kinetic {kin:.4e}, contact {con:.4e}, ratio {:.3}",
        con / kin
    );
    assert!(con > 2.0 * kin);
}

/// Two spheres in a sheared box, far from any contact, moving with the streaming
/// profile plus the same peculiar velocity `c`.
fn free_pair(a: DVec3, b: DVec3, c: DVec3) -> SoftEngine {
    let mut d = grainflow::Domain::new(DVec3::ZERO, DVec3::new(9.0, 8.0, 7.0), [true; 3], 0);
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: RATE,
        offset: 2.5,
    });
    let mut p = grainflow::Particles::default();
    for x in [a, b] {
        p.push(
            x,
            d.streaming_velocity(x) + c,
            0.25,
            common::UNIT_DENSITY,
            0,
        );
    }
    engine(p, d, linear_law(2e4, 0.7, 0.5), 1e-3, 0.2)
}

#[test]
fn a_sphere_crossing_the_sheared_face_moves_on_continuously() {
    // b crosses the top face at t ≈ 0.1 (and re-enters at the bottom); a stays inside. With
    // equal peculiar velocities the separation follows the affine map exactly:
    // r(t) = r(0) + γ̇ r_y t x̂, through the wrap, with no jump of one step's offset change.
    let mut eng = free_pair(
        DVec3::new(4.0, 5.6, 3.0),
        DVec3::new(1.0, 7.9, 3.5),
        DVec3::new(0.1, 1.0, -0.2),
    );
    let r0 = eng
        .domain()
        .separation(eng.particles().pos[0], eng.particles().pos[1])
        .delta;
    let mut crossed = false;
    for _ in 0..400 {
        let y = eng.particles().pos[1].y;
        eng.step();
        crossed |= eng.particles().pos[1].y < y;
        let p = eng.particles();
        let r = eng.domain().separation(p.pos[0], p.pos[1]).delta;
        let expected = r0 + DVec3::new(RATE * r0.y * eng.time(), 0.0, 0.0);
        assert!(
            (r - expected).length() < 1e-9,
            "t = {}: separation {r} instead of {expected}",
            eng.time()
        );
    }
    assert!(crossed, "b must cross the sheared face");
}

/// What [`step_against_rebuild_every_step`] saw.
struct Compared {
    /// Spheres that crossed a sheared face.
    crossings: usize,
    /// Most contacts at once.
    most_contacts: usize,
    /// Every pair seen touching.
    touched: std::collections::BTreeSet<(usize, usize)>,
}

/// Steps `plain` (list rebuilt when the criterion asks) and `rebuilt` (rebuilt every step)
/// side by side, asserting identical contacts and states after every step.
fn step_against_rebuild_every_step(
    plain: &mut SoftEngine,
    rebuilt: &mut SoftEngine,
    steps: usize,
) -> Compared {
    let half = 0.5 * plain.domain().lengths().y;
    let mut seen = Compared {
        crossings: 0,
        most_contacts: 0,
        touched: Default::default(),
    };
    for s in 0..steps {
        let before: Vec<f64> = plain.particles().pos.iter().map(|x| x.y).collect();
        plain.step();
        rebuilt.force_rebuild();
        rebuilt.step();
        let contacts = plain.pair_contacts();
        assert_eq!(contacts, rebuilt.pair_contacts(), "contacts after step {s}");
        assert_eq!(
            plain.particles(),
            rebuilt.particles(),
            "state after step {s}"
        );
        seen.most_contacts = seen.most_contacts.max(contacts.len());
        seen.touched.extend(contacts.iter().map(|c| (c.a, c.b)));
        seen.crossings += (plain.particles().pos.iter().zip(&before))
            .filter(|(x, y)| (x.y - *y).abs() > half)
            .count();
    }
    seen
}

#[test]
fn streaming_cannot_bring_an_unlisted_pair_into_contact() {
    // Two pairs at Δy = 0.8 < R_a + R_b and Δx = −2.1, outside the list's range 2R + skin
    // = 1.2, moving exactly with the streaming profile (no peculiar motion, so only the
    // streaming term can trigger a rebuild): one inside the box, one through the sheared
    // face. Each closes at γ̇ Δy, is within 1.2 from t = 1.51 and touches at t = 1.875,
    // at 42° to the flow, where shear brings spheres together almost as fast as it can
    // (γ̇|r|/2). The bound rebuilds every skin / (γ̇ (2R + skin)/2) = 1/3 (t = 1.33, 1.67),
    // so the pairs are listed in time; a criterion with half that streaming term (builds
    // at 1.33 and 2.0) or none would miss both contacts.
    let make = || {
        let mut d = grainflow::Domain::new(DVec3::ZERO, DVec3::new(9.0, 8.0, 7.0), [true; 3], 0);
        d.lees_edwards = Some(LeesEdwards {
            shear_rate: RATE,
            offset: 2.5,
        });
        let mut p = grainflow::Particles::default();
        // b2's image above the top face is at x + offset: put it 2.1 behind a2.
        let b2_x = (6.0 - 2.1 - 2.5f64).rem_euclid(9.0);
        for x in [
            DVec3::new(6.0, 3.6, 1.5),
            DVec3::new(3.9, 4.4, 1.5),
            DVec3::new(6.0, 7.6, 5.0),
            DVec3::new(b2_x, 0.4, 5.0),
        ] {
            p.push(x, d.streaming_velocity(x), 0.5, common::UNIT_DENSITY, 0);
        }
        engine(p, d, linear_law(2e4, 0.7, 0.5), 5e-4, 0.2)
    };
    let (mut plain, mut rebuilt) = (make(), make());
    let p = plain.particles();
    for (a, b) in [(0, 1), (2, 3)] {
        let r = plain.domain().separation(p.pos[a], p.pos[b]).delta;
        assert!((r - DVec3::new(-2.1, 0.8, 0.0)).length() < 1e-12, "{r}");
    }
    let steps = 6_000;
    let seen = step_against_rebuild_every_step(&mut plain, &mut rebuilt, steps);
    let rebuilds = plain.rebuild_count();
    println!(
        "pairs touched {:?}, {rebuilds} rebuilds in {steps} steps",
        seen.touched
    );
    assert_eq!(
        seen.touched,
        [(0, 1), (2, 3)].into(),
        "both pairs must be sheared into contact"
    );
    // Five builds before the contacts; the lab-frame criterion built every ~0.0125.
    assert!((5..=40).contains(&rebuilds), "{rebuilds} rebuilds");
}

#[test]
fn sheared_dense_gas_is_bit_identical_to_rebuilding_every_step() {
    // 343 spheres at ν = 0.45 with random velocities of scale 2 γ̇ d on the streaming
    // profile, run for t = 0.5 to melt the lattice, then compared over another 2: many
    // contacts at any time, spheres crossing the sheared faces, the list rebuilt on demand
    // against every step.
    let a = (std::f64::consts::PI / (6.0 * 0.45)).cbrt();
    let (mut p, mut d) = lattice_gas(7, a, 2.0 * RATE, 13);
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: RATE,
        offset: 0.0,
    });
    for i in 0..p.len() {
        p.vel[i] += d.streaming_velocity(p.pos[i]);
    }
    let mut plain = engine(p, d, linear_law(2e4, 0.7, 0.5), 4e-4, 0.2);
    plain.advance_to(0.5);
    let mut rebuilt = plain.clone();
    let (steps, rebuilds) = (5_000, plain.rebuild_count());
    let seen = step_against_rebuild_every_step(&mut plain, &mut rebuilt, steps);
    let rebuilds = plain.rebuild_count() - rebuilds;
    println!(
        "{} face crossings, up to {} contacts, {rebuilds} rebuilds in {steps} steps",
        seen.crossings, seen.most_contacts
    );
    assert!(seen.crossings >= 10, "{} crossings", seen.crossings);
    assert!(seen.most_contacts >= 50, "{} contacts", seen.most_contacts);
    assert!(rebuilds < steps as u64 / 20, "{rebuilds} rebuilds");
}
