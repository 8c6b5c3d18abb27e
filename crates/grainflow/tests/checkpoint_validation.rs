//! The resume path (`run::execute` with `resume`) refuses a checkpoint whose checksum
//! holds but whose content is not a valid continuation of the scenario (issue 10): an
//! edited schedule, another scenario's physics under this scenario's fingerprint. (The
//! engines' own state is checked by unit tests next to it: `soft/engine_restore_tests.rs`,
//! `hard/engine_restore_tests.rs`, `simulation/restore_tests.rs`.)

use grainflow::io::checkpoint::{self, fingerprint};
use grainflow::run::{execute, RunOptions, RunState, CHECKPOINT_FILE};
use grainflow::scenario::Scenario;
use grainflow::Error;
use std::path::Path;

const HEAD_ON: &str = include_str!("../../../examples/head-on.toml");

fn short(text: &str) -> String {
    text.replace("time = 4e-3", "time = 1e-4")
}

fn run(text: &str, dir: &Path, resume: bool, fingerprint: u64) -> grainflow::Result<()> {
    let built = Scenario::parse(text, "r.toml".as_ref())?.build()?;
    let options = RunOptions {
        out_dir: dir.to_path_buf(),
        resume,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    };
    execute(built, fingerprint, options).map(|_| ())
}

fn refused(result: grainflow::Result<()>) -> String {
    match result {
        Err(Error::Checkpoint { message, .. }) => message,
        other => panic!("not refused as a checkpoint: {other:?}"),
    }
}

#[test]
fn a_checkpoint_of_another_scenarios_physics_is_refused() {
    let text = short(HEAD_ON);
    let other = text.replace("restitution = 0.8", "restitution = 0.5");
    let wider = text.replace(
        "vel = [0.5, 0.0, 0.0], diameter = 2e-3",
        "vel = [0.5, 0.0, 0.0], diameter = 2.2e-3",
    );
    assert!(other != text && wider != text);
    let f = fingerprint(&text);
    for (changed, what) in [(other, "laws"), (wider, "radii")] {
        let dir = tempfile::tempdir().unwrap();
        // Written by the other scenario under this one's fingerprint, as an edited file
        // with a valid checksum would be.
        run(&changed, dir.path(), false, f).unwrap();
        let m = refused(run(&text, dir.path(), true, f));
        assert!(m.contains("not the scenario's") && m.contains(what), "{m}");
    }
    // The scenario's own checkpoint continues.
    let dir = tempfile::tempdir().unwrap();
    run(&text, dir.path(), false, f).unwrap();
    run(
        &text.replace("time = 1e-4", "time = 2e-4"),
        dir.path(),
        true,
        f,
    )
    .unwrap();
}

#[test]
fn an_edited_schedule_is_refused_on_resume() {
    let text = short(HEAD_ON);
    let f = fingerprint(&text);
    let dir = tempfile::tempdir().unwrap();
    run(&text, dir.path(), false, f).unwrap();
    let path = dir.path().join(CHECKPOINT_FILE);
    let mut state: RunState = checkpoint::load(&path, f).unwrap();
    state.simulation.set_end_time(f64::NAN);
    checkpoint::save(&path, &state, f).unwrap();
    let m = refused(run(&text, dir.path(), true, f));
    assert!(m.contains("end time"), "{m}");
}
