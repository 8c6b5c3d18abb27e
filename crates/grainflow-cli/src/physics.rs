//! What a checkpoint is tied to: the scenario's physics, not its text.
//!
//! The fingerprint hashes the parsed scenario (every table in canonical JSON form) less
//! what does not change the state a run reaches: comments and layout (gone once parsed),
//! the run's end (`run.time`, `run.steps`: a continued run may go further), and the file
//! outputs (`output.snapshot_*`, `output.checkpoint_*`, `output.formats`). Everything else —
//! materials, interactions, the box, the particle sets, the engine and its settings, the
//! thermo and sampling grid that the checkpointed schedule keeps — is compared, and a
//! change is listed key by key.

use grainflow::io::checkpoint::fingerprint;
use grainflow::scenario::Scenario;
use serde_json::Value;

/// Keys of `[output]` that only say which files are written and when.
const OUTPUT_ONLY: &[&str] = &[
    "snapshot_every",
    "snapshot_interval",
    "checkpoint_every",
    "checkpoint_interval",
    "checkpoint_wall_seconds",
    "formats",
];

/// The physical part of `scenario`, as canonical JSON.
pub fn physics(scenario: &Scenario) -> Value {
    let mut v = serde_json::to_value(&scenario.spec).expect("a scenario is plain data");
    if let Some(run) = v.get_mut("run").and_then(Value::as_object_mut) {
        run.remove("time");
        run.remove("steps");
    }
    if let Some(out) = v.get_mut("output").and_then(Value::as_object_mut) {
        for key in OUTPUT_ONLY {
            out.remove(*key);
        }
    }
    v
}

/// The fingerprint a checkpoint of `scenario` carries.
pub fn physics_fingerprint(scenario: &Scenario) -> u64 {
    fingerprint(&physics(scenario).to_string())
}

/// The key paths whose values differ between `old` and `new`, each as
/// `path: old → new`.
pub fn changes(old: &Value, new: &Value) -> Vec<String> {
    let mut out = Vec::new();
    diff("", old, new, &mut out);
    out
}

fn diff(path: &str, old: &Value, new: &Value, out: &mut Vec<String>) {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match (old, new) {
        (Value::Object(a), Value::Object(b)) => {
            let mut keys: Vec<&String> = a.keys().chain(b.keys()).collect();
            keys.sort();
            keys.dedup();
            for k in keys {
                let null = Value::Null;
                diff(
                    &join(k),
                    a.get(k).unwrap_or(&null),
                    b.get(k).unwrap_or(&null),
                    out,
                );
            }
        }
        (Value::Array(a), Value::Array(b))
            if a.len() == b.len() && a.iter().any(Value::is_object) =>
        {
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                diff(&format!("{path}[{i}]"), x, y, out);
            }
        }
        _ if old != new => out.push(format!("{path}: {old} → {new}")),
        _ => {}
    }
}
