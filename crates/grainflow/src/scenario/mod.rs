//! Scenario files: schema, validation and the builders that turn them into a state.
