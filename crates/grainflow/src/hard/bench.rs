//! Standard hard-sphere benchmarks (`hard-gas-1m`, `hard-shear-110k` of docs/benchmarks.md §3) and the
//! simple-cubic start they share.

use std::time::Instant;

use glam::DVec3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

use super::config::{CollapseKind, HardConfig};
use super::engine::HardEngine;
use crate::domain::LeesEdwards;
use crate::scenario::{Lattice, LatticeKind};
use crate::{Domain, Particles};

/// `side`³ spheres of diameter 1 and mass 1 (ρ_s = 6/π) on a simple cubic lattice at solid
/// fraction `nu` in a periodic cube, with Gaussian velocities of standard deviation `sd`
/// per component and zero total momentum. With `shear_rate` ≠ 0 the box gets Lees–Edwards
/// images and the velocities the streaming profile u_x = γ̇ (y − y_c).
pub fn simple_cubic(
    side: usize,
    nu: f64,
    sd: f64,
    shear_rate: f64,
    seed: u64,
) -> (Particles, Domain) {
    let a = (std::f64::consts::PI / (6.0 * nu)).cbrt();
    let l = a * side as f64;
    let mut domain = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    if shear_rate != 0.0 {
        domain.lees_edwards = Some(LeesEdwards {
            shear_rate,
            offset: 0.0,
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal = Normal::new(0.0, sd).expect("finite standard deviation");
    let mut p = Particles::default();
    for x in Lattice::cube(LatticeKind::Sc, side, a).points() {
        let v = DVec3::new(
            normal.sample(&mut rng),
            normal.sample(&mut rng),
            normal.sample(&mut rng),
        );
        p.push(x, v, 0.5, 6.0 / std::f64::consts::PI, 0);
    }
    let drift = p.momentum() / p.total_mass();
    for i in 0..p.len() {
        p.vel[i] += domain.streaming_velocity(p.pos[i]) - drift;
    }
    (p, domain)
}

/// Throughput of one benchmark run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BenchReport {
    /// Spheres.
    pub spheres: usize,
    /// Pair collisions processed.
    pub collisions: u64,
    /// All events processed (collisions, crossings and stale events).
    pub events: u64,
    /// Wall-clock seconds, start-up included.
    pub wall_seconds: f64,
    /// Collisions per wall-clock second.
    pub collisions_per_second: f64,
    /// Events per wall-clock second.
    pub events_per_second: f64,
}

/// Runs benchmark `name` ("hard-gas-1m" or "hard-shear-110k"), optionally with another
/// lattice side or collision count (for scaling studies), on one thread.
pub fn run_benchmark(
    name: &str,
    side: Option<usize>,
    collisions: Option<u64>,
) -> Result<BenchReport, String> {
    let start = Instant::now();
    let (side0, nu, sd, gamma, target, config) = match name {
        "hard-gas-1m" => (
            100,
            0.3,
            1.0,
            0.0,
            20_000_000,
            HardConfig {
                collapse: CollapseKind::None,
                sample_interval: f64::MAX,
                ..HardConfig::smooth(1.0)
            },
        ),
        "hard-shear-110k" => (
            48,
            0.4,
            0.5f64.sqrt(),
            1.0,
            10_000_000,
            HardConfig {
                sample_interval: f64::MAX,
                ..HardConfig::walton(0.8, 0.5, 0.3)
            },
        ),
        _ => return Err(format!("unknown hard benchmark `{name}`")),
    };
    let (p, d) = simple_cubic(side.unwrap_or(side0), nu, sd, gamma, 1);
    let spheres = p.len();
    let mut engine = HardEngine::new(p, d, config).map_err(|e| e.to_string())?;
    engine.run_collisions(collisions.unwrap_or(target), f64::INFINITY);
    let wall_seconds = start.elapsed().as_secs_f64();
    let c = engine.counters();
    Ok(BenchReport {
        spheres,
        collisions: c.collisions,
        events: c.events(),
        wall_seconds,
        collisions_per_second: c.collisions as f64 / wall_seconds,
        events_per_second: c.events() as f64 / wall_seconds,
    })
}
