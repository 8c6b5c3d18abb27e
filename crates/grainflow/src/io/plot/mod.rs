//! Figures for people and papers: line/marker plots with error bars and log axes, and disk
//! maps, each written as a PNG and, beside it, an SVG of the same drawing ([`svg_beside`]).
//!
//! Drawing uses plotters on an in-memory RGB buffer (PNG) or SVG text, with the embedded
//! DejaVu Sans font (no system font or fontconfig needed, docs/conventions.md §9); both are
//! written with [`crate::io::write_atomic_with`], so a figure on disk is always complete.
//! Series differ in marker shape as well as colour, and the legend sits in a margin of its
//! own, right of the axes, so it never covers data.

mod colour;
mod disks;
mod figure;
mod render;

pub use disks::DiskPlot;
pub use figure::{Figure, Series, SeriesStyle};
pub use render::svg_beside;
