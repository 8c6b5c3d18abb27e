//! A sheared run through the driver: thermo.csv carries the stress columns and
//! summary.json the averaged pressure tensor (eq. 25.6), temperature and stress_star with
//! block-average errors, non-dimensionalised by ρ_s σ² γ̇² (docs/conventions.md §3).

use grainflow::io::checkpoint::fingerprint;
use grainflow::run::{execute, Progress, RunOptions};
use grainflow::scenario::Scenario;
use serde_json::Value;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};

/// examples/simple-shear.toml (500 spheres, ν = 0.5, γ̇ = 1), sheared to a strain of 6
/// with a thermo row every 0.01, snapshots off. γ̇ = 2 to check the γ̇² scaling.
fn scenario() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/simple-shear.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let replaced = text
        .replace("time = 5.0 ", "time = 3.0 ")
        .replace("thermo_interval = 0.05", "thermo_interval = 0.01")
        .replace("snapshot_interval = 0.25", "snapshot_every = 0")
        .replace("shear = { rate = 1.0 }", "shear = { rate = 2.0 }");
    assert_eq!(replaced.matches("= 2.0 }").count(), 1);
    assert!(replaced.contains("time = 3.0") && replaced.contains("snapshot_every = 0"));
    replaced
}

/// Runs `text` into `dir`; with `stop_after` progress reports the interrupt flag is set.
fn run_into(text: &str, dir: &Path, resume: bool, stop_after: Option<usize>) -> Value {
    let built = Scenario::parse(text, Path::new("shear.toml"))
        .unwrap()
        .build()
        .unwrap();
    let flag = AtomicBool::new(false);
    let mut reports = 0;
    let mut on_progress = |_: &Progress| {
        reports += 1;
        if stop_after.is_some_and(|n| reports >= n) {
            flag.store(true, Ordering::Relaxed);
        }
    };
    execute(
        built.clone(),
        fingerprint(text),
        RunOptions {
            out_dir: dir.into(),
            resume,
            allow_changes: false,
            interrupt: Some(&flag),
            on_progress: Some(&mut on_progress),
            comm: None,
            scenario_text: None,
        },
    )
    .unwrap()
    .summary
    .to_json()
}

