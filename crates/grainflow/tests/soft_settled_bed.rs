//! A bed settled on a floor: the floor carries the whole weight.

mod common;

use common::*;
use glam::DVec3;
use grainflow::{Domain, Engine, Particles};
use rand::{Rng, SeedableRng};

#[test]
fn floor_force_equals_total_weight_once_settled() {
    // 216 polydisperse spheres dropped from a loose lattice into a box periodic in x, y.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let mut p = Particles::default();
    for i in 0..6 {
        for j in 0..6 {
            for k in 0..6 {
                let x = DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 * 1.2 + 0.7) * 1.1;
                p.push(x, DVec3::ZERO, rng.gen_range(0.4..0.5), UNIT_DENSITY, 0);
            }
        }
    }
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(6.6, 6.6, 12.0),
        [true, true, false],
        0,
    );
    d.gravity = DVec3::new(0.0, 0.0, -1.0);
    let weight = p.total_mass() * d.gravity;
    let mut eng = engine(p, d, linear_law(1e4, 0.3, 0.5), 1e-3, 0.1);
    let floor = eng
        .domain()
        .walls
        .iter()
        .position(|w| w.gap(DVec3::ZERO) == 0.0 && w.gap(DVec3::Z) == 1.0)
        .unwrap();
    eng.advance_to(60.0);
    let ke = eng.particles().kinetic_energy() / eng.particles().total_mass();
    assert!(ke < 1e-6, "bed still moving: kinetic energy per mass {ke}");
    let f = eng.wall_forces()[floor];
    let rel = (f - weight).length() / weight.length();
    assert!(rel < 0.005, "floor force {f} vs weight {weight}: {rel}");
    println!(
        "floor force / weight − 1 = {:+.3e} (kinetic energy per mass {ke:.2e})",
        f.z / weight.z - 1.0
    );
}
