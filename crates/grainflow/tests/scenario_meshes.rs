//! `type = "mesh"` in `[[walls]]`: STL files in ASCII and binary, the errors for bad files
//! and keys, the mesh's load columns, and the hopper example.

use glam::DVec3;
use grainflow::boundary::stl;
use grainflow::scenario::Scenario;
use grainflow::simulation::Simulation;
use grainflow::Error;
use std::path::Path;

/// The 12 triangles of the box [1, 9] × [1, 9] × [1, 3], as (a, b, c) vertex triples.
fn box_triangles() -> Vec<[DVec3; 3]> {
    let (lo, hi) = (DVec3::new(1.0, 1.0, 1.0), DVec3::new(9.0, 9.0, 3.0));
    let corner = |i: usize| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    };
    // Each face as a quad of corner indices, split along its first diagonal.
    let quads = [
        [0, 1, 3, 2],
        [4, 6, 7, 5],
        [0, 4, 5, 1],
        [2, 3, 7, 6],
        [0, 2, 6, 4],
        [1, 5, 7, 3],
    ];
    quads
        .iter()
        .flat_map(|q| {
            [
                [corner(q[0]), corner(q[1]), corner(q[2])],
                [corner(q[0]), corner(q[2]), corner(q[3])],
            ]
        })
        .collect()
}

fn ascii(triangles: &[[DVec3; 3]]) -> String {
    let mut s = String::from("solid box\n");
    for t in triangles {
        s += "  facet normal 0 0 0\n    outer loop\n";
        for v in t {
            s += &format!("      vertex {} {} {}\n", v.x, v.y, v.z);
        }
        s += "    endloop\n  endfacet\n";
    }
    s + "endsolid box\n"
}

