//! `summary.json`: the machine-readable result of a run (docs/conventions.md §7).

use std::path::Path;

use serde::Serialize;

use crate::error::Result;
use crate::io::atomic::write_atomic_with;

/// Writes `value` as pretty-printed JSON (two-space indent, trailing newline) to `path`
/// atomically. Works for a `serde_json::Value` built by hand or any `Serialize` struct.
///
/// Floats are written by `serde_json`, which prints the shortest round-trip digits.
/// Non-finite floats have no JSON form and are written as `null`.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<()> {
    write_atomic_with(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        w.write_all(b"\n")
    })
}
