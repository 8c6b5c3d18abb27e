//! summary.json figures that used to mislead: the solid fraction of the region the spheres
//! occupy beside the whole box's, no steady-state statistics for a handful of spheres, and
//! block averages flagged when they did not converge.

use grainflow::scenario::Scenario;
use grainflow::Simulation;
use std::path::Path;

/// `count` (a lattice in `region`) spheres at rest, without gravity, in a tall box closed
/// along z.
fn at_rest(region_hi: [f64; 3], steps: u64) -> Simulation {
    let text = format!(
        r#"
[run]
engine = "soft"
timestep = 1e-4
steps = {steps}
skin = 0.2
seed = 3
[output]
thermo_every = 10
snapshot_every = 0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [4.0, 4.0, 20.0]
periodic = [true, true, false]
wall_material = "m"
[[materials]]
name = "m"
density = 1.909859317102744
[[interactions]]
normal = {{ model = "linear", stiffness = 2e5, restitution = 0.7 }}
tangential = {{ model = "coulomb", stiffness = 57142.857, damping = 0.0, friction = 0.5 }}
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.0
diameter = 1.0
region = {{ lo = [0.0, 0.0, 0.0], hi = {region_hi:?} }}
material = "m"
"#
    );
    let scenario = Scenario::parse(&text, Path::new("rest.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    sim
}

#[test]
fn a_packed_block_in_a_tall_box_reports_its_own_solid_fraction() {
    let sim = at_rest([4.0, 4.0, 4.0], 600);
    assert_eq!(sim.particles().len(), 64);
    let s = sim.summary().to_json();
    let sc = std::f64::consts::PI / 6.0;
    let bulk = s["bulk_solid_fraction"].as_f64().unwrap();
    assert!((bulk - sc).abs() < 1e-9, "bulk {bulk} vs simple cubic {sc}");
    let whole = s["solid_fraction"].as_f64().unwrap();
    assert!((whole - sc * 4.0 / 20.0).abs() < 1e-9, "box {whole}");
    // At rest: steady, with every block average flagged converged (exact, error 0).
    assert_eq!(s["steady_state"]["detected"], true, "{}", s["steady_state"]);
    assert_eq!(s["temperature"]["translational"]["converged"], true);
}

#[test]
fn two_spheres_get_no_steady_state_statistics() {
    let sim = at_rest([2.0, 1.0, 1.0], 600);
    assert_eq!(sim.particles().len(), 2);
    let s = sim.summary().to_json();
    assert_eq!(s["steady_state"]["detected"], false);
    let reason = s["steady_state"]["reason"].as_str().unwrap();
    assert!(reason.contains("2 spheres are too few"), "{reason}");
    assert!(s.get("pressure_tensor").is_none(), "{s}");
    assert!(s.get("temperature").is_none());
}
