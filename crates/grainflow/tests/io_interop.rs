//! Files other tools share: `final.data` (LAMMPS data file) and dump frames out and back
//! in, particle sets from LAMMPS data, LAMMPS dump and CSV files, and the units of
//! thermo.csv and summary.json.

use glam::DVec3;
use grainflow::io::lammps_data::{read_lammps_data, FINAL_DATA_FILE};
use grainflow::io::units::thermo_column;
use grainflow::run::{execute, RunOptions, RunState, CHECKPOINT_FILE, THERMO_COLUMNS_FILE};
use grainflow::scenario::{Built, Scenario};
use grainflow::Error;
use std::path::Path;

/// Two materials in a box periodic in x and y, floor and lid closed; a random gas of each.
const GAS: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 300
seed = 7
{run}

[output]
thermo_every = 50

[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 6.0]
periodic = [true, true, false]
gravity = [0.0, 0.0, -1.0]
wall_material = "grain"
{shear}

[[materials]]
name = "grain"
density = 1.909859317102744

[[materials]]
name = "heavy"
density = 3.0

[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }
tangential = { model = "coulomb", stiffness = 57142.857142857145, damping = 0.0, friction = 0.5 }

{particles}
"#;

const RANDOM_SETS: &str = r#"
[[particles]]
kind = "random"
count = 40
diameter = { distribution = "uniform", min = 0.8, max = 1.0 }
material = "grain"
velocity = { distribution = "gaussian", std = 0.5 }

[[particles]]
kind = "random"
count = 10
diameter = 0.7
material = "heavy"
velocity = { distribution = "gaussian", std = 0.5 }
"#;

fn gas(particles: &str) -> String {
    GAS.replace("{run}", "")
        .replace("{shear}", "")
        .replace("{particles}", particles)
}

fn options(dir: &Path) -> RunOptions<'static> {
    RunOptions {
        out_dir: dir.into(),
        resume: false,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    }
}

/// Writes `text` as `dir/name` and builds it.
fn build_in(dir: &Path, name: &str, text: &str) -> grainflow::Result<Built> {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    Scenario::load(&path)?.build()
}

/// Runs `text` (written into `dir`) into `dir/out`; returns the final state.
fn run(dir: &Path, text: &str) -> RunState {
    let built = build_in(dir, "first.toml", text).unwrap();
    let out = dir.join("out");
    execute(built, 9, options(&out)).unwrap();
    grainflow::io::checkpoint::load(&out.join(CHECKPOINT_FILE), 9).unwrap()
}

/// Every sphere of `p` is the sphere of `end` with its index, bit for bit.
fn assert_same_spheres(p: &grainflow::Particles, end: &grainflow::Particles) {
    assert_eq!(p.len(), end.len());
    for i in 0..p.len() {
        assert_eq!(p.pos[i].to_array(), end.pos[i].to_array(), "pos {i}");
        assert_eq!(p.vel[i].to_array(), end.vel[i].to_array(), "vel {i}");
        assert_eq!(p.omega[i].to_array(), end.omega[i].to_array(), "omega {i}");
        assert_eq!(p.radius[i].to_bits(), end.radius[i].to_bits(), "radius {i}");
        assert_eq!(p.mass[i].to_bits(), end.mass[i].to_bits(), "mass {i}");
        assert_eq!(p.material[i], end.material[i], "material {i}");
    }
}

const READ_BACK: &str = r#"
[[particles]]
kind = "lammps_data"
file = "out/final.data"
types = ["grain", "heavy"]
"#;

#[test]
fn final_data_read_back_gives_the_final_state_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let state = run(dir.path(), &gas(RANDOM_SETS));
    let end = state.simulation.engine().particles();
    let moved = end.vel.iter().filter(|v| v.length() > 0.0).count();
    assert_eq!(moved, end.len(), "a state at rest would prove little");
    assert!(end.material.contains(&1), "both materials take part");
    let back = build_in(dir.path(), "second.toml", &gas(READ_BACK)).unwrap();
    assert_same_spheres(&back.particles, end);
}

