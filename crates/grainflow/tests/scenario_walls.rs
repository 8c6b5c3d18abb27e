//! `[[walls]]` in scenario files: what builds, the errors for what does not, the load
//! columns in thermo.csv, and the rotating-drum example.

use grainflow::boundary::Wall;
use grainflow::scenario::Scenario;
use grainflow::simulation::Simulation;
use grainflow::Error;
use std::path::Path;

/// A closed box with a floor and one sphere; `WALLS` is replaced by the walls under test.
const BASE: &str = r#"
[run]
engine = "soft"
timestep = 1e-3
steps = 4000
[output]
thermo_every = 500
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
normal = { model = "linear", stiffness = 1e4, restitution = 0.5 }
tangential = { model = "coulomb", stiffness = 2.8e3, friction = 0.5 }
[[particles]]
kind = "list"
material = "grain"
spheres = [ { pos = [5.0, 5.0, 1.6], diameter = 1.0 } ]
WALLS
"#;

fn with(walls: &str) -> String {
    BASE.replace("WALLS", walls)
}

fn invalid(text: &str) -> (String, String, String, String) {
    let result = Scenario::parse(text, Path::new("walls.toml")).and_then(|s| s.build());
    let e = result.err().unwrap_or_else(|| panic!("accepted:\n{text}"));
    let message = e.to_string();
    assert!(message.starts_with("walls.toml: "), "{message}");
    match e {
        Error::Invalid { invalid, .. } => (invalid.key, invalid.value, invalid.allowed, message),
        other => panic!("expected an invalid value, got {other}"),
    }
}

const DRUM: &str = r#"
[[walls]]
type = "cylinder"
name = "drum"
material = "steel"
point = [5.0, 5.0, 5.0]
axis = [1.0, 0.0, 0.0]
radius = 4.0
angular_velocity = [0.5, 0.0, 0.0]
"#;

#[test]
fn every_wall_type_builds_after_the_face_planes() {
    let text = with(
        r#"
[[walls]]
type = "plane"
material = "steel"
point = [0.0, 0.0, 9.0]
normal = [0.0, 0.0, -1.0]
velocity = [0.0, 0.0, -0.1]
[[walls]]
type = "rectangle"
name = "baffle"
material = "steel"
centre = [5.0, 5.0, 3.5]
normal = [0.0, 0.0, 1.0]
edge = [1.0, 1.0, 0.0]
half_lengths = [2.0, 1.0]
[[walls]]
type = "cone"
material = "steel"
point = [5.0, 5.0, 3.0]
axis = [0.0, 0.0, 1.0]
radii = [1.0, 4.5]
extent = [0.0, 4.0]
"#,
    ) + DRUM;
    let built = Scenario::parse(&text, Path::new("walls.toml"))
        .unwrap()
        .build()
        .unwrap();
    let walls = &built.domain.walls;
    assert_eq!(walls.len(), 6);
    assert!(matches!(walls[2], Wall::Plane(_)) && !walls[2].keeps_its_place());
    assert!(matches!(walls[3], Wall::Rectangle(_)));
    assert!(matches!(walls[4], Wall::Cone(_)));
    assert!(matches!(walls[5], Wall::Cylinder(_)) && walls[5].keeps_its_place());
    let names: Vec<&str> = built
        .domain
        .reported_walls
        .iter()
        .map(|(_, n)| n.as_str())
        .collect();
    assert_eq!(names, ["wall0", "baffle", "wall2", "drum"]);
    assert_eq!(built.domain.reported_walls[3].0, 5);
}

#[test]
fn wall_loads_are_thermo_columns_named_after_the_wall() {
    let built = Scenario::parse(&with(DRUM), Path::new("walls.toml"))
        .unwrap()
        .build()
        .unwrap();
    let mut sim = Simulation::new(built).unwrap();
    sim.run();
    let table = sim.thermo();
    let at = |c: &str| table.columns.iter().position(|n| n == c).unwrap();
    let columns = [
        "drum_fx", "drum_fy", "drum_fz", "drum_tx", "drum_ty", "drum_tz",
    ];
    let first = at(columns[0]);
    for (k, c) in columns.iter().enumerate() {
        assert_eq!(at(c), first + k);
    }
    let last = table.rows.last().unwrap();
    let engine = sim.engine();
    let load = engine.wall_loads()[2];
    assert_eq!(last[at("drum_fz")], load.force.z);
    assert_eq!(last[at("drum_tx")], load.torque.x);
    // The sphere fell 0.1 onto the drum (radius 4) and rides on it by t = 4.
    let x = engine.particles().pos[0];
    let from_axis = ((x.y - 5.0).powi(2) + (x.z - 5.0).powi(2)).sqrt();
    assert!(from_axis > 3.49 && x.z < 5.0, "{x}");
    assert!(load.force.z < 0.0, "{}", load.force);
}

