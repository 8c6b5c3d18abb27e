//! `grainflow::sweep`: a restitution study over two spheres meeting head-on, its table,
//! the skipping of finished points on a second run, bad key paths, and linked keys (their
//! grid, label column, plots with a list of series and the study errors they can make).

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
fn a_point_runs_again_when_a_file_its_scenario_reads_changed() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let start = BASE.find("[[particles]]").unwrap();
    let from_csv = format!(
        "{}[[particles]]\nkind = \"csv\"\nfile = \"spheres.csv\"\nmaterial = \"grain\"\n",
        &BASE[..start]
    );
    let csv = |v: f64| format!("x,y,z,vx,diameter\n4.45,5,5,{v},1\n5.55,5,5,-{v},1\n");
    std::fs::write(dir.path().join("spheres.csv"), csv(0.5)).unwrap();
    let study = write_study(dir.path(), STUDY);
    std::fs::write(dir.path().join("head-on-linear.toml"), &from_csv).unwrap();
    let first = Study::load(&study).unwrap().run(&out).unwrap();
    assert_eq!((first.ran, first.skipped), (3, 0));
    let again = Study::load(&study).unwrap().run(&out).unwrap();
    assert_eq!((again.ran, again.skipped), (0, 3), "nothing changed");
    std::fs::write(dir.path().join("spheres.csv"), csv(0.6)).unwrap();
    let edited = Study::load(&study).unwrap().run(&out).unwrap();
    assert_eq!((edited.ran, edited.skipped), (3, 0), "the file changed");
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
fn a_grid_of_too_many_points_is_refused_before_any_point_is_written() {
    // Three ranges of 10⁶ values: 10¹⁸ points, more than a usize product check would
    // survive in debug builds, refused against the grid as a whole.
    let range = "range = { from = 0.2, to = 1.0, steps = 1000000 }";
    let mut text = STUDY.replace("values = [0.5, 0.7, 0.9]", range);
    for key in ["interactions.0.normal.stiffness", "run.seed"] {
        text.push_str(&format!("[[vary]]\nkey = \"{key}\"\n{range}\n"));
    }
    let (key, value, allowed) = refusal(&text);
    assert_eq!(key, "vary");
    assert!(value.contains("grid points"), "{value}");
    assert!(
        allowed.contains("at most 10000000 grid points"),
        "{allowed}"
    );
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

/// The number at dotted `key` of a point's scenario text.
fn scenario_number(text: &str, key: &str) -> f64 {
    let table: toml::Value = toml::from_str(text).unwrap();
    let value = key.split('.').fold(&table, |v, part| match v {
        toml::Value::Array(a) => &a[part.parse::<usize>().unwrap()],
        _ => &v[part],
    });
    value
        .as_float()
        .or(value.as_integer().map(|i| i as f64))
        .unwrap()
}

const LINKED: &str = r#"
[[vary]]
name = "contact"
keys = ["interactions.0.normal.restitution", "interactions.0.normal.stiffness"]
values = [[0.5, 2e5], [0.9, 4e5]]
"#;

const TIME: &str = r#"
[[vary]]
key = "run.time"
values = [0.2, 0.25, 0.3]
"#;

#[test]
fn a_linked_table_is_one_factor_of_the_grid_first_table_slowest() {
    let dir = tempfile::tempdir().unwrap();
    let keys = [
        "interactions.0.normal.restitution",
        "interactions.0.normal.stiffness",
        "run.time",
    ];
    let rows = [(0.5, 2e5), (0.9, 4e5)];
    let times = [0.2, 0.25, 0.3];
    for linked_first in [true, false] {
        let vary = if linked_first {
            [LINKED, TIME]
        } else {
            [TIME, LINKED]
        };
        let text = format!("base = \"head-on-linear.toml\"\n{}{}", vary[0], vary[1]);
        let study = Study::load(&write_study(dir.path(), &text)).unwrap();
        assert_eq!(study.points(), 6);
        let expected: Vec<[f64; 3]> = if linked_first {
            rows.iter()
                .flat_map(|&(e, k)| times.map(|t| [e, k, t]))
                .collect()
        } else {
            times
                .iter()
                .flat_map(|&t| rows.map(|(e, k)| [e, k, t]))
                .collect()
        };
        for (point, expected) in expected.iter().enumerate() {
            let got = keys.map(|k| scenario_number(study.scenario_text(point), k));
            assert_eq!(
                &got, expected,
                "linked first: {linked_first}, point {point}"
            );
        }
    }
}

const LABELLED: &str = r#"
base = "head-on-linear.toml"
[[vary]]
key = "interactions.0.normal.restitution"
values = [0.5, 0.9]
[[vary]]
name = "spring"
keys = ["interactions.0.normal.stiffness", "run.timestep"]
values = [[2e5, 1e-5], [8e5, 5e-6]]
labels = ["soft, k = 2e5", "stiff"]
[[vary]]
key = "run.time"
values = [0.2, 0.25]
[[results]]
name = "KE"
path = "kinetic_energy"
[[plots]]
x = "interactions.0.normal.restitution"
y = ["KE"]
series = ["spring", "run.time"]
"#;

#[test]
fn a_labelled_linked_table_has_a_label_column_and_a_list_series_plot() {
    let dir = tempfile::tempdir().unwrap();
    let study = Study::load(&write_study(dir.path(), LABELLED)).unwrap();
    let out = dir.path().join("out");
    let report = study.run(&out).unwrap();
    assert_eq!((report.points, report.ran), (8, 8));

    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        "point,interactions.0.normal.restitution,spring,interactions.0.normal.stiffness,\
         run.timestep,run.time,KE"
    );
    assert_eq!(lines.len(), 9, "{csv}");
    let springs = [
        ("\"soft, k = 2e5\"", "200000,0.00001"),
        ("stiff", "800000,0.000005"),
    ];
    let mut point = 0;
    for e in [0.5, 0.9] {
        for (label, spring) in springs {
            for t in [0.2, 0.25] {
                let line = lines[point + 1];
                let prefix = format!("{point},{e},{label},{spring},{t},");
                assert!(line.starts_with(&prefix), "{line} vs {prefix}");
                // Initial kinetic energy 0.25, e² of it after the impact, whatever the spring.
                let ke: f64 = line.rsplit(',').next().unwrap().parse().unwrap();
                assert!((ke / (0.25 * e * e) - 1.0).abs() < 0.005, "{line}");
                point += 1;
            }
        }
    }
    let marker: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("points/002/point.json")).unwrap())
            .unwrap();
    assert_eq!(marker["parameters"]["spring"], "stiff");
    assert_eq!(marker["parameters"]["interactions.0.normal.stiffness"], 8e5);

    let png = out.join("KE_vs_interactions.0.normal.restitution.png");
    assert!(std::fs::metadata(&png).unwrap().len() > 0);
    let again = study.run(&out).unwrap();
    assert_eq!((again.ran, again.skipped), (0, 8));
}