#[test]
fn a_dump_frame_read_back_gives_that_state_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let text = gas(RANDOM_SETS).replace(
        "thermo_every = 50",
        "thermo_every = 50\nsnapshot_every = 150\nformats = [\"dump\"]",
    );
    let state = run(dir.path(), &text);
    let end = state.simulation.engine().particles();
    let last = r#"
[[particles]]
kind = "lammps_dump"
file = "out/dump.000000300.lammpstrj"
types = ["grain", "heavy"]
"#;
    let back = build_in(dir.path(), "second.toml", &gas(last)).unwrap();
    assert_same_spheres(&back.particles, end);
    // An earlier frame of a file holding several is chosen by its time step.
    let middle = last
        .replace("000000300", "000000150")
        .replace("types = [", "timestep = 150\ntypes = [");
    let earlier = build_in(dir.path(), "third.toml", &gas(&middle)).unwrap();
    assert_eq!(earlier.particles.len(), end.len());
    assert_ne!(earlier.particles.pos, end.pos, "the frame of step 150");
    let missing = middle.replace("timestep = 150", "timestep = 7");
    let e = build_in(dir.path(), "fourth.toml", &gas(&missing)).unwrap_err();
    match e {
        Error::Invalid { invalid, .. } => {
            assert_eq!(invalid.key, "particles[0].file");
            assert!(
                invalid.allowed.contains("no frame of time step 7"),
                "{}",
                invalid.allowed
            );
        }
        other => panic!("expected Error::Invalid, got {other}"),
    }
}

#[test]
fn every_checkpoint_writes_final_data_of_its_state() {
    let dir = tempfile::tempdir().unwrap();
    let text = GAS
        .replace("{run}", "")
        .replace("{shear}", "")
        .replace(
            "thermo_every = 50",
            "thermo_every = 50\ncheckpoint_every = 100",
        )
        .replace("{particles}", RANDOM_SETS);
    let built = build_in(dir.path(), "first.toml", &text).unwrap();
    let out = dir.path().join("out");
    // Looked at mid-run, when the first periodic checkpoint (step 100 of 300) is on disk.
    let mut seen = None;
    let mut look = |p: &grainflow::run::Progress| {
        if seen.is_none() && out.join(CHECKPOINT_FILE).exists() {
            let state: RunState =
                grainflow::io::checkpoint::load(&out.join(CHECKPOINT_FILE), 9).unwrap();
            let data = std::fs::read_to_string(out.join(FINAL_DATA_FILE))
                .expect("final.data beside the checkpoint");
            seen = Some((p.step, state, read_lammps_data(&data).unwrap()));
        }
    };
    let options = RunOptions {
        on_progress: Some(&mut look),
        comm: None,
        scenario_text: None,
        ..options(&out)
    };
    execute(built, 9, options).unwrap();
    let (step, state, atoms) = seen.expect("a checkpoint during the run");
    assert!(step < 300, "looked before the end, at step {step}");
    let p = state.simulation.engine().particles();
    assert!(
        state.simulation.time() < 0.03 - 1e-9,
        "a mid-run checkpoint"
    );
    assert_eq!(atoms.len(), p.len());
    for (a, i) in atoms.iter().zip(0..) {
        assert_eq!(a.pos.to_array(), p.pos[i].to_array(), "pos {i}");
        assert_eq!(a.vel.to_array(), p.vel[i].to_array(), "vel {i}");
    }
}

