//! An event-engine checkpoint whose checksum holds but whose payload was edited is refused
//! with a message naming the problem (issue 10). Each case decodes a real checkpoint of
//! the sheared 108-sphere gas, corrupts one field of the engine through its type,
//! re-encodes it (a valid checksum) and expects [`Error::Checkpoint`] from
//! [`Simulation::from_bytes`].

use super::*;
use crate::error::Error;
use crate::scenario::Scenario;
use crate::simulation::EngineState;
use crate::Simulation;

const SHEAR: &str = include_str!("../../../../examples/studies/hard-shear-108.toml");

/// The bytes of the sheared gas at t = 0.2 (collisions done, events pending).
fn checkpoint() -> Vec<u8> {
    let text = SHEAR.replace("time = 40.0", "time = 1.0");
    let built = Scenario::parse(&text, "shear.toml".as_ref())
        .and_then(|s| s.build())
        .unwrap();
    let mut sim = Simulation::new(built).unwrap();
    sim.advance_to(0.2);
    assert!(sim.hard().unwrap().counters().collisions > 10);
    sim.to_bytes().unwrap()
}

/// The message refusing the checkpoint after `edit` of its decoded engine.
fn refusal(edit: impl FnOnce(&mut HardEngine)) -> String {
    let mut sim = Simulation::from_bytes(&checkpoint()).expect("the real checkpoint loads");
    match sim.engine_state_mut() {
        EngineState::Hard(e) => edit(e),
        EngineState::Soft(_) | EngineState::Ranked(_) => unreachable!("a hard scenario"),
    }
    match Simulation::from_bytes(&sim.to_bytes().unwrap()) {
        Err(Error::Checkpoint { message, .. }) => message,
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("the edited checkpoint was accepted"),
    }
}

#[test]
fn the_unedited_checkpoint_loads_and_continues_as_the_original() {
    let bytes = checkpoint();
    let mut a = Simulation::from_bytes(&bytes).unwrap();
    let mut b = Simulation::from_bytes(&bytes).unwrap();
    a.advance_to(0.3);
    b.advance_to(0.3);
    assert_eq!(a.particles(), b.particles());
}

#[test]
fn calendar_events_in_the_past_or_out_of_range_are_refused() {
    let m = refusal(|e| {
        let now = e.time;
        e.calendar.set(
            7,
            Event {
                time: now - 0.01,
                kind: EventKind::Horizon,
            },
        );
    });
    assert!(
        m.contains("event calendar") && m.contains("sphere 7"),
        "{m}"
    );
    let m = refusal(|e| {
        let (now, n) = (e.time, e.flight.len() as u32);
        e.calendar.set(
            3,
            Event {
                time: now + 0.01,
                kind: EventKind::Pair {
                    partner: n,
                    count: 0,
                },
            },
        );
    });
    assert!(m.contains("partners below 108"), "{m}");
    let m = refusal(|e| {
        e.calendar.set(
            4,
            Event {
                time: f64::NAN,
                kind: EventKind::Horizon,
            },
        );
    });
    assert!(m.contains("sphere 4"), "{m}");
}

#[test]
fn flights_that_disagree_with_the_spheres_are_refused() {
    let m = refusal(|e| e.flight[5].x.x += 1e-3);
    assert!(m.contains("flight of sphere 5"), "{m}");
    let m = refusal(|e| {
        e.flight.pop();
    });
    assert!(m.contains("107 flights"), "{m}");
    let m = refusal(|e| {
        e.count.pop();
    });
    assert!(m.contains("collision counters"), "{m}");
}

#[test]
fn cell_membership_is_checked() {
    let m = refusal(|e| {
        // Sphere 0 moved to a cell it is not in.
        let c = e.cells.of[0];
        let other = [(c[0] + 1) % e.cells.n[0] as u32, c[1], c[2]];
        e.cells.remove(0);
        e.cells.insert(0, other);
    });
    assert!(m.contains("cells: sphere 0"), "{m}");
    let m = refusal(|e| e.cells.n[2] += 1);
    assert!(m.contains("cells: a grid"), "{m}");
}

#[test]
fn overlapping_spheres_are_refused() {
    let m = refusal(|e| {
        // Sphere 1 put half a diameter from sphere 0, in its cell.
        let towards_centre = (e.domain.centre() - e.flight[0].x).normalize();
        let x = e.flight[0].x + towards_centre * e.flight[0].r;
        (e.flight[1].x, e.particles.pos[1]) = (x, x);
        e.cells.remove(1);
        e.cells.insert(1, e.cells.locate(x, e.time));
    });
    assert!(m.contains("overlap"), "{m}");
}

#[test]
fn the_shear_offset_and_the_interval_are_checked() {
    let m = refusal(|e| e.domain.lees_edwards.as_mut().unwrap().offset += 0.1);
    assert!(m.contains("Lees–Edwards"), "{m}");
    let m = refusal(|e| e.interval.collisions = e.counters.collisions + 1);
    assert!(m.contains("measurement interval"), "{m}");
    let m = refusal(|e| e.last_collision[2] = e.time + 1.0);
    assert!(m.contains("sphere 2 last collided"), "{m}");
}

/// No collision can ever come (two spheres at rest, no gravity): `advance_steps` with no
/// time bound returns at once instead of jumping the clock to ∞.
#[test]
fn a_gas_at_rest_makes_no_collisions_and_returns() {
    let mut p = Particles::default();
    p.push(DVec3::splat(1.0), DVec3::ZERO, 0.5, 1.0, 0);
    p.push(DVec3::splat(3.0), DVec3::ZERO, 0.5, 1.0, 0);
    let d = Domain::new(DVec3::ZERO, DVec3::splat(5.0), [true; 3], 0);
    let mut e = HardEngine::new(p, d, HardConfig::smooth(1.0)).unwrap();
    assert!(!e.has_pending_event());
    e.advance_steps(10, f64::INFINITY);
    assert_eq!((e.time(), e.step_count()), (0.0, 0));
    e.advance_steps(10, 2.5);
    assert_eq!((e.time(), e.step_count()), (2.5, 0));
}
