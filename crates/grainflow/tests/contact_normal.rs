//! Normal models against their closed forms: Walton–Braun restitution and loop energy,
//! the power-law viscoelastic model, Hertz contact time (25.10).
//!
//! Impacts are integrated by the soft engine itself (velocity Verlet), through
//! `lab::Collider`; the loop tests drive the models through prescribed overlaps.

use grainflow::contact::normal::power_law::clamped_linear_restitution;
use grainflow::contact::normal::{Hertz, PowerLaw, Unloading, WaltonBraun};
use grainflow::contact::{ContactLaw, NormalModel, TangentialModel};
use grainflow::lab::{dissipated_energy, drive_normal, piecewise_linear, Collider, Partner};

const RADIUS: f64 = 0.005;
const DENSITY: f64 = 2500.0;

fn collider(normal: NormalModel, partner: Partner) -> Collider {
    Collider {
        law: ContactLaw {
            normal,
            tangential: TangentialModel::None,
        },
        radius: RADIUS,
        density: DENSITY,
        partner,
        steps_per_contact: 1000.0,
    }
}

fn head_on_restitution(normal: NormalModel, partner: Partner, speed: f64) -> f64 {
    let out = collider(normal, partner).collide(speed, 0.0);
    assert!(out.separated, "{normal:?} at {speed}: no separation");
    out.restitution()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

const SPEEDS: [f64; 4] = [0.01, 0.1, 1.0, 10.0];

#[test]
fn walton_braun_constant_k2_gives_sqrt_k1_over_k2_at_every_speed() {
    for ratio in [0.25, 0.5, 0.81] {
        let model = NormalModel::WaltonBraun(WaltonBraun {
            loading: 1e5,
            unloading: Unloading::Constant(1e5 / ratio),
            power: 1.0,
        });
        for partner in [Partner::Sphere, Partner::Wall] {
            for v in SPEEDS {
                let e = head_on_restitution(model, partner, v);
                let theory = f64::sqrt(ratio);
                println!("K1/K2 = {ratio}, {partner:?}, v = {v}: e = {e:.6} vs {theory:.6}");
                assert!(rel(e, theory) < 0.005, "e = {e} vs {theory}");
            }
        }
    }
}

#[test]
fn walton_braun_hertzian_power_gives_cube_root_at_every_speed() {
    for ratio in [0.25, 0.5, 0.81] {
        let model = NormalModel::WaltonBraun(WaltonBraun {
            loading: 1e8,
            unloading: Unloading::Constant(1e8 / ratio),
            power: 1.5,
        });
        for v in SPEEDS {
            let e = head_on_restitution(model, Partner::Sphere, v);
            let theory = f64::cbrt(ratio);
            println!("p = 3/2, K1/K2 = {ratio}, v = {v}: e = {e:.6} vs {theory:.6}");
            assert!(rel(e, theory) < 0.005, "e = {e} vs {theory}");
        }
    }
}

#[test]
fn walton_braun_force_dependent_k2_is_constant_then_falls() {
    let (k1, k0) = (1e5, 2e5);
    let mass = 0.5 * DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    // S F_max = K0 at v* = 1: F_max = v √(K1 m*) on the linear loading branch.
    let slope = k0 / (k1 * mass).sqrt();
    let wb = WaltonBraun {
        loading: k1,
        unloading: Unloading::ForceDependent { base: k0, slope },
        power: 1.0,
    };
    let model = NormalModel::WaltonBraun(wb);
    let e0 = (k1 / k0).sqrt();
    for v in [1e-4, 1e-3, 3e-3] {
        let e = head_on_restitution(model, Partner::Sphere, v);
        println!("v/v* = {v}: e = {e:.6} vs e0 = {e0:.6}");
        assert!(rel(e, e0) < 0.005, "low speed: e = {e} vs {e0}");
    }
    let mut previous = f64::INFINITY;
    for v in [0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0] {
        let e = head_on_restitution(model, Partner::Sphere, v);
        let theory = wb.restitution(mass, v);
        println!("v/v* = {v}: e = {e:.6} vs closed form {theory:.6}");
        assert!(e < previous, "e must fall with speed: {e} after {previous}");
        assert!(rel(e, theory) < 0.005, "e = {e} vs {theory}");
        previous = e;
    }
}

#[test]
fn loop_energy_is_the_area_between_the_branches() {
    let (k1, k2) = (1e5, 3e5);
    for power in [1.0, 1.5] {
        let model = NormalModel::WaltonBraun(WaltonBraun {
            loading: k1,
            unloading: Unloading::Constant(k2),
            power,
        });
        let a1 = 1e-4;
        // Load to a1, unload part way, reload (along K2, back onto K1 at a1), unload to zero.
        let path = piecewise_linear(&[0.0, a1, 0.8 * a1, a1, 0.0], 2000);
        let curve = drive_normal(&model, &path, 1.0, 0.5 * RADIUS, 1e-3);
        // Work done on the contact over the cycle, by the trapezoid rule.
        let work: f64 = curve
            .windows(2)
            .map(|w| 0.5 * (w[0].force + w[1].force) * (w[1].displacement - w[0].displacement))
            .sum();
        // Area between the branches: ∫₀^a1 K1 α^p − ∫_{α0}^{a1} K2 (α − α0)^p.
        let f1 = k1 * a1.powf(power);
        let delta = (f1 / k2).powf(1.0 / power);
        let area = (f1 * a1 - f1 * delta) / (power + 1.0);
        println!(
            "p = {power}: work {work:.6e}, shoelace {:.6e}, area {area:.6e}",
            dissipated_energy(&curve)
        );
        assert!(rel(work, area) < 0.005, "work {work} vs area {area}");
        assert!(rel(dissipated_energy(&curve), area) < 0.005);
        // The reload rejoined the loading line: the peak force is K1 a1^p again.
        let peak = curve.iter().map(|p| p.force).fold(0.0, f64::max);
        assert!(rel(peak, f1) < 1e-9);
        // On the final unloading, below the residual overlap, the force is zero.
        let last_unload = &curve[3 * 2000..];
        let below = last_unload
            .iter()
            .filter(|p| p.displacement < a1 - delta - 1e-12);
        assert!(below.clone().count() > 100);
        assert!(below.into_iter().all(|p| p.force == 0.0));
    }
}

#[test]
fn power_law_with_m_equal_n_has_no_force_jump() {
    // The force of the first step of contact, relative to the peak, as Δt shrinks: it
    // vanishes with Δt when m = n, and stays finite (D v) when m = 0.
    let mass = 0.5 * DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    for (n, k) in [(1.0, 1e5), (1.5, 1e8)] {
        let first_over_peak = |m: f64, d: f64, steps: f64| {
            let model = NormalModel::PowerLaw(PowerLaw {
                stiffness: k,
                exponent: n,
                damping: d,
                damping_exponent: m,
            });
            let mut c = collider(model, Partner::Sphere);
            c.steps_per_contact = steps;
            let out = c.collide(1.0, 0.0);
            let peak = out.trace.iter().map(|p| p.normal_force).fold(0.0, f64::max);
            out.trace[0].normal_force / peak
        };
        // Damping of similar strength in both forms: D α^m ≈ 0.3 √(K m*) at the peak.
        let a_peak = ((n + 1.0) * mass / (2.0 * k)).powf(1.0 / (n + 1.0));
        let d0 = 0.3 * (k * a_peak.powf(n - 1.0) * mass).sqrt();
        let d_n = d0 / a_peak.powf(n);
        let jump = [
            first_over_peak(0.0, d0, 1000.0),
            first_over_peak(0.0, d0, 8000.0),
        ];
        let smooth = [
            first_over_peak(n, d_n, 1000.0),
            first_over_peak(n, d_n, 8000.0),
        ];
        println!("n = {n}: first-step force / peak at 1000, 8000 steps: m = 0 {jump:.4?}, m = n {smooth:?}");
        assert!(
            jump[1] > 0.1 && jump[1] > 0.9 * jump[0],
            "m = 0 jumps at first contact"
        );
        assert!(smooth[1] < smooth[0] / 7.0, "m = n starts from zero");
    }
}

#[test]
fn power_law_linear_dashpot_restitution_is_speed_independent() {
    let k = 1e5;
    let mass = 0.5 * DENSITY * 4.0 / 3.0 * std::f64::consts::PI * RADIUS.powi(3);
    for zeta in [0.05, 0.2, 0.4] {
        let model = NormalModel::PowerLaw(PowerLaw {
            stiffness: k,
            exponent: 1.0,
            damping: 2.0 * zeta * (k * mass).sqrt(),
            damping_exponent: 0.0,
        });
        let theory = clamped_linear_restitution(zeta);
        for v in SPEEDS {
            let e = head_on_restitution(model, Partner::Sphere, v);
            println!("ζ = {zeta}, v = {v}: e = {e:.6} vs clamped closed form {theory:.6}");
            assert!(rel(e, theory) < 0.005, "e = {e} vs {theory}");
        }
    }
}

#[test]
fn hertz_contact_time_follows_the_minus_one_fifth_law() {
    let model = NormalModel::Hertz(Hertz::elastic(3.7e10));
    let c = collider(model, Partner::Sphere);
    let (m, r) = c.effective();
    for v in SPEEDS {
        let out = c.collide(v, 0.0);
        let theory = 2.943 * (15.0 * m / (16.0 * 3.7e10 * r.sqrt())).powf(0.4) * v.powf(-0.2);
        println!(
            "v = {v}: τ = {:.6e} vs 25.10 {theory:.6e}, e = {:.6}",
            out.contact_time,
            out.restitution()
        );
        assert!(rel(out.contact_time, theory) < 0.005);
        assert!(rel(out.restitution(), 1.0) < 0.005);
    }
}
