//! The `grainflow` command as a user meets it: runs that write their outputs, and bad
//! input that gets one clear message and exit status 2, never a panic.

mod common;

use common::{count_files, example, grainflow, stderr};
use std::path::Path;
use std::process::Output;

#[test]
fn default_run_writes_outputs_a_person_can_open() {
    let dir = tempfile::tempdir().unwrap();
    let out = grainflow(&["run", "--quiet"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let out_dir = dir.path().join("grainflow-out");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["engine"], "soft");
    assert_eq!(summary["particles"], 1500);
    for key in [
        "steps",
        "simulated_time",
        "wall_seconds",
        "particle_steps_per_second",
        "solid_fraction",
        "kinetic_energy",
        "rotational_energy",
    ] {
        assert!(summary[key].is_number(), "summary.json lacks {key}");
    }
    let thermo = std::fs::read_to_string(out_dir.join("thermo.csv")).unwrap();
    assert!(thermo.starts_with(
        "time,kinetic_energy,rotational_energy,p_xx,p_yy,p_zz,p_xy,temperature,step,elastic_energy,contacts,max_overlap_ratio"
    ));
    assert!(thermo.lines().count() > 50);
    let pvd = std::fs::read_to_string(out_dir.join("snapshots.pvd")).unwrap();
    assert_eq!(
        pvd.matches("<DataSet").count(),
        21,
        "initial state plus 20 frames"
    );
    assert!(out_dir.join("checkpoint.bin").exists());
    let dumps = count_files(&out_dir, |n| n.ends_with(".lammpstrj"));
    assert_eq!(dumps, 21);
}

#[test]
fn resume_of_a_finished_run_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = example("head-on.toml");
    let scenario = scenario.to_str().unwrap();
    assert!(
        grainflow(&["run", scenario, "--out", "a", "-q"], dir.path())
            .status
            .success()
    );
    let before = std::fs::read(dir.path().join("a/thermo.csv")).unwrap();
    let again = grainflow(
        &["run", scenario, "--out", "a", "--resume", "-q"],
        dir.path(),
    );
    assert!(again.status.success(), "{}", stderr(&again));
    assert_eq!(
        before,
        std::fs::read(dir.path().join("a/thermo.csv")).unwrap()
    );
}

fn assert_user_error(out: &Output, needles: &[&str]) {
    let err = stderr(out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        !err.contains("panicked") && !err.contains("RUST_BACKTRACE"),
        "{err}"
    );
    for n in needles {
        assert!(err.contains(n), "message lacks `{n}`: {err}");
    }
}

#[test]
fn out_of_range_value_names_file_key_value_and_range() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("head-on.toml"))
        .unwrap()
        .replace("restitution = 0.8", "restitution = 1.2");
    std::fs::write(dir.path().join("bad.toml"), text).unwrap();
    let out = grainflow(&["run", "bad.toml"], dir.path());
    assert_user_error(
        &out,
        &[
            "bad.toml",
            "interactions[0].normal.restitution",
            "1.2",
            "≤ 1",
        ],
    );
}

#[test]
fn unknown_key_is_refused_with_its_place() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("head-on.toml"))
        .unwrap()
        .replace("seed = 1", "seed = 1\nsteps_per_second = 3");
    std::fs::write(dir.path().join("typo.toml"), text).unwrap();
    let out = grainflow(&["run", "typo.toml"], dir.path());
    assert_user_error(&out, &["typo.toml", "steps_per_second"]);
}

#[test]
fn missing_scenario_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let out = grainflow(&["run", "nowhere.toml"], dir.path());
    assert_user_error(&out, &["nowhere.toml"]);
}

#[test]
fn too_large_a_time_step_is_refused_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("head-on.toml"))
        .unwrap()
        .replace("timestep = 2e-7", "timestep = 2e-6");
    std::fs::write(dir.path().join("dt.toml"), &text).unwrap();
    assert_user_error(
        &grainflow(&["run", "dt.toml"], dir.path()),
        &["dt.toml", "run.timestep", "2e-6", "force_timestep"],
    );
    std::fs::write(
        dir.path().join("forced.toml"),
        text.replace("seed = 1", "seed = 1\nforce_timestep = true"),
    )
    .unwrap();
    assert!(grainflow(&["run", "forced.toml", "-q"], dir.path())
        .status
        .success());
}

