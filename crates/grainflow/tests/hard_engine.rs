//! Event engine: no missed or double collisions (no overlaps), conservation laws, parabolic
//! flight against a closed form, Lees–Edwards shear, the collapse guard, checkpoints.

use glam::DVec3;
use grainflow::hard::bench::simple_cubic;
use grainflow::hard::config::{CollapseKind, HardConfig};
use grainflow::hard::HardEngine;
use grainflow::scenario::{Lattice, LatticeKind};
use grainflow::simulation::Schedule;
use grainflow::{Domain, Engine, Particles, Simulation};

/// Overlap tolerance (fraction of the contact distance): round-off only.
const OVERLAP_TOL: f64 = 1e-9;

fn elastic() -> HardConfig {
    HardConfig {
        collapse: CollapseKind::None,
        ..HardConfig::smooth(1.0)
    }
}

fn hard(e: &Simulation) -> &HardEngine {
    e.hard().expect("an event-engine simulation")
}

/// Advances in steps of `dt` until `collisions` pair collisions, checking every step that
/// no pair overlaps; returns the largest overlap seen.
fn run_checking_overlaps(e: &mut Simulation, collisions: u64, dt: f64) -> f64 {
    let mut worst: f64 = 0.0;
    while hard(e).counters().collisions < collisions {
        let t = e.time() + dt;
        e.advance_to(t);
        worst = worst.max(hard(e).max_overlap());
        assert!(worst < OVERLAP_TOL, "overlap {worst} at t = {t}");
    }
    worst
}

/// Dense elastic gas (ν = 0.45, 512 spheres), 1.5·10⁶ collisions with an overlap check
/// every 0.01 time units (about 0.1 collisions per sphere): energy conserved to 1e-10,
/// momentum to round-off, never an overlap. (The 10⁷-collision check does not fit
/// the CI budget; it was run once by hand, see examples/hard/README.md.)
#[test]
fn dense_elastic_gas_never_overlaps_and_conserves() {
    let (p, d) = simple_cubic(8, 0.45, 1.0, 0.0, 7);
    let e0 = p.kinetic_energy();
    let p0 = p.momentum();
    let engine = HardEngine::new(p, d, elastic()).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(0.1));
    run_checking_overlaps(&mut e, 1_500_000, 0.01);
    let ek = e.particles().kinetic_energy();
    assert!((ek - e0).abs() < 1e-10 * e0, "energy {e0} -> {ek}");
    assert!((e.particles().momentum() - p0).length() < 1e-9);
    // Spheres stay inside the periodic box.
    let dom = e.domain().clone();
    for x in &e.particles().pos {
        assert!(
            x.cmpge(dom.lo).all() && x.cmplt(dom.hi).all(),
            "{x} outside"
        );
    }
}

/// Rough inelastic spheres (Walton e = 0.8, μ = 0.5, β0 = 0.3) at ν = 0.4 in Lees–Edwards
/// shear (γ̇ = 1): no overlaps, P_y and P_z conserved, the peculiar x momentum Σ m (v_x −
/// γ̇ (y − y_c)) conserved (docs/conventions.md §2), the shear stress −P_xy positive, and
/// the cells' tilt flipped once per unit strain.
#[test]
fn sheared_walton_spheres_never_overlap_and_keep_peculiar_momentum() {
    let (p, d) = simple_cubic(6, 0.4, 0.5f64.sqrt(), 1.0, 3);
    let cfg = HardConfig {
        sample_interval: 0.5,
        ..HardConfig::walton(0.8, 0.5, 0.3)
    };
    let engine = HardEngine::new(p, d, cfg).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(0.5));
    let peculiar = |e: &Simulation| -> DVec3 {
        let p = e.particles();
        (0..p.len())
            .map(|i| p.mass[i] * (p.vel[i] - e.domain().streaming_velocity(p.pos[i])))
            .sum()
    };
    let c0 = peculiar(&e);
    run_checking_overlaps(&mut e, 400_000, 0.02);
    let c1 = peculiar(&e);
    assert!((c1 - c0).length() < 1e-9, "peculiar momentum {c0} -> {c1}");
    assert!(e.time() > 20.0, "strain {}", e.time());
    let a = e.averages_since(5.0);
    let shear = -a.pressure[0][1].mean;
    assert!(
        shear > 4.0 * a.pressure[0][1].stderr,
        "shear stress {shear} ± {}",
        a.pressure[0][1].stderr
    );
    // The tilted cells flip once per unit strain (γ̇ = 1) or a little more often (after a
    // flip the tilt restarts up to one column over L_y inside its bound, and the grid has at
    // least 3 rows), refiling every sphere, with no overlap above.
    let (flips, strain) = (hard(&e).counters().flips as f64, e.time());
    assert!(
        strain - 1.0 <= flips && flips <= 1.5 * strain + 1.0,
        "{flips} flips over strain {strain}"
    );
}

