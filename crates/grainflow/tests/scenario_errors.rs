//! Every kind of bad input gives an error that names the file, the key path and the value.

use grainflow::scenario::Scenario;
use grainflow::Error;
use std::path::Path;

/// A small valid scenario: a closed box, one random set, one list set.
const BASE: &str = r#"
[run]
engine = "soft"
timestep = 1e-5
steps = 100

[domain]
lo = [0, 0, 0]
hi = [0.01, 0.01, 0.02]
periodic = [true, true, false]
gravity = [0, 0, -9.81]
wall_material = "steel"

[[materials]]
name = "glass"
density = 2500.0

[[materials]]
name = "steel"
density = 7800.0

[[interactions]]
normal = { model = "linear", stiffness = 500.0, restitution = 0.7 }
tangential = { model = "coulomb", stiffness = 140.0, friction = 0.5 }

[[particles]]
kind = "random"
count = 50
material = "glass"
diameter = { distribution = "uniform", min = 1e-3, max = 1.2e-3 }

[[particles]]
kind = "list"
material = "glass"
spheres = [ { pos = [0.005, 0.005, 0.0185], diameter = 1e-3 } ]
"#;

/// The error of building `text` (parse or build), as the command line prints it.
fn error(text: &str) -> (Error, String) {
    let result = Scenario::parse(text, Path::new("bad.toml")).and_then(|s| s.build());
    let e = result.err().unwrap_or_else(|| panic!("accepted:\n{text}"));
    let message = e.to_string();
    assert!(message.starts_with("bad.toml: "), "{message}");
    (e, message)
}

/// `BASE` with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "{from}");
    BASE.replacen(from, to, 1)
}

/// Asserts an [`Error::Invalid`] at `key` whose value starts with `value` and whose
/// allowed range contains `words`.
fn assert_invalid(text: &str, key: &str, value: &str, words: &str) {
    let (e, message) = error(text);
    match e {
        Error::Invalid { invalid, .. } => {
            assert_eq!(invalid.key, key, "{message}");
            assert!(invalid.value.starts_with(value), "{message}");
            assert!(invalid.allowed.contains(words), "{message}");
        }
        other => panic!("expected Error::Invalid, got {other}"),
    }
}

fn assert_parse(text: &str, words: &[&str]) {
    let (e, message) = error(text);
    assert!(matches!(e, Error::Parse { .. }), "{message}");
    for w in words {
        assert!(message.contains(w), "`{w}` not in: {message}");
    }
}

