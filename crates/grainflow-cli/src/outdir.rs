//! The output directory of `grainflow run`: one run at a time (a lock file), and no
//! silent mixing of two scenarios' files.
//!
//! A run owns the files it writes: `snapshot.*.vtu`, `dump.*`, `thermo.csv`,
//! `thermo.columns.csv`, `summary.json`, `checkpoint.bin`, `final.data`, `box.vtu`,
//! `snapshots.pvd`, `scenario.toml` (and the
//! atomic writes' `.NAME.tmp-*`). A fresh run into a directory that holds the run of the
//! same scenario (the checkpoint's fingerprint matches) removes those files first, so old
//! frames never sit beside new ones; a directory holding another scenario's run, or any
//! other file, is refused unless `--force`, which removes what a run owns and keeps the
//! rest.

use grainflow::io::checkpoint::read_fingerprint;
use grainflow::io::lammps_data::FINAL_DATA_FILE;
use grainflow::run::{CHECKPOINT_FILE, THERMO_COLUMNS_FILE};
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Name of the lock file: the pid of the run that holds the directory.
pub const LOCK_FILE: &str = ".grainflow.lock";

/// Whether a run owns the file called `name`.
pub fn owned(name: &str) -> bool {
    matches!(
        name,
        "thermo.csv"
            | "summary.json"
            | "checkpoint.bin"
            | "box.vtu"
            | "box.pvd"
            | "snapshots.pvd"
            | "scenario.toml"
            | "profile.csv"
            | "profile.png"
            | "profile.svg"
            | "profile.vtu"
    ) || name == THERMO_COLUMNS_FILE
        || name == FINAL_DATA_FILE
        || (name.starts_with("snapshot.") && name.ends_with(".vtu"))
        || (name.starts_with("box.") && name.ends_with(".vtu"))
        || name.starts_with("dump.")
        || name.starts_with("contacts.")
        || (name.starts_with('.') && name.contains(".tmp-"))
}

/// The lock of an output directory, removed when dropped.
pub struct Lock(PathBuf);

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn alive(pid: i32) -> bool {
    // SAFETY: kill with signal 0 sends nothing; it only asks whether the process exists.
    pid > 0
        && (unsafe { libc::kill(pid, 0) } == 0
            || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM))
}

/// Creates `dir` and takes its lock: refused while another live process holds it; a lock
/// left by a dead process is taken over.
pub fn lock(dir: &Path) -> Result<Lock, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let path = dir.join(LOCK_FILE);
    for _ in 0..2 {
        match OpenOptions::new().write(true).create_new(true).open(&path) {
            Ok(mut f) => {
                let _ = writeln!(f, "{}", std::process::id());
                return Ok(Lock(path));
            }
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                let holder = std::fs::read_to_string(&path).unwrap_or_default();
                match holder.trim().parse::<i32>() {
                    Ok(pid) if alive(pid) => {
                        return Err(format!(
                            "{} is in use by another grainflow run (pid {pid}, lock file {}); \
                             wait for it or choose another --out",
                            dir.display(),
                            path.display()
                        ))
                    }
                    // Stale (its process is gone) or unreadable: take it over.
                    _ => {
                        let _ = std::fs::remove_file(&path);
                    }
                }
            }
            Err(e) => return Err(format!("{}: {e}", path.display())),
        }
    }
    Err(format!(
        "{}: another grainflow run took the lock at the same moment",
        path.display()
    ))
}

/// Prepares `dir` for a fresh run of the scenario with `fingerprint` (see the module
/// documentation).
pub fn prepare_fresh(dir: &Path, fingerprint: u64, force: bool) -> Result<(), String> {
    let mut owned_files = Vec::new();
    let mut foreign = Vec::new();
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name == LOCK_FILE {
            continue;
        }
        let is_file = entry.file_type().is_ok_and(|t| t.is_file());
        if is_file && owned(&name) {
            owned_files.push(entry.path());
        } else {
            foreign.push(name);
        }
    }
    let same_run = read_fingerprint(&dir.join(CHECKPOINT_FILE)) == Some(fingerprint);
    if !force && !foreign.is_empty() {
        foreign.sort();
        return Err(format!(
            "{} holds files that are not a grainflow run's ({}): choose an empty or new --out",
            dir.display(),
            foreign.join(", ")
        ));
    }
    if !force && !owned_files.is_empty() && !same_run {
        return Err(format!(
            "{} holds the outputs of another scenario's run: choose another --out, continue it \
             with --resume, or pass --force to replace its files",
            dir.display()
        ));
    }
    for path in owned_files {
        std::fs::remove_file(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    Ok(())
}
