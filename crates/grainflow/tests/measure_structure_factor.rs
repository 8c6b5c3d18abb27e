//! `measure::StructureFactor`: S(k) of sphere centres against closed forms — a Poisson gas
//! (S = 1), a gas with a density wave of amplitude A (S = 1 + (N − 1) A²/4 at the wave's
//! mode), the same wave in a Lees–Edwards box (found at the laboratory k only through the
//! sheared frame), a simple cubic lattice (S ≈ 0 below its first Bragg peak), and the
//! form factor and correlation length of a gas of compact clusters.

use glam::DVec3;
use grainflow::domain::LeesEdwards;
use grainflow::measure::StructureFactor;
use grainflow::{Domain, Particles};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const L: f64 = 24.0;

fn periodic_box() -> Domain {
    Domain::new(DVec3::ZERO, DVec3::splat(L), [true; 3], 0)
}

/// `n` centres drawn with density ∝ 1 + a cos(k·x + φ) (rejection sampling).
fn wave_gas(domain: &Domain, n: usize, a: f64, k: DVec3, seed: u64) -> Particles {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::default();
    while p.len() < n {
        let x = domain.lo + DVec3::new(rng.gen(), rng.gen(), rng.gen()) * domain.lengths();
        if rng.gen::<f64>() * (1.0 + a) < 1.0 + a * k.dot(x).cos() {
            p.push(x, DVec3::ZERO, 0.05, 1.0, 0);
        }
    }
    p
}

#[test]
fn a_poisson_gas_has_s_equal_to_one_at_every_k() {
    let domain = periodic_box();
    let p = wave_gas(&domain, 20_000, 0.0, DVec3::ZERO, 1);
    let sf = StructureFactor::measure(&p, &domain, 32).unwrap();
    let radial = sf.radial(std::f64::consts::TAU / L);
    assert!(radial.k.len() >= 6, "{radial:?}");
    let (mut sum, mut modes) = (0.0, 0);
    for i in 0..radial.k.len() {
        let z = (radial.s[i] - 1.0) / radial.error[i];
        assert!(
            z.abs() < 4.5,
            "shell {i}: S = {} ± {}",
            radial.s[i],
            radial.error[i]
        );
        sum += radial.s[i] * radial.modes[i] as f64;
        modes += radial.modes[i];
    }
    // Every mode's S is exponentially distributed about 1; over ~2000 independent modes
    // the mean is within a few per cent.
    let mean = sum / modes as f64;
    assert!(
        (mean - 1.0).abs() < 0.06,
        "mean S = {mean} over {modes} modes"
    );
    // No excess over the Poisson level, so no correlation length (most seeds; this one).
    assert_eq!(radial.correlation_length(f64::INFINITY), None);
}

#[test]
fn a_density_wave_shows_at_its_mode_with_the_closed_form_height() {
    let domain = periodic_box();
    let (n, a) = (20_000, 0.4);
    let k = DVec3::new(3.0, 0.0, 0.0) * std::f64::consts::TAU / L;
    let p = wave_gas(&domain, n, a, k, 2);
    let sf = StructureFactor::measure(&p, &domain, 32).unwrap();
    let (k_mode, s) = sf.at([3, 0, 0]);
    assert!((k_mode - k).length() < 1e-12);
    let expected = 1.0 + (n - 1) as f64 * a * a / 4.0;
    // |Σ e^{-ik·x}|² with a coherent part c = N a/2 and a Gaussian noise of variance N:
    // relative spread ≈ 2/√(N a²/4) ≈ 7%; 4 of those.
    assert!(
        (s / expected - 1.0).abs() < 0.28,
        "S = {s}, expected {expected}"
    );
    // Other modes stay at the gas value.
    let (_, other) = sf.at([0, 3, 0]);
    assert!(other < 10.0, "S(0,3,0) = {other}");
}

