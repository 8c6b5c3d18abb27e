//! The run driver: an interrupted run leaves complete outputs and a checkpoint from which
//! it continues to exactly the state of an uninterrupted run, contact history included.

mod common;

use grainflow::io::checkpoint::fingerprint;
use grainflow::measure::stress::entry;
use grainflow::measure::PressureTensor;
use grainflow::run::{execute, RunOptions, RunState, CHECKPOINT_FILE};
use grainflow::scenario::Scenario;
use grainflow::Simulation;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// The frictional gas every test here runs (see `common::FRICTIONAL_GAS`).
const SCENARIO: &str = common::FRICTIONAL_GAS;

/// Options for a run into `dir` with no interrupt flag and no progress report.
fn plain(dir: &Path, resume: bool) -> RunOptions<'static> {
    RunOptions {
        out_dir: dir.into(),
        resume,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    }
}

fn load_state(dir: &Path) -> RunState {
    grainflow::io::checkpoint::load(&dir.join(CHECKPOINT_FILE), fingerprint(SCENARIO)).unwrap()
}

#[test]
fn interrupted_and_resumed_run_matches_a_straight_run_bit_for_bit() {
    let scenario = Scenario::parse(SCENARIO, Path::new("resume.toml")).unwrap();
    let built = scenario.build().unwrap();
    let fp = fingerprint(SCENARIO);
    let straight = tempfile::tempdir().unwrap();
    let report = execute(built.clone(), fp, plain(straight.path(), false)).unwrap();
    assert!(!report.interrupted);

    let split = tempfile::tempdir().unwrap();
    let flag = AtomicBool::new(false);
    let mut stop_early = |p: &grainflow::run::Progress| {
        if p.step >= 500 {
            flag.store(true, Ordering::Relaxed);
        }
    };
    let first = execute(
        built.clone(),
        fp,
        RunOptions {
            interrupt: Some(&flag),
            on_progress: Some(&mut stop_early),
            comm: None,
            scenario_text: None,
            ..plain(split.path(), false)
        },
    )
    .unwrap();
    assert!(first.interrupted, "the run must stop early");
    let stopped_at = first.summary.to_json()["steps"].as_u64().unwrap();
    assert!(
        stopped_at > 0 && stopped_at < 3000,
        "stopped at {stopped_at}"
    );
    // The interrupted run left complete, readable outputs.
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(split.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["interrupted"], true);
    assert!(
        std::fs::read_to_string(split.path().join("thermo.csv"))
            .unwrap()
            .lines()
            .count()
            > 1
    );

    let resumed = execute(built.clone(), fp, plain(split.path(), true)).unwrap();
    assert!(!resumed.interrupted);
    let (a, b) = (load_state(straight.path()), load_state(split.path()));
    assert_eq!(a.simulation.engine().time(), 3000.0 * 1e-4);
    assert_eq!(
        a.simulation.engine().particles(),
        b.simulation.engine().particles()
    );
    let contacts = |s: &RunState| s.simulation.contacts();
    assert!(contacts(&a).iter().any(|c| c
        .history
        .tangential::<grainflow::contact::CoulombHistory>()
        .displacement
        != glam::DVec3::ZERO));
    assert_eq!(contacts(&a), contacts(&b));
    let csv = |d: &Path| std::fs::read_to_string(d.join("thermo.csv")).unwrap();
    assert_eq!(csv(straight.path()), csv(split.path()));
    assert_eq!(a.simulation.samples(), b.simulation.samples());
    assert_eq!(
        std::fs::read_to_string(straight.path().join("snapshots.pvd")).unwrap(),
        std::fs::read_to_string(split.path().join("snapshots.pvd")).unwrap()
    );
}

#[test]
fn a_checkpoint_of_another_scenario_is_refused() {
    let scenario = Scenario::parse(SCENARIO, Path::new("resume.toml")).unwrap();
    let built = scenario.build().unwrap();
    let dir = tempfile::tempdir().unwrap();
    execute(
        built.clone(),
        fingerprint(SCENARIO),
        plain(dir.path(), false),
    )
    .unwrap();
    let other = format!("{SCENARIO}\n# edited\n");
    let err = execute(built.clone(), fingerprint(&other), plain(dir.path(), true)).unwrap_err();
    assert!(err.to_string().contains("different scenario"), "{err}");
}

