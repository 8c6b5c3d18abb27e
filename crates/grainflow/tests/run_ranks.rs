//! `run::execute` on several processes (virtual ranks: threads of this process connected
//! by `LocalComm`, the transport MPI replaces under `mpirun`) against the same run on one:
//! the files rank 0 writes are the serial run's — the spheres bit for bit, the contact
//! sums to round-off — and a checkpoint written on 2 ranks continues on 1 and on 4 to the
//! uninterrupted serial state.

mod common;

use grainflow::parallel::{BoxedComm, LocalComm};
use grainflow::run::{execute, RunOptions, RunReport};
use grainflow::scenario::changes::physics_fingerprint;
use grainflow::scenario::Scenario;
use std::path::Path;

/// Frictional spheres thrown about in a box with walls in z (the top one also a reported
/// `lid`), periodic in x and y, under gravity: spheres cross the rank boundaries, touch each other and the floor; thermo rows
/// (with wall loads), dumps and a checkpoint along the way.
fn bed(steps: u64) -> String {
    format!(
        r#"
[run]
engine = "soft"
timestep = 2e-4
steps = {steps}
skin = 0.2
seed = 5

[output]
thermo_every = 20
snapshot_every = 50
checkpoint_every = 100
formats = ["dump", "vtk"]

[domain]
lo = [0.0, 0.0, 0.0]
hi = [12.0, 12.0, 6.0]
periodic = [true, true, false]
gravity = [0.0, 0.0, -200.0]
wall_material = "grain"

[[walls]]
type = "plane"
name = "lid"
material = "grain"
point = [0.0, 0.0, 6.0]
normal = [0.0, 0.0, -1.0]

[[materials]]
name = "grain"
density = 1.909859317102744

[[interactions]]
normal = {{ model = "linear", stiffness = 2e5, damping = 44.81 }}
tangential = {{ model = "coulomb", stiffness = 57142.857142857145, damping = 22.405, friction = 0.5 }}

[[particles]]
kind = "random"
count = 500
diameter = 1.0
material = "grain"
velocity = {{ distribution = "gaussian", std = 6.0, zero_momentum = true }}
"#
    )
}

