//! Criterion benchmark of the soft-sphere step on the gas-32k law (docs/benchmarks.md §2), at
//! 4,096 and 32,768 spheres. Reports particle-steps/s as element throughput.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use glam::DVec3;
use grainflow::contact::normal::linear::Damping;
use grainflow::contact::normal::LinearSpringDashpot;
use grainflow::contact::tangential::CoulombSpring;
use grainflow::contact::{ContactLaw, NormalModel, PairTable, TangentialModel};
use grainflow::scenario::{Lattice, LatticeKind};
use grainflow::soft::{SoftEngine, SoftSettings};
use grainflow::{Domain, Particles};
use rand::SeedableRng;
use rand_distr::{Distribution, Normal};

fn gas(n: usize) -> SoftEngine {
    let a = (std::f64::consts::PI / (6.0 * 0.5)).cbrt();
    let l = n as f64 * a;
    let domain = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4321);
    let normal = Normal::new(0.0, 1.0).unwrap();
    let mut p = Particles::default();
    for x in Lattice::cube(LatticeKind::Sc, n, a).points() {
        let v = DVec3::new(
            normal.sample(&mut rng),
            normal.sample(&mut rng),
            normal.sample(&mut rng),
        );
        p.push(x, v, 0.5, 6.0 / std::f64::consts::PI, 0);
    }
    let law = ContactLaw {
        normal: NormalModel::Linear(LinearSpringDashpot {
            stiffness: 2e5,
            damping: Damping::Coefficient(44.81),
        }),
        tangential: TangentialModel::CoulombSpring(CoulombSpring {
            stiffness: 2e5 * 2.0 / 7.0,
            damping: 22.405,
            friction: 0.5,
        }),
    };
    SoftEngine::new(
        p,
        domain,
        PairTable::uniform(1, law),
        SoftSettings {
            dt: 1e-4,
            skin: 0.2,
        },
    )
    .expect("a valid engine")
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("soft_step");
    for n in [16usize, 32] {
        let mut engine = gas(n);
        group.throughput(Throughput::Elements((n * n * n) as u64));
        group.bench_function(format!("gas-{}", n * n * n), |b| b.iter(|| engine.step()));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = step
}
criterion_main!(benches);
