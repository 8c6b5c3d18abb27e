//! The decomposed engine against the serial one, with virtual ranks (threads of this
//! process): the same states bit for bit, with spheres crossing rank boundaries and the
//! sheared face.

use super::{DecomposedEngine, GatheredState, LocalComm};
use crate::scenario::{EngineSetup, Scenario};
use crate::soft::SoftEngine;
use crate::Engine;

/// examples/mpi/dense-shear-4k.toml: 4,096 spheres of diameters 0.9–1 at random at
/// ν ≈ 0.3 in Lees–Edwards shear, so that in 200 steps spheres cross the rank boundaries and
/// the sheared face.
const DENSE_SHEAR: &str = include_str!("../../../../examples/mpi/dense-shear-4k.toml");

/// Frictional spheres falling onto the floor of a box with walls in z, periodic in x and
/// y, under gravity: walls and their histories across ranks.
const WALLED_BED: &str = r#"
[run]
engine = "soft"
timestep = 2e-4
steps = 200
skin = 0.2
seed = 5

[domain]
lo = [0.0, 0.0, 0.0]
hi = [12.0, 12.0, 6.0]
periodic = [true, true, false]
gravity = [0.0, 0.0, -200.0]
wall_material = "grain"

[[materials]]
name = "grain"
density = 1.909859317102744

[[interactions]]
normal = { model = "linear", stiffness = 2e5, damping = 44.81 }
tangential = { model = "coulomb", stiffness = 57142.857142857145, damping = 22.405, friction = 0.5 }

[[particles]]
kind = "random"
count = 500
diameter = 1.0
material = "grain"
velocity = { distribution = "gaussian", std = 6.0, zero_momentum = true }
"#;

struct Serial {
    state: GatheredState,
    sheared_crossings: usize,
}

fn serial(text: &str, steps: u64) -> Serial {
    let built = Scenario::parse(text, "test.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    let EngineSetup::Soft { laws, settings } = built.engine else {
        panic!("a soft scenario")
    };
    let ly = built.domain.lengths().y;
    let mut engine = SoftEngine::new(built.particles, built.domain, laws, settings).unwrap();
    let mut sheared_crossings = 0;
    for _ in 0..steps {
        let before: Vec<f64> = engine.particles().pos.iter().map(|x| x.y).collect();
        engine.step();
        sheared_crossings += engine
            .particles()
            .pos
            .iter()
            .zip(&before)
            .filter(|(x, y0)| (x.y - *y0).abs() > 0.5 * ly)
            .count();
    }
    Serial {
        state: GatheredState::of(&engine),
        sheared_crossings,
    }
}

/// The gathered state after `steps` on `ranks` virtual ranks, and the spheres that
/// migrated.
fn decomposed(
    text: &str,
    ranks: usize,
    grid: Option<[usize; 3]>,
    steps: u64,
) -> (GatheredState, u64) {
    let built = Scenario::parse(text, "test.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    let EngineSetup::Soft { laws, settings } = built.engine else {
        panic!("a soft scenario")
    };
    let results: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = LocalComm::world(ranks)
            .into_iter()
            .map(|comm| {
                let (p, d, l) = (built.particles.clone(), built.domain.clone(), laws.clone());
                s.spawn(move || {
                    let mut e = DecomposedEngine::new(comm, p, d, l, settings, grid).unwrap();
                    for _ in 0..steps {
                        e.step();
                    }
                    (e.gather(), e.migrations())
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let migrations = results.iter().map(|(_, m)| m).sum();
    let state = results.into_iter().next().unwrap().0.unwrap();
    (state, migrations)
}

#[test]
fn sheared_dense_gas_is_bit_identical_on_one_two_and_four_ranks() {
    let steps = 200;
    let reference = serial(DENSE_SHEAR, steps);
    assert!(
        reference.sheared_crossings > 20,
        "spheres must cross the sheared face: {}",
        reference.sheared_crossings
    );
    let touching = reference.state.pairs.len();
    assert!(touching > 100, "a dense gas, many in contact: {touching}");
    eprintln!(
        "{touching} pair histories, {} sheared-face crossings",
        reference.sheared_crossings
    );
    for (ranks, grid) in [(1, None), (2, None), (4, None), (4, Some([1, 2, 2]))] {
        let (state, migrations) = decomposed(DENSE_SHEAR, ranks, grid, steps);
        eprintln!("{ranks} ranks {grid:?}: {migrations} migrations");
        if ranks > 1 {
            assert!(migrations > 20, "{ranks} ranks: {migrations} migrations");
        }
        assert!(
            state == reference.state,
            "{ranks} ranks {grid:?}: the states differ"
        );
    }
}

#[test]
fn walls_and_gravity_are_bit_identical_on_four_ranks() {
    let steps = 200;
    let reference = serial(WALLED_BED, steps);
    let (state, migrations) = decomposed(WALLED_BED, 4, None, steps);
    assert!(migrations > 10, "{migrations} migrations");
    assert!(state == reference.state, "the states differ");
}
