//! The `[hard]` table of a scenario: collision operator and engine settings.

use serde::{Deserialize, Serialize};

/// Settings of the event-driven engine.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HardConfig {}
