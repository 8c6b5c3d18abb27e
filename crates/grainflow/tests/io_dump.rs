//! LAMMPS dump files for OVITO, read back.

use glam::DVec3;
use grainflow::domain::LeesEdwards;
use grainflow::io::dump::write_lammps_dump;
use grainflow::measure::per_sphere::SphereFields;
use grainflow::{Domain, Particles};

fn sample() -> Particles {
    let mut p = Particles::default();
    for i in 0..4 {
        let x = i as f64;
        p.push(
            DVec3::new(0.5 + 2.0 * x, 1.0 / 7.0 + x, 0.3),
            DVec3::new(-x, 1e-9, 0.1),
            0.5,
            1000.0,
            (i % 3) as u16,
        );
        p.omega[i] = DVec3::new(0.0, x, -x);
        p.force[i] = DVec3::new(1.0, 2.0, 3.0) * x;
        p.torque[i] = DVec3::new(-0.25, 0.5, 0.125) * x;
    }
    p
}

struct Frame {
    step: u64,
    count: usize,
    box_header: String,
    bounds: Vec<Vec<f64>>,
    columns: Vec<String>,
    atoms: Vec<Vec<f64>>,
}

fn read_frame(text: &str) -> Frame {
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "ITEM: TIMESTEP");
    assert_eq!(lines[2], "ITEM: NUMBER OF ATOMS");
    assert!(lines[4].starts_with("ITEM: BOX BOUNDS"));
    let numbers =
        |l: &str| -> Vec<f64> { l.split_whitespace().map(|v| v.parse().unwrap()).collect() };
    let columns: Vec<String> = lines[8]
        .strip_prefix("ITEM: ATOMS ")
        .unwrap()
        .split_whitespace()
        .map(String::from)
        .collect();
    Frame {
        step: lines[1].parse().unwrap(),
        count: lines[3].parse().unwrap(),
        box_header: lines[4].to_string(),
        bounds: lines[5..8].iter().map(|l| numbers(l)).collect(),
        columns,
        atoms: lines[9..].iter().map(|l| numbers(l)).collect(),
    }
}

#[test]
fn orthogonal_box_dump_round_trips() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dump.000000100.lammpstrj");
    let p = sample();
    let d = Domain::new(
        DVec3::new(-1.0, 0.0, 0.0),
        DVec3::new(9.0, 5.0, 2.0),
        [true, true, false],
        0,
    );
    let fields = SphereFields {
        contacts: vec![3, 0, 1, 2],
        pressure_volume: None,
    };
    write_lammps_dump(&path, &p, &d, 100, &fields).unwrap();
    let f = read_frame(&std::fs::read_to_string(&path).unwrap());

    assert_eq!(f.step, 100);
    assert_eq!(f.count, 4);
    assert_eq!(f.box_header, "ITEM: BOX BOUNDS pp pp ff");
    assert_eq!(
        f.bounds,
        vec![vec![-1.0, 9.0], vec![0.0, 5.0], vec![0.0, 2.0]]
    );
    let expected_columns =
        "id type radius x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz contacts";
    assert_eq!(f.columns.join(" "), expected_columns);
    assert_eq!(f.atoms.len(), 4);
    for (i, atom) in f.atoms.iter().enumerate() {
        let mut expected = vec![(i + 1) as f64, f64::from(p.material[i]) + 1.0, p.radius[i]];
        for v in [p.pos[i], p.vel[i], p.omega[i], p.force[i], p.torque[i]] {
            expected.extend(v.to_array());
        }
        expected.push([3.0, 0.0, 1.0, 2.0][i]);
        assert_eq!(*atom, expected, "atom {i}");
    }
}

#[test]
fn sheared_box_writes_the_offset_as_xy_tilt() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dump.lammpstrj");
    let mut d = Domain::new(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(11.0, 7.0, 4.0),
        [true; 3],
        0,
    );
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: 1.0,
        offset: 3.25,
    });
    write_lammps_dump(&path, &sample(), &d, 7, &SphereFields::default()).unwrap();
    let f = read_frame(&std::fs::read_to_string(&path).unwrap());
    assert_eq!(f.box_header, "ITEM: BOX BOUNDS xy xz yz pp pp pp");
    // LAMMPS triclinic: xlo_bound = xlo + min(0, xy, xz, xy + xz), xhi_bound = xhi + max(…).
    assert_eq!(f.bounds[0], [1.0, 11.0 + 3.25, 3.25]);
    assert_eq!(f.bounds[1], [2.0, 7.0, 0.0]);
    assert_eq!(f.bounds[2], [3.0, 4.0, 0.0]);
    // A reader recovers the rectangular box by undoing the bounding-box shift.
    let xy = f.bounds[0][2];
    let xlo = f.bounds[0][0] - 0.0f64.min(xy);
    let xhi = f.bounds[0][1] - 0.0f64.max(xy);
    assert_eq!((xlo, xhi), (1.0, 11.0));
}

#[test]
fn empty_dump_has_no_atom_lines() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.lammpstrj");
    let d = Domain::new(DVec3::ZERO, DVec3::ONE, [true; 3], 0);
    write_lammps_dump(
        &path,
        &Particles::default(),
        &d,
        0,
        &SphereFields::default(),
    )
    .unwrap();
    let f = read_frame(&std::fs::read_to_string(&path).unwrap());
    assert_eq!(f.count, 0);
    assert!(f.atoms.is_empty());
}
