//! PNG figures for people: line/marker plots with error bars and log axes, and disk maps.
//!
//! Drawing uses plotters on an in-memory RGB buffer with the embedded DejaVu Sans font (no
//! system font or fontconfig needed, docs/conventions.md §9); the buffer is PNG-encoded and written
//! with [`crate::io::write_atomic_with`], so a figure on disk is always complete.

mod colour;
mod disks;
mod figure;
mod render;

pub use disks::DiskPlot;
pub use figure::{Figure, Series, SeriesStyle};
