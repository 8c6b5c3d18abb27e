//! Per-sphere outputs (measure::per_sphere): each sphere's share W_i of the box's V P
//! (eq. 25.6). The shares sum to the box tensor, a pair's term is split in the ratio of the
//! radii, a wall's goes whole to its sphere, and the snapshot writers carry the tensor.

mod common;

use common::{run_into_temp, SETTLED_COLUMN};
use glam::{DMat3, DVec3};
use grainflow::measure::per_sphere::{pressure_volumes, SphereFields};
use grainflow::measure::stress::entry;
use grainflow::scenario::Scenario;
use grainflow::Simulation;
use std::path::Path;

fn simulation(text: &str) -> Simulation {
    let scenario = Scenario::parse(text, Path::new("test.toml")).unwrap();
    Simulation::new(scenario.build().unwrap()).unwrap()
}

fn largest_entry(m: &DMat3) -> f64 {
    m.to_cols_array().iter().fold(0.0, |a, x| a.max(x.abs()))
}

/// Σ_i W_i against V (kinetic + contact) of the box's own measurement, entry by entry.
fn assert_shares_sum_to_the_box(sim: &mut Simulation) {
    let w = pressure_volumes(sim).expect("soft engine");
    assert_eq!(w.len(), sim.particles().len());
    let sum = w.iter().fold(DMat3::ZERO, |a, m| a + *m);
    let box_tensor = sim.sample().pressure.total() * sim.domain().volume();
    let scale = largest_entry(&box_tensor);
    assert!(scale > 0.0);
    for i in 0..3 {
        for j in 0..3 {
            let (got, want) = (entry(&sum, i, j), entry(&box_tensor, i, j));
            assert!(
                (got - want).abs() <= 1e-12 * scale,
                "({i},{j}): Σ W_i = {got}, V P = {want}"
            );
        }
    }
}

#[test]
fn the_shares_sum_to_the_box_tensor_in_a_sheared_frictional_gas() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/simple-shear.toml"
    ))
    .unwrap()
    .replace("time = 5.0 ", "time = 0.3 ");
    let mut sim = simulation(&text);
    sim.run();
    assert!(sim.contacts().len() > 50, "the gas is colliding");
    assert_shares_sum_to_the_box(&mut sim);
    // Friction makes the contact part asymmetric; the shares carry that too.
    let w = pressure_volumes(&sim).unwrap();
    let asymmetry: f64 = w
        .iter()
        .map(|m| (entry(m, 0, 1) - entry(m, 1, 0)).abs())
        .sum();
    assert!(asymmetry > 0.0);
}

#[test]
fn the_shares_sum_to_the_box_tensor_in_a_bed_on_a_floor() {
    let mut sim = simulation(&SETTLED_COLUMN.replace("{output}", "snapshot_every = 0"));
    sim.run();
    assert_shares_sum_to_the_box(&mut sim);
}

/// Two spheres at rest (pair.csv: radii 1 and 0.5, centres 1.4 apart along x), a linear
/// spring of stiffness k: F_b←a = k (ra + rb − d) x̂, r_ab = d x̂.
const PAIR: &str = r#"
[run]
engine = "soft"
timestep = 1e-9
steps = 1
skin = 0.1
[domain]
lo = [-5.0, -5.0, -5.0]
hi = [5.0, 5.0, 5.0]
periodic = [true, true, true]
gravity = [0.0, 0.0, 0.0]
[[materials]]
name = "m"
density = 1.0
[[interactions]]
normal = { model = "linear", stiffness = 1000.0, restitution = 1.0 }
[[particles]]
kind = "csv"
file = "pair.csv"
material = "m"
allow_overlaps = true
"#;

