//! `[[sources]]` and `[[sinks]]`: the floor rule of the insertion count, no overlaps, a
//! sink's exact removals, bit-exact resume and thread-count independence, the errors.

use grainflow::scenario::Scenario;
use grainflow::{Error, Particles, Simulation};
use std::path::Path;

/// Density that gives a sphere of diameter 1 unit mass: ρ π/6 = 1.
const UNIT_MASS_DENSITY: f64 = 6.0 / std::f64::consts::PI;

/// A box 10 × 10 × 20, periodic in x and y, gravity −z, one sphere on the floor, then
/// `extra` (sources, sinks, more particle sets).
fn scenario(extra: &str) -> String {
    format!(
        r#"
[run]
engine = "soft"
timestep = 1e-4
time = 0.3
seed = 7

[output]
thermo_every = 100

[domain]
lo = [0, 0, 0]
hi = [10, 10, 20]
periodic = [true, true, false]
gravity = [0, 0, -1]
wall_material = "grain"

[[materials]]
name = "grain"
density = {UNIT_MASS_DENSITY}

[[interactions]]
normal = {{ model = "linear", stiffness = 2e5, restitution = 0.5 }}

[[particles]]
kind = "list"
material = "grain"
spheres = [ {{ pos = [5, 5, 0.5], diameter = 1.0 }} ]
{extra}
"#
    )
}

fn parse(text: &str) -> grainflow::Result<Simulation> {
    Scenario::parse(text, Path::new("flows.toml"))
        .and_then(|s| s.build())
        .and_then(Simulation::new)
}

fn simulation(text: &str) -> Simulation {
    parse(text).unwrap_or_else(|e| panic!("{e}"))
}

/// Asserts that no sphere with id ≥ `first_new` overlaps another sphere or crosses the
/// floor, checking every pair.
fn assert_new_spheres_free(p: &Particles, first_new: u64) {
    for i in 0..p.len() {
        if p.id[i] < first_new {
            continue;
        }
        assert!(
            p.pos[i].z >= p.radius[i],
            "sphere {} crosses the floor",
            p.id[i]
        );
        for j in 0..p.len() {
            if j == i {
                continue;
            }
            // Nearest image across the periodic x and y faces (length 10).
            let mut d = p.pos[j] - p.pos[i];
            d.x -= 10.0 * (d.x / 10.0).round();
            d.y -= 10.0 * (d.y / 10.0).round();
            let contact = p.radius[i] + p.radius[j];
            assert!(
                d.length() >= contact * (1.0 - 1e-9),
                "inserted sphere {} overlaps sphere {}: distance {} < {contact}",
                p.id[i],
                p.id[j],
                d.length()
            );
        }
    }
}

const COUNTED_SOURCE: &str = r#"
[[sources]]
name = "fill"
region = { lo = [0, 0, 8], hi = [10, 10, 20] }
rate = 1234.5
diameter = 1.0
material = "grain"
velocity = [0, 0, -2]
interval = 0.01
"#;

#[test]
fn a_source_has_tried_the_floor_of_rate_times_time_after_each_event() {
    let mut sim = simulation(&scenario(COUNTED_SOURCE));
    for k in 1..=30 {
        let t = 0.01 * k as f64;
        let first_new = sim.particles().next_id;
        sim.advance_to(t);
        let s = &sim.flows().sources[0];
        let tried = s.inserted + s.failed;
        let due = 1234.5 * t;
        assert!(
            (tried as f64 - due.floor()).abs() <= 1.0 && tried as f64 <= due + 1e-9,
            "t = {t}: tried {tried}, rate × time = {due}"
        );
        assert_eq!(s.failed, 0, "an almost empty region has room for all");
        assert_eq!(sim.particles().len() as u64, 1 + s.inserted);
        assert!((s.mass - s.inserted as f64).abs() < 1e-9 * s.mass.max(1.0));
        assert_new_spheres_free(sim.particles(), first_new);
    }
    // The columns, in the row after the last event.
    let table = sim.thermo();
    let col = |name: &str| table.columns.iter().position(|c| c == name).unwrap();
    let last = table.rows.last().unwrap();
    let s = &sim.flows().sources[0];
    assert_eq!(last[col("fill_inserted")], s.inserted as f64);
    assert_eq!(last[col("fill_failed")], 0.0);
    assert_eq!(last[col("fill_mass")], s.mass);
    // Unit masses: the summary's mass flow rate is the rate (the slope of ⌊ṅ t⌋ over 31
    // rows 0.01 apart differs from ṅ by less than 1/(0.3 ṅ) relative).
    let rate = sim.summary().mass_flow_rate["fill"];
    assert!((rate - 1234.5).abs() < 0.01 * 1234.5, "{rate}");
}

