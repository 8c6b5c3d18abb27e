//! `grainflow::sweep`: a restitution study over two spheres meeting head-on, its table,
//! the skipping of finished points on a second run, and bad key paths.

use grainflow::sweep::Study;
use grainflow::Error;
use std::path::{Path, PathBuf};

const BASE: &str = include_str!("../../../examples/studies/head-on-linear.toml");

/// Writes the base scenario and a study with `study_text` into `dir`; returns the study path.
fn write_study(dir: &Path, study_text: &str) -> PathBuf {
    std::fs::write(dir.join("head-on-linear.toml"), BASE).unwrap();
    let path = dir.join("study.toml");
    std::fs::write(&path, study_text).unwrap();
    path
}

const STUDY: &str = r#"
base = "head-on-linear.toml"
[[vary]]
key = "interactions.0.normal.restitution"
values = [0.5, 0.7, 0.9]
[[results]]
name = "KE"
path = "kinetic_energy"
[[results]]
name = "phi"
path = "solid_fraction"
error = "solid_fraction"
[[plots]]
x = "interactions.0.normal.restitution"
y = ["KE"]
"#;

#[test]
fn restitution_sweep_scales_energy_as_e_squared_and_skips_finished_points() {
    let dir = tempfile::tempdir().unwrap();
    let study = Study::load(&write_study(dir.path(), STUDY)).unwrap();
    assert_eq!(study.points(), 3);
    let out = dir.path().join("out");
    let report = study.run(&out).unwrap();
    assert_eq!((report.points, report.ran, report.skipped), (3, 3, 0));

    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "point,interactions.0.normal.restitution,KE,phi,phi_error"
    );
    assert_eq!(lines.len(), 4, "{csv}");
    for (i, e) in [0.5, 0.7, 0.9].into_iter().enumerate() {
        let fields: Vec<f64> = lines[i + 1]
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(fields.len(), 5);
        assert_eq!(fields[0], i as f64);
        assert_eq!(fields[1], e);
        // Initial kinetic energy 2 · ½ · 1 · 0.5² = 0.25; after the impact e² of it.
        let expected = 0.25 * e * e;
        eprintln!(
            "e = {e}: KE = {} ({:+.2}%)",
            fields[2],
            100.0 * (fields[2] / expected - 1.0)
        );
        assert!(
            (fields[2] / expected - 1.0).abs() < 0.005,
            "e = {e}: KE = {}, expected {expected}",
            fields[2]
        );
    }
    assert!(out
        .join("KE_vs_interactions.0.normal.restitution.png")
        .exists());

    let summary = |i: usize| out.join(format!("points/{i:03}/summary.json"));
    let mtimes: Vec<_> = (0..3)
        .map(|i| std::fs::metadata(summary(i)).unwrap().modified().unwrap())
        .collect();
    let again = Study::load(&dir.path().join("study.toml"))
        .unwrap()
        .run(&out)
        .unwrap();
    assert_eq!((again.ran, again.skipped), (0, 3));
    for (i, m) in mtimes.iter().enumerate() {
        assert_eq!(
            &std::fs::metadata(summary(i)).unwrap().modified().unwrap(),
            m
        );
    }
    assert_eq!(
        std::fs::read_to_string(out.join("results.csv")).unwrap(),
        csv
    );
}

#[test]
fn a_changed_point_runs_again() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let one = STUDY.replace("[0.5, 0.7, 0.9]", "[0.5, 0.7]");
    Study::load(&write_study(dir.path(), &one))
        .unwrap()
        .run(&out)
        .unwrap();
    let two = STUDY.replace("[0.5, 0.7, 0.9]", "[0.5, 0.8]");
    let report = Study::load(&write_study(dir.path(), &two))
        .unwrap()
        .run(&out)
        .unwrap();
    assert_eq!((report.ran, report.skipped), (1, 1));
}

