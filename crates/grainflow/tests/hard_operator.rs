//! Collision operators (chapter §25.5, docs/conventions.md §5): conservation laws, the defining
//! restitutions, energy, the two branches of Fig. 25-7 and the equal-sphere special case.

use glam::DVec3;
use grainflow::hard::config::HardConfig;
use grainflow::hard::operator::{
    apply, equal_sphere_changes, walton_beta, Beta0, Body, Contact, Operator,
};
use proptest::prelude::*;

const K: f64 = 0.4;

/// Centres, bodies and the normal of a pair touching at `contact`.
struct Pair {
    xa: DVec3,
    xb: DVec3,
    a: Body,
    b: Body,
    n: DVec3,
}

fn pair(ra: f64, rb: f64, ma: f64, mb: f64, n: DVec3, v: [DVec3; 4], origin: DVec3) -> Pair {
    let n = n.normalize();
    let xa = origin;
    let xb = origin + (ra + rb) * n;
    Pair {
        xa,
        xb,
        a: Body::sphere(v[0], v[1], ma, ra),
        b: Body::sphere(v[2], v[3], mb, rb),
        n,
    }
}

fn energy(b: &Body) -> f64 {
    0.5 * b.vel.length_squared() / b.inv_mass + 0.5 * b.omega.length_squared() / b.inv_inertia
}

fn momentum(b: &Body) -> DVec3 {
    b.vel / b.inv_mass
}