#[test]
fn a_crowded_source_skips_and_counts_and_never_overlaps() {
    // 40 spheres due every event into a 4 × 4 × 4 region that holds far fewer at rest.
    let extra = r#"
[[sources]]
name = "crowd"
region = { lo = [3, 3, 14], hi = [7, 7, 18] }
rate = 4000
diameter = { distribution = "uniform", min = 0.8, max = 1.2 }
material = "grain"
interval = 0.01
"#;
    let mut sim = simulation(&scenario(extra));
    for k in 1..=5 {
        let first_new = sim.particles().next_id;
        sim.advance_to(0.01 * k as f64);
        assert_new_spheres_free(sim.particles(), first_new);
        let p = sim.particles();
        for i in (0..p.len()).filter(|&i| p.id[i] >= first_new) {
            let (x, r) = (p.pos[i], p.radius[i]);
            assert!(
                (0..2).all(|a| x[a] - r >= 3.0 && x[a] + r <= 7.0)
                    && x.z - r >= 14.0
                    && x.z + r <= 18.0,
                "sphere at {x} of radius {r} pokes out of the region"
            );
        }
    }
    let s = &sim.flows().sources[0];
    assert_eq!(s.inserted + s.failed, 200);
    assert!(s.failed > 0, "the region cannot hold 200 spheres");
}

#[test]
fn a_cylinder_source_places_whole_spheres_inside_and_stops_at_its_total() {
    let extra = r#"
[[sources]]
region = { lo = [0, 0, 0], hi = [1, 1, 1] }
cylinder = { point = [5, 5, 10], axis = [0, 0, 1], radius = 3, extent = [0, 6] }
rate = 1000
diameter = 0.5
material = "grain"
total = 150
"#;
    // `region` and `cylinder` together are refused; the cylinder alone is taken.
    let e = parse(&scenario(extra)).err().unwrap().to_string();
    assert!(
        e.contains("sources[0].cylinder") && e.contains("exactly one"),
        "{e}"
    );
    let mut sim = simulation(&scenario(
        &extra.replace("region = { lo = [0, 0, 0], hi = [1, 1, 1] }\n", ""),
    ));
    sim.advance_to(0.3);
    let s = &sim.flows().sources[0];
    assert_eq!(s.name, "source0");
    assert_eq!(s.inserted, 150, "the total stops it (300 due)");
    let p = sim.particles();
    assert_eq!(p.len(), 151);
    // Each was placed whole inside; falling since, it is still within the radius.
    for i in 1..p.len() {
        let radial = ((p.pos[i].x - 5.0).powi(2) + (p.pos[i].y - 5.0).powi(2)).sqrt();
        assert!(radial + p.radius[i] <= 3.0 + 1e-9, "sphere {i} outside");
    }
}

#[test]
fn a_sink_removes_exactly_the_free_spheres_below_its_plane() {
    let extra = r#"
[[particles]]
kind = "lattice"
lattice = "sc"
region = { lo = [0, 0, 0.9], hi = [10, 10, 8] }
spacing = 1.25
diameter = 1.0
material = "grain"

[[particles]]
kind = "list"
material = "grain"
fixed = true
spheres = [ { pos = [2.5, 2.5, 2.08], diameter = 0.8 } ]

[[sinks]]
name = "outlet"
region = { lo = [0, 0, 0], hi = [10, 10, 3.2] }
interval = 0.001
"#;
    // In 10 steps gravity moves the spheres by 5·10⁻⁷: the sink sees the initial heights.
    let mut sim = simulation(&scenario(extra));
    let before = sim.particles().clone();
    let below: Vec<usize> = (0..before.len())
        .filter(|&i| before.pos[i].z <= 3.2 && !before.fixed[i])
        .collect();
    assert!(below.len() > 50 && below.len() < before.len() - 50);
    let expected_mass: f64 = below.iter().map(|&i| before.mass[i]).sum();
    sim.advance_to(0.001);
    let after = sim.particles();
    assert_eq!(after.len(), before.len() - below.len());
    for i in 0..after.len() {
        assert!(after.pos[i].z > 3.2 || after.fixed[i], "sphere {i} left");
    }
    assert!(after.fixed.iter().any(|f| *f), "the frozen sphere stays");
    let sink = &sim.flows().sinks[0];
    assert_eq!(sink.removed as usize, below.len());
    assert!((sink.mass - expected_mass).abs() <= 1e-12 * expected_mass);
}