/// One smooth elastic sphere dropped from rest onto a floor under gravity bounces with the
/// period 2√(2h/g) forever; with e < 1 the n-th apex is e^(2n) h. Checks the parabolic
/// flight and the wall-time solver against the closed form.
#[test]
fn bouncing_ball_matches_closed_form() {
    for e in [1.0, 0.8] {
        let h = 2.0; // height of the centre above its resting height
        let g = 9.81;
        let r = 0.5;
        let mut d = Domain::new(
            DVec3::ZERO,
            DVec3::new(10.0, 10.0, 10.0),
            [true, true, false],
            0,
        );
        d.gravity = DVec3::new(0.0, 0.0, -g);
        let mut p = Particles::default();
        p.push(DVec3::new(5.0, 5.0, r + h), DVec3::ZERO, r, 1.0, 0);
        let cfg = HardConfig {
            collapse: if e == 1.0 {
                CollapseKind::None
            } else {
                CollapseKind::Tc
            },
            collapse_time: 1e-6,
            ..HardConfig::smooth(e)
        };
        let mut eng = HardEngine::new(p, d, cfg).unwrap();
        let t_fall = (2.0 * h / g).sqrt();
        let mut t_hit = t_fall; // time of the n-th impact
        let mut v_up = g * t_fall;
        for n in 1..=4 {
            v_up *= e;
            let t_apex = t_hit + v_up / g;
            eng.advance_to(t_apex);
            let z = eng.particles().pos[0].z - r;
            let expect = h * e.powi(2 * n);
            assert!(
                (z - expect).abs() < 1e-9 * h,
                "e={e} n={n}: {z} vs {expect}"
            );
            assert!(eng.particles().vel[0].z.abs() < 1e-8);
            t_hit = t_apex + v_up / g;
        }
        assert_eq!(eng.counters().wall_collisions, 4);
    }
}

/// Walton spheres under gravity between floor and lid: nothing leaves the box, no overlaps,
/// and energy (kinetic + potential) never rises.
#[test]
fn gravity_with_walls_stays_inside() {
    let (mut p, _) = simple_cubic(5, 0.2, 1.0, 0.0, 5);
    let l = (std::f64::consts::PI / (6.0 * 0.2)).cbrt() * 5.0;
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true, true, false], 0);
    d.gravity = DVec3::new(0.0, 0.0, -1.0);
    for w in &mut p.omega {
        *w = DVec3::new(0.3, -0.2, 0.5);
    }
    let energy = |p: &Particles| -> f64 {
        p.kinetic_energy()
            + p.rotational_energy()
            + (0..p.len()).map(|i| p.mass[i] * p.pos[i].z).sum::<f64>()
    };
    let mut e0 = energy(&p);
    let mut eng = HardEngine::new(p, d, HardConfig::walton(0.9, 0.3, 0.2)).unwrap();
    for k in 1..=200 {
        eng.advance_to(0.05 * k as f64);
        assert!(eng.max_overlap() < OVERLAP_TOL);
        let p = eng.particles();
        for (x, r) in p.pos.iter().zip(&p.radius) {
            assert!(x.z - r > -1e-9 && x.z + r < l + 1e-9, "z = {}", x.z);
        }
        let e1 = energy(p);
        assert!(e1 <= e0 * (1.0 + 1e-12), "energy rose {e0} -> {e1}");
        e0 = e1;
    }
    assert!(eng.counters().wall_collisions > 50);
}

