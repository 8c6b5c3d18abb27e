//! Regression tests of issue 10 (no panic, no hang, no silent NaN): each reproducer as
//! found, with a wall-clock guard where the old code hung and an allocation counter where
//! it allocated without bound.

use grainflow::run::{execute, RunOptions};
use grainflow::scenario::Scenario;
use grainflow::{Error, Simulation};
use std::path::Path;
use std::sync::mpsc;
use std::time::Duration;

#[path = "common/alloc.rs"]
mod alloc;

#[global_allocator]
static ALLOCATOR: alloc::Counting = alloc::Counting;

const HEAD_ON: &str = include_str!("../../../examples/head-on.toml");
const HARD_SHEAR: &str = include_str!("../../../examples/studies/hard-shear-108.toml");

fn replace_line(text: &str, start: &str, with: &str) -> String {
    let mut found = false;
    let out: Vec<String> = text
        .lines()
        .map(|l| {
            if !found && l.trim_start().starts_with(start) {
                found = true;
                with.to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "no line starting with {start}");
    out.join("\n") + "\n"
}

/// The scenario's error, as text (parse or build).
fn refusal(text: &str) -> String {
    let path = Path::new("case.toml");
    match Scenario::parse(text, path).and_then(|s| s.build()) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

/// Runs `f` on a thread and fails if it takes longer than `secs` (the old code hung).
fn within<T: Send + 'static>(secs: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    rx.recv_timeout(Duration::from_secs(secs))
        .expect("did not finish in time (hang)")
}

#[test]
fn hard_shear_from_a_lattice_at_rest_stops_with_a_stall_error() {
    let text = HARD_SHEAR
        .lines()
        .filter(|l| !l.starts_with("velocity = "))
        .collect::<Vec<_>>()
        .join("\n");
    let text = replace_line(&text, "time = ", "time = 0.5");
    let failure = within(120, move || {
        let built = Scenario::parse(&text, "s.toml".as_ref())
            .unwrap()
            .build()
            .unwrap();
        let mut sim = Simulation::new(built).unwrap();
        sim.run();
        (sim.failure(), sim.time())
    });
    let (message, t) = (failure.0.expect("a stall is reported"), failure.1);
    assert!(message.contains("stalled"), "{message}");
    assert!(t > 0.2 && t < 0.3, "stalled at {t}");
}

#[test]
fn a_run_shorter_than_a_step_is_refused() {
    let e = refusal(&replace_line(HEAD_ON, "time = ", "time = 0.9e-7"));
    assert!(
        e.contains("`run.time`") && e.contains("one time step"),
        "{e}"
    );
}

#[test]
fn output_intervals_that_would_spin_are_refused() {
    for key in ["thermo", "snapshot", "checkpoint"] {
        let text = replace_line(HEAD_ON, "thermo_every", &format!("{key}_interval = 1e-300"));
        let text = if key == "snapshot" {
            text.replace("snapshot_every = 1000", "")
        } else {
            text
        };
        let e = refusal(&text);
        assert!(e.contains(&format!("`output.{key}_interval`")), "{e}");
    }
    // Longer than a step but too many outputs over a long run.
    let text = replace_line(HEAD_ON, "time = ", "time = 1e6");
    let e = refusal(&replace_line(
        &text,
        "thermo_every",
        "thermo_interval = 1e-6",
    ));
    assert!(e.contains("outputs over the run"), "{e}");
}

#[test]
fn lattices_and_counts_too_large_are_refused_before_allocating() {
    let lattice = r#"
[run]
engine = "hard"
time = 1.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [HI, HI, HI]
periodic = [true, true, true]
[[materials]]
name = "g"
density = 1.0
[[particles]]
kind = "lattice"
lattice = "fcc"
solid_fraction = 0.5
diameter = D
material = "g"
"#;
    for (hi, d) in [("1e308", "1.0"), ("9.2e18", "1.0"), ("10.0", "1e-300")] {
        let e = refusal(&lattice.replace("HI", hi).replace("D", d));
        assert!(
            e.contains("particles[0].solid_fraction") && e.contains("lattice points"),
            "{e}"
        );
    }
    let random = lattice.replace("HI", "10.0").replace(
        "kind = \"lattice\"\nlattice = \"fcc\"\nsolid_fraction = 0.5\ndiameter = D",
        "kind = \"random\"\ncount = 1000000000000\ndiameter = 1.0",
    );
    let e = refusal(&random);
    assert!(
        e.contains("particles[0].count") && e.contains("spheres"),
        "{e}"
    );
}

#[test]
fn soft_memory_follows_the_sphere_count_not_the_box_volume() {
    // Two spheres in a 0.3 m box took 0.82 GB (1 m: 24 GB): a neighbour-cell list per cell.
    let text = replace_line(HEAD_ON, "hi = ", "hi = [0.3, 0.3, 0.3]");
    let built = Scenario::parse(&text, "h.toml".as_ref())
        .unwrap()
        .build()
        .unwrap();
    let before = alloc::reset_peak();
    let mut sim = Simulation::new(built).unwrap();
    sim.advance_steps(20);
    let peak = alloc::peak_since(before);
    assert!(peak < 64 << 20, "peak {} MB for two spheres", peak >> 20);
}

#[test]
fn non_finite_numbers_and_extra_vector_elements_are_refused() {
    let e = refusal(&HEAD_ON.replace("density = 2500.0", "density = nan"));
    assert!(
        e.contains("materials[0].density") && e.contains("finite"),
        "{e}"
    );
    let e = refusal(&replace_line(
        HEAD_ON,
        "lo = ",
        "lo = [0, 0, 0, \"junk\", true]",
    ));
    assert!(e.contains("domain.lo") && e.contains("5 elements"), "{e}");
}

#[test]
fn messages_name_the_key_and_stay_short() {
    let e = refusal(&replace_line(
        HEAD_ON,
        "seed = ",
        "seed = 99999999999999999999",
    ));
    assert!(e.contains("`run.seed`"), "{e}");
    let cut = &HEAD_ON[..HEAD_ON.rfind("material = \"glass\"").unwrap()];
    let e = refusal(&format!("{cut}material =\n"));
    assert!(
        e.contains("particles[0].material") && !e.trim_end().ends_with(':'),
        "{e}"
    );
    let e = refusal(&HEAD_ON.replace("vel = [0.5, 0.0, 0.0]", "vel = [1e200, 0.0, 0.0]"));
    assert!(
        e.contains("particles") && !e.contains("run.timestep"),
        "{e}"
    );
    let e = refusal(&replace_line(HEAD_ON, "timestep = ", "timestep = 1e308"));
    assert!(e.len() < 300, "{e}");
}

#[test]
fn hard_collapse_guard_cannot_be_switched_off_for_inelastic_spheres() {
    let e = refusal(&HARD_SHEAR.replace("collapse_time = 1e-5", "collapse_time = 0.0"));
    assert!(e.contains("hard.collapse_time"), "{e}");
}

fn run_dir(text: &str, dir: &Path, resume: bool, fingerprint: u64) -> grainflow::Result<()> {
    let built = Scenario::parse(text, "r.toml".as_ref())?.build()?;
    execute(
        built,
        fingerprint,
        RunOptions {
            out_dir: dir.to_path_buf(),
            resume,
            allow_changes: false,
            interrupt: None,
            on_progress: None,
            comm: None,
            scenario_text: None,
        },
    )
    .map(|_| ())
}

#[test]
fn resuming_a_finished_run_keeps_its_summary() {
    let dir = tempfile::tempdir().unwrap();
    let text = replace_line(HEAD_ON, "time = ", "time = 2.2e-3");
    run_dir(&text, dir.path(), false, 1).unwrap();
    let before = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    run_dir(&text, dir.path(), true, 1).unwrap();
    let after = std::fs::read_to_string(dir.path().join("summary.json")).unwrap();
    assert_eq!(before, after);
}

#[test]
fn a_checkpoint_of_another_sphere_count_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = replace_line(HEAD_ON, "time = ", "time = 1e-4");
    run_dir(&text, dir.path(), false, 7).unwrap();
    // Same fingerprint (as a hand-edited file with a valid checksum would have), one
    // sphere fewer.
    let fewer = text.replace(
        "  { pos = [0.007, 0.005, 0.005], vel = [-0.5, 0.0, 0.0], diameter = 2e-3 },\n",
        "",
    );
    assert_ne!(fewer, text);
    match run_dir(&fewer, dir.path(), true, 7) {
        Err(Error::Checkpoint { message, .. }) => assert!(message.contains("spheres"), "{message}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn hard_engine_dumps_do_not_overwrite_each_other() {
    let dir = tempfile::tempdir().unwrap();
    let text = HARD_SHEAR.replace("time = 40.0", "time = 0.05");
    let text = text.replace(
        "thermo_interval = 1.0",
        "thermo_interval = 0.01\nsnapshot_interval = 0.01",
    );
    run_dir(&text, dir.path(), false, 1).unwrap();
    let count = |ext: &str| {
        std::fs::read_dir(dir.path())
            .unwrap()
            .filter(|e| {
                let name = e.as_ref().unwrap().file_name().into_string().unwrap();
                // (A sheared run also writes its moving cell outline, box.*.vtu.)
                name.ends_with(ext) && !name.starts_with("box")
            })
            .count()
    };
    assert_eq!(count(".vtu"), 6);
    assert_eq!(count(".lammpstrj"), 6);
}

#[test]
fn a_state_that_becomes_non_finite_stops_the_run() {
    // A dense lattice with a step a thousand times too long (forced): overlaps explode.
    let text = r#"
[run]
engine = "soft"
timestep = 1e-1
force_timestep = true
steps = 400
[output]
thermo_every = 10
checkpoint_every = 10
[domain]
lo = [0.0, 0.0, 0.0]
hi = [5.0, 5.0, 5.0]
periodic = [true, true, true]
[[materials]]
name = "g"
density = 1.909859317102744
youngs_modulus = 1e7
poisson_ratio = 0.3
[[interactions]]
materials = ["g", "g"]
normal = { model = "hertz", restitution = 0.5 }
tangential = { model = "none" }
[[particles]]
kind = "lattice"
lattice = "sc"
solid_fraction = 0.5
diameter = 1.0
material = "g"
velocity = { distribution = "gaussian", std = 100.0, zero_momentum = true }
"#;
    let dir = tempfile::tempdir().unwrap();
    match run_dir(text, dir.path(), false, 1) {
        Err(Error::Stopped { message, .. }) => {
            assert!(
                message.contains("non-finite") && message.contains("sphere"),
                "{message}"
            )
        }
        other => panic!("{other:?}"),
    }
    let thermo = std::fs::read_to_string(dir.path().join("thermo.csv")).unwrap_or_default();
    assert!(
        !thermo.contains("NaN") && !thermo.contains("inf"),
        "{thermo}"
    );
}

/// Two hard spheres moving in opposite directions on parallel lines two diameters apart,
/// in a periodic box without gravity: they cross cells forever and never collide.
const NEVER_COLLIDE: &str = r#"
[run]
engine = "hard"
time = 5.0
seed = 1

[output]
thermo_interval = 1.0

[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 6.0]
periodic = [true, true, true]

[[materials]]
name = "g"
density = 1.909859317102744

[[particles]]
kind = "list"
material = "g"
spheres = [
  { pos = [1.0, 1.0, 1.0], vel = [1.0, 0.0, 0.0], diameter = 1.0 },
  { pos = [4.0, 3.0, 1.0], vel = [-1.0, 0.0, 0.0], diameter = 1.0 },
]

[hard]
restitution = 1.0
sample_interval = 0.1
"#;

#[test]
fn hard_steps_that_never_come_stop_at_the_end_time() {
    // The old `advance_steps` sampled every 0.1 forever, waiting for a collision.
    let (taken, time, samples, stepped) = within(60, || {
        let built = Scenario::parse(NEVER_COLLIDE, "apart.toml".as_ref())
            .and_then(|s| s.build())
            .unwrap();
        let mut sim = Simulation::new(built).unwrap();
        let taken = sim.advance_steps(10);
        let stepped = sim.step();
        (taken, sim.time(), sim.samples().len(), stepped)
    });
    assert_eq!(taken, 0);
    assert!(!stepped, "no step after the end either");
    assert_eq!(time, 5.0, "the clock is at the scenario's end");
    assert_eq!(samples, 50, "one sample every 0.1 up to the end");
}

#[test]
fn hard_steps_without_an_end_time_stop_when_nothing_can_collide() {
    use glam::DVec3;
    use grainflow::hard::{HardConfig, HardEngine};
    use grainflow::simulation::Schedule;
    use grainflow::{Domain, Particles};
    let spheres = |moving: bool| {
        let mut p = Particles::default();
        let v = if moving { DVec3::X } else { DVec3::ZERO };
        p.push(DVec3::splat(1.0), v, 0.5, 1.0, 0);
        p.push(DVec3::new(4.0, 3.0, 1.0), -v, 0.5, 1.0, 0);
        p
    };
    let domain = Domain::new(DVec3::ZERO, DVec3::splat(6.0), [true; 3], 0);
    // At rest: no event is pending at all; returns at once, the clock where it was.
    let at_rest = HardEngine::new(spheres(false), domain.clone(), HardConfig::smooth(1.0)).unwrap();
    let mut sim = Simulation::from_engine(at_rest, Schedule::sampled_every(0.1));
    assert_eq!(
        within(60, move || (sim.advance_steps(5), sim.time())),
        (0, 0.0)
    );
    // Moving in step: cell crossings but no collision; stops after the quiet window of
    // events, with and without interval samples.
    for schedule in [Schedule::sampled_every(0.1), Schedule::default()] {
        let engine =
            HardEngine::new(spheres(true), domain.clone(), HardConfig::smooth(1.0)).unwrap();
        let window = engine.quiet_window();
        let mut sim = Simulation::from_engine(engine, schedule);
        let (taken, events, time) = within(120, move || {
            let taken = sim.advance_steps(5);
            let h = sim.hard().unwrap();
            (taken, h.counters().events(), sim.time())
        });
        assert_eq!(taken, 0);
        assert!(
            events >= window && time.is_finite() && time > 0.0,
            "{events} {time}"
        );
    }
}