#[test]
fn a_wave_in_a_sheared_box_is_found_at_its_laboratory_wave_vector() {
    let mut domain = periodic_box();
    let offset = 9.0;
    domain.lees_edwards = Some(LeesEdwards {
        shear_rate: 1.0,
        offset,
    });
    // A wave that the sheared images continue: frame mode (2, 1, 0), laboratory
    // k = (q_s, q_y − (δ/L_y) q_s, 0).
    let unit = std::f64::consts::TAU / L;
    let k = DVec3::new(2.0 * unit, unit - offset / L * 2.0 * unit, 0.0);
    let (n, a) = (20_000, 0.4);
    let p = wave_gas(&domain, n, a, k, 3);
    // The sampled density must itself be Lees–Edwards periodic: exp(ik·x) at a sphere and
    // at its image (x + δ, y + L_y) agree.
    let image = DVec3::new(offset, L, 0.0);
    assert!((k.dot(image) / std::f64::consts::TAU).fract().abs() < 1e-12);
    let sf = StructureFactor::measure(&p, &domain, 32).unwrap();
    let (k_mode, s) = sf.at([2, 1, 0]);
    assert!((k_mode - k).length() < 1e-12, "{k_mode} vs {k}");
    let expected = 1.0 + (n - 1) as f64 * a * a / 4.0;
    assert!(
        (s / expected - 1.0).abs() < 0.28,
        "S = {s}, expected {expected}"
    );
    // Measured as if the box were not sheared, the wave is lost in the noise.
    let mut unsheared = domain.clone();
    unsheared.lees_edwards = None;
    let (_, s_lab) = StructureFactor::measure(&p, &unsheared, 32)
        .unwrap()
        .at([2, 1, 0]);
    assert!(s_lab < 0.2 * expected, "unsheared S = {s_lab}");
}

#[test]
fn a_lattice_has_almost_no_long_wave_fluctuations() {
    let domain = periodic_box();
    let mut p = Particles::default();
    for i in 0..24 {
        for j in 0..24 {
            for k in 0..24 {
                let x = DVec3::new(i as f64, j as f64, k as f64) + 0.5;
                p.push(x, DVec3::ZERO, 0.5, 1.0, 0);
            }
        }
    }
    let sf = StructureFactor::measure(&p, &domain, 32).unwrap();
    let radial = sf.radial(std::f64::consts::TAU / L);
    // The first Bragg peak is at 2π (spacing 1); everything measured lies below π·32/(2·24).
    for (k, s) in radial.k.iter().zip(&radial.s) {
        assert!(*s < 0.05, "S({k}) = {s}");
    }
}

#[test]
fn compact_clusters_give_their_form_factor_and_a_length_of_their_size() {
    // Clusters of `per` centres spread uniformly in balls of radius R, the balls placed at
    // random: S(k) = 1 + (per − 1) F(kR)² with F(q) = 3 (sin q − q cos q)/q³ the form
    // factor of a uniform ball.
    let domain = periodic_box();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let (clusters, per, r) = (800, 30, 1.5);
    let mut p = Particles::default();
    for _ in 0..clusters {
        let c = DVec3::new(rng.gen(), rng.gen(), rng.gen()) * L;
        let mut placed = 0;
        while placed < per {
            let d = DVec3::new(rng.gen(), rng.gen(), rng.gen()) * 2.0 - 1.0;
            if d.length_squared() <= 1.0 {
                p.push(
                    (c + d * r).rem_euclid(DVec3::splat(L)),
                    DVec3::ZERO,
                    0.05,
                    1.0,
                    0,
                );
                placed += 1;
            }
        }
    }
    let sf = StructureFactor::measure(&p, &domain, 48).unwrap();
    let dk = std::f64::consts::TAU / L;
    let radial = sf.radial(dk);
    let form = |q: f64| 3.0 * (q.sin() - q * q.cos()) / q.powi(3);
    for i in 0..radial.k.len() {
        // (The shell mean of F² at the shell's mean k: good to a few per cent here.)
        let expected = 1.0 + (per - 1) as f64 * form(radial.k[i] * r).powi(2);
        let tolerance = 4.5 * radial.error[i] + 0.05 * expected;
        assert!(
            (radial.s[i] - expected).abs() < tolerance,
            "k = {}: S = {} ± {}, expected {expected}",
            radial.k[i],
            radial.s[i],
            radial.error[i]
        );
    }
    // The same moment of the closed form at the measured shells' wave numbers.
    let excess = |k: f64| (per - 1) as f64 * form(k * r).powi(2);
    let expected = std::f64::consts::TAU * radial.k.iter().map(|&k| excess(k)).sum::<f64>()
        / radial.k.iter().map(|&k| k * excess(k)).sum::<f64>();
    let length = radial.correlation_length(f64::INFINITY).unwrap();
    assert!(
        (length / expected - 1.0).abs() < 0.1,
        "ℓ = {length}, expected {expected}"
    );
    // A length of a few cluster radii (2π/⟨k⟩ with ⟨k⟩ R ≈ 0.9 for a ball), well
    // inside the box.
    assert!(expected > 2.0 * r && expected < 0.5 * L, "{expected}");
}
