//! Every shipped scenario parses and builds; gas-32k is the case of docs/benchmarks.md §3 exactly.

use grainflow::scenario::json_schema::{scenario_json_schema, scenario_json_schema_text};
use grainflow::scenario::{
    EngineKind, Interval, RunLength, Scenario, DEFAULT_SCENARIO, DEFAULT_SCENARIO_NAME,
};
use std::path::{Path, PathBuf};

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A parameter study (`grainflow sweep`, a file with a top-level `base =`), not a scenario;
/// `tests/sweep_study.rs` checks those.
fn is_study(path: &Path) -> bool {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().any(|line| line.starts_with("base ="))
}

fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            // examples/collide/ holds laboratory studies (`grainflow collide`), not scenarios.
            if path.file_name().is_some_and(|n| n == "collide") {
                continue;
            }
            toml_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "toml") && !is_study(&path) {
            out.push(path);
        }
    }
}

#[test]
fn every_example_parses_and_builds() {
    let mut files = Vec::new();
    toml_files(&examples(), &mut files);
    assert!(files.len() >= 3, "found {files:?}");
    for file in files {
        let built = Scenario::load(&file)
            .and_then(|s| s.build())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(!built.particles.is_empty(), "{}", file.display());
    }
}

/// A scenario file's TOML as the JSON value an editor's schema check sees.
fn as_json(path: &Path) -> serde_json::Value {
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn every_example_satisfies_the_json_schema_and_a_misspelt_key_does_not() {
    let validator = jsonschema::validator_for(&scenario_json_schema()).unwrap();
    let mut files = Vec::new();
    toml_files(&examples(), &mut files);
    for file in &files {
        let errors: Vec<String> = validator
            .iter_errors(&as_json(file))
            .map(|e| format!("{e} at {}", e.instance_path))
            .collect();
        assert!(errors.is_empty(), "{}: {errors:?}", file.display());
    }
    // What the reader refuses, the schema refuses too: an unknown key, a wrong type, an
    // unknown particle kind, a set missing a required key.
    let good = as_json(&examples().join("simple-shear.toml"));
    type Edit = fn(&mut serde_json::Value);
    let edits: [(&str, Edit); 4] = [
        ("unknown key", |v| v["run"]["tiemstep"] = 1e-4.into()),
        ("wrong type", |v| v["run"]["seed"] = "one".into()),
        ("unknown kind", |v| {
            v["particles"][0]["kind"] = "cloud".into()
        }),
        ("missing key", |v| {
            v["particles"][0]
                .as_object_mut()
                .unwrap()
                .remove("diameter");
        }),
    ];
    for (what, edit) in edits {
        let mut bad = good.clone();
        edit(&mut bad);
        assert!(!validator.is_valid(&bad), "{what} passed the schema");
        assert!(
            Scenario::parse(&toml::to_string(&bad).unwrap(), Path::new("bad.toml")).is_err(),
            "{what} passed the reader"
        );
    }
}

#[test]
fn the_repository_copy_of_the_json_schema_is_the_generated_one() {
    let committed =
        std::fs::read_to_string(examples().join("../docs/scenario.schema.json")).unwrap();
    assert!(
        committed == scenario_json_schema_text(),
        "docs/scenario.schema.json is stale: regenerate it with \
         `cargo run -p grainflow-cli -- schema > docs/scenario.schema.json`"
    );
}

#[test]
fn default_scenario_is_the_settling_bed() {
    let on_disk = std::fs::read_to_string(examples().join("settling-bed.toml")).unwrap();
    assert_eq!(on_disk, DEFAULT_SCENARIO);
    let built = Scenario::parse(DEFAULT_SCENARIO, Path::new(DEFAULT_SCENARIO_NAME))
        .unwrap()
        .build()
        .unwrap();
    let n = built.particles.len();
    assert!((1000..=2000).contains(&n));
    let d: Vec<f64> = built.particles.radius.iter().map(|r| 2.0 * r).collect();
    assert!(d.iter().all(|d| (1e-3..=1.4e-3).contains(d)));
    assert_eq!(built.domain.walls.len(), 2);
    assert!(built.domain.gravity.z < 0.0);
    assert!(matches!(built.output.snapshot_every, Interval::Time(_)));
    // Work of the run: particle-steps, for the "under a minute" promise.
    let steps = built.run.steps() as usize;
    assert!(n * steps <= 6e7 as usize, "{} particle-steps", n * steps);
}

#[test]
fn head_on_has_two_approaching_spheres_in_a_closed_box() {
    let built = Scenario::load(&examples().join("head-on.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.particles.len(), 2);
    assert_eq!(built.domain.walls.len(), 6);
    assert_eq!(built.domain.gravity.length(), 0.0);
    let v = &built.particles.vel;
    assert!(v[0].x > 0.0 && v[1].x < 0.0);
    assert!(built.particles.momentum().length() < 1e-20);
}

#[test]
fn gas_32k_matches_the_benchmark_definition() {
    let built = Scenario::load(&examples().join("bench/gas-32k.toml"))
        .unwrap()
        .build()
        .unwrap();
    let p = &built.particles;
    assert_eq!(p.len(), 32768);
    let l = built.domain.lengths();
    for axis in 0..3 {
        assert!((l[axis] - 32.49572).abs() < 1e-5);
        assert!(built.domain.periodic[axis]);
    }
    assert!(built.domain.walls.is_empty());
    assert_eq!(built.domain.gravity.length(), 0.0);
    assert!(p.mass.iter().all(|m| (m - 1.0).abs() < 1e-12));
    assert!(p.radius.iter().all(|r| *r == 0.5));
    // Simple cubic: every sphere on its own site, 32 per axis at the spacing of ν = 0.5.
    let a = (std::f64::consts::PI / 3.0).cbrt();
    assert!((p.pos[1].x - p.pos[0].x - a).abs() < 1e-6);
    assert!((p.solid_volume() / built.domain.volume() - 0.5).abs() < 1e-5);
    // Zero total momentum, ⟨v_x²⟩ = 1 within sampling error (σ of the mean of v² is √(2/N)).
    let sum_abs: f64 = p.vel.iter().map(|v| v.length()).sum();
    assert!(p.momentum().length() <= 1e-12 * sum_abs);
    let n = p.len() as f64;
    for axis in 0..3 {
        let mean_sq = p.vel.iter().map(|v| v[axis] * v[axis]).sum::<f64>() / n;
        assert!((mean_sq - 1.0).abs() < 4.0 * (2.0 / n).sqrt(), "{mean_sq}");
    }
    assert_eq!(built.run.engine, EngineKind::Soft);
    assert_eq!(built.run.timestep, 1e-4);
    assert_eq!(built.run.length, RunLength::Steps(2000));
    assert_eq!(built.run.skin, 0.2);
    assert_eq!(built.output.snapshot_every, Interval::Off);
    assert!(built.domain.lees_edwards.is_none());
}

#[test]
fn simple_shear_starts_on_the_streaming_profile() {
    let built = Scenario::load(&examples().join("simple-shear.toml"))
        .unwrap()
        .build()
        .unwrap();
    let p = &built.particles;
    assert_eq!(p.len(), 500);
    assert_eq!(built.domain.shear_rate(), 1.0);
    assert!((p.solid_volume() / built.domain.volume() - 0.5).abs() < 1e-3);
    // Peculiar velocities have zero mean; the profile is odd about the centre.
    let yc = built.domain.centre().y;
    let slope = p
        .pos
        .iter()
        .zip(&p.vel)
        .map(|(x, v)| v.x * (x.y - yc))
        .sum::<f64>()
        / p.pos.iter().map(|x| (x.y - yc).powi(2)).sum::<f64>();
    assert!((slope - 1.0).abs() < 0.1, "{slope}");
    assert!(p.momentum().length() < 1e-9);
}

#[test]
fn builds_are_reproducible_and_seeded() {
    let text = std::fs::read_to_string(examples().join("settling-bed.toml")).unwrap();
    let build = |t: &str| {
        Scenario::parse(t, Path::new("x.toml"))
            .unwrap()
            .build()
            .unwrap()
    };
    let a = build(&text);
    let b = build(&text);
    assert_eq!(a.particles, b.particles);
    let c = build(&text.replace("seed = 1", "seed = 2"));
    assert_ne!(a.particles.pos, c.particles.pos);
}