#[test]
fn base_is_valid() {
    let built = Scenario::parse(BASE, Path::new("ok.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert_eq!(built.particles.len(), 51);
}

const LATTICE: &str = r#"[[particles]]
kind = "random"
count = 50
material = "glass"
diameter = { distribution = "uniform", min = 1e-3, max = 1.2e-3 }"#;

/// `BASE` with its random set replaced by `set`.
fn with_set(set: &str) -> String {
    edit(LATTICE, set)
}

#[test]
fn unknown_keys_name_the_key_path_and_line() {
    assert_parse(
        &edit("friction = 0.5", "frction = 0.5"),
        &[
            "line 24",
            "in `interactions[0].tangential`",
            "unknown field `frction`",
            "`friction`",
        ],
    );
    assert_parse(&edit("[run]", "[rnu]"), &["line 2", "unknown field `rnu`"]);
    // Inside an array of tables the line is the element's, not the first element's.
    assert_parse(
        &edit("diameter = 1e-3 }", "diameter = 1e-3, spin = 1 }"),
        &[
            "line 35",
            "in `particles[1].spheres[0].spin`",
            "unknown field `spin`",
        ],
    );
    assert_parse(
        &edit(
            "material = \"glass\"\ndiameter",
            "velocity = { distribution = \"gaussian\", stdd = 1 }\nmaterial = \"glass\"\ndiameter",
        ),
        &[
            "line 29",
            "in `particles[0].velocity`",
            "unknown field `stdd`",
        ],
    );
    assert_parse(
        &edit("distribution = \"uniform\"", "distribution = \"flat\""),
        &[
            "in `particles[0].diameter.distribution`",
            "unknown variant `flat`",
            "`lognormal`",
        ],
    );
    assert_parse(
        &edit("kind = \"list\"", "kind = \"heap\""),
        &[
            "line 33, column 8",
            "in `particles[1].kind`",
            "unknown variant `heap`",
            "`lattice`, `random`, `list`",
        ],
    );
}

#[test]
fn wrong_types_name_the_key_path() {
    assert_parse(
        &edit("steps = 100", "steps = \"many\""),
        &[
            "line 5",
            "in `run.steps`",
            "invalid type: string \"many\", expected u64",
        ],
    );
    assert_parse(
        &edit("lo = [0, 0, 0]", "lo = [0, 0]"),
        &["in `domain.lo`", "invalid length 2"],
    );
    assert_parse(
        &edit("engine = \"soft\"", "engine = \"squishy\""),
        &["in `run.engine`", "squishy"],
    );
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let e = Scenario::load(Path::new("/nonexistent/scenario.toml")).unwrap_err();
    assert!(matches!(e, Error::Io { .. }));
    assert!(
        e.to_string().starts_with("/nonexistent/scenario.toml: "),
        "{e}"
    );
}

#[test]
fn diameters_must_be_positive() {
    assert_invalid(
        &edit("diameter = 1e-3 }", "diameter = -1e-3 }"),
        "particles[1].spheres[0].diameter",
        "-0.001",
        "> 0",
    );
    assert_invalid(
        &with_set(
            "[[particles]]\nkind = \"random\"\ncount = 5\nmaterial = \"glass\"\ndiameter = 0",
        ),
        "particles[0].diameter",
        "0",
        "> 0",
    );
    assert_invalid(
        &edit("min = 1e-3, max = 1.2e-3", "min = 1e-3, max = 0.8e-3"),
        "particles[0].diameter.max",
        "0.0008",
        "≥ `min`",
    );
}

#[test]
fn restitution_must_be_in_0_1_and_friction_non_negative() {
    for e in ["1.2", "0", "-0.5"] {
        assert_invalid(
            &edit("restitution = 0.7", &format!("restitution = {e}")),
            "interactions[0].normal.restitution",
            &e.parse::<f64>().unwrap().to_string(),
            "0 < value ≤ 1",
        );
    }
    assert_invalid(
        &edit("friction = 0.5", "friction = -0.1"),
        "interactions[0].tangential.friction",
        "-0.1",
        "≥ 0",
    );
}

#[test]
fn material_names_must_exist() {
    assert_invalid(
        &edit(
            "count = 50\nmaterial = \"glass\"",
            "count = 50\nmaterial = \"glas\"",
        ),
        "particles[0].material",
        "\"glas\"",
        "unknown material; the [[materials]] are `glass`, `steel`",
    );
    assert_invalid(
        &edit("wall_material = \"steel\"", "wall_material = \"iron\""),
        "domain.wall_material",
        "\"iron\"",
        "unknown material",
    );
    assert_invalid(
        &edit(
            "[[interactions]]\n",
            "[[interactions]]\nmaterials = [\"glass\", \"stone\"]\n",
        ),
        "interactions[0].materials[1]",
        "\"stone\"",
        "unknown material",
    );
    assert_invalid(
        &edit("name = \"steel\"", "name = \"glass\""),
        "materials[1].name",
        "\"glass\"",
        "earlier material",
    );
}

#[test]
fn every_material_pair_needs_a_law() {
    assert_invalid(
        &edit(
            "[[interactions]]\n",
            "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\n",
        ),
        "interactions",
        "(none for [\"glass\", \"steel\"])",
        "every pair of materials needs a law",
    );
}

#[test]
fn hertz_needs_youngs_modulus() {
    assert_invalid(
        &edit(
            "model = \"linear\", stiffness = 500.0, restitution = 0.7",
            "model = \"hertz\"",
        ),
        "interactions[0].normal.model",
        "\"hertz\"",
        "youngs_modulus",
    );
}

#[test]
fn lattice_spacing_below_the_diameter_overlaps() {
    assert_invalid(
        &with_set(
            "[[particles]]\nkind = \"lattice\"\nlattice = \"sc\"\nspacing = 0.9e-3\ndiameter = 1e-3\nmaterial = \"glass\"\nregion = { lo = [0, 0, 0], hi = [0.01, 0.01, 0.01] }",
        ),
        "particles[0].spacing",
        "0.0009",
        "would overlap",
    );
    assert_invalid(
        &with_set(
            "[[particles]]\nkind = \"lattice\"\nlattice = \"fcc\"\nsolid_fraction = 0.8\ndiameter = 1e-3\nmaterial = \"glass\"",
        ),
        "particles[0].solid_fraction",
        "0.8",
        "would overlap",
    );
}

#[test]
fn lattice_needs_exactly_one_of_spacing_and_solid_fraction() {
    let set = "[[particles]]\nkind = \"lattice\"\nlattice = \"sc\"\ndiameter = 1e-3\nmaterial = \"glass\"";
    assert_invalid(
        &with_set(set),
        "particles[0].spacing",
        "(missing)",
        "exactly one of",
    );
    assert_invalid(
        &with_set(&format!("{set}\nspacing = 2e-3\nsolid_fraction = 0.3")),
        "particles[0].spacing",
        "0.002",
        "not both",
    );
}

#[test]
fn lattices_and_regions_must_lie_inside_the_box() {
    assert_invalid(
        &with_set(
            "[[particles]]\nkind = \"lattice\"\nlattice = \"sc\"\nspacing = 1e-3\ndiameter = 1e-3\nmaterial = \"glass\"\nregion = { lo = [0, 0, 0], hi = [0.01, 0.01, 0.03] }",
        ),
        "particles[0].region",
        "lo = [0, 0, 0], hi = [0.01, 0.01, 0.03]",
        "inside the box",
    );
    // A close-packed fcc against a wall pokes through it.
    assert_invalid(
        &with_set(
            "[[particles]]\nkind = \"lattice\"\nlattice = \"fcc\"\nsolid_fraction = 0.74\ndiameter = 1e-3\nmaterial = \"glass\"",
        ),
        "particles[0].region",
        "sphere at [0.000357",
        "crosses the wall at z = 0",
    );
}

#[test]
fn list_spheres_must_be_inside_and_apart() {
    assert_invalid(
        &edit(
            "pos = [0.005, 0.005, 0.0185]",
            "pos = [0.005, 0.005, 0.0198]",
        ),
        "particles[1].spheres[0].pos",
        "sphere at [0.005, 0.005, 0.0198] of diameter 0.001",
        "crosses the wall at z = 0.02",
    );
    assert_invalid(
        &edit(
            "spheres = [ { pos = [0.005, 0.005, 0.0185], diameter = 1e-3 } ]",
            "spheres = [ { pos = [0.005, 0.005, 0.0185], diameter = 1e-3 }, { pos = [0.005, 0.0055, 0.0185], diameter = 1e-3 } ]",
        ),
        "particles[1].spheres[1].pos",
        "sphere at [0.005, 0.0055, 0.0185]",
        "overlaps a sphere placed before it",
    );
}

#[test]
fn periodic_box_must_hold_three_neighbour_cells() {
    assert_invalid(
        &edit("hi = [0.01, 0.01, 0.02]", "hi = [0.0035, 0.01, 0.02]")
            .replace("pos = [0.005,", "pos = [0.002,"),
        "domain.hi",
        "[0.0035, 0.01, 0.02]",
        "periodic length along x is 0.0035; it must be ≥ 3 × (largest diameter",
    );
}

#[test]
fn walls_need_a_material() {
    assert_invalid(
        &edit("wall_material = \"steel\"\n", ""),
        "domain.wall_material",
        "(missing)",
        "the box has walls",
    );
}

#[test]
fn shear_needs_x_and_y_periodic() {
    let text = edit(
        "periodic = [true, true, false]",
        "periodic = [true, false, false]",
    )
    .replace(
        "wall_material = \"steel\"",
        "wall_material = \"steel\"\nshear = { rate = 1.0 }",
    );
    assert_invalid(
        &text,
        "domain.shear",
        "periodic = [true, false, false]",
        "needs x and y periodic",
    );
}

#[test]
fn run_length_and_timestep() {
    for dt in ["0", "-1e-5"] {
        assert_invalid(
            &edit("timestep = 1e-5", &format!("timestep = {dt}")),
            "run.timestep",
            dt,
            "> 0",
        );
    }
    assert_invalid(
        &edit("steps = 100", "steps = 100\ntime = 0.1"),
        "run.steps",
        "100",
        "not both",
    );
    assert_invalid(
        &edit("steps = 100\n", ""),
        "run.steps",
        "(missing)",
        "exactly one of",
    );
    assert_invalid(&edit("steps = 100", "steps = 0"), "run.steps", "0", "≥ 1");
}

#[test]
fn timestep_above_a_tenth_of_the_contact_time_is_refused_unless_forced() {
    // k = 500, e = 0.7 and m* of two 1 mm glass beads give t_c ≈ 1.14e-4.
    let text = edit("timestep = 1e-5", "timestep = 5e-5");
    let (e, message) = error(&text);
    let Error::Invalid { invalid, .. } = e else {
        panic!("{message}")
    };
    assert_eq!(invalid.key, "run.timestep", "{message}");
    assert_eq!(invalid.value, "5e-5");
    assert!(
        invalid
            .allowed
            .contains("a tenth of the shortest contact time t_c = 1.14"),
        "{message}"
    );
    assert!(invalid.allowed.contains("must be ≤ 1.14"), "{message}");
    assert!(invalid.allowed.contains("force_timestep"), "{message}");
    let forced = text.replace("steps = 100", "steps = 100\nforce_timestep = true");
    let built = Scenario::parse(&forced, Path::new("ok.toml"))
        .unwrap()
        .build()
        .unwrap();
    assert!(built.run.force_timestep);
}

#[test]
fn random_insertion_gives_up_clearly() {
    assert_invalid(
        &edit("count = 50", "count = 5000"),
        "particles[0].count",
        "5000",
        "could be placed",
    );
}

#[test]
fn output_intervals_are_exclusive() {
    let text = edit(
        "[domain]",
        "[output]\nthermo_every = 10\nthermo_interval = 0.1\n\n[domain]",
    );
    assert_invalid(&text, "output.thermo_every", "10", "at most one of");
}

#[test]
fn a_profile_is_slabs_along_an_axis_or_a_grid_of_boxes() {
    let profile = |table: &str| {
        edit(
            "[domain]",
            &format!("[output.profile]\n{table}\n\n[domain]"),
        )
    };
    let cases = [
        (
            "axis = \"z\"\nbins = 0",
            "output.profile.bins",
            "0",
            "between 1 and",
        ),
        (
            "axis = \"z\"",
            "output.profile.bins",
            "(missing)",
            "number of slabs",
        ),
        (
            "bins = 4",
            "output.profile.axis",
            "(missing)",
            "grid = [nx, ny, nz]",
        ),
        (
            "grid = [2, 0, 3]",
            "output.profile.grid",
            "[2, 0, 3]",
            "each count ≥ 1",
        ),
        (
            "grid = [1000, 1000, 1000]",
            "output.profile.grid",
            "[1000, 1000, 1000]",
            "at most 100000 cells",
        ),
        (
            "axis = \"x\"\ngrid = [2, 2, 2]",
            "output.profile.grid",
            "given with axis",
            "not both",
        ),
    ];
    for (table, key, value, words) in cases {
        assert_invalid(&profile(table), key, value, words);
    }
    let ok = Scenario::parse(&profile("grid = [2, 2, 3]"), Path::new("ok.toml")).unwrap();
    assert!(ok.build().is_ok());
}

#[test]
fn until_steady_needs_a_positive_average_shorter_than_the_run_and_thermo_rows() {
    // steps = 100 of 1e-5: the run may last 1e-3 at most.
    let run = |average: &str| {
        edit(
            "steps = 100\n",
            &format!("steps = 100\nuntil_steady = {{ average_time = {average} }}\n"),
        )
    };
    assert_invalid(&run("0.0"), "run.until_steady.average_time", "0", "> 0");
    assert_invalid(
        &run("2e-3"),
        "run.until_steady.average_time",
        "0.002",
        "shorter than the longest run",
    );
    let no_thermo = format!("{}\n[output]\nthermo_every = 0\n", run("5e-4"));
    assert_invalid(&no_thermo, "output.thermo_every", "0", "until_steady");
    assert!(Scenario::parse(&run("5e-4"), Path::new("ok.toml"))
        .unwrap()
        .build()
        .is_ok());
}

#[test]
fn an_automatic_timestep_is_a_fiftieth_of_the_linear_contact_time() {
    // Only the list sphere and one more of the same size: m* = m/2 for the sphere pair.
    let text = with_set(
        r#"[[particles]]
kind = "list"
material = "glass"
spheres = [ { pos = [0.002, 0.002, 0.002], diameter = 1e-3 } ]"#,
    )
    .replace("timestep = 1e-5", "timestep = \"auto\"");
    let built = Scenario::parse(&text, Path::new("auto.toml"))
        .unwrap()
        .build()
        .unwrap();
    let m = 2500.0 * std::f64::consts::PI / 6.0 * 1e-9;
    let ln_e = 0.7f64.ln();
    let zeta = -ln_e / (std::f64::consts::PI.powi(2) + ln_e * ln_e).sqrt();
    let omega = (500.0 / (0.5 * m)).sqrt() * (1.0 - zeta * zeta).sqrt();
    let want = std::f64::consts::PI / omega / 50.0;
    let dt = built.run.timestep;
    assert!((dt - want).abs() < 1e-9 * want, "{dt} vs {want}");
}

#[test]
fn a_timestep_name_other_than_auto_is_refused() {
    assert_invalid(
        &edit("timestep = 1e-5", "timestep = \"fast\""),
        "run.timestep",
        "\"fast\"",
        "\"auto\"",
    );
}

#[test]
fn an_automatic_timestep_needs_an_impact_speed_for_hertz() {
    let text = edit("gravity = [0, 0, -9.81]", "gravity = [0, 0, 0]")
        .replace("timestep = 1e-5", "timestep = \"auto\"")
        .replace(
            r#"normal = { model = "linear", stiffness = 500.0, restitution = 0.7 }"#,
            r#"normal = { model = "hertz" }"#,
        )
        .replace(
            "density = 2500.0",
            "density = 2500.0\nyoungs_modulus = 6.3e10\npoisson_ratio = 0.23",
        )
        .replace(
            "density = 7800.0",
            "density = 7800.0\nyoungs_modulus = 2e11\npoisson_ratio = 0.3",
        );
    assert_invalid(&text, "run.timestep", "\"auto\"", "impact speed");
}

#[test]
fn sample_every_is_for_the_soft_engine_only() {
    let hard = r#"
[run]
engine = "hard"
time = 1.0
[output]
sample_every = 10
[domain]
lo = [0, 0, 0]
hi = [5, 5, 5]
periodic = [true, true, true]
[[materials]]
name = "m"
density = 1.0
[[interactions]]
normal = { model = "linear", stiffness = 1.0, restitution = 1.0 }
[[particles]]
kind = "lattice"
lattice = "sc"
spacing = 1.25
diameter = 1.0
material = "m"
"#;
    assert_invalid(
        hard,
        "output.sample_every",
        "10",
        "only for the soft engine",
    );
}
