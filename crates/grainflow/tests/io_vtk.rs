//! ParaView output read back as text.

use glam::DVec3;
use grainflow::domain::LeesEdwards;
use grainflow::io::numbered_file_name;
use grainflow::io::vtk::{write_box_vtu, write_vtu, PvdCollection};
use grainflow::measure::per_sphere::SphereFields;
use grainflow::{Domain, Particles};

fn sample() -> Particles {
    let mut p = Particles::default();
    for i in 0..5 {
        let x = i as f64;
        p.push(
            DVec3::new(0.1 + x, 1.0 / 3.0 + 0.5 * x, 2.0 - 0.3 * x),
            DVec3::new(1e-7 * x, -2.5, 1.0 / (x + 1.0)),
            0.5 + 0.01 * x,
            2500.0,
            (i % 2) as u16,
        );
        p.omega[i] = DVec3::new(x, -x, 0.125);
        p.force[i] = DVec3::new(3.0e4 * x, 0.0, -9.81);
    }
    p
}

fn domain(sheared: bool) -> Domain {
    let mut d = Domain::new(
        DVec3::ZERO,
        DVec3::new(10.0, 8.0, 6.0),
        [true, true, false],
        0,
    );
    if sheared {
        d.lees_edwards = Some(LeesEdwards {
            shear_rate: 0.5,
            offset: 2.5,
        });
    }
    d
}

/// The values of the `DataArray` called `name`, and its `NumberOfComponents`.
fn data_array(text: &str, name: &str) -> (Vec<f64>, usize) {
    let start = text
        .find(&format!("Name=\"{name}\""))
        .unwrap_or_else(|| panic!("no DataArray {name}"));
    let tag_start = text[..start].rfind("<DataArray").unwrap();
    let tag_end = start + text[start..].find('>').unwrap();
    let tag = &text[tag_start..tag_end];
    let components = tag
        .split("NumberOfComponents=\"")
        .nth(1)
        .map_or(1, |rest| rest[..rest.find('"').unwrap()].parse().unwrap());
    let body_end = tag_end + text[tag_end..].find("</DataArray>").unwrap();
    let values = text[tag_end + 1..body_end]
        .split_whitespace()
        .map(|v| v.parse().unwrap())
        .collect();
    (values, components)
}

fn attribute(text: &str, name: &str) -> String {
    let rest = text.split(&format!("{name}=\"")).nth(1).unwrap();
    rest[..rest.find('"').unwrap()].to_string()
}

fn flat(vectors: &[DVec3]) -> Vec<f64> {
    vectors.iter().flat_map(|v| v.to_array()).collect()
}

#[test]
fn vtu_holds_the_particle_state_exactly() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("snapshot.vtu");
    let p = sample();
    write_vtu(&path, &p, &domain(false), 0.75, &SphereFields::default()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();

    assert!(text.starts_with("<?xml"));
    assert!(text.contains("type=\"UnstructuredGrid\""));
    assert_eq!(attribute(&text, "NumberOfPoints"), "5");
    assert_eq!(attribute(&text, "NumberOfCells"), "5");
    assert_eq!(data_array(&text, "position"), (flat(&p.pos), 3));
    assert_eq!(data_array(&text, "velocity"), (flat(&p.vel), 3));
    assert_eq!(data_array(&text, "omega"), (flat(&p.omega), 3));
    assert_eq!(data_array(&text, "force"), (flat(&p.force), 3));
    assert_eq!(data_array(&text, "radius"), (p.radius.clone(), 1));
    let diameters: Vec<f64> = p.radius.iter().map(|r| 2.0 * r).collect();
    assert_eq!(data_array(&text, "diameter").0, diameters);
    assert_eq!(data_array(&text, "material").0, [0.0, 1.0, 0.0, 1.0, 0.0]);
    assert_eq!(data_array(&text, "id").0, [0.0, 1.0, 2.0, 3.0, 4.0]);
    assert_eq!(data_array(&text, "types").0, [1.0; 5]);
    assert_eq!(data_array(&text, "offsets").0, [1.0, 2.0, 3.0, 4.0, 5.0]);
    assert_eq!(data_array(&text, "TimeValue").0, [0.75]);
    assert!(!text.contains("velocity_fluctuation"));
}

