//! Laboratory study files: the examples parse and validate, a study writes its CSV and PNG,
//! and bad input names the key, the value and the allowed range.

use grainflow::lab::Study;
use std::path::{Path, PathBuf};

fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/collide");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_example_parses_and_validates() {
    let files = examples();
    assert!(files.len() >= 4, "{files:?}");
    for f in files {
        let study = Study::read(&f).unwrap_or_else(|e| panic!("{e}"));
        let n = study.series.len();
        let prepared = study
            .prepare()
            .unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        assert_eq!(prepared.colliders.len(), n);
    }
}

const SMALL: &str = r#"
experiment = "restitution"
radius = 0.005
steps_per_contact = 200
speeds = { from = 0.1, to = 1.0, count = 3 }
[material]
name = "steel"
density = 7800
[[series]]
label = "constant K2"
normal = { model = "walton_braun", loading = 1e7, restitution = 0.9 }
[[series]]
label = "K0 + S Fmax"
normal = { model = "walton_braun", loading = 1e7, unloading_base = 1.3e7, unloading_slope = 3e5 }
"#;

#[test]
fn a_study_writes_its_table_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let text = format!("traces = true\n{SMALL}");
    let study = Study::parse(&text, Path::new("small.toml")).unwrap();
    let written = study.prepare().unwrap().run(dir.path()).unwrap();
    let names = [
        "collisions.csv",
        "restitution.png",
        "restitution.svg",
        "traces.csv",
    ];
    assert_eq!(written, names.map(|n| dir.path().join(n)).to_vec());
    let csv = std::fs::read_to_string(&written[0]).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 6);
    for r in &rows {
        let e: f64 = r[col("restitution")].parse().unwrap();
        let theory: f64 = r[col("restitution_theory")].parse().unwrap();
        assert!((e - theory).abs() < 0.01 * theory, "{r:?}");
        assert_eq!(r[col("separated")], "true");
    }
    let png = std::fs::read(&written[1]).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    // The traces: every impact, from first contact; the force never pulls and peaks at
    // K1 α_max on the loading line.
    let traces = std::fs::read_to_string(&written[3]).unwrap();
    let points: Vec<(f64, f64)> = traces
        .lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (f[4].parse().unwrap(), f[5].parse().unwrap())
        })
        .collect();
    assert!(points.len() > 6 * 150, "{}", points.len());
    assert!(points.iter().all(|&(_, n)| n >= 0.0));
    let (a, n) = points
        .iter()
        .copied()
        .fold((0.0, 0.0), |m, p| if p.1 > m.1 { p } else { m });
    assert!((n - 1e7 * a).abs() < 1e-9 * n, "peak {n} at {a}");
}

#[test]
fn a_loop_study_writes_the_prescribed_cycle() {
    let dir = tempfile::tempdir().unwrap();
    let text = r#"
experiment = "loop"
radius = 0.005
overlaps = [0.0, 1e-5, 0.5e-5, 2e-5, 0.0]
loop_steps = 10
[material]
name = "steel"
density = 7800
[[series]]
label = "K2 = 2 K1"
normal = { model = "walton_braun", loading = 1e7, unloading = 2e7 }
"#;
    let written = Study::parse(text, Path::new("loop.toml"))
        .unwrap()
        .prepare()
        .unwrap()
        .run(dir.path())
        .unwrap();
    let csv = std::fs::read_to_string(&written[0]).unwrap();
    assert_eq!(csv.lines().count(), 1 + 4 * 10 + 1);
    // The peak: K1 × 2e-5 = 200 N.
    let peak = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap().parse::<f64>().unwrap())
        .fold(0.0, f64::max);
    assert!((peak - 200.0).abs() < 1e-9);
}

#[test]
fn bad_studies_name_key_value_and_range() {
    let bad = [
        (
            SMALL.replace("restitution = 0.9", "restitution = 1.5"),
            "series[0].normal.restitution",
            "1.5",
        ),
        (
            SMALL.replace("unloading_base = 1.3e7", "unloading_base = 0.5e7"),
            "series[1].normal.unloading_base",
            "5000000",
        ),
        (
            SMALL.replace("radius = 0.005", "radius = -1"),
            "radius",
            "-1",
        ),
        (SMALL.replace("from = 0.1", "from = 0"), "speeds.from", "0"),
        (
            SMALL.replace("speeds = { from = 0.1, to = 1.0, count = 3 }", ""),
            "speeds",
            "missing",
        ),
    ];
    for (text, key, value) in bad {
        let err = Study::parse(&text, Path::new("bad.toml"))
            .unwrap()
            .prepare()
            .unwrap_err();
        println!("{err}");
        assert_eq!((err.key.as_str(), err.value.as_str()), (key, value));
        assert!(!err.allowed.is_empty());
    }
    // Unknown keys are a parse error naming the file.
    let err = Study::parse(&SMALL.replace("radius", "radios"), Path::new("bad.toml")).unwrap_err();
    assert!(err.to_string().contains("bad.toml"), "{err}");
}

#[test]
fn operator_recoil_is_the_chapter_two_lines() {
    use grainflow::lab::study::operator_recoil;
    let (e, mu, b0) = (0.8, 0.3, 0.35);
    // 25.28 at small incidence, 25.29 at large, meeting where β* = β0.
    let cross = mu * (1.0 + e) * 3.5 / (1.0 + b0);
    for psi in [0.1, 0.5, 0.9 * cross] {
        assert!((operator_recoil(psi, e, mu, Some(b0)) + b0 / e * psi).abs() < 1e-12);
    }
    for psi in [1.1 * cross, 3.0, 6.0] {
        let sliding = psi / e - mu * (1.0 + 1.0 / e) * 3.5;
        assert!((operator_recoil(psi, e, mu, Some(b0)) - sliding).abs() < 1e-12);
        assert_eq!(operator_recoil(psi, e, mu, None), sliding);
    }
    let gap = operator_recoil(cross, e, mu, Some(b0)) + b0 / e * cross;
    assert!(gap.abs() < 1e-12, "continuous at the crossover");
}

/// Issue 10: `speeds.from = 1e-300` in the restitution example gave a time step of 0 and
/// a panic in the engine; it is refused, naming the key.
#[test]
fn a_speed_whose_time_step_is_zero_is_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/collide");
    let path = dir.join("fig25-3_restitution.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("from = 0.01"));
    let text = text.replace("from = 0.01", "from = 1e-300");
    let err = Study::parse(&text, &path).unwrap().prepare().unwrap_err();
    assert_eq!(
        (err.key.as_str(), err.value.as_str()),
        ("speeds.from", "1e-300")
    );
    assert!(err.allowed.contains("time step"), "{err}");
}