/// The key and value of the error the study `text` is refused with, checking that it is
/// an [`Error::Invalid`] naming the study file.
fn refusal(text: &str) -> (String, String, String) {
    let dir = tempfile::tempdir().unwrap();
    let path = write_study(dir.path(), text);
    let Err(err) = Study::load(&path) else {
        panic!("loaded:\n{text}");
    };
    let Error::Invalid { path: p, invalid } = &err else {
        panic!("expected Error::Invalid, got {err}");
    };
    assert_eq!(p, &path);
    assert!(err.to_string().contains("study.toml"), "{err}");
    (
        invalid.key.clone(),
        invalid.value.clone(),
        invalid.allowed.clone(),
    )
}

#[test]
fn a_bad_linked_table_is_refused_naming_the_file_and_key() {
    let good = format!("base = \"head-on-linear.toml\"\n{LINKED}{TIME}");
    let plot = |series: &str| {
        format!(
            "{good}[[results]]\nname = \"KE\"\npath = \"kinetic_energy\"\n[[plots]]\n\
             x = \"interactions.0.normal.restitution\"\ny = [\"KE\"]\nseries = {series}\n"
        )
    };
    let keys =
        "keys = [\"interactions.0.normal.restitution\", \"interactions.0.normal.stiffness\"]";
    let cases = [
        // `key` and `keys`, or neither.
        (
            good.replace("name =", "key = \"run.seed\"\nname ="),
            "vary[0]",
            "run.seed",
        ),
        (good.replace(keys, ""), "vary[0]", "no `key`"),
        (good.replace(keys, "keys = []"), "vary[0].keys", "[]"),
        // A row of the wrong length, or not a row.
        (
            good.replace("[0.9, 4e5]", "[0.9]"),
            "vary[0].values[1]",
            "[0.9]",
        ),
        (
            good.replace("[0.9, 4e5]", "0.9"),
            "vary[0].values[1]",
            "0.9",
        ),
        // Three labels for two rows.
        (
            good.replace("4e5]]\n", "4e5]]\nlabels = [\"a\", \"b\", \"c\"]\n"),
            "vary[0].labels",
            "3",
        ),
        // `range` with `keys`; `name` missing; `labels` with a single `key`.
        (
            good.replace(
                "values = [[0.5, 2e5], [0.9, 4e5]]",
                "range = { from = 0.5, to = 0.9, steps = 2 }",
            ),
            "vary[0].range",
            "steps = 2",
        ),
        (
            good.replace("name = \"contact\"\n", ""),
            "vary[0].name",
            "interactions.0.normal.restitution",
        ),
        (
            good.replace("key = \"run.time\"", "key = \"run.time\"\nlabels = [\"a\"]"),
            "vary[1].key",
            "run.time",
        ),
        // A linked key missing from the base.
        (
            good.replace("normal.stiffness", "normal.stifness"),
            "vary[0].keys[1]",
            "interactions.0.normal.stifness",
        ),
        // Duplicate keys and names, within a table and across tables.
        (
            good.replace("normal.stiffness", "normal.restitution"),
            "vary[0].keys[1]",
            "interactions.0.normal.restitution",
        ),
        (
            good.replace("interactions.0.normal.stiffness", "run.time"),
            "vary[1].key",
            "run.time",
        ),
        (
            good.replace("name = \"contact\"", "name = \"run.time\""),
            "vary[1].key",
            "run.time",
        ),
        // A series that is x's own table, a key inside a linked table, or named twice.
        (plot("\"contact\""), "plots[0].series", "contact"),
        (
            plot("[\"run.time\", \"interactions.0.normal.stiffness\"]"),
            "plots[0].series",
            "interactions.0.normal.stiffness",
        ),
        (
            plot("[\"run.time\", \"run.time\"]"),
            "plots[0].series",
            "run.time",
        ),
    ];
    for (text, key, value) in cases {
        let (k, v, allowed) = refusal(&text);
        assert_eq!(k, key, "{text}\n{allowed}");
        assert!(v.contains(value), "{text}\nvalue {v}, expected {value}");
    }
    let missing = good.replace("normal.stiffness", "normal.stifness");
    let (_, _, allowed) = refusal(&missing);
    assert!(
        allowed.contains("`interactions.0.normal.stifness` does not exist"),
        "{allowed}"
    );
    // The same plot with another table as its series loads.
    let dir = tempfile::tempdir().unwrap();
    Study::load(&write_study(dir.path(), &plot("\"run.time\""))).unwrap();
}
