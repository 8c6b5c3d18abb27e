//! What changed between two scenarios, and what a continued run can do about it.
//!
//! A checkpoint is tied to the scenario's physics, not its text: [`physics`] is the parsed
//! scenario (every table in canonical JSON form) less what does not change the state a
//! run reaches — comments and layout (gone once parsed), the run's end (`run.time`,
//! `run.steps`: a continued run may go further) and the file outputs (`output.snapshot_*`,
//! `output.checkpoint_*`, `output.formats`, `output.profile`). Its hash,
//! [`physics_fingerprint`], is what a checkpoint carries, so a scenario that differs from
//! the checkpointed one in those only continues bit for bit. The files a scenario reads
//! (a particle set's or a mesh wall's `file`) are part of its physics by their contents:
//! [`inputs`] gives each such entry a `file_contents` key, the fingerprint of the file's
//! bytes, so an edited particle file counts as a change like an edited key.
//!
//! The other keys are compared one by one ([`compare`]). A few can be honoured by a run
//! that continues under the edited scenario (`grainflow run --resume --allow-changes`,
//! [`crate::Simulation::apply_changes`]): gravity (`domain.gravity`: the fill → settle →
//! tilt recipe), the thermo grid (`output.thermo_every`, `output.thermo_interval`) and the
//! steady-state stop (`run.until_steady`). Every other change — particles, materials,
//! interactions, walls, the box and its shear, the engine and its settings, the time step
//! — describes another initial state or other contact histories and is refused.

use super::Scenario;
use crate::io::checkpoint::fingerprint;
use serde_json::Value;
use std::path::Path;

/// Keys of `[output]` that only say which files are written and when.
const OUTPUT_ONLY: &[&str] = &[
    "snapshot_every",
    "snapshot_interval",
    "checkpoint_every",
    "checkpoint_interval",
    "checkpoint_wall_seconds",
    "formats",
    "profile",
];

/// Key paths (and everything below them) that a continued run can take over.
const HONOURED: &[&str] = &[
    "domain.gravity",
    "output.thermo_every",
    "output.thermo_interval",
    "run.until_steady",
];

/// Everything a run of `scenario` reads, as canonical JSON: every table, and each entry
/// that reads a file (a particle set's or a mesh wall's `file`, relative to the scenario's
/// directory) with the fingerprint of the file's bytes as `file_contents` ("unreadable"
/// when it cannot be read).
pub fn inputs(scenario: &Scenario) -> Value {
    let mut v = serde_json::to_value(&scenario.spec).expect("a scenario is plain data");
    let base = scenario.path.parent().unwrap_or(Path::new(""));
    for table in ["particles", "walls"] {
        let entries = v.get_mut(table).and_then(Value::as_array_mut);
        for entry in entries
            .into_iter()
            .flatten()
            .filter_map(Value::as_object_mut)
        {
            if let Some(file) = entry.get("file").and_then(Value::as_str) {
                let contents = std::fs::read(base.join(file)).map_or_else(
                    |_| "unreadable".to_string(),
                    |bytes| format!("{:016x}", fingerprint(bytes)),
                );
                entry.insert("file_contents".into(), contents.into());
            }
        }
    }
    v
}

/// The physical part of `scenario`: its [`inputs`] less the run's end and the file outputs.
pub fn physics(scenario: &Scenario) -> Value {
    let mut v = inputs(scenario);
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

/// The fingerprint a checkpoint of `scenario` carries: the same for two scenarios that
/// differ in comments, outputs and end time only.
pub fn physics_fingerprint(scenario: &Scenario) -> u64 {
    fingerprint(physics(scenario).to_string())
}

/// One physical key whose value differs between two scenarios.
#[derive(Clone, Debug, PartialEq)]
pub struct Change {
    /// Key path, e.g. `interactions[0].normal.restitution`.
    pub path: String,
    /// The value before, as JSON (`null`: absent).
    pub old: String,
    /// The value after, as JSON (`null`: absent).
    pub new: String,
    /// Whether a continued run can take the new value over.
    pub honoured: bool,
}

impl std::fmt::Display for Change {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {} → {}", self.path, self.old, self.new)
    }
}

/// The physical keys whose values differ between `old` and `new`, in key order.
pub fn compare(old: &Scenario, new: &Scenario) -> Vec<Change> {
    let mut out = Vec::new();
    diff("", &physics(old), &physics(new), &mut out);
    out
}

fn honoured(path: &str) -> bool {
    HONOURED.iter().any(|key| {
        path.strip_prefix(key)
            .is_some_and(|rest| rest.is_empty() || rest.starts_with('.'))
    })
}

fn diff(path: &str, old: &Value, new: &Value, out: &mut Vec<Change>) {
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
        _ if old != new => out.push(Change {
            path: path.to_string(),
            old: old.to_string(),
            new: new.to_string(),
            honoured: honoured(path),
        }),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_is_honoured_with_what_lies_below_it_and_nothing_else() {
        assert!(honoured("domain.gravity"));
        assert!(honoured("run.until_steady.average_time"));
        assert!(!honoured("domain.gravity_x"));
        assert!(!honoured("domain.lo"));
        assert!(!honoured("output.thermo"));
    }
}