#[test]
fn final_data_of_a_sheared_box_holds_the_tilt_and_the_tilted_cell() {
    let dir = tempfile::tempdir().unwrap();
    // Shear rate 1 over 0.03: offset δ = γ̇ L_y t = 0.18 (well inside ±L_x/2).
    let text = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 300
seed = 2
[output]
thermo_every = 100
[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 6.0]
periodic = [true, true, true]
shear = { rate = 1.0 }
[[materials]]
name = "grain"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }
[[particles]]
kind = "random"
count = 60
diameter = 1.0
material = "grain"
velocity = { distribution = "gaussian", std = 0.5 }
"#;
    let state = run(dir.path(), text);
    let data = std::fs::read_to_string(dir.path().join("out").join(FINAL_DATA_FILE)).unwrap();
    let tilt = data
        .lines()
        .find(|l| l.ends_with("xy xz yz"))
        .expect("a tilt line");
    let xy: f64 = tilt.split_whitespace().next().unwrap().parse().unwrap();
    let expected = 1.0 * 6.0 * 0.03;
    assert!(
        (xy - expected).abs() < 1e-12,
        "xy = {xy}, γ̇ L_y t = {expected}"
    );
    // Every centre lies in the tilted cell: xlo + xy·(y − ylo)/L_y ≤ x < … + L_x.
    let atoms = read_lammps_data(&data).unwrap();
    let end = state.simulation.engine().particles();
    for (a, i) in atoms.iter().zip(0..) {
        let start = xy * a.pos.y / 6.0;
        assert!(a.pos.x >= start && a.pos.x < start + 6.0, "{:?}", a.pos);
        // The same sphere as in the box: x differs by whole periods only.
        let shift = (a.pos.x - end.pos[i].x) / 6.0;
        assert!((shift - shift.round()).abs() < 1e-12, "shift {shift}");
        assert_eq!((a.pos.y, a.pos.z), (end.pos[i].y, end.pos[i].z));
        assert_eq!(
            a.vel.to_array(),
            end.vel[i].to_array(),
            "lab-frame velocity"
        );
    }
    // Read back into the same box: wrapped into it, velocities as written.
    let back = text.replace(
        "kind = \"random\"\ncount = 60\ndiameter = 1.0\nmaterial = \"grain\"\nvelocity = { distribution = \"gaussian\", std = 0.5 }",
        "kind = \"lammps_data\"\nfile = \"out/final.data\"\ntypes = [\"grain\"]\nallow_overlaps = true",
    );
    assert_ne!(back, text);
    // The sheared state has contacts, hence overlaps, which a set refuses by default.
    let refused = build_in(
        dir.path(),
        "back.toml",
        &back.replace("allow_overlaps = true", ""),
    );
    let message = refused.unwrap_err().to_string();
    assert!(
        message.contains("overlaps a sphere placed before it"),
        "{message}"
    );
    let p = build_in(dir.path(), "back.toml", &back).unwrap().particles;
    for i in 0..p.len() {
        assert!(
            (p.pos[i] - end.pos[i]).abs().max_element() < 1e-12,
            "pos {i}"
        );
        assert_eq!(p.vel[i].to_array(), end.vel[i].to_array(), "vel {i}");
    }
}

/// A data file as LAMMPS writes one: comments, a Masses section, image flags, the
/// Velocities out of order.
const HAND_DATA: &str = "LAMMPS data file via write_data, version 2Aug2023, timestep = 1000

3 atoms
2 atom types

0.0 6.0 xlo xhi
0.0 6.0 ylo yhi
0.0 6.0 zlo zhi

Masses

1 1
2 1.5

Atoms # sphere

3 2 0.5 1.909859317102744 4.5 4.5 4.5 0 0 0
1 1 1.0 1.909859317102744 1.5 1.5 1.5 1 0 0
2 1 0.8 1.909859317102744e0 3.0 1.5 1.5   # a comment

Velocities

2 0 0.5 0 0 0 2.0
1 1.0 0 0 0 0 0
";

const TWO_GRAINS: &str = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 10

[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.0, 6.0, 6.0]
periodic = [true, true, true]
{shear}

[[materials]]
name = "grain"
density = 1.909859317102744

