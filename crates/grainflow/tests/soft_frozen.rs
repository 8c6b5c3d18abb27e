//! Frozen spheres (`Particles::fixed`): glued in place, of infinite mass for their contacts.

mod common;

use common::*;
use glam::DVec3;
use grainflow::contact::normal::linear::Damping;
use grainflow::contact::normal::LinearSpringDashpot;
use grainflow::contact::{ContactLaw, NormalModel, TangentialModel};
use grainflow::scenario::Scenario;
use grainflow::{Domain, Engine, Particles};

/// Linear spring–dashpot with a fixed dashpot coefficient D: its damping ratio
/// ζ = D / (2 √(K m*)) and so its restitution depend on the contact's reduced mass m*.
fn fixed_dashpot(k: f64, d: f64) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Linear(LinearSpringDashpot {
            stiffness: k,
            damping: Damping::Coefficient(d),
        }),
        tangential: TangentialModel::None,
    }
}

#[test]
fn a_sphere_bounces_off_a_frozen_sphere_as_off_an_infinite_mass() {
    let (k, d, v0) = (1e4, 20.0, 1.0);
    let mut p = Particles::default();
    p.push(DVec3::new(5.0, 5.0, 5.0), DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
    p.push(
        DVec3::new(5.0, 5.0, 6.05),
        -v0 * DVec3::Z,
        0.5,
        UNIT_DENSITY,
        0,
    );
    p.fixed[0] = true;
    let m = p.mass[1];
    let domain = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    let mut eng = engine(p, domain, fixed_dashpot(k, d), 2e-5, 0.1);
    let overlap = |e: &grainflow::soft::SoftEngine| {
        let p = e.particles();
        1.0 - (p.pos[1] - p.pos[0]).length()
    };
    let t_c = run_impact(&mut eng, overlap, 200_000);
    // m* = m (the frozen partner's mass is infinite): ζ = D/(2√(K m)),
    // e = exp(−ζπ/√(1−ζ²)), t_c = π/√(K/m − (D/2m)²) (eq. 25.12, docs/contact-models.md).
    let zeta = d / (2.0 * (k * m).sqrt());
    let e = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let tc = std::f64::consts::PI / (k / m - (d / (2.0 * m)).powi(2)).sqrt();
    let v1 = eng.particles().vel[1];
    assert!(
        (v1.z / v0 - e).abs() < 2e-3 * e,
        "restitution {} vs {e}",
        v1.z / v0
    );
    assert!((t_c - tc).abs() < 2e-3 * tc, "contact time {t_c} vs {tc}");
    // Against m* = m/2 the restitution would be far off: the test can tell them apart.
    let zeta_half = d / (2.0 * (k * 0.5 * m).sqrt());
    let e_half = (-zeta_half * std::f64::consts::PI / (1.0 - zeta_half * zeta_half).sqrt()).exp();
    assert!((e - e_half).abs() > 50.0 * 2e-3 * e);
    let frozen = &eng.particles();
    assert_eq!(frozen.pos[0], DVec3::new(5.0, 5.0, 5.0));
    assert_eq!(frozen.vel[0], DVec3::ZERO);
}

/// A frozen floor layer (sc, one diameter apart) under a free layer offset by half a cell,
/// falling under gravity in a box periodic along x and y; the free spheres bounce and
/// settle, the frozen ones must not move at all.
fn layered_bed() -> (Particles, Domain) {
    let mut p = Particles::default();
    for i in 0..4 {
        for j in 0..4 {
            let x = DVec3::new(0.5 + i as f64, 0.5 + j as f64, 0.5);
            p.push(x, DVec3::ZERO, 0.5, UNIT_DENSITY, 0);
            *p.fixed.last_mut().unwrap() = true;
            let y = x + DVec3::new(0.5, 0.5, 1.2 + 0.05 * (i + j) as f64);
            p.push(y, DVec3::new(0.1, -0.2, 0.0), 0.5, UNIT_DENSITY, 0);
        }
    }
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(4.0, 4.0, 6.0),
        [true, true, false],
        0,
    );
    d.gravity = DVec3::new(0.0, 0.0, -1.0);
    (p, d)
}