fn number(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn sheared_run_reports_averaged_stress_with_errors() {
    let text = scenario();
    let built = Scenario::parse(&text, Path::new("shear.toml"))
        .unwrap()
        .build()
        .unwrap();
    let out = tempfile::tempdir().unwrap();
    let report = execute(
        built.clone(),
        fingerprint(&text),
        RunOptions {
            out_dir: out.path().into(),
            resume: false,
            allow_changes: false,
            interrupt: None,
            on_progress: None,
            comm: None,
            scenario_text: None,
        },
    )
    .unwrap();
    let s = &report.summary.to_json();
    let csv = std::fs::read_to_string(out.path().join("thermo.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header
            .starts_with("time,kinetic_energy,rotational_energy,p_xx,p_yy,p_zz,p_xy,temperature,"),
        "{header}"
    );
    let rows = csv.lines().count() - 1;
    assert_eq!(rows, 301);

    let p = &s["pressure_tensor"];
    // The averaged part starts where the start-up transient (the lattice melting) was
    // detected to end, inside the first half, on a thermo row.
    let steady = &s["steady_state"];
    let from = number(&steady["from_time"]);
    assert!(steady["detected"].as_bool().unwrap(), "{steady}");
    assert!(from > 0.0 && from < 1.5, "steady from {from}");
    assert!((from / 0.01 - (from / 0.01).round()).abs() < 1e-6);
    assert_eq!(
        steady["samples"].as_u64().unwrap(),
        301 - (from / 0.01).round() as u64
    );
    for i in 0..3 {
        for j in 0..3 {
            let (k, c, t) = (
                number(&p["kinetic"][i][j]),
                number(&p["contact"][i][j]),
                number(&p["total"][i][j]),
            );
            assert!((k + c - t).abs() <= 1e-12 * t.abs().max(1.0), "({i},{j})");
            assert!(number(&p["total_std_error"][i][j]) >= 0.0);
        }
    }
    // Scale ρ_s σ² γ̇² = (6/π) · 1 · 4.
    let scale = 6.0 / std::f64::consts::PI * 4.0;
    let star = &s["stress_star"];
    for (k, (i, j), sign) in [
        ("xx", (0, 0), 1.0),
        ("yy", (1, 1), 1.0),
        ("zz", (2, 2), 1.0),
        ("xy", (0, 1), -1.0),
    ] {
        let want = sign * number(&p["total"][i][j]) / scale;
        let (value, e) = (number(&star[k]["value"]), number(&star[k]["error"]));
        assert!((value - want).abs() <= 1e-12 * want.abs(), "{k}");
        let want_error = number(&p["total_std_error"][i][j]) / scale;
        assert!((e - want_error).abs() <= 1e-12 * want_error, "{k}");
        assert!(e > 0.0 && e < 0.5 * value.abs(), "{k}: {value} ± {e}");
    }
    // Forward shear: −P_xy > 0 and the normal stresses compressive.
    assert!(number(&star["xy"]["value"]) > 0.0);
    assert!(number(&star["yy"]["value"]) > 0.0);
    let t = &s["temperature"];
    for part in ["translational", "rotational"] {
        assert!(number(&t[part]["value"]) > 0.0 && number(&t[part]["error"]) > 0.0);
    }
    // A dense flow (ν = 0.5): spheres touch others at any instant.
    let z = number(&s["coordination_number"]["value"]);
    assert!(z > 0.1 && z < 12.0, "coordination {z}");
    println!(
        "steady from t = {from} ({}), stress_star xx {:.4} yy {:.4} zz {:.4} xy {:.4} (± {:.4}), T {:.4e}, Z {z:.3}",
        steady["detected"],
        number(&star["xx"]["value"]),
        number(&star["yy"]["value"]),
        number(&star["zz"]["value"]),
        number(&star["xy"]["value"]),
        number(&star["xy"]["error"]),
        number(&t["translational"]["value"])
    );
}

#[test]
fn until_steady_stops_once_the_steady_part_is_long_enough_and_resumes_to_the_same_stop() {
    // At most t = 20 (strain 40); stop once a detected steady part spans 1.5.
    let text = scenario().replace(
        "time = 3.0 ",
        "time = 20.0\nuntil_steady = { average_time = 1.5 }\n",
    );
    let straight = tempfile::tempdir().unwrap();
    let s = run_into(&text, straight.path(), false, None);
    let end = number(&s["simulated_time"]);
    let from = number(&s["steady_state"]["from_time"]);
    assert_eq!(s["until_steady"]["reached"], Value::Bool(true), "{s}");
    assert_eq!(s["steady_state"]["detected"], Value::Bool(true));
    assert_eq!(s["interrupted"], Value::Bool(false));
    assert!(end < 10.0, "stopped at t = {end}");
    assert!(end - from >= 1.5 - 1e-9, "steady part {from}..{end}");
    // The check is made on the samples, so the run stops on a thermo row.
    let rows = std::fs::read_to_string(straight.path().join("thermo.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    assert_eq!(rows as f64, (end / 0.01).round() + 1.0);

    // Interrupted after a few chunks, checkpointed, resumed: the same stop, the same averages.
    let split = tempfile::tempdir().unwrap();
    let first = run_into(&text, split.path(), false, Some(3));
    assert_eq!(first["interrupted"], Value::Bool(true));
    assert!(number(&first["simulated_time"]) < end);
    let resumed = run_into(&text, split.path(), true, None);
    assert_eq!(resumed["simulated_time"], s["simulated_time"]);
    assert_eq!(resumed["stress_star"], s["stress_star"]);
    assert_eq!(resumed["steady_state"], s["steady_state"]);
    println!("stopped at t = {end:.2}, steady from {from:.2}");
}
