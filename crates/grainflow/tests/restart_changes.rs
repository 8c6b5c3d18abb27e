//! Restarting with changes: a checkpoint continues bit for bit under a scenario whose
//! physics is unchanged, under an edited one only with `allow_changes` and only for the
//! changes a running state can honour (gravity here, checked against the free flight
//! x(t) = x₀ + v₀ t + g t²/2 of a lone sphere), and never for another system.

use glam::DVec3;
use grainflow::run::{execute, RunOptions, RunState, CHECKPOINT_FILE};
use grainflow::scenario::changes::{compare, physics_fingerprint};
use grainflow::scenario::Scenario;
use grainflow::{Error, Simulation};
use std::path::Path;

/// One sphere in the middle of a box closed in z, flying at (0.1, 0, 0) under `gravity`
/// until `time`; `engine` is "soft" (SI units: glass, 2 mm) or "hard" (dimensionless).
fn scenario(engine: &str, gravity: &str, time: &str, spheres: usize) -> String {
    let (lo, hi, dt, d, laws) = match engine {
        "soft" => (
            "0.0",
            "0.01",
            "timestep = 2e-7",
            "2e-3",
            "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\n\
             normal = { model = \"hertz\", restitution = 0.8 }\ntangential = { model = \"none\" }\n",
        ),
        _ => ("0.0", "10.0", "", "1.0", "[hard]\nrestitution = 0.9\n"),
    };
    let h: f64 = hi.parse().unwrap();
    let sphere = |k: usize| {
        format!(
            "  {{ pos = [{}, {}, {}], vel = [0.1, 0.0, 0.0], diameter = {d} }},\n",
            0.5 * h,
            (0.2 + 0.3 * k as f64) * h,
            0.5 * h
        )
    };
    let spheres: String = (0..spheres).map(sphere).collect();
    format!(
        "[run]\nengine = \"{engine}\"\n{dt}\ntime = {time}\n\n\
         [output]\nthermo_interval = {thermo}\n\n\
         [domain]\nlo = [{lo}, {lo}, {lo}]\nhi = [{hi}, {hi}, {hi}]\n\
         periodic = [true, true, false]\ngravity = {gravity}\nwall_material = \"glass\"\n\n\
         [[materials]]\nname = \"glass\"\ndensity = 2500.0\nyoungs_modulus = 6.3e10\n\
         poisson_ratio = 0.23\n\n{laws}\n\
         [[particles]]\nkind = \"list\"\nmaterial = \"glass\"\nspheres = [\n{spheres}]\n",
        thermo = if engine == "soft" { "1e-4" } else { "0.25" },
    )
}

fn parse(text: &str) -> Scenario {
    Scenario::parse(text, "restart.toml".as_ref()).unwrap()
}

fn run(text: &str, dir: &Path, resume: bool, allow_changes: bool) -> grainflow::Result<()> {
    let scenario = parse(text);
    let fingerprint = physics_fingerprint(&scenario);
    execute(
        scenario.build()?,
        fingerprint,
        RunOptions {
            out_dir: dir.into(),
            resume,
            allow_changes,
            interrupt: None,
            on_progress: None,
            comm: None,
            scenario_text: None,
        },
    )
    .map(|_| ())
}

fn state(dir: &Path, text: &str) -> RunState {
    let fingerprint = physics_fingerprint(&parse(text));
    grainflow::io::checkpoint::load(&dir.join(CHECKPOINT_FILE), fingerprint).unwrap()
}

#[test]
fn comments_outputs_and_the_end_time_keep_the_fingerprint_physics_does_not() {
    let text = scenario("soft", "[0.0, 0.0, 0.0]", "1e-3", 1);
    let edited = format!(
        "# a comment\n{}",
        text.replace("time = 1e-3", "time = 2e-3  # longer")
    )
    .replace(
        "[output]\n",
        "[output]\nsnapshot_every = 100\nformats = [\"dump\"]\n",
    );
    assert_eq!(
        physics_fingerprint(&parse(&text)),
        physics_fingerprint(&parse(&edited))
    );
    assert!(compare(&parse(&text), &parse(&edited)).is_empty());
    let tilted = text.replace("gravity = [0.0, 0.0, 0.0]", "gravity = [3.0, 0.0, -9.0]");
    assert_ne!(
        physics_fingerprint(&parse(&text)),
        physics_fingerprint(&parse(&tilted))
    );
    let changes = compare(&parse(&text), &parse(&tilted));
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(
        changes[0].to_string(),
        "domain.gravity: [0.0,0.0,0.0] → [3.0,0.0,-9.0]"
    );
    assert!(changes[0].honoured);
    let more = scenario("soft", "[0.0, 0.0, 0.0]", "1e-3", 2);
    let changes = compare(&parse(&text), &parse(&more));
    assert!(
        changes
            .iter()
            .any(|c| c.path == "particles[0].spheres" && !c.honoured),
        "{changes:?}"
    );
}