/// Runs `text` into `out` on `ranks` virtual processes (1: serially, without a
/// communicator), resuming when asked; returns rank 0's report.
fn run(text: &str, out: &Path, ranks: usize, resume: bool) -> grainflow::Result<RunReport> {
    let scenario = Scenario::parse(text, "bed.toml".as_ref()).unwrap();
    let fingerprint = physics_fingerprint(&scenario);
    let options = |comm: Option<BoxedComm>| RunOptions {
        out_dir: out.to_path_buf(),
        resume,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm,
        scenario_text: None,
    };
    if ranks == 1 {
        return execute(scenario.build().unwrap(), fingerprint, options(None));
    }
    let mut reports: Vec<_> = std::thread::scope(|s| {
        let handles: Vec<_> = LocalComm::world(ranks)
            .into_iter()
            .map(|comm| {
                let built = scenario.build().unwrap();
                let options = &options;
                s.spawn(move || execute(built, fingerprint, options(Some(Box::new(comm)))))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    reports.swap_remove(0)
}

/// Asserts that the LAMMPS dumps (or data files) `a` and `b` agree: every number exactly,
/// except the per-sphere stress columns `pv..`, computed from the contact forces evaluated
/// afresh on the gathered engine, to 1e-9 of the largest of them.
fn assert_same_dump(a: &str, b: &str, what: &str) {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    assert_eq!(la.len(), lb.len(), "{what}: line count");
    let header = la.iter().find(|l| l.starts_with("ITEM: ATOMS"));
    let columns: Vec<&str> = header.map_or(Vec::new(), |h| h.split_whitespace().skip(2).collect());
    let pv: Vec<bool> = columns.iter().map(|c| c.starts_with("pv")).collect();
    let largest = la
        .iter()
        .filter(|l| l.split_whitespace().count() == columns.len() && !l.starts_with("ITEM"))
        .flat_map(|l| l.split_whitespace().zip(&pv).filter(|(_, &p)| p))
        .map(|(v, _)| v.parse::<f64>().unwrap().abs())
        .fold(0.0, f64::max);
    for (k, (x, y)) in la.iter().zip(&lb).enumerate() {
        let row = x.split_whitespace().count() == columns.len() && !x.starts_with("ITEM");
        if !row || !pv.iter().any(|&p| p) {
            assert_eq!(x, y, "{what}: line {k}");
            continue;
        }
        for (c, (u, v)) in x.split_whitespace().zip(y.split_whitespace()).enumerate() {
            if pv[c] {
                let (u, v): (f64, f64) = (u.parse().unwrap(), v.parse().unwrap());
                assert!(
                    (u - v).abs() <= 1e-9 * largest,
                    "{what}: line {k}, {}: {u} against {v}",
                    columns[c]
                );
            } else {
                assert_eq!(u, v, "{what}: line {k}, {}", columns[c]);
            }
        }
    }
}

/// Asserts that the JSON values `got` and `want` have the same keys and texts, and numbers
/// equal to 1e-12 of their size, except the run's timings and thread count.
fn same_numbers(got: &serde_json::Value, want: &serde_json::Value, at: &str) {
    use serde_json::Value;
    match (got, want) {
        (Value::Object(g), Value::Object(w)) => {
            assert_eq!(
                g.keys().collect::<Vec<_>>(),
                w.keys().collect::<Vec<_>>(),
                "{at}"
            );
            for (key, value) in g {
                if !["wall_seconds", "particle_steps_per_second", "threads"].contains(&key.as_str())
                {
                    same_numbers(value, &w[key], &format!("{at}.{key}"));
                }
            }
        }
        (Value::Array(g), Value::Array(w)) => {
            assert_eq!(g.len(), w.len(), "{at}");
            for (k, (a, b)) in g.iter().zip(w).enumerate() {
                same_numbers(a, b, &format!("{at}[{k}]"));
            }
        }
        (Value::Number(g), Value::Number(w)) => {
            let (g, w) = (g.as_f64().unwrap(), w.as_f64().unwrap());
            assert!(
                (g - w).abs() <= 1e-12 * w.abs().max(1e-300),
                "{at}: {g} against {w}"
            );
        }
        _ => assert_eq!(got, want, "{at}"),
    }
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The rows of thermo.csv as numbers, under its header.
fn thermo(dir: &Path) -> (String, Vec<Vec<f64>>) {
    let text = read(dir, "thermo.csv");
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn files_of_two_and_three_ranks_are_the_serial_runs() {
    let text = bed(200);
    let serial = tempfile::tempdir().unwrap();
    let expected = run(&text, serial.path(), 1, false).unwrap();
    let (header, rows) = thermo(serial.path());
    assert!(header.contains("elastic_energy") && header.contains("lid_fz"));
    for ranks in [2, 3] {
        let dir = tempfile::tempdir().unwrap();
        let report = run(&text, dir.path(), ranks, false).unwrap();
        // The spheres are the serial engine's, bit for bit: the data file and every dump.
        for name in [
            "final.data",
            "dump.000000000.lammpstrj",
            "dump.000000100.lammpstrj",
            "dump.000000200.lammpstrj",
        ] {
            let what = format!("{name}, {ranks} ranks");
            assert_same_dump(&read(dir.path(), name), &read(serial.path(), name), &what);
        }
        // Thermo rows: kinetic columns exact, contact sums (added rank by rank) to round-off.
        let (h, r) = thermo(dir.path());
        assert_eq!(h, header);
        assert_eq!(r.len(), rows.len());
        for (got, want) in r.iter().zip(&rows) {
            for (c, (g, w)) in got.iter().zip(want).enumerate() {
                let scale = want.iter().map(|v| v.abs()).fold(1e-300, f64::max);
                assert!(
                    (g - w).abs() <= 1e-12 * scale,
                    "{ranks} ranks, column {c}: {g} against {w}"
                );
            }
        }
        assert_eq!(report.summary.particles, expected.summary.particles);
        // The summary's numbers (sums over the ranks' spheres) to round-off, timings aside.
        let json = |dir: &Path| -> serde_json::Value {
            serde_json::from_str(&read(dir, "summary.json")).unwrap()
        };
        same_numbers(&json(dir.path()), &json(serial.path()), "summary.json");
        assert_eq!(
            report.summary.engine, expected.summary.engine,
            "steps and rebuilds, {ranks} ranks"
        );
        // The same files, the snapshots' per-sphere stress from the gathered contacts.
        assert_eq!(
            common::names_in(dir.path()),
            common::names_in(serial.path()),
            "{ranks} ranks"
        );
        let vtu = read(dir.path(), "snapshot.000000004.vtu");
        assert!(vtu.contains("pressure_volume"), "{ranks} ranks");
    }
}

#[test]
fn a_checkpoint_of_two_ranks_continues_on_one_and_on_four() {
    let straight = tempfile::tempdir().unwrap();
    run(&bed(200), straight.path(), 1, false).unwrap();
    for ranks in [1, 4] {
        let dir = tempfile::tempdir().unwrap();
        run(&bed(100), dir.path(), 2, false).unwrap();
        run(&bed(200), dir.path(), ranks, true).unwrap();
        for name in ["final.data", "dump.000000200.lammpstrj"] {
            let what = format!("{name}: 2 ranks, then {ranks}");
            assert_same_dump(&read(dir.path(), name), &read(straight.path(), name), &what);
        }
    }
}

#[test]
fn the_event_engine_is_refused_on_several_processes() {
    let text = r#"
[run]
engine = "hard"
time = 1.0
[domain]
lo = [0.0, 0.0, 0.0]
hi = [10.0, 10.0, 10.0]
periodic = [true, true, true]
[[materials]]
name = "m"
density = 1.0
[hard]
restitution = 0.9
[[particles]]
kind = "random"
count = 50
diameter = 1.0
material = "m"
"#;
    let dir = tempfile::tempdir().unwrap();
    let err = run(text, dir.path(), 2, false).unwrap_err().to_string();
    assert!(
        err.contains("run.engine") && err.contains("one process only, not on 2"),
        "{err}"
    );
}
