//! Atomic file replacement: temporary file in the same directory, then rename.
//!
//! `rename` within one file system replaces the target in a single step, so a reader (or a
//! run resumed after a crash) sees either the complete old file or the complete new one.
//! The temporary lives in the target's directory because a rename across file systems is
//! a copy, not a replacement. Its name starts with `.` and contains the process id and a
//! counter, so concurrent writers in one directory never collide and a leftover from a
//! killed process is recognisable (`.NAME.tmp-PID-N`).
//!
//! Rename alone protects against an interrupted or killed process. Surviving a power cut
//! also needs the data flushed to disk before the rename (fsync), which costs milliseconds
//! per file: [`write_atomic_durable_with`] does that and is what checkpoints use; the frequent
//! outputs (thermo rows, snapshots) use the plain form, which was a third of a small run's
//! wall time with fsync.

use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{Error, Result};

/// Replaces the file at `path` by `bytes` atomically.
///
/// On failure the target is untouched, the temporary is removed, and the error is an
/// [`Error::Io`] naming `path`.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Like [`write_atomic_with`], and the bytes and the directory entry are flushed to disk
/// before it returns, so the file also survives a power cut.
pub fn write_atomic_durable_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    replace(path, Durability::Flushed, fill)
}

/// Whether a replacement is flushed to disk.
#[derive(Clone, Copy, PartialEq)]
enum Durability {
    /// Atomic against an interrupted process.
    Renamed,
    /// Also against a power cut.
    Flushed,
}

/// Replaces the file at `path` by whatever `fill` writes, atomically.
///
/// `fill` writes into a buffered writer on the temporary file, so large outputs (snapshots
/// of millions of spheres) stream to disk without first being built in memory. If `fill`
/// fails, nothing is renamed and its error is returned as [`Error::Io`] naming `path`.
pub fn write_atomic_with<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    replace(path, Durability::Renamed, fill)
}

fn replace<F>(path: &Path, durability: Durability, fill: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let temp = temporary_name(path);
    let result = write_then_rename(path, &temp, durability, fill);
    if result.is_err() {
        // Best effort: the temporary may not even have been created.
        let _ = std::fs::remove_file(&temp);
    }
    result.map_err(|source| Error::io(path, source))
}

fn write_then_rename<F>(
    path: &Path,
    temp: &Path,
    durability: Durability,
    fill: F,
) -> std::io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let file = OpenOptions::new().write(true).create_new(true).open(temp)?;
    let mut writer = BufWriter::new(file);
    fill(&mut writer)?;
    let file = writer.into_inner().map_err(|e| e.into_error())?;
    if durability == Durability::Flushed {
        file.sync_all()?;
    }
    drop(file);
    std::fs::rename(temp, path)?;
    if durability == Durability::Flushed {
        sync_directory(path);
    }
    Ok(())
}

/// Flushes the directory entry of the rename to disk where the platform allows opening a
/// directory (Unix). Failure here cannot tear the file, so it is ignored.
fn sync_directory(path: &Path) {
    if cfg!(unix) {
        if let Ok(dir) = File::open(directory_of(path)) {
            let _ = dir.sync_all();
        }
    }
}

fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(parent) if !parent.as_os_str().is_empty() => parent,
        _ => Path::new("."),
    }
}

fn temporary_name(path: &Path) -> PathBuf {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let name = path.file_name().map_or_else(
        || "output".into(),
        |name| name.to_string_lossy().into_owned(),
    );
    directory_of(path).join(format!(".{name}.tmp-{}-{n}", std::process::id()))
}
