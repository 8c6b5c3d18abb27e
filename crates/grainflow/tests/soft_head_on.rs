//! Head-on binary impacts against closed forms: linear spring–dashpot restitution and
//! contact time (25.12), Hertz contact time (25.10) and energy, sphere against a wall.

mod common;

use common::*;
use glam::DVec3;
use grainflow::contact::normal::Hertz;
use grainflow::contact::{ContactLaw, NormalModel, PairTable, TangentialModel};
use grainflow::material::{effective_modulus, Material};
use grainflow::soft::{SoftEngine, SoftSettings};
use grainflow::{Domain, Engine, Particles};

fn pair_overlap(e: &SoftEngine) -> f64 {
    let p = e.particles();
    p.radius[0] + p.radius[1] - (p.pos[1] - p.pos[0]).length()
}

/// Two spheres of diameter `d` just touching along x, approaching at relative speed `v`.
fn head_on(d: f64, density: f64, v: f64) -> (Particles, Domain) {
    let mut p = Particles::default();
    let c = DVec3::splat(5.0 * d);
    p.push(
        c - DVec3::new(0.5 * d, 0.0, 0.0),
        DVec3::new(0.5 * v, 0.0, 0.0),
        0.5 * d,
        density,
        0,
    );
    p.push(
        c + DVec3::new(0.5 * d, 0.0, 0.0),
        DVec3::new(-0.5 * v, 0.0, 0.0),
        0.5 * d,
        density,
        0,
    );
    (
        p,
        Domain::new(DVec3::ZERO, DVec3::splat(10.0 * d), [true; 3], 0),
    )
}

#[test]
fn linear_dashpot_restitution_and_contact_time() {
    let k = 2.0e5;
    for e in [0.1, 0.5, 0.8, 0.95] {
        let (p, d) = head_on(1.0, UNIT_DENSITY, 1.0);
        let law = linear_law(k, e, 0.0);
        let mut eng = engine(p, d, law, 2e-6, 0.05);
        let tc = run_impact(&mut eng, pair_overlap, 100_000);
        let v = &eng.particles().vel;
        let e_measured = (v[1].x - v[0].x) / 1.0;
        assert!(
            (e_measured / e - 1.0).abs() < 0.005,
            "e = {e}: measured {e_measured}"
        );
        let m_eff = 0.5;
        let NormalModel::Linear(lin) = law.normal else {
            unreachable!()
        };
        let damp = lin.dashpot(m_eff);
        let theory = std::f64::consts::PI / (k / m_eff - (damp / (2.0 * m_eff)).powi(2)).sqrt();
        assert!(
            (tc / theory - 1.0).abs() < 0.005,
            "e = {e}: t_c {tc} vs {theory}"
        );
        println!(
            "linear e = {e}: e/target − 1 = {:+.2e}, t_c/theory − 1 = {:+.2e}",
            e_measured / e - 1.0,
            tc / theory - 1.0
        );
    }
}

fn glass() -> Material {
    Material {
        name: "glass".into(),
        density: 2500.0,
        youngs_modulus: Some(6.3e10),
        poisson_ratio: Some(0.23),
    }
}

fn hertz_law() -> ContactLaw {
    let e_star = effective_modulus(&glass(), &glass()).unwrap();
    ContactLaw {
        normal: NormalModel::Hertz(Hertz::elastic(e_star)),
        tangential: TangentialModel::None,
    }
}

fn hertz_time(m_eff: f64, r_eff: f64, v: f64) -> f64 {
    let e_star = effective_modulus(&glass(), &glass()).unwrap();
    2.943 * (15.0 * m_eff / (16.0 * e_star * r_eff.sqrt())).powf(0.4) * v.powf(-0.2)
}

#[test]
fn hertz_contact_time_and_energy_over_four_decades_of_speed() {
    for d in [1e-3, 1e-2] {
        for v in [0.01, 0.1, 1.0, 10.0] {
            let (p, dom) = head_on(d, 2500.0, v);
            let m = p.mass[0];
            let theory = hertz_time(0.5 * m, 0.25 * d, v);
            let ke0 = p.kinetic_energy();
            let mut eng = engine(p, dom, hertz_law(), theory / 2000.0, 0.05 * d);
            let tc = run_impact(&mut eng, pair_overlap, 10_000);
            assert!(
                (tc / theory - 1.0).abs() < 0.01,
                "d = {d}, v = {v}: {tc} vs {theory}"
            );
            let ke1 = eng.particles().kinetic_energy();
            assert!(
                (ke1 / ke0 - 1.0).abs() < 1e-4,
                "d = {d}, v = {v}: energy ratio {}",
                ke1 / ke0
            );
            println!(
                "hertz d = {d}, v = {v}: t_c/theory − 1 = {:+.2e}, KE ratio − 1 = {:+.2e}",
                tc / theory - 1.0,
                ke1 / ke0 - 1.0
            );
        }
    }
}

#[test]
fn sphere_wall_impact_sees_the_wall_as_infinite_mass_and_radius() {
    let d = 2e-3;
    let v = 0.5;
    let mut p = Particles::default();
    // Floor at z = 0: the sphere touches it and moves down.
    p.push(
        DVec3::new(5.0 * d, 5.0 * d, 0.5 * d),
        DVec3::new(0.0, 0.0, -v),
        0.5 * d,
        2500.0,
        0,
    );
    let m = p.mass[0];
    let dom = Domain::new(DVec3::ZERO, DVec3::splat(10.0 * d), [true, true, false], 0);
    let theory = hertz_time(m, 0.5 * d, v);
    let mut eng = SoftEngine::new(
        p,
        dom,
        PairTable::uniform(1, hertz_law()),
        SoftSettings {
            dt: theory / 2000.0,
            skin: 0.1 * d,
        },
    )
    .expect("a valid engine");
    let tc = run_impact(
        &mut eng,
        |e| e.particles().radius[0] - e.particles().pos[0].z,
        10_000,
    );
    assert!((tc / theory - 1.0).abs() < 0.01, "{tc} vs {theory}");
    let vz = eng.particles().vel[0].z;
    assert!((vz / v - 1.0).abs() < 1e-4, "rebound speed {vz}");
    println!(
        "wall: t_c/theory − 1 = {:+.3e}, rebound/impact − 1 = {:+.3e}",
        tc / theory - 1.0,
        vz / v - 1.0
    );
}
