//! Conservation laws and determinism of the soft engine: momentum in a periodic gas,
//! angular momentum of a frictional cluster, thread-count independence, neighbour-list
//! rebuilds that never change a force, and bit-identical resume from a checkpoint.

mod common;

use common::*;
use glam::DVec3;
use grainflow::contact::CoulombHistory;
use grainflow::soft::SoftEngine;
use grainflow::{Domain, Engine, Particles};

/// 1000 spheres at solid fraction ≈ 0.45, frictional and inelastic, colliding.
fn dense_gas() -> SoftEngine {
    let (p, d) = lattice_gas(10, 1.06, 1.0, 11);
    engine(p, d, linear_law(2e5, 0.7, 0.5), 1e-4, 0.2)
}

#[test]
fn linear_momentum_is_conserved_in_a_periodic_gas() {
    let mut eng = dense_gas();
    let p0 = eng.particles().momentum();
    let scale: f64 = eng
        .particles()
        .mass
        .iter()
        .zip(&eng.particles().vel)
        .map(|(m, v)| m * v.length())
        .sum();
    let mut collided = 0;
    for _ in 0..20 {
        eng.advance_to(eng.time() + 0.01);
        collided = collided.max(eng.contact_count());
    }
    assert!(
        collided > 50,
        "the gas must actually collide ({collided} contacts)"
    );
    let drift = (eng.particles().momentum() - p0).length() / scale;
    assert!(drift < 1e-12, "relative momentum drift {drift}");
    println!("momentum drift {drift:.3e} with up to {collided} contacts");
}

#[test]
fn angular_momentum_of_an_isolated_frictional_cluster_is_conserved() {
    // Four spheres pressed together, spinning and orbiting: friction transfers spin to orbit.
    let mut p = Particles::default();
    let c = DVec3::splat(10.0);
    let offsets = [
        DVec3::new(0.49, 0.0, 0.0),
        DVec3::new(-0.49, 0.0, 0.0),
        DVec3::new(0.0, 0.97, 0.1),
        DVec3::new(0.1, -0.2, 0.96),
    ];
    for (n, o) in offsets.iter().enumerate() {
        p.push(
            c + *o,
            DVec3::new(0.1 * n as f64, -0.2, 0.05) + o.cross(DVec3::Z),
            0.5,
            UNIT_DENSITY,
            0,
        );
        p.omega[n] = DVec3::new(3.0, -1.0 + n as f64, 2.0);
    }
    let mean = p.momentum() / p.total_mass();
    p.vel.iter_mut().for_each(|u| *u -= mean);
    let d = Domain::new(DVec3::ZERO, DVec3::splat(20.0), [true; 3], 0);
    let mut eng = engine(p, d, linear_law(1e4, 0.5, 0.8), 2e-4, 0.3);
    let l0 = eng.particles().angular_momentum();
    let spin0: f64 = eng.particles().omega.iter().map(|w| w.length()).sum();
    eng.advance_to(0.2);
    let l1 = eng.particles().angular_momentum();
    let spin1: f64 = eng.particles().omega.iter().map(|w| w.length()).sum();
    assert!(
        (spin1 - spin0).abs() > 1e-3 * spin0,
        "friction must act on the spins"
    );
    let rel = (l1 - l0).length() / l0.length();
    assert!(rel < 1e-12, "relative angular momentum drift {rel}");
    println!("angular momentum drift {rel:.3e}");
}

fn run_in_pool(threads: usize, steps: u64) -> Particles {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut eng = dense_gas();
        for _ in 0..steps {
            eng.step();
        }
        eng.particles().clone()
    })
}

#[test]
fn one_thread_and_two_threads_give_bit_identical_states() {
    assert_eq!(run_in_pool(1, 400), run_in_pool(2, 400));
}

#[test]
fn forced_neighbour_rebuilds_never_change_a_sliding_contact() {
    // Two spheres pressed together and sheared past each other: the Coulomb spring loads
    // then slides. One run rebuilds its list every step, the other only when needed.
    let make = || {
        let mut p = Particles::default();
        p.push(
            DVec3::new(5.0, 5.0, 5.0),
            DVec3::new(0.0, -0.02, 0.0),
            0.5,
            UNIT_DENSITY,
            0,
        );
        p.push(
            DVec3::new(5.0, 5.99, 5.0),
            DVec3::new(0.0, 0.02, 0.0),
            0.5,
            UNIT_DENSITY,
            0,
        );
        p.vel[1].x = 0.05;
        let d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
        engine(p, d, linear_law(1e4, 0.9, 0.3), 1e-4, 0.1)
    };
    let (mut plain, mut rebuilt) = (make(), make());
    let mut max_t: f64 = 0.0;
    for _ in 0..3000 {
        plain.step();
        rebuilt.force_rebuild();
        rebuilt.step();
        let (a, b) = (plain.pair_contacts(), rebuilt.pair_contacts());
        assert_eq!(a, b);
        if let Some(c) = a.first() {
            max_t = max_t.max(
                c.history
                    .tangential::<CoulombHistory>()
                    .displacement
                    .length(),
            );
        }
    }
    assert!(max_t > 0.0, "the contact must carry tangential history");
    assert!(rebuilt.rebuild_count() >= 3000 && plain.rebuild_count() < 10);
    assert_eq!(plain.particles(), rebuilt.particles());
}

#[test]
fn resume_from_a_checkpoint_is_bit_identical() {
    let mut straight = dense_gas();
    for _ in 0..300 {
        straight.step();
    }
    let mut first = dense_gas();
    for _ in 0..137 {
        first.step();
    }
    let bytes = postcard::to_allocvec(&first).unwrap();
    drop(first);
    let mut resumed: SoftEngine = postcard::from_bytes(&bytes).unwrap();
    for _ in 137..300 {
        resumed.step();
    }
    assert_eq!(straight.particles(), resumed.particles());
    assert_eq!(straight.pair_contacts(), resumed.pair_contacts());
}
