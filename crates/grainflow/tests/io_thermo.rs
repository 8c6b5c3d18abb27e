//! The thermo table and its CSV form; the JSON summary.

use grainflow::io::summary::write_json;
use grainflow::io::thermo::ThermoTable;

fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|line| line.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

#[test]
fn csv_round_trips_exactly() {
    let mut table = ThermoTable::new();
    let awkward = [
        0.1,
        1.0 / 3.0,
        1e-300,
        -6.02214076e23,
        0.0,
        5e-324,
        1e15,
        123.456,
    ];
    for (k, &x) in awkward.iter().enumerate() {
        table.push(&[
            ("time", k as f64 * 0.1),
            ("kinetic_energy", x),
            ("pressure", -x / 7.0),
        ]);
    }
    let (header, rows) = parse_csv(&table.to_csv());
    assert_eq!(header, ["time", "kinetic_energy", "pressure"]);
    assert_eq!(rows.len(), awkward.len());
    for (row, expected) in rows.iter().zip(&table.rows) {
        let bits: Vec<u64> = row.iter().map(|v| v.to_bits()).collect();
        let expected: Vec<u64> = expected.iter().map(|v| v.to_bits()).collect();
        assert_eq!(bits, expected);
    }
}

#[test]
fn write_puts_the_csv_on_disk() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("thermo.csv");
    let mut table = ThermoTable::new();
    table.push(&[("step", 0.0), ("t", 0.5)]);
    table.push(&[("step", 1.0), ("t", 1.5)]);
    table.write(&path).unwrap();
    assert_eq!(
        std::fs::read_to_string(&path).unwrap(),
        "step,t\n0,0.5\n1,1.5\n"
    );
}

#[test]
#[should_panic(expected = "differ")]
fn mismatched_columns_panic() {
    let mut table = ThermoTable::new();
    table.push(&[("a", 1.0), ("b", 2.0)]);
    table.push(&[("b", 2.0), ("a", 1.0)]);
}

#[test]
fn table_survives_serialisation() {
    let mut table = ThermoTable::new();
    table.push(&[("x", 0.25), ("y", -1e-9)]);
    let bytes = postcard::to_stdvec(&table).unwrap();
    let back: ThermoTable = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back, table);
}

#[test]
fn summary_is_pretty_json_that_parses_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("summary.json");
    let value =
        serde_json::json!({"engine": "soft", "particles": 1000, "solid_fraction": 0.1 + 0.2});
    write_json(&path, &value).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.contains("\n  \"engine\": \"soft\""), "{text}");
    assert!(text.ends_with("}\n"));
    let back: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(back, value);
}

/// Three free spheres (d = 2 mm glass, 1 m/s along x) in a 1 cm box, run by `engine`.
fn three_spheres(engine: &str) -> grainflow::Simulation {
    let (run, laws) = if engine == "soft" {
        (
            "timestep = 2e-7",
            "[[interactions]]\nmaterials = [\"glass\", \"glass\"]\n\
             normal = { model = \"hertz\", restitution = 0.8 }\ntangential = { model = \"none\" }\n",
        )
    } else {
        ("", "[hard]\nrestitution = 0.8\nsample_interval = 1e-4\n")
    };
    let text = format!(
        "[run]\nengine = \"{engine}\"\n{run}\ntime = 1e-3\n\n[output]\nthermo_interval = 2e-4\n\n\
         [domain]\nlo = [0.0, 0.0, 0.0]\nhi = [0.01, 0.01, 0.01]\nperiodic = [true, true, true]\n\n\
         [[materials]]\nname = \"glass\"\ndensity = 2500.0\nyoungs_modulus = 6.3e10\n\
         poisson_ratio = 0.23\n\n{laws}\n\
         [[particles]]\nkind = \"list\"\nmaterial = \"glass\"\nspheres = [\n\
         {{ pos = [0.002, 0.002, 0.002], vel = [1.0, 0.0, 0.0], diameter = 2e-3 }},\n\
         {{ pos = [0.002, 0.005, 0.005], vel = [1.0, 0.0, 0.0], diameter = 2e-3 }},\n\
         {{ pos = [0.002, 0.008, 0.008], vel = [1.0, 0.0, 0.0], diameter = 2e-3 }},\n]\n"
    );
    let scenario = grainflow::scenario::Scenario::parse(&text, "three.toml".as_ref()).unwrap();
    let mut sim = grainflow::Simulation::new(scenario.build().unwrap()).unwrap();
    sim.run();
    sim
}

#[test]
fn both_engines_share_their_first_thermo_columns_in_name_order_and_value() {
    let shared = [
        "time",
        "kinetic_energy",
        "rotational_energy",
        "p_xx",
        "p_yy",
        "p_zz",
        "p_xy",
        "temperature",
    ];
    let (soft, hard) = (three_spheres("soft"), three_spheres("hard"));
    let (s, h) = (soft.thermo(), hard.thermo());
    assert_eq!(s.columns[..shared.len()], shared, "soft: {:?}", s.columns);
    assert_eq!(h.columns[..shared.len()], shared, "hard: {:?}", h.columns);
    assert_eq!(s.columns[shared.len()], "step", "then the engine's own");
    assert_eq!(h.columns[shared.len()], "collisions");
    // The same free flight in the same units: time, ½ m v² (m = ρ π d³/6) of three
    // spheres at 1 m/s, no spin.
    let kinetic = 3.0 * 0.5 * 2500.0 * std::f64::consts::PI * 8e-9 / 6.0;
    for table in [s, h] {
        let last = table.rows.last().unwrap();
        assert!((last[0] - 1e-3).abs() < 1e-12, "time {}", last[0]);
        assert!(
            (last[1] - kinetic).abs() < 1e-12 * kinetic,
            "{} vs {kinetic}",
            last[1]
        );
        assert_eq!(last[2], 0.0);
    }
}