/// Fill → tilt: a run continued with new gravity accelerates its free sphere at the new g.
fn gravity_change_is_honoured_only_when_allowed(engine: &str, t1: f64) {
    let dir = tempfile::tempdir().unwrap();
    let before = scenario(engine, "[0.0, 0.0, 0.0]", &t1.to_string(), 1);
    run(&before, dir.path(), false, false).unwrap();
    let start = state(dir.path(), &before);
    let (x0, v0) = (
        start.simulation.particles().pos[0],
        start.simulation.particles().vel[0],
    );
    assert_eq!(v0, DVec3::new(0.1, 0.0, 0.0), "no force before the change");
    let g = DVec3::new(3.0, 0.0, -9.0);
    let after = scenario(engine, "[3.0, 0.0, -9.0]", &(2.0 * t1).to_string(), 1);
    let refused = run(&after, dir.path(), true, false).unwrap_err();
    assert!(
        matches!(refused, Error::Checkpoint { .. }),
        "without allow_changes: {refused}"
    );
    run(&after, dir.path(), true, true).unwrap();
    let end = state(dir.path(), &after);
    let sim = &end.simulation;
    assert_eq!(sim.domain().gravity, g);
    let t = sim.time() - t1;
    assert!(
        (t - t1).abs() < 1e-9 * t1,
        "ran to the new end: {}",
        sim.time()
    );
    let (x, v) = (sim.particles().pos[0], sim.particles().vel[0]);
    let (v_exact, x_exact) = (v0 + g * t, x0 + v0 * t + 0.5 * g * t * t);
    let scale = (g * t).length();
    assert!(
        (v - v_exact).length() < 1e-9 * scale,
        "{engine}: v = {v}, v₀ + g t = {v_exact}"
    );
    assert!(
        (x - x_exact).length() < 1e-9 * scale * t,
        "{engine}: x = {x}, x₀ + v₀ t + g t²/2 = {x_exact}"
    );
    // The thermo rows of both parts are kept, the new ones on the same grid.
    let rows = &sim.thermo().rows;
    assert!(rows.len() >= 8, "{} rows", rows.len());
}

#[test]
fn soft_engine_continues_under_new_gravity_with_its_acceleration() {
    gravity_change_is_honoured_only_when_allowed("soft", 1e-3);
}

#[test]
fn hard_engine_continues_under_new_gravity_with_its_acceleration() {
    gravity_change_is_honoured_only_when_allowed("hard", 1.0);
}

#[test]
fn another_sphere_count_is_refused_naming_the_key() {
    let one = parse(&scenario("soft", "[0.0, 0.0, 0.0]", "1e-4", 1));
    let two = parse(&scenario("soft", "[0.0, 0.0, 0.0]", "1e-4", 2));
    let mut sim = Simulation::new(one.build().unwrap()).unwrap();
    sim.run();
    let before = sim.to_bytes().unwrap();
    let err = sim.apply_changes(&two.build().unwrap()).unwrap_err();
    let Error::Invalid { invalid, .. } = &err else {
        panic!("{err}");
    };
    assert_eq!(invalid.key, "particles", "{err}");
    assert_eq!(invalid.value, "1 → 2", "{err}");
    assert_eq!(sim.to_bytes().unwrap(), before, "a refusal changes nothing");
    let hard = parse(&scenario("hard", "[0.0, 0.0, 0.0]", "1.0", 1));
    let err = sim.apply_changes(&hard.build().unwrap()).unwrap_err();
    assert!(err.to_string().contains("domain.hi"), "{err}");
}