[[materials]]
name = "light"
density = 1.909859317102744

[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.8 }

{particles}
"#;

fn two_grains(shear: &str, particles: &str) -> String {
    TWO_GRAINS
        .replace("{shear}", shear)
        .replace("{particles}", particles)
}

#[test]
fn a_hand_written_data_file_maps_types_and_velocities_by_id() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.data"), HAND_DATA).unwrap();
    let set = r#"
[[particles]]
kind = "lammps_data"
file = "in.data"
types = ["grain", "light"]
"#;
    // Under shear too: velocities are taken as they are, no streaming profile added.
    for shear in ["", "shear = { rate = 1.0 }"] {
        let p = build_in(dir.path(), "s.toml", &two_grains(shear, set))
            .unwrap()
            .particles;
        assert_eq!(p.len(), 3);
        // File order is kept: ids 3, 1, 2.
        assert_eq!(p.material, vec![1, 0, 0]);
        assert_eq!(p.radius, vec![0.25, 0.5, 0.4]);
        assert_eq!(p.pos[1], DVec3::splat(1.5), "image flags are ignored");
        assert_eq!(p.vel[1], DVec3::new(1.0, 0.0, 0.0));
        assert_eq!(p.vel[2], DVec3::new(0.0, 0.5, 0.0));
        assert_eq!(p.omega[2], DVec3::new(0.0, 0.0, 2.0));
        assert_eq!(p.vel[0], DVec3::ZERO, "not listed: at rest");
        // m = ρ π d³/6: d = 1 and ρ = 6/π give m = 1.
        assert!((p.mass[1] - 1.0).abs() < 1e-15, "{}", p.mass[1]);
    }
}

#[test]
fn a_csv_file_gives_spheres_with_radius_and_material_columns() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("in.csv"),
        "id, x, y, z, radius, vx, vy, vz, wz, material\n\
         7, 1.5, 1.5, 1.5, 0.5, 1, 2, 3, 4, grain\n\
         \n\
         8, 4, 4, 4, 0.25, 0, 0, 0, 0, light\n",
    )
    .unwrap();
    let set = "[[particles]]\nkind = \"csv\"\nfile = \"in.csv\"\n";
    let p = build_in(dir.path(), "s.toml", &two_grains("", set))
        .unwrap()
        .particles;
    assert_eq!(p.len(), 2);
    assert_eq!(p.radius, vec![0.5, 0.25]);
    assert_eq!(p.material, vec![0, 1]);
    assert_eq!(p.pos[1], DVec3::splat(4.0));
    assert_eq!(p.vel[0], DVec3::new(1.0, 2.0, 3.0));
    assert_eq!(p.omega[0], DVec3::new(0.0, 0.0, 4.0));
    assert_eq!(p.vel[1], DVec3::ZERO);
    // A diameter column and the set's material key.
    std::fs::write(dir.path().join("d.csv"), "x,y,z,diameter\n3,3,3,1.5\n").unwrap();
    let set = "[[particles]]\nkind = \"csv\"\nfile = \"d.csv\"\nmaterial = \"light\"\n";
    let p = build_in(dir.path(), "s.toml", &two_grains("", set))
        .unwrap()
        .particles;
    assert_eq!((p.radius[0], p.material[0]), (0.75, 1));
}

/// Builds `two_grains` with a set reading `file` (written with `contents`); asserts an
/// [`Error::Invalid`] at `key` whose value starts with `value` and whose allowed text
/// contains `words`, in a message naming the scenario file.
fn assert_file_error(set: &str, file: &str, contents: &str, key: &str, value: &str, words: &str) {
    let dir = tempfile::tempdir().unwrap();
    if !contents.is_empty() {
        std::fs::write(dir.path().join(file), contents).unwrap();
    }
    let e = build_in(dir.path(), "bad.toml", &two_grains("", set)).unwrap_err();
    let message = e.to_string();
    assert!(message.contains("bad.toml: "), "{message}");
    match e {
        Error::Invalid { invalid, .. } => {
            assert_eq!(invalid.key, key, "{message}");
            assert!(invalid.value.starts_with(value), "{message}");
            assert!(invalid.allowed.contains(words), "{message}");
        }
        other => panic!("expected Error::Invalid, got {other}"),
    }
}

