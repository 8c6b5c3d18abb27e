//! A soft-engine checkpoint whose checksum holds but whose payload was edited is refused
//! with a message naming the problem (issue 10). Each case decodes a real checkpoint of a
//! dense frictional gas, corrupts one field of the engine through its type, re-encodes it
//! (a valid checksum) and expects [`Error::Checkpoint`] from [`Simulation::from_bytes`].

use super::*;
use crate::error::Error;
use crate::scenario::Scenario;
use crate::simulation::EngineState;
use crate::Simulation;

const SCENARIO: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 400
seed = 3

[output]
thermo_every = 20

[domain]
lo = [0.0, 0.0, 0.0]
hi = [5.0, 5.0, 5.0]
periodic = [true, true, true]

[[materials]]
name = "g"
density = 1.909859317102744
youngs_modulus = 1e5
poisson_ratio = 0.3

[[interactions]]
materials = ["g", "g"]
normal = { model = "hertz", restitution = 0.7 }
tangential = { model = "coulomb", stiffness = 1e4, damping = 0.0, friction = 0.5 }

[[particles]]
kind = "lattice"
lattice = "sc"
solid_fraction = 0.45
diameter = 1.0
material = "g"
velocity = { distribution = "gaussian", std = 1.0, zero_momentum = true }
"#;

/// The bytes of the gas after 100 steps (contacts touching, springs stretched).
fn checkpoint() -> Vec<u8> {
    let built = Scenario::parse(SCENARIO, "gas.toml".as_ref())
        .and_then(|s| s.build())
        .unwrap();
    let mut sim = Simulation::new(built).unwrap();
    assert_eq!(sim.advance_steps(100), 100);
    sim.to_bytes().unwrap()
}

/// The message refusing the checkpoint after `edit` of its decoded engine.
fn refusal(edit: impl FnOnce(&mut SoftEngine)) -> String {
    let mut sim = Simulation::from_bytes(&checkpoint()).expect("the real checkpoint loads");
    match sim.engine_state_mut() {
        EngineState::Soft(e) => edit(e),
        EngineState::Hard(_) | EngineState::Ranked(_) => unreachable!("a soft scenario"),
    }
    match Simulation::from_bytes(&sim.to_bytes().unwrap()) {
        Err(Error::Checkpoint { message, .. }) => message,
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("the edited checkpoint was accepted"),
    }
}

/// A contact history whose every stored number is NaN, made through its serde form.
fn nan_history() -> ContactHistory {
    let nan = f64::NAN;
    let fields = ([nan; 3], [nan; 3], [nan; 2], false);
    postcard::from_bytes(&postcard::to_stdvec(&fields).unwrap()).unwrap()
}

#[test]
fn the_unedited_checkpoint_has_contacts_with_history_and_loads() {
    let sim = Simulation::from_bytes(&checkpoint()).unwrap();
    let e = sim.soft().unwrap();
    assert!(e.list.len() > 100 && e.touching_pair_count() > 50);
    let histories = || e.contacts.iter().map(|(_, c)| c.history);
    assert!(histories().any(|h| h != ContactHistory::default()));
    assert!(histories().all(|h| h.is_finite()));
    assert!(!nan_history().is_finite());
}

#[test]
fn neighbour_list_indices_out_of_range_are_refused() {
    let m = refusal(|e| {
        let n = e.particles.len() as u32;
        *e.list.second.last_mut().unwrap() = n;
    });
    assert!(m.contains("neighbour list") && m.contains("pair"), "{m}");
}

#[test]
fn an_unsorted_neighbour_row_is_refused() {
    let m = refusal(|e| {
        let i = (0..e.particles.len())
            .find(|&i| e.list.row_of(i).len() >= 2)
            .unwrap();
        let k = e.list.row_of(i).start;
        e.list.second.swap(k, k + 1);
    });
    assert!(m.contains("ascending"), "{m}");
}

#[test]
fn a_neighbour_list_of_another_sphere_count_is_refused() {
    let m = refusal(|e| {
        e.list.row.pop();
    });
    assert!(m.contains("row offsets"), "{m}");
}

#[test]
fn a_reverse_index_that_disagrees_is_refused() {
    let m = refusal(|e| {
        let last = e.list.rev_pair.len() - 1;
        e.list.rev_pair.swap(0, last);
    });
    assert!(m.contains("reverse index"), "{m}");
}

#[test]
fn a_changed_listing_distance_is_refused() {
    let m = refusal(|e| e.list.range *= 0.5);
    assert!(m.contains("listing distance"), "{m}");
}

#[test]
fn contacts_beyond_the_list_or_not_finite_are_refused() {
    // A contact at a pair number past the list.
    let m = refusal(|e| {
        let (k, c) = e.contacts.iter().last().unwrap();
        let (k, history) = (k, c.history);
        let pairs = e.list.len();
        e.contacts = PairContacts::from_histories(pairs + 5, |j| {
            (j == k || j == pairs + 4).then_some(history)
        });
    });
    assert!(m.contains("pair contact at pair"), "{m}");
    let m = refusal(|e| {
        let pairs = e.list.len();
        let k = e.contacts.iter().nth(3).unwrap().0;
        e.contacts = PairContacts::from_histories(pairs, |j| (j == k).then(nan_history));
    });
    assert!(
        m.contains("history of pair") && m.contains("not finite"),
        "{m}"
    );
}

#[test]
fn displacements_slots_and_bounds_are_checked() {
    let m = refusal(|e| e.peculiar_displacement[3] = DVec3::NAN);
    assert!(m.contains("sphere 3"), "{m}");
    let m = refusal(|e| e.peculiar_displacement.truncate(2));
    assert!(m.contains("peculiar displacements"), "{m}");
    let m = refusal(|e| {
        let n = e.particles.len() * e.domain.walls.len() + 5;
        e.wall_slots.resize(n, ContactSlot::default());
        e.wall_slots[n - 1].force = DVec3::X;
    });
    assert!(m.contains("wall contact force"), "{m}");
    let m = refusal(|e| {
        let pairs = e.list.len();
        let k = e.contacts.iter().next().unwrap().0;
        e.contacts = PairContacts::from_histories(pairs, |j| (j == k).then(Default::default));
        e.contacts.get_mut(k).unwrap().slot.force = DVec3::splat(f64::INFINITY);
    });
    assert!(m.contains("force is not finite"), "{m}");
    let m = refusal(|e| e.streaming_approach = f64::NAN);
    assert!(m.contains("rebuild bounds"), "{m}");
}

#[test]
fn a_material_outside_the_law_table_is_refused() {
    let m = refusal(|e| e.particles.material[5] = 9);
    assert!(m.contains("particles[5].material"), "{m}");
}

#[test]
fn mesh_candidates_in_a_domain_without_meshes_are_refused() {
    let m = refusal(|e| {
        e.mesh_candidates.mesh.push(0);
        e.mesh_candidates.facet.push(0);
        e.mesh_candidates.history.push(ContactHistory::default());
    });
    assert!(m.contains("mesh candidates"), "{m}");
}