#[test]
fn a_key_missing_from_the_base_is_invalid_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let text = STUDY.replace("normal.restitution", "normal.restitutoin");
    let path = write_study(dir.path(), &text);
    let err = Study::load(&path).unwrap_err();
    let Error::Invalid { path: p, invalid } = &err else {
        panic!("expected Error::Invalid, got {err}");
    };
    assert_eq!(p, &path);
    assert_eq!(invalid.key, "vary[0].key");
    assert_eq!(invalid.value, "interactions.0.normal.restitutoin");
    assert!(
        invalid
            .allowed
            .contains("`interactions.0.normal.restitutoin` does not exist"),
        "{}",
        invalid.allowed
    );
    let index = text.replace("interactions.0.normal.restitutoin", "interactions.3.normal");
    let err = Study::load(&write_study(dir.path(), &index)).unwrap_err();
    assert!(
        err.to_string().contains("`interactions.3` does not exist"),
        "{err}"
    );
}

#[test]
fn a_result_path_missing_from_the_summary_is_invalid() {
    let dir = tempfile::tempdir().unwrap();
    let text = STUDY.replace("path = \"kinetic_energy\"", "path = \"final.nothing\"");
    let study = Study::load(&write_study(dir.path(), &text)).unwrap();
    let err = study.run(&dir.path().join("out")).unwrap_err();
    let Error::Invalid { invalid, .. } = &err else {
        panic!("expected Error::Invalid, got {err}");
    };
    assert_eq!(
        (invalid.key.as_str(), invalid.value.as_str()),
        ("results[0].path", "final.nothing")
    );
}

#[test]
fn a_range_expands_to_evenly_spaced_values() {
    let dir = tempfile::tempdir().unwrap();
    let text = STUDY.replace(
        "values = [0.5, 0.7, 0.9]",
        "range = { from = 0.2, to = 1.0, steps = 5 }",
    );
    let study = Study::load(&write_study(dir.path(), &text)).unwrap();
    assert_eq!(study.points(), 5);
    assert!(study.scenario_text(4).contains("restitution = 1.0"));
    assert!(study.scenario_text(1).contains("restitution = 0.4"));
}

#[test]
fn every_example_study_loads_and_its_points_build() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/studies");
    let mut studies = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let text = std::fs::read_to_string(&path).unwrap();
        if !text.lines().any(|line| line.starts_with("base =")) {
            continue;
        }
        let study = Study::load(&path).unwrap_or_else(|e| panic!("{e}"));
        for point in 0..study.points() {
            grainflow::scenario::Scenario::parse(study.scenario_text(point), &path)
                .and_then(|s| s.build())
                .unwrap_or_else(|e| panic!("{} point {point}: {e}", path.display()));
        }
        studies += 1;
    }
    assert!(studies >= 1);
}

#[test]
fn a_two_key_grid_is_their_product_first_key_slowest() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
base = "head-on-linear.toml"
[[vary]]
key = "interactions.0.normal.restitution"
values = [0.5, 0.9]
[[vary]]
key = "interactions.0.normal.stiffness"
values = [2e5, 4e5]
[[results]]
name = "KE"
path = "kinetic_energy"
[[plots]]
x = "interactions.0.normal.restitution"
y = ["KE"]
series = "interactions.0.normal.stiffness"
"#;
    let study = Study::load(&write_study(dir.path(), text)).unwrap();
    assert_eq!(study.points(), 4);
    let out = dir.path().join("out");
    let report = study.run(&out).unwrap();
    assert_eq!(report.written.len(), 2);
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect();
    let grid: Vec<(f64, f64)> = rows.iter().map(|r| (r[1], r[2])).collect();
    assert_eq!(grid, [(0.5, 2e5), (0.5, 4e5), (0.9, 2e5), (0.9, 4e5)]);
    for r in &rows {
        // The restitution of the linear dashpot does not depend on the stiffness.
        let expected = 0.25 * r[1] * r[1];
        assert!((r[3] / expected - 1.0).abs() < 0.005, "{r:?}");
    }
}
