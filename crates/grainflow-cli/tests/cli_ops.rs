//! The command line under operations: signals, closed pipes, flags, output directories,
//! wall-clock checkpoints, restarts with an edited scenario, help and starters.

mod common;

use common::{assert_says, bin, count_files, example, grainflow, head_on, stderr, stdout};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The settling bed, `time` seconds long (0.2 in the example), with `extra` in `[output]`.
fn settling_bed(dir: &Path, name: &str, time: &str, extra: &str) {
    let text = std::fs::read_to_string(example("settling-bed.toml"))
        .unwrap()
        .replace("time = 0.2 ", &format!("time = {time} "))
        .replace("[output]\n", &format!("[output]\n{extra}\n"));
    assert!(text.contains(&format!("time = {time} ")));
    std::fs::write(dir.join(name), text).unwrap();
}

/// Spawns `grainflow args` with stderr piped and waits for its first progress line.
fn spawn_until_progress(args: &[&str], cwd: &Path) -> Child {
    let mut child = bin()
        .args(args)
        .current_dir(cwd)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let first = lines.next().expect("a progress line").unwrap();
    assert!(first.contains("step"), "{first}");
    // Keep draining stderr so the child never blocks on a full pipe.
    std::thread::spawn(move || for _ in lines {});
    child
}

fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn sigterm_and_sighup_stop_a_run_like_ctrl_c_and_resume_finishes() {
    let dir = tempfile::tempdir().unwrap();
    settling_bed(dir.path(), "bed.toml", "0.05", "");
    for sig in ["-TERM", "-HUP"] {
        let out = format!("out{sig}");
        let child = spawn_until_progress(&["run", "bed.toml", "-o", &out], dir.path());
        signal(&child, sig);
        let status = child.wait_with_output().unwrap().status;
        assert_eq!(status.code(), Some(130), "{sig}");
        let o = dir.path().join(&out);
        assert!(o.join("checkpoint.bin").exists(), "{sig}");
        let summary = json(&o.join("summary.json"));
        assert_eq!(summary["interrupted"], true, "{sig}");
        assert!(summary["simulated_time"].as_f64().unwrap() < 0.05);
        assert!(
            !o.join(".grainflow.lock").exists(),
            "the lock is removed at exit"
        );
    }
    let resumed = grainflow(
        &["run", "bed.toml", "-o", "out-TERM", "--resume", "-q"],
        dir.path(),
    );
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let summary = json(&dir.path().join("out-TERM/summary.json"));
    assert_eq!(summary["interrupted"], false);
    assert!((summary["simulated_time"].as_f64().unwrap() - 0.05).abs() < 1e-9);
}

