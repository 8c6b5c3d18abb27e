//! Appended raw binary `.vtu` (`formats = ["vtk-binary"]`), decoded back: the same arrays,
//! bit for bit, as the spheres and as the ASCII file, with the header ParaView needs.

use glam::{DMat3, DVec3};
use grainflow::io::vtk::{write_vtu_encoded, VtkEncoding};
use grainflow::measure::per_sphere::SphereFields;
use grainflow::{Domain, Particles};
use std::collections::BTreeMap;

/// name → (type, raw bytes) of every appended array.
fn decode(bytes: &[u8]) -> BTreeMap<String, (String, Vec<u8>)> {
    let marker = b"<AppendedData encoding=\"raw\">\n_";
    let at = bytes
        .windows(marker.len())
        .position(|w| w == marker)
        .expect("appended block")
        + marker.len();
    let head = std::str::from_utf8(&bytes[..at]).unwrap();
    assert!(head.contains("byte_order=\"LittleEndian\" header_type=\"UInt64\""));
    assert!(!head.contains("format=\"ascii\""));
    let data = &bytes[at..];
    let mut out = BTreeMap::new();
    for tag in head.split("<DataArray ").skip(1) {
        let attr = |key: &str| -> String {
            let s = tag.split(&format!("{key}=\"")).nth(1).unwrap();
            s[..s.find('"').unwrap()].to_string()
        };
        assert_eq!(attr("format"), "appended");
        let offset: usize = attr("offset").parse().unwrap();
        let len = u64::from_le_bytes(data[offset..offset + 8].try_into().unwrap()) as usize;
        out.insert(
            attr("Name"),
            (attr("type"), data[offset + 8..offset + 8 + len].to_vec()),
        );
    }
    assert!(bytes.ends_with(b"\n</AppendedData>\n</VTKFile>\n"));
    out
}

fn f64s(b: &[u8]) -> Vec<f64> {
    b.chunks(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect()
}

#[test]
fn a_binary_snapshot_decodes_to_the_spheres() {
    let mut p = Particles::default();
    for i in 0..5 {
        let x = i as f64;
        p.push(
            DVec3::new(0.1 + x, 1.0 / 3.0 + x, 2.0),
            DVec3::new(x, -x / 7.0, 1e-300),
            0.25 + 0.01 * x,
            1000.0,
            i as u16,
        );
        p.torque[i] = DVec3::new(x, 0.5, -x);
    }
    let d = Domain::new(DVec3::ZERO, DVec3::splat(10.0), [true; 3], 0);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.vtu");
    let counts = [1u32, 2, 3, 0, 7];
    // Distinct entries, so that a column-major write would be caught.
    let tensors: Vec<DMat3> = (0..5)
        .map(|i| DMat3::from_cols_array(&std::array::from_fn(|k| (10 * i + k) as f64)))
        .collect();
    let fields = SphereFields {
        contacts: counts.to_vec(),
        pressure_volume: Some(tensors.clone()),
    };
    write_vtu_encoded(&path, &p, &d, 0.5, &fields, VtkEncoding::Raw).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let arrays = decode(&bytes);
    let flat = |v: &[DVec3]| v.iter().flat_map(|x| x.to_array()).collect::<Vec<f64>>();
    assert_eq!(arrays["position"].0, "Float64");
    assert_eq!(f64s(&arrays["position"].1), flat(&p.pos));
    assert_eq!(f64s(&arrays["velocity"].1), flat(&p.vel));
    assert_eq!(f64s(&arrays["torque"].1), flat(&p.torque));
    assert_eq!(f64s(&arrays["radius"].1), p.radius);
    assert_eq!(f64s(&arrays["TimeValue"].1), [0.5]);
    assert_eq!(arrays["material"].0, "UInt16");
    let material: Vec<u16> = arrays["material"]
        .1
        .chunks(2)
        .map(|c| u16::from_le_bytes([c[0], c[1]]))
        .collect();
    assert_eq!(material, p.material);
    let contacts: Vec<u32> = arrays["contacts"]
        .1
        .chunks(4)
        .map(|c| u32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(contacts, counts);
    // VTK's tensors are written row by row: T_xx T_xy T_xz T_yx …
    let rows: Vec<f64> = tensors
        .iter()
        .flat_map(|m| (0..3).flat_map(move |r| (0..3).map(move |c| m.col(c)[r])))
        .collect();
    assert_eq!(f64s(&arrays["pressure_volume"].1), rows);
    assert!(String::from_utf8_lossy(&bytes)
        .contains("Name=\"pressure_volume\" NumberOfComponents=\"9\""));
    let connectivity: Vec<i64> = arrays["connectivity"]
        .1
        .chunks(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(connectivity, [0, 1, 2, 3, 4]);
    assert_eq!(arrays["types"].1, [1u8; 5]);
}
