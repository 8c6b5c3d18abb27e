//! Frozen spheres carried by a prescribed rigid motion (`motion` on a frozen set,
//! docs/boundaries.md, "Carried frozen spheres").

mod common;

use common::*;
use glam::{DQuat, DVec3};
use grainflow::boundary::Motion;
use grainflow::scenario::Scenario;
use grainflow::simulation::Simulation;
use grainflow::{Domain, Engine, Particles};

/// A ring of 12 frozen spheres turning about the z axis through (5, 5) while translating
/// along z, with one free sphere far from it (so the engine has something to integrate).
#[test]
fn a_carried_ring_turns_at_its_angular_velocity_exactly() {
    let motion = Motion {
        velocity: DVec3::new(0.0, 0.0, 0.01),
        angular_velocity: DVec3::new(0.0, 0.0, 0.7),
        pivot: DVec3::new(5.0, 5.0, 0.0),
    };
    let mut p = Particles::default();
    let set = p.add_motion(motion).unwrap();
    for k in 0..12 {
        let phi = k as f64 * std::f64::consts::TAU / 12.0;
        let x = DVec3::new(5.0 + 2.0 * phi.cos(), 5.0 + 2.0 * phi.sin(), 3.0);
        p.push(x, motion.velocity_at(x, 0.0), 0.5, UNIT_DENSITY, 0);
        let i = p.len() - 1;
        p.fixed[i] = true;
        p.carried[i] = set;
        p.omega[i] = motion.angular_velocity;
    }
    p.push(DVec3::new(9.0, 9.0, 9.0), DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    let start = p.clone();
    let domain = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [false; 3], 0);
    let (dt, steps) = (1e-3, 4000);
    let mut eng = engine(p, domain, linear_law(1e4, 0.5, 0.5), dt, 0.1);
    for _ in 0..steps {
        eng.step();
    }
    let t = steps as f64 * dt;
    let turn = DQuat::from_axis_angle(DVec3::Z, 0.7 * t);
    let p = eng.particles();
    for i in 0..12 {
        let want = motion.pivot_at(t) + turn * (start.pos[i] - motion.pivot);
        // Round-off of 4000 composed steps (~10⁻¹²); stepping x += v Δt instead would be
        // off by about ω² r Δt t = 4·10⁻³.
        assert!(
            (p.pos[i] - want).length() < 1e-10,
            "sphere {i} at {} instead of {want} after {} rad",
            p.pos[i],
            0.7 * t
        );
        let v = motion.velocity + motion.angular_velocity.cross(p.pos[i] - motion.pivot_at(t));
        assert!(
            (p.vel[i] - v).length() < 1e-14,
            "velocity {} vs {v}",
            p.vel[i]
        );
        assert_eq!(p.omega[i], motion.angular_velocity);
    }
    // The turn is real: 2.8 rad moves each sphere by more than 3 diameters.
    assert!((p.pos[0] - start.pos[0]).length() > 3.0);
}

/// A 7 × 7 simple-cubic plate of frozen spheres turning slowly about the vertical axis
/// through its middle, with one free sphere resting in a pocket 1.58 d from the axis.
const TURNTABLE: &str = r#"
[run]
engine = "soft"
timestep = 1e-3
time = 20.0
skin = 0.1

[domain]
lo = [0.0, 0.0, 0.0]
hi = [10.0, 10.0, 4.0]
periodic = [false, false, false]
gravity = [0.0, 0.0, -1.0]
wall_material = "grain"

[[materials]]
name = "grain"
density = 1.909859317102744

[[interactions]]
normal = { model = "linear", stiffness = 1e4, restitution = 0.5 }
tangential = { model = "coulomb", stiffness = 2857.0, damping = 0.0, friction = 0.5 }

[[particles]]
kind = "lattice"
lattice = "sc"
region = { lo = [1.5, 1.5, 0.0], hi = [8.5, 8.5, 1.0] }
spacing = 1.0
diameter = 1.0
material = "grain"
fixed = true
motion = { angular_velocity = [0.0, 0.0, 0.05], pivot = [5.0, 5.0, 0.0] }

[[particles]]
kind = "list"
material = "grain"
spheres = [{ pos = [6.5, 5.5, 1.2071067811865475], diameter = 1.0 }]
"#;

