//! ParaView output: VTK XML unstructured grids (`.vtu`) and a `.pvd` time collection.
//!
//! Files are VTK XML version 1.0 with ASCII data arrays written to full (round-trip)
//! precision — readable by every VTK version, by eye and by the tests — or, with
//! `formats = ["vtk-binary"]`, appended raw binary ([`VtkEncoding::Raw`], about a third
//! of the size and far faster to write and read). Each sphere is a point with a `VTK_VERTEX` cell; in ParaView apply the
//! *Point Gaussian* representation (or a *Glyph* filter with scale array `diameter` and
//! scale factor 1) to see spheres of the right size. Open `snapshots.pvd` to get the time
//! series and `box.vtu` for the outline of the cell.

mod cell_outline;
mod collection;
mod profile_cells;
mod snapshot;
mod xml;

pub use cell_outline::write_box_vtu;
pub use collection::{PvdCollection, PvdEntry};
pub use profile_cells::write_profile_vtu;
pub use snapshot::{write_vtu, write_vtu_encoded, VtkEncoding};
