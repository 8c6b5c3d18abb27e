//! The `.pvd` collection that turns numbered `.vtu` files into one ParaView time series.

use std::fmt::Write as _;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::xml::escape_attribute;
use crate::error::Result;
use crate::io::atomic::write_atomic;
use crate::io::number::Exact;

/// One snapshot of a [`PvdCollection`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PvdEntry {
    /// Simulation time of the snapshot.
    pub time: f64,
    /// File name relative to the directory of the `.pvd` file.
    pub file: String,
}

/// The list of snapshots written so far, rewritten as a `.pvd` file after each one.
///
/// A `.pvd` is a VTK XML `Collection` of `<DataSet timestep=… file=…/>` entries; opening it
/// in ParaView loads the files as a time series with the true simulation times (a plain
/// file-name sequence would be numbered 0, 1, 2, …). The collection is serialisable so a
/// run's checkpoint carries it: a continued run rewrites the list as it was at the
/// checkpoint, dropping snapshots the interrupted run wrote after it. It holds no path, so
/// an output directory can be moved between the runs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PvdCollection {
    entries: Vec<PvdEntry>,
}

impl PvdCollection {
    /// An empty collection.
    pub fn new() -> Self {
        Self::default()
    }

    /// The snapshots in the order they were added.
    pub fn entries(&self) -> &[PvdEntry] {
        &self.entries
    }

    /// Records the snapshot `file` (relative to the `.pvd`'s directory) at `time` and
    /// rewrites the collection at `pvd_path` atomically.
    pub fn add(&mut self, pvd_path: &Path, time: f64, file: &str) -> Result<()> {
        self.entries.push(PvdEntry {
            time,
            file: file.to_string(),
        });
        self.write(pvd_path)
    }

    /// The same times with every file name mapped by `rename` (e.g. the cell outline
    /// written beside each snapshot).
    pub fn renamed(&self, rename: impl Fn(&str) -> String) -> PvdCollection {
        PvdCollection {
            entries: self
                .entries
                .iter()
                .map(|e| PvdEntry {
                    time: e.time,
                    file: rename(&e.file),
                })
                .collect(),
        }
    }

    /// Writes the collection to `pvd_path` atomically.
    pub fn write(&self, pvd_path: &Path) -> Result<()> {
        write_atomic(pvd_path, self.to_xml().as_bytes())
    }

    /// The `.pvd` text.
    pub fn to_xml(&self) -> String {
        let mut text = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n\
             <Collection>\n",
        );
        for entry in &self.entries {
            writeln!(
                text,
                "<DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>",
                Exact(entry.time),
                escape_attribute(&entry.file)
            )
            .expect("writing to a String cannot fail");
        }
        text.push_str("</Collection>\n</VTKFile>\n");
        text
    }
}