#[test]
fn sigterm_stops_a_sweep_keeping_finished_points_and_rerun_completes() {
    let dir = tempfile::tempdir().unwrap();
    // Two points of a long settling bed (the full 0.2 s, seconds per point, so the first
    // cannot finish in the half second before the signal), one at a time: SIGTERM catches
    // the first.
    settling_bed(dir.path(), "bed.toml", "0.2", "");
    std::fs::write(
        dir.path().join("study.toml"),
        "base = \"bed.toml\"\n\n[[vary]]\nkey = \"run.seed\"\nvalues = [1, 2]\n\n\
         [[results]]\nname = \"kinetic_energy\"\npath = \"kinetic_energy\"\n",
    )
    .unwrap();
    let probe = grainflow(
        &["sweep", "study.toml", "-o", "bad", "--threads", "0"],
        dir.path(),
    );
    assert_eq!(probe.status.code(), Some(2));
    let mut child = bin()
        .args(["sweep", "study.toml", "-o", "s", "--threads", "1"])
        .current_dir(dir.path())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(60);
    while !dir.path().join("s/points/000").exists() {
        assert!(Instant::now() < deadline, "the first point never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(500));
    signal(&child, "-TERM");
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(130));
    let point = json(&dir.path().join("s/points/000/summary.json"));
    assert_eq!(point["interrupted"], true);
    assert!(dir.path().join("s/points/000/checkpoint.bin").exists());
    let again = grainflow(&["sweep", "study.toml", "-o", "s"], dir.path());
    assert_says(&again, 0, "2 points: 2 run");
    let csv = std::fs::read_to_string(dir.path().join("s/results.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
}

#[test]
fn a_closed_stderr_pipe_does_not_stop_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut child = bin()
        .args(["run", &head_on(), "-o", "p"])
        .current_dir(dir.path())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stderr.take()); // what `| head -1` does once it has its line
    let status = child.wait().unwrap();
    assert!(status.success(), "{status:?}");
    let summary = json(&dir.path().join("p/summary.json"));
    assert_eq!(summary["interrupted"], false);
    assert!(dir.path().join("p/thermo.csv").exists());
}

#[test]
fn bad_flags_are_refused_and_too_many_threads_capped() {
    let dir = tempfile::tempdir().unwrap();
    let head_on = &head_on();
    let zero = grainflow(&["run", head_on, "--threads", "0", "-q"], dir.path());
    assert_says(&zero, 2, "--threads 0");
    let many = grainflow(
        &["run", head_on, "--threads", "100000", "-q", "-o", "m"],
        dir.path(),
    );
    assert_says(&many, 0, "warning: --threads 100000");
    let repeat = grainflow(&["bench", "gas-32k", "--repeat", "0"], dir.path());
    assert_eq!(repeat.status.code(), Some(2), "{}", stderr(&repeat));
    let side = grainflow(&["bench", "gas-32k", "--side", "10"], dir.path());
    assert_says(&side, 2, "--side is for the hard cases");
    for args in [&["bench"][..], &["bench", "--list"][..]] {
        let list = grainflow(args, dir.path());
        assert!(list.status.success(), "{}", stderr(&list));
        for case in [
            "gas-32k",
            "gas-32k-hertz",
            "gas-32k-walton",
            "shear-32k",
            "shear-1m",
            "hard-gas-1m",
            "hard-shear-110k",
        ] {
            assert!(
                stdout(&list)
                    .lines()
                    .any(|l| l.trim_start().starts_with(case)),
                "{case}: {}",
                stdout(&list)
            );
        }
    }
}

#[test]
fn an_output_directory_of_another_run_is_refused_unless_forced() {
    let dir = tempfile::tempdir().unwrap();
    let head_on = &head_on();
    assert!(grainflow(&["run", head_on, "-o", "d", "-q"], dir.path())
        .status
        .success());
    let frames = |d: &str| count_files(&dir.path().join(d), |n| n.starts_with("dump."));
    let first_frames = frames("d");
    // The same scenario again: its own old files are replaced, none left over.
    assert!(grainflow(&["run", head_on, "-o", "d", "-q"], dir.path())
        .status
        .success());
    assert_eq!(frames("d"), first_frames);
    // Another scenario: refused, then forced.
    let other = std::fs::read_to_string(head_on)
        .unwrap()
        .replace("snapshot_every = 1000", "snapshot_every = 5000")
        .replace("restitution = 0.8", "restitution = 0.5");
    std::fs::write(dir.path().join("other.toml"), other).unwrap();
    let refused = grainflow(&["run", "other.toml", "-o", "d", "-q"], dir.path());
    assert_says(&refused, 2, "another scenario");
    std::fs::write(dir.path().join("d/notes.txt"), "mine").unwrap();
    let forced = grainflow(
        &["run", "other.toml", "-o", "d", "-q", "--force"],
        dir.path(),
    );
    assert!(forced.status.success(), "{}", stderr(&forced));
    assert!(
        frames("d") < first_frames,
        "the first run's frames were removed"
    );
    assert!(
        dir.path().join("d/notes.txt").exists(),
        "files a run does not own are kept"
    );
    // Unknown files alone refuse a directory too.
    std::fs::create_dir(dir.path().join("u")).unwrap();
    std::fs::write(dir.path().join("u/data.csv"), "x").unwrap();
    let unknown = grainflow(&["run", head_on, "-o", "u", "-q"], dir.path());
    assert_says(&unknown, 2, "data.csv");
}

#[test]
fn a_run_with_every_output_reruns_into_its_own_directory() {
    // Sheared (box outlines), with a profile and the contact network: each file it writes
    // must count as its own, or the second run is refused as "another run's".
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("simple-shear.toml"))
        .unwrap()
        .replace("time = 5.0 ", "time = 0.02")
        .replace("snapshot_interval = 0.25", "snapshot_interval = 0.01\nformats = [\"vtk\", \"dump\", \"contacts\"]\n\n[output.profile]\naxis = \"y\"\nbins = 4");
    assert!(text.contains("time = 0.02") && text.contains("[output.profile]"));
    std::fs::write(dir.path().join("shear.toml"), text).unwrap();
    for run in 0..2 {
        let out = grainflow(&["run", "shear.toml", "-o", "d", "-q"], dir.path());
        assert!(out.status.success(), "run {run}: {}", stderr(&out));
    }
    for name in ["profile.csv", "box.pvd", "final.data"] {
        assert!(dir.path().join("d").join(name).exists(), "{name}");
    }
    let contacts = count_files(&dir.path().join("d"), |n| n.starts_with("contacts."));
    assert!(contacts > 0, "no contact dumps");
}

