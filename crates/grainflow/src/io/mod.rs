//! Outputs: atomic files, time series, snapshots for ParaView and OVITO, checkpoints, plots.
//!
//! Every file a run writes goes through [`atomic::write_atomic`] or
//! [`atomic::write_atomic_with`] (docs/conventions.md §7): the bytes land in a temporary file next to
//! the target, are flushed to disk, and the temporary is renamed over the target, so a run
//! killed at any moment leaves either the old file or the new one, never a torn one.
//!
//! | file | module | reader |
//! |---|---|---|
//! | `thermo.csv` | [`thermo`] | pandas, gnuplot, spreadsheets |
//! | `thermo.columns.csv` | [`thermo`], [`units`] | people, scripts (each column's dimension) |
//! | `summary.json` | [`summary`] | any JSON reader |
//! | `snapshot.*.vtu`, `snapshots.pvd`, `box.vtu` | [`vtk`] | ParaView |
//! | `dump.*.lammpstrj` | [`dump`] | OVITO (wildcard sequence) |
//! | `contacts.*.lammpstrj` | [`contact_dump`] | OVITO, scripts (LAMMPS local dump) |
//! | `final.data` | [`lammps_data`] | LAMMPS `read_data` (atom_style sphere), grainflow |
//! | `checkpoint.bin` | [`checkpoint`] | `grainflow` itself |
//! | `profile.csv`, `profile.png` | [`profile`] | pandas, people |
//! | `*.png` | [`plot`] | people |

pub mod atomic;
pub mod cell;
pub mod checkpoint;
#[cfg(test)]
mod checkpoint_layout;
pub(crate) mod columns;
pub mod contact_dump;
pub mod csv_particles;
pub mod dump;
pub mod dump_reader;
pub mod lammps_data;
mod naming;
pub(crate) mod number;
pub mod plot;
pub mod profile;
pub mod summary;
pub mod thermo;
pub mod units;
pub mod vtk;

pub use atomic::{write_atomic, write_atomic_durable_with, write_atomic_with};
pub use naming::numbered_file_name;
