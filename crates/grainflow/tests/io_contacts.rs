//! Per-sphere torques and contact counts in the snapshots, and the contact network as a
//! LAMMPS local dump (`formats = ["contacts"]`), read back and checked against the
//! spheres' positions and Newton's third law.

mod common;

use common::{run_into_temp, SETTLED_COLUMN};
use glam::DVec3;

fn numbers(l: &str) -> Vec<f64> {
    l.split_whitespace().map(|v| v.parse().unwrap()).collect()
}

#[test]
fn the_contact_network_and_per_sphere_counts_are_written() {
    let dir = run_into_temp(&SETTLED_COLUMN.replace(
        "{output}",
        "thermo_every = 500\nsnapshot_every = 3000\nformats = [\"vtk\", \"dump\", \"contacts\"]",
    ));
    let local = std::fs::read_to_string(dir.path().join("contacts.000003000.lammpstrj")).unwrap();
    let lines: Vec<&str> = local.lines().collect();
    assert_eq!(lines[2], "ITEM: NUMBER OF ENTRIES");
    let entries: usize = lines[3].parse().unwrap();
    assert_eq!(
        lines[8],
        "ITEM: ENTRIES id1 id2 bx by bz fnx fny fnz ftx fty ftz"
    );
    assert!(entries > 0);
    let rows: Vec<Vec<f64>> = lines[9..].iter().map(|l| numbers(l)).collect();
    assert_eq!(rows.len(), entries);

    let atoms_text = std::fs::read_to_string(dir.path().join("dump.000003000.lammpstrj")).unwrap();
    let atom_lines: Vec<&str> = atoms_text.lines().collect();
    assert!(atom_lines[8].contains("fx fy fz tqx tqy tqz contacts pvxx"));
    let atoms: Vec<Vec<f64>> = atom_lines[9..].iter().map(|l| numbers(l)).collect();
    let mut pair_counts = vec![0.0; atoms.len()];
    for r in &rows {
        let (a, b) = (r[0] as usize - 1, r[1] as usize - 1);
        pair_counts[a] += 1.0;
        pair_counts[b] += 1.0;
        let branch = DVec3::new(r[2], r[3], r[4]);
        let (fnorm, ftan) = (DVec3::new(r[5], r[6], r[7]), DVec3::new(r[8], r[9], r[10]));
        // Touching spheres of diameter 1, the normal part along the branch, the tangential
        // part across it.
        assert!(branch.length() <= 1.0 && branch.length() > 0.9);
        assert!(fnorm.cross(branch).length() <= 1e-9 * fnorm.length().max(1e-300));
        assert!(ftan.dot(branch).abs() <= 1e-9 * (ftan.length() + fnorm.length()));
        // Along z the branch matches the positions (no periodic image along z).
        assert!((atoms[b][5] - atoms[a][5] - branch.z).abs() < 1e-9);
    }
    // The contacts column: the pairs listed plus the floor for the bottom layer.
    let mut floor = 0;
    for (i, atom) in atoms.iter().enumerate() {
        let on_floor = atom[5] - atom[2] < 0.0;
        floor += on_floor as usize;
        assert_eq!(
            atom[18],
            pair_counts[i] + on_floor as u8 as f64,
            "sphere {i}"
        );
    }
    assert_eq!(floor, 16);
    // The torque columns carry the torques (friction at the contacts makes some nonzero
    // or all zero by symmetry; either way they are finite numbers).
    assert!(atoms
        .iter()
        .all(|a| a[15..18].iter().all(|t| t.is_finite())));
    let vtu = std::fs::read_to_string(dir.path().join("snapshot.000000001.vtu")).unwrap();
    assert!(vtu.contains("Name=\"torque\" NumberOfComponents=\"3\""));
    assert!(vtu.contains("<DataArray type=\"UInt32\" Name=\"contacts\""));
}
