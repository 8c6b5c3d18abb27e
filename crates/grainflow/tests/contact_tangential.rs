//! Tangential models driven through prescribed displacement histories at a given normal
//! force: Mindlin's curve (25.14), Walton's incremental slip, the Coulomb spring.

use glam::DVec3;
use grainflow::contact::tangential::{CoulombSpring, Mindlin, WaltonFriction};
use grainflow::contact::{
    ContactKinematics, NormalForce, TangentialHistory, TangentialLaw, TangentialModel,
};
use grainflow::lab::{dissipated_energy, drive_tangential, piecewise_linear, CurvePoint};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const RADIUS: f64 = 0.0025; // R* of two 5 mm spheres
const SHEAR: f64 = 1.2e10; // G*
const MU: f64 = 0.4;

fn normal(force: f64) -> NormalForce {
    NormalForce {
        force,
        stiffness: 0.0,
        contact_radius: 1e-4,
    }
}

fn mindlin() -> Mindlin {
    Mindlin {
        shear_modulus: SHEAR,
        friction: MU,
    }
}

fn walton(exponent: f64, n: &NormalForce) -> WaltonFriction {
    WaltonFriction {
        stiffness: 8.0 * SHEAR * n.contact_radius,
        friction: MU,
        exponent,
    }
}

/// Eq. 25.14 with δ_f = 3μN/(16 G* a).
fn mindlin_curve(delta: f64, n: &NormalForce) -> f64 {
    let df = 3.0 * MU * n.force / (16.0 * SHEAR * n.contact_radius);
    MU * n.force * (1.0 - (1.0 - (delta / df).min(1.0)).powf(1.5))
}

fn drive(
    model: TangentialModel,
    n: &NormalForce,
    turning: &[f64],
    steps: usize,
) -> Vec<CurvePoint> {
    drive_tangential(&model, n, &piecewise_linear(turning, steps), RADIUS, 1e-3)
}

#[test]
fn mindlin_follows_25_14_up_to_full_slip() {
    let n = normal(2.0);
    let df = mindlin().full_slip_displacement(n.force, n.contact_radius);
    let curve = drive(
        TangentialModel::Mindlin(mindlin()),
        &n,
        &[0.0, 1.5 * df],
        3000,
    );
    let mut worst: f64 = 0.0;
    for p in curve.iter().skip(1) {
        let theory = mindlin_curve(p.displacement, &n);
        worst = worst.max((p.force - theory).abs() / theory);
    }
    println!("Mindlin: worst relative deviation from 25.14: {worst:.2e}");
    assert!(worst < 0.01);
    let at_full = curve.iter().find(|p| p.displacement >= df).unwrap();
    assert!((at_full.force - MU * n.force).abs() < 1e-9 * MU * n.force);
    assert!(curve
        .iter()
        .all(|p| p.force <= MU * n.force * (1.0 + 1e-12)));
}

#[test]
fn walton_with_one_third_follows_mindlin_on_first_loading() {
    let n = normal(2.0);
    let df = mindlin().full_slip_displacement(n.force, n.contact_radius);
    let curve = drive(
        TangentialModel::Walton(walton(1.0 / 3.0, &n)),
        &n,
        &[0.0, 1.2 * df],
        4000,
    );
    let mut worst: f64 = 0.0;
    for p in curve.iter().skip(1) {
        let theory = mindlin_curve(p.displacement, &n);
        worst = worst.max((p.force - theory).abs() / theory);
    }
    println!("Walton γ = 1/3 vs Mindlin 25.14: worst relative deviation {worst:.2e}");
    assert!(worst < 0.01);
}

#[test]
fn walton_approaches_mu_n_smoothly_and_never_exceeds_it() {
    let n = normal(2.0);
    for gamma in [1.0 / 3.0, 0.5, 1.0] {
        let curve = drive(
            TangentialModel::Walton(walton(gamma, &n)),
            &n,
            &[
                0.0,
                20.0 * mindlin().full_slip_displacement(n.force, n.contact_radius),
            ],
            4000,
        );
        let slopes: Vec<f64> = curve
            .windows(2)
            .map(|w| (w[1].force - w[0].force) / (w[1].displacement - w[0].displacement))
            .collect();
        assert!(
            slopes.windows(2).all(|s| s[1] <= s[0] + 1e-9 * s[0].abs()),
            "γ = {gamma}: stiffness must fall"
        );
        let last = curve.last().unwrap().force;
        println!("γ = {gamma}: T at 20 δ_f = {:.6} μN", last / (MU * n.force));
        assert!(last > 0.999 * MU * n.force && last <= MU * n.force);
    }
}