#[test]
fn a_frozen_layer_never_moves() {
    let (p, d) = layered_bed();
    let before = p.clone();
    let mut eng = engine(p, d, linear_law(1e4, 0.5, 0.5), 1e-3, 0.1);
    let mut touched = 0;
    for _ in 0..3000 {
        eng.step();
        touched += usize::from(eng.touching_pair_count() > 0);
        let p = eng.particles();
        for i in (0..p.len()).filter(|&i| p.fixed[i]) {
            assert_eq!(p.pos[i], before.pos[i]);
            assert_eq!(p.vel[i], DVec3::ZERO);
            assert_eq!(p.omega[i], DVec3::ZERO);
        }
    }
    assert!(touched > 1000, "the layers must touch: {touched} steps");
    // The free layer came to rest on the frozen one, half a cell up: its centres at
    // z = 0.5 + 1/√2 less the overlap under its weight.
    let p = eng.particles();
    for i in (0..p.len()).filter(|&i| !p.fixed[i]) {
        let z = p.pos[i].z;
        assert!(
            (z - (0.5 + 0.5f64.sqrt())).abs() < 5e-3,
            "sphere {i} at z = {z}"
        );
    }
}

#[test]
fn free_momentum_change_equals_the_impulse_taken_from_the_frozen_spheres() {
    // No gravity and no walls touched: the free spheres' momentum changes only through
    // the frozen ones, Δp = −Σ dt (F_frozen(n) + F_frozen(n+1))/2 in velocity Verlet.
    let (mut p, mut d) = layered_bed();
    d.gravity = DVec3::ZERO;
    for i in 0..p.len() {
        if !p.fixed[i] {
            p.vel[i] = DVec3::new(0.1, -0.2, -0.8);
        }
    }
    let dt = 1e-3;
    let mut eng = engine(p, d, linear_law(1e4, 0.7, 0.4), dt, 0.1);
    let frozen_force = |e: &grainflow::soft::SoftEngine| -> DVec3 {
        let p = e.particles();
        (0..p.len())
            .filter(|&i| p.fixed[i])
            .map(|i| p.force[i])
            .sum()
    };
    let p0 = eng.particles().momentum();
    let mut impulse = DVec3::ZERO;
    let mut peak = 0.0f64;
    for _ in 0..1500 {
        let before = frozen_force(&eng);
        eng.step();
        let after = frozen_force(&eng);
        impulse += 0.5 * dt * (before + after);
        peak = peak.max(after.length());
    }
    let dp = eng.particles().momentum() - p0;
    assert!(dp.z > 1.0, "the free spheres must bounce: Δp = {dp}");
    assert!(
        (dp + impulse).length() < 1e-10 * dp.length(),
        "Δp {dp} vs impulse to the frozen spheres {impulse}"
    );
    assert!(peak > 0.0);
}

#[test]
fn a_frozen_set_in_a_scenario_stays_put_and_the_hard_engine_refuses_it() {
    let text = r#"
[run]
engine = "soft"
timestep = 1e-3
steps = 200
[domain]
lo = [0, 0, 0]
hi = [4, 4, 6]
periodic = [true, true, false]
gravity = [0, 0, -1]
wall_material = "grain"
[[materials]]
name = "grain"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 1e4, restitution = 0.5 }
[[particles]]
kind = "lattice"
lattice = "sc"
region = { lo = [0, 0, 0], hi = [4, 4, 1] }
spacing = 1.0
diameter = 1.0
material = "grain"
fixed = true
[[particles]]
kind = "list"
material = "grain"
spheres = [{ pos = [1.0, 1.0, 2.0], diameter = 1.0 }]
"#;
    let built = Scenario::parse(text, "frozen.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.particles.fixed.iter().filter(|&&f| f).count(), 16);
    assert!(!built.particles.fixed[16]);
    let hard = text.replace("engine = \"soft\"", "engine = \"hard\"");
    let err = Scenario::parse(&hard, "frozen.toml".as_ref())
        .unwrap()
        .build()
        .unwrap_err()
        .to_string();
    assert!(err.contains("frozen.toml"), "{err}");
    assert!(err.contains("particles[0].fixed"), "{err}");
    assert!(err.contains("soft engine"), "{err}");
}