#[test]
fn a_sphere_resting_on_a_turning_plate_is_carried() {
    let built = Scenario::parse(TURNTABLE, "turntable.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    let axis = DVec3::new(5.0, 5.0, 0.0);
    let w = DVec3::new(0.0, 0.0, 0.05);
    // The set starts with the velocity and spin of its motion.
    let p = &built.particles;
    assert_eq!(p.fixed.iter().filter(|&&f| f).count(), 49);
    for i in 0..49 {
        assert_eq!(p.vel[i], w.cross(p.pos[i] - axis));
        assert_eq!(p.omega[i], w);
    }
    let mut sim = Simulation::new(built).unwrap();
    sim.advance_steps(20_000);
    let t = 20.0;
    let p = sim.particles();
    let r = p.pos[49] - axis;
    // Start: at angle atan(0.5 / 1.5) and 1.581 from the axis; carried through ω t = 1 rad.
    let angle = r.y.atan2(r.x) - 0.5f64.atan2(1.5);
    assert!(
        (angle - w.z * t).abs() < 0.02,
        "carried through {angle} rad, the plate through {}",
        w.z * t
    );
    let rho = r.truncate().length();
    assert!(
        (rho - 2.5f64.sqrt()).abs() < 0.02,
        "now {rho} from the axis"
    );
    let v = w.cross(r);
    assert!(
        (p.vel[49] - v).length() < 0.02 * v.length(),
        "velocity {} vs the plate's {v}",
        p.vel[49]
    );
    // Glued, it would have stayed where it was: 1.58 from the axis, 1 rad is 1.6 d away.
    assert!((p.pos[49] - DVec3::new(6.5, 5.5, p.pos[49].z)).length() > 1.4);
}

/// The motion travels in the state: a run saved and restored half-way continues bit for bit.
#[test]
fn a_carried_set_resumes_bit_for_bit() {
    let built = || {
        Scenario::parse(TURNTABLE, "turntable.toml".as_ref())
            .unwrap()
            .build()
            .unwrap()
    };
    let mut straight = Simulation::new(built()).unwrap();
    straight.advance_steps(2000);
    let mut first = Simulation::new(built()).unwrap();
    first.advance_steps(1000);
    let mut resumed = Simulation::from_bytes(&first.to_bytes().unwrap()).unwrap();
    let sets = |p: &Particles| (p.carried.clone(), p.motions.clone());
    assert_eq!(sets(resumed.particles()), sets(first.particles()));
    resumed.advance_steps(1000);
    assert_eq!(resumed.particles(), straight.particles());
}

/// The errors of `motion`: file, key, value and what is allowed.
#[test]
fn a_bad_motion_is_refused_with_its_key() {
    let cases = [
        (
            "fixed = true\n",
            "",
            "particles[0].motion",
            "only a frozen set",
        ),
        (
            "pivot = [5.0, 5.0, 0.0] }",
            "pivot = [5.0, 5.0, 0.0], spin = 1.0 }",
            "particles[0].motion.spin",
            "unknown field `spin`",
        ),
        (
            "periodic = [false, false, false]",
            "periodic = [true, false, false]",
            "particles[0].motion.angular_velocity",
            "axis x is periodic",
        ),
        (
            "fixed = true\n",
            "fixed = true\nvelocity = { distribution = \"constant\", value = [0.1, 0.0, 0.0] }\n",
            "particles[0].velocity",
            "leave `velocity` out",
        ),
    ];
    for (from, to, key, message) in cases {
        let text = TURNTABLE.replacen(from, to, 1);
        assert_ne!(text, TURNTABLE);
        let err = Scenario::parse(&text, "turntable.toml".as_ref())
            .and_then(|s| s.build().map(|_| ()))
            .unwrap_err()
            .to_string();
        assert!(err.contains("turntable.toml"), "{err}");
        assert!(err.contains(&format!("`{key}`")), "{key}: {err}");
        assert!(err.contains(message), "{message}: {err}");
    }
}

/// The annular shear cell example builds as documented and its lid turns.
#[test]
fn the_annular_shear_example_builds_and_its_lid_turns() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/engineering/annular-shear.toml");
    let built = Scenario::load(&path).unwrap().build().unwrap();
    let p = &built.particles;
    assert_eq!(p.len(), 150 + 720 + 150, "floor, grains, lid");
    let lid: Vec<usize> = (870..1020).collect();
    assert!(lid
        .iter()
        .all(|&i| p.fixed[i] && (p.pos[i].z - 7.5).abs() < 1e-12));
    assert!((0..150).all(|i| p.fixed[i] && p.motion(i).is_none()));
    let start = p.clone();
    let mut sim = Simulation::new(built).unwrap();
    sim.advance_steps(1000);
    let t = 1000.0 * 3e-4;
    let turn = DQuat::from_axis_angle(DVec3::Z, t);
    let p = sim.particles();
    for &i in &lid {
        assert!((p.pos[i] - turn * start.pos[i]).length() < 1e-12);
    }
    // The grains stay in the annulus (walls at 4 and 8.1, radius 0.5), between the rough
    // layers (centres at 0.5 and 7.5).
    for i in 150..870 {
        let r = p.pos[i].truncate().length();
        assert!(
            r > 4.4 && r < 7.7 && p.pos[i].z > 0.9 && p.pos[i].z < 7.1,
            "grain {i} at {}",
            p.pos[i]
        );
    }
}
