//! Random insertion, size distributions, velocities and the shear profile.

use grainflow::scenario::{Built, Scenario};
use grainflow::Particles;
use std::path::Path;

fn build(text: &str) -> Built {
    Scenario::parse(text, Path::new("test.toml"))
        .and_then(|s| s.build())
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Two sets in a box periodic in x and y: a dense random polydisperse one and a second
/// random set in an overlapping region, plus a lattice underneath.
fn scenario(seed: u64, diameter: &str) -> String {
    format!(
        r#"
[run]
engine = "soft"
timestep = 1e-3
steps = 10
seed = {seed}

[domain]
lo = [0, 0, 0]
hi = [12, 12, 16]
periodic = [true, true, false]
wall_material = "grain"

[[materials]]
name = "grain"
density = 1.0

[[interactions]]
normal = {{ model = "linear", stiffness = 1e3, restitution = 0.9 }}

[[particles]]
kind = "lattice"
lattice = "fcc"
spacing = 2.0
region = {{ lo = [0, 0, 0], hi = [12, 12, 2] }}
diameter = 1.0
material = "grain"

[[particles]]
kind = "random"
count = 400
region = {{ lo = [0, 0, 1], hi = [12, 12, 12] }}
diameter = {diameter}
material = "grain"
velocity = {{ distribution = "gaussian", std = 0.5 }}

[[particles]]
kind = "random"
count = 200
region = {{ lo = [0, 0, 8], hi = [12, 12, 16] }}
diameter = 1.0
material = "grain"
velocity = {{ distribution = "constant", value = [0, 0, -1] }}
"#
    )
}

fn assert_no_overlaps(built: &Built) {
    let p: &Particles = &built.particles;
    for i in 0..p.len() {
        for j in 0..i {
            let d = built.domain.separation(p.pos[i], p.pos[j]).delta.length();
            assert!(
                d >= (p.radius[i] + p.radius[j]) * (1.0 - 1e-9),
                "spheres {i} and {j} overlap: {d}"
            );
        }
    }
}

fn assert_inside_walls(built: &Built) {
    let p = &built.particles;
    for i in 0..p.len() {
        for wall in &built.domain.walls {
            assert!(wall.gap(p.pos[i]) >= p.radius[i] * (1.0 - 1e-9));
        }
        for axis in 0..3 {
            assert!(
                p.pos[i][axis] >= built.domain.lo[axis] && p.pos[i][axis] < built.domain.hi[axis]
            );
        }
    }
}

const DISTRIBUTIONS: [&str; 4] = [
    r#"{ distribution = "uniform", min = 0.8, max = 1.4 }"#,
    r#"{ distribution = "lognormal", median = 1.0, sigma = 0.2, min = 0.7, max = 1.5 }"#,
    r#"{ distribution = "discrete", values = [0.8, 1.5], weights = [3, 1] }"#,
    "1.1",
];

#[test]
fn random_sets_never_overlap_each_other_or_earlier_sets() {
    for diameter in DISTRIBUTIONS {
        let built = build(&scenario(7, diameter));
        assert_eq!(built.particles.len(), 6 * 6 * 4 + 400 + 200);
        assert_no_overlaps(&built);
        assert_inside_walls(&built);
    }
}

#[test]
fn diameters_follow_their_distribution() {
    let sizes = |d: &str| -> Vec<f64> {
        let built = build(&scenario(3, d));
        built.particles.radius[144..544]
            .iter()
            .map(|r| 2.0 * r)
            .collect()
    };
    let uniform = sizes(DISTRIBUTIONS[0]);
    assert!(uniform.iter().all(|d| (0.8..=1.4).contains(d)));
    let mean = uniform.iter().sum::<f64>() / 400.0;
    assert!((mean - 1.1).abs() < 0.03, "{mean}");
    let lognormal = sizes(DISTRIBUTIONS[1]);
    assert!(lognormal.iter().all(|d| (0.7..=1.5).contains(d)));
    let discrete = sizes(DISTRIBUTIONS[2]);
    let large = discrete.iter().filter(|d| **d == 1.5).count();
    assert!(discrete.iter().all(|d| *d == 0.8 || *d == 1.5));
    assert!(
        (60..140).contains(&large),
        "{large} of 400 large, expected ~100"
    );
}

#[test]
fn builds_are_reproducible_for_a_seed() {
    let a = build(&scenario(11, DISTRIBUTIONS[0]));
    let b = build(&scenario(11, DISTRIBUTIONS[0]));
    assert_eq!(a.particles, b.particles);
    let c = build(&scenario(12, DISTRIBUTIONS[0]));
    assert_ne!(a.particles.pos, c.particles.pos);
    assert_ne!(a.particles.vel, c.particles.vel);
}

#[test]
fn velocities_per_set() {
    let built = build(&scenario(5, "1.0"));
    let p = &built.particles;
    assert!(p.vel[..144].iter().all(|v| v.length() == 0.0));
    let gas = &p.vel[144..544];
    let m = &p.mass[144..544];
    let momentum: glam::DVec3 = m.iter().zip(gas).map(|(m, v)| *m * *v).sum();
    assert!(momentum.length() < 1e-12 * m.iter().sum::<f64>());
    let var = gas.iter().map(|v| v.length_squared()).sum::<f64>() / (3.0 * 400.0);
    assert!((var - 0.25).abs() < 0.05, "{var}");
    assert!(p.vel[544..]
        .iter()
        .all(|v| *v == glam::DVec3::new(0.0, 0.0, -1.0)));
}

#[test]
fn shear_adds_the_streaming_profile_about_the_box_centre() {
    let text = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 10

[domain]
lo = [0, 0, 0]
hi = [8, 8, 8]
periodic = [true, true, true]
shear = { rate = 2.0 }

[[materials]]
name = "grain"
density = 1.909859317102744

[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }

[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 2.0
diameter = 1.0
material = "grain"
"#;
    let built = build(text);
    let le = built.domain.lees_edwards.expect("shear");
    assert_eq!((le.shear_rate, le.offset), (2.0, 0.0));
    let p = &built.particles;
    assert_eq!(p.len(), 64);
    for i in 0..p.len() {
        assert!((p.vel[i].x - 2.0 * (p.pos[i].y - 4.0)).abs() < 1e-12);
    }
    assert!(p.momentum().length() < 1e-12);
}