#[test]
fn a_pair_is_shared_in_the_ratio_of_the_radii() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("pair.csv"),
        "x,y,z,diameter\n0,0,0,2\n1.4,0,0,1\n",
    )
    .unwrap();
    let scenario = Scenario::parse(PAIR, &dir.path().join("pair.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    let (ra, rb, k) = (1.0, 0.5, 1000.0);
    let x = &sim.particles().pos;
    let d = (x[1] - x[0]).length();
    let term = d * k * (ra + rb - d);
    let w = pressure_volumes(&sim).unwrap();
    let want = [term * ra / (ra + rb), term * rb / (ra + rb)];
    for (i, want) in want.iter().enumerate() {
        let got = entry(&w[i], 0, 0);
        assert!(
            (got - want).abs() <= 1e-9 * want,
            "sphere {i}: {got} vs {want}"
        );
        // At rest, along x only: no other entry.
        let rest = largest_entry(&(w[i] - DMat3::from_diagonal(DVec3::new(got, 0.0, 0.0))));
        assert!(rest <= 1e-9 * want, "sphere {i}: {:?}", w[i]);
    }
}

/// One sphere of radius 1 dropped from 0.1 above the floor z = −5 of a walled box.
const FLOOR: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 40000
skin = 0.1
[domain]
lo = [-5.0, -5.0, -5.0]
hi = [5.0, 5.0, 5.0]
periodic = [false, false, false]
gravity = [0.0, 0.0, -10.0]
wall_material = "m"
[[materials]]
name = "m"
density = 1.0
[[interactions]]
normal = { model = "linear", stiffness = 1000.0, restitution = 0.2 }
[[particles]]
kind = "list"
material = "m"
spheres = [ { pos = [0.0, 0.0, -3.9], diameter = 2.0 } ]
"#;

#[test]
fn a_sphere_resting_on_the_floor_bears_its_weight_times_its_height() {
    // One sphere settled on the floor under g: F = m g up, acting at the floor, whose
    // centre is R − δ above it, so W_zz = (R − δ) m g, δ = m g / k for the linear spring.
    let text = FLOOR;
    let mut sim = simulation(text);
    sim.run();
    let p = sim.particles();
    let (m, g, k, r) = (p.mass[0], 10.0, 1000.0, 1.0);
    assert!(p.vel[0].length() < 1e-6, "settled: v = {}", p.vel[0]);
    let delta = m * g / k;
    let height = p.pos[0].z - (-5.0);
    assert!((height - (r - delta)).abs() < 1e-6 * r, "height {height}");
    let w = pressure_volumes(&sim).unwrap();
    let want = (r - delta) * m * g;
    let got = entry(&w[0], 2, 2);
    assert!(
        (got - want).abs() <= 1e-6 * want,
        "W_zz = {got}, want {want}"
    );
}

#[test]
fn snapshots_and_dumps_carry_the_tensor() {
    let output = "snapshot_every = 3000\nformats = [\"vtk\", \"dump\"]";
    let dir = run_into_temp(&SETTLED_COLUMN.replace("{output}", output));
    let mut sim = simulation(&SETTLED_COLUMN.replace("{output}", "snapshot_every = 0"));
    sim.run();
    let fields = SphereFields::of(&sim);
    let w = fields.pressure_volume.as_ref().unwrap();
    let dump = std::fs::read_to_string(dir.path().join("dump.000003000.lammpstrj")).unwrap();
    let mut lines = dump.lines().skip_while(|l| !l.starts_with("ITEM: ATOMS"));
    let header: Vec<&str> = lines.next().unwrap().split_whitespace().skip(2).collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (xy, yx, zz) = (column("pvxy"), column("pvyx"), column("pvzz"));
    assert_eq!(header.len(), 19 + 9);
    for (i, line) in lines.enumerate() {
        let cells: Vec<f64> = line
            .split_whitespace()
            .map(|c| c.parse().unwrap())
            .collect();
        assert_eq!(cells[xy], entry(&w[i], 0, 1), "sphere {i} pvxy");
        assert_eq!(cells[yx], entry(&w[i], 1, 0), "sphere {i} pvyx");
        assert_eq!(cells[zz], entry(&w[i], 2, 2), "sphere {i} pvzz");
    }
    let vtu = std::fs::read_to_string(dir.path().join("snapshot.000000001.vtu")).unwrap();
    assert!(vtu.contains("Name=\"pressure_volume\" NumberOfComponents=\"9\""));
}