#[test]
fn interrupted_hard_sphere_run_resumes_bit_for_bit() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/hard/fig25_10.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("time = 90.0", "time = 3.0")
        .replace("snapshot_interval = 10.0", "snapshot_interval = 1.0");
    let built = Scenario::parse(&text, &path).unwrap().build().unwrap();
    let fp = fingerprint(&text);
    let straight = tempfile::tempdir().unwrap();
    execute(built.clone(), fp, plain(straight.path(), false)).unwrap();
    let split = tempfile::tempdir().unwrap();
    let flag = AtomicBool::new(false);
    let mut stop_early = |p: &grainflow::run::Progress| {
        if p.time >= 1.2 {
            flag.store(true, Ordering::Relaxed);
        }
    };
    let first = execute(
        built.clone(),
        fp,
        RunOptions {
            interrupt: Some(&flag),
            on_progress: Some(&mut stop_early),
            comm: None,
            scenario_text: None,
            ..plain(split.path(), false)
        },
    )
    .unwrap();
    assert!(first.interrupted);
    execute(built.clone(), fp, plain(split.path(), true)).unwrap();
    let load = |d: &Path| -> RunState {
        grainflow::io::checkpoint::load(&d.join(CHECKPOINT_FILE), fp).unwrap()
    };
    let (a, b) = (load(straight.path()), load(split.path()));
    assert_eq!(
        a.simulation.engine().particles(),
        b.simulation.engine().particles()
    );
    assert_eq!(a.simulation.engine().time(), 3.0);
    let csv = |d: &Path| std::fs::read_to_string(d.join("thermo.csv")).unwrap();
    assert_eq!(csv(straight.path()), csv(split.path()));
}

#[test]
fn an_output_interval_that_is_no_whole_number_of_steps_never_stalls_the_run() {
    // Δt = 7e-5, thermo every 0.01: the multiple 0.04 is nearest to step 571, at
    // t = 0.03997 < 0.04; a driver aiming at "the next multiple after t" stalled there.
    let text = SCENARIO
        .replace("timestep = 1e-4", "timestep = 7e-5")
        .replace("steps = 3000", "time = 0.1")
        .replace("thermo_every = 100", "thermo_interval = 0.01")
        .replace("snapshot_every = 1000", "snapshot_every = 0");
    let (sender, receiver) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        let built = Scenario::parse(&text, Path::new("odd.toml"))
            .unwrap()
            .build()
            .unwrap();
        let dir = tempfile::tempdir().unwrap();
        execute(built.clone(), fingerprint(&text), plain(dir.path(), false)).unwrap();
        let csv = std::fs::read_to_string(dir.path().join("thermo.csv")).unwrap();
        sender.send(csv).unwrap();
    });
    let csv = receiver
        .recv_timeout(std::time::Duration::from_secs(120))
        .expect("the run stalled");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let step = header.iter().position(|c| *c == "step").unwrap();
    // One row per multiple of 0.01 (t = 0 included), each at the step nearest to it.
    let steps: Vec<u64> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(step).unwrap().parse::<f64>().unwrap() as u64)
        .collect();
    let want: Vec<u64> = (0..=10)
        .map(|k| (k as f64 * 0.01 / 7e-5).round() as u64)
        .collect();
    assert_eq!(steps, want);
}

#[test]
fn thermo_rows_average_the_samples_taken_between_them() {
    // sample_every = 7, thermo every 100 steps: the row at step 100 is the mean of the
    // states at steps 7, 14, …, 98 (14 samples), measured here on a second engine.
    let text = SCENARIO.replace("steps = 3000", "steps = 100");
    let built = Scenario::parse(&text, Path::new("avg.toml"))
        .unwrap()
        .build()
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let report = execute(built.clone(), fingerprint(&text), plain(dir.path(), false)).unwrap();
    let mut sim = Simulation::new(built).unwrap();
    let engine = sim.engine_mut();
    let (mut sum, mut count) = (0.0, 0);
    for step in 1..=100 {
        engine.advance_steps(1, f64::INFINITY);
        if step % 7 == 0 {
            sum += entry(&PressureTensor::of(engine).total(), 1, 1);
            count += 1;
        }
    }
    assert_eq!(count, 14);
    let want = sum / count as f64;
    let instant = entry(&PressureTensor::of(engine).total(), 1, 1);
    let csv = std::fs::read_to_string(dir.path().join("thermo.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = header.iter().position(|c| *c == "p_yy").unwrap();
    let last: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .nth(column)
        .unwrap()
        .parse()
        .unwrap();
    assert!(
        (last - want).abs() <= 1e-12 * want.abs(),
        "{last} vs {want}"
    );
    assert!(
        (last - instant).abs() > 1e-6 * want.abs(),
        "the row is not the instant"
    );
    assert!(!report.interrupted);
}