#[test]
fn an_output_directory_is_locked_by_a_live_run_and_a_stale_lock_is_taken_over() {
    let dir = tempfile::tempdir().unwrap();
    let head_on = &head_on();
    std::fs::create_dir(dir.path().join("l")).unwrap();
    // A live process (this test) holds the lock.
    std::fs::write(
        dir.path().join("l/.grainflow.lock"),
        std::process::id().to_string(),
    )
    .unwrap();
    let locked = grainflow(&["run", head_on, "-o", "l", "-q"], dir.path());
    assert_says(&locked, 2, "in use by another grainflow run");
    // A dead process's lock is taken over, and removed at exit.
    let mut dead = Command::new("true").spawn().unwrap();
    let pid = dead.id();
    dead.wait().unwrap();
    std::fs::write(dir.path().join("l/.grainflow.lock"), pid.to_string()).unwrap();
    let taken = grainflow(&["run", head_on, "-o", "l", "-q"], dir.path());
    assert!(taken.status.success(), "{}", stderr(&taken));
    assert!(!dir.path().join("l/.grainflow.lock").exists());
}

/// thermo.csv without the wall-clock column (if any).
fn thermo(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn wall_clock_checkpoints_survive_kill_9_and_resume_bit_exactly() {
    let dir = tempfile::tempdir().unwrap();
    settling_bed(
        dir.path(),
        "off.toml",
        "0.03",
        "checkpoint_wall_seconds = 0",
    );
    settling_bed(
        dir.path(),
        "wall.toml",
        "0.03",
        "checkpoint_wall_seconds = 0.2",
    );
    let straight = grainflow(&["run", "off.toml", "-o", "straight", "-q"], dir.path());
    assert!(straight.status.success(), "{}", stderr(&straight));
    let mut child = bin()
        .args(["run", "wall.toml", "-o", "killed", "-q"])
        .current_dir(dir.path())
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(120);
    while !dir.path().join("killed/checkpoint.bin").exists() {
        assert!(
            Instant::now() < deadline,
            "no wall-clock checkpoint was written"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    assert!(
        !dir.path().join("killed/summary.json").exists(),
        "killed before the end"
    );
    let resumed = grainflow(
        &["run", "wall.toml", "-o", "killed", "--resume", "-q"],
        dir.path(),
    );
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    assert_eq!(
        thermo(&dir.path().join("straight/thermo.csv")),
        thermo(&dir.path().join("killed/thermo.csv"))
    );
    let a = json(&dir.path().join("straight/summary.json"));
    let b = json(&dir.path().join("killed/summary.json"));
    assert_eq!(a["kinetic_energy"], b["kinetic_energy"]);
    assert_eq!(a["steps"], b["steps"]);
}

/// A temporary folder with the head-on example as `a.toml`, run to its end into `r`; the
/// folder and the scenario's text.
fn head_on_run_in_r() -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(example("head-on.toml")).unwrap();
    std::fs::write(dir.path().join("a.toml"), &text).unwrap();
    assert!(grainflow(&["run", "a.toml", "-o", "r", "-q"], dir.path())
        .status
        .success());
    (dir, text)
}

#[test]
fn resume_accepts_comment_output_and_end_time_changes_and_lists_physical_ones() {
    let (dir, text) = head_on_run_in_r();
    let longer = text
        .replace("time = 4e-3 ", "time = 6e-3 ")
        .replace("snapshot_every = 1000", "snapshot_every = 2000")
        .replace("[run]", "# edited: a longer run\n[run]");
    assert_ne!(longer, text);
    std::fs::write(dir.path().join("a.toml"), &longer).unwrap();
    let resumed = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    std::fs::write(dir.path().join("b.toml"), &longer).unwrap();
    assert!(grainflow(&["run", "b.toml", "-o", "s", "-q"], dir.path())
        .status
        .success());
    assert_eq!(
        thermo(&dir.path().join("r/thermo.csv")),
        thermo(&dir.path().join("s/thermo.csv")),
        "continued to the new end = straight run to it, bit for bit"
    );
    let summary = json(&dir.path().join("r/summary.json"));
    assert!((summary["simulated_time"].as_f64().unwrap() - 6e-3).abs() < 1e-12);
    let physical = longer
        .replace("restitution = 0.8", "restitution = 0.7")
        .replace("gravity = [0.0, 0.0, 0.0]", "gravity = [0.0, 0.0, -9.81]");
    std::fs::write(dir.path().join("a.toml"), physical).unwrap();
    let refused = grainflow(
        &[
            "run",
            "a.toml",
            "-o",
            "r",
            "--resume",
            "--allow-changes",
            "-q",
        ],
        dir.path(),
    );
    assert_eq!(refused.status.code(), Some(2));
    let err = stderr(&refused);
    assert!(
        err.contains("cannot be honoured")
            && err.contains("interactions[0].normal.restitution: 0.8 → 0.7"),
        "{err}"
    );
    assert!(
        err.contains("domain.gravity: [0.0,0.0,0.0] → [0.0,0.0,-9.81]"),
        "{err}"
    );
    let one_sphere = longer.replace(
        "  { pos = [0.007, 0.005, 0.005], vel = [-0.5, 0.0, 0.0], diameter = 2e-3 },\n",
        "",
    );
    assert_ne!(one_sphere, longer);
    std::fs::write(dir.path().join("a.toml"), one_sphere).unwrap();
    let refused = grainflow(
        &[
            "run",
            "a.toml",
            "-o",
            "r",
            "--resume",
            "--allow-changes",
            "-q",
        ],
        dir.path(),
    );
    assert_says(&refused, 2, "particles[0].spheres: [");
    // Fill → tilt: gravity alone is honoured, with the flag only.
    let tilted = longer
        .replace("time = 6e-3 ", "time = 7e-3 ")
        .replace("gravity = [0.0, 0.0, 0.0]", "gravity = [0.0, 0.0, -9.81]");
    std::fs::write(dir.path().join("a.toml"), &tilted).unwrap();
    let refused = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert_says(&refused, 2, "--allow-changes");
    assert_says(
        &refused,
        2,
        "domain.gravity: [0.0,0.0,0.0] → [0.0,0.0,-9.81]",
    );
    let tilt = grainflow(
        &[
            "run",
            "a.toml",
            "-o",
            "r",
            "--resume",
            "--allow-changes",
            "-q",
        ],
        dir.path(),
    );
    assert!(tilt.status.success(), "{}", stderr(&tilt));
    let summary = json(&dir.path().join("r/summary.json"));
    assert!((summary["simulated_time"].as_f64().unwrap() - 7e-3).abs() < 1e-12);
    // Continued once under the new scenario, it resumes under it without the flag.
    let again = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert!(again.status.success(), "{}", stderr(&again));
}

/// The head-on scenario with its two spheres read from `spheres.csv`.
fn head_on_from_csv(dir: &Path) -> String {
    let text = std::fs::read_to_string(example("head-on.toml")).unwrap();
    let start = text.find("[[particles]]").unwrap();
    let csv_set = "[[particles]]\nkind = \"csv\"\nfile = \"spheres.csv\"\nmaterial = \"glass\"\n";
    std::fs::write(
        dir.join("spheres.csv"),
        "x,y,z,vx,vy,vz,diameter\n0.003,0.005,0.005,0.5,0,0,2e-3\n0.007,0.005,0.005,-0.5,0,0,2e-3\n",
    )
    .unwrap();
    format!("{}{csv_set}", &text[..start])
}

#[test]
fn a_resume_after_the_particle_file_was_edited_is_refused_and_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let text = head_on_from_csv(dir.path()).replace("time = 4e-3 ", "time = 1e-3 ");
    std::fs::write(dir.path().join("a.toml"), &text).unwrap();
    let run = grainflow(&["run", "a.toml", "-o", "r", "-q"], dir.path());
    assert!(run.status.success(), "{}", stderr(&run));
    // The same file: the run continues to a later end.
    let longer = text.replace("time = 1e-3 ", "time = 2e-3 ");
    std::fs::write(dir.path().join("a.toml"), &longer).unwrap();
    let resumed = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    // From another directory, the scenario named by another relative path: the same run.
    let sub = grainflow(&["run", "../a.toml", "-o", "../r", "--resume", "-q"], &{
        let sub = dir.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        sub
    });
    assert!(sub.status.success(), "{}", stderr(&sub));
    // One sphere's speed edited in the file, the scenario's text untouched: refused.
    let csv = dir.path().join("spheres.csv");
    let edited = std::fs::read_to_string(&csv)
        .unwrap()
        .replace("0.5,0,0", "0.6,0,0");
    std::fs::write(&csv, edited).unwrap();
    let longer = longer.replace("time = 2e-3 ", "time = 3e-3 ");
    std::fs::write(dir.path().join("a.toml"), &longer).unwrap();
    let refused = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert_says(&refused, 2, "has other contents now");
    assert_says(&refused, 2, "scenario.toml");
}

#[test]
fn starters_run_as_written_and_help_completions_and_file_hints_exist() {
    let dir = tempfile::tempdir().unwrap();
    for case in ["settling-bed", "simple-shear", "hard-gas"] {
        let o = grainflow(&["new", case], dir.path());
        assert!(o.status.success(), "{}", stderr(&o));
        let path = dir.path().join(format!("{case}.toml"));
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.starts_with('#'), "commented");
        grainflow::scenario::Scenario::parse(&text, &path)
            .and_then(|s| s.build())
            .unwrap_or_else(|e| panic!("{case}: {e}"));
        let again = grainflow(&["new", case], dir.path());
        assert_eq!(again.status.code(), Some(2), "never overwrites");
    }
    let run = grainflow(&["run", "hard-gas.toml", "-o", "g"], dir.path());
    assert!(run.status.success(), "{}", stderr(&run));
    let err = stderr(&run);
    assert!(
        err.contains("snapshots.pvd") && err.contains("lammpstrj") && err.contains("thermo.csv"),
        "{err}"
    );
    for sub in ["run", "bench", "collide", "sweep", "new", "completions"] {
        let help = grainflow(&[sub, "--help"], dir.path());
        assert!(
            stdout(&help).contains("Example"),
            "{sub}: {}",
            stdout(&help)
        );
    }
    for shell in ["bash", "zsh", "fish"] {
        let c = grainflow(&["completions", shell], dir.path());
        assert!(c.status.success());
        assert!(stdout(&c).contains("sweep"), "{shell}");
    }
}

