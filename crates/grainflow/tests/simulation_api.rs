//! The in-memory `Simulation`: driven from code it matches the file-driven run bit for bit,
//! and editing the spheres keeps the neighbour structures and contact histories right.

mod common;

use common::{engine, lattice_gas, linear_law};
use glam::DVec3;
use grainflow::io::checkpoint::fingerprint;
use grainflow::run::{execute, RunOptions, RunState, CHECKPOINT_FILE};
use grainflow::scenario::{Scenario, TimestepSpec, UntilSteadySpec};
use grainflow::simulation::Schedule;
use grainflow::Simulation;
use std::path::Path;

/// The run-driver tests' frictional gas, shorter, with averaged samples and no snapshots.
fn scenario_text() -> String {
    common::FRICTIONAL_GAS
        .replace("steps = 3000", "steps = 1500")
        .replace("sample_every = 7", "sample_every = 5")
        .replace("snapshot_every = 1000", "snapshot_every = 0")
        .replace("std = 2.0", "std = 3.0")
}

/// The same scenario run to its end in memory and by `run::execute` into a directory:
/// the same particles, the same samples and the same thermo table, bit for bit, and the
/// bytes of the in-memory state continue to the same end as a straight run.
#[test]
fn a_simulation_driven_in_memory_equals_the_file_driven_run() {
    let text = scenario_text();
    let scenario = Scenario::parse(&text, Path::new("mem.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out_dir: dir.path().into(),
        resume: false,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    };
    execute(scenario.build().unwrap(), fingerprint(&text), options).unwrap();
    let on_disk =
        RunState::load(&dir.path().join(CHECKPOINT_FILE), fingerprint(&text), None).unwrap();

    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    assert!(!sim.run(), "no until_steady: the run goes to its end");
    let file = &on_disk.simulation;
    assert_eq!(sim.engine().step_count(), 1500);
    let (a, b) = (sim.particles(), file.particles());
    assert_eq!(a.pos, b.pos);
    assert_eq!(a.vel, b.vel);
    assert_eq!(a.omega, b.omega);
    assert_eq!(a.force, b.force);
    assert_eq!(a, b);
    assert_eq!(sim.samples(), file.samples());
    assert_eq!(sim.thermo(), file.thermo());
    assert_eq!(sim.contacts(), file.contacts());

    // Half-way through, saved as bytes and continued: the same end state.
    let mut half = Simulation::new(scenario.build().unwrap()).unwrap();
    half.advance_steps(700);
    let mut resumed = Simulation::from_bytes(&half.to_bytes().unwrap()).unwrap();
    resumed.run();
    assert_eq!(resumed.particles(), sim.particles());
    assert_eq!(resumed.samples(), sim.samples());
    assert_eq!(resumed.contacts(), sim.contacts());
}

/// Two spheres at rest, far apart; one is moved through the API into an overlap of 0.1
/// diameters. At the next step the pair is in contact and pushes apart, although no
/// sphere moved far enough to trigger a neighbour-list rebuild on its own.
#[test]
fn moving_a_sphere_into_overlap_makes_the_contact_at_the_next_step() {
    let mut p = grainflow::Particles::default();
    p.push(
        DVec3::new(2.0, 5.0, 5.0),
        DVec3::ZERO,
        0.5,
        6.0 / std::f64::consts::PI,
        0,
    );
    p.push(
        DVec3::new(8.0, 5.0, 5.0),
        DVec3::ZERO,
        0.5,
        6.0 / std::f64::consts::PI,
        0,
    );
    let d = grainflow::Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    let eng = engine(p, d, linear_law(2e5, 0.8, 0.0), 1e-4, 0.2);
    let mut sim = Simulation::from_engine(eng, Schedule::default());
    sim.advance_steps(3);
    assert!(sim.contacts().is_empty());
    let mut pos = sim.particles().pos.clone();
    pos[1] = pos[0] + DVec3::new(0.9, 0.0, 0.0);
    sim.set_positions(&pos).unwrap();
    assert_eq!(sim.contacts().len(), 1, "in contact right after the edit");
    sim.step();
    let c = sim.contacts();
    assert_eq!(c.len(), 1);
    assert!(
        (c[0].overlap - 0.1).abs() < 1e-3,
        "overlap {}",
        c[0].overlap
    );
    let v = &sim.particles().vel;
    assert!(v[1].x > 0.0 && v[0].x < 0.0, "pushed apart: {v:?}");
    // A refused edit leaves the state as it was.
    let before = sim.particles().clone();
    assert!(sim.set_positions(&pos[..1]).is_err());
    assert!(sim
        .edit_particles(|p| p.material[0] = 7)
        .unwrap_err()
        .to_string()
        .contains("material"));
    assert_eq!(sim.particles(), &before);
}

/// A dense frictional gas with many sliding contacts: inserting a sphere far from the
/// others and removing one sphere keeps every other pair's contact history exactly, and
/// the removed sphere's contacts are gone.
#[test]
fn inserting_and_removing_spheres_keeps_the_other_pairs_histories() {
    let (p, d) = lattice_gas(5, 1.0, 2.0, 11);
    let eng = engine(p, d, linear_law(2e5, 0.8, 0.5), 1e-4, 0.2);
    let mut sim = Simulation::from_engine(eng, Schedule::default());
    sim.advance_steps(400);
    let history_by_ids = |sim: &Simulation| {
        let ids = &sim.particles().id;
        let mut h: Vec<_> = sim
            .contacts()
            .iter()
            .map(|c| ((ids[c.a], ids[c.b]), c.history))
            .collect();
        h.sort_by_key(|(k, _)| *k);
        h
    };
    let before = history_by_ids(&sim);
    assert!(
        before.len() > 5,
        "a dense gas has contacts: {}",
        before.len()
    );
    let victim = before[0].0 .0;

    // The lattice fills the box: the newcomer, small, takes the removed sphere's place.
    let spot = sim.particles().pos[sim.particles().index_of(victim).unwrap()];
    sim.remove(&[victim]).unwrap();
    let new_id = sim
        .insert(spot, DVec3::ZERO, 0.05, 6.0 / std::f64::consts::PI, 0)
        .unwrap();
    assert!(new_id > victim);
    let after = history_by_ids(&sim);
    let expected: Vec<_> = before
        .iter()
        .filter(|((a, b), _)| *a != victim && *b != victim)
        .cloned()
        .collect();
    // Pairs that still touch keep their history; none of the victim's remain, and the
    // small newcomer touches nobody.
    for (k, h) in &after {
        assert!(k.0 != victim && k.1 != victim);
        let old = expected.iter().find(|(e, _)| e == k).map(|(_, h)| *h);
        assert_eq!(Some(*h), old, "history of pair {k:?}");
    }
    assert_eq!(after.len(), expected.len());
}

/// A scenario written in code (every spec type is nameable) runs like its file: here the
/// file's scenario with a time step and a steady-state stop set from code.
#[test]
fn a_scenario_spec_can_be_written_in_code() {
    let mut scenario = Scenario::parse(&scenario_text(), Path::new("code.toml")).unwrap();
    scenario.spec.run.timestep = Some(TimestepSpec::Fixed(5e-5));
    scenario.spec.run.until_steady = Some(UntilSteadySpec { average_time: 0.05 });
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.advance_steps(10);
    assert!((sim.time() - 10.0 * 5e-5).abs() < 1e-15);
    assert_eq!(sim.schedule().until_steady, Some(0.05));
    // And the checks apply: a time step of zero is refused with its key.
    scenario.spec.run.timestep = Some(TimestepSpec::Fixed(0.0));
    let err = scenario.build().unwrap_err().to_string();
    assert!(err.contains("run.timestep"), "{err}");
}
