//! LAMMPS itself reads what grainflow writes for it: the `lmp` binary reads `final.data`
//! (`read_data`) and a dump frame of a sheared run (`read_dump … box yes`) and writes them
//! back (`write_data`); positions, velocities and the tilted cell come back unchanged. And
//! grainflow reads the dump LAMMPS writes (`write_dump … custom`).
//!
//! LAMMPS is a requirement of the test suite (`.ci/run` installs Debian's `lammps`): without
//! `lmp` this test fails and says so. `GRAINFLOW_LMP` names another binary.

use grainflow::io::dump_reader::read_lammps_dump;
use grainflow::io::lammps_data::{read_lammps_data, DataAtom, FINAL_DATA_FILE};
use grainflow::run::{execute, RunOptions};
use grainflow::scenario::changes::physics_fingerprint;
use grainflow::scenario::Scenario;
use std::collections::HashMap;
use std::path::Path;
use std::process::Command;

/// The simple-shear example cut to strain 0.7 (the offset 5.6 is written as the tilt
/// 5.6 − L_x = −2.4), with a dump frame at the end.
fn sheared_run(out: &Path) {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/simple-shear.toml");
    let text = std::fs::read_to_string(&example)
        .unwrap()
        .replace("time = 5.0 ", "time = 0.7 ")
        .replace(
            "snapshot_interval = 0.25",
            "snapshot_interval = 0.35\nformats = [\"dump\"]",
        );
    assert!(text.contains("time = 0.7 ") && text.contains("\"dump\""));
    let scenario = Scenario::parse(&text, &example).unwrap();
    let options = RunOptions {
        out_dir: out.into(),
        resume: false,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    };
    execute(
        scenario.build().unwrap(),
        physics_fingerprint(&scenario),
        options,
    )
    .unwrap();
}

/// Runs `lmp` on `script` in `dir`; panics with LAMMPS' output when it fails.
fn lammps(dir: &Path, script: &str) {
    std::fs::write(dir.join("in.roundtrip"), script).unwrap();
    let lmp = std::env::var("GRAINFLOW_LMP").unwrap_or_else(|_| "lmp".into());
    let output = Command::new(&lmp)
        .args(["-in", "in.roundtrip", "-log", "none"])
        .current_dir(dir)
        .output()
        .unwrap_or_else(|e| {
            panic!(
                "cannot run LAMMPS (`{lmp}`: {e}): this test needs it; install it \
                 (Debian/Ubuntu: `apt-get install lammps`, which .ci/run does) or point \
                 GRAINFLOW_LMP at an `lmp` binary"
            )
        });
    assert!(
        output.status.success(),
        "LAMMPS failed:\n{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
}

/// The box of a data file: xlo xhi ylo yhi zlo zhi xy xz yz.
fn data_box(text: &str) -> [f64; 9] {
    let mut b = [0.0; 9];
    for line in text.lines() {
        let words: Vec<&str> = line.split_whitespace().collect();
        let at = match words.as_slice() {
            [_, _, "xlo", "xhi"] => 0,
            [_, _, "ylo", "yhi"] => 2,
            [_, _, "zlo", "zhi"] => 4,
            [_, _, _, "xy", "xz", "yz"] => 6,
            _ => continue,
        };
        let n = if at == 6 { 3 } else { 2 };
        for k in 0..n {
            b[at + k] = words[k].parse().unwrap();
        }
    }
    b
}

/// Atoms by id of a LAMMPS dump frame: position and velocity (read by column name), and
/// its box as [`data_box`] gives it (LAMMPS' bounding-box form turned back into lo/hi).
fn dump_frame(text: &str) -> (HashMap<u64, [f64; 6]>, [f64; 9]) {
    let lines: Vec<&str> = text.lines().collect();
    let bounds = lines
        .iter()
        .position(|l| l.starts_with("ITEM: BOX BOUNDS"))
        .unwrap();
    let row = |k: usize| -> Vec<f64> {
        lines[bounds + 1 + k]
            .split_whitespace()
            .map(|w| w.parse().unwrap())
            .collect()
    };
    let (x, y, z) = (row(0), row(1), row(2));
    let (xy, xz, yz) = (x[2], y[2], z[2]);
    // LAMMPS' dump bounds are those of the tilted cell's bounding box.
    let xlo = x[0] - [0.0, xy, xz, xy + xz].into_iter().fold(0.0, f64::min);
    let xhi = x[1] - [0.0, xy, xz, xy + xz].into_iter().fold(0.0, f64::max);
    let ylo = y[0] - yz.min(0.0);
    let yhi = y[1] - yz.max(0.0);
    let cell = [xlo, xhi, ylo, yhi, z[0], z[1], xy, xz, yz];
    let header = lines
        .iter()
        .position(|l| l.starts_with("ITEM: ATOMS"))
        .unwrap();
    let names: Vec<&str> = lines[header].split_whitespace().skip(2).collect();
    let col = |n: &str| names.iter().position(|c| *c == n).unwrap();
    let wanted = ["x", "y", "z", "vx", "vy", "vz"].map(col);
    let atoms = lines[header + 1..]
        .iter()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (
                w[col("id")].parse().unwrap(),
                wanted.map(|c| w[c].parse().unwrap()),
            )
        })
        .collect();
    (atoms, cell)
}

