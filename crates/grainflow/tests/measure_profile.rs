//! Coarse-grained profiles (measure::profile, `[output.profile]`): the solid fraction of a
//! lattice at rest is flat and equal to the box's, a linear velocity field comes back
//! slab by slab, and the line-split contact stress sums to the box's contact stress.

mod common;

use common::{run_into_temp, SETTLED_COLUMN};
use glam::DVec3;
use grainflow::measure::profile::{Grid, ProfileFrame};
use grainflow::measure::stress::entry;
use grainflow::scenario::Scenario;
use grainflow::{Domain, Particles, Simulation};
use std::path::Path;

/// `n³` spheres of diameter 1 on a simple-cubic lattice of spacing `a` in a periodic box,
/// shifted by 0.3 a along every axis so that each sphere straddles a slab face.
fn lattice(n: usize, a: f64) -> (Particles, Domain) {
    let l = n as f64 * a;
    let d = Domain::new(DVec3::ZERO, DVec3::splat(l), [true; 3], 0);
    let mut p = Particles::default();
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                let x = (DVec3::new(i as f64, j as f64, k as f64) + 0.3) * a;
                p.push(x, DVec3::ZERO, 0.5, 1.0, 0);
            }
        }
    }
    (p, d)
}

#[test]
fn a_lattice_at_rest_has_a_flat_solid_fraction_equal_to_the_box() {
    let (p, d) = lattice(6, 1.25);
    let box_fraction = p.solid_volume() / d.volume();
    for (axis, bins) in [(2, 6), (0, 3), (1, 6)] {
        let f = ProfileFrame::measure(&p, &d, &Grid::along(&d, axis, bins), &[]);
        assert_eq!(f.solid_fraction.len(), bins);
        for (b, phi) in f.solid_fraction.iter().enumerate() {
            assert!(
                (phi - box_fraction).abs() < 1e-12 * box_fraction,
                "axis {axis} slab {b}: {phi} vs {box_fraction}"
            );
        }
        assert!(f.temperature.iter().all(|&t| t == 0.0));
    }
}

#[test]
fn a_linear_velocity_profile_comes_back_slab_by_slab() {
    let (mut p, d) = lattice(6, 1.25);
    let rate = 0.8;
    let zc = d.centre().z;
    for i in 0..p.len() {
        p.vel[i] = DVec3::new(rate * (p.pos[i].z - zc), 0.1, 0.0);
    }
    let slabs = Grid::along(&d, 2, 6);
    let f = ProfileFrame::measure(&p, &d, &slabs, &[]);
    for b in 0..6 {
        // Slab b holds the layer at z = (b + 0.3) a.
        let want = rate * ((b as f64 + 0.3) * 1.25 - zc);
        assert!((f.velocity[b].x - want).abs() < 1e-12, "slab {b}");
        assert!((f.velocity[b].y - 0.1).abs() < 1e-15);
        // Each layer moves as a whole: no temperature about the local mean.
        assert!(
            f.temperature[b] < 1e-28,
            "slab {b}: T = {}",
            f.temperature[b]
        );
    }
}

fn column() -> String {
    SETTLED_COLUMN.replace(
        "{output}",
        "thermo_every = 500\nsnapshot_every = 0\nprofile = { axis = \"z\", bins = 7, every = 500 }",
    )
}