/// A source with a mass rate and a size distribution over a floor whose half x < 5 is a
/// sink (the other half piles up, in contact).
const FLOWING: &str = r#"
[[sources]]
name = "fill"
region = { lo = [0, 0, 12], hi = [10, 10, 20] }
mass_rate = 600
diameter = { distribution = "uniform", min = 0.8, max = 1.2 }
material = "grain"
velocity = [0, 0, -20]
interval = 0.0123

[[sinks]]
name = "drain"
region = { lo = [0, 0, 0], hi = [5, 10, 4] }
interval = 0.005
"#;

fn state(sim: &Simulation) -> (Particles, String, Vec<Vec<f64>>) {
    (
        sim.particles().clone(),
        format!("{:?}", sim.flows()),
        sim.thermo().rows.clone(),
    )
}

#[test]
fn a_run_with_a_source_and_a_sink_resumes_bit_for_bit() {
    let text = scenario(FLOWING).replace("time = 0.3", "time = 1.0");
    let mut straight = simulation(&text);
    straight.run();
    let mut first = simulation(&text);
    first.advance_to(0.7777);
    assert!(
        !first.contacts().is_empty(),
        "spheres pile up on the floor: the checkpoint carries contact histories"
    );
    let mut resumed = Simulation::from_bytes(&first.to_bytes().unwrap()).unwrap();
    resumed.run();
    let a = state(&straight);
    assert!(
        straight.flows().sinks[0].removed > 0,
        "spheres reached the drain"
    );
    // The last event is at 81 × 0.0123 = 0.9963: the mass tried lies within one sphere
    // (≤ 1.2³) of 600 × 0.9963, and none failed in the roomy region.
    let source = &straight.flows().sources[0];
    let mass_due = 600.0 * 0.9963;
    assert_eq!(source.failed, 0);
    assert!(
        source.mass <= mass_due && source.mass > mass_due - 1.2f64.powi(3),
        "{}",
        source.mass
    );
    assert!(a == state(&resumed), "the resumed run differs");
}

#[test]
fn sources_and_sinks_do_not_depend_on_the_thread_count() {
    let text = scenario(FLOWING).replace("time = 0.3", "time = 0.4");
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = simulation(&text);
            sim.run();
            state(&sim)
        })
    };
    assert!(run(1) == run(2), "one thread and two differ");
}

fn assert_refused(extra: &str, key: &str, words: &str) {
    match parse(&scenario(extra)) {
        Err(Error::Invalid { path, invalid }) => {
            assert_eq!(path, Path::new("flows.toml"));
            assert_eq!(invalid.key, key, "{invalid}");
            assert!(invalid.allowed.contains(words), "{invalid}");
        }
        Err(other) => panic!("expected an invalid parameter, got {other}"),
        Ok(_) => panic!("accepted:\n{extra}"),
    }
}

#[test]
fn bad_sources_and_sinks_are_refused_with_their_keys() {
    let source = |line: &str| {
        COUNTED_SOURCE
            .replace("rate = 1234.5", "RATE")
            .replace("RATE", line)
    };
    assert_refused(&source("rate = 0"), "sources[0].rate", "> 0");
    assert_refused(&source("rate = -3"), "sources[0].rate", "> 0");
    for bad in ["nan", "inf"] {
        let e = parse(&scenario(&source(&format!("rate = {bad}"))))
            .err()
            .unwrap();
        let e = e.to_string();
        assert!(e.contains("sources[0].rate") && e.contains("finite"), "{e}");
    }
    assert_refused(&source("mass_rate = 0"), "sources[0].mass_rate", "> 0");
    assert_refused(
        &source("rate = 1\nmass_rate = 1"),
        "sources[0].rate",
        "not both",
    );
    assert_refused(&source(""), "sources[0].rate", "exactly one");
    assert_refused(
        &COUNTED_SOURCE.replace("hi = [10, 10, 20]", "hi = [10, 10, 25]"),
        "sources[0].region",
        "inside the box",
    );
    assert_refused(
        &COUNTED_SOURCE.replace("diameter = 1.0", "diameter = 12.5"),
        "sources[0].diameter",
        "does not fit inside the region",
    );
    assert_refused(
        &COUNTED_SOURCE.replace("interval = 0.01", "interval = 0"),
        "sources[0].interval",
        "> 0",
    );
    assert_refused(
        &COUNTED_SOURCE.replace("\"grain\"", "\"sand\""),
        "sources[0].material",
        "grain",
    );
    let cylinder = r#"
[[sinks]]
name = "fill"
cylinder = { point = [5, 5, 0], axis = [0, 0, 1], radius = 6, extent = [0, 3] }
"#;
    assert_refused(cylinder, "sinks[0].cylinder", "inside the box");
    assert_refused(
        &format!(
            "{COUNTED_SOURCE}{}",
            cylinder.replace("radius = 6", "radius = 2")
        ),
        "sinks[0].name",
        "earlier wall, source or sink",
    );
    assert_refused("[[sinks]]\n", "sinks[0].region", "exactly one");
}

