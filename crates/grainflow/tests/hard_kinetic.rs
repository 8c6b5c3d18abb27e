//! Kinetic theory closed forms: Carnahan–Starling pressure and the Enskog collision
//! frequency of elastic smooth spheres, Haff's law of homogeneous cooling, and
//! equipartition of perfectly rough elastic spheres.

use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::{CollapseKind, HardConfig};
use grainflow::hard::HardEngine;
use grainflow::simulation::Schedule;
use grainflow::{Engine, Simulation};
use std::f64::consts::PI;

fn elastic(cfg: HardConfig, sample_interval: f64) -> HardConfig {
    HardConfig {
        collapse: CollapseKind::None,
        sample_interval,
        ..cfg
    }
}

/// Carnahan–Starling p/(n k T).
fn carnahan_starling(nu: f64) -> f64 {
    (1.0 + nu + nu * nu - nu.powi(3)) / (1.0 - nu).powi(3)
}

/// Enskog collision frequency per sphere, ω = 4 n σ² g0 √(π T/m), g0 = (1 − ν/2)/(1 − ν)³.
fn enskog_frequency(nu: f64, t: f64) -> f64 {
    let n = 6.0 * nu / PI;
    let g0 = (1.0 - 0.5 * nu) / (1.0 - nu).powi(3);
    4.0 * n * g0 * (PI * t).sqrt()
}

/// 4,096 elastic smooth spheres at solid fraction `nu`: equilibrate 60 collisions per
/// sphere, then measure over 10⁶ collisions. The collisional pressure is the virial of
/// the impulses; Z = P/(n T) must be within 1% of Carnahan–Starling, and the collision
/// frequency within 1% of Enskog's. (512 spheres read about 0.4% high at ν = 0.4, a
/// finite-size effect; CS itself lies 0.3% below the accurate equation of state there.)
fn check_equation_of_state(nu: f64) {
    let (p, d) = simple_cubic(16, nu, 1.0, 0.0, 42);
    let n = p.len() as f64 / d.volume();
    // Sample about every 2 collisions per sphere.
    let dt = 2.0 / enskog_frequency(nu, 1.0);
    let engine = HardEngine::new(p, d, elastic(HardConfig::smooth(1.0), dt)).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(dt));
    e.advance_steps(30 * 4096);
    e.reset_measurements();
    e.advance_steps(1_000_000);
    let a = e.averages();
    let temperature = a.temperature.mean;
    let z = a.mean_pressure.mean / (n * temperature);
    let z_err = a.mean_pressure.stderr / (n * temperature);
    let cs = carnahan_starling(nu);
    let omega = a.collision_frequency.mean;
    let omega_e = enskog_frequency(nu, temperature);
    eprintln!(
        "ν = {nu}: Z = {z:.4} ± {z_err:.4} vs CS {cs:.4} ({:+.2}%); ω = {omega:.4} vs Enskog {omega_e:.4} ({:+.2}%)",
        100.0 * (z / cs - 1.0),
        100.0 * (omega / omega_e - 1.0)
    );
    assert!((z / cs - 1.0).abs() < 0.01, "Z {z} vs CS {cs}");
    assert!(
        z_err < 0.003 * cs,
        "statistics too poor for a 1% test: ± {z_err}"
    );
    assert!(
        (omega / omega_e - 1.0).abs() < 0.01,
        "ω {omega} vs {omega_e}"
    );
}

#[test]
fn carnahan_starling_at_0_1() {
    check_equation_of_state(0.1);
}

#[test]
fn carnahan_starling_at_0_2() {
    check_equation_of_state(0.2);
}

#[test]
fn carnahan_starling_at_0_3() {
    check_equation_of_state(0.3);
}

#[test]
fn carnahan_starling_at_0_4() {
    check_equation_of_state(0.4);
}

/// Homogeneous cooling of 4,096 smooth spheres, e = 0.9, ν = 0.05, started from an
/// equilibrated elastic gas: T(t) = T0/(1 + t/t0)² within 2% up to t = t0, with
/// t0 = 6/((1 − e²) ω_E(T0)) from the Enskog collision frequency (each collision removes
/// (1 − e²) T on average, so dT/dt = −(1 − e²) ω_E(T) T/3).
#[test]
fn haff_cooling_law() {
    let nu = 0.05;
    let e = 0.9;
    let (p, d) = simple_cubic(16, nu, 1.0, 0.0, 5);
    let mut eq = HardEngine::new(p, d, elastic(HardConfig::smooth(1.0), 1.0)).unwrap();
    eq.run_collisions(20 * 4096, f64::INFINITY);
    let cfg = HardConfig {
        collapse_time: 1e-9,
        sample_interval: 1e3,
        ..HardConfig::smooth(e)
    };
    let mut cool = HardEngine::new(eq.particles().clone(), eq.domain().clone(), cfg).unwrap();
    let (t_start, _) = cool.temperatures();
    let t0 = 6.0 / ((1.0 - e * e) * enskog_frequency(nu, t_start));
    for f in [0.25, 0.5, 1.0] {
        cool.advance_to(f * t0);
        let (t, _) = cool.temperatures();
        let haff = t_start / (1.0 + f).powi(2);
        eprintln!(
            "t = {f} t0: T = {t:.5} vs Haff {haff:.5} ({:+.2}%)",
            100.0 * (t / haff - 1.0)
        );
        assert!((t / haff - 1.0).abs() < 0.02, "t = {f} t0: T {t} vs {haff}");
    }
    assert_eq!(cool.counters().guarded, 0);
}

/// Perfectly rough elastic spheres (e = 1, β = 1) started without spin: energy is
/// conserved and the rotational temperature rises to the translational one (equipartition,
/// T_rot/T = 1), time-averaged within 2%.
#[test]
fn rough_spheres_equipartition() {
    let (p, d) = simple_cubic(8, 0.2, 1.0, 0.0, 8);
    let e0 = p.kinetic_energy();
    let dt = 1.0 / enskog_frequency(0.2, 1.0);
    let engine = HardEngine::new(p, d, elastic(HardConfig::lun_savage(1.0, 1.0), dt)).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(dt));
    e.advance_steps(20 * 512);
    let (t, tr) = e.hard().unwrap().temperatures();
    assert!(tr > 0.8 * t, "spin not yet excited: {tr} vs {t}");
    e.reset_measurements();
    e.advance_steps(200_000);
    let a = e.averages();
    let ratio = a.rotational_temperature.mean / a.temperature.mean;
    eprintln!(
        "T_rot/T = {ratio:.4} (T = {:.4} ± {:.4}, T_rot = {:.4} ± {:.4})",
        a.temperature.mean,
        a.temperature.stderr,
        a.rotational_temperature.mean,
        a.rotational_temperature.stderr
    );
    assert!((ratio - 1.0).abs() < 0.02, "T_rot/T = {ratio}");
    let p = e.particles();
    let total = p.kinetic_energy() + p.rotational_energy();
    assert!((total - e0).abs() < 1e-10 * e0, "energy {e0} -> {total}");
}