#[test]
fn the_line_split_contact_stress_sums_to_the_box_contact_stress() {
    let scenario = Scenario::parse(&column(), Path::new("column.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    assert!(!sim.contacts().is_empty(), "the column is compressed");
    // The floor's contacts are among the segments, starting on the floor.
    let segments = grainflow::measure::profile::contact_segments(&sim);
    let on_floor = segments.iter().filter(|s| s.start.z == 0.0).count();
    assert_eq!(on_floor, 16, "one per sphere of the bottom layer");
    assert_eq!(segments.len(), sim.contacts().len() + on_floor);
    let slabs = Grid::along(sim.domain(), 2, 7);
    let frame = ProfileFrame::of(&sim, &slabs);
    let total = sim.sample().pressure.contact;
    assert!(entry(&total, 2, 2) > 0.0);
    for i in 0..3 {
        for j in 0..3 {
            let sum: f64 = frame.contact.iter().map(|m| entry(m, i, j)).sum::<f64>() / 7.0;
            let want = entry(&total, i, j);
            assert!(
                (sum - want).abs() <= 1e-12 * entry(&total, 2, 2),
                "({i},{j}): {sum} vs {want}"
            );
        }
    }
    // Under gravity the vertical contact stress grows with depth: highest in the bottom slab.
    let pzz: Vec<f64> = frame.contact.iter().map(|m| entry(m, 2, 2)).collect();
    assert!(pzz[0] > pzz[3], "{pzz:?}");
}

#[test]
fn a_lattice_at_rest_has_the_box_solid_fraction_in_every_grid_cell() {
    // One lattice site per cell, each sphere straddling three cell faces: every cell
    // holds the same pieces, so the product split gives the box's fraction everywhere.
    let (p, d) = lattice(6, 1.25);
    let box_fraction = p.solid_volume() / d.volume();
    let f = ProfileFrame::measure(&p, &d, &Grid::of(&d, [6, 6, 6]), &[]);
    assert_eq!(f.solid_fraction.len(), 216);
    for (c, phi) in f.solid_fraction.iter().enumerate() {
        assert!((phi - box_fraction).abs() < 1e-12, "cell {c}: {phi}");
    }
    // A coarser grid: whole sites per cell, the same fraction.
    let f = ProfileFrame::measure(&p, &d, &Grid::of(&d, [3, 2, 1]), &[]);
    for phi in &f.solid_fraction {
        assert!((phi - box_fraction).abs() < 1e-12, "{phi}");
    }
}

#[test]
fn a_grid_recovers_a_velocity_field_varying_along_two_axes() {
    let (mut p, d) = lattice(6, 1.25);
    for i in 0..p.len() {
        let x = p.pos[i];
        p.vel[i] = DVec3::new(0.5 * x.z, -0.25 * x.x, 0.0);
    }
    let grid = Grid::of(&d, [3, 1, 6]);
    let f = ProfileFrame::measure(&p, &d, &grid, &[]);
    for c in 0..grid.len() {
        // A cell of 2a × 6a × a holds two x layers, 0.3 a and 1.3 a above its lower face
        // (mean 0.8 a, 0.2 a below its centre), and one z layer 0.2 a below its centre.
        let centre = grid.centre(c);
        let (x_mean, z) = (centre.x - 0.2 * 1.25, centre.z - 0.2 * 1.25);
        let want = DVec3::new(0.5 * z, -0.25 * x_mean, 0.0);
        assert!(
            (f.velocity[c] - want).length() < 1e-12,
            "cell {c}: {} vs {want}",
            f.velocity[c]
        );
    }
}

#[test]
fn the_grid_line_split_sums_to_the_box_contact_stress() {
    let scenario = Scenario::parse(&column(), Path::new("column.toml")).unwrap();
    let mut sim = Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    let grid = Grid::of(sim.domain(), [2, 3, 7]);
    let frame = ProfileFrame::of(&sim, &grid);
    let total = sim.sample().pressure.contact;
    for i in 0..3 {
        for j in 0..3 {
            let sum: f64 =
                frame.contact.iter().map(|m| entry(m, i, j)).sum::<f64>() / grid.len() as f64;
            let want = entry(&total, i, j);
            assert!(
                (sum - want).abs() <= 1e-12 * entry(&total, 2, 2),
                "({i},{j}): {sum} vs {want}"
            );
        }
    }
}

#[test]
fn a_grid_run_writes_the_cell_table_and_the_cell_vtu() {
    let text = SETTLED_COLUMN.replace(
        "{output}",
        "thermo_every = 500\nsnapshot_every = 0\nprofile = { grid = [2, 1, 5], every = 500 }",
    );
    let dir = run_into_temp(&text);
    let csv = std::fs::read_to_string(dir.path().join("profile.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 10);
    assert!(lines[0].starts_with("x,y,z,solid_fraction,solid_fraction_error,"));
    let vtu = std::fs::read_to_string(dir.path().join("profile.vtu")).unwrap();
    assert!(vtu.contains("NumberOfPoints=\"10\""));
    assert!(vtu.contains("Name=\"stress\" NumberOfComponents=\"9\""));
    assert!(
        !dir.path().join("profile.png").exists(),
        "a grid has no line figure"
    );
}

#[test]
fn a_run_writes_the_profile_table_and_its_figure() {
    let dir = run_into_temp(&column());
    let csv = std::fs::read_to_string(dir.path().join("profile.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 1 + 7);
    let header: Vec<&str> = lines[0].split(',').collect();
    assert_eq!(
        &header[..3],
        &["position", "solid_fraction", "solid_fraction_error"]
    );
    assert_eq!(header.len(), 1 + 2 * (1 + 3 + 1 + 18));
    let first: Vec<f64> = lines[1]
        .split(',')
        .map(|c| c.parse().unwrap_or(f64::NAN))
        .collect();
    assert!((first[0] - 0.5).abs() < 1e-12, "slab centre {}", first[0]);
    assert!(
        first[1] > 0.2 && first[1] < 0.74,
        "solid fraction {}",
        first[1]
    );
    assert!(dir.path().join("profile.png").metadata().unwrap().len() > 1000);
}
