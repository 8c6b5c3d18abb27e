//! Per-engine scenario sections: a hard scenario needs no `[[interactions]]`, and
//! `[[hard.pairs]]` give material pairs (sphere–wall pairs included) their own operator.

use grainflow::hard::operator::Operator;
use grainflow::hard::HardEngine;
use grainflow::run::{execute, RunOptions};
use grainflow::scenario::{Built, EngineSetup, Scenario};
use grainflow::{Engine, Error};
use std::path::Path;

/// Two head-on pairs along x (glass–glass at y = 2, glass–steel at y = 6), each closing at
/// speed 2 and touching at t = 0.5, and a glass sphere falling onto the steel floor at
/// speed 1 (touching at t = 1.5). No gravity, no friction effect (head-on: v_s = 0).
const TWO_MATERIALS: &str = r#"
[run]
engine = "hard"
time = 2.0

[output]
thermo_interval = 0.5

[domain]
lo = [0, 0, 0]
hi = [10, 10, 10]
periodic = [true, true, false]
wall_material = "steel"

[[materials]]
name = "glass"
density = 1.9

[[materials]]
name = "steel"
density = 7.8

[[particles]]
kind = "list"
material = "glass"
spheres = [
  { pos = [2, 2, 5], vel = [1, 0, 0], diameter = 1 },
  { pos = [4, 2, 5], vel = [-1, 0, 0], diameter = 1 },
  { pos = [2, 6, 5], vel = [1, 0, 0], diameter = 1 },
  { pos = [8, 8, 2], vel = [0, 0, -1], diameter = 1 },
]

[[particles]]
kind = "list"
material = "steel"
spheres = [ { pos = [4, 6, 5], vel = [-1, 0, 0], diameter = 1 } ]

[hard]
operator = "walton"
restitution = 0.9
friction = 0.3
beta0 = 0.2

[[hard.pairs]]
materials = ["glass", "steel"]
restitution = 0.5
"#;

fn build(text: &str) -> Result<Built, Error> {
    Scenario::parse(text, Path::new("pairs.toml")).and_then(|s| s.build())
}

/// `TWO_MATERIALS` with `from` replaced by `to` (which must occur).
fn edit(from: &str, to: &str) -> String {
    assert!(TWO_MATERIALS.contains(from), "{from}");
    TWO_MATERIALS.replacen(from, to, 1)
}

/// Asserts a build error at `key` whose allowed range mentions `words`.
fn assert_invalid(text: &str, key: &str, words: &str) {
    match build(text) {
        Err(Error::Invalid { invalid, .. }) => {
            assert_eq!(invalid.key, key, "{invalid}");
            assert!(invalid.allowed.contains(words), "{invalid}");
        }
        other => panic!("expected an invalid parameter at {key}, got {other:?}"),
    }
}

fn hard_engine(built: Built) -> HardEngine {
    let EngineSetup::Hard(config) = built.engine else {
        panic!("a hard scenario")
    };
    HardEngine::new(built.particles, built.domain, config).unwrap()
}

#[test]
fn hard_scenario_without_interactions_runs() {
    assert!(!TWO_MATERIALS.contains("[[interactions]]"));
    let built = build(TWO_MATERIALS).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let options = RunOptions {
        out_dir: dir.path().into(),
        resume: false,
        allow_changes: false,
        interrupt: None,
        on_progress: None,
        comm: None,
        scenario_text: None,
    };
    execute(built, 1, options).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(summary["engine"], "hard");
    assert_eq!(summary["collisions"], 2);
    let thermo = std::fs::read_to_string(dir.path().join("thermo.csv")).unwrap();
    assert_eq!(thermo.lines().count(), 1 + 5, "{thermo}");
}