const DATA_SET: &str = r#"
[[particles]]
kind = "lammps_data"
file = "in.data"
types = ["grain", "light"]
"#;

fn data_error(contents: &str, value: &str, words: &str) {
    assert_file_error(
        DATA_SET,
        "in.data",
        contents,
        "particles[0].file",
        value,
        words,
    );
}

#[test]
fn bad_data_files_name_the_file_the_line_and_the_value() {
    data_error("", "\"in.data\"", "cannot be read");
    data_error(
        &HAND_DATA.replace("3 2 0.5", "3 5 0.5"),
        "\"in.data\" line 17: atom type 5",
        "types 1 to 2",
    );
    data_error(
        &HAND_DATA.replace("4.5 4.5 4.5", "4.5 nan 4.5"),
        "\"in.data\" line 17",
        "y = \"nan\": must be a finite number",
    );
    data_error(
        &HAND_DATA.replace("4.5 4.5 4.5", "4.5 4.5 13.5"),
        "\"in.data\" line 17: [4.5, 4.5, 13.5]",
        "within one period",
    );
    data_error(
        &HAND_DATA.replace("3.0 1.5 1.5", "2.0 1.5 1.5"),
        "\"in.data\" line 19",
        "overlaps a sphere placed before it",
    );
    data_error(
        &HAND_DATA.replace("3 atoms", "4 atoms"),
        "\"in.data\" line 3",
        "4 atoms declared, but the Atoms section lists 3",
    );
    data_error(
        &HAND_DATA.replace("3 atoms", "30000000 atoms"),
        "\"in.data\" line 15",
        "at most 20000000 spheres",
    );
    data_error(
        &HAND_DATA.replace("1 1 1.0 1.909859317102744", "1 1 1.0 2500"),
        "\"in.data\" line 18: density 2500",
        "differs from the density",
    );
    data_error(
        &HAND_DATA.replace("1 1.0 0 0 0 0 0", "9 1.0 0 0 0 0 0"),
        "\"in.data\" line 24",
        "id 9: no atom",
    );
    data_error(
        &HAND_DATA.replace("Atoms # sphere", "Atoms # atomic"),
        "\"in.data\" line 15",
        "only atom_style sphere",
    );
    assert_file_error(
        &DATA_SET.replace("\"light\"]", "\"sand\"]"),
        "in.data",
        HAND_DATA,
        "particles[0].types[1]",
        "\"sand\"",
        "unknown material",
    );
}

fn csv_error(contents: &str, value: &str, words: &str) {
    let set = "[[particles]]\nkind = \"csv\"\nfile = \"in.csv\"\nmaterial = \"grain\"\n";
    assert_file_error(set, "in.csv", contents, "particles[0].file", value, words);
}