/// Inelastic collapse: a ball with e = 0.5 on a floor would bounce infinitely often before
/// t = √(2h/g)(1 + 2e/(1 − e)); the TC guard makes bounces shorter than t_c elastic, so the
/// run ends, the guard is reported, and the collision-rate alarm fires.
#[test]
fn collapse_guard_ends_zeno_bouncing_with_an_alarm() {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(4.0), [true, true, false], 0);
    d.gravity = DVec3::new(0.0, 0.0, -1.0);
    let mut p = Particles::default();
    p.push(DVec3::new(2.0, 2.0, 1.5), DVec3::ZERO, 0.5, 1.0, 0);
    let cfg = HardConfig {
        collapse_time: 1e-3,
        sample_interval: 0.5,
        ..HardConfig::smooth(0.5)
    };
    // The alarm is raised when a measurement closes an interval: sample every 0.5.
    let engine = HardEngine::new(p, d, cfg).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(0.5));
    e.advance_to(10.0);
    let c = hard(&e).counters();
    // Past the Zeno time 4.24 the ball bounces elastically every ≤ t_c, i.e. ~10³ per unit time.
    assert!(c.guarded > 1000, "{c:?}");
    assert!(c.wall_collisions < 20_000, "{c:?}");
    assert!(c.collapse_alarms >= 1, "{c:?}");
    let z = e.particles().pos[0].z;
    assert!((0.5 - 1e-9..0.5 + 1e-3).contains(&z), "z = {z}");
}

/// Smooth spheres with e = 0.01 in shear (the Fig. 25-10 material) at ν = 0.3 run to strain
/// 5 with the TC guard and finish; in the clusters that form, about a quarter of the
/// collisions come within t_c of a partner's previous one and are made elastic.
#[test]
fn very_inelastic_shear_finishes() {
    let (p, d) = simple_cubic(6, 0.3, 0.5f64.sqrt(), 1.0, 11);
    let cfg = HardConfig {
        collapse_time: 1e-5,
        ..HardConfig::smooth(0.01)
    };
    let mut e = HardEngine::new(p, d, cfg).unwrap();
    for k in 1..=50 {
        e.advance_to(0.1 * k as f64);
        assert!(e.max_overlap() < OVERLAP_TOL);
    }
    let c = *e.counters();
    assert!(c.collisions > 3000, "{c:?}");
    assert!((c.guarded as f64) < 0.5 * c.collisions as f64, "{c:?}");
}

/// A checkpoint (postcard) taken mid-run resumes bit for bit: the resumed engine equals the
/// straight run in every field (positions, velocities, calendar, accumulators).
#[test]
fn checkpoint_resume_is_bit_identical() {
    let (p, d) = simple_cubic(5, 0.35, 1.0, 1.0, 9);
    let cfg = HardConfig {
        sample_interval: 0.25,
        ..HardConfig::walton(0.8, 0.5, 0.3)
    };
    let mut straight = HardEngine::new(p, d, cfg).unwrap();
    straight.advance_to(1.3);
    let bytes = postcard::to_stdvec(&straight).unwrap();
    let mut resumed: HardEngine = postcard::from_bytes(&bytes).unwrap();
    straight.advance_to(4.0);
    resumed.advance_to(4.0);
    assert!(straight.counters().collisions > 1000);
    assert!(
        straight == resumed,
        "resumed run differs from the straight run"
    );
    assert_eq!(straight.particles().pos, resumed.particles().pos);
}

