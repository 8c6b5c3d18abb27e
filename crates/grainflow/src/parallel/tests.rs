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

/// The serial engine of a scenario at step 0.
fn start(text: &str) -> SoftEngine {
    let built = Scenario::parse(text, "test.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    let EngineSetup::Soft { laws, settings } = built.engine else {
        panic!("a soft scenario")
    };
    SoftEngine::new(built.particles, built.domain, laws, settings).unwrap()
}

struct Serial {
    state: GatheredState,
    sheared_crossings: usize,
}

fn serial(text: &str, steps: u64) -> Serial {
    let mut engine = start(text);
    let ly = engine.domain().lengths().y;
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

/// `body` run on every rank of `from` decomposed over `ranks` virtual ranks (threads of
/// this process), its results in rank order.
fn on_ranks<T: Send>(
    from: &SoftEngine,
    ranks: usize,
    grid: Option<[usize; 3]>,
    body: impl Fn(&mut DecomposedEngine<LocalComm>) -> T + Sync,
) -> Vec<T> {
    std::thread::scope(|s| {
        let handles: Vec<_> = LocalComm::world(ranks)
            .into_iter()
            .map(|comm| {
                let body = &body;
                s.spawn(move || body(&mut DecomposedEngine::new(comm, from, grid).unwrap()))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    })
}

/// `from` continued for `steps` on `ranks` virtual ranks: at rank 0 the gathered state and
/// the gathered engine, and the spheres that migrated on all ranks.
fn decomposed(
    from: &SoftEngine,
    ranks: usize,
    grid: Option<[usize; 3]>,
    steps: u64,
) -> (GatheredState, SoftEngine, u64) {
    let results = on_ranks(from, ranks, grid, |e| {
        for _ in 0..steps {
            e.step();
        }
        (e.gather(), e.gather_engine(), e.migrations())
    });
    let migrations = results.iter().map(|(_, _, m)| m).sum();
    let (state, engine, _) = results.into_iter().next().unwrap();
    (state.unwrap(), engine.unwrap(), migrations)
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
    let initial = start(DENSE_SHEAR);
    for (ranks, grid) in [(1, None), (2, None), (4, None), (4, Some([1, 2, 2]))] {
        let (state, _, migrations) = decomposed(&initial, ranks, grid, steps);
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
    let (state, _, migrations) = decomposed(&start(WALLED_BED), 4, None, steps);
    assert!(migrations > 10, "{migrations} migrations");
    assert!(state == reference.state, "the states differ");
}

#[test]
fn a_carried_frozen_set_is_refused_on_several_ranks() {
    // A frozen base layer sliding along x, placed before the falling spheres.
    let base = "[[particles]]\nkind = \"lattice\"\nlattice = \"sc\"\n\
                region = { lo = [0.0, 0.0, 0.0], hi = [12.0, 12.0, 1.0] }\nspacing = 1.0\n\
                diameter = 1.0\nmaterial = \"grain\"\nfixed = true\n\
                motion = { velocity = [1.0, 0.0, 0.0] }\n\n[[particles]]\nkind = \"random\"";
    let text = WALLED_BED
        .replace("[[particles]]\nkind = \"random\"", base)
        .replace("count = 500", "count = 100");
    let serial = start(&text);
    for comm in LocalComm::world(2) {
        let e = DecomposedEngine::new(comm, &serial, None)
            .err()
            .expect("refused");
        assert_eq!(e.key, "particles.motion");
        assert!(e.allowed.contains("several processes"), "{}", e.allowed);
    }
}

#[test]
fn a_run_checkpointed_on_two_ranks_resumes_on_one_and_four() {
    for text in [DENSE_SHEAR, WALLED_BED] {
        let reference = serial(text, 200);
        let (_, halfway, _) = decomposed(&start(text), 2, None, 100);
        assert_eq!(halfway.step_count(), 100);
        // Through the checkpoint's encoding and its checks.
        let bytes = postcard::to_allocvec(&halfway).unwrap();
        let mut loaded: SoftEngine = postcard::from_bytes(&bytes).unwrap();
        loaded.validate_restored().unwrap();
        for ranks in [1, 4] {
            let (state, end, _) = decomposed(&loaded, ranks, None, 100);
            assert_eq!(end.step_count(), 200);
            assert!(
                state == reference.state,
                "resumed on {ranks}: the states differ"
            );
        }
        // And on the serial engine itself.
        for _ in 0..100 {
            loaded.step();
        }
        assert!(
            GatheredState::of(&loaded) == reference.state,
            "resumed serially"
        );
    }
}

#[test]
fn a_ghost_is_neither_moved_nor_kicked_and_its_displacement_is_not_counted() {
    let mut engine = start(DENSE_SHEAR);
    let n = engine.particles().len();
    let ghost = 7;
    // The ghost the fastest sphere by far: counted, its displacement would be the largest.
    engine.particles_mut().vel[ghost] = glam::DVec3::new(0.0, 0.0, 1e3);
    engine.particles_mut().force[ghost] = glam::DVec3::new(1.0, 2.0, 3.0);
    let own: Vec<bool> = (0..n).map(|i| i != ghost).collect();
    let before = engine.particles().clone();
    let carried = engine.histories_by_id(&before.id, |_| true);
    engine.replace_spheres(before.clone(), &carried, own);
    let drift = engine.drift();
    let p = engine.particles();
    assert_eq!(
        (p.pos[ghost], p.vel[ghost]),
        (before.pos[ghost], before.vel[ghost])
    );
    assert_eq!(p.omega[ghost], before.omega[ghost]);
    assert!((0..n)
        .filter(|&i| i != ghost)
        .all(|i| p.pos[i] != before.pos[i]));
    // No owned sphere moves 10⁻² in a step of 2·10⁻⁴; the ghost would have moved 0.2.
    assert!(drift.max_peculiar2 < 1e-4, "{}", drift.max_peculiar2);
    let drifted = engine.particles().clone();
    engine.finish_step();
    let p = engine.particles();
    assert_eq!(p.force[ghost], before.force[ghost]);
    assert_eq!(p.vel[ghost], drifted.vel[ghost]);
    let pushed: Vec<usize> = (0..n)
        .filter(|&i| i != ghost && p.force[i] != glam::DVec3::ZERO)
        .collect();
    assert!(!pushed.is_empty(), "some owned spheres touch");
    assert!(
        pushed.iter().all(|&i| p.vel[i] != drifted.vel[i]),
        "and are kicked"
    );
}

#[test]
fn gravity_changed_mid_run_is_bit_identical_on_two_ranks() {
    let tilted = glam::DVec3::new(80.0, 0.0, -180.0);
    let mut serial = start(WALLED_BED);
    for _ in 0..100 {
        serial.step();
    }
    serial.set_gravity(tilted).unwrap();
    for _ in 0..100 {
        serial.step();
    }
    let reference = GatheredState::of(&serial);
    let states = on_ranks(&start(WALLED_BED), 2, None, |e| {
        for _ in 0..100 {
            e.step();
        }
        e.set_gravity(tilted);
        // A rank lists no pair of two ghosts after the change either.
        let (list, owned) = (e.local().neighbour_list(), e.owned());
        let ghost_pairs = (0..list.len())
            .filter(|&k| !owned[list.first[k] as usize] && !owned[list.second[k] as usize])
            .count();
        for _ in 0..100 {
            e.step();
        }
        (e.gather(), ghost_pairs)
    });
    assert_eq!(
        states.iter().map(|s| s.1).sum::<usize>(),
        0,
        "ghost pairs listed"
    );
    let state = states.into_iter().next().unwrap().0.unwrap();
    assert!(state == reference, "the states differ");
}