fn angular_momentum(b: &Body, x: DVec3, about: DVec3) -> DVec3 {
    (x - about).cross(b.vel / b.inv_mass) + b.omega / b.inv_inertia
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn unit() -> impl Strategy<Value = DVec3> {
    vec3().prop_filter("non-zero", |v| v.length() > 0.1)
}

fn operator() -> impl Strategy<Value = Operator> {
    prop_oneof![
        (0.01..=1.0f64).prop_map(Operator::smooth),
        (0.01..=1.0f64, -1.0..=1.0f64).prop_map(|(e, beta)| Operator::LunSavage { e, beta }),
        (0.01..=1.0f64, 0.0..2.0f64, -1.0..=1.0f64).prop_map(|(e, mu, b0)| Operator::Walton {
            e,
            mu,
            beta0: Beta0::Constant(b0)
        }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// Momentum, angular momentum about an arbitrary point, v_n' = −e v_n, v_s' = −β v_s,
    /// and energy never rising, over random masses, sizes, velocities, spins and operators.
    #[test]
    fn operator_laws(
        ra in 0.05..2.0f64, rb in 0.05..2.0f64, ma in 0.01..10.0f64, mb in 0.01..10.0f64,
        n in unit(), va in vec3(), wa in vec3(), vb in vec3(), wb in vec3(),
        origin in vec3(), about in vec3(), op in operator(),
    ) {
        let mut p = pair(ra, rb, ma, mb, n, [va, wa, vb, wb], origin);
        let c = Contact::new(&p.a, &p.b, p.n);
        let (e, beta) = op.coefficients(&c);
        prop_assert!((-1.0..=1.0).contains(&beta));
        let p0 = momentum(&p.a) + momentum(&p.b);
        let l0 = angular_momentum(&p.a, p.xa, about) + angular_momentum(&p.b, p.xb, about);
        let e0 = energy(&p.a) + energy(&p.b);
        let j = c.impulse(e, beta);
        apply(&mut p.a, &mut p.b, p.n, j);
        let after = Contact::new(&p.a, &p.b, p.n);
        let scale_p = p0.length() + (ma + mb) * 10.0;
        let scale_l = scale_p * (origin - about).length().max(1.0) * 10.0;
        prop_assert!((momentum(&p.a) + momentum(&p.b) - p0).length() < 1e-13 * scale_p);
        let l1 = angular_momentum(&p.a, p.xa, about) + angular_momentum(&p.b, p.xb, about);
        prop_assert!((l1 - l0).length() < 1e-13 * scale_l, "L {l0} -> {l1}");
        let vscale = 1.0 + c.v_n.abs() + c.v_s.length();
        prop_assert!((after.v_n + e * c.v_n).abs() < 1e-12 * vscale);
        prop_assert!((after.v_s + beta * c.v_s).length() < 1e-12 * vscale);
        let e1 = energy(&p.a) + energy(&p.b);
        prop_assert!(e1 <= e0 * (1.0 + 1e-13) + 1e-300, "energy rose {e0} -> {e1}");
    }

    /// e = 1 with β = ±1 conserves kinetic energy (translational plus rotational).
    #[test]
    fn elastic_smooth_and_rough_conserve_energy(
        ra in 0.05..2.0f64, rb in 0.05..2.0f64, ma in 0.01..10.0f64, mb in 0.01..10.0f64,
        n in unit(), va in vec3(), wa in vec3(), vb in vec3(), wb in vec3(),
        rough in any::<bool>(),
    ) {
        let beta = if rough { 1.0 } else { -1.0 };
        let mut p = pair(ra, rb, ma, mb, n, [va, wa, vb, wb], DVec3::ZERO);
        let e0 = energy(&p.a) + energy(&p.b);
        let c = Contact::new(&p.a, &p.b, p.n);
        apply(&mut p.a, &mut p.b, p.n, c.impulse(1.0, beta));
        let e1 = energy(&p.a) + energy(&p.b);
        prop_assert!((e1 - e0).abs() <= 1e-12 * e0.max(1e-300));
    }

    /// Walton with general masses and sizes reduces to the printed equal-sphere algorithm
    /// 25.25–25.27 (with 25.27's σ(K + 1) correction) when the spheres are equal.
    #[test]
    fn equal_spheres_match_25_25_to_25_27(
        r in 0.05..2.0f64, m in 0.01..10.0f64, n in unit(),
        va in vec3(), wa in vec3(), vb in vec3(), wb in vec3(),
        e in 0.01..=1.0f64, mu in 0.0..2.0f64, b0 in 0.0..=1.0f64,
    ) {
        let op = Operator::Walton { e, mu, beta0: Beta0::Constant(b0) };
        let mut p = pair(r, r, m, m, n, [va, wa, vb, wb], DVec3::ZERO);
        let (a0, b0_) = (p.a, p.b);
        let c = Contact::new(&p.a, &p.b, p.n);
        let (e, beta) = op.coefficients(&c);
        apply(&mut p.a, &mut p.b, p.n, c.impulse(e, beta));
        // The printed branch test: (1 + β*)² against (1 + β0)².
        let vs2 = c.v_s.length_squared();
        let printed_beta = if vs2 == 0.0 {
            -1.0
        } else {
            let s = mu * mu * (1.0 + e).powi(2) * (1.0 + 1.0 / K).powi(2) * c.v_n * c.v_n / vs2;
            if s > (1.0 + b0).powi(2) { b0 } else { -1.0 + s.sqrt() }
        };
        prop_assert!((beta - printed_beta).abs() < 1e-12);
        let (dvn, dvt, dw) = equal_sphere_changes(p.n, c.v_n, c.v_s, 2.0 * r, K, e, beta);
        let tol = 1e-12 * (1.0 + c.v_n.abs() + c.v_s.length()) * (1.0 + 1.0 / r);
        prop_assert!((p.a.vel - a0.vel - (dvn + dvt)).length() < tol);
        prop_assert!((p.b.vel - b0_.vel + (dvn + dvt)).length() < tol);
        prop_assert!((p.a.omega - a0.omega - dw).length() < tol);
        prop_assert!((p.b.omega - b0_.omega - dw).length() < tol);
    }

    /// A wall is a partner of infinite mass: it never moves, and the sphere obeys the same
    /// restitutions.
    #[test]
    fn sphere_wall(
        r in 0.05..2.0f64, m in 0.01..10.0f64, v in vec3(), w in vec3(),
        e in 0.01..=1.0f64, mu in 0.0..2.0f64, b0 in -1.0..=1.0f64,
    ) {
        let op = Operator::Walton { e, mu, beta0: Beta0::Constant(b0) };
        let mut s = Body::sphere(v, w, m, r);
        let mut wall = Body::wall();
        let n = DVec3::NEG_Z; // from the sphere to a floor below it
        let e0 = energy(&s);
        let c = Contact::new(&s, &wall, n);
        let (e, beta) = op.coefficients(&c);
        apply(&mut s, &mut wall, n, c.impulse(e, beta));
        let after = Contact::new(&s, &wall, n);
        prop_assert_eq!(wall.vel, DVec3::ZERO);
        prop_assert_eq!(wall.omega, DVec3::ZERO);
        let vscale = 1.0 + c.v_n.abs() + c.v_s.length();
        prop_assert!((after.v_n + e * c.v_n).abs() < 1e-12 * vscale);
        prop_assert!((after.v_s + beta * c.v_s).length() < 1e-12 * vscale);
        prop_assert!(energy(&s) <= e0 * (1.0 + 1e-13));
        // Angular momentum about the contact point is conserved for a wall collision.
        let x = DVec3::ZERO;
        let contact = x + r * n;
        let l0 = angular_momentum(&Body::sphere(v, w, m, r), x, contact);
        prop_assert!((angular_momentum(&s, x, contact) - l0).length() < 1e-12 * (1.0 + l0.length()) * 10.0);
    }
}

/// Fig. 25-7: β against v_n/v_s is the straight sliding line −1 + μ(1+e)(1+1/K) v_n/v_s up
/// to β0, then flat at β0; the kink is at v_n/v_s = (1 + β0)/(μ(1+e)(1+1/K)).
#[test]
fn beta_has_two_straight_branches() {
    let (e, mu, b0) = (0.8, 0.5, 0.3);
    let slope = mu * (1.0 + e) * (1.0 + 1.0 / K);
    let kink = (1.0 + b0) / slope;
    for k in 0..=100 {
        let x = 2.0 * kink * k as f64 / 100.0;
        let beta = walton_beta(e, mu, &Beta0::Constant(b0), 1.0 + 1.0 / K, x, 1.0);
        let expect = if x <= kink { -1.0 + slope * x } else { b0 };
        assert!((beta - expect).abs() < 1e-14, "x={x}: {beta} vs {expect}");
    }
    // Grazing limit and no surface slip.
    assert_eq!(
        walton_beta(e, mu, &Beta0::Constant(b0), 3.5, 0.0, 1.0),
        -1.0
    );
    assert_eq!(
        walton_beta(e, mu, &Beta0::Constant(b0), 3.5, 1.0, 0.0),
        -1.0
    );
}

/// 25.28–25.29: the recoil tangent −v_s'/v_n' against the incidence tangent ψ1 = v_s/v_n
/// follows the two printed straight lines. The lines hold with v_n counted as the approach
/// speed (positive) and v_s' along the incident k̂_s, which is how they are read here.
#[test]
fn recoil_angle_lines_25_28_and_25_29() {
    let (e, mu, b0) = (0.9, 0.3, 0.4);
    let op = Operator::Walton {
        e,
        mu,
        beta0: Beta0::Constant(b0),
    };
    let mut branches = [0, 0];
    for k in 1..60 {
        let psi1 = 0.1 * k as f64;
        let a = Body::sphere(DVec3::new(1.0, psi1, 0.0), DVec3::ZERO, 1.0, 0.5);
        let b = Body::sphere(DVec3::ZERO, DVec3::ZERO, 1.0, 0.5);
        let c = Contact::new(&a, &b, DVec3::X);
        let (e, beta) = op.coefficients(&c);
        let mut a2 = a;
        let mut b2 = b;
        apply(&mut a2, &mut b2, DVec3::X, c.impulse(e, beta));
        let after = Contact::new(&a2, &b2, DVec3::X);
        let ks = c.v_s.normalize();
        // Approach speed −v_n > 0; recoil normal speed with the same sign convention −v_n'.
        let psi2 = -after.v_s.dot(ks) / -after.v_n;
        let rolling = -b0 / e * psi1;
        let sliding = -mu * (1.0 + 1.0 / e) * (1.0 + 1.0 / K) + psi1 / e;
        let expect = if beta < b0 { sliding } else { rolling };
        branches[usize::from(beta < b0)] += 1;
        assert!(
            (psi2 - expect).abs() < 1e-12,
            "ψ1={psi1}: {psi2} vs {expect}"
        );
    }
    assert!(branches[0] > 5 && branches[1] > 5, "{branches:?}");
}

/// β0 from a table over the incidence angle, interpolated linearly.
#[test]
fn beta0_table_interpolates() {
    let t = Beta0::table([(0.0, 0.4), (1.0, 0.2)]);
    assert_eq!(t.at(-1.0), 0.4);
    assert!((t.at(0.25) - 0.35).abs() < 1e-15);
    assert_eq!(t.at(2.0), 0.2);
    let cfg = HardConfig {
        beta0_table: Some(vec![[0.0, 0.4], [90.0, 0.0]]),
        ..HardConfig::walton(1.0, 10.0, 0.0)
    };
    cfg.validate().unwrap();
    // Rolling branch (large μ): β = β0(ψ) at ψ = 45° → 0.2.
    let a = Body::sphere(DVec3::new(1.0, 1.0, 0.0), DVec3::ZERO, 1.0, 0.5);
    let b = Body::sphere(DVec3::ZERO, DVec3::ZERO, 1.0, 0.5);
    let (_, beta) = cfg.operator().coefficients(&Contact::new(&a, &b, DVec3::X));
    assert!((beta - 0.2).abs() < 1e-12);
}

#[test]
fn config_ranges_and_toml() {
    let cfg: HardConfig = toml::from_str(
        "operator = \"walton\"\nrestitution = 0.8\nfriction = 0.5\nbeta0 = 0.3\ncollapse = \"tc\"\ncollapse_time = 1e-5\n",
    )
    .unwrap();
    cfg.validate().unwrap();
    assert_eq!(cfg, HardConfig::walton(0.8, 0.5, 0.3));
    assert!(toml::from_str::<HardConfig>("restitutio = 0.8").is_err());
    for (cfg, key) in [
        (HardConfig::smooth(0.0), "restitution"),
        (HardConfig::smooth(1.1), "restitution"),
        (HardConfig::walton(0.8, -0.1, 0.3), "friction"),
        (HardConfig::walton(0.8, 0.5, 1.5), "beta0"),
        (HardConfig::lun_savage(0.8, -1.5), "beta"),
        (
            HardConfig {
                collapse: grainflow::hard::config::CollapseKind::None,
                ..HardConfig::smooth(0.9)
            },
            "collapse",
        ),
        (
            HardConfig {
                beta0_table: Some(vec![[10.0, 0.3], [5.0, 0.2]]),
                ..HardConfig::walton(0.8, 0.5, 0.3)
            },
            "beta0_table[1][0]",
        ),
    ] {
        assert_eq!(cfg.validate().unwrap_err().key, key);
    }
}

/// The `[hard]` tables shipped in examples/hard and examples/bench parse and validate.
#[test]
fn example_hard_tables_are_valid() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut seen = 0;
    for dir in [root.join("hard"), root.join("bench")] {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                let text = std::fs::read_to_string(&path).unwrap();
                let value: toml::Table = toml::from_str(&text).unwrap();
                let Some(table) = value.get("hard") else {
                    continue;
                };
                let hard: HardConfig = table.clone().try_into().unwrap();
                hard.validate()
                    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                seen += 1;
            }
        }
    }
    assert!(seen >= 3, "fig25_10, hard-gas-1m and hard-shear-110k");
}