fn binary(triangles: &[[DVec3; 3]]) -> Vec<u8> {
    let mut b = vec![b' '; 80];
    b.extend_from_slice(&(triangles.len() as u32).to_le_bytes());
    for t in triangles {
        b.extend_from_slice(&[0u8; 12]);
        for v in t {
            for x in v.to_array() {
                b.extend_from_slice(&(x as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

#[test]
fn ascii_and_binary_stl_of_a_box_read_to_the_same_triangles() {
    let t = box_triangles();
    let from_ascii = stl::parse(ascii(&t).as_bytes()).expect("ASCII box");
    let from_binary = stl::parse(&binary(&t)).expect("binary box");
    assert_eq!(from_ascii.len(), 12);
    assert_eq!(from_ascii, t);
    assert_eq!(from_binary, t, "the box's coordinates are exact in f32");
}

/// A closed box with one sphere and a mesh wall from `file` in `dir`; `EXTRA` is added to
/// the wall's keys.
fn scenario(dir: &Path, engine: &str, extra: &str) -> String {
    format!(
        r#"
[run]
engine = "{engine}"
timestep = 1e-3
steps = 200
[output]
thermo_every = 100
[domain]
lo = [0, 0, 0]
hi = [10, 10, 10]
periodic = [true, true, false]
gravity = [0, 0, -1]
wall_material = "steel"
[[materials]]
name = "grain"
density = 1.909859317102744
[[materials]]
name = "steel"
density = 7800.0
[[interactions]]
normal = {{ model = "linear", stiffness = 1e4, restitution = 0.5 }}
[[particles]]
kind = "list"
material = "grain"
spheres = [ {{ pos = [5.0, 5.0, 2.9999], diameter = 1.0 }} ]
[[walls]]
type = "mesh"
name = "tray"
material = "steel"
{extra}
"#
    ) + &format!("# in {}\n", dir.display())
}

/// Builds `text` as the file `dir/scene.toml`.
fn build(dir: &Path, text: &str) -> grainflow::Result<grainflow::scenario::Built> {
    Scenario::parse(text, &dir.join("scene.toml")).and_then(|s| s.build())
}

fn invalid(dir: &Path, text: &str) -> (String, String, String) {
    match build(dir, text) {
        Err(Error::Invalid { invalid, .. }) => (invalid.key, invalid.value, invalid.allowed),
        Err(other) => panic!("expected an invalid value, got {other}"),
        Ok(_) => panic!("accepted:\n{text}"),
    }
}

#[test]
fn a_mesh_wall_reads_its_file_relative_to_the_scenario_and_reports_its_load() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("tray.stl"), binary(&box_triangles())).unwrap();
    // Scaled by 0.5 about the origin and lifted by 1: the box's top at z = 2.5.
    let text = scenario(
        dir.path(),
        "soft",
        "file = \"tray.stl\"\nscale = 0.5\ntranslate = [2, 2, 1]",
    );
    let built = build(dir.path(), &text).expect("a valid mesh");
    let mesh = &built.domain.meshes[0];
    assert_eq!(mesh.facets.len(), 12);
    let (lo, hi) = mesh.bounds();
    assert_eq!(
        (lo, hi),
        (DVec3::new(2.5, 2.5, 1.5), DVec3::new(6.5, 6.5, 2.5))
    );
    let mut sim = Simulation::new(built).expect("a soft engine");
    sim.run();
    let table = sim.thermo();
    let at = |c: &str| table.columns.iter().position(|n| n == c).unwrap();
    let first = at("tray_fx");
    for (k, c) in [
        "tray_fx", "tray_fy", "tray_fz", "tray_tx", "tray_ty", "tray_tz",
    ]
    .iter()
    .enumerate()
    {
        assert_eq!(at(c), first + k);
    }
    // Loads: the two face planes, then the tray, on which the sphere rests (put m g/k into it).
    let load = sim.engine().wall_loads()[2];
    let last = table.rows.last().unwrap();
    assert_eq!(last[at("tray_fz")], load.force.z);
    assert!(
        (load.force.z + 1.0).abs() < 1e-6,
        "weight m g = 1: {}",
        load.force
    );
}

#[test]
fn bad_mesh_files_are_refused_with_the_key_the_file_and_the_facet() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path();
    let with_file = |name: &str| scenario(p, "soft", &format!("file = \"{name}\""));
    // Missing file.
    let (key, value, allowed) = invalid(p, &with_file("none.stl"));
    assert_eq!(key, "walls[0].file");
    assert!(value.contains("none.stl"), "{value}");
    assert!(allowed.contains("cannot be read"), "{allowed}");
    // Truncated binary: one facet record cut short.
    let mut cut = binary(&box_triangles());
    cut.truncate(cut.len() - 7);
    std::fs::write(p.join("cut.stl"), cut).unwrap();
    let (key, _, allowed) = invalid(p, &with_file("cut.stl"));
    assert_eq!(key, "walls[0].file");
    assert!(allowed.contains("truncated"), "{allowed}");
    // Zero area: facet 3's vertices on a line.
    let mut t = box_triangles();
    t[3][2] = 0.5 * (t[3][0] + t[3][1]);
    std::fs::write(p.join("flat.stl"), ascii(&t)).unwrap();
    let (_, _, allowed) = invalid(p, &with_file("flat.stl"));
    assert!(allowed.starts_with("facet 3 has zero area"), "{allowed}");
    // Not finite: facet 7 in binary.
    let mut t = box_triangles();
    t[7][1].y = f64::NAN;
    std::fs::write(p.join("nan.stl"), binary(&t)).unwrap();
    let (_, _, allowed) = invalid(p, &with_file("nan.stl"));
    assert!(
        allowed.starts_with("facet 7 has a vertex that is not finite"),
        "{allowed}"
    );
    // A vertex outside the box, after the translation.
    std::fs::write(p.join("box.stl"), ascii(&box_triangles())).unwrap();
    let text = scenario(p, "soft", "file = \"box.stl\"\ntranslate = [0, 0, 8]");
    let (key, _, allowed) = invalid(p, &text);
    assert_eq!(key, "walls[0].file");
    assert!(allowed.contains("outside the box"), "{allowed}");
    // No file, a key of another type, a bad scale.
    let (key, ..) = invalid(p, &scenario(p, "soft", ""));
    assert_eq!(key, "walls[0].file");
    let (key, ..) = invalid(p, &scenario(p, "soft", "file = \"box.stl\"\nradius = 1.0"));
    assert_eq!(key, "walls[0].radius");
    let (key, ..) = invalid(p, &scenario(p, "soft", "file = \"box.stl\"\nscale = -2.0"));
    assert_eq!(key, "walls[0].scale");
}

#[test]
fn the_event_engine_refuses_meshes() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("box.stl"), ascii(&box_triangles())).unwrap();
    let text = scenario(dir.path(), "hard", "file = \"box.stl\"")
        .replace("timestep = 1e-3\nsteps = 200", "time = 1.0")
        .replace("thermo_every = 100", "thermo_interval = 0.1");
    let (key, value, allowed) = invalid(dir.path(), &text);
    assert_eq!(
        (key.as_str(), value.as_str()),
        ("walls[0].type", "\"mesh\"")
    );
    assert!(allowed.contains("plane walls only"), "{allowed}");
}

#[test]
fn the_hopper_example_runs_and_its_hopper_carries_grains() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/engineering/hopper.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("time = 30.0", "time = 4.0");
    let built = Scenario::parse(&text, &path)
        .and_then(|s| s.build())
        .expect("the example builds");
    let mut sim = Simulation::new(built).unwrap();
    sim.run();
    // By t = 4 the grains have landed in the hopper: it carries a downward load.
    let table = sim.thermo();
    let at = table.columns.iter().position(|n| n == "hopper_fz").unwrap();
    let fz = table.rows.last().unwrap()[at];
    assert!(fz < -10.0, "hopper_fz = {fz}");
}
