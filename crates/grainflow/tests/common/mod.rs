//! Shared set-ups for the soft-engine tests.
#![allow(dead_code)]

use glam::{DVec3, Vec3Swizzles};
use grainflow::contact::normal::linear::{damping_ratio_for_restitution, Damping};
use grainflow::contact::normal::LinearSpringDashpot;
use grainflow::contact::tangential::CoulombSpring;
use grainflow::contact::{ContactLaw, NormalModel, PairTable, TangentialModel};
use grainflow::scenario::{Lattice, LatticeKind};
use grainflow::soft::{SoftEngine, SoftSettings};
use grainflow::{Domain, Particles};
use rand::{Rng, SeedableRng};

/// Density that gives a sphere of diameter 1 unit mass.
pub const UNIT_DENSITY: f64 = 6.0 / std::f64::consts::PI;

/// Linear spring–dashpot with restitution `e` and a Coulomb spring with friction `mu`.
pub fn linear_law(k: f64, e: f64, mu: f64) -> ContactLaw {
    ContactLaw {
        normal: NormalModel::Linear(LinearSpringDashpot {
            stiffness: k,
            damping: Damping::Ratio(damping_ratio_for_restitution(e)),
        }),
        tangential: if mu > 0.0 {
            TangentialModel::CoulombSpring(CoulombSpring {
                stiffness: 2.0 / 7.0 * k,
                damping: 0.0,
                friction: mu,
            })
        } else {
            TangentialModel::None
        },
    }
}

/// `n³` unit spheres on a simple cubic lattice of spacing `a` in a periodic box, with
/// Gaussian velocities of standard deviation `v` and random spins, zero total momentum.
pub fn lattice_gas(n: usize, a: f64, v: f64, seed: u64) -> (Particles, Domain) {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let l = n as f64 * a;
    let domain = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    let mut p = Particles::default();
    // z fastest: the sc points (x fastest) with x and z swapped.
    for x in Lattice::cube(LatticeKind::Sc, n, a).points() {
        let vel = DVec3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ) * v;
        p.push(x.zyx(), vel, 0.5, UNIT_DENSITY, 0);
        *p.omega.last_mut().unwrap() = DVec3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        ) * v;
    }
    let mean = p.momentum() / p.total_mass();
    p.vel.iter_mut().for_each(|u| *u -= mean);
    (p, domain)
}

/// A soft engine with one law for every pair.
pub fn engine(p: Particles, d: Domain, law: ContactLaw, dt: f64, skin: f64) -> SoftEngine {
    SoftEngine::new(p, d, PairTable::uniform(1, law), SoftSettings { dt, skin })
        .expect("a valid test engine")
}

/// Steps until the contact between spheres 0 and 1 (or sphere 0 and wall 0) has ended,
/// returning the contact time, linearly interpolated where the overlap changes sign.
pub fn run_impact(
    engine: &mut SoftEngine,
    overlap: impl Fn(&SoftEngine) -> f64,
    max_steps: usize,
) -> f64 {
    let dt = engine.settings().dt;
    let mut started = None;
    let mut last = overlap(engine);
    for s in 0..max_steps {
        engine.step();
        let now = overlap(engine);
        let t = (s + 1) as f64 * dt;
        if started.is_none() && now > 0.0 {
            started = Some(t - dt * now / (now - last));
        }
        if let Some(t0) = started {
            if now <= 0.0 {
                let t_end = t - dt * (-now) / (last - now);
                return t_end - t0;
            }
        }
        last = now;
    }
    panic!("impact did not end within {max_steps} steps");
}

/// A dense frictional gas of 343 soft spheres (linear spring–dashpot, Coulomb friction)
/// in a periodic box, 3000 steps, with thermo rows, averaged samples, VTK and dump
/// snapshots: the run-driver tests' scenario.
pub const FRICTIONAL_GAS: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 3000
skin = 0.2
seed = 5
[output]
thermo_every = 100
sample_every = 7
snapshot_every = 1000
formats = ["vtk", "dump"]
[domain]
lo = [0.0, 0.0, 0.0]
hi = [7.7, 7.7, 7.7]
periodic = [true, true, true]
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
velocity = { distribution = "gaussian", std = 2.0 }
"#;

/// A 4 × 4 × 5 simple-cubic column (diameter 1, spacing 1.1) falling under g = 100 onto the
/// floor of a box periodic in x and y, settled after its 3000 steps; `{output}` is replaced
/// by the `[output]` keys.
pub const SETTLED_COLUMN: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 3000
skin = 0.2
seed = 3
[output]
{output}
[domain]
lo = [0.0, 0.0, 0.0]
hi = [4.4, 4.4, 7.0]
periodic = [true, true, false]
gravity = [0.0, 0.0, -100.0]
wall_material = "m"
[[materials]]
name = "m"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.3 }
tangential = { model = "coulomb", stiffness = 57142.857, damping = 0.0, friction = 0.5 }
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.1
diameter = 1.0
region = { lo = [0.0, 0.0, 0.0], hi = [4.4, 4.4, 5.5] }
material = "m"
"#;

/// Runs the scenario `text` by `run::execute` into a fresh temporary directory.
pub fn run_into_temp(text: &str) -> tempfile::TempDir {
    let scenario =
        grainflow::scenario::Scenario::parse(text, std::path::Path::new("test.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = grainflow::run::RunOptions {
        out_dir: dir.path().into(),
        resume: false,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    };
    grainflow::run::execute(scenario.build().unwrap(), 1, options).unwrap();
    dir
}

/// The names of the files in `dir`, sorted.
pub fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}