#[test]
fn bad_walls_are_refused_with_the_key() {
    let (key, _, allowed, m) = invalid(&with(
        r#"
[[walls]]
type = "cylinder"
material = "steel"
point = [50.0, 5.0, 5.0]
axis = [0.0, 1.0, 0.0]
radius = 1.0
"#,
    ));
    assert_eq!(key, "walls[0].point", "{m}");
    assert!(allowed.contains("must lie in the box"), "{m}");
    let (key, _, allowed, m) = invalid(&with(
        r#"
[[walls]]
type = "plane"
material = "steel"
point = [0.0, 0.0, 20.0]
normal = [0.0, 0.0, 1.0]
"#,
    ));
    assert_eq!(key, "walls[0].point", "{m}");
    assert!(allowed.contains("leaves none of the box"), "{m}");
    let (key, _, allowed, m) = invalid(&with(
        r#"
[[walls]]
type = "plane"
material = "steel"
point = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, 1.0]
radius = 2.0
"#,
    ));
    assert_eq!(key, "walls[0].radius", "{m}");
    assert!(
        allowed.contains("a plane takes the keys point, normal"),
        "{m}"
    );
    let (key, value, _, m) = invalid(&with(
        r#"
[[walls]]
type = "cone"
material = "steel"
point = [5.0, 5.0, 3.0]
axis = [0.0, 0.0, 1.0]
radii = [1.0, 2.0]
extent = [2.0, 1.0]
"#,
    ));
    assert_eq!(
        (key.as_str(), value.as_str()),
        ("walls[0].extent", "[2, 1]"),
        "{m}"
    );
    let (key, _, _, m) = invalid(&with(
        r#"
[[walls]]
type = "rectangle"
material = "steel"
centre = [5.0, 5.0, 3.0]
normal = [0.0, 0.0, 1.0]
edge = [0.0, 0.0, 2.0]
half_lengths = [1.0, 1.0]
"#,
    ));
    assert_eq!(key, "walls[0].edge", "{m}");
    // A sphere outside the drum is caught by the walls' own check of every sphere.
    let (key, _, allowed, m) = invalid(&with(&DRUM.replace("radius = 4.0", "radius = 0.4")));
    assert_eq!(key, "particles[0].spheres[0].pos", "{m}");
    assert!(allowed.contains("crosses the wall"), "{m}");
    let (key, _, _, m) = invalid(&with(&format!(
        "{DRUM}{}",
        DRUM.replace("radius = 4.0", "radius = 4.5")
    )));
    assert_eq!(key, "walls[1].name", "{m}");
}

#[test]
fn the_event_engine_takes_fixed_planes_only() {
    let hard = |walls: &str| {
        with(walls)
            .replace("engine = \"soft\"", "engine = \"hard\"")
            .replace("timestep = 1e-3\nsteps = 4000", "time = 1.0")
            .replace("thermo_every = 500", "thermo_interval = 0.1")
    };
    let (key, _, allowed, m) = invalid(&hard(DRUM));
    assert_eq!(key, "walls[0].type", "{m}");
    assert!(allowed.contains("plane walls only"), "{m}");
    let piston = r#"
[[walls]]
type = "plane"
material = "steel"
point = [0.0, 0.0, 9.0]
normal = [0.0, 0.0, -1.0]
velocity = [0.0, 0.0, -0.1]
"#;
    let (key, _, allowed, m) = invalid(&hard(piston));
    assert_eq!(key, "walls[0].velocity", "{m}");
    assert!(allowed.contains("fixed in time"), "{m}");
    // Sliding along itself is fine: the sphere falls onto the floor and stays below the
    // belt plane at z = 9.
    let belt = piston.replace("velocity = [0.0, 0.0, -0.1]", "velocity = [0.3, 0.0, 0.0]");
    let built = Scenario::parse(&hard(&belt), Path::new("walls.toml"))
        .unwrap()
        .build()
        .unwrap();
    let mut sim = Simulation::new(built).unwrap();
    sim.run();
    let z = sim.particles().pos[0].z;
    assert!((0.5..1.6).contains(&z), "z = {z}");
}

#[test]
fn the_rotating_drum_example_runs() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/engineering/rotating-drum.toml");
    let mut built = Scenario::load(&path).unwrap().build().unwrap();
    built.run.length = grainflow::scenario::RunLength::Time(2.0);
    let mut sim = Simulation::new(built).unwrap();
    sim.run();
    let engine = sim.engine();
    let p = engine.particles();
    let weight: f64 = p.total_mass();
    // Every sphere stays in the drum.
    for x in &p.pos {
        assert!((x.y * x.y + x.z * x.z).sqrt() < 6.0, "{x}");
    }
    // By t = 2 the spheres have landed: the drum carries load, downwards on average.
    let table = sim.thermo();
    let fz = table.columns.iter().position(|c| c == "drum_fz").unwrap();
    assert!(table.rows.last().unwrap()[fz] < -0.1 * weight);
}
