//! The sheared cell in the outputs: the LAMMPS dump's tilt in [−L_x/2, L_x/2] with the
//! spheres inside the tilted cell, a whole strain written as tilt 0, and the cell outline
//! written with every snapshot of a sheared run.

mod common;

use common::run_into_temp;
use glam::DVec3;
use grainflow::domain::LeesEdwards;
use grainflow::io::dump::write_lammps_dump;
use grainflow::measure::per_sphere::SphereFields;
use grainflow::{Domain, Particles};
use std::path::Path;

fn sheared(offset: f64) -> Domain {
    let mut d = Domain::new(
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(11.0, 7.0, 4.0),
        [true; 3],
        0,
    );
    d.lees_edwards = Some(LeesEdwards {
        shear_rate: 1.0,
        offset,
    });
    d
}

/// Spheres spread over the rectangular box [1, 11) × [2, 7) × [3, 4).
fn spheres() -> Particles {
    let mut p = Particles::default();
    for i in 0..20 {
        let x = DVec3::new(1.0 + 0.49 * i as f64, 2.0 + 0.24 * i as f64, 3.5);
        p.push(x, DVec3::new(0.1 * i as f64, 0.0, 0.0), 0.1, 1.0, 0);
    }
    p
}

/// (box bound lines, atom x y z) of a written frame.
fn read(path: &Path) -> (Vec<Vec<f64>>, Vec<DVec3>) {
    let text = std::fs::read_to_string(path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let numbers =
        |l: &str| -> Vec<f64> { l.split_whitespace().map(|v| v.parse().unwrap()).collect() };
    let bounds = lines[5..8].iter().map(|l| numbers(l)).collect();
    let atoms = lines[9..]
        .iter()
        .map(|l| {
            let v = numbers(l);
            DVec3::new(v[3], v[4], v[5])
        })
        .collect();
    (bounds, atoms)
}

#[test]
fn the_tilt_is_reduced_to_half_a_period_and_the_spheres_lie_in_that_cell() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dump.lammpstrj");
    // Offset 7.5 of L_x = 10: the same lattice as tilt −2.5, which LAMMPS accepts.
    let p = spheres();
    write_lammps_dump(&path, &p, &sheared(7.5), 1, &SphereFields::default()).unwrap();
    let (bounds, atoms) = read(&path);
    assert_eq!(bounds[0], [1.0 - 2.5, 11.0, -2.5]);
    let tilt = bounds[0][2];
    assert!(tilt.abs() <= 5.0);
    for (k, x) in atoms.iter().enumerate() {
        let start = 1.0 + tilt * (x.y - 2.0) / 5.0;
        assert!(
            x.x >= start && x.x < start + 10.0,
            "sphere {k} at {x} outside the cell"
        );
        // Moved by whole periods only.
        let shift = (x.x - p.pos[k].x) / 10.0;
        assert_eq!(shift, shift.round(), "sphere {k}");
        assert_eq!((x.y, x.z), (p.pos[k].y, p.pos[k].z));
    }
    assert!(
        atoms.iter().zip(&p.pos).any(|(a, b)| a.x != b.x),
        "some sphere moved"
    );
}

#[test]
fn a_whole_strain_is_written_as_tilt_zero() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dump.lammpstrj");
    for offset in [10.0 - 1e-13, 20.0 + 1e-13, 0.0] {
        write_lammps_dump(
            &path,
            &spheres(),
            &sheared(offset),
            1,
            &SphereFields::default(),
        )
        .unwrap();
        let (bounds, _) = read(&path);
        assert_eq!(bounds[0], [1.0, 11.0, 0.0], "offset {offset}");
    }
}

#[test]
fn a_sheared_run_writes_the_cell_outline_with_every_snapshot() {
    let text = r#"
[run]
engine = "soft"
timestep = 1e-4
steps = 30
skin = 0.2
seed = 3
[output]
thermo_every = 10
snapshot_every = 10
formats = ["vtk"]
[domain]
lo = [0.0, 0.0, 0.0]
hi = [6.6, 6.6, 6.6]
periodic = [true, true, true]
shear = { rate = 100.0 }
[[materials]]
name = "m"
density = 1.909859317102744
[[interactions]]
normal = { model = "linear", stiffness = 2e5, restitution = 0.7 }
tangential = { model = "coulomb", stiffness = 57142.857, damping = 0.0, friction = 0.5 }
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.1
diameter = 1.0
material = "m"
"#;
    let dir = run_into_temp(text);
    let pvd = std::fs::read_to_string(dir.path().join("box.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 4, "{pvd}");
    assert!(pvd.contains("file=\"box.000000003.vtu\""));
    // After 30 steps of γ̇ = 100 the top face has moved by γ̇ L_y t = 100 · 6.6 · 3e-3.
    let last = std::fs::read_to_string(dir.path().join("box.000000003.vtu")).unwrap();
    let first = std::fs::read_to_string(dir.path().join("box.000000000.vtu")).unwrap();
    assert_ne!(last, first);
    let offset = 100.0 * 6.6 * 3e-3;
    let want = format!("{} 6.6 0", offset);
    let near = last.lines().any(|l| {
        let v: Vec<f64> = l
            .split_whitespace()
            .filter_map(|x| x.parse().ok())
            .collect();
        v.len() == 3 && (v[0] - offset).abs() < 1e-9 && v[1] == 6.6 && v[2] == 0.0
    });
    assert!(near, "no corner at {want} in {last}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("box.vtu")).unwrap(),
        last
    );
}
