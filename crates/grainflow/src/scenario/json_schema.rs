//! The JSON Schema of the scenario format, for editors.
//!
//! Generated from the serde types of [`super::ScenarioSpec`] by `schemars`, so it follows
//! the file format as the reader accepts it: table and key names, which keys are required,
//! unknown keys refused, the `kind` / `model` / `distribution` tags and their variants, the
//! doc comments as descriptions. It says what a file may contain, not the ranges and
//! cross-references checked when a scenario is built (a material name that exists, a time
//! step that resolves a contact): those errors still come from `grainflow run`. TOML
//! editors read it (Taplo / "Even Better TOML": a first line `#:schema
//! ./scenario.schema.json`); `grainflow schema` prints it and the repository keeps a copy
//! at `docs/scenario.schema.json`.

use super::ScenarioSpec;

/// The schema's `$id`: where the repository keeps it.
pub const SCHEMA_ID: &str = "docs/scenario.schema.json";

/// The JSON Schema (draft 2020-12) of a scenario file.
pub fn scenario_json_schema() -> serde_json::Value {
    let mut schema = schemars::schema_for!(ScenarioSpec).to_value();
    if let Some(object) = schema.as_object_mut() {
        object.insert("$id".into(), SCHEMA_ID.into());
        object.insert("title".into(), "grainflow scenario".into());
        object.insert(
            "description".into(),
            "A grainflow scenario file (TOML), as docs/scenario-format.md describes it. Ranges \
             and cross-references are checked when the scenario is built."
                .into(),
        );
    }
    schema
}

/// [`scenario_json_schema`] as the text `grainflow schema` prints: pretty-printed, with a
/// final newline.
pub fn scenario_json_schema_text() -> String {
    let mut text =
        serde_json::to_string_pretty(&scenario_json_schema()).expect("a JSON value prints");
    text.push('\n');
    text
}
