//! Errors a user can cause: bad scenario files, bad parameters, unreadable outputs.
//!
//! Every message names the file, the key path, the offending value and what is allowed,
//! so the command line can print it as it is and exit with status 2.

use std::path::PathBuf;

/// A parameter outside its allowed range, before it is placed in a file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("`{key}` = {value}: {allowed}")]
pub struct InvalidParameter {
    /// Key path relative to the table being validated (e.g. `normal.restitution`).
    pub key: String,
    /// The offending value as written.
    pub value: String,
    /// What is allowed, in words.
    pub allowed: String,
}

impl InvalidParameter {
    /// A new error for `key` with `value` and the allowed range `allowed`.
    pub fn new(key: impl Into<String>, value: impl ToString, allowed: impl Into<String>) -> Self {
        InvalidParameter {
            key: key.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The same error with `prefix.` put before its key path.
    pub fn within(mut self, prefix: &str) -> Self {
        self.key = if self.key.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{}", self.key)
        };
        self
    }
}

/// Everything that can go wrong between a scenario file and a finished run.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's reason.
        source: std::io::Error,
    },
    /// The file is not valid TOML or does not match the schema (unknown key, wrong type).
    #[error("{}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's report (line, column, key and what was expected).
        message: String,
    },
    /// A value is out of range.
    #[error("{}: {invalid}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Key, value, allowed range.
        invalid: InvalidParameter,
    },
    /// The run stopped because its state can no longer be advanced (non-finite numbers,
    /// a stalled event engine); the last checkpoint written before is kept.
    #[error("{}: {message}", path.display())]
    Stopped {
        /// The output directory.
        path: PathBuf,
        /// What happened, where and when.
        message: String,
    },
    /// A checkpoint does not belong to this scenario or is damaged.
    #[error("{}: {message}", path.display())]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl Error {
    /// An I/O error on `path`.
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }
}

/// Result with the crate's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

/// Checks `lo ≤ value ≤ hi` (or strict where asked), returning an [`InvalidParameter`].
pub fn check_range(
    key: &str,
    value: f64,
    range: Range,
) -> std::result::Result<f64, InvalidParameter> {
    if value.is_finite() && range.contains(value) {
        Ok(value)
    } else {
        Err(InvalidParameter::new(
            key,
            crate::io::number::Exact(value),
            range.describe(),
        ))
    }
}

/// A range of allowed values for [`check_range`].
#[derive(Clone, Copy, Debug)]
pub enum Range {
    /// value > 0
    Positive,
    /// value ≥ 0
    NonNegative,
    /// lo < value ≤ hi
    OpenClosed(f64, f64),
    /// lo ≤ value ≤ hi
    Closed(f64, f64),
    /// lo ≤ value < hi
    ClosedOpen(f64, f64),
}

impl Range {
    fn contains(self, v: f64) -> bool {
        match self {
            Range::Positive => v > 0.0,
            Range::NonNegative => v >= 0.0,
            Range::OpenClosed(lo, hi) => v > lo && v <= hi,
            Range::Closed(lo, hi) => v >= lo && v <= hi,
            Range::ClosedOpen(lo, hi) => v >= lo && v < hi,
        }
    }

    fn describe(self) -> String {
        match self {
            Range::Positive => "must be a finite number > 0".into(),
            Range::NonNegative => "must be a finite number ≥ 0".into(),
            Range::OpenClosed(lo, hi) => format!("must satisfy {lo} < value ≤ {hi}"),
            Range::Closed(lo, hi) => format!("must satisfy {lo} ≤ value ≤ {hi}"),
            Range::ClosedOpen(lo, hi) => format!("must satisfy {lo} ≤ value < {hi}"),
        }
    }
}

/// The most spheres a scenario may ask for (docs/limits.md). A sphere costs a few hundred
/// bytes across the particle arrays, neighbour list and event calendar, so this keeps a
/// run within a few tens of GB however its counts are written.
pub const MAX_SPHERES: u64 = 20_000_000;

/// The most entries any other scenario-controlled table may have (sweep points, collide
/// impacts, …), see docs/limits.md.
pub const MAX_ENTRIES: u64 = 10_000_000;

/// Checks, before anything is allocated, that `requested` items of `what` (a count that may
/// not even fit an integer, hence `f64`) stay within `limit`; the error names `key`, the
/// size it would need and the limit.
pub fn check_size(
    key: &str,
    requested: f64,
    limit: u64,
    what: &str,
) -> std::result::Result<usize, InvalidParameter> {
    if requested.is_finite() && requested >= 0.0 && requested <= limit as f64 {
        Ok(requested as usize)
    } else {
        Err(InvalidParameter::new(
            key,
            format!("{} {what}", crate::io::number::Exact(requested.round())),
            format!("at most {limit} {what} are allowed (docs/limits.md)"),
        ))
    }
}