#[test]
fn bad_csv_files_name_the_file_the_line_and_the_value() {
    csv_error("", "\"in.csv\"", "cannot be read");
    csv_error(
        "x,y,diameter\n1,1,1\n",
        "\"in.csv\" line 1",
        "no column \"z\"",
    );
    csv_error(
        "x,y,z\n1,1,1\n",
        "\"in.csv\" line 1",
        "no column \"diameter\"",
    );
    csv_error(
        "x,y,z,diameter,vxx\n1,1,1,1,0\n",
        "\"in.csv\" line 1",
        "column 5 \"vxx\": unknown",
    );
    csv_error(
        "x,y,z,diameter\n1,1,1,1\n3,3,inf,1\n",
        "\"in.csv\" line 3",
        "z = \"inf\": must be a finite number",
    );
    csv_error(
        "x,y,z,diameter\n1,1,1,1\n3,3,3\n",
        "\"in.csv\" line 3",
        "3 fields",
    );
    csv_error(
        "x,y,z,diameter\n1,-7,1,1\n",
        "\"in.csv\" line 2: [1, -7, 1]",
        "must lie inside the box",
    );
    csv_error(
        "x,y,z,diameter\n1,1,1,-1\n",
        "\"in.csv\" line 2: diameter -1",
        "must be > 0",
    );
    assert_file_error(
        "[[particles]]\nkind = \"csv\"\nfile = \"in.csv\"\nmaterial = \"grain\"\n",
        "in.csv",
        "x,y,z,diameter,material\n1,1,1,1,grain\n",
        "particles[0].material",
        "\"grain\"",
        "give the material in one place",
    );
    assert_file_error(
        "[[particles]]\nkind = \"csv\"\nfile = \"in.csv\"\n",
        "in.csv",
        "x,y,z,diameter,material\n1,1,1,1,sand\n",
        "particles[0].file",
        "\"in.csv\" line 2: material \"sand\"",
        "unknown material",
    );
}

