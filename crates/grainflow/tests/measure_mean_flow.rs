//! The granular temperature and the kinetic stress are fluctuations about the mean flow
//! (measure::MeanFlow): a block falling as a whole has none, a sheared box keeps the
//! streaming-profile definition of docs/conventions.md §2.

use glam::DVec3;
use grainflow::measure::stress::entry;
use grainflow::scenario::Scenario;
use grainflow::Simulation;
use std::path::Path;

/// 4 × 4 × 4 spheres on a simple-cubic lattice, apart (spacing 1.5 d), falling under
/// gravity far above the floor of a box periodic in x and y.
const FALLING: &str = r#"
[run]
engine = "soft"
timestep = 4e-4
steps = 500
skin = 0.2
seed = 3
[output]
thermo_every = 10
snapshot_every = 0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 200.0]
periodic = [true, true, false]
gravity = [0.0, 0.0, -9.81]
wall_material = "m"
[[materials]]
name = "m"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.7 }
tangential = { model = "coulomb", stiffness = 57142.857, damping = 0.0, friction = 0.5 }
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.5
diameter = 1.0
region = { lo = [0.0, 0.0, 150.0], hi = [6.0, 6.0, 156.0] }
material = "m"
"#;

#[test]
fn a_uniformly_falling_block_has_no_temperature_and_no_kinetic_stress() {
    let scenario = Scenario::parse(FALLING, Path::new("fall.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    let t = sim.time();
    let fall = 9.81 * t;
    assert!(sim
        .particles()
        .vel
        .iter()
        .all(|v| (v.z + fall).abs() < 1e-9));
    let s = sim.samples().last().copied().unwrap();
    // Today's definition reported (g t)²/3 ≈ 1.28 here.
    assert!(
        s.temperature.translational < 1e-20 * fall * fall,
        "T = {} (free fall (g t)²/3 = {})",
        s.temperature.translational,
        fall * fall / 3.0
    );
    let volume = sim.domain().volume();
    let scale = sim.particles().total_mass() * fall * fall / volume;
    for i in 0..3 {
        for j in 0..3 {
            let k = entry(&s.pressure.kinetic, i, j);
            assert!(k.abs() < 1e-20 * scale, "P_kin[{i}][{j}] = {k}");
        }
    }
    let summary = sim.summary().to_json();
    assert_eq!(
        summary["temperature"]["definition"],
        "fluctuation about the box's mass-weighted mean velocity"
    );
}

/// A sheared box whose spheres all carry an extra uniform velocity: under Lees–Edwards the
/// fluctuation is still measured about the streaming profile alone (as before), so that
/// velocity stays in T and in P_kin, computed here by hand.
#[test]
fn a_sheared_box_keeps_the_streaming_profile_definition() {
    let text = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 500
skin = 0.2
seed = 3
[output]
thermo_every = 10
snapshot_every = 0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.6, 6.6, 6.6]
periodic = [true, true, true]
shear = { rate = 1.0 }
[[materials]]
name = "m"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.7 }
tangential = { model = "coulomb", stiffness = 57142.857, damping = 0.0, friction = 0.5 }
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.1
diameter = 1.0
material = "m"
velocity = { distribution = "gaussian", std = 0.5 }
"#;
    let scenario = Scenario::parse(text, Path::new("shear.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    let extra = DVec3::new(0.7, -0.3, 0.2);
    let vel: Vec<DVec3> = sim.particles().vel.iter().map(|v| *v + extra).collect();
    sim.set_velocities(&vel).unwrap();
    sim.run();
    let s = sim.sample();
    let (p, d) = (sim.particles(), sim.domain());
    let centre = d.centre().y;
    let (mut t, mut pxx, mut mass) = (0.0, 0.0, 0.0);
    for i in 0..p.len() {
        let c = p.vel[i] - DVec3::new(p.pos[i].y - centre, 0.0, 0.0);
        t += p.mass[i] * c.length_squared();
        pxx += p.mass[i] * c.x * c.x;
        mass += p.mass[i];
    }
    t /= 3.0 * mass;
    pxx /= d.volume();
    assert!((s.temperature.translational - t).abs() < 1e-12 * t);
    assert!((entry(&s.pressure.kinetic, 0, 0) - pxx).abs() < 1e-12 * pxx);
    // The extra velocity is there: about the mean velocity T would be smaller by ≈ |extra|²/3.
    assert!(t > extra.length_squared() / 3.0);
    assert_eq!(
        sim.summary().to_json()["temperature"]["definition"],
        "fluctuation about the streaming profile u_x = shear_rate (y - y_centre)"
    );
}