/// No collision, no collisional stress: two spheres flying apart in a periodic box never
/// meet within the run, so every sample's collisional tensor must be exactly zero, and the
/// kinetic one Σ m c ⊗ c / V. (The interval accumulator once started from glam's
/// `DMat3::default()`, the identity, adding I/(V Δt) to every sample's diagonal.)
#[test]
fn collisional_pressure_is_zero_without_collisions() {
    let d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    let mut p = Particles::default();
    p.push(
        DVec3::new(2.0, 2.0, 2.0),
        DVec3::new(0.1, 0.0, 0.0),
        0.5,
        1.0,
        0,
    );
    p.push(
        DVec3::new(2.0, 7.0, 7.0),
        DVec3::new(-0.1, 0.0, 0.0),
        0.5,
        1.0,
        0,
    );
    let cfg = HardConfig {
        sample_interval: 0.05,
        ..elastic()
    };
    let engine = HardEngine::new(p, d, cfg).unwrap();
    let mut e = Simulation::from_engine(engine, Schedule::sampled_every(0.05));
    e.advance_to(1.0);
    assert_eq!(e.hard().unwrap().counters().collisions, 0);
    assert!(e.samples().len() >= 19);
    let m = std::f64::consts::PI / 6.0;
    let kinetic_xx = 2.0 * m * 0.01 / 1000.0;
    for s in e.samples() {
        assert_eq!(s.pressure.contact, glam::DMat3::ZERO, "at t = {}", s.time);
        assert!((s.pressure.kinetic.x_axis.x - kinetic_xx).abs() < 1e-12 * kinetic_xx);
        assert_eq!(s.pressure.kinetic.y_axis.y, 0.0);
    }
}

/// A sheared box takes gravity along the flow and the vorticity axes, not along the
/// gradient axis y (the tilted cells' flow coordinate would move as a cubic), at the start
/// and when gravity is changed later; a refused change keeps the engine as it was.
#[test]
fn sheared_box_refuses_gravity_along_the_gradient() {
    let (p, mut d) = simple_cubic(4, 0.1, 1.0, 1.0, 2);
    d.gravity = DVec3::new(0.0, -1.0, 0.0);
    let err = HardEngine::new(p.clone(), d.clone(), elastic()).unwrap_err();
    assert_eq!(err.key, "domain.gravity");
    d.gravity = DVec3::new(0.3, 0.0, -0.2);
    let mut e = HardEngine::new(p, d, elastic()).unwrap();
    e.advance_to(1.0);
    let err = e.set_gravity(DVec3::new(0.0, 2.0, 0.0)).unwrap_err();
    assert_eq!(err.key, "domain.gravity");
    assert_eq!(e.domain().gravity, DVec3::new(0.3, 0.0, -0.2));
    e.advance_to(2.0);
    assert!(e.time() == 2.0 && e.counters().collisions > 0);
}

/// Constructor refusals: overlapping start, a box too small for the cell grid.
#[test]
fn refuses_bad_starts() {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(5.0), [true; 3], 0);
    let mut p = Particles::default();
    p.push(DVec3::splat(1.0), DVec3::ZERO, 0.5, 1.0, 0);
    p.push(DVec3::new(1.5, 1.0, 1.0), DVec3::ZERO, 0.5, 1.0, 0);
    let err = HardEngine::new(p.clone(), d.clone(), elastic()).unwrap_err();
    assert_eq!(err.key, "particles");
    let err = HardEngine::new(Particles::default(), d.clone(), elastic()).unwrap_err();
    assert_eq!(err.key, "particles");
    d.hi = DVec3::splat(2.5);
    let err = HardEngine::new(p, d, elastic()).unwrap_err();
    assert_eq!(err.key, "domain.lengths");
}

/// A dilute gas in a huge box gets wider cells (at most ~16 per sphere) instead of an
/// enormous grid, and still runs without overlaps and conserving energy.
#[test]
fn huge_box_caps_the_cell_grid() {
    let (mut p, _) = simple_cubic(4, 0.3, 1.0, 0.0, 2);
    let d = Domain::new(DVec3::ZERO, DVec3::splat(1000.0), [true; 3], 0);
    for x in &mut p.pos {
        *x *= 100.0;
    }
    let e0 = p.kinetic_energy();
    let mut e = HardEngine::new(p, d, elastic()).unwrap();
    e.advance_to(2000.0);
    assert!(e.counters().cell_crossings > 0);
    assert!(e.max_overlap() < OVERLAP_TOL);
    assert!((e.particles().kinetic_energy() - e0).abs() < 1e-12 * e0);
}