#[test]
fn measurements_leave_frozen_spheres_out() {
    use grainflow::measure::{PressureTensor, Temperature};
    // Two free spheres moving at ±v and a frozen one given a large velocity (a surface
    // velocity only): the temperature, energies and momentum are those of the free pair.
    let mut p = Particles::default();
    p.push(
        DVec3::new(2.0, 2.0, 2.0),
        DVec3::new(0.3, 0.0, 0.0),
        0.5,
        UNIT_DENSITY,
        0,
    );
    p.push(
        DVec3::new(6.0, 6.0, 6.0),
        DVec3::new(-0.3, 0.0, 0.0),
        0.5,
        UNIT_DENSITY,
        0,
    );
    p.push(
        DVec3::new(4.0, 8.0, 4.0),
        DVec3::new(0.0, 5.0, 0.0),
        0.5,
        UNIT_DENSITY,
        0,
    );
    p.omega[2] = DVec3::new(1.0, 2.0, 3.0);
    p.fixed[2] = true;
    let d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    let m = p.mass[0];
    // T = Σ m c²/(3 Σ m) about the free spheres' mean velocity (zero): 0.09/3.
    let t = Temperature::measure(&p, &d);
    assert!((t.translational - 0.09 / 3.0).abs() < 1e-15, "{t:?}");
    assert_eq!(t.rotational, 0.0);
    assert!((p.kinetic_energy() - m * 0.09).abs() < 1e-15);
    assert_eq!(p.rotational_energy(), 0.0);
    assert!(p.momentum().length() < 1e-15);
    assert_eq!(p.free_mass(), 2.0 * m);
    let kinetic = PressureTensor::kinetic_part(&p, &d);
    assert!((kinetic.x_axis.x - 2.0 * m * 0.09 / 1000.0).abs() < 1e-15);
    assert_eq!(kinetic.y_axis.y, 0.0);
}

/// The inclined chute example (docs/chute.md) builds as documented — a frozen slice of a
/// random packing under 2,000 grains started on a Bagnold profile of surface speed 2, and
/// gravity tilted by 22° about y — and a few hundred steps leave the base where it was and
/// the grains on it, still flowing downhill.
#[test]
fn the_chute_example_builds_on_its_frozen_base_and_flows() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/engineering/chute.toml");
    let built = Scenario::load(&path).unwrap().build().unwrap();
    let theta = built.domain.gravity.x.atan2(-built.domain.gravity.z);
    assert!(
        (theta.to_degrees() - 22.0).abs() < 1e-9,
        "{}",
        theta.to_degrees()
    );
    assert!((built.domain.gravity.length() - 1.0).abs() < 1e-12);
    let p = &built.particles;
    let (base, grains) = (0..141, 141..p.len());
    assert_eq!(p.len(), 141 + 2000);
    assert!(base
        .clone()
        .all(|i| p.fixed[i] && (0.5..1.7).contains(&p.pos[i].z)));
    assert!(grains.clone().all(|i| !p.fixed[i] && p.pos[i].z >= 1.7));
    // u_x = 2 (1 − (1 − s)^{3/2}), s the height over the grains' span (the CSV keeps
    // six digits of u).
    let top = grains.clone().map(|i| p.pos[i].z).fold(0.0, f64::max);
    for i in grains.clone() {
        let s = (p.pos[i].z - 1.7) / (top - 1.7);
        let u = 2.0 * (1.0 - (1.0 - s).powf(1.5));
        assert!(
            (p.vel[i].x - u).abs() < 1e-5 * u.max(1.0),
            "grain {i}: {}",
            p.vel[i]
        );
        assert_eq!((p.vel[i].y, p.vel[i].z), (0.0, 0.0));
    }
    let start = p.clone();
    let mut sim = grainflow::Simulation::new(built).unwrap();
    sim.advance_steps(400);
    let p = sim.particles();
    for i in base {
        assert_eq!(p.pos[i], start.pos[i]);
    }
    let mean_u = grains.clone().map(|i| p.vel[i].x).sum::<f64>() / 2000.0;
    let start_u = grains.clone().map(|i| start.vel[i].x).sum::<f64>() / 2000.0;
    assert!(
        mean_u > 0.5 * start_u,
        "{mean_u} against {start_u} at the start"
    );
    assert!(grains
        .clone()
        .all(|i| p.pos[i].z > 1.0 && p.pos[i].z < top + 1.0));
}