/// The soft engine's table is accepted and ignored by the hard engine (as `timestep =
/// "auto"` is), so one scenario can serve both: the run is the same with it.
#[test]
fn hard_engine_ignores_interactions() {
    let with = edit(
        "[[particles]]",
        "[[interactions]]\nnormal = { model = \"linear\", stiffness = 1e5, restitution = 0.3 }\n\n[[particles]]",
    );
    let mut a = hard_engine(build(TWO_MATERIALS).unwrap());
    let mut b = hard_engine(build(&with).unwrap());
    a.advance_to(2.0);
    b.advance_to(2.0);
    assert!(a == b);
}

#[test]
fn each_pair_of_materials_has_its_own_restitution() {
    let built = build(TWO_MATERIALS).unwrap();
    let EngineSetup::Hard(config) = &built.engine else {
        panic!("a hard scenario")
    };
    let table = config.operators.as_ref().expect("resolved at build");
    assert_eq!(table.get(0, 1), table.get(1, 0));
    assert_eq!(
        table.get(0, 1),
        &Operator::Walton {
            e: 0.5,
            mu: 0.3,
            beta0: 0.2.into()
        },
        "keys the pair leaves out take the [hard] values"
    );
    assert_eq!(table.get(0, 0).restitution(), 0.9);
    assert_eq!(table.get(1, 1).restitution(), 0.9);

    let mut engine = hard_engine(built);
    let before = engine.particles().vel.clone();
    engine.advance_to(2.0);
    assert_eq!(engine.counters().collisions, 2);
    assert_eq!(engine.counters().wall_collisions, 1);
    let after = &engine.particles().vel;
    // v_n = (v_b − v_a)·x̂ from a to b; after the collision v_n' = −e v_n.
    let v_n = |v: &[glam::DVec3], a: usize, b: usize| (v[b] - v[a]).x;
    for (a, b, e) in [(0, 1, 0.9), (2, 4, 0.5)] {
        let (pre, post) = (v_n(&before, a, b), v_n(after, a, b));
        assert!(pre < 0.0);
        assert!(
            (post + e * pre).abs() < 1e-12,
            "pair {a}–{b}: {post} vs {}",
            -e * pre
        );
    }
    // Glass on the steel floor: the wall's material picks the glass–steel operator.
    assert!((after[3].z - 0.5).abs() < 1e-12, "{}", after[3].z);
}

#[test]
fn unknown_material_in_a_pair_is_refused() {
    assert_invalid(
        &edit("[\"glass\", \"steel\"]", "[\"glass\", \"stone\"]"),
        "hard.pairs[0].materials[1]",
        "unknown material",
    );
}

#[test]
fn pair_given_twice_is_refused() {
    let text = format!(
        "{TWO_MATERIALS}\n[[hard.pairs]]\nmaterials = [\"steel\", \"glass\"]\nrestitution = 0.7\n"
    );
    assert_invalid(&text, "hard.pairs[1].materials", "earlier entry");
}

#[test]
fn pair_operator_keys_are_range_checked() {
    assert_invalid(
        &edit("restitution = 0.5", "restitution = 1.5"),
        "hard.pairs[0].restitution",
        "1",
    );
    assert_invalid(
        &edit("restitution = 0.5", "beta0 = -2"),
        "hard.pairs[0].beta0",
        "1",
    );
    match build(&edit("restitution = 0.5", "collapse = \"none\"")) {
        Err(e @ Error::Parse { .. }) => {
            let message = e.to_string();
            assert!(message.contains("in `hard.pairs[0].collapse`"), "{message}");
            assert!(message.contains("unknown field `collapse`"), "{message}");
        }
        other => panic!("a pair takes operator keys only, got {other:?}"),
    }
}

#[test]
fn elastic_default_with_an_inelastic_pair_needs_a_collapse_guard() {
    let text = edit(
        "restitution = 0.9",
        "restitution = 1.0\ncollapse = \"none\"",
    );
    assert_invalid(&text, "hard.collapse", "every [[hard.pairs]]");
}

#[test]
fn soft_scenario_still_needs_interactions() {
    let text = edit(
        "engine = \"hard\"\ntime = 2.0",
        "engine = \"soft\"\ntimestep = 1e-4\nsteps = 10",
    );
    assert_invalid(&text, "interactions", "every pair of materials needs a law");
}
