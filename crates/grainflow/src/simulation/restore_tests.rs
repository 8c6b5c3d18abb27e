//! A checkpoint whose checksum holds but whose schedule or sampling state was edited is
//! refused with a message naming the problem (issue 10): each case decodes a real
//! checkpoint, corrupts one field through its type, re-encodes it and expects
//! [`Error::Checkpoint`] from [`Simulation::from_bytes`].

use super::*;
use crate::scenario::Scenario;

const HEAD_ON: &str = include_str!("../../../../examples/head-on.toml");
const SHEAR: &str = include_str!("../../../../examples/studies/hard-shear-108.toml");

fn running(text: &str, advance: impl FnOnce(&mut Simulation)) -> Simulation {
    let built = Scenario::parse(text, "s.toml".as_ref())
        .and_then(|s| s.build())
        .unwrap();
    let mut sim = Simulation::new(built).unwrap();
    advance(&mut sim);
    Simulation::from_bytes(&sim.to_bytes().unwrap()).expect("the real checkpoint loads")
}

fn soft() -> Simulation {
    running(HEAD_ON, |sim| {
        sim.advance_steps(500);
    })
}

fn hard() -> Simulation {
    running(&SHEAR.replace("time = 40.0", "time = 1.0"), |sim| {
        sim.advance_to(0.25)
    })
}

fn refusal(mut sim: Simulation, edit: impl FnOnce(&mut Simulation)) -> String {
    edit(&mut sim);
    match Simulation::from_bytes(&sim.to_bytes().unwrap()) {
        Err(Error::Checkpoint { message, .. }) => message,
        Err(e) => panic!("another error: {e}"),
        Ok(_) => panic!("the edited checkpoint was accepted"),
    }
}

#[test]
fn a_next_sample_in_the_past_or_far_ahead_is_refused() {
    let m = refusal(hard(), |s| s.next_sample = s.time() - 0.05);
    assert!(m.contains("sampling") && m.contains("next sample"), "{m}");
    let m = refusal(hard(), |s| s.next_sample = s.time() + 10.0);
    assert!(m.contains("next sample"), "{m}");
    let m = refusal(soft(), |s| s.next_sample = 1.0);
    assert!(m.contains("next sample"), "{m}");
}

#[test]
fn output_intervals_that_would_spin_are_refused() {
    let m = refusal(soft(), |s| s.schedule.thermo = Trigger::every(Some(1e-300)));
    assert!(m.contains("thermo row every 1e-300"), "{m}");
    let m = refusal(hard(), |s| s.schedule.sampling = Sampling::Interval(1e-300));
    assert!(m.contains("sampling"), "{m}");
    let m = refusal(soft(), |s| s.schedule.end_time = f64::NAN);
    assert!(m.contains("end time"), "{m}");
}

#[test]
fn samples_and_rows_must_fit_the_run() {
    let m = refusal(hard(), |s| {
        let now = s.time();
        s.samples.last_mut().unwrap().time = now + 1.0;
    });
    assert!(m.contains("sample") && m.contains("after now"), "{m}");
    let m = refusal(soft(), |s| {
        s.thermo.rows[1].pop();
    });
    assert!(m.contains("thermo row 1"), "{m}");
    let m = refusal(soft(), |s| s.interval.start = s.time() + 1.0);
    assert!(m.contains("open interval"), "{m}");
}