/// A box with a source pouring spheres onto a floor whose half is a sink: the sphere
/// count changes all through the run.
const POURING: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
time = 0.6
seed = 7

[output]
thermo_every = 100
checkpoint_every = 1000

[domain]
lo = [0, 0, 0]
hi = [6, 6, 12]
periodic = [true, true, false]
gravity = [0, 0, -1]
wall_material = "grain"

[[materials]]
name = "grain"
density = 1.909859317102744

[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.5 }

[[particles]]
kind = "list"
material = "grain"
spheres = [ { pos = [1, 1, 0.5], diameter = 1.0 }, { pos = [4.5, 4.5, 0.5], diameter = 1.0 } ]

[[sources]]
name = "fill"
region = { lo = [0, 0, 8], hi = [6, 6, 12] }
rate = 200
diameter = 1.0
material = "grain"
velocity = [0, 0, -20]
interval = 0.01

[[sinks]]
name = "drain"
region = { lo = [0, 0, 0], hi = [3, 6, 3] }
interval = 0.005
"#;

#[test]
fn a_run_whose_sources_and_sinks_change_the_sphere_count_resumes_through_the_cli() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pour.toml"), POURING).unwrap();
    let straight = grainflow(&["run", "pour.toml", "-o", "straight", "-q"], dir.path());
    assert!(straight.status.success(), "{}", stderr(&straight));
    let half = POURING.replace("time = 0.6", "time = 0.35");
    std::fs::write(dir.path().join("pour.toml"), &half).unwrap();
    let first = grainflow(&["run", "pour.toml", "-o", "halves", "-q"], dir.path());
    assert!(first.status.success(), "{}", stderr(&first));
    let at_half = json(&dir.path().join("halves/summary.json"));
    let whole = json(&dir.path().join("straight/summary.json"));
    assert!(
        at_half["particles"] != whole["particles"] && at_half["particles"].as_u64() > Some(2),
        "the source has added spheres by the checkpoint, and more after it: {} then {}",
        at_half["particles"],
        whole["particles"]
    );
    std::fs::write(dir.path().join("pour.toml"), POURING).unwrap();
    let resumed = grainflow(
        &["run", "pour.toml", "-o", "halves", "--resume", "-q"],
        dir.path(),
    );
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let thermo = |name: &str| std::fs::read_to_string(dir.path().join(name)).unwrap();
    assert_eq!(thermo("straight/thermo.csv"), thermo("halves/thermo.csv"));
    let resumed = json(&dir.path().join("halves/summary.json"));
    assert_eq!(whole["particles"], resumed["particles"]);
    assert_eq!(whole["kinetic_energy"], resumed["kinetic_energy"]);
}

#[test]
fn a_resume_refused_at_the_checkpoint_keeps_the_runs_scenario_copy() {
    let (dir, text) = head_on_run_in_r();
    // A damaged checkpoint: its header (and so its fingerprint) is intact, so the resume
    // check lets it through and the load refuses it.
    let checkpoint = dir.path().join("r/checkpoint.bin");
    let bytes = std::fs::read(&checkpoint).unwrap();
    std::fs::write(&checkpoint, &bytes[..bytes.len() / 2]).unwrap();
    let edited = format!("# edited\n{text}");
    std::fs::write(dir.path().join("a.toml"), &edited).unwrap();
    let refused = grainflow(&["run", "a.toml", "-o", "r", "--resume", "-q"], dir.path());
    assert_says(&refused, 2, "checkpoint.bin");
    let copy = std::fs::read_to_string(dir.path().join("r/scenario.toml")).unwrap();
    assert_eq!(
        copy, text,
        "the copy is still the scenario of the run that wrote it"
    );
}