/// Checks that every thermo column of the run in `dir` has a dimension, in the sidecar
/// too, and that every numeric key of summary.json has one in its `units`.
fn assert_units_complete(dir: &Path) {
    let thermo = std::fs::read_to_string(dir.join("thermo.csv")).unwrap();
    let columns: Vec<&str> = thermo.lines().next().unwrap().split(',').collect();
    let sidecar = std::fs::read_to_string(dir.join(THERMO_COLUMNS_FILE)).unwrap();
    let lines: Vec<&str> = sidecar.lines().collect();
    assert_eq!(lines[0], "column,dimension,description");
    assert_eq!(lines.len(), columns.len() + 1, "{sidecar}");
    for (column, line) in columns.iter().zip(&lines[1..]) {
        assert!(thermo_column(column).is_some(), "no entry for {column}");
        let mut fields = line.splitn(3, ',');
        assert_eq!(fields.next(), Some(*column));
        assert!(!fields.next().unwrap().is_empty(), "{line}");
        assert!(fields.next().unwrap().len() > 2, "{line}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let units = summary["units"].as_object().expect("a units object");
    fn holds_number(v: &serde_json::Value) -> bool {
        match v {
            serde_json::Value::Number(_) => true,
            serde_json::Value::Array(a) => a.iter().any(holds_number),
            serde_json::Value::Object(m) => m.values().any(holds_number),
            _ => false,
        }
    }
    for (key, value) in summary.as_object().unwrap() {
        if key == "units" || !holds_number(value) {
            continue;
        }
        let unit = units
            .get(key)
            .unwrap_or_else(|| panic!("no unit for {key}"));
        if let (Some(inner), true) = (value.as_object(), unit.is_object()) {
            for (k, v) in inner.iter().filter(|(_, v)| holds_number(v)) {
                assert!(unit.get(k).is_some(), "no unit for {key}.{k} = {v}");
            }
        } else {
            assert!(unit.is_string(), "{key}: {unit}");
        }
    }
}

#[test]
fn every_thermo_column_and_summary_key_of_both_engines_has_a_dimension() {
    let dir = tempfile::tempdir().unwrap();
    // Soft engine, walls reporting loads, a source and a sink, until_steady.
    let walled = GAS
        .replace("{run}", "until_steady = { average_time = 0.01 }")
        .replace("{shear}", "")
        .replace(
            "{particles}",
            &format!(
                "{RANDOM_SETS}\n[[walls]]\ntype = \"plane\"\nname = \"lid\"\nmaterial = \"grain\"\n\
                 point = [0.0, 0.0, 5.5]\nnormal = [0.0, 0.0, -1.0]\n\
                 [[sources]]\nname = \"feed\"\nregion = {{ lo = [0.0, 0.0, 3.5], hi = [6.0, 6.0, 5.4] }}\n\
                 rate = 1000.0\ndiameter = 0.9\nmaterial = \"grain\"\ninterval = 0.005\n\
                 [[sinks]]\nname = \"hole\"\nregion = {{ lo = [0.0, 0.0, 0.0], hi = [6.0, 6.0, 0.6] }}\n"
            ),
        );
    run(dir.path(), &walled);
    let thermo = std::fs::read_to_string(dir.path().join("out/thermo.csv")).unwrap();
    assert!(
        [
            "lid_fz",
            "feed_inserted",
            "feed_failed",
            "feed_mass",
            "hole_removed",
            "hole_mass"
        ]
        .iter()
        .all(|c| thermo.lines().next().unwrap().contains(c)),
        "{thermo}"
    );
    assert_units_complete(&dir.path().join("out"));
    let summary = std::fs::read_to_string(dir.path().join("out/summary.json")).unwrap();
    assert!(
        summary.contains("\"pressure_tensor\": \"M L^-1 T^-2\"")
            && summary.contains("\"mass_flow_rate\": \"M T^-1\""),
        "{summary}"
    );
    // Event-driven engine.
    let dir = tempfile::tempdir().unwrap();
    let hard = r#"
[run]
engine = "hard"
time = 2.0
seed = 1
[output]
thermo_interval = 0.02
[domain]
lo = [0.0, 0.0, 0.0]
hi = [8.0, 8.0, 8.0]
periodic = [true, true, true]
[[materials]]
name = "grain"
density = 1.909859317102744
[[particles]]
kind = "random"
count = 100
diameter = 1.0
material = "grain"
velocity = { distribution = "gaussian", std = 1.0 }
[hard]
operator = "smooth"
restitution = 0.9
"#;
    run(dir.path(), hard);
    assert_units_complete(&dir.path().join("out"));
}

/// A sphere resting on the floor presses into it (overlap m g / k): its `final.data` reads
/// back with `allow_overlaps`, not without; a centre past the wall is refused either way.
#[test]
fn a_state_pressed_into_a_wall_reads_back_with_allow_overlaps_only() {
    let dir = tempfile::tempdir().unwrap();
    let resting = r#"
[[particles]]
kind = "list"
material = "grain"
spheres = [ { pos = [3.0, 3.0, 0.5], diameter = 1.0 } ]
"#;
    let state = run(dir.path(), &gas(resting));
    let z = state.simulation.engine().particles().pos[0].z;
    assert!(z < 0.5 - 1e-6, "the sphere presses into the floor: z = {z}");
    let back = |extra: &str| {
        gas(&format!(
            "[[particles]]\nkind = \"lammps_data\"\nfile = \"out/final.data\"\ntypes = [\"grain\"]\n{extra}"
        ))
    };
    let refused = build_in(dir.path(), "back.toml", &back("")).unwrap_err();
    assert!(
        refused.to_string().contains("crosses the wall"),
        "{refused}"
    );
    let p = build_in(dir.path(), "back.toml", &back("allow_overlaps = true"))
        .unwrap()
        .particles;
    assert_eq!(p.pos[0].z, z);
    // A centre on the floor is no soft run's state.
    let data = std::fs::read_to_string(dir.path().join("out").join(FINAL_DATA_FILE)).unwrap();
    let z_text = format!("{z}");
    assert!(data.contains(&z_text), "the data file holds z = {z_text}");
    let below = data.replace(&z_text, "0.0");
    std::fs::write(dir.path().join("out").join(FINAL_DATA_FILE), below).unwrap();
    let refused = build_in(dir.path(), "back.toml", &back("allow_overlaps = true")).unwrap_err();
    assert!(
        refused
            .to_string()
            .contains("its centre lies on or past the wall"),
        "{refused}"
    );
}