#[test]
fn unknown_benchmark_lists_the_known_ones() {
    let dir = tempfile::tempdir().unwrap();
    assert_user_error(&grainflow(&["bench", "gas-1"], dir.path()), &["gas-32k"]);
}

#[test]
fn hard_scenario_runs_the_event_driven_engine() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("hard/fig25_10.toml"))
        .unwrap()
        .replace("time = 90.0", "time = 2.0");
    std::fs::write(dir.path().join("hard.toml"), text).unwrap();
    let out = grainflow(&["run", "hard.toml", "--out", "h", "-q"], dir.path());
    assert!(out.status.success(), "{}", stderr(&out));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("h/summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["engine"], "hard");
    assert!(summary["collisions"].as_u64().unwrap() > 1000);
    assert!(
        summary["stress_star"]["xy"]["value"].as_f64().unwrap() > 0.0,
        "forward shear has −P_xy > 0"
    );
}

#[test]
fn out_of_range_hard_parameter_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("hard/fig25_10.toml"))
        .unwrap()
        .replace("restitution = 0.01", "restitution = 0.0");
    std::fs::write(dir.path().join("bad-hard.toml"), text).unwrap();
    assert_user_error(
        &grainflow(&["run", "bad-hard.toml"], dir.path()),
        &["bad-hard.toml", "hard.restitution", "0"],
    );
}

#[test]
fn out_of_range_collision_study_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("collide/fig25-3_restitution.toml")).unwrap();
    let bad = text.replacen("loading = ", "loading = -", 1);
    assert_ne!(bad, text, "the study has a `loading` key to spoil");
    std::fs::write(dir.path().join("bad-study.toml"), bad).unwrap();
    assert_user_error(
        &grainflow(&["collide", "bad-study.toml", "-o", "c"], dir.path()),
        &["bad-study.toml", "loading"],
    );
}

/// Copies `examples/studies/restitution.toml` (spoiled by `edit`) and its base into `dir`.
fn restitution_study(dir: &Path, edit: impl Fn(String) -> String) {
    for name in ["restitution.toml", "head-on-linear.toml"] {
        let text = std::fs::read_to_string(example(&format!("studies/{name}"))).unwrap();
        let text = if name == "restitution.toml" {
            edit(text)
        } else {
            text
        };
        std::fs::write(dir.join(name), text).unwrap();
    }
}

#[test]
fn sweep_writes_table_and_plot_and_skips_finished_points() {
    let dir = tempfile::tempdir().unwrap();
    restitution_study(dir.path(), |t| t);
    let first = grainflow(&["sweep", "restitution.toml"], dir.path());
    assert!(first.status.success(), "{}", stderr(&first));
    assert!(
        stderr(&first).contains("3 run, 0 already finished"),
        "{}",
        stderr(&first)
    );
    let csv = std::fs::read_to_string(dir.path().join("out/restitution/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(dir
        .path()
        .join("out/restitution/kinetic_energy_vs_interactions.0.normal.restitution.png")
        .exists());
    let second = grainflow(&["sweep", "restitution.toml"], dir.path());
    assert!(
        stderr(&second).contains("0 run, 3 already finished"),
        "{}",
        stderr(&second)
    );
}

#[test]
fn sweep_key_missing_from_the_base_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    restitution_study(dir.path(), |t| t.replace("normal.restitution", "normal.e"));
    assert_user_error(
        &grainflow(&["sweep", "restitution.toml", "--out", "s"], dir.path()),
        &[
            "restitution.toml",
            "vary[0].key",
            "interactions.0.normal.e",
            "does not exist",
        ],
    );
}

#[test]
fn sweep_value_out_of_range_names_the_point() {
    let dir = tempfile::tempdir().unwrap();
    restitution_study(dir.path(), |t| t.replace("0.9]", "1.2]"));
    assert_user_error(
        &grainflow(&["sweep", "restitution.toml", "--out", "s"], dir.path()),
        &["restitution.toml[point 2]", "restitution", "1.2", "≤ 1"],
    );
}