#[test]
fn the_event_engine_refuses_sources() {
    let text = scenario(COUNTED_SOURCE)
        .replace("engine = \"soft\"", "engine = \"hard\"")
        .replace("timestep = 1e-4\n", "")
        .replace("thermo_every = 100", "thermo_interval = 0.01");
    match parse(&text) {
        Err(Error::Invalid { invalid, .. }) => {
            assert_eq!(invalid.key, "sources");
            assert!(invalid.allowed.contains("soft engine"), "{invalid}");
        }
        other => panic!("expected the refusal, got {:?}", other.err()),
    }
}

#[test]
fn the_silo_example_builds_and_its_source_and_sink_act() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/engineering/silo-discharge.toml");
    let built = Scenario::load(&path).unwrap().build().unwrap();
    assert_eq!(built.particles.len(), 1400);
    let mut sim = Simulation::new(built).unwrap();
    // A sphere dropped through the middle of the slot (7 < x < 13) falls into the drain.
    let id = sim
        .insert(
            glam::DVec3::new(10.0, 2.5, 4.0),
            glam::DVec3::new(0.0, 0.0, -10.0),
            0.5,
            UNIT_MASS_DENSITY,
            0,
        )
        .unwrap();
    sim.advance_to(0.2);
    assert!(!sim.particles().id.contains(&id));
    let (source, sink) = (&sim.flows().sources[0], &sim.flows().sinks[0]);
    assert_eq!(source.inserted + source.failed, 60, "⌊300 × 0.2⌋ tried");
    assert_eq!(sink.removed, 1);
    assert!(
        (sink.mass - 1.0).abs() < 1e-12,
        "a unit sphere: {}",
        sink.mass
    );
}

#[test]
fn the_orifice_example_reads_its_settled_fill_above_a_plate_with_a_hole_of_six_diameters() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/engineering/orifice-discharge.toml");
    let built = Scenario::load(&path).unwrap().build().unwrap();
    let axis = glam::DVec3::new(10.0, 10.0, 0.0);
    let radial = |x: glam::DVec3| (x - axis).truncate().length();
    // The fill: 8,000 spheres on the plate z = 4 (pressed into it by up to 0.001 d) inside
    // the cylinder of radius 10.
    let p = &built.particles;
    assert_eq!(p.len(), 8000);
    for (x, r) in p.pos.iter().zip(&p.radius) {
        assert!(x.z - r > 4.0 - 2e-3, "below the plate: {x}"); // contacts overlap ≤ 0.001
        assert!(radial(*x) + r <= 10.0, "outside the silo: {x}");
    }
    // The plate (orifice-D6.stl): a unit sphere centred in its plane touches it from
    // 2.5 d off the axis, not at 2.45 d, at every angle (the 72-gon's edge lies between
    // 2.9989 and 3.0019 from the axis); off the hole it rests on the plate.
    let plate = &built.domain.meshes[0];
    let nearest = |x: glam::DVec3| {
        (0..plate.facets.len())
            .map(|f| plate.contact_at(f, x, 0.5, 0.0).distance)
            .fold(f64::INFINITY, f64::min)
    };
    for k in 0..144 {
        let angle = (k as f64 + 0.5) * std::f64::consts::PI / 72.0;
        let at = |rho: f64| axis + glam::DVec3::new(rho * angle.cos(), rho * angle.sin(), 4.0);
        assert!(nearest(at(2.45)) > 0.5, "touches at 2.45 d, angle {angle}");
        assert!(
            nearest(at(2.55)) < 0.5,
            "no contact at 2.55 d, angle {angle}"
        );
        assert!((nearest(at(6.0) + glam::DVec3::Z * 0.45) - 0.45).abs() < 1e-9);
    }
}