#[test]
fn sheared_vtu_adds_the_velocity_fluctuation() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("snapshot.vtu");
    let p = sample();
    let d = domain(true);
    write_vtu(&path, &p, &d, 1.0, &SphereFields::default()).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let expected: Vec<DVec3> = p
        .pos
        .iter()
        .zip(&p.vel)
        .map(|(x, v)| *v - DVec3::new(0.5 * (x.y - 4.0), 0.0, 0.0))
        .collect();
    let (values, components) = data_array(&text, "velocity_fluctuation");
    assert_eq!(components, 3);
    for (got, want) in values.iter().zip(flat(&expected)) {
        assert!((got - want).abs() < 1e-12, "{got} vs {want}");
    }
    assert_eq!(data_array(&text, "shear_offset").0, [2.5]);
}

#[test]
fn empty_snapshot_is_valid() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.vtu");
    write_vtu(
        &path,
        &Particles::default(),
        &domain(false),
        0.0,
        &SphereFields::default(),
    )
    .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(attribute(&text, "NumberOfPoints"), "0");
    assert!(data_array(&text, "position").0.is_empty());
}

#[test]
fn box_outline_is_the_sheared_cell() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("box.vtu");
    write_box_vtu(&path, &domain(true)).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(attribute(&text, "NumberOfPoints"), "8");
    assert_eq!(attribute(&text, "NumberOfCells"), "12");
    let (corners, _) = data_array(&text, "position");
    let corners: Vec<[f64; 3]> = corners.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    for expected in [
        [0.0, 0.0, 0.0],
        [10.0, 0.0, 6.0],
        [2.5, 8.0, 0.0],
        [12.5, 8.0, 6.0],
    ] {
        assert!(
            corners.contains(&expected),
            "{expected:?} not in {corners:?}"
        );
    }
    // Every edge joins corners differing along exactly one cell vector.
    let (connectivity, _) = data_array(&text, "connectivity");
    assert_eq!(connectivity.len(), 24);
    for pair in connectivity.chunks(2) {
        let (a, b) = (pair[0] as usize, pair[1] as usize);
        assert_eq!((a ^ b).count_ones(), 1, "edge {a}-{b}");
    }
    assert_eq!(data_array(&text, "types").0, [3.0; 12]);
}

#[test]
fn pvd_lists_every_snapshot() {
    let dir = tempfile::tempdir().unwrap();
    let pvd = dir.path().join("snapshots.pvd");
    let mut collection = PvdCollection::new();
    let p = sample();
    let times = [0.0, 0.1, 0.2 + 1e-17, 1.0 / 3.0];
    for (k, &t) in times.iter().enumerate() {
        let name = numbered_file_name("snapshot", 100 * k as u64, "vtu");
        write_vtu(
            &dir.path().join(&name),
            &p,
            &domain(false),
            t,
            &SphereFields::default(),
        )
        .unwrap();
        collection.add(&pvd, t, &name).unwrap();
        let text = std::fs::read_to_string(&pvd).unwrap();
        assert_eq!(text.matches("<DataSet").count(), k + 1);
    }
    let text = std::fs::read_to_string(&pvd).unwrap();
    assert!(text.contains("type=\"Collection\""));
    let entries: Vec<(f64, String)> = text
        .lines()
        .filter(|l| l.starts_with("<DataSet"))
        .map(|l| {
            (
                attribute(l, "timestep").parse().unwrap(),
                attribute(l, "file"),
            )
        })
        .collect();
    assert_eq!(entries.len(), times.len());
    for (k, (t, file)) in entries.iter().enumerate() {
        assert_eq!(*t, times[k]);
        assert_eq!(*file, format!("snapshot.{:09}.vtu", 100 * k));
        assert!(dir.path().join(file).exists());
    }
    assert_eq!(collection.entries().len(), times.len());
}