fn assert_same_atoms(
    what: &str,
    back: &[DataAtom],
    expected: &HashMap<u64, [f64; 6]>,
    box_size: f64,
) {
    assert_eq!(back.len(), expected.len(), "{what}: atom count");
    for a in back {
        let e = expected[&a.id];
        for (k, (got, want)) in a
            .pos
            .to_array()
            .iter()
            .chain(&a.vel.to_array())
            .zip(e)
            .enumerate()
        {
            // LAMMPS maps positions through the cell's fractional coordinates: ulp-level
            // differences, nothing more.
            let scale = if k < 3 { box_size } else { want.abs().max(1.0) };
            assert!(
                (got - want).abs() <= 1e-12 * scale,
                "{what}: atom {} component {k}: {got} back, {want} written",
                a.id
            );
        }
    }
}

fn assert_same_box(what: &str, got: [f64; 9], want: [f64; 9]) {
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * 8.06,
            "{what}: box entry {k}: {g} back, {w} written"
        );
    }
}

#[test]
fn lammps_reads_back_the_data_file_and_the_dump_of_a_sheared_run() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    sheared_run(&out);
    let dump = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("dump."))
        .max()
        .unwrap();
    let step: u64 = dump.split('.').nth(1).unwrap().parse().unwrap();
    assert_eq!(step, 7000, "the last frame is the end state");
    lammps(
        dir.path(),
        &format!(
            "units lj\natom_style sphere\nboundary p p p\n\
             read_data out/{FINAL_DATA_FILE}\nwrite_data data_back.data nocoeff\n\
             read_dump out/{dump} {step} x y z vx vy vz box yes replace yes\n\
             write_data dump_back.data nocoeff\n\
             clear\natom_style sphere\nboundary p p p\nread_data out/{FINAL_DATA_FILE}\n\
             write_dump all custom lmp.dump id type radius x y z vx vy vz omegax omegay omegaz \
             modify format float %.17g\n"
        ),
    );
    let written = std::fs::read_to_string(out.join(FINAL_DATA_FILE)).unwrap();
    let (frame, frame_box) = dump_frame(&std::fs::read_to_string(out.join(&dump)).unwrap());
    let tilt = data_box(&written)[6];
    assert!(
        tilt < -2.0 && tilt > -4.03,
        "a tilt reduced to [−L_x/2, L_x/2]: {tilt}"
    );
    assert_same_box("dump box", frame_box, data_box(&written));
    let expected: HashMap<u64, [f64; 6]> = read_lammps_data(&written)
        .unwrap()
        .iter()
        .map(|a| {
            let (p, v) = (a.pos.to_array(), a.vel.to_array());
            (a.id, [p[0], p[1], p[2], v[0], v[1], v[2]])
        })
        .collect();
    for (name, atoms, cell) in [
        ("data_back.data", &expected, data_box(&written)),
        ("dump_back.data", &frame, frame_box),
    ] {
        let text = std::fs::read_to_string(dir.path().join(name)).unwrap();
        assert_same_box(name, data_box(&text), cell);
        assert_same_atoms(name, &read_lammps_data(&text).unwrap(), atoms, 8.06);
    }
    // grainflow reads the dump LAMMPS writes (`kind = "lammps_dump"`): the state of the
    // data file it was given, radius and spin included.
    let lmp_dump = std::fs::read_to_string(dir.path().join("lmp.dump")).unwrap();
    let read = read_lammps_dump(&lmp_dump, None).unwrap();
    let data = read_lammps_data(&written).unwrap();
    assert_eq!(read.len(), data.len());
    for (got, want) in read.iter().zip(&data) {
        assert_eq!((got.id, got.atom_type), (want.id, want.atom_type));
        assert_eq!(got.diameter, want.diameter, "atom {}", want.id);
        for (g, w) in [
            (got.pos, want.pos),
            (got.vel, want.vel),
            (got.omega, want.omega),
        ] {
            assert!(
                (g - w).abs().max_element() <= 1e-12 * 8.06,
                "atom {}: {g} read, {w} written",
                want.id
            );
        }
    }
}
