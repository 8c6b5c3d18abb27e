//! Checkpoints: exact round trip and every rejection.

use glam::DVec3;
use grainflow::io::checkpoint::{fingerprint, load, save, MAGIC};
use grainflow::{Error, Particles};

fn sample() -> Particles {
    let mut p = Particles::default();
    for i in 0..20 {
        let x = i as f64;
        p.push(
            DVec3::new((x * 0.37).sin(), 1.0 / (x + 3.0), x * 1e-13),
            DVec3::new(-0.0, f64::MIN_POSITIVE * x, 1e300),
            0.5 + x * 1e-3,
            2500.0,
            i as u16,
        );
        p.omega[i] = DVec3::splat(x / 3.0);
        p.force[i] = DVec3::new(0.1, 0.2, 0.3) * x;
        p.torque[i] = DVec3::new(5e-324, -x, 7.0);
    }
    p
}

fn bits(p: &Particles) -> Vec<u64> {
    let vectors = [&p.pos, &p.vel, &p.omega, &p.force, &p.torque];
    let mut out: Vec<u64> = vectors
        .iter()
        .flat_map(|v| v.iter().flat_map(|x| x.to_array()))
        .chain(p.radius.iter().chain(&p.mass).chain(&p.inertia).copied())
        .map(f64::to_bits)
        .collect();
    out.extend(p.material.iter().map(|&m| u64::from(m)));
    out
}

fn checkpoint_message(result: grainflow::Result<Particles>) -> String {
    match result {
        Err(Error::Checkpoint { message, .. }) => message,
        other => panic!("expected Error::Checkpoint, got {other:?}"),
    }
}

const SCENARIO: &str = "[run]\nengine = \"soft\"\n";

#[test]
fn particles_round_trip_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    let p = sample();
    save(&path, &p, fingerprint(SCENARIO)).unwrap();
    let back: Particles = load(&path, fingerprint(SCENARIO)).unwrap();
    assert_eq!(bits(&back), bits(&p));
    assert_eq!(back.len(), p.len());
}

#[test]
fn fingerprint_is_stable_fnv1a() {
    // Published FNV-1a 64 test vectors.
    assert_eq!(fingerprint(""), 0xcbf29ce484222325);
    assert_eq!(fingerprint("a"), 0xaf63dc4c8601ec8c);
    assert_eq!(fingerprint("foobar"), 0x85944171f73967e8);
    assert_ne!(
        fingerprint(SCENARIO),
        fingerprint("[run]\nengine = \"hard\"\n")
    );
}

#[test]
fn different_scenario_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    save(&path, &sample(), fingerprint(SCENARIO)).unwrap();
    let message = checkpoint_message(load(&path, fingerprint("something else")));
    assert!(message.contains("different scenario"), "{message}");
}

#[test]
fn foreign_file_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    std::fs::write(
        &path,
        b"PK\x03\x04 this is a zip file, not a checkpoint at all",
    )
    .unwrap();
    let message = checkpoint_message(load(&path, 0));
    assert!(message.contains("not a grainflow checkpoint"), "{message}");
}

#[test]
fn truncated_files_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    save(&path, &sample(), 42).unwrap();
    let full = std::fs::read(&path).unwrap();
    for keep in [0, 5, MAGIC.len(), 30, full.len() / 2, full.len() - 1] {
        std::fs::write(&path, &full[..keep]).unwrap();
        let message = checkpoint_message(load(&path, 42));
        assert!(
            message.contains("truncated"),
            "kept {keep} bytes: {message}"
        );
    }
}

#[test]
fn damaged_state_is_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.bin");
    save(&path, &sample(), 42).unwrap();
    let mut bytes = std::fs::read(&path).unwrap();
    let last = bytes.len() - 9;
    bytes[last] ^= 0x10;
    std::fs::write(&path, &bytes).unwrap();
    let message = checkpoint_message(load(&path, 42));
    assert!(message.contains("checksum"), "{message}");
}

#[test]
fn missing_file_is_an_io_error() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("nothing.bin");
    assert!(matches!(load::<Particles>(&path, 0), Err(Error::Io { .. })));
}