#[test]
fn walton_unloads_stiffer_and_reloads_along_a_steady_hysteresis_loop() {
    const CYCLES: usize = 10;
    let n = normal(2.0);
    let d1 = 0.5 * mindlin().full_slip_displacement(n.force, n.contact_radius);
    let steps = 2000;
    let model = walton(1.0 / 3.0, &n);
    let turning: Vec<f64> = std::iter::once(0.0)
        .chain((0..2 * CYCLES).map(|i| if i % 2 == 0 { d1 } else { -d1 }))
        .collect();
    let curve = drive(TangentialModel::Walton(model), &n, &turning, steps);
    let slope = |i: usize| {
        (curve[i + 1].force - curve[i].force) / (curve[i + 1].displacement - curve[i].displacement)
    };
    // Just before and just after the first reversal.
    let (before, after) = (slope(steps - 1), slope(steps));
    println!(
        "slope before reversal {before:.4e}, after {after:.4e}, k_t0 {:.4e}",
        model.stiffness
    );
    assert!(
        (after - model.stiffness).abs() < 0.01 * model.stiffness,
        "unloading restarts at k_t0"
    );
    // Loading slope at T1: k_t0 (1 − T1/μN)^{1/3}.
    let t1 = curve[steps].force;
    let expected = model.stiffness * (1.0 - t1 / (MU * n.force)).cbrt();
    assert!(
        (before - expected).abs() < 0.01 * expected,
        "{before} vs {expected}"
    );
    assert!(after > 1.3 * before, "unloads stiffer than it loaded");
    // Unloading lies above reloading at the same displacement (a loop, not a line).
    let unload_at_zero = curve[steps + steps / 2].force;
    let reload_at_zero = curve[2 * steps + steps / 2].force;
    println!("force at δ = 0: unloading {unload_at_zero:.4}, reloading {reload_at_zero:.4}");
    // Masing-like: the stiffer unloading crosses zero force before δ = 0, and the loop is
    // traversed clockwise (reloading above unloading).
    assert!(unload_at_zero < 0.0 && reload_at_zero > unload_at_zero + 0.1 * MU * n.force);
    // The loop settles towards a steady cycle (Walton's normalisation by μN ± T* is not
    // Masing's, so the first cycles ratchet slightly): the change of the turning-point force
    // from one cycle to the next shrinks, and so does the change of the dissipated energy.
    let f = |leg: usize| curve[leg * steps].force;
    let tops: Vec<f64> = (0..CYCLES).map(|c| f(1 + 2 * c)).collect();
    println!("turning forces at +δ1: {tops:.4?}");
    let changes: Vec<f64> = tops.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    assert!(changes.windows(2).all(|c| c[1] < c[0]), "{changes:?}");
    assert!(*changes.last().unwrap() < 2e-3 * MU * n.force);
    let cycle = |c: usize| dissipated_energy(&curve[(1 + 2 * c) * steps..=(3 + 2 * c) * steps]);
    let energies: Vec<f64> = (0..CYCLES - 1).map(cycle).collect();
    println!(
        "energy per cycle {:?}",
        energies
            .iter()
            .map(|e| format!("{e:.4e}"))
            .collect::<Vec<_>>()
    );
    assert!(energies.iter().all(|&e| e > 0.0));
    let (a, b) = (energies[energies.len() - 2], energies[energies.len() - 1]);
    assert!((a - b).abs() < 0.01 * b);
    assert!(curve
        .iter()
        .all(|p| p.force.abs() <= MU * n.force * (1.0 + 1e-12)));
}

/// A random tangential displacement history (2-D, or along x only) with a varying normal
/// force.
fn random_history(seed: u64, steps: usize, scale: f64, planar: bool) -> Vec<(DVec3, f64)> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut v = DVec3::ZERO;
    let y = if planar { 1.0 } else { 0.0 };
    (0..steps)
        .map(|_| {
            let kick = DVec3::new(rng.gen_range(-1.0..1.0), y * rng.gen_range(-1.0..1.0), 0.0);
            v = 0.9 * v + 0.1 * kick;
            (v * scale, rng.gen_range(0.5..3.0))
        })
        .collect()
}

fn run(model: &TangentialModel, history: &[(DVec3, f64)]) -> Vec<(DVec3, f64)> {
    let mut h = TangentialHistory::default();
    history
        .iter()
        .map(|&(slip, force)| {
            let k = ContactKinematics {
                overlap: 4e-6,
                overlap_rate: 0.0,
                normal: DVec3::Z,
                slip_velocity: slip,
                relative_spin: DVec3::ZERO,
                radius: RADIUS,
                mass: 1e-3,
                dt: 1.0,
            };
            (model.force(&k, &normal(force), &mut h), force)
        })
        .collect()
}

#[test]
fn walton_never_exceeds_mu_n_under_random_histories() {
    let n = normal(2.0);
    let scale = mindlin().full_slip_displacement(n.force, n.contact_radius) * 0.05;
    for seed in 0..4 {
        for gamma in [0.0, 1.0 / 3.0, 1.0] {
            let out = run(
                &TangentialModel::Walton(walton(gamma, &n)),
                &random_history(seed, 5000, scale, true),
            );
            let worst = out
                .iter()
                .map(|(t, f)| t.length() / (MU * f))
                .fold(0.0, f64::max);
            assert!(
                worst <= 1.0 + 1e-12,
                "seed {seed}, γ = {gamma}: |T|/μN = {worst}"
            );
            assert!(out.iter().all(|(t, _)| t.is_finite()));
        }
    }
}

#[test]
fn walton_with_gamma_zero_is_the_coulomb_spring() {
    let n = normal(2.0);
    let scale = mindlin().full_slip_displacement(n.force, n.contact_radius) * 0.05;
    let coulomb = TangentialModel::CoulombSpring(CoulombSpring {
        stiffness: walton(0.0, &n).stiffness,
        damping: 0.0,
        friction: MU,
    });
    // γ = 0 is the Coulomb spring exactly, in any history. As γ → 0 the stiffness below
    // the cap tends to k_t0; at the cap a 2-D slip turns T differently (Walton adds no
    // force along T there, Coulomb adds k_t0 Δs and rescales), so the limit is checked on a
    // slip along one axis.
    for (gamma, tol, planar) in [(0.0, 1e-9, true), (1e-4, 2e-3, false), (1e-6, 2e-5, false)] {
        let history = random_history(7, 5000, scale, planar);
        let w = run(&TangentialModel::Walton(walton(gamma, &n)), &history);
        let c = run(&coulomb, &history);
        let worst = w
            .iter()
            .zip(&c)
            .map(|((a, f), (b, _))| (*a - *b).length() / (MU * f))
            .fold(0.0, f64::max);
        println!("γ = {gamma}: worst |T_walton − T_coulomb| / μN = {worst:.2e}");
        assert!(worst < tol);
    }
}