/// The collapse trap of docs/conventions.md §6: 108 frictional spheres (e = 0.8, μ = 0.5, β0 = 0.3)
/// started on an fcc lattice at ν = 0.5 in Lees–Edwards shear can lock into an endless
/// sequence of collisions at one instant. With the TC guard (t_c = 10⁻⁵/γ̇) the run reaches
/// strain 3 with no overlap; the guard fires in the first 0.5 of strain (about 500 of
/// 7,000 collisions there) and touches under 0.5% of the collisions after it.
#[test]
fn fcc_trap_under_shear_reaches_strain_3() {
    let nu: f64 = 0.5;
    let cells = 3;
    let n = 4 * cells * cells * cells;
    let l = (n as f64 * std::f64::consts::PI / 6.0 / nu).cbrt();
    let a = l / cells as f64;
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    d.lees_edwards = Some(grainflow::domain::LeesEdwards {
        shear_rate: 1.0,
        offset: 0.0,
    });
    let mut p = Particles::default();
    let mut k = 0u32;
    for pos in Lattice::cube(LatticeKind::Fcc, cells, a).points() {
        // Small deterministic thermal part on top of the shear profile.
        k = k.wrapping_mul(1_103_515_245).wrapping_add(12_345);
        let c = DVec3::new(
            (k % 1000) as f64 / 1000.0 - 0.5,
            ((k / 1000) % 1000) as f64 / 1000.0 - 0.5,
            ((k / 1_000_000) % 1000) as f64 / 1000.0 - 0.5,
        );
        p.push(
            pos,
            c + d.streaming_velocity(pos),
            0.5,
            6.0 / std::f64::consts::PI,
            0,
        );
    }
    let drift = p.momentum() / p.total_mass();
    for v in &mut p.vel {
        *v -= drift;
    }
    let mut e = HardEngine::new(p, d, HardConfig::walton(0.8, 0.5, 0.3)).unwrap();
    let mut early = None;
    for k in 1..=60 {
        e.advance_to(0.05 * k as f64);
        assert!(e.max_overlap() < OVERLAP_TOL);
        if k == 10 {
            early = Some(*e.counters());
        }
    }
    let (c0, c) = (early.unwrap(), *e.counters());
    // The lock happens early: the guard fires within the first 0.5 of strain ...
    assert!(c0.guarded > 0, "{c0:?}");
    // ... and afterwards touches under 0.5% of the collisions.
    let later = (c.guarded - c0.guarded) as f64 / (c.collisions - c0.collisions) as f64;
    assert!(c.collisions - c0.collisions > 5000, "{c:?}");
    assert!(later < 0.005, "guarded fraction after strain 0.5: {later}");
}

/// The low-speed guard on the same Zeno ball: once the impact speed falls below v_min the
/// bounces are elastic, so the ball keeps bouncing with an apex of at most v_min²/(2g)
/// and the collision count stays finite.
#[test]
fn low_speed_guard_keeps_a_small_elastic_bounce() {
    let mut d = Domain::new(DVec3::ZERO, DVec3::splat(4.0), [true, true, false], 0);
    d.gravity = DVec3::new(0.0, 0.0, -1.0);
    let mut p = Particles::default();
    p.push(DVec3::new(2.0, 2.0, 1.5), DVec3::ZERO, 0.5, 1.0, 0);
    let v_min = 0.05;
    let cfg = HardConfig {
        collapse: CollapseKind::LowSpeed,
        collapse_speed: v_min,
        ..HardConfig::smooth(0.5)
    };
    let mut e = HardEngine::new(p, d, cfg).unwrap();
    let mut apex: f64 = 0.0;
    for k in 1..=200 {
        e.advance_to(5.0 + 0.025 * k as f64);
        apex = apex.max(e.particles().pos[0].z - 0.5);
    }
    let c = e.counters();
    assert!(c.guarded > 10 && c.wall_collisions < 1000, "{c:?}");
    // The last inelastic bounce leaves at e × (speed ≥ v_min), after which speed < v_min.
    assert!(apex <= v_min * v_min / 2.0 * (1.0 + 1e-9), "apex {apex}");
    assert!(apex > 0.0);
}
